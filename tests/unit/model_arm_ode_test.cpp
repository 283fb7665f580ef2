// ArmOde (pipeline/model/arm_ode.h): the packed state round-trips, the
// derivative is Simbody's, and the structured Jacobian (closed-form muscle
// columns) equals central finite differences of the whole right-hand side,
// in free motion and with the peg in contact; evaluations that reuse Simbody's
// cached stages (input-only edits, speed-only changes) give the bits of a full
// evaluation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "pipeline/model/arm_integrator.h"
#include "pipeline/model/arm_ode.h"
#include "tests/common/shipped_arm.h"

namespace msk {
namespace {

using testing::ShippedArm;
using testing::EquilibratedStart;

// Central differences of f over every column, steps relative to the state's scales.
Eigen::MatrixXd CentralJacobian(ArmOde& ode, double t, const Eigen::VectorXd& y) {
  const int n = ode.size();
  const Eigen::VectorXd scale = ode.Tolerances(1.0);
  Eigen::MatrixXd J(n, n);
  Eigen::VectorXd fp, fm, yp = y, ym = y;
  for (int j = 0; j < n; ++j) {
    const double h = 1e-7 * std::max(std::abs(y[j]), scale[j]);
    yp[j] = y[j] + h;
    ym[j] = y[j] - h;
    ode.Derivative(t, yp, &fp);
    ode.Derivative(t, ym, &fm);
    J.col(j) = (fp - fm) / (yp[j] - ym[j]);
    yp[j] = ym[j] = y[j];
  }
  return J;
}

// The state is moved off the model's kinks first: a = u (activation vs
// deactivation time constant) and v_m = 0 (shortening vs lengthening branch of
// the force–velocity curve) are where one-sided and central differences
// legitimately differ.
void ExpectJacobiansAgree(SimTK::State s, double rel) {
  const Arm& arm = ShippedArm();
  const int nm = arm.num_muscles();
  Eigen::VectorXd u(nm), a = arm.activations(s), l = arm.fiber_lengths(s);
  for (int i = 0; i < nm; ++i) {
    u[i] = i % 2 ? a[i] + 0.2 : std::max(0.01, a[i] - 0.03);
    l[i] *= 1.0 + 0.004 * (i % 3 - 1) + 0.001;
  }
  arm.SetExcitations(s, u);
  arm.SetFiberLengths(s, l);
  ArmOde structured(arm, s, ArmOde::JacobianMode::kStructured);
  ArmOde reference(arm, s, ArmOde::JacobianMode::kFiniteDifference);
  const Eigen::VectorXd y = structured.Pack(s);
  Eigen::VectorXd f;
  structured.Derivative(s.getTime(), y, &f);
  Eigen::MatrixXd Js, Jc;
  structured.Jacobian(s.getTime(), y, f, &Js);
  Jc = CentralJacobian(reference, s.getTime(), y);
  // Compare column by column in the units of the state (column scaled by its
  // scale, row by its scale), against the column's largest entry.
  const Eigen::VectorXd scale = structured.Tolerances(1.0);
  const int n = structured.size();
  for (int j = 10; j < n; ++j) {  // the closed-form muscle columns
    Eigen::VectorXd a(n), b(n);
    for (int i = 0; i < n; ++i) {
      a[i] = Js(i, j) * scale[j] / scale[i];
      b[i] = Jc(i, j) * scale[j] / scale[i];
    }
    const double big = std::max(b.cwiseAbs().maxCoeff(), 1e-9);
    Eigen::Index worst;
    (a - b).cwiseAbs().maxCoeff(&worst);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), rel * big)
        << "column " << j << ", row " << worst << ": " << a[worst] << " vs " << b[worst];
  }
  // Structure: q̇ does not depend on z; muscle i's states enter only its own
  // ż rows among the z rows.
  EXPECT_EQ(Js.block(0, 10, 5, n - 10).cwiseAbs().maxCoeff(), 0.0);
  const int m = arm.num_muscles();
  for (int i = 0; i < m; ++i)
    for (int r = 0; r < m; ++r)
      if (r != i) {
        EXPECT_EQ(Js(10 + r, 10 + i), 0.0);
        EXPECT_EQ(Js(10 + m + r, 10 + m + i), 0.0);
      }
  // The mechanical columns are forward differences of the same function.
  for (int j = 0; j < 10; ++j) {
    const double big = std::max(Jc.col(j).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((Js.col(j) - Jc.col(j)).cwiseAbs().maxCoeff(), 1e-3 * big) << "column " << j;
  }
}

TEST(ArmOde, PackUnpackAndDerivativeAreSimbodys) {
  const Arm& arm = ShippedArm();
  SimTK::State s = EquilibratedStart(arm, 0.2);
  Vector5d qd;
  qd << 0.1, -0.2, 0.3, 0.05, -0.1;
  arm.SetQDot(s, qd);
  ArmOde ode(arm, s);
  EXPECT_EQ(ode.size(), 10 + 2 * arm.num_muscles());
  const Eigen::VectorXd y = ode.Pack(s);
  EXPECT_EQ(y.segment(5, 5), Eigen::VectorXd(qd));
  EXPECT_EQ(y.segment(10, arm.num_muscles()), arm.activations(s));
  EXPECT_EQ(y.tail(arm.num_muscles()), arm.fiber_lengths(s));
  SimTK::State w = s;
  ode.Unpack(y, &w);
  EXPECT_EQ(ode.Pack(w), y);
  Eigen::VectorXd f;
  ode.Derivative(0.0, y, &f);
  arm.system().realize(s, SimTK::Stage::Acceleration);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(f[k], s.getQDot()[k]);
    EXPECT_EQ(f[5 + k], s.getUDot()[k]);
  }
  for (int i = 0; i < 2 * arm.num_muscles(); ++i) EXPECT_EQ(f[10 + i], s.getZDot()[i]);
}

TEST(ArmOde, StructuredJacobianMatchesFiniteDifferencesInFreeMotion) {
  SimTK::State s = EquilibratedStart(ShippedArm(), 0.3);
  Vector5d qd;
  qd << 0.2, -0.3, 0.4, 0.1, -0.2;
  ShippedArm().SetQDot(s, qd);
  ExpectJacobiansAgree(s, 2e-4);
}

TEST(ArmOde, StructuredJacobianMatchesFiniteDifferencesInContact) {
  // 40 ms from the insertion posture: the peg has hit the bore wall.
  const Arm& arm = ShippedArm();
  ArmIntegrator integ(arm, EquilibratedStart(arm, 0.05));
  integ.StepTo(0.04);
  ASSERT_TRUE(arm.Contact(integ.state()).touching);
  ExpectJacobiansAgree(integ.state(), 2e-4);
}

// ---- partial re-realisation (ArmOde::Unpack touches only what changed; an
// excitation edit invalidates only the Acceleration stage): every result must be
// bit-identical to a full evaluation on a fresh copy of the state.

// f at (t, y) by a fresh ArmOde on a copy of `s` with every cache cleared.
Eigen::VectorXd FreshDerivative(const SimTK::State& s, double t, const Eigen::VectorXd& y) {
  SimTK::State w = s;
  w.invalidateAll(SimTK::Stage::Instance);
  ArmOde fresh(ShippedArm(), w);
  Eigen::VectorXd f;
  fresh.Derivative(t, y, &f);
  return f;
}

void ExpectBitIdentical(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) EXPECT_EQ(std::memcmp(&a[i], &b[i], sizeof(double)), 0) << "component " << i;
}

// In contact, 40 ms from the insertion posture, as the integrator leaves it.
struct InContact {
  InContact() : integ(ShippedArm(), EquilibratedStart(ShippedArm(), 0.05)) {
    integ.StepTo(0.04);
    EXPECT_TRUE(ShippedArm().Contact(integ.state()).touching);
  }
  ArmIntegrator integ;
};

TEST(ArmOde, ExcitationEditKeepsTheForcesAndGivesTheFullEvaluationsBits) {
  const Arm& arm = ShippedArm();
  const int nm = arm.num_muscles();
  InContact c;
  ArmOde ode(arm, c.integ.state());
  const double t = c.integ.time();
  const Eigen::VectorXd y = ode.Pack(c.integ.state());
  Eigen::VectorXd f0, f1;
  ode.Derivative(t, y, &f0);
  Eigen::VectorXd u(nm);
  for (int i = 0; i < nm; ++i) u[i] = 0.02 + 0.05 * i;  // some above, some below a
  arm.SetExcitations(ode.state(), u);
  ode.Invalidate();
  // Only ȧ depends on u: the forces (Dynamics stage) stay cached.
  EXPECT_EQ(ode.state().getSystemStage(), SimTK::Stage::Dynamics);
  ode.Derivative(t, y, &f1);
  ExpectBitIdentical(f1, FreshDerivative(ode.state(), t, y));
  EXPECT_EQ(f1.head(10), f0.head(10));
  EXPECT_EQ(f1.tail(nm), f0.tail(nm));
  EXPECT_NE(f1.segment(10, nm), f0.segment(10, nm));
}

TEST(ArmOde, ReserveOrStateEditFallsBackToAFullEvaluation) {
  const Arm& arm = ShippedArm();
  InContact c;
  ArmOde ode(arm, c.integ.state());
  const double t = c.integ.time();
  const Eigen::VectorXd y = ode.Pack(c.integ.state());
  Eigen::VectorXd f0, f1, f2;
  ode.Derivative(t, y, &f0);
  // Setting the same reserves again changes nothing and invalidates nothing.
  arm.SetReserveTorques(ode.state(), arm.reserve_torques(ode.state()));
  EXPECT_EQ(ode.state().getSystemStage(), SimTK::Stage::Acceleration);
  // New reserves: the forces are recomputed.
  Vector5d tau;
  tau << 0.1, -0.2, 0.05, 0.01, -0.02;
  arm.SetReserveTorques(ode.state(), tau);
  ode.Invalidate();
  EXPECT_LT(ode.state().getSystemStage(), SimTK::Stage::Dynamics);
  ode.Derivative(t, y, &f1);
  ExpectBitIdentical(f1, FreshDerivative(ode.state(), t, y));
  EXPECT_NE(f1.segment(5, 5), f0.segment(5, 5));
  // A new q̇ only (a speed column of the Jacobian): positions stay cached.
  Eigen::VectorXd yu = y;
  yu[7] += 1e-3;
  ode.Derivative(t, yu, &f2);
  ExpectBitIdentical(f2, FreshDerivative(ode.state(), t, yu));
  // Back to y, then a new q: everything is recomputed.
  Eigen::VectorXd yq = y;
  yq[1] += 1e-5;
  ode.Derivative(t, y, &f1);
  ode.Derivative(t, yq, &f2);
  ExpectBitIdentical(f2, FreshDerivative(ode.state(), t, yq));
}

}  // namespace
}  // namespace msk
