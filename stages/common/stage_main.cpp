#include "stages/common/stage_main.h"

#include <exception>
#include <iostream>

#include "pipeline/core/error.h"
#include "pipeline/core/version.h"

namespace msk::stage {

int MainWithApp(int argc, char** argv, const StageInfo& info,
                const std::function<void(CLI::App&)>& declare,
                const std::function<void(CLI::App&)>& run) {
  CLI::App app(info.description, info.name);
  app.set_version_flag("--version", info.name + " " + VersionString());
  app.option_defaults()->always_capture_default();
  try {
    declare(app);
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0 in CLI11.
    const int code = app.exit(e);
    return code == 0 ? 0 : static_cast<int>(ExitCode::kBadInput);
  } catch (const Error& e) {
    std::cerr << info.name << ": error: " << e.what() << "\n";
    return static_cast<int>(e.exit_code());
  }
  try {
    run(app);
    return 0;
  } catch (const Error& e) {
    std::cerr << info.name << ": error: " << e.what() << "\n";
    return static_cast<int>(e.exit_code());
  } catch (const std::bad_alloc&) {
    std::cerr << info.name << ": error: out of memory\n";
    return static_cast<int>(ExitCode::kInternal);
  } catch (const std::exception& e) {
    std::cerr << info.name << ": internal error: " << e.what() << "\n";
    return static_cast<int>(ExitCode::kInternal);
  }
}

int Main(int argc, char** argv, const StageInfo& info,
         const std::function<void(CLI::App&)>& declare, const std::function<void()>& run) {
  return MainWithApp(argc, argv, info, declare, [&](CLI::App&) { run(); });
}

}  // namespace msk::stage
