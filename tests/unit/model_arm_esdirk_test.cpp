// The ESDIRK integrator (pipeline/model/arm_esdirk.h) on problems with known
// answers: the tableaus' order conditions and L-stability, a stiff linear
// system against its matrix exponential, the stiff Prothero–Robinson problem
// (exact solution sin t), landing exactly on report times, Jacobian reuse,
// determinism and option validation.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>

#include "pipeline/core/error.h"
#include "pipeline/model/arm_esdirk.h"

namespace msk {
namespace {

// ---------------------------------------------------------------- tableaus

// Order conditions up to order 4 for weights w (b or d) of the tableau.
void ExpectOrderConditions(const EsdirkTableau& t, const Eigen::VectorXd& w, int order) {
  const Eigen::MatrixXd& A = t.A;
  const Eigen::VectorXd& c = t.c;
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(t.stages());
  const double tol = 1e-14;
  EXPECT_NEAR(w.dot(one), 1.0, tol) << t.name;
  if (order >= 2) {
    EXPECT_NEAR(w.dot(c), 0.5, tol) << t.name;
  }
  if (order >= 3) {
    EXPECT_NEAR(w.dot(c.cwiseProduct(c)), 1.0 / 3, tol) << t.name;
    EXPECT_NEAR(w.dot(A * c), 1.0 / 6, tol) << t.name;
  }
  if (order >= 4) {
    EXPECT_NEAR(w.dot(c.cwiseProduct(c).cwiseProduct(c)), 1.0 / 4, tol) << t.name;
    EXPECT_NEAR(w.dot(c.cwiseProduct(A * c)), 1.0 / 8, tol) << t.name;
    EXPECT_NEAR(w.dot(A * c.cwiseProduct(c)), 1.0 / 12, tol) << t.name;
    EXPECT_NEAR(w.dot(A * (A * c)), 1.0 / 24, tol) << t.name;
  }
}

// Stability function R(z) = 1 + z wᵀ(I − zA)⁻¹1 of the method with weights w.
std::complex<double> Stability(const EsdirkTableau& t, std::complex<double> z) {
  const int s = t.stages();
  const Eigen::MatrixXcd M = Eigen::MatrixXcd::Identity(s, s) - z * t.A.cast<std::complex<double>>();
  const Eigen::VectorXcd x = M.partialPivLu().solve(Eigen::VectorXcd::Ones(s));
  return 1.0 + z * t.b.cast<std::complex<double>>().dot(x);
}

class Tableaus : public ::testing::TestWithParam<int> {
 protected:
  EsdirkTableau tableau() const {
    return EsdirkTableau::OfOrder(GetParam());
  }
};

TEST_P(Tableaus, StructureAndOrderConditions) {
  const EsdirkTableau t = tableau();
  const int s = t.stages();
  EXPECT_EQ(t.order, GetParam());
  EXPECT_EQ(t.A(0, 0), 0.0);
  for (int i = 1; i < s; ++i) EXPECT_EQ(t.A(i, i), t.gamma);
  for (int i = 0; i < s; ++i) {
    for (int j = i + 1; j < s; ++j) EXPECT_EQ(t.A(i, j), 0.0);
    EXPECT_NEAR(t.A.row(i).sum(), t.c[i], 1e-15) << "row " << i;  // c_i = Σ_j a_ij
  }
  EXPECT_EQ(t.b, Eigen::VectorXd(t.A.row(s - 1).transpose()));  // stiffly accurate
  ExpectOrderConditions(t, t.b, t.order);
  ExpectOrderConditions(t, t.d, t.embedded_order);
  // The two weight vectors differ in order: some condition of the higher
  // order fails for the lower one (ARK: d is lower; TR-BDF2: b is lower).
  const int high = std::max(t.order, t.embedded_order);
  const Eigen::VectorXd& low = t.order < t.embedded_order ? t.b : t.d;
  const double c_pow = low.dot(t.c.array().pow(high - 1).matrix());
  EXPECT_GT(std::abs(c_pow - 1.0 / high), 1e-6);
  EXPECT_EQ(t.error_order(), std::min(t.order, t.embedded_order));
}

TEST_P(Tableaus, LStable) {
  const EsdirkTableau t = tableau();
  // L-stability: R(z) → 0 as z → −∞ (stiffly accurate with explicit first
  // stage: R(∞) = 0 exactly), and |R| <= 1 on the imaginary axis (A-stable).
  EXPECT_LT(std::abs(Stability(t, -1e8)), 1e-6);
  EXPECT_LT(std::abs(Stability(t, std::complex<double>(-1e6, 3e6))), 1e-4);
  for (double w = 0.01; w < 1e5; w *= 1.3) EXPECT_LE(std::abs(Stability(t, {0.0, w})), 1.0 + 1e-12) << w;
  for (double x = -0.01; x > -1e5; x *= 1.3) EXPECT_LT(std::abs(Stability(t, x)), 1.0) << x;
  // Consistency: R(z) = e^z + O(z^(p+1)).
  const double z = 1e-2;
  EXPECT_NEAR(Stability(t, z).real(), std::exp(z), 10 * std::pow(z, t.order + 1));
}

INSTANTIATE_TEST_SUITE_P(Esdirk, Tableaus, ::testing::Values(2, 3, 4));

// ---------------------------------------------------------------- problems

// y' = A y with a stiff, lightly damped oscillator (ω = 1e4, ζ = 0.02, as the
// peg contact) coupled to a slow mode; exact solution exp(At) y0.
class LinearStiff : public StiffOdeSystem {
 public:
  LinearStiff() : A_(3, 3) {
    const double w = 1e4, zeta = 0.02;
    A_ << 0, 1, 0,                     //
        -w * w, -2 * zeta * w, 100.0,  //
        0, 0, -2.0;
  }
  int size() const override { return 3; }
  void Derivative(double, const Eigen::VectorXd& y, Eigen::VectorXd* f) override {
    ++evaluations;
    *f = A_ * y;
  }
  void Jacobian(double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::MatrixXd* J) override {
    *J = A_;
  }
  Eigen::VectorXd Exact(double t, const Eigen::VectorXd& y0) const {
    Eigen::EigenSolver<Eigen::MatrixXd> es(A_);
    const Eigen::MatrixXcd V = es.eigenvectors();
    const Eigen::VectorXcd l = es.eigenvalues();
    const Eigen::VectorXcd c = V.partialPivLu().solve(y0.cast<std::complex<double>>());
    Eigen::VectorXcd y = Eigen::VectorXcd::Zero(3);
    for (int i = 0; i < 3; ++i) y += c[i] * std::exp(l[i] * t) * V.col(i);
    return y.real();
  }
  long evaluations = 0;

 private:
  Eigen::MatrixXd A_;
};

// Prothero–Robinson: y' = λ(y − sin t) + cos t, λ = −1e6; y = sin t exactly
// from y(0) = 0. The Jacobian is λ (given, or by forward differences).
class ProtheroRobinson : public StiffOdeSystem {
 public:
  int size() const override { return 1; }
  void Derivative(double t, const Eigen::VectorXd& y, Eigen::VectorXd* f) override {
    f->resize(1);
    (*f)[0] = lambda * (y[0] - std::sin(t)) + std::cos(t);
  }
  void Jacobian(double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::MatrixXd* J) override {
    *J = Eigen::MatrixXd::Constant(1, 1, lambda);
  }
  double lambda = -1e6;
};

TEST(EsdirkIntegrator, StiffLinearSystemMatchesMatrixExponential) {
  // Orders 3 and 4; TR-BDF2's global error is order 2 (TrBdf2IsSecondOrderOnProtheroRobinson):
  // with local error control its many more steps add up to ~40 tolerances.
  for (int order : {3, 4}) {
    LinearStiff sys;
    Eigen::VectorXd y0(3);
    y0 << 1e-6, 0.0, 1.0;
    const double tol = 1e-7;
    EsdirkIntegrator integ(sys, EsdirkTableau::OfOrder(order), EsdirkOptions{}, Eigen::VectorXd::Constant(3, tol));
    integ.Reset(0.0, y0);
    for (double t : {0.01, 0.1, 0.5, 1.0}) {
      integ.AdvanceTo(t);
      EXPECT_EQ(integ.t(), t);  // lands exactly
      const Eigen::VectorXd exact = sys.Exact(t, y0);
      // Global error: a few tolerances on the slow components; the fast mode
      // (excited by the slow one) is resolved to the same absolute level.
      EXPECT_NEAR(integ.y()[2], exact[2], 20 * tol) << "order " << order << " t " << t;
      EXPECT_NEAR(integ.y()[0], exact[0], 20 * tol) << "order " << order << " t " << t;
    }
    // Linear problem with the exact Jacobian: one Jacobian for the whole run.
    EXPECT_EQ(integ.stats().jacobian_evaluations, 1) << order;
    EXPECT_EQ(integ.stats().newton_failures, 0) << order;
  }
}

TEST(EsdirkIntegrator, ProtheroRobinsonFollowsTheSmoothSolution) {
  // With λ h ≫ 1 an L-stable, stiffly accurate method tracks sin t with
  // steps set by the smooth solution, not by λ: a few hundred steps for 10 s.
  for (int order : {2, 3, 4}) {
    ProtheroRobinson sys;
    EsdirkIntegrator integ(sys, EsdirkTableau::OfOrder(order), EsdirkOptions{}, Eigen::VectorXd::Constant(1, 1e-6));
    integ.Reset(0.0, Eigen::VectorXd::Zero(1));
    double worst = 0;
    for (int k = 1; k <= 100; ++k) {
      integ.AdvanceTo(0.1 * k);
      worst = std::max(worst, std::abs(integ.y()[0] - std::sin(0.1 * k)));
    }
    EXPECT_LT(worst, 1e-6) << order;
    EXPECT_LT(integ.stats().steps, 1000) << order;  // an explicit method needs > 1e6
  }
}

TEST(EsdirkIntegrator, TrBdf2IsSecondOrderOnProtheroRobinson) {
  // Fixed steps h and h/2 (max_step = initial_step = h, a tolerance loose
  // enough that no step is rejected): the error at t = 1 falls 4x. Stage
  // order 2 = order 2, so the stiff problem shows no order reduction.
  double err[2];
  for (int r = 0; r < 2; ++r) {
    const double h = r == 0 ? 0.02 : 0.01;
    ProtheroRobinson sys;
    EsdirkOptions o;
    o.initial_step = h;
    o.max_step = h;
    EsdirkIntegrator integ(sys, EsdirkTableau::TrBdf2(), o, Eigen::VectorXd::Constant(1, 1.0));
    integ.Reset(0.0, Eigen::VectorXd::Zero(1));
    integ.AdvanceTo(1.0);
    err[r] = std::abs(integ.y()[0] - std::sin(1.0));
    EXPECT_EQ(integ.stats().error_test_failures, 0) << h;
    EXPECT_GT(err[r], 1e-12) << h;  // above round-off, so the ratio means something
  }
  EXPECT_NEAR(std::log2(err[0] / err[1]), 2.0, 0.25) << err[0] << " " << err[1];
}

TEST(EsdirkIntegrator, ErrorShrinksWithTolerance) {
  // The global error of the smooth slow mode falls with the tolerance
  // (convergence of the error-controlled integration).
  LinearStiff sys;
  Eigen::VectorXd y0(3);
  y0 << 0.0, 0.0, 1.0;
  const Eigen::VectorXd exact = sys.Exact(1.0, y0);
  double previous = 1;
  for (double tol : {1e-4, 1e-6, 1e-8}) {
    EsdirkIntegrator integ(sys, EsdirkTableau::OfOrder(4), EsdirkOptions{}, Eigen::VectorXd::Constant(3, tol));
    integ.Reset(0.0, y0);
    integ.AdvanceTo(1.0);
    const double err = std::abs(integ.y()[2] - exact[2]);
    EXPECT_LT(err, 20 * tol);
    EXPECT_LT(err, previous);
    previous = err;
  }
}

TEST(EsdirkIntegrator, DeterministicAndRestartable) {
  const auto run = [](bool restart_every_call) {
    LinearStiff sys;
    Eigen::VectorXd y0(3);
    y0 << 1e-6, 0.0, 1.0;
    EsdirkIntegrator integ(sys, EsdirkTableau::OfOrder(4), EsdirkOptions{}, Eigen::VectorXd::Constant(3, 1e-6));
    integ.Reset(0.0, y0);
    for (int k = 1; k <= 20; ++k) {
      if (restart_every_call) integ.Reset(integ.t(), integ.y());
      integ.AdvanceTo(0.01 * k);
    }
    return integ.y();
  };
  const Eigen::VectorXd a = run(false), b = run(false), c = run(true);
  EXPECT_EQ(a, b);  // bit-identical
  // A restart with unchanged (t, y) keeps the step size and the predictor
  // history, so the trajectory stays at integrator accuracy.
  EXPECT_LT((a - c).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(EsdirkIntegrator, RejectsBadOptionsAndUnderflowingSteps) {
  EsdirkOptions o;
  o.newton_tolerance = 1.5;
  EXPECT_THROW(o.validate(), InputError);
  o = EsdirkOptions{};
  o.initial_step = 0;
  EXPECT_THROW(o.validate(), InputError);
  // A right-hand side that is never finite: the step shrinks below min_step.
  class Broken : public StiffOdeSystem {
   public:
    int size() const override { return 1; }
    void Derivative(double t, const Eigen::VectorXd&, Eigen::VectorXd* f) override {
      f->setConstant(1, t > 0 ? std::nan("") : 0.0);
    }
    void Jacobian(double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::MatrixXd* J) override {
      J->setZero(1, 1);
    }
  } broken;
  EsdirkIntegrator integ(broken, EsdirkTableau::OfOrder(4), EsdirkOptions{}, Eigen::VectorXd::Constant(1, 1e-6));
  integ.Reset(0.0, Eigen::VectorXd::Zero(1));
  EXPECT_THROW(integ.AdvanceTo(1.0), NumericalError);
}

}  // namespace
}  // namespace msk
