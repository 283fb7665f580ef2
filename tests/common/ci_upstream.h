// The upstream stages of the pipeline (movements → CMC → synergies) on an experiment,
// through the real executables, into `dir`: the fixture of the tests of later stages.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "tests/common/run_tool.h"
#include "tests/common/temp_dir.h"

namespace msk::testing {

inline void RunUpstreamStages(const std::string& model, const std::string& experiment, const std::string& d) {
  auto mv = RunTool("msk-movements", {"--model", model, "--experiment", experiment, "--out", d + "/movements.h5", "--quiet"}, d);
  ASSERT_EQ(mv.exit_code, 0) << mv.err;
  auto cmc = RunTool("msk-cmc", {"--model", model, "--experiment", experiment, "--in", d + "/movements.h5", "--out",
                                 d + "/activations.h5", "--threads", "2", "--quiet"}, d);
  ASSERT_EQ(cmc.exit_code, 0) << cmc.err;
  auto syn = RunTool("msk-synergies", {"--model", model, "--experiment", experiment, "--in", d + "/activations.h5",
                                       d + "/movements.h5", "--out", d + "/synergies.h5", "--quiet"}, d);
  ASSERT_EQ(syn.exit_code, 0) << syn.err;
}

inline const std::string& CiModel() {
  static const std::string path = std::string(MSK_SOURCE_DIR) + "/datasets/models/arm16.json";
  return path;
}
inline const std::string& CiExperiment() {
  static const std::string path = std::string(MSK_SOURCE_DIR) + "/datasets/experiments/ci.json";
  return path;
}
// The short names of the tests' own tables; each test file says `using testing::kModel;`.
inline const std::string& kModel = CiModel();
inline const std::string& kCi = CiExperiment();

// A suite whose tests share one run of the upstream stages on ci.json in a scratch folder
// (once per test process: ctest runs each test in a process of its own).
class CiUpstreamSuite : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    RunUpstreamStages(CiModel(), CiExperiment(), dir_->path());
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string File(const std::string& name) { return dir_->path() + "/" + name; }
  static inline TempDir* dir_ = nullptr;
};

}  // namespace msk::testing
