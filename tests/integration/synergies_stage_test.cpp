// msk-synergies end to end on planted data: activations whose intensities
// follow the sign of each basic movement's acceleration must give back the
// planted synergies, positive direction first (docs/method.md §4), and W_C (Eq. 29).
// Bad inputs: exit 2, a message naming file and field, no output file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "pipeline/io/artefact_reader.h"
#include "pipeline/io/artefact_writer.h"
#include "pipeline/io/hdf5_store.h"
#include "pipeline/synergy/hungarian.h"
#include "tests/common/ci_upstream.h"
#include "tests/common/run_tool.h"
#include "tests/common/synthetic_artefact.h"
#include "tests/common/temp_dir.h"

namespace msk {
namespace {

using testing::kCi;

// ci.json with the paper's synergy rules (no activation floor, columns ordered by the
// acceleration correlation): what the planted data below is built for.
std::string PaperRulesCi(const testing::TempDir& dir) {
  nlohmann::json j = nlohmann::json::parse(testing::Slurp(kCi));
  j["synergies"]["activation_floor"] = nullptr;
  j["synergies"]["direction"] = "acceleration";
  const std::string path = dir / "ci-paper-rules.json";
  std::ofstream(path) << j.dump(2);
  return path;
}
constexpr int kSamples = 200;
constexpr double kDt = 0.01;

// Planted non-negative synergies: W[d] column 0 = positive direction.
Eigen::MatrixXd PlantedW(int dof) {
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(16, 2);
  const int pos[2][4] = {{10, 11, 13, 2}, {12, 14, 15, 8}};
  const int neg[2][4] = {{13, 14, 9, 7}, {10, 11, 15, 3}};
  for (int k = 0; k < 4; ++k) {
    W(pos[dof][k], 0) = 1.0 - 0.2 * k;
    W(neg[dof][k], 1) = 0.9 - 0.15 * k;
  }
  return W;
}

double Theta(int k) { return 0.17 * std::sin(2 * M_PI * k * kDt / (kSamples * kDt)); }

void WriteInputs(const testing::TempDir& dir, const std::function<void(io::ArtefactWriter&)>& tamper = {}) {
  const char* dofs[2] = {"theta_x", "theta_y"};
  Eigen::VectorXd t(kSamples);
  for (int k = 0; k < kSamples; ++k) t(k) = k * kDt;
  Provenance p;
  p.tool = "test";
  io::ArtefactWriter mv("movements", dir / "movements.h5", p);
  testing::FillArtefact(mv, kSamples);
  for (int d = 0; d < 2; ++d) {
    Eigen::MatrixXd pose = Eigen::MatrixXd::Zero(kSamples, 6);
    for (int k = 0; k < kSamples; ++k) pose(k, 3 + d) = Theta(k);
    mv.PutVector(std::string("/movements/") + dofs[d] + "/t", t);
    mv.PutMatrix(std::string("/movements/") + dofs[d] + "/pose_target", pose);
  }
  mv.Commit();
  // Like msk-cmc's, the activations record the movements they were computed for.
  p.inputs = {DescribeInput("movements", dir / "movements.h5")};
  io::ArtefactWriter act("activations", dir / "activations.h5", p);
  testing::FillArtefact(act, kSamples);
  std::vector<std::string> names;
  for (int i = 0; i < 16; ++i) names.push_back("M" + std::to_string(i));
  act.PutStrings("/muscle_names", names);
  for (int d = 0; d < 2; ++d) {
    const std::string g = std::string("/movements/") + dofs[d];
    Eigen::MatrixXd H(2, kSamples);
    for (int k = 0; k < kSamples; ++k) {
      const double acc = -std::sin(2 * M_PI * k / kSamples);  // sign of θ''
      H(0, k) = std::max(0.0, acc);
      H(1, k) = std::max(0.0, -acc);
    }
    act.PutVector(g + "/t", t);
    Eigen::MatrixXd A = (PlantedW(d) * H).array() * 0.5 + 0.01;
    act.PutMatrix(g + "/A", A);
  }
  if (tamper) tamper(act);
  act.Commit();
}

TEST(SynergiesStage, RecoversPlantedSynergiesPositiveDirectionFirst) {
  testing::TempDir dir;
  WriteInputs(dir);
  auto r = testing::RunTool("msk-synergies",
                            {"--experiment", PaperRulesCi(dir), "--in", dir / "activations.h5", dir / "movements.h5", "--out",
                             dir / "synergies.h5", "--quiet", "--threads", "2"},
                            dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  io::ArtefactReader s(dir / "synergies.h5", "synergies");
  const char* dofs[2] = {"theta_x", "theta_y"};
  for (int d = 0; d < 2; ++d) {
    const Eigen::MatrixXd W = s.Matrix(std::string("/W_") + dofs[d]);
    const Eigen::MatrixXd planted = PlantedW(d);
    // Column order is by direction, not by matching: check it directly.
    for (int c = 0; c < 2; ++c)
      EXPECT_GT(CosineSimilarity(W.col(c), planted.col(c)), 0.95) << dofs[d] << " column " << c;
    EXPECT_GT(s.Vector("/vaf")(d), 0.98);
    const Eigen::MatrixXd WC = s.Matrix("/W_C");
    const Eigen::VectorXd expect = W.col(0) / W.col(0).squaredNorm() - W.col(1) / W.col(1).squaredNorm();
    EXPECT_LT((WC.col(d) - expect).norm(), 1e-12);
  }
  // Up to date: a second run does nothing and says so.
  auto again = testing::RunTool("msk-synergies",
                                {"--experiment", PaperRulesCi(dir), "--in", dir / "activations.h5", dir / "movements.h5", "--out",
                                 dir / "synergies.h5", "--quiet"},
                                dir.path());
  EXPECT_EQ(again.exit_code, 0);
  EXPECT_NE(again.err.find("up to date"), std::string::npos) << again.err;
}

TEST(SynergiesStage, SameSeedSameBytesAtOneAndTwoThreads) {
  testing::TempDir dir;
  WriteInputs(dir);
  for (const char* threads : {"1", "2"})
    ASSERT_EQ(testing::RunTool("msk-synergies",
                               {"--experiment", PaperRulesCi(dir), "--in", dir / "activations.h5", dir / "movements.h5", "--out",
                                dir / (std::string("s") + threads + ".h5"), "--quiet", "--threads", threads},
                               dir.path())
                  .exit_code,
              0);
  const io::ArtefactTree a = io::LoadHdf5(dir / "s1.h5"), b = io::LoadHdf5(dir / "s2.h5");
  for (const auto& [path, d] : a.datasets()) EXPECT_EQ(d.f64, b.find(path)->f64) << path;
}

struct BadSynergiesCase {
  std::string name;
  std::function<std::vector<std::string>(const testing::TempDir&)> args;
  std::string message;
};
void PrintTo(const BadSynergiesCase& c, std::ostream* os) { *os << c.name; }
class SynergiesStageRejects : public ::testing::TestWithParam<BadSynergiesCase> {};

TEST_P(SynergiesStageRejects, Exit2NoOutput) {
  testing::TempDir dir;
  WriteInputs(dir);
  std::vector<std::string> args = GetParam().args(dir);
  args.push_back("--out");
  args.push_back(dir / "out.h5");
  auto r = testing::RunTool("msk-synergies", args, dir.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.h5"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out.h5.partial"));
}

std::string WriteMatrix(const testing::TempDir& dir, const Eigen::MatrixXd& m) {
  io::ArtefactTree t;
  io::Dataset d;
  d.dims = {static_cast<std::uint64_t>(m.rows()), static_cast<std::uint64_t>(m.cols())};
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) d.f64.push_back(m(i, j));
  t.put("/emg/envelopes", d);
  io::SaveHdf5(t, dir / "emg.h5");
  return dir / "emg.h5:/emg/envelopes";
}

const BadSynergiesCase kBad[] = {
    {"MissingMovements", [](const testing::TempDir& d) -> std::vector<std::string> {
       return {"--experiment", kCi, "--in", d / "activations.h5"}; }, "a movements.h5"},
    {"WrongKind", [](const testing::TempDir& d) -> std::vector<std::string> {
       return {"--experiment", kCi, "--in", d / "movements.h5", d / "movements.h5"}; }, "two msk.movements inputs"},
    {"MissingFile", [](const testing::TempDir& d) -> std::vector<std::string> {
       return {"--experiment", kCi, "--in", d / "nope.h5"}; }, "nope.h5"},
    {"PipelineFlagsMixed", [](const testing::TempDir& d) -> std::vector<std::string> {
       return {"--experiment", kCi, "--in", d / "activations.h5", d / "movements.h5", "--rank", "3"}; }, "--rank"},
    {"MatrixNegative", [](const testing::TempDir& d) -> std::vector<std::string> {
       Eigen::MatrixXd m = Eigen::MatrixXd::Constant(8, 50, 0.5);
       m(3, 17) = -0.1;
       return {"--in-matrix", WriteMatrix(d, m), "--rank", "2"}; }, "A(3,17)"},
    {"MatrixNaN", [](const testing::TempDir& d) -> std::vector<std::string> {
       Eigen::MatrixXd m = Eigen::MatrixXd::Constant(8, 50, 0.5);
       m(1, 2) = std::nan("");
       return {"--in-matrix", WriteMatrix(d, m), "--rank", "2"}; }, "/emg/envelopes"},
    {"RankTooLarge", [](const testing::TempDir& d) -> std::vector<std::string> {
       return {"--in-matrix", WriteMatrix(d, Eigen::MatrixXd::Constant(8, 50, 0.5)), "--rank", "9"}; }, "rank"},
    {"SparsenessOutOfRange", [](const testing::TempDir& d) -> std::vector<std::string> {
       return {"--in-matrix", WriteMatrix(d, Eigen::MatrixXd::Constant(8, 50, 0.5)), "--rank", "2",
               "--sparseness", "1.0"}; }, "sparseness"},
    {"EmptyMatrix", [](const testing::TempDir& d) -> std::vector<std::string> {
       return {"--in-matrix", WriteMatrix(d, Eigen::MatrixXd(0, 5)), "--rank", "1"}; }, "is empty"},
    {"NoSuchDataset", [](const testing::TempDir& d) -> std::vector<std::string> {
       WriteMatrix(d, Eigen::MatrixXd::Constant(4, 4, 1.0));
       return {"--in-matrix", d / "emg.h5:/emg/nothing", "--rank", "1"}; }, "no such dataset"},
    {"BadSweep", [](const testing::TempDir& d) -> std::vector<std::string> {
       return {"--in-matrix", WriteMatrix(d, Eigen::MatrixXd::Constant(8, 50, 0.5)), "--rank-sweep", "3..1"}; },
     "--rank-sweep"},
};
INSTANTIATE_TEST_SUITE_P(Cases, SynergiesStageRejects, ::testing::ValuesIn(kBad),
                         [](const auto& info) { return info.param.name; });

TEST(SynergiesStage, ExternalMatrixWithRankSweep) {
  testing::TempDir dir;
  // Planted rank 3, 12 channels.
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(12, 3), H(3, 300);
  for (int i = 0; i < 12; ++i) W(i, i % 3) = 1.0 + 0.1 * i;
  for (int k = 0; k < 300; ++k)
    for (int j = 0; j < 3; ++j) H(j, k) = 1.0 + std::sin(0.05 * k * (j + 1) + j);
  const std::string src = WriteMatrix(dir, W * H);
  auto r = testing::RunTool("msk-synergies", {"--in-matrix", src, "--rank-sweep", "1..4", "--rank", "3", "--out",
                                              dir / "nmf.h5", "--quiet"},
                            dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  io::ArtefactReader n(dir / "nmf.h5", "nmf");
  EXPECT_GT(n.Scalar("/vaf"), 0.999);
  EXPECT_EQ(n.Ints("/rank_sweep/ranks"), (std::vector<std::int64_t>{1, 2, 3, 4}));
  const Eigen::VectorXd vaf = n.Vector("/rank_sweep/vaf");
  EXPECT_LT(vaf(1), vaf(2));
  EXPECT_GT(vaf(2), 0.999);
  EXPECT_GT(MatchSynergies(W, n.Matrix("/W")).min_cosine, 0.99);
}

}  // namespace
}  // namespace msk
