#include "pipeline/kinematics/inverse_kinematics.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <vector>

#include "pipeline/core/error.h"
#include "pipeline/core/require.h"
#include "pipeline/core/units.h"
#include "pipeline/kinematics/trajectory_derivatives.h"

namespace msk {
namespace {


double WrapAngle(double a) { return std::remainder(a, kTwoPi); }

bool IsAngle(int component) { return component >= kPoseThetaX; }


// Residual scale of each active row: component c (0–5) or joint (6 + i).
struct ActiveRows {
  std::vector<int> pose_components;
  std::vector<double> pose_factor;   // m_c·W_c
  std::vector<int> joints;
  std::vector<double> joint_factor;  // v_i·joint_weight
  int size() const { return static_cast<int>(pose_components.size() + joints.size()); }
};

ActiveRows MakeActiveRows(const PoseVector& pose_weight, const Eigen::VectorXd& joint_weight,
                          const IkOptions& o) {
  ActiveRows rows;
  for (int c = 0; c < 6; ++c) {
    if (pose_weight[c] > 0) {
      rows.pose_components.push_back(c);
      rows.pose_factor.push_back(pose_weight[c] * (IsAngle(c) ? o.orientation_weight : o.position_weight));
    }
  }
  for (Eigen::Index i = 0; i < joint_weight.size(); ++i) {
    if (joint_weight[i] > 0) {
      rows.joints.push_back(static_cast<int>(i));
      rows.joint_factor.push_back(joint_weight[i] * o.joint_weight);
    }
  }
  return rows;
}

// Pose and joint-hold residuals of one sample; analytic Jacobian from PoseKinematics.
class SampleCost : public ceres::CostFunction {
 public:
  SampleCost(const PoseKinematics& kinematics, const ActiveRows& rows, const PoseVector& target,
             Eigen::VectorXd joint_target)
      : kinematics_(kinematics), rows_(rows), target_(target),
        joint_target_(std::move(joint_target)), n_(kinematics.num_coordinates()) {
    set_num_residuals(rows_.size());
    mutable_parameter_block_sizes()->push_back(n_);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Eigen::VectorXd> q(parameters[0], n_);
    const bool want_j = jacobians != nullptr && jacobians[0] != nullptr;
    PoseVector pose;
    PoseJacobianMatrix jac;
    kinematics_.Evaluate(q, &pose, want_j ? &jac : nullptr);
    if (!pose.allFinite()) return false;
    int r = 0;
    for (size_t a = 0; a < rows_.pose_components.size(); ++a, ++r) {
      const int c = rows_.pose_components[a];
      const double diff = IsAngle(c) ? WrapAngle(pose[c] - target_[c]) : pose[c] - target_[c];
      residuals[r] = rows_.pose_factor[a] * diff;
      if (want_j)
        for (int i = 0; i < n_; ++i) jacobians[0][r * n_ + i] = rows_.pose_factor[a] * jac(c, i);
    }
    for (size_t a = 0; a < rows_.joints.size(); ++a, ++r) {
      const int j = rows_.joints[a];
      residuals[r] = rows_.joint_factor[a] * (q[j] - joint_target_[j]);
      if (want_j) {
        for (int i = 0; i < n_; ++i) jacobians[0][r * n_ + i] = 0;
        jacobians[0][r * n_ + j] = rows_.joint_factor[a];
      }
    }
    return true;
  }

 private:
  const PoseKinematics& kinematics_;
  const ActiveRows& rows_;
  PoseVector target_;
  Eigen::VectorXd joint_target_;
  int n_;
};

// (q_{k-1} − 2q_k + q_{k+1})·factor, linear.
class SecondDifferenceCost : public ceres::CostFunction {
 public:
  SecondDifferenceCost(int n, double factor) : n_(n), factor_(factor) {
    set_num_residuals(n);
    for (int b = 0; b < 3; ++b) mutable_parameter_block_sizes()->push_back(n);
  }

  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    for (int i = 0; i < n_; ++i) residuals[i] = factor_ * (p[0][i] - 2 * p[1][i] + p[2][i]);
    if (jacobians) {
      const double coef[3] = {factor_, -2 * factor_, factor_};
      for (int b = 0; b < 3; ++b) {
        if (!jacobians[b]) continue;
        std::fill(jacobians[b], jacobians[b] + n_ * n_, 0.0);
        for (int i = 0; i < n_; ++i) jacobians[b][i * n_ + i] = coef[b];
      }
    }
    return true;
  }

 private:
  int n_;
  double factor_;
};

void ConfigureCommon(const IkOptions& o, ceres::Solver::Options* so) {
  so->minimizer_type = ceres::TRUST_REGION;
  so->trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so->function_tolerance = o.function_tolerance;
  so->gradient_tolerance = o.gradient_tolerance;
  so->parameter_tolerance = o.parameter_tolerance;
  so->logging_type = ceres::SILENT;
  so->minimizer_progress_to_stdout = false;
  so->num_threads = 1;  // PoseKinematics need not be thread-safe; also keeps results bitwise
}

void AddBounds(const PoseKinematics& k, const IkOptions& o, double* block, ceres::Problem* p) {
  if (!o.enforce_joint_limits) return;
  const Eigen::VectorXd lo = k.lower_limits(), hi = k.upper_limits();
  for (int i = 0; i < k.num_coordinates(); ++i) {
    p->SetParameterLowerBound(block, i, lo[i]);
    p->SetParameterUpperBound(block, i, hi[i]);
  }
}

Eigen::VectorXd ClampToLimits(const PoseKinematics& k, const IkOptions& o, Eigen::VectorXd q) {
  if (!o.enforce_joint_limits) return q;
  return q.cwiseMax(k.lower_limits()).cwiseMin(k.upper_limits());
}

// Solves one sample in place; returns the iterations used.
int SolveOneSample(const PoseKinematics& k, const ActiveRows& rows, const PoseVector& target,
                   const Eigen::VectorXd& joint_target, const IkOptions& o, double* block,
                   ceres::TerminationType* termination) {
  ceres::Problem problem;
  problem.AddResidualBlock(new SampleCost(k, rows, target, joint_target), nullptr, block);
  AddBounds(k, o, block, &problem);
  ceres::Solver::Options so;
  ConfigureCommon(o, &so);
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_sample_iterations;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (termination) *termination = summary.termination_type;
  return static_cast<int>(summary.iterations.size()) - 1;
}

void CheckTargets(const PoseKinematics& k, const IkTargets& t) {
  const int nq = k.num_coordinates();
  if (!(t.dt > 0) || !std::isfinite(t.dt)) throw InputError("", "dt", "expected a sample interval > 0 s");
  for (int c = 0; c < 6; ++c)
    if (!(t.pose_weight[c] >= 0) || !std::isfinite(t.pose_weight[c]))
      throw InputError("", "pose_weight[" + std::to_string(c) + "]", "expected a finite weight >= 0");
  if (t.joint_weight.size() != 0 && t.joint_weight.size() != nq)
    throw InputError("", "joint_weight", "expected " + std::to_string(nq) + " weights");
  bool any_joint = false;
  for (Eigen::Index i = 0; i < t.joint_weight.size(); ++i) {
    if (!(t.joint_weight[i] >= 0) || !std::isfinite(t.joint_weight[i]))
      throw InputError("", "joint_weight[" + std::to_string(i) + "]", "expected a finite weight >= 0");
    any_joint = any_joint || t.joint_weight[i] > 0;
  }
  if (any_joint && (t.joint_target.rows() != t.pose.rows() || t.joint_target.cols() != nq))
    throw InputError("", "joint_target", "expected [" + std::to_string(t.pose.rows()) + " x " +
                                             std::to_string(nq) + "] joint targets");
  if (!any_joint && !(t.pose_weight.array() > 0).any())
    throw InputError("", "pose_weight", "every weight is zero: nothing to solve for");
  for (Eigen::Index r = 0; r < t.pose.rows(); ++r)
    for (int c = 0; c < 6; ++c)
      if (t.pose_weight[c] > 0 && !std::isfinite(t.pose(r, c)))
        throw InputError("", "pose_target[" + std::to_string(r) + "][" + PoseComponentNames()[c] + "]",
                         "expected a finite number, got " + FormatNumber(t.pose(r, c)));
  if (any_joint)
    for (Eigen::Index r = 0; r < t.joint_target.rows(); ++r)
      for (int i = 0; i < nq; ++i)
        if (t.joint_weight[i] > 0 && !std::isfinite(t.joint_target(r, i)))
          throw InputError("", "joint_target[" + std::to_string(r) + "][" + std::to_string(i) + "]",
                           "expected a finite number, got " + FormatNumber(t.joint_target(r, i)));
}

// Fills the residual figures of `s`; returns true when every residual is within tolerance.
bool MeasureResiduals(const IkTargets& t, const ActiveRows& rows, const PoseTrajectory& achieved,
                      const Eigen::MatrixXd& q, const IkOptions& o, IkSummary* s) {
  double worst_ratio = -1;
  for (int k = 0; k < t.num_samples(); ++k) {
    double pos2 = 0, ang = 0, joint = 0;
    for (int c : rows.pose_components) {
      if (IsAngle(c)) {
        ang = std::max(ang, std::abs(WrapAngle(achieved(k, c) - t.pose(k, c))));
      } else {
        const double d = achieved(k, c) - t.pose(k, c);
        pos2 += d * d;
      }
    }
    for (int j : rows.joints) joint = std::max(joint, std::abs(q(k, j) - t.joint_target(k, j)));
    const double pos = std::sqrt(pos2);
    s->worst_position_residual = std::max(s->worst_position_residual, pos);
    s->worst_orientation_residual = std::max(s->worst_orientation_residual, ang);
    s->worst_joint_residual = std::max(s->worst_joint_residual, joint);
    const double ratio = std::max({pos / o.max_position_residual, ang / o.max_orientation_residual,
                                   joint / o.max_joint_residual});
    if (ratio > worst_ratio) {
      worst_ratio = ratio;
      s->worst_sample = k;
    }
  }
  return worst_ratio <= 1.0;
}

[[noreturn]] void ThrowUnreachable(const IkTargets& t, const IkSummary& s, const IkOptions& o) {
  // Unreachable targets are a numerical failure of the movement (exit 3), as the experiment
  // schema documents for max_position_residual_mm.
  const int k = s.worst_sample;
  std::ostringstream what;
  what << "pose not reached within the joint ranges (or the smoothness weight is too strong): worst residuals position "
       << FormatNumber(s.worst_position_residual) << " m (max " << FormatNumber(o.max_position_residual)
       << "), orientation " << FormatNumber(s.worst_orientation_residual) << " rad (max "
       << FormatNumber(o.max_orientation_residual) << "), held joints " << FormatNumber(s.worst_joint_residual)
       << " rad (max " << FormatNumber(o.max_joint_residual) << "); target [x y z θx θy θz] = ["
       << t.pose.row(k) << "]";
  throw NumericalError("sample " + std::to_string(k) + " (t = " + FormatNumber(k * t.dt) + " s): " + what.str());
}

}  // namespace

void IkOptions::validate() const {
  const auto positive = [](double v, const char* field) { RequireInput(v > 0, field, "a number > 0", v); };
  positive(position_weight, "position_weight");
  positive(orientation_weight, "orientation_weight");
  positive(joint_weight, "joint_weight");
  RequireInput(smoothness_weight >= 0, "smoothness_weight", "a number >= 0", smoothness_weight);
  positive(function_tolerance, "function_tolerance");
  positive(gradient_tolerance, "gradient_tolerance");
  positive(parameter_tolerance, "parameter_tolerance");
  positive(max_position_residual, "max_position_residual");
  positive(max_orientation_residual, "max_orientation_residual");
  positive(max_joint_residual, "max_joint_residual");
  RequireInputCount(max_iterations >= 1, "max_iterations", "an integer >= 1", max_iterations);
  RequireInputCount(max_sample_iterations >= 1, "max_sample_iterations", "an integer >= 1", max_sample_iterations);
}

IkResult SolveTrajectoryIk(const PoseKinematics& kinematics, const IkTargets& targets,
                           const Eigen::VectorXd& seed, const IkOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  options.validate();
  CheckTargets(kinematics, targets);
  const int nq = kinematics.num_coordinates();
  const int n = targets.num_samples();
  if (n < 4) throw InputError("", "pose_target", "expected at least 4 samples, got " + std::to_string(n));
  if (seed.size() != nq || !seed.allFinite())
    throw InputError("", "seed", "expected " + std::to_string(nq) + " finite joint angles");

  const Eigen::VectorXd joint_weight =
      targets.joint_weight.size() ? targets.joint_weight : Eigen::VectorXd::Zero(nq);
  const ActiveRows rows = MakeActiveRows(targets.pose_weight, joint_weight, options);
  const bool has_joint = !rows.joints.empty();
  auto joint_target = [&](int k) -> Eigen::VectorXd {
    return has_joint ? Eigen::VectorXd(targets.joint_target.row(k).transpose())
                     : Eigen::VectorXd::Zero(nq);
  };

  // Parameter blocks, contiguous: sample k at data[k*nq].
  std::vector<double> data(static_cast<size_t>(n) * nq);
  IkSummary summary;
  Eigen::VectorXd guess = ClampToLimits(kinematics, options, seed);
  for (int k = 0; k < n; ++k) {
    double* block = data.data() + static_cast<size_t>(k) * nq;
    Eigen::Map<Eigen::VectorXd>(block, nq) = guess;
    if (options.sequential_initialization) {
      summary.initialization_iterations +=
          SolveOneSample(kinematics, rows, targets.pose.row(k).transpose(), joint_target(k),
                         options, block, nullptr);
      guess = Eigen::Map<Eigen::VectorXd>(block, nq);
    }
  }

  ceres::Problem problem;
  for (int k = 0; k < n; ++k) {
    double* block = data.data() + static_cast<size_t>(k) * nq;
    problem.AddResidualBlock(
        new SampleCost(kinematics, rows, targets.pose.row(k).transpose(), joint_target(k)),
        nullptr, block);
  }
  if (options.smoothness_weight > 0) {
    const double factor = options.smoothness_weight;
    for (int k = 1; k + 1 < n; ++k)
      problem.AddResidualBlock(new SecondDifferenceCost(nq, factor), nullptr,
                               data.data() + static_cast<size_t>(k - 1) * nq,
                               data.data() + static_cast<size_t>(k) * nq,
                               data.data() + static_cast<size_t>(k + 1) * nq);
  }
  for (int k = 0; k < n; ++k)
    AddBounds(kinematics, options, data.data() + static_cast<size_t>(k) * nq, &problem);

  ceres::Solver::Options so;
  ConfigureCommon(options, &so);
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  so.max_num_iterations = options.max_iterations;
  ceres::Solver::Summary cs;
  ceres::Solve(so, &problem, &cs);
  summary.outcome = cs.termination_type == ceres::CONVERGENCE || cs.termination_type == ceres::USER_SUCCESS
                        ? Outcome::Converged(cs.message)
                        : Outcome::NotConverged(cs.message);
  summary.iterations = static_cast<int>(cs.iterations.size()) - 1;
  summary.initial_cost = cs.initial_cost;
  summary.final_cost = cs.final_cost;
  if (cs.termination_type == ceres::FAILURE || cs.termination_type == ceres::USER_FAILURE)
    throw NumericalError("trajectory IK failed: " + cs.message);

  IkResult result;
  result.q.resize(n, nq);
  result.pose.resize(n, 6);
  for (int k = 0; k < n; ++k) {
    result.q.row(k) = Eigen::Map<const Eigen::VectorXd>(data.data() + static_cast<size_t>(k) * nq, nq);
    result.pose.row(k) = kinematics.Pose(result.q.row(k).transpose()).transpose();
  }
  const bool reachable = MeasureResiduals(targets, rows, result.pose, result.q, options, &summary);
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!reachable) {
    if (cs.termination_type == ceres::NO_CONVERGENCE)
      throw NumericalError("trajectory IK did not converge in " + std::to_string(summary.iterations) +
                           " iterations (" + cs.message + "); worst sample " +
                           std::to_string(summary.worst_sample) + ", position residual " +
                           FormatNumber(summary.worst_position_residual) + " m, orientation residual " +
                           FormatNumber(summary.worst_orientation_residual) + " rad");
    ThrowUnreachable(targets, summary, options);
  }
  DifferentiateSamples(result.q, targets.dt, &result.qdot, &result.qddot);
  result.summary = summary;
  return result;
}

Eigen::VectorXd SolvePoseIk(const PoseKinematics& kinematics, const PoseVector& target,
                            const PoseVector& pose_weight, const Eigen::VectorXd& seed,
                            const IkOptions& options) {
  options.validate();
  const int nq = kinematics.num_coordinates();
  IkTargets t;
  t.dt = 1;
  t.pose = target.transpose();
  t.pose_weight = pose_weight;
  CheckTargets(kinematics, t);
  if (seed.size() != nq || !seed.allFinite())
    throw InputError("", "seed", "expected " + std::to_string(nq) + " finite joint angles");
  const ActiveRows rows = MakeActiveRows(pose_weight, Eigen::VectorXd::Zero(nq), options);
  Eigen::VectorXd q = ClampToLimits(kinematics, options, seed);
  ceres::TerminationType term;
  SolveOneSample(kinematics, rows, target, Eigen::VectorXd::Zero(nq), options, q.data(), &term);
  if (term == ceres::FAILURE || term == ceres::USER_FAILURE)
    throw NumericalError("pose IK failed to evaluate the kinematics");
  IkSummary s;
  PoseTrajectory achieved(1, 6);
  achieved.row(0) = kinematics.Pose(q).transpose();
  if (!MeasureResiduals(t, rows, achieved, q.transpose(), options, &s)) {
    if (term == ceres::NO_CONVERGENCE)
      throw NumericalError("pose IK did not converge; position residual " +
                           FormatNumber(s.worst_position_residual) + " m, orientation residual " +
                           FormatNumber(s.worst_orientation_residual) + " rad");
    ThrowUnreachable(t, s, options);
  }
  return q;
}

}  // namespace msk
