#include "stages/msk-synergies/synergy_stage.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "pipeline/core/error.h"
#include "pipeline/core/experiment.h"
#include "pipeline/core/provenance.h"
#include "pipeline/io/artefact_reader.h"
#include "pipeline/io/artefact_writer.h"
#include "pipeline/io/hdf5_store.h"
#include "pipeline/synergy/dof_synergies.h"
#include "pipeline/synergy/rank_sweep.h"

namespace msk::stage {
namespace {

const char* const kDofs[2] = {"theta_x", "theta_y"};
constexpr int kPoseColumn[2] = {3, 4};  // θx, θy columns of movements.h5 pose_target

NnmfOptions OptionsFrom(const Experiment& e, const PipelineSynergyRequest& r) {
  NnmfOptions o;
  o.rank = e.synergies.per_dof;
  o.sparseness_w = e.synergies.sparseness;
  o.restarts = e.synergies.restarts;
  o.max_iterations = e.synergies.max_iterations;
  o.tolerance = e.synergies.tolerance;
  o.window = e.synergies.window;
  o.seed = r.seed ? *r.seed : e.seed;
  o.threads = r.threads;
  o.validate();
  return o;
}

nlohmann::json OptionsJson(const NnmfOptions& o) {
  return {{"rank", o.rank},
          {"sparseness_w", o.sparseness_w ? nlohmann::json(*o.sparseness_w) : nlohmann::json(nullptr)},
          {"restarts", o.restarts},
          {"max_iterations", o.max_iterations},
          {"tolerance", o.tolerance},
          {"window", o.window},
          {"seed", o.seed}};
}

// Second central difference of the DoF's target angle at the movement's
// samples (one-sided at the ends); only its sign is used (Eq. 27-29 ordering).
Eigen::VectorXd TargetAcceleration(const Eigen::VectorXd& t, const Eigen::VectorXd& theta) {
  const Eigen::Index n = t.size();
  Eigen::VectorXd acc = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 1; k + 1 < n; ++k) {
    const double h0 = t(k) - t(k - 1), h1 = t(k + 1) - t(k);
    acc(k) = 2.0 * ((theta(k + 1) - theta(k)) / h1 - (theta(k) - theta(k - 1)) / h0) / (h0 + h1);
  }
  if (n >= 3) {
    acc(0) = acc(1);
    acc(n - 1) = acc(n - 2);
  }
  return acc;
}

// The acceleration at the activation samples (nearest movement sample in time).
Eigen::VectorXd AccelerationAt(const Eigen::VectorXd& t_act, const Eigen::VectorXd& t_mov,
                               const Eigen::VectorXd& acc_mov, const std::string& file, const std::string& dof) {
  Eigen::VectorXd out(t_act.size());
  const double span = t_mov(t_mov.size() - 1) - t_mov(0);
  const double h = t_mov.size() > 1 ? span / static_cast<double>(t_mov.size() - 1) : 1.0;
  for (Eigen::Index k = 0; k < t_act.size(); ++k) {
    if (t_act(k) < t_mov(0) - h || t_act(k) > t_mov(t_mov.size() - 1) + h)
      throw InputError(file, "/movements/" + dof + "/t",
                       "does not cover the activation samples (t = " + std::to_string(t_act(k)) + " s)");
    const auto i = static_cast<Eigen::Index>(std::lround((t_act(k) - t_mov(0)) / h));
    out(k) = acc_mov(std::clamp<Eigen::Index>(i, 0, t_mov.size() - 1));
  }
  return out;
}

struct Inputs {
  std::string activations, movements;
};

Inputs SortInputs(const std::vector<std::string>& files) {
  const auto sorted =
      io::SortInputsByKind(files, {"activations", "movements"}, {"msk-cmc", "msk-movements"}, "msk-synergies");
  return {sorted.at("activations"), sorted.at("movements")};
}

Provenance MakeProvenance(const PipelineSynergyRequest& r, const Inputs& in, const NnmfOptions& o,
                          const Experiment& e) {
  Provenance p;
  p.tool = "msk-synergies";
  p.inputs = {DescribeInput("activations", in.activations), DescribeInput("movements", in.movements)};
  for (auto& f : DescribeExperimentInputs("msk-synergies", r.experiment)) p.inputs.push_back(f);
  p.config = {{"experiment", StageConfig(e, "msk-synergies")}, {"nnmf", OptionsJson(o)}};
  p.seed = o.seed;
  return p;
}

}  // namespace

nlohmann::json PipelineSynergyConfig(const PipelineSynergyRequest& r) {
  const Experiment e = LoadExperiment(r.experiment);
  return {{"experiment", StageConfig(e, "msk-synergies")}, {"nnmf", OptionsJson(OptionsFrom(e, r))}};
}

std::string RunPipelineSynergies(const PipelineSynergyRequest& r, Progress& progress) {
  const Experiment e = LoadExperiment(r.experiment);
  const NnmfOptions options = OptionsFrom(e, r);
  const Inputs in = SortInputs(r.inputs);
  const io::ArtefactReader activations(in.activations, "activations");
  const io::ArtefactReader movements(in.movements, "movements");
  activations.RequireInput("movements", in.movements);  // the movements the activations were computed for
  if (!r.model.empty()) activations.RequireInput("model", r.model);
  const Provenance prov = MakeProvenance(r, in, options, e);
  if (!r.force && io::IsUpToDate(r.out, "synergies", prov)) return r.out + " is up to date (use --force to recompute)";

  Eigen::MatrixXd A[2];
  Eigen::VectorXd acc[2], effect[2];
  for (int d = 0; d < 2; ++d) {
    const std::string g = std::string("/movements/") + kDofs[d];
    A[d] = activations.Matrix(g + "/A");
    if (e.synergies.activation_floor) A[d] = (A[d].array() - *e.synergies.activation_floor).cwiseMax(0.0).matrix();
    if (e.synergies.direction == "effect") effect[d] = activations.Matrix(g + "/orientation_effect").row(d).transpose();
    const Eigen::VectorXd t_act = activations.Vector(g + "/t");
    const Eigen::VectorXd t_mov = movements.Vector(g + "/t");
    const Eigen::MatrixXd pose = movements.Matrix(g + "/pose_target");
    const Eigen::VectorXd acc_mov = TargetAcceleration(t_mov, pose.col(kPoseColumn[d]));
    acc[d] = AccelerationAt(t_act, t_mov, acc_mov, in.movements, kDofs[d]);
  }
  progress.Note("msk-synergies: sparse NNMF of theta_x and theta_y (" + std::to_string(options.restarts) +
                " restarts each, rank " + std::to_string(options.rank) + ")");
  const auto wall0 = std::chrono::steady_clock::now();
  ArmSynergies s;
  try {
    const bool by_effect = e.synergies.direction == "effect";
    s = ExtractArmSynergies(A[0], acc[0], A[1], acc[1], options, by_effect ? &effect[0] : nullptr,
                            by_effect ? &effect[1] : nullptr);
  } catch (const InputError& err) {
    // The library names the matrix entry; say which file it came from.
    throw InputError(in.activations, "/movements/*/A", err.what());
  }
  // VAF against the number of synergies (how l is usually chosen), ranks 1 .. 6 per DoF with
  // the chosen rank's options but at most 3 restarts: a figure for the report, not the
  // synergies the controller uses (all 10 restarts up to rank 8 took 25 s, ten times the rest).
  RankSweepResult by_rank[2];
  NnmfOptions sweep_options = options;
  sweep_options.restarts = std::min(options.restarts, 3);
  const int max_rank = std::min<int>(6, static_cast<int>(std::min(A[0].rows(), A[1].rows())));
  for (int d = 0; d < 2; ++d) by_rank[d] = RankSweep(A[d], 1, max_rank, sweep_options);
  progress.Advance(2);
  // Wall time of the extraction (both DoFs and the rank sweep), in each DoF's summary as half
  // of it: the report sums the units' wall times per stage.
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  io::ArtefactWriter w("synergies", r.out, prov);
  w.PutStrings("/muscle_names", activations.Strings("/muscle_names"));
  w.PutStrings("/dof_names", {kDofs[0], kDofs[1]});
  w.PutMatrix("/W_theta_x", s.theta_x.nnmf.W);
  w.PutMatrix("/W_theta_y", s.theta_y.nnmf.W);
  w.PutMatrix("/W_C", s.W_C);
  Eigen::VectorXd vaf(2);
  vaf << s.theta_x.nnmf.vaf, s.theta_y.nnmf.vaf;
  w.PutVector("/vaf", vaf);
  // How far apart the two control channels are (1 = collinear, the controller then has one
  // usable direction; docs/synergies.md).
  const double cos_wc = s.W_C.col(0).dot(s.W_C.col(1)) / (s.W_C.col(0).norm() * s.W_C.col(1).norm());
  w.PutScalar("/cos_W_C", cos_wc);
  const DofSynergies* per_dof[2] = {&s.theta_x, &s.theta_y};
  for (int d = 0; d < 2; ++d) {
    const DofSynergies& x = *per_dof[d];
    const std::string g = std::string("/dof/") + kDofs[d];
    w.PutMatrix(g + "/W", x.nnmf.W);
    w.PutMatrix(g + "/H", x.nnmf.H);
    w.PutVector(g + "/acceleration_sign", x.direction.acceleration_sign);
    w.PutScalar(g + "/vaf", x.nnmf.vaf);
    w.PutVector(g + "/vaf_per_muscle", x.nnmf.vaf_per_row);
    w.PutVector(g + "/sparseness", x.nnmf.sparseness);
    w.PutVector(g + "/objective_history",
                Eigen::Map<const Eigen::VectorXd>(x.nnmf.objective_history.data(),
                                                  static_cast<Eigen::Index>(x.nnmf.objective_history.size())));
    Eigen::VectorXd restart_objective(static_cast<Eigen::Index>(x.nnmf.restarts.size()));
    for (size_t k = 0; k < x.nnmf.restarts.size(); ++k) restart_objective(static_cast<Eigen::Index>(k)) = x.nnmf.restarts[k].objective;
    w.PutVector(g + "/restart_objective", restart_objective);
    const std::vector<int> ranks = by_rank[d].ranks();
    w.PutInts(g + "/ranks", std::vector<std::int64_t>(ranks.begin(), ranks.end()));
    const std::vector<double> vafs = by_rank[d].vaf();
    w.PutVector(g + "/vaf_by_rank", Eigen::Map<const Eigen::VectorXd>(vafs.data(), static_cast<Eigen::Index>(vafs.size())));
    w.PutJsonAttribute(g, "summary",
                       {{"algorithm", x.nnmf.algorithm},
                        {"termination", ToString(x.nnmf.outcome.termination)},
                        {"message", x.nnmf.outcome.message},
                        {"iterations", x.nnmf.iterations},
                        {"best_restart", x.nnmf.best_restart},
                        {"rejected_updates", x.nnmf.rejected_updates},
                        {"sparseness_target", options.sparseness_w ? nlohmann::json(*options.sparseness_w) : nullptr},
                        {"direction_correlation", std::vector<double>(x.direction.correlation.data(),
                                                                      x.direction.correlation.data() +
                                                                          x.direction.correlation.size())},
                        {"column_order", x.direction.order},
                        {"direction_rule", e.synergies.direction},
                        {"wall_time_s", wall / 2},
                        {"direction_effect", std::vector<double>(x.direction.effect.data(),
                                                                 x.direction.effect.data() + x.direction.effect.size())},
                        {"activation_floor", e.synergies.activation_floor ? nlohmann::json(*e.synergies.activation_floor)
                                                                         : nlohmann::json(nullptr)}});
  }
  w.Commit();
  char line[256];
  std::snprintf(line, sizeof line, "wrote %s: VAF theta_x %.4f, theta_y %.4f, cos(W_C columns) %.3f", r.out.c_str(),
                vaf(0), vaf(1), cos_wc);
  return line;
}

std::pair<int, int> ParseRankSweep(const std::string& text) {
  const auto dots = text.find("..");
  try {
    if (dots == std::string::npos) throw std::invalid_argument("no ..");
    size_t used = 0;
    const int a = std::stoi(text.substr(0, dots), &used);
    if (used != dots) throw std::invalid_argument("first");
    const std::string rest = text.substr(dots + 2);
    const int b = std::stoi(rest, &used);
    if (used != rest.size() || a < 1 || b < a) throw std::invalid_argument("range");
    return {a, b};
  } catch (const std::exception&) {
    throw InputError("", "--rank-sweep", "expected FIRST..LAST with 1 <= FIRST <= LAST, got \"" + text + "\"");
  }
}

std::string RunMatrixSynergies(const MatrixSynergyRequest& r, Progress& progress) {
  const auto colon = r.source.rfind(":/");
  if (colon == std::string::npos)
    throw InputError("", "--in-matrix", "expected FILE.h5:/path/to/dataset, got \"" + r.source + "\"");
  const std::string file = r.source.substr(0, colon), dataset = r.source.substr(colon + 1);
  const io::Dataset d = io::ReadHdf5Dataset(file, dataset);
  if (d.dtype != io::DType::kFloat64 || d.dims.size() != 2)
    throw InputError(file, dataset, "expected a 2-D numeric dataset (rows = muscles, columns = samples), found " +
                                        std::to_string(d.dims.size()) + "-D");
  const auto rows = static_cast<Eigen::Index>(d.dims[0]), cols = static_cast<Eigen::Index>(d.dims[1]);
  if (rows == 0 || cols == 0) throw InputError(file, dataset, "is empty");
  Eigen::MatrixXd A(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j) A(i, j) = d.f64[static_cast<size_t>(i * cols + j)];

  NnmfOptions o = r.nnmf;
  o.sparseness_w = r.sparseness;
  const int rank = r.rank ? *r.rank : (r.rank_sweep ? r.rank_sweep->second : 0);
  if (rank <= 0) throw InputError("", "--rank", "give --rank L (or --rank-sweep FIRST..LAST)");
  o.rank = rank;
  NnmfResult result;
  RankSweepResult sweep;
  try {
    o.validate();
    result = Nnmf(A, o);
    if (r.rank_sweep) sweep = RankSweep(A, r.rank_sweep->first, r.rank_sweep->second, o);
  } catch (const InputError& e) {
    throw InputError(file, dataset, e.what());
  }
  progress.Advance(1);

  Provenance p;
  p.tool = "msk-synergies";
  p.inputs = {DescribeInput("matrix", file)};
  p.seed = o.seed;
  p.config = {{"source", r.source}, {"nnmf", OptionsJson(o)}};
  if (r.rank_sweep) p.config["rank_sweep"] = {r.rank_sweep->first, r.rank_sweep->second};
  io::ArtefactWriter w("nmf", r.out, p);
  w.PutAttribute("/", "source", r.source);
  w.PutJsonAttribute("/", "summary",
                     {{"algorithm", result.algorithm},
                      {"termination", ToString(result.outcome.termination)},
                      {"message", result.outcome.message},
                      {"iterations", result.iterations},
                      {"best_restart", result.best_restart},
                      {"sparseness", std::vector<double>(result.sparseness.data(),
                                                         result.sparseness.data() + result.sparseness.size())}});
  w.PutMatrix("/W", result.W);
  w.PutMatrix("/H", result.H);
  w.PutScalar("/vaf", result.vaf);
  w.PutVector("/vaf_per_row", result.vaf_per_row);
  if (r.rank_sweep) {
    const auto ranks = sweep.ranks();
    const auto vafs = sweep.vaf();
    w.PutInts("/rank_sweep/ranks", std::vector<std::int64_t>(ranks.begin(), ranks.end()));
    w.PutVector("/rank_sweep/vaf", Eigen::Map<const Eigen::VectorXd>(vafs.data(), static_cast<Eigen::Index>(vafs.size())));
  }
  w.Commit();
  char line[256];
  std::snprintf(line, sizeof line, "wrote %s: rank %d, VAF %.4f", r.out.c_str(), rank, result.vaf);
  return line;
}

}  // namespace msk::stage
