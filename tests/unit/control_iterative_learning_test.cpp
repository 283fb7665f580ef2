// The ILC law of pipeline/control/iterative_learning.h (Eq. 30–34) against a linear plant
// whose exact input is known: the learned feed-forward must converge to it, and the error to 0.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "pipeline/control/iterative_learning.h"
#include "pipeline/core/error.h"

namespace msk {
namespace {

StageGains Gains(double K_ff, double D_ff, double alpha) {
  StageGains g;
  g.K_fb = 0;
  g.D_fb = 0;
  g.K_ff = K_ff;
  g.D_ff = D_ff;
  g.alpha = alpha;
  return g;
}

TEST(IterativeLearning, FeedbackIsProportionalDerivativeThroughTheChannelMap) {
  StageGains g;
  g.K_fb = 2.0;
  g.D_fb = 0.5;
  Eigen::MatrixXd G(3, 2);
  G << 1, 0, 0, 1, 0.5, -0.5;
  const Eigen::VectorXd h = FeedbackIntensity(g, G, Eigen::Vector2d(0.1, -0.2), Eigen::Vector2d(1.0, 0.0));
  // −G (K e + D ė) = −G (0.2 + 0.5, −0.4) = −G (0.7, −0.4)
  EXPECT_NEAR(h[0], -0.7, 1e-15);
  EXPECT_NEAR(h[1], 0.4, 1e-15);
  EXPECT_NEAR(h[2], -(0.35 + 0.2), 1e-15);
}

TEST(IterativeLearning, LearningRateDecaysExponentially) {
  const StageGains g = Gains(1, 0, 0.1);
  EXPECT_DOUBLE_EQ(LearningRate(g, 1), 1.0);
  EXPECT_NEAR(LearningRate(g, 11), std::exp(-1.0), 1e-15);
  EXPECT_THROW(LearningRate(g, 0), InternalError);
}

// Plant: two decoupled channels with one tick of delay, y_c(j+1) = a_c y_c(j) + b_c u_c(j),
// y(0) = 0; reference r(j). e = y − r. The ILC update u^k(j) = u^{k−1}(j) − L G_cc e^{k−1}(j+1)
// (Eq. 33 with K_ff = L, D_ff = 0, α = 0, G diagonal) converges to the unique input that
// tracks r exactly, u*(j) = (r(j+1) − a r(j))/b, when |1 − L G_cc b_c| < 1 (the classic
// first-order ILC condition for a plant of relative degree 1; the error map is lower
// triangular with that diagonal, so the window's errors die out one after the other).
TEST(IterativeLearning, ConvergesToTheExactInputOfALinearPlant) {
  const int N = 30;
  const double a[2] = {0.5, 0.3}, b[2] = {0.5, 2.0};
  Eigen::MatrixXd r(N, 2), u_exact(N, 2);
  for (int j = 0; j < N; ++j)
    for (int c = 0; c < 2; ++c) r(j, c) = (c == 0 ? 0.2 : -0.1) * std::sin(0.1 * j) * (j > 0);
  for (int j = 0; j + 1 < N; ++j)
    for (int c = 0; c < 2; ++c) u_exact(j, c) = (r(j + 1, c) - a[c] * r(j, c)) / b[c];
  const auto simulate = [&](const Eigen::MatrixXd& u) {
    Eigen::MatrixXd e(N, 2);
    for (int c = 0; c < 2; ++c) {
      double y = 0;
      for (int j = 0; j < N; ++j) {
        e(j, c) = y - r(j, c);
        y = a[c] * y + b[c] * u(j, c);
      }
    }
    return e;
  };
  const StageGains g = Gains(1.0, 0.0, 0.0);
  const std::vector<const StageGains*> gains(N, &g);
  Eigen::Matrix2d G = Eigen::Matrix2d::Zero();
  G(0, 0) = 1.6;  // 1 − 1.6·0.5 = 0.2
  G(1, 1) = 0.4;  // 1 − 0.4·2 = 0.2
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(N, 2);
  Eigen::MatrixXd e = simulate(u);
  const double e0 = e.cwiseAbs().maxCoeff();
  ASSERT_GT(e0, 0.01);
  for (int k = 2; k <= 200; ++k) {
    u = LearnFeedforward(u, e, Eigen::MatrixXd::Zero(N, 2), gains, G, k);
    e = simulate(u);
  }
  EXPECT_LT(e.cwiseAbs().maxCoeff(), 1e-9 * e0 + 1e-12);
  // The last tick has no "t + 1" inside the window: everything before it is learned exactly.
  EXPECT_LT((u - u_exact).topRows(N - 1).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(IterativeLearning, DecayingRateFreezesTheFeedForward) {
  // With α > 0 the total correction is bounded by Σ l_r^k = 1/(1 − e^−α): a constant error
  // e moves h_ff by at most K_ff e /(1 − e^−α).
  const int N = 5;
  const StageGains g = Gains(0.1, 0.0, 0.5);
  const std::vector<const StageGains*> gains(N, &g);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(N, 2);
  const Eigen::MatrixXd e = Eigen::MatrixXd::Constant(N, 2, 1.0);
  for (int k = 2; k <= 200; ++k) h = LearnFeedforward(h, e, Eigen::MatrixXd::Zero(N, 2), gains, Eigen::Matrix2d::Identity(), k);
  double bound = 0;
  for (int k = 2; k <= 200; ++k) bound += 0.1 * std::exp(-0.5 * (k - 1));
  EXPECT_NEAR(h(0, 0), -bound, 1e-12);
}

TEST(IterativeLearning, UsesTheNextTickAndTheStageGainsOfEachTick) {
  const int N = 4;
  const StageGains settle = Gains(1.0, 0.5, 0.0), rotate = Gains(2.0, 0.0, 0.0);
  const std::vector<const StageGains*> gains = {&settle, &settle, &rotate, &rotate};
  Eigen::MatrixXd e(N, 2), edot(N, 2);
  e << 1, 0, 2, 0, 3, 0, 4, 0;
  edot << 0, 0, 10, 0, 20, 0, 30, 0;
  const Eigen::MatrixXd h = LearnFeedforward(Eigen::MatrixXd::Zero(N, 2), e, edot, gains, Eigen::Matrix2d::Identity(), 2);
  EXPECT_DOUBLE_EQ(h(0, 0), -(1.0 * 2 + 0.5 * 10));  // tick 0 learns from tick 1 with stage-2 gains
  EXPECT_DOUBLE_EQ(h(1, 0), -(1.0 * 3 + 0.5 * 20));
  EXPECT_DOUBLE_EQ(h(2, 0), -(2.0 * 4));             // stage-3 gains
  EXPECT_DOUBLE_EQ(h(3, 0), -(2.0 * 4));             // last tick: its own sample stands in
  EXPECT_DOUBLE_EQ(h(0, 1), 0.0);
}

TEST(IterativeLearning, RefusesMismatchedWindows) {
  const StageGains g = Gains(1, 0, 0);
  const std::vector<const StageGains*> gains(3, &g);
  EXPECT_THROW(LearnFeedforward(Eigen::MatrixXd::Zero(3, 2), Eigen::MatrixXd::Zero(4, 2), Eigen::MatrixXd::Zero(3, 2), gains,
                                Eigen::Matrix2d::Identity(), 2),
               InputError);
  EXPECT_THROW(LearnFeedforward(Eigen::MatrixXd::Zero(3, 2), Eigen::MatrixXd::Zero(3, 2), Eigen::MatrixXd::Zero(3, 2), gains,
                                Eigen::Matrix2d::Identity(), 1),
               InputError);
}

TEST(QFilter, PassesAConstantAndAttenuatesASineByTheAnalyticGainWithoutPhase) {
  const double dt = 0.01, fc = 2.0, a = 1 - std::exp(-2 * M_PI * fc * dt);
  const int N = 2000;
  Eigen::MatrixXd x(N, 2);
  const double f = 5.0, w = 2 * M_PI * f * dt;
  for (int j = 0; j < N; ++j) x(j, 0) = 0.3, x(j, 1) = std::cos(w * j);
  const Eigen::MatrixXd y = ZeroPhaseLowPass(x, fc, dt);
  for (int j = 0; j < N; ++j) EXPECT_NEAR(y(j, 0), 0.3, 1e-15);
  // |H(f)|² of the forward-backward first-order filter; zero phase: y = g·cos in the interior.
  const double g = std::pow(std::abs(a / (1.0 - (1 - a) * std::exp(std::complex<double>(0, -w)))), 2);
  for (int j = 500; j < 1500; ++j) EXPECT_NEAR(y(j, 1), g * std::cos(w * j), 1e-9) << j;
  EXPECT_LT(g, 0.2);  // 5 Hz through a 2 Hz Q: what the filter is for
}

TEST(QFilter, IsSymmetricOnASymmetricPulseAndRefusesBadCutoffs) {
  const int N = 401;
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(N, 1);
  x(200, 0) = 1;
  const Eigen::MatrixXd y = ZeroPhaseLowPass(x, 3.0, 0.01);
  for (int d = 1; d < 150; ++d) EXPECT_NEAR(y(200 - d, 0), y(200 + d, 0), 1e-12) << d;
  EXPECT_NEAR(y.sum(), 1.0, 1e-6);  // unit DC gain
  EXPECT_THROW(ZeroPhaseLowPass(x, 0.0, 0.01), InputError);
  EXPECT_THROW(ZeroPhaseLowPass(x, std::nan(""), 0.01), InputError);
  EXPECT_THROW(ZeroPhaseLowPass(x, 1.0, 0.0), InputError);
}

}  // namespace
}  // namespace msk
