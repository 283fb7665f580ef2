// Every stage re-run on its stored input from datasets/reference/ci/ (made from
// datasets/experiments/ci.json by `make reference`) and compared with its stored output,
// dataset by dataset, within the tolerances of datasets/reference/ci/tolerances.json
// (tests/common/compare_artefacts.h). Synergies are compared after optimal matching of each
// DoF's synergies (Hungarian on cosine similarity), so a mere reordering is not a change.
// The report is compared through summary.json (numbers within "report:" tolerances, the rest
// equal, wall times left out). A failure here means the results changed: find out why; only
// a deliberate, explained change justifies `make reference` (datasets/reference/README.md).
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "pipeline/synergy/hungarian.h"
#include "tests/common/ci_upstream.h"
#include "tests/common/compare_artefacts.h"
#include "tests/common/run_tool.h"
#include "tests/common/temp_dir.h"

namespace msk {
namespace {

namespace fs = std::filesystem;

using testing::kModel;
using testing::kCi;
const std::string kRef = std::string(MSK_SOURCE_DIR) + "/datasets/reference/ci";

const testing::Tolerances& Tol() {
  static const testing::Tolerances t(kRef + "/tolerances.json");
  return t;
}

// Runs a stage with the standard flags plus `args`, expecting success.
void RunStage(const std::string& stage, std::vector<std::string> args, const testing::TempDir& dir) {
  std::vector<std::string> all = {"--model", kModel, "--experiment", kCi, "--threads", "2", "--quiet"};
  all.insert(all.end(), args.begin(), args.end());
  const auto r = testing::RunTool(stage, all, dir.path());
  ASSERT_EQ(r.exit_code, 0) << stage << ": " << r.err;
}

void Compare(const std::string& fresh, const std::string& stored, const std::string& kind) {
  testing::ExpectWithinTolerances(io::LoadHdf5(fresh), io::LoadHdf5(stored), kind, Tol());
}

TEST(ReferenceDatasets, MovementsFromTheModelAndExperiment) {
  testing::TempDir dir;
  RunStage("msk-movements", {"--out", dir / "movements.h5"}, dir);
  Compare(dir / "movements.h5", kRef + "/movements.h5", "movements");
}

TEST(ReferenceDatasets, CmcFromTheStoredMovements) {
  testing::TempDir dir;
  RunStage("msk-cmc", {"--in", kRef + "/movements.h5", "--out", dir / "activations.h5"}, dir);
  Compare(dir / "activations.h5", kRef + "/activations.h5", "activations");
}

// The fresh synergies with each DoF's columns put in the order of the stored ones.
io::ArtefactTree MatchedToReference(io::ArtefactTree fresh, const io::ArtefactTree& stored) {
  for (const std::string dof : {"theta_x", "theta_y"}) {
    const std::string g = "/dof/" + dof;
    const auto matrix = [](const io::Dataset& d) {
      Eigen::MatrixXd m(static_cast<Eigen::Index>(d.dims[0]), static_cast<Eigen::Index>(d.dims[1]));
      for (Eigen::Index i = 0; i < m.rows(); ++i)
        for (Eigen::Index j = 0; j < m.cols(); ++j) m(i, j) = d.f64[static_cast<size_t>(i * m.cols() + j)];
      return m;
    };
    const SynergyMatch match = MatchSynergies(matrix(*stored.find(g + "/W")), matrix(*fresh.find(g + "/W")));
    const std::vector<int>& from = match.column_of;  // stored column i ↔ fresh column from[i]
    // Columns of the W matrices, rows of H, entries of the per-synergy sparseness.
    for (const std::string& path : {g + "/W", "/W_" + dof}) {
      io::Dataset d = *fresh.find(path);
      const io::Dataset src = d;
      const size_t rows = d.dims[0], cols = d.dims[1];
      for (size_t i = 0; i < rows; ++i)
        for (size_t j = 0; j < cols; ++j) d.f64[i * cols + j] = src.f64[i * cols + static_cast<size_t>(from[j])];
      fresh.put(path, d);
    }
    {
      io::Dataset d = *fresh.find(g + "/H");
      const io::Dataset src = d;
      const size_t cols = d.dims[1];
      for (size_t i = 0; i < d.dims[0]; ++i)
        for (size_t j = 0; j < cols; ++j) d.f64[i * cols + j] = src.f64[static_cast<size_t>(from[i]) * cols + j];
      fresh.put(g + "/H", d);
    }
    for (const std::string& path : {g + "/sparseness"}) {  // one entry per synergy
      io::Dataset d = *fresh.find(path);
      const io::Dataset src = d;
      for (size_t i = 0; i < d.f64.size(); ++i) d.f64[i] = src.f64[static_cast<size_t>(from[i])];
      fresh.put(path, d);
    }
  }
  return fresh;
}

TEST(ReferenceDatasets, SynergiesFromTheStoredActivationsAfterOptimalMatching) {
  testing::TempDir dir;
  RunStage("msk-synergies",
           {"--in", kRef + "/activations.h5", kRef + "/movements.h5", "--out", dir / "synergies.h5"}, dir);
  const io::ArtefactTree stored = io::LoadHdf5(kRef + "/synergies.h5");
  testing::ExpectWithinTolerances(MatchedToReference(io::LoadHdf5(dir / "synergies.h5"), stored), stored,
                                  "synergies", Tol());
}

std::vector<std::string> StoredConditions() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(kRef + "/trials")) out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ReferenceDatasets, TrialsFromTheStoredSynergiesForEveryStoredCondition) {
  const std::vector<std::string> conditions = StoredConditions();
  ASSERT_FALSE(conditions.empty()) << kRef << "/trials holds no condition";
  testing::TempDir dir;
  for (const std::string& c : conditions) {
    RunStage("msk-trials",
             {"--condition", c, "--in", kRef + "/synergies.h5", kRef + "/activations.h5", "--out", dir / (c + ".h5")},
             dir);
    Compare(dir / (c + ".h5"), kRef + "/trials/" + c + ".h5", "trials");
  }
}

// Numbers within the "report:/<json pointer>" tolerances; everything else equal.
void ExpectSameSummary(const nlohmann::json& fresh, const nlohmann::json& stored, const std::string& pointer) {
  if (stored.is_number() && fresh.is_number()) {
    const testing::Tolerance tol = Tol().For("report:" + pointer);
    EXPECT_LE(std::abs(fresh.get<double>() - stored.get<double>()), tol.max) << "summary.json " << pointer;
    return;
  }
  ASSERT_EQ(fresh.type(), stored.type()) << "summary.json " << pointer;
  if (stored.is_object()) {
    for (auto it = stored.begin(); it != stored.end(); ++it) {
      if (it.key() == "timing_s") continue;  // wall times
      ASSERT_TRUE(fresh.contains(it.key())) << "summary.json " << pointer << "/" << it.key() << " is gone";
      ExpectSameSummary(fresh[it.key()], it.value(), pointer + "/" + it.key());
    }
    for (auto it = fresh.begin(); it != fresh.end(); ++it)
      EXPECT_TRUE(stored.contains(it.key())) << "summary.json " << pointer << "/" << it.key() << " is new";
  } else if (stored.is_array()) {
    ASSERT_EQ(fresh.size(), stored.size()) << "summary.json " << pointer;
    for (size_t k = 0; k < stored.size(); ++k) ExpectSameSummary(fresh[k], stored[k], pointer + "/" + std::to_string(k));
  } else {
    EXPECT_EQ(fresh, stored) << "summary.json " << pointer;
  }
}

TEST(ReferenceDatasets, ReportSummaryFromTheStoredArtefacts) {
  testing::TempDir dir;
  std::vector<std::string> args = {"--in", kRef + "/movements.h5", kRef + "/activations.h5", kRef + "/synergies.h5"};
  for (const std::string& c : StoredConditions()) args.push_back(kRef + "/trials/" + c + ".h5");
  args.insert(args.end(), {"--out", dir / "report"});
  RunStage("msk-report", args, dir);
  ExpectSameSummary(nlohmann::json::parse(testing::Slurp(dir / "report/summary.json")),
                    nlohmann::json::parse(testing::Slurp(kRef + "/summary.json")), "");
}

}  // namespace
}  // namespace msk
