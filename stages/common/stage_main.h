// The shared `main` of every msk executable (docs/design.md §5): CLI11 parsing,
// --help/--version, and the mapping of typed errors to exit codes
//   0 done, 2 bad input or usage, 3 numerical failure, 1 internal error.
// The message goes to stderr as "<tool>: error: <message>". A stage's own main
// only declares its flags and calls one library function.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace msk::stage {

struct StageInfo {
  std::string name;         // e.g. "msk-inspect"
  std::string description;  // one line for --help
};

// Runs `run` after parsing; returns the process exit code. `declare` adds the
// stage's flags (and subcommands) to the app.
int Main(int argc, char** argv, const StageInfo& info,
         const std::function<void(CLI::App&)>& declare, const std::function<void()>& run);

// Same, but `run` receives the parsed app (for subcommand dispatch).
int MainWithApp(int argc, char** argv, const StageInfo& info,
                const std::function<void(CLI::App&)>& declare,
                const std::function<void(CLI::App&)>& run);

}  // namespace msk::stage
