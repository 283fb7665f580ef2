#include "pipeline/model/simbody_guard.h"

#include "pipeline/control/posture_hold.h"

#include <Eigen/LU>

#include <cmath>
#include <limits>

#include "pipeline/control/arm_plant.h"
#include "pipeline/control/static_optimization.h"
#include "pipeline/core/error.h"
#include "pipeline/model/arm.h"

namespace msk {

void PostureHoldOptions::validate() const {
  const auto nonnegative = [](double v, const char* field) {
    if (!(v >= 0) || !std::isfinite(v)) throw InputError("", field, "expected a number >= 0, got " + FormatNumber(v));
  };
  nonnegative(press_force, "press_force");
  nonnegative(stiffness, "stiffness");
  nonnegative(damping, "damping");
  if (!(excitation_min >= 0 && excitation_min < excitation_max && excitation_max <= 1))
    throw InputError("", "excitation_bounds", "expected 0 <= u_L < u_U <= 1");
  if (!(reserve_optimal_torque > 0) || !std::isfinite(reserve_optimal_torque))
    throw InputError("", "reserve_optimal_torque", "expected an optimal torque > 0 N m");
  if (iterations < 1) throw InputError("", "iterations", "expected an integer >= 1");
}

struct PostureHold::Impl {
  Arm arm;  // contact-free: the hold never pushes against the hole's reaction
  ArmPlant plant;
  SimTK::State state;
  std::vector<bool> unavailable;
  std::vector<ActivationDynamics> dynamics;
  Impl(const ModelSpec& spec, std::vector<bool> off)
      : arm(spec, [] {
          ArmOptions o;
          o.contact = false;
          return o;
        }()),
        plant(arm),
        state(arm.DefaultState()),
        unavailable(std::move(off)),
        dynamics(plant.activation_dynamics()) {}
};

PostureHold::PostureHold(const ModelSpec& spec, const PostureHoldOptions& options, std::vector<bool> unavailable)
    : options_(options) {
  options_.validate();
  const size_t n = spec.muscles.size();
  if (unavailable.empty()) unavailable.assign(n, false);
  if (unavailable.size() != n)
    throw InputError("", "dysfunctional_muscles", "expected one flag per muscle (" + std::to_string(n) + ")");
  impl_ = std::make_unique<Impl>(spec, std::move(unavailable));
}

PostureHold::~PostureHold() = default;

Eigen::VectorXd PostureHold::Solve(const Vector5d& q, const Vector5d& qdot, const Vector5d& q_ref,
                                   const Eigen::VectorXd& warm) {
  return Solve(q, qdot, q_ref, warm, options_.press_force);
}

Eigen::VectorXd PostureHold::Solve(const Vector5d& q, const Vector5d& qdot, const Vector5d& q_ref,
                                   const Eigen::VectorXd& warm, double press_force) {
  return Solve(q, qdot, q_ref, warm, press_force, Eigen::VectorXd());
}

Eigen::VectorXd PostureHold::Solve(const Vector5d& q, const Vector5d& qdot, const Vector5d& q_ref,
                                   const Eigen::VectorXd& warm, double press_force, const Eigen::VectorXd& command) {
  if (!(press_force >= 0) || !std::isfinite(press_force))
    throw InputError("", "press_force", "expected a force >= 0 N, got " + FormatNumber(press_force));
  Impl& m = *impl_;
  const int nm = m.arm.num_muscles();
  MSK_DEMAND(warm.size() == nm, "PostureHold::Solve: warm start size");
  StaticOptimizationOptions so;
  so.excitation_min = options_.excitation_min;
  so.excitation_max = options_.excitation_max;
  Eigen::VectorXd u = warm.cwiseMax(options_.excitation_min).cwiseMin(options_.excitation_max);
  for (int pass = 0; pass < options_.iterations; ++pass) {
    m.plant.Reset(0.0, q, qdot, u);  // fibers in equilibrium at (q, q̇, u)
    const PlantLinearization lin = m.plant.Linearize();
    m.arm.SetQ(m.state, q);
    m.arm.SetQDot(m.state, qdot);
    const Eigen::Matrix<double, 6, 5> J = m.arm.PegPoseJacobian(m.state);
    StaticOptimizationProblem p;
    p.qddot_target = -options_.stiffness * (q - q_ref) - options_.damping * qdot;
    // The force the hold leaves to the environment at the bottom-face centre: the press, and
    // with Pivot::kPegTip also the horizontal part of the command's tip wrench, which the
    // hold's muscles then cancel: the command turns the peg about its tip instead of pushing
    // the tip sideways (into the bore wall, in the three-point state of docs/method.md §2).
    // Only the horizontal part: cancelling the vertical one too lifted the peg off the hole
    // whenever the quantised feedback made the command jump (docs/trials.md §5.2).
    Eigen::Vector3d f_tip(0, 0, press_force);
    if (options_.pivot == PostureHoldOptions::Pivot::kPegTip && command.size() == nm) {
      // τ = M q̈_command with M = B_r⁻¹; the tip wrench (f, m) with J₅ᵀ (f, m) = τ.
      const Eigen::FullPivLU<Eigen::Matrix<double, 5, 5>> Br(lin.qddot_per_reserve);
      const Eigen::FullPivLU<Eigen::Matrix<double, 5, 5>> J5t(J.topRows<5>().transpose());
      if (Br.isInvertible() && J5t.isInvertible()) {
        const Vector5d tau = Br.solve(lin.qddot_per_force * lin.force_slope.cwiseProduct(command));
        f_tip.head<2>() += J5t.solve(tau).head<2>();
      }
    }
    p.qddot_passive = lin.qddot_passive + lin.qddot_per_reserve * (J.topRows<3>().transpose() * f_tip);
    p.qddot_per_force = lin.qddot_per_force;
    p.qddot_per_reserve = lin.qddot_per_reserve;
    p.force_offset = lin.force_offset;
    p.force_slope = lin.force_slope;
    for (int i = 0; i < nm; ++i) {
      if (!m.unavailable[static_cast<size_t>(i)]) continue;
      // A dysfunctional muscle delivers its u_L force whatever the optimiser asks of it; with
      // no slope its variable sits at the bound (cost a²).
      p.force_offset[i] += p.force_slope[i] * options_.excitation_min;
      p.force_slope[i] = 0;
    }
    p.activation = u;
    p.horizon = std::numeric_limits<double>::infinity();
    p.activation_dynamics = m.dynamics;
    p.reserve_optimal_torque = Eigen::VectorXd::Constant(5, options_.reserve_optimal_torque);
    const StaticOptimizationResult r = SolveStaticOptimization(p, u, so);
    u = r.excitation;
    residual_ = r.reserve_torque;
  }
  for (int i = 0; i < nm; ++i)
    if (m.unavailable[static_cast<size_t>(i)]) u[i] = options_.excitation_min;
  return u;
}

}  // namespace msk
