// NextFeedforward's depth limit (ilc.learn_above_depth_mm, pipeline/sim/assembly_options.h):
// ticks whose peg was deeper than the limit in the bore contribute no error, so h_ff keeps its
// value there, and every other tick is updated exactly as Eq. 33 without the limit. Oracle:
// Eq. 33 by hand, h_ff^k(j) = h_ff^{k−1}(j) − l_r G [K_ff e(j+1) + D_ff ė(j+1)].
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pipeline/core/error.h"
#include "pipeline/sim/assembly_options.h"

namespace msk {
namespace {

TEST(LearningDepth, TicksDeeperThanTheLimitKeepTheirFeedforward) {
  const int N = 8;
  StageGains g;
  g.K_ff = 0.6;
  g.D_ff = 0.06;
  g.alpha = 0.05;
  const std::vector<const StageGains*> gains(N, &g);
  AssemblyControllerOptions o;
  o.G = Eigen::MatrixXd::Identity(2, 2);
  LearningWindow w;
  w.e = Eigen::MatrixXd(N, 2);
  w.edot = Eigen::MatrixXd(N, 2);
  w.h_ff = Eigen::MatrixXd(N, 2);
  w.z = Eigen::VectorXd(N);
  for (int j = 0; j < N; ++j) {
    w.e.row(j) << 0.01 * (j + 1), -0.02 * (j % 3);
    w.edot.row(j) << 0.1 * std::sin(j), 0.05 * j;
    w.h_ff.row(j) << 0.1 * j, -0.03 * j;
    w.z[j] = j < 4 ? -0.001 : -0.009;  // 1 mm deep for ticks 0–3, 9 mm from tick 4 on
  }
  const int k = 3;
  const double lr = std::exp(-g.alpha * (k - 1));
  const Eigen::MatrixXd free = NextFeedforward(w, gains, o, k, std::nullopt);
  const Eigen::MatrixXd limited = NextFeedforward(w, gains, o, k, std::nullopt, 0.005);
  for (int j = 0; j < N; ++j) {
    const int n = std::min(j + 1, N - 1);  // "t + 1"; the last sample stands in for the one after it
    const Eigen::RowVector2d step = lr * (g.K_ff * w.e.row(n) + g.D_ff * w.edot.row(n));
    EXPECT_NEAR((free.row(j) - (w.h_ff.row(j) - step)).norm(), 0, 1e-15) << "tick " << j;
    if (w.z[n] < -0.005)
      EXPECT_EQ(limited.row(j), w.h_ff.row(j)) << "tick " << j << " learns from a tick 9 mm deep";
    else
      EXPECT_EQ(limited.row(j), free.row(j)) << "tick " << j;
  }
  // Shallower than every tick: the limit changes nothing.
  EXPECT_EQ(NextFeedforward(w, gains, o, k, std::nullopt, 0.02), free);
}

TEST(LearningDepth, AWindowWithoutDepthsIsRefused) {
  StageGains g;
  const std::vector<const StageGains*> gains(3, &g);
  AssemblyControllerOptions o;
  o.G = Eigen::MatrixXd::Identity(2, 2);
  LearningWindow w;
  w.e = w.edot = w.h_ff = Eigen::MatrixXd::Zero(3, 2);
  EXPECT_ANY_THROW(NextFeedforward(w, gains, o, 2, std::nullopt, 0.005));
}

}  // namespace
}  // namespace msk
