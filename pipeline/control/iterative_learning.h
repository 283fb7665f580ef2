// The intensity law of the synergy-based iterative learning controller (docs/method.md §5):
//   h(t)    = h_fb(t) + h_ff(t)                                                (Eq. 30)
//   h_fb(t) = −G·[K_fb e(t) + D_fb ė(t)]                                        (Eq. 31–32)
//   h_ff^1  = 0,
//   h_ff^k(t) = h_ff^{k−1}(t) − l_r^k G·[K_ff e^{k−1}(t+1) + D_ff ė^{k−1}(t+1)],
//   l_r^k = exp(−α(k − 1))                                                      (Eq. 33–34)
// e = θ_seen − θd [rad] (2: θx, θy), h [n_channels] dimensionless. G [n_channels × 2] maps the
// orientation error onto the channels: the identity for the synergy controller (one intensity
// per DoF, the paper's diagonal gains), a muscle map for the muscle-space baseline. The gains
// (K_fb [1/rad], D_fb [s/rad], K_ff, D_ff, α) are those of the ARIE stage the tick belongs to
// (settle or rotate, the paper's tables; the controller may take stage 4's K_fb, D_fb for a
// stage-3 tick deep in the bore, GainSet::insert_gains_in_rotate_below, never for learning).
// "t + 1" is the next controller tick; the learning window is stages 2–3 indexed from the
// start of stage 2, and its last sample stands in for the one after it.
//
// Q-filter (optional, `ilc.q_filter_hz`; absent = Eq. 33 as printed): h_ff^k = Q[h_ff^k] with
// Q a zero-phase low-pass, the standard robustness filter of ILC (Bristow, Tharayil & Alleyne
// 2006, IEEE Control Systems 26(3)): the update of Eq. 33 adds the error's high-frequency
// content (the D_ff·ė term, the 0.5° quantiser's steps) trial after trial where the arm does
// not follow it, and without Q it grows until the trial fails (measured: docs/trials.md §5).
#pragma once

#include <Eigen/Core>

#include <vector>

#include "pipeline/core/experiment.h"

namespace msk {

// Eq. 31–32 at one tick. e, edot [2]; returns h_fb [G.rows()].
Eigen::VectorXd FeedbackIntensity(const StageGains& gains, const Eigen::MatrixXd& G, const Eigen::Vector2d& e,
                                  const Eigen::Vector2d& edot);

// The learning rate of trial k ≥ 1 (Eq. 34).
double LearningRate(const StageGains& gains, int trial);

// Eq. 33–34: h_ff of trial k (≥ 2) from trial k−1's feed-forward h_ff_prev [N × n_channels],
// error e_prev and rate edot_prev [N × 2] over the learning window, with gains_of_tick[j] the
// gains of window tick j (N entries). Throws InputError on mismatched sizes.
Eigen::MatrixXd LearnFeedforward(const Eigen::MatrixXd& h_ff_prev, const Eigen::MatrixXd& e_prev,
                                 const Eigen::MatrixXd& edot_prev, const std::vector<const StageGains*>& gains_of_tick,
                                 const Eigen::MatrixXd& G, int trial);

// Zero-phase low-pass Q of each column of x [N × m], sampled every `dt` s: the first-order
// filter y_j = y_{j−1} + a (x_j − y_{j−1}), a = 1 − exp(−2π f_c dt), run forwards and then
// backwards, each pass started at rest on its first sample (a constant passes unchanged).
// Gain at frequency f (interior, away from the ends): |a / (1 − (1 − a) e^{−i2πf dt})|²,
// phase 0. Throws InputError unless f_c > 0 and dt > 0.
Eigen::MatrixXd ZeroPhaseLowPass(const Eigen::MatrixXd& x, double cutoff_hz, double dt);

}  // namespace msk
