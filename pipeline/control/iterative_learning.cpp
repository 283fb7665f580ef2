#include "pipeline/control/iterative_learning.h"

#include <cmath>

#include "pipeline/core/error.h"

namespace msk {

Eigen::VectorXd FeedbackIntensity(const StageGains& g, const Eigen::MatrixXd& G, const Eigen::Vector2d& e,
                                  const Eigen::Vector2d& edot) {
  MSK_DEMAND(G.cols() == 2, "FeedbackIntensity: G must have 2 columns");
  return -G * (g.K_fb * e + g.D_fb * edot);
}

double LearningRate(const StageGains& gains, int trial) {
  MSK_DEMAND(trial >= 1, "LearningRate: trials count from 1");
  return std::exp(-gains.alpha * (trial - 1));
}

Eigen::MatrixXd LearnFeedforward(const Eigen::MatrixXd& h_ff_prev, const Eigen::MatrixXd& e_prev,
                                 const Eigen::MatrixXd& edot_prev, const std::vector<const StageGains*>& gains_of_tick,
                                 const Eigen::MatrixXd& G, int trial) {
  const Eigen::Index n = h_ff_prev.rows();
  if (e_prev.rows() != n || edot_prev.rows() != n || e_prev.cols() != 2 || edot_prev.cols() != 2 ||
      static_cast<Eigen::Index>(gains_of_tick.size()) != n || h_ff_prev.cols() != G.rows() || G.cols() != 2)
    throw InputError("", "ilc", "learning window sizes differ: h_ff " + std::to_string(n) + "x" +
                                    std::to_string(h_ff_prev.cols()) + ", e " + std::to_string(e_prev.rows()) +
                                    ", gains " + std::to_string(gains_of_tick.size()));
  if (trial < 2) throw InputError("", "ilc", "the first trial has no feed-forward to learn from");
  Eigen::MatrixXd h = h_ff_prev;
  for (Eigen::Index j = 0; j < n; ++j) {
    const StageGains& g = *gains_of_tick[static_cast<size_t>(j)];
    const Eigen::Index next = std::min<Eigen::Index>(j + 1, n - 1);  // e^{k−1}(t+1)
    const Eigen::Vector2d correction = g.K_ff * e_prev.row(next).transpose() + g.D_ff * edot_prev.row(next).transpose();
    h.row(j) -= LearningRate(g, trial) * (G * correction).transpose();
  }
  return h;
}

Eigen::MatrixXd ZeroPhaseLowPass(const Eigen::MatrixXd& x, double cutoff_hz, double dt) {
  if (!(cutoff_hz > 0) || !std::isfinite(cutoff_hz)) throw InputError("", "ilc/q_filter_hz", "expected a cutoff > 0 Hz");
  if (!(dt > 0) || !std::isfinite(dt)) throw InputError("", "controller/rate_hz", "expected a sample interval > 0 s");
  const double a = 1 - std::exp(-2 * M_PI * cutoff_hz * dt);
  Eigen::MatrixXd y = x;
  const Eigen::Index n = x.rows();
  if (n == 0) return y;
  for (Eigen::Index c = 0; c < y.cols(); ++c) {
    for (Eigen::Index j = 1; j < n; ++j) y(j, c) = y(j - 1, c) + a * (y(j, c) - y(j - 1, c));
    for (Eigen::Index j = n - 2; j >= 0; --j) y(j, c) = y(j + 1, c) + a * (y(j, c) - y(j + 1, c));
  }
  return y;
}

}  // namespace msk
