// The Makefile's cache (docs/design.md §1): after a run nothing is stale, and editing only
// the ILC gains of the experiment makes only the trials and the report stale. Asked of make
// itself with `make -q` (exit 0: up to date, 1: would remake) on an OUT whose artefacts are
// stand-in files written in pipeline order: make decides from timestamps and the section
// stamps alone, so no stage has to run. The stamps are refreshed by make (they are what
// turns an edit of the experiment into stale targets). The speed goal of a warm `make demo`
// (< 1 s) is a benchmark: bench/warm_demo.sh.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "tests/common/ci_upstream.h"
#include "tests/common/edited_experiment.h"
#include "tests/common/run_tool.h"
#include "tests/common/temp_dir.h"

namespace msk {
namespace {

namespace fs = std::filesystem;

using testing::kCi;

class MakeCache : public ::testing::Test {
 protected:
  void SetUp() override {
    experiment_ = dir_ / "experiment.json";
    fs::copy_file(kCi, experiment_);
    out_ = dir_ / "out";
    // (The parsed document must outlive the loop: a range-for over a member of a temporary
    // dangles, and then no condition was read.)
    const nlohmann::json ci = nlohmann::json::parse(testing::Slurp(kCi));
    for (const auto& c : ci.at("conditions")) conditions_.push_back(c.get<std::string>());
    ASSERT_FALSE(conditions_.empty());
  }
  // make with this OUT and EXPERIMENT and the test's own build directory; exit status.
  int Make(const std::string& flags, const std::vector<std::string>& goals) const {
    std::string cmd = "make --no-print-directory -C " + testing::ShellQuote(MSK_SOURCE_DIR) + " " + flags +
                      " BUILD=" + testing::ShellQuote(fs::path(MSK_BIN_DIR).parent_path().string()) +
                      " OUT=" + testing::ShellQuote(out_) + " EXPERIMENT=" + testing::ShellQuote(experiment_);
    for (const std::string& g : goals) cmd += " " + testing::ShellQuote(g);
    cmd += " >" + testing::ShellQuote(dir_ / "make.log") + " 2>&1";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  }
  std::vector<std::string> Stamps() const {
    std::vector<std::string> out;
    for (const char* s : {"movements", "cmc", "synergies", "trials", "report"}) out.push_back(out_ + "/.config/" + s + ".json");
    return out;
  }
  std::vector<std::string> Artefacts() const {
    std::vector<std::string> out = {out_ + "/movements.h5", out_ + "/activations.h5", out_ + "/synergies.h5"};
    for (const std::string& c : conditions_) out.push_back(out_ + "/trials/" + c + ".h5");
    out.push_back(out_ + "/report/index.html");
    return out;
  }
  // Stand-ins for a finished run, each written after its inputs (make compares timestamps).
  void WriteArtefactsInOrder() const {
    for (const std::string& f : Artefacts()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      fs::create_directories(fs::path(f).parent_path());
      std::ofstream(f) << "stand-in";
    }
  }
  bool Stale(const std::string& target) const { return Make("-q", {target}) != 0; }

  testing::TempDir dir_;
  std::string experiment_, out_;
  std::vector<std::string> conditions_;
};

TEST_F(MakeCache, AFinishedRunLeavesNothingToDo) {
  ASSERT_EQ(Make("", Stamps()), 0) << testing::Slurp(dir_ / "make.log");
  WriteArtefactsInOrder();
  for (const std::string& f : Artefacts()) EXPECT_FALSE(Stale(f)) << f << ": " << testing::Slurp(dir_ / "make.log");
  // Refreshing the stamps of an unchanged experiment changes nothing either.
  ASSERT_EQ(Make("", Stamps()), 0);
  for (const std::string& f : Artefacts()) EXPECT_FALSE(Stale(f)) << f;
}

TEST_F(MakeCache, EditingOnlyTheIlcGainsMakesOnlyTrialsAndReportStale) {
  ASSERT_EQ(Make("", Stamps()), 0) << testing::Slurp(dir_ / "make.log");
  WriteArtefactsInOrder();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  testing::EditedJson(experiment_, experiment_, [](nlohmann::json& j) {
    j["gains"]["high-precision"]["settle"]["K_ff"] = j["gains"]["high-precision"]["settle"]["K_ff"].get<double>() * 1.5;
  });
  ASSERT_EQ(Make("", Stamps()), 0) << testing::Slurp(dir_ / "make.log");
  EXPECT_FALSE(Stale(out_ + "/movements.h5"));
  EXPECT_FALSE(Stale(out_ + "/activations.h5"));
  EXPECT_FALSE(Stale(out_ + "/synergies.h5"));
  for (const std::string& c : conditions_) EXPECT_TRUE(Stale(out_ + "/trials/" + c + ".h5")) << c;
  EXPECT_TRUE(Stale(out_ + "/report/index.html"));
}

TEST_F(MakeCache, EditingTheCmcSectionMakesCmcAndEverythingAfterItStale) {
  // The oracle's other side: a CMC edit must not be missed by the same stamps.
  ASSERT_EQ(Make("", Stamps()), 0) << testing::Slurp(dir_ / "make.log");
  WriteArtefactsInOrder();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  testing::EditedJson(experiment_, experiment_, [](nlohmann::json& j) { j["cmc"]["kp"] = 90.0; });
  ASSERT_EQ(Make("", Stamps()), 0) << testing::Slurp(dir_ / "make.log");
  EXPECT_FALSE(Stale(out_ + "/movements.h5"));
  EXPECT_TRUE(Stale(out_ + "/activations.h5"));
  EXPECT_TRUE(Stale(out_ + "/synergies.h5"));
  EXPECT_TRUE(Stale(out_ + "/report/index.html"));
}

}  // namespace
}  // namespace msk
