// One ARIE peg-in-hole trial under the synergy-based iterative learning controller
// (docs/method.md §2, §5; docs/trials.md).
//
// Stage 1 (RunApproach) replays the CMC approach excitations U [n_m × n_a] from the initial
// state, one column per controller tick, then holds the last column, until the touching flag
// rises (or the approach times out, AriePlanOptions). It is open loop and the same in every
// trial of a condition, so it is run once and its record and final state are shared.
// Stages 2–4 (RunAssemblyTrial) run the controller from that state at every tick t:
//   e = θ_seen − θd (stages 2–3), ė its backward difference           (Eq. 31–32)
//   h = h_fb + h_ff,  h_fb = −G (K_fb e + D_fb ė),  h_ff = the learned input of this tick
//   u = clamp(u0 + W h, u_L, u_U)                                        (Eq. 26, 30)
// with W [n_m × n_ch] the channels' excitation patterns (W^C: one signed synergy per DoF; or
// the identity for the muscle-space baseline), G [n_ch × 2], and u0 the tonic part chosen by
// the excitation law:
//   kLiteral: u0 = 0 (Eq. 26 as printed);
//   kTonic:   u0 = the posture-holding excitation at the stage-2 start state, held;
//   kPosture: u0 = PostureHold::Solve at the current state, every tick (default).
// Dysfunctional muscles are held at u_L from stage 2 on. Stage 4 (insert) drops the
// orientation control: u = u0 (InsertExcitation::kTonic) or u = u_L for every muscle
// (kMinimum, "most muscles relax"); with gains.insert set (kTonic only) it keeps the PD part
// on θd = 0 instead, h = h_fb = −G (K_fb e + D_fb ė), e = θ_seen − 0, no learning, while
// the peg's bottom-face centre is more than 1 mm below the hole's top (in the bore). With
// gains.insert_gains_in_rotate_below set, a stage-3 tick whose peg is deeper than that takes
// insert's K_fb, D_fb in h_fb too (θd, h_ff and the learning as in the rest of stage 3).
// Units: SI (s, m, rad, N); excitations dimensionless.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

#include "pipeline/control/arie_plan.h"
#include "pipeline/control/orientation_feedback.h"
#include "pipeline/control/posture_hold.h"
#include "pipeline/core/experiment.h"
#include "pipeline/model/arm.h"
#include "pipeline/sim/trial_simulator.h"

namespace msk {

enum class ExcitationLaw { kLiteral, kTonic, kPosture };
ExcitationLaw ParseExcitationLaw(const std::string& name);  // literal | tonic | posture
const char* ToString(ExcitationLaw law);
enum class InsertExcitation { kTonic, kMinimum };
InsertExcitation ParseInsertExcitation(const std::string& name);  // tonic | u_L
const char* ToString(InsertExcitation e);
PostureHoldOptions::Pivot ParseOrientationPivot(const std::string& name);  // wrist | peg-tip
const char* ToString(PostureHoldOptions::Pivot p);

struct AssemblyControllerOptions {
  double control_period = 0.01;           // T [s]
  AriePlanOptions plan;
  ExcitationLaw law = ExcitationLaw::kPosture;
  InsertExcitation insert_excitation = InsertExcitation::kTonic;
  Eigen::MatrixXd W;                      // n_m × n_ch
  Eigen::MatrixXd G;                      // n_ch × 2
  GainSet gains;                          // settle (stage 2), rotate (stage 3), insert (stage 4; deep stage-3 ticks)
  FeedbackKind feedback = FeedbackKind::kHighPrecision;
  double quantisation_step = 0.5 * 0.017453292519943295;  // [rad]
  double u_L = 0.02, u_U = 1.0;
  std::vector<bool> dysfunctional;        // n_m flags (empty = none)
  PostureHoldOptions hold;                // kTonic and kPosture (its press_force is stage 2's)
  // The press force of stages 3 and 4 [N] (stage 2 uses hold.press_force): stage 2 pushes the
  // peg into the bowl, stage 3 must let it turn there, stage 4 pushes it down the bore.
  double press_rotate = 1.0, press_insert = 2.0;
  IntegratorOptions integrator;
  // A trial is stopped (and fails) once the contact penetrates deeper than this [m]: the
  // contact model is meant for µm penetrations (docs/contact.md §7), and a peg driven
  // through a face only grinds the integrator through meaningless physics.
  double max_penetration = 1e-3;
  // Integrator steps a trial's stages 2–4 may take (TrialOptions::max_steps); a normal trial
  // takes 5 000–15 000. At 300 000 one pathological trial (a peg chattering on the hole's
  // edge) ran 567 s of wall time for nothing; 60 000 bounds it at ~1–2 min.
  long max_steps = 60000;
  int channels() const { return static_cast<int>(W.cols()); }
  void validate(int num_muscles) const;   // InputError naming the field
};

// Signals of a trial at the controller rate, one row per tick from t = 0 (stage 1 included).
struct AssemblyRecord {
  std::vector<double> t;                  // [s]
  std::vector<int> stage;                 // 1–4
  Eigen::MatrixXd q;                      // n × 5 [rad]
  Eigen::MatrixXd theta, theta_seen, theta_d, e, edot;  // n × 2 [rad], [rad/s] (e, ė 0 outside stages 2–3)
  std::vector<int> touching;
  Eigen::MatrixXd pose;                   // n × 6 [m, rad] in the hole frame
  Eigen::MatrixXd contact_force;          // n × 3 [N] on the peg, hole frame
  std::vector<double> penetration;        // [m]
  Eigen::MatrixXd h_fb, h_ff;             // n × n_ch
  Eigen::MatrixXd u, a, muscle_force;     // n × n_m (transposed when stored: [n_m, n])
  int rows() const { return static_cast<int>(t.size()); }
};

// Stage 1, shared by the trials of a condition.
struct ApproachResult {
  TrialRecord record;        // rows up to and including the tick where stage 2 begins
  SimTK::State final_state;  // the state at that tick
  double t_settle = 0;       // start of stage 2 [s]
  bool touched = false;      // stage 1 ended by touch (not by the timeout)
  TrialSummary summary;
};
ApproachResult RunApproach(const Arm& arm, const SimTK::State& initial, const Eigen::MatrixXd& approach_U,
                           const AssemblyControllerOptions& options);

// Whether a peg whose bottom-face centre is at height z in the hole frame [m] (z up, 0 at the
// hole's top) is more than depth [m] down the bore: the one depth test of the stage-3/4 gains
// and of the learning limit.
inline bool DeeperThan(double z, double depth) { return z < -depth; }

// The learning window of a trial (stages 2–3, indexed from the start of stage 2): what the
// next trial learns from.
struct LearningWindow {
  Eigen::MatrixXd e, edot;   // N × 2
  Eigen::MatrixXd h_ff;      // N × n_ch, the feed-forward this trial used
  Eigen::VectorXd z;         // N, the peg's bottom-face centre height in the hole frame [m] (< 0: in the bore)
  std::vector<ArieStage> stage_of_tick;  // N
};

struct AssemblyTrialResult {
  AssemblyRecord record;
  LearningWindow window;
  std::array<double, 4> stage_start{};  // [s]
  bool touched = false;
  TrialSummary summary;                 // of stages 2–4
};

// Stages 2–4 from the approach's final state with feed-forward h_ff [N × n_ch] (N = the
// window's ticks; zeros for the first trial). u0_tonic [n_m] is the kTonic law's held u0
// (TonicExcitation).
AssemblyTrialResult RunAssemblyTrial(const Arm& arm, const ApproachResult& approach,
                                     const AssemblyControllerOptions& options, const Eigen::MatrixXd& h_ff,
                                     const Eigen::VectorXd& u0_tonic);

// The kTonic law's u0: PostureHold at the approach's final state (at rest, q_ref = q),
// iterated with the fiber equilibrium. Zeros for kLiteral.
Eigen::VectorXd TonicExcitation(const Arm& arm, const ApproachResult& approach, const AssemblyControllerOptions& options);

// Window ticks N of the options' plan.
int LearningTicks(const AssemblyControllerOptions& options);

// Orientation (θx, θy) after holding the 2-D command v (h = G v, no feedback, no learning)
// for `horizon` s from the approach's final state, with the law's u0: one finite-difference
// probe of the sensitivity dθ/dv at the start of stage 2.
Eigen::Vector2d ProbeOrientation(const Arm& arm, const ApproachResult& approach, const AssemblyControllerOptions& options,
                                 const Eigen::VectorXd& u0_tonic, const Eigen::Vector2d& v, double horizon);

}  // namespace msk
