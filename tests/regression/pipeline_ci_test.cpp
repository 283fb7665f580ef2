// The pipeline on datasets/experiments/ci.json, stage after stage through the
// real executables, checked against (1) the acceptance criteria of the issues
// (CMC tracking, reserves, activation range; synergy VAF and sparseness) and
// (2) golden figures with tolerances in datasets/reference/ci_regression.json,
// so an unintended change of the numbers shows up here.
// Refresh the golden file deliberately with:
//   MSK_UPDATE_GOLDEN=1 build/tests/regression --gtest_filter='PipelineCi.*'
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "pipeline/core/units.h"
#include "pipeline/io/artefact_reader.h"
#include "tests/common/ci_upstream.h"
#include "tests/common/run_tool.h"
#include "tests/common/temp_dir.h"

namespace msk {
namespace {

using testing::kModel;
using testing::kCi;
const std::string kGolden = std::string(MSK_SOURCE_DIR) + "/datasets/reference/ci_regression.json";
const char* const kMovements[] = {"approach", "theta_x", "theta_y"};

class PipelineCi : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir;
    const std::string d = dir_->path();
    testing::RunUpstreamStages(kModel, kCi, d);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string File(const std::string& name) { return dir_->path() + "/" + name; }
  static testing::TempDir* dir_;
};
testing::TempDir* PipelineCi::dir_ = nullptr;

TEST_F(PipelineCi, CmcMeetsTheTrackingReserveAndRangeCriteria) {
  io::ArtefactReader a(File("activations.h5"), "activations");
  for (const char* m : kMovements) {
    const std::string g = std::string("/movements/") + m;
    const Eigen::MatrixXd err = a.Matrix(g + "/tracking_error");
    const Eigen::MatrixXd reserve = a.Matrix(g + "/reserve_torque");
    const Eigen::MatrixXd net = a.Matrix(g + "/net_torque");
    // A locked coordinate's "reserve" is its lock (docs/cmc.md §2): no criterion on it.
    const std::vector<std::string> locked = a.JsonAttribute(g, "summary")["locked_coordinates"];
    const std::vector<std::string> coords = a.Strings("/coordinate_names");
    for (int j = 0; j < 5; ++j) {
      const bool is_locked = std::find(locked.begin(), locked.end(), coords[static_cast<size_t>(j)]) != locked.end();
      const double rms = std::sqrt(err.col(j).squaredNorm() / static_cast<double>(err.rows()));
      EXPECT_LE(rms, 0.5 * kRadPerDeg) << m << " dof " << j;
      EXPECT_LE(err.col(j).cwiseAbs().maxCoeff(), 1.5 * kRadPerDeg) << m << " dof " << j;
      if (!is_locked) {
        EXPECT_LE(reserve.col(j).cwiseAbs().maxCoeff(), 0.1 * net.col(j).cwiseAbs().maxCoeff()) << m << " dof " << j;
      }
    }
    const Eigen::MatrixXd A = a.Matrix(g + "/A");
    EXPECT_GE(A.minCoeff(), 0.01) << m;
    EXPECT_LE(A.maxCoeff(), 1.0) << m;
  }
}

TEST_F(PipelineCi, SynergiesExplainTheActivationsAndMeetTheSparseness) {
  io::ArtefactReader s(File("synergies.h5"), "synergies");
  const Eigen::VectorXd vaf = s.Vector("/vaf");
  EXPECT_GE(vaf(0), 0.90);
  EXPECT_GE(vaf(1), 0.90);
  const double target = s.config()["experiment"]["/synergies"]["sparseness"].get<double>();
  for (const char* dof : {"theta_x", "theta_y"}) {
    const Eigen::VectorXd sp = s.Vector(std::string("/dof/") + dof + "/sparseness");
    for (Eigen::Index k = 0; k < sp.size(); ++k) EXPECT_NEAR(sp(k), target, 1e-6) << dof;
    const Eigen::VectorXd history = s.Vector(std::string("/dof/") + dof + "/objective_history");
    for (Eigen::Index k = 1; k < history.size(); ++k) EXPECT_LE(history(k), history(k - 1)) << dof << " iteration " << k;
  }
  EXPECT_EQ(s.Matrix("/W_C").rows(), 16);
  EXPECT_EQ(s.Matrix("/W_C").cols(), 2);
}

// Golden figures: what the ci pipeline produced when the golden file was
// last refreshed, with the tolerance each may move by.
nlohmann::json Figures(const std::string& activations, const std::string& synergies) {
  io::ArtefactReader a(activations, "activations");
  io::ArtefactReader s(synergies, "synergies");
  nlohmann::json f;
  for (const char* m : kMovements) {
    const Eigen::MatrixXd err = a.Matrix(std::string("/movements/") + m + "/tracking_error");
    const Eigen::MatrixXd A = a.Matrix(std::string("/movements/") + m + "/A");
    double worst_rms = 0;
    for (int j = 0; j < 5; ++j) worst_rms = std::max(worst_rms, std::sqrt(err.col(j).squaredNorm() / static_cast<double>(err.rows())));
    f[std::string(m) + "_worst_tracking_rms_deg"] = worst_rms / kRadPerDeg;
    f[std::string(m) + "_mean_activation"] = A.mean();
    f[std::string(m) + "_max_activation"] = A.maxCoeff();
  }
  f["vaf_theta_x"] = s.Vector("/vaf")(0);
  f["vaf_theta_y"] = s.Vector("/vaf")(1);
  return f;
}

TEST_F(PipelineCi, FiguresMatchTheGoldenFileWithinTolerance) {
  const nlohmann::json now = Figures(File("activations.h5"), File("synergies.h5"));
  if (std::getenv("MSK_UPDATE_GOLDEN")) {
    nlohmann::json golden;
    golden["$comment"] = "ci pipeline figures (tests/regression/pipeline_ci_test.cpp); refresh with MSK_UPDATE_GOLDEN=1";
    for (auto it = now.begin(); it != now.end(); ++it) {
      const double v = it.value();
      // Tolerances: 0.05 deg on tracking, 0.01 on activations and VAF.
      const double tol = it.key().find("deg") != std::string::npos ? 0.05 : 0.01;
      golden["figures"][it.key()] = {{"value", v}, {"tolerance", tol}};
    }
    std::ofstream(kGolden) << golden.dump(2) << "\n";
    GTEST_SKIP() << "golden file rewritten: " << kGolden;
  }
  std::ifstream in(kGolden);
  ASSERT_TRUE(in) << kGolden << " missing; create it with MSK_UPDATE_GOLDEN=1";
  const nlohmann::json golden = nlohmann::json::parse(in);
  for (auto it = golden["figures"].begin(); it != golden["figures"].end(); ++it) {
    ASSERT_TRUE(now.contains(it.key())) << it.key();
    EXPECT_NEAR(now[it.key()].get<double>(), it.value()["value"].get<double>(), it.value()["tolerance"].get<double>())
        << it.key();
  }
}

}  // namespace
}  // namespace msk
