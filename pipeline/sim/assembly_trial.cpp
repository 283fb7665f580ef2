#include "pipeline/model/simbody_guard.h"

#include "pipeline/sim/assembly_trial.h"

#include <cmath>
#include <memory>

#include "pipeline/control/iterative_learning.h"
#include "pipeline/core/error.h"

namespace msk {

ExcitationLaw ParseExcitationLaw(const std::string& name) {
  if (name == "literal") return ExcitationLaw::kLiteral;
  if (name == "tonic") return ExcitationLaw::kTonic;
  if (name == "posture") return ExcitationLaw::kPosture;
  throw InputError("", "excitation_law", "expected literal, tonic or posture, got \"" + name + "\"");
}

const char* ToString(ExcitationLaw law) {
  switch (law) {
    case ExcitationLaw::kLiteral: return "literal";
    case ExcitationLaw::kTonic: return "tonic";
    case ExcitationLaw::kPosture: return "posture";
  }
  return "?";
}

InsertExcitation ParseInsertExcitation(const std::string& name) {
  if (name == "tonic") return InsertExcitation::kTonic;
  if (name == "u_L") return InsertExcitation::kMinimum;
  throw InputError("", "insert_excitation", "expected tonic or u_L, got \"" + name + "\"");
}

PostureHoldOptions::Pivot ParseOrientationPivot(const std::string& name) {
  if (name == "wrist") return PostureHoldOptions::Pivot::kWrist;
  if (name == "peg-tip") return PostureHoldOptions::Pivot::kPegTip;
  throw InputError("", "orientation_pivot", "expected wrist or peg-tip, got \"" + name + "\"");
}

const char* ToString(PostureHoldOptions::Pivot p) { return p == PostureHoldOptions::Pivot::kWrist ? "wrist" : "peg-tip"; }

const char* ToString(InsertExcitation e) { return e == InsertExcitation::kTonic ? "tonic" : "u_L"; }

// Stage-4 feedback acts while the peg's bottom-face centre is this far below the hole's top
// [m]: deeper than any penetration (µm) and than a rim resting in the mouth, so the peg is in
// the bore.
constexpr double kInsertFeedbackDepth = 1e-3;

void AssemblyControllerOptions::validate(int num_muscles) const {
  if (!(control_period > 0) || !std::isfinite(control_period))
    throw InputError("", "control_period", "expected a period > 0 s");
  plan.validate();
  if (W.rows() != num_muscles || W.cols() < 1 || !W.allFinite())
    throw InputError("", "W", "expected a finite " + std::to_string(num_muscles) + " x n_channels matrix, got " +
                                  std::to_string(W.rows()) + " x " + std::to_string(W.cols()));
  if (G.rows() != W.cols() || G.cols() != 2 || !G.allFinite())
    throw InputError("", "G", "expected a finite n_channels x 2 matrix");
  if (!(u_L >= 0 && u_L < u_U && u_U <= 1)) throw InputError("", "excitation_limits", "expected 0 <= u_L < u_U <= 1");
  if (!dysfunctional.empty() && static_cast<int>(dysfunctional.size()) != num_muscles)
    throw InputError("", "dysfunctional_muscles", "expected one flag per muscle");
  if (!(quantisation_step > 0)) throw InputError("", "quantisation_step", "expected a step > 0 rad");
  if (!(max_penetration > 0)) throw InputError("", "max_penetration", "expected a depth > 0 m");
  hold.validate();
  if (!(press_rotate >= 0) || !(press_insert >= 0) || !std::isfinite(press_rotate + press_insert))
    throw InputError("", "press_force", "expected forces >= 0 N");
  if (gains.insert) {
    if (!(gains.insert->K_fb >= 0) || !(gains.insert->D_fb >= 0) || !std::isfinite(gains.insert->K_fb + gains.insert->D_fb))
      throw InputError("", "gains/insert", "expected K_fb, D_fb >= 0");
    if (insert_excitation == InsertExcitation::kMinimum)
      throw InputError("", "gains/insert", "stage-4 orientation feedback needs insert_excitation tonic (u_L holds every muscle)");
  }
  if (const auto& d = gains.insert_gains_in_rotate_below) {
    if (!gains.insert) throw InputError("", "gains/insert/in_rotate_below_mm", "needs the insert gains K_fb, D_fb");
    if (!(*d > kInsertFeedbackDepth) || !std::isfinite(*d))
      throw InputError("", "gains/insert/in_rotate_below_mm", "expected a depth > 1 mm");
  }
}

int LearningTicks(const AssemblyControllerOptions& o) {
  return static_cast<int>(std::lround((o.plan.settle_duration + o.plan.rotate_duration) / o.control_period));
}

namespace {

TrialOptions TrialOptionsFor(const AssemblyControllerOptions& o, double duration) {
  TrialOptions t;
  t.duration = duration;
  t.control_period = o.control_period;
  t.integrator = o.integrator;
  t.max_steps = o.max_steps;
  return t;
}

bool IsDysfunctional(const AssemblyControllerOptions& o, int i) {
  return !o.dysfunctional.empty() && o.dysfunctional[static_cast<size_t>(i)];
}

Eigen::Vector2d Orientation(const PegPose& p) { return {p.theta_x, p.theta_y}; }

PostureHoldOptions HoldOptions(const AssemblyControllerOptions& o) {
  PostureHoldOptions h = o.hold;
  h.excitation_min = o.u_L;
  h.excitation_max = o.u_U;
  return h;
}

Eigen::VectorXd Clamp(const AssemblyControllerOptions& o, Eigen::VectorXd u) {
  u = u.cwiseMax(o.u_L).cwiseMin(o.u_U);
  for (Eigen::Index i = 0; i < u.size(); ++i)
    if (IsDysfunctional(o, static_cast<int>(i))) u[i] = o.u_L;
  return u;
}

// The tonic part of stages 2–4, tick by tick.
class TonicPart {
 public:
  TonicPart(const Arm& arm, const AssemblyControllerOptions& o, const Eigen::VectorXd& u0_tonic, const Vector5d& q_ref)
      : o_(o), u0_(u0_tonic), q_ref_(q_ref) {
    if (o.law == ExcitationLaw::kPosture)
      hold_ = std::make_unique<PostureHold>(arm.spec(), HoldOptions(o), o.dysfunctional);
    if (o.law == ExcitationLaw::kLiteral) u0_ = Eigen::VectorXd::Zero(arm.num_muscles());
  }
  // u0 at the observed state with the stage's press force. The impedance pulls towards the
  // posture at the start of the current stage (stage 2 moves the peg ~40 mm into the bowl:
  // holding on to the stage-2 start would pull it back out in stage 3); in stage 4 only its
  // damping acts (the peg must go down the bore).
  // h: the orientation command of this tick (n_ch; the hold may compensate its side effects).
  const Eigen::VectorXd& At(const ControlInput& in, ArieStage stage, const Eigen::VectorXd& h) {
    const bool insert = stage == ArieStage::kInsert;
    if (stage != stage_) {
      stage_ = stage;
      q_ref_ = in.q;
    }
    const double press = insert ? o_.press_insert : stage == ArieStage::kRotate ? o_.press_rotate : o_.hold.press_force;
    if (hold_) {
      // Only the peg-tip pivot uses the command: its excitation increment on top of the
      // previous tick's u0, clamped as the controller will clamp it.
      Eigen::VectorXd du;
      if (o_.hold.pivot == PostureHoldOptions::Pivot::kPegTip)
        du = Clamp(o_, u0_ + o_.W * h) - u0_.cwiseMax(o_.u_L).cwiseMin(o_.u_U);
      u0_ = hold_->Solve(in.q, in.qdot, insert ? in.q : q_ref_, u0_, press, du);
    }
    return u0_;
  }

 private:
  const AssemblyControllerOptions& o_;
  Eigen::VectorXd u0_;
  Vector5d q_ref_;
  ArieStage stage_ = ArieStage::kSettle;
  std::unique_ptr<PostureHold> hold_;
};

}  // namespace

ApproachResult RunApproach(const Arm& arm, const SimTK::State& initial, const Eigen::MatrixXd& U,
                           const AssemblyControllerOptions& o) {
  o.validate(arm.num_muscles());
  if (U.rows() != arm.num_muscles() || U.cols() < 1 || !U.allFinite())
    throw InputError("", "approach/U", "expected finite excitations [" + std::to_string(arm.num_muscles()) + " x n]");
  AriePlanner planner(o.plan);
  const OrientationFeedback feedback(o.feedback, o.quantisation_step);
  const double t0 = initial.getTime();
  ApproachResult r;
  const Controller replay = [&](const ControlInput& in, ControlOutput& out) {
    const long k = std::lround((in.t - t0) / o.control_period);
    const bool exhausted = k >= U.cols() - 1;
    out.excitations = U.col(std::min<long>(k, U.cols() - 1));
    if (planner.Update(in.t - t0, exhausted, in.touching, feedback.Seen(Orientation(in.pose))) != ArieStage::kApproach) {
      r.touched = in.touching;
      out.stop = true;
    }
  };
  const double longest = (U.cols() - 1) * o.control_period + o.plan.approach_timeout + o.control_period;
  r.summary = RunTrial(arm, initial, TrialOptionsFor(o, longest), replay, &r.record);
  if (r.summary.status == TrialSummary::Status::kIntegratorFailed)
    throw NumericalError("stage 1 (approach): " + r.summary.message);
  if (r.summary.status != TrialSummary::Status::kStoppedByController)
    throw NumericalError("stage 1 (approach) did not end within " + FormatNumber(longest) + " s");
  r.final_state = r.summary.final_state;
  r.t_settle = r.final_state.getTime() - t0;
  return r;
}

Eigen::VectorXd TonicExcitation(const Arm& arm, const ApproachResult& approach, const AssemblyControllerOptions& o) {
  if (o.law == ExcitationLaw::kLiteral) return Eigen::VectorXd::Zero(arm.num_muscles());
  PostureHoldOptions h = HoldOptions(o);
  h.iterations = 4;  // a static solve, done once: iterate the fiber equilibrium
  PostureHold hold(arm.spec(), h, o.dysfunctional);
  const Vector5d q = arm.q(approach.final_state);
  return hold.Solve(q, Vector5d::Zero(), q, arm.activations(approach.final_state));
}

AssemblyTrialResult RunAssemblyTrial(const Arm& arm, const ApproachResult& approach,
                                     const AssemblyControllerOptions& o, const Eigen::MatrixXd& h_ff,
                                     const Eigen::VectorXd& u0_tonic) {
  o.validate(arm.num_muscles());
  const int nm = arm.num_muscles(), nch = o.channels();
  const int N = LearningTicks(o);
  if (h_ff.rows() != N || h_ff.cols() != nch || !h_ff.allFinite())
    throw InputError("", "h_ff", "expected a finite " + std::to_string(N) + " x " + std::to_string(nch) + " feed-forward");
  if (u0_tonic.size() != nm) throw InputError("", "u0", "expected " + std::to_string(nm) + " excitations");

  const double t0 = approach.final_state.getTime() - approach.t_settle;  // trial start
  const OrientationFeedback feedback(o.feedback, o.quantisation_step);
  AriePlanner planner(o.plan);
  const Eigen::Vector2d theta2 = feedback.Seen(Orientation(arm.PegPoseInHole(approach.final_state)));
  planner.BeginSettle(0.0, approach.t_settle, approach.touched, theta2);
  ErrorRate rate(o.control_period);
  TonicPart tonic(arm, o, u0_tonic, arm.q(approach.final_state));

  AssemblyTrialResult r;
  r.touched = approach.touched;
  LearningWindow& w = r.window;
  w.e = Eigen::MatrixXd::Zero(N, 2);
  w.edot = Eigen::MatrixXd::Zero(N, 2);
  w.h_ff = h_ff;
  w.z = Eigen::VectorXd::Zero(N);
  w.stage_of_tick.assign(static_cast<size_t>(N), ArieStage::kSettle);
  for (int j = 0; j < N; ++j)
    if (j * o.control_period >= o.plan.settle_duration - 1e-9) w.stage_of_tick[static_cast<size_t>(j)] = ArieStage::kRotate;

  struct Row {
    int stage;
    Eigen::Vector2d seen, desired, e, edot;
    Eigen::VectorXd h_fb, h_ff;
  };
  std::vector<Row> log;
  const Eigen::VectorXd zero_ch = Eigen::VectorXd::Zero(nch);
  const Controller control = [&](const ControlInput& in, ControlOutput& out) {
    const double t = in.t - t0;
    const Eigen::Vector2d seen = feedback.Seen(Orientation(in.pose));
    const ArieStage stage = planner.Update(t, true, in.touching, seen);
    const bool active = stage == ArieStage::kSettle || stage == ArieStage::kRotate;
    const bool insert_feedback = stage == ArieStage::kInsert && o.gains.insert.has_value();
    // Stage 4 straightens a peg that is in the bore; one left on the top face (a failed trial)
    // is not turned: there the D term on a bouncing peg kicked the arm (0.055 mm penetration).
    // e and ė are still recorded there.
    const bool commanded = active || (insert_feedback && DeeperThan(in.pose.z, kInsertFeedbackDepth));
    // Stage 3 with the peg deep in the bore (its jam there, docs/trials.md §2, §5.3): the insert gains.
    const auto& bore = o.gains.insert_gains_in_rotate_below;
    const bool rotate_in_bore = stage == ArieStage::kRotate && bore && DeeperThan(in.pose.z, *bore);
    Row row{static_cast<int>(stage), seen, planner.DesiredOrientation(t), Eigen::Vector2d::Zero(),
            Eigen::Vector2d::Zero(), zero_ch, zero_ch};
    if (active || insert_feedback) {
      row.e = seen - row.desired;  // Eq. 31 (θd = 0 in stage 4)
      row.edot = rate.Update(row.e);
      const bool insert_pd = insert_feedback || rotate_in_bore;  // both imply gains.insert
      const StageGains& g = insert_pd ? *o.gains.insert : stage == ArieStage::kSettle ? o.gains.settle : o.gains.rotate;
      if (commanded) row.h_fb = FeedbackIntensity(g, o.G, row.e, row.edot);
      const int j = planner.LearningIndex(t, o.control_period);
      if (j >= 0) {
        row.h_ff = h_ff.row(j).transpose();
        w.e.row(j) = row.e.transpose();
        w.edot.row(j) = row.edot.transpose();
        w.z[j] = in.pose.z;
      }
    }
    const Eigen::VectorXd h = row.h_fb + row.h_ff;
    const Eigen::VectorXd& u0 = tonic.At(in, stage, h);
    if (stage == ArieStage::kInsert && o.insert_excitation == InsertExcitation::kMinimum)
      out.excitations = Eigen::VectorXd::Constant(nm, o.u_L);
    else
      out.excitations = Clamp(o, u0 + o.W * h);  // Eq. 26, 30
    log.push_back(std::move(row));
    if (in.max_penetration > o.max_penetration) out.stop = true;
  };
  const double duration = o.plan.settle_duration + o.plan.rotate_duration + o.plan.insert_duration;
  TrialRecord rec;
  r.summary = RunTrial(arm, approach.final_state, TrialOptionsFor(o, duration), control, &rec);
  r.stage_start = planner.stage_starts();
  if (r.summary.status == TrialSummary::Status::kStoppedByController)
    r.summary.message = "stopped at t = " + FormatNumber(r.summary.final_state.getTime() - t0) +
                        " s: contact penetration above " + FormatNumber(o.max_penetration * 1e3) + " mm";

  // One record from t = 0: stage 1's rows (its last row is stage 2's first tick) then ours.
  const TrialRecord& a = approach.record;
  const int n1 = a.rows() - 1, n2 = rec.rows(), n = n1 + n2;
  AssemblyRecord& out = r.record;
  out.t.resize(static_cast<size_t>(n));
  out.stage.resize(static_cast<size_t>(n));
  out.touching.resize(static_cast<size_t>(n));
  out.penetration.resize(static_cast<size_t>(n));
  for (Eigen::MatrixXd* m : {&out.theta, &out.theta_seen, &out.theta_d, &out.e, &out.edot}) m->setZero(n, 2);
  out.q.resize(n, 5);
  out.pose.resize(n, 6);
  out.contact_force.resize(n, 3);
  out.h_fb.setZero(n, nch);
  out.h_ff.setZero(n, nch);
  out.u.resize(n, nm);
  out.a.resize(n, nm);
  out.muscle_force.resize(n, nm);
  const auto copy = [&](const TrialRecord& src, int from, int count, int at) {
    for (int i = 0; i < count; ++i) {
      const int s = from + i, d = at + i;
      out.t[static_cast<size_t>(d)] = src.t[static_cast<size_t>(s)] - t0;
      out.touching[static_cast<size_t>(d)] = src.touching[static_cast<size_t>(s)];
      out.penetration[static_cast<size_t>(d)] = src.max_penetration[static_cast<size_t>(s)];
      out.q.row(d) = src.q.row(s);
      out.pose.row(d) = src.pose.row(s);
      out.contact_force.row(d) = src.contact_force.row(s);
      out.u.row(d) = src.excitations.row(s);
      out.a.row(d) = src.activations.row(s);
      out.muscle_force.row(d) = src.tendon_forces.row(s);
      out.theta.row(d) = src.pose.block<1, 2>(s, 3);
    }
  };
  copy(a, 0, n1, 0);
  copy(rec, 0, n2, n1);
  for (int d = 0; d < n1; ++d) {
    out.stage[static_cast<size_t>(d)] = 1;
    out.theta_seen.row(d) = feedback.Seen(out.theta.row(d).transpose()).transpose();
    out.theta_d.row(d) = out.theta_seen.row(d);  // no orientation target in stage 1: e = 0
  }
  for (int i = 0; i < n2; ++i) {
    // The last record row is the final state, after the last controller call: repeat that
    // call's command, with what is seen there.
    const Row& row = log[static_cast<size_t>(std::min<int>(i, static_cast<int>(log.size()) - 1))];
    const int d = n1 + i;
    out.stage[static_cast<size_t>(d)] = row.stage;
    const Eigen::Vector2d seen = i < static_cast<int>(log.size()) ? row.seen
                                                                   : feedback.Seen(out.theta.row(d).transpose());
    out.theta_seen.row(d) = seen.transpose();
    out.theta_d.row(d) = row.desired.transpose();
    out.e.row(d) = row.e.transpose();
    out.edot.row(d) = row.edot.transpose();
    out.h_fb.row(d) = row.h_fb.transpose();
    out.h_ff.row(d) = row.h_ff.transpose();
  }
  return r;
}

Eigen::Vector2d ProbeOrientation(const Arm& arm, const ApproachResult& approach, const AssemblyControllerOptions& o,
                                 const Eigen::VectorXd& u0_tonic, const Eigen::Vector2d& v, double horizon) {
  o.validate(arm.num_muscles());
  TonicPart tonic(arm, o, u0_tonic, arm.q(approach.final_state));
  const Eigen::VectorXd h = o.G * v;
  const Controller hold_command = [&](const ControlInput& in, ControlOutput& out) {
    out.excitations = Clamp(o, tonic.At(in, ArieStage::kSettle, h) + o.W * h);
  };
  const TrialSummary s = RunTrial(arm, approach.final_state, TrialOptionsFor(o, horizon), hold_command, nullptr);
  if (s.status == TrialSummary::Status::kIntegratorFailed) throw NumericalError("sensitivity probe: " + s.message);
  return Orientation(arm.PegPoseInHole(s.final_state));
}

}  // namespace msk
