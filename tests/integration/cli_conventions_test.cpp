// Every msk executable in build/bin answers --help and --version with exit 0,
// and a usage error (unknown flag) with exit 2 (docs/design.md §5).
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/common/run_tool.h"
#include "tests/common/temp_dir.h"

namespace msk {
namespace {

std::vector<std::string> Executables() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(MSK_BIN_DIR)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("msk-", 0) == 0) out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(CliConventions, EveryStageExists) {
  const auto exes = Executables();
  for (const char* stage : {"msk-inspect", "msk-model", "msk-movements", "msk-cmc", "msk-synergies"})
    EXPECT_NE(std::find(exes.begin(), exes.end(), stage), exes.end()) << stage;
}

TEST(CliConventions, HelpVersionAndUsageErrors) {
  testing::TempDir dir;
  for (const auto& exe : Executables()) {
    const auto help = testing::RunTool(exe, {"--help"}, dir.path());
    EXPECT_EQ(help.exit_code, 0) << exe << ": " << help.err;
    EXPECT_NE(help.out.find("--help"), std::string::npos) << exe;
    const auto version = testing::RunTool(exe, {"--version"}, dir.path());
    EXPECT_EQ(version.exit_code, 0) << exe;
    EXPECT_NE(version.out.find(exe + " msk "), std::string::npos) << exe << ": " << version.out;
    const auto bad = testing::RunTool(exe, {"--no-such-flag"}, dir.path());
    EXPECT_EQ(bad.exit_code, 2) << exe << ": " << bad.err;
  }
}

}  // namespace
}  // namespace msk
