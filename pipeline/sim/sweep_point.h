// One point of an msk-sweep run (docs/sweep.md §2): from a start state, the approach is
// re-solved exactly as msk-movements and msk-cmc solve the shipped one, then the trials'
// controller runs:
//   1. q₀ = IK of the start pose, the approach's targets straight down (Eq. 10–11) and their
//      trajectory IK (SolveApproach); CMC of the approach (Eq. 15–17), contact on;
//   2. the trial starts at rest at the approach's first CMC sample (RestingStartState) and
//      stage 1 replays the approach excitations until touch (RunApproach);
//   3. stages 2–4 under the condition's controller (AssemblyOptionsFrom) with W = W^C,
//      G = I and the point's dysfunctional muscles held at u_L: either one trial with a given
//      feed-forward h_ff (the learned controller) or K ILC trials from h_ff = 0 (Eq. 33–34),
//      trial k learning from trial k−1 (the last one is the point's result).
// A start the arm cannot reach (IK), whose approach CMC or stage 1 fails, is a result too
// (status start-unreachable, approach-failed), not an error: a sweep maps where things work.
// Nothing here depends on other points, so points run in any order on any thread with the
// same result (one Arm per call).
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "pipeline/control/cmc.h"
#include "pipeline/control/movement_plan.h"
#include "pipeline/core/experiment.h"
#include "pipeline/kinematics/inverse_kinematics.h"
#include "pipeline/model/model_spec.h"
#include "pipeline/sim/sweep_grid.h"
#include "pipeline/sim/trial_metrics.h"

namespace msk {

// What every point shares (read-only while points run).
struct SweepContext {
  ModelSpec model;
  Experiment experiment;
  MovementPlanOptions plan;  // its initial_pose is replaced by each point's start
  IkOptions ik;
  CmcOptions cmc;
  Eigen::MatrixXd W_C;       // n_m × 2 (synergies.h5 /W_C)
  // The learned feed-forward [N × 2] per feedback kind ("high-precision", ...), for learned points.
  std::map<std::string, Eigen::MatrixXd> learned_h_ff;
};

struct SweepPointResult {
  std::string status;        // of the last trial (completed, ...), or start-unreachable / approach-failed
  std::string message;       // why, when not completed
  std::vector<AssemblyTrialMetrics> trials;  // per trial run (empty when no trial ran)
  Eigen::Matrix<double, 5, 1> start_q = Eigen::Matrix<double, 5, 1>::Constant(std::nan(""));   // the trial's start q [rad] (IK's q₀ if the CMC failed)
  Eigen::Matrix<double, 6, 1> touch_pose = Eigen::Matrix<double, 6, 1>::Constant(std::nan(""));  // at stage 2's start
  Eigen::Matrix<double, 6, 1> final_pose = Eigen::Matrix<double, 6, 1>::Constant(std::nan(""));
  bool touched = false;      // stage 1 ended by touch
  bool success() const { return !trials.empty() && trials.back().success; }
};

SweepPointResult RunSweepPoint(const SweepPoint& point, const SweepContext& context);

}  // namespace msk
