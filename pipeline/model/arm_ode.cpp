#include "pipeline/model/arm_ode.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "pipeline/core/error.h"

namespace msk {
namespace {

constexpr int kNq = kNumArmDofs;
const double kSqrtEps = std::sqrt(std::numeric_limits<double>::epsilon());

}  // namespace

ArmOde::ArmOde(const Arm& arm, const SimTK::State& initial, JacobianMode mode)
    : arm_(arm), mode_(mode), state_(initial) {
  m_ = arm_.num_muscles();
  n_ = 2 * kNq + 2 * m_;
  MSK_DEMAND(state_.getNQ() == kNq && state_.getNU() == kNq, "ArmOde: the arm has 5 q and 5 u");
  MSK_DEMAND(state_.getNZ() == 2 * m_, "ArmOde: the arm's only z-states are the muscles' (a, l)");
  // The packing below assumes Simbody's z order is (a_1..a_m, l_1..l_m).
  const SimTK::Vector& z = state_.getZ();
  const Eigen::VectorXd a = arm_.activations(state_), l = arm_.fiber_lengths(state_);
  for (int i = 0; i < m_; ++i) MSK_DEMAND(z[i] == a[i] && z[m_ + i] == l[i], "ArmOde: unexpected z layout");
  y_ = Eigen::VectorXd::Zero(n_);
}

Eigen::VectorXd ArmOde::Pack(const SimTK::State& s) const {
  Eigen::VectorXd y(n_);
  const SimTK::Vector &q = s.getQ(), &u = s.getU(), &z = s.getZ();
  for (int k = 0; k < kNq; ++k) {
    y[k] = q[k];
    y[kNq + k] = u[k];
  }
  for (int i = 0; i < 2 * m_; ++i) y[2 * kNq + i] = z[i];
  return y;
}

// Writes only the groups of y that differ from the state's: updQ/updU/updZ
// invalidate Simbody's Position/Velocity/Dynamics stage even when nothing
// changed, so, e.g., the 5 speed columns of the Jacobian keep the Position
// stage (kinematics, mass properties) and an input-only edit at an unchanged y
// keeps everything up to Dynamics (docs/benchmarks.md §2).
void ArmOde::Unpack(const Eigen::VectorXd& y, SimTK::State* s) const {
  // Bitwise, so that a NaN or a signed zero is written as given.
  const auto differs = [&](const SimTK::Vector& v, int first, int count) {
    for (int k = 0; k < count; ++k)
      if (std::memcmp(&v[k], &y[first + k], sizeof(double)) != 0) return true;
    return false;
  };
  if (differs(s->getQ(), 0, kNq)) {
    SimTK::Vector& q = s->updQ();
    for (int k = 0; k < kNq; ++k) q[k] = y[k];
  }
  if (differs(s->getU(), kNq, kNq)) {
    SimTK::Vector& u = s->updU();
    for (int k = 0; k < kNq; ++k) u[k] = y[kNq + k];
  }
  if (differs(s->getZ(), 2 * kNq, 2 * m_)) {
    SimTK::Vector& z = s->updZ();
    for (int i = 0; i < 2 * m_; ++i) z[i] = y[2 * kNq + i];
  }
}

void ArmOde::Realize(double t, const Eigen::VectorXd& y) {
  if (valid_ && t == t_ && y == y_) return;
  // setTime invalidates the Time stage (and so everything) even for the same t.
  if (state_.getTime() != t) state_.setTime(t);
  Unpack(y, &state_);
  valid_ = false;
  arm_.system().realize(state_, SimTK::Stage::Acceleration);
  ++realizations_;
  t_ = t;
  y_ = y;
  valid_ = true;
}

void ArmOde::Read(Eigen::VectorXd* f) const {
  f->resize(n_);
  const SimTK::Vector &qd = state_.getQDot(), &ud = state_.getUDot(), &zd = state_.getZDot();
  for (int k = 0; k < kNq; ++k) {
    (*f)[k] = qd[k];
    (*f)[kNq + k] = ud[k];
  }
  for (int i = 0; i < 2 * m_; ++i) (*f)[2 * kNq + i] = zd[i];
}

void ArmOde::EnsureAt(double t, const Eigen::VectorXd& y) { Realize(t, y); }

void ArmOde::Derivative(double t, const Eigen::VectorXd& y, Eigen::VectorXd* f) {
  try {
    Realize(t, y);
    Read(f);
  } catch (const std::exception&) {
    // A state the model cannot evaluate (e.g. a fiber length far out of
    // range inside a Newton iteration): report NaN so the integrator rejects
    // the step and retries smaller, as Simbody's integrators do.
    valid_ = false;
    f->setConstant(n_, std::numeric_limits<double>::quiet_NaN());
  }
}

Eigen::VectorXd ArmOde::Tolerances(double accuracy) const {
  Eigen::VectorXd tol(n_);
  tol.head(kNq).setConstant(accuracy * kPositionScale);
  tol.segment(kNq, kNq).setConstant(accuracy * kSpeedScale);
  for (int i = 0; i < m_; ++i) {
    tol[2 * kNq + i] = accuracy;                                                   // activation
    tol[2 * kNq + m_ + i] = accuracy * arm_.muscle_parameters()[i].optimal_fiber_length;  // fiber length
  }
  return tol;
}

void ArmOde::Jacobian(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& f, Eigen::MatrixXd* J) {
  J->setZero(n_, n_);
  const int first_fd_column = 0;
  const int end_fd_column = mode_ == JacobianMode::kStructured ? 2 * kNq : n_;
  const Eigen::VectorXd scale = Tolerances(1.0);

  if (mode_ == JacobianMode::kStructured) {
    // Muscle columns at y (the state is usually already there: f was just evaluated).
    Realize(t, y);
    const SimTK::SimbodyMatterSubsystem& matter = arm_.matter();
    const FramePoses X = arm_.Poses(state_);
    const Arm::ProximalRowRates rates = arm_.ProximalRowRatesAt(state_, X);
    const int nb = matter.getNumBodies();
    Eigen::MatrixXd R(m_, kNq);
    Eigen::VectorXd lmt(m_);
    SimTK::Vector_<SimTK::SpatialVec> F(nb);
    SimTK::Vector mob(kNq), tau;
    for (int i = 0; i < m_; ++i) {
      const PathGeometry g = arm_.path(i).Evaluate(X, state_.getQ());
      lmt[i] = g.length;
      F.setToZero();
      mob.setToZero();
      arm_.ApplyTension(X, rates, g, 1.0, F, mob);
      matter.multiplyBySystemJacobianTranspose(state_, F, tau);
      for (int k = 0; k < kNq; ++k) R(i, k) = tau[k] + mob[k];
    }
    Eigen::Matrix<double, kNq, kNq> Minv;
    SimTK::Vector e(kNq), col;
    for (int k = 0; k < kNq; ++k) {
      e.setToZero();
      e[k] = 1;
      matter.multiplyByMInv(state_, e, col);
      for (int r = 0; r < kNq; ++r) Minv(r, k) = col[r];
    }
    const Eigen::MatrixXd B = Minv * R.transpose();  // 5 × m: u̇ per newton of tendon force
    const bool muscles_apply = arm_.options().muscles;
    const Eigen::VectorXd u = arm_.excitations(state_);
    for (int i = 0; i < m_; ++i) {
      const ThelenParameters& p = arm_.muscle_parameters()[i];
      const ThelenConstants& pc = arm_.muscle_constants()[i];
      const int ia = 2 * kNq + i, il = 2 * kNq + m_ + i;
      const double a = y[ia], l = y[il];
      const double da = kSqrtEps * std::max(std::abs(a), scale[ia]);
      const double dl = kSqrtEps * std::max(std::abs(l), scale[il]);
      J->coeffRef(ia, ia) = (ActivationDerivative(u[i], a + da, p) - ActivationDerivative(u[i], a, p)) / da;
      try {
        const MuscleDynamics m0 = EvaluateMuscle(a, l, lmt[i], p, pc);
        const MuscleDynamics ma = EvaluateMuscle(a + da, l, lmt[i], p, pc);
        const MuscleDynamics ml = EvaluateMuscle(a, l + dl, lmt[i], p, pc);
        J->coeffRef(il, ia) = (ma.fiber_velocity - m0.fiber_velocity) / da;
        J->coeffRef(il, il) = (ml.fiber_velocity - m0.fiber_velocity) / dl;
        if (muscles_apply) {
          J->block(kNq, ia, kNq, 1) = B.col(i) * ((ma.tendon_force - m0.tendon_force) / da);
          J->block(kNq, il, kNq, 1) = B.col(i) * ((ml.tendon_force - m0.tendon_force) / dl);
        }
      } catch (const std::exception&) {
        // Leave the column at zero: a poor J only slows Newton down.
      }
    }
  }

  Eigen::VectorXd yj = y, fj;
  for (int j = first_fd_column; j < end_fd_column; ++j) {
    const double h0 = kSqrtEps * std::max(std::abs(y[j]), scale[j]);
    yj[j] = y[j] + h0;
    const double h = yj[j] - y[j];  // the representable step
    Derivative(t, yj, &fj);
    if (fj.allFinite()) J->col(j) = (fj - f) / h;
    yj[j] = y[j];
  }
}

}  // namespace msk
