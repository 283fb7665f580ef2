// How a computation ended: the one answer every solver of msk gives (static optimisation,
// CMC, NNMF, inverse kinematics, the contact check), modelled on Ceres' Solver::Summary.
//
//   kConvergence    the method's own stopping rule was met (KKT tolerance, objective decrease,
//                   rest detected, ...): the result is what the method promises;
//   kNoConvergence  an iteration, step or time budget ran out first: the result is the best
//                   iterate, usable but not certified (callers decide whether that is enough);
//   kFailure        no usable result (e.g. a solver reported a numerical breakdown).
//
// `message` says why, in words a user can act on (which window, which tolerance, the value).
// A computation that cannot produce even a best iterate throws NumericalError instead, so a
// kFailure outcome is for results that are kept for inspection only.
#pragma once

#include <string>

namespace msk {

enum class Termination { kConvergence, kNoConvergence, kFailure };

// "CONVERGENCE" | "NO_CONVERGENCE" | "FAILURE" (Ceres' words, as written into artefacts).
const char* ToString(Termination t);

struct Outcome {
  Termination termination = Termination::kNoConvergence;
  std::string message;

  bool converged() const { return termination == Termination::kConvergence; }
  // Ceres' Summary::IsSolutionUsable: converged, or stopped by a budget with a best iterate.
  bool IsSolutionUsable() const { return termination != Termination::kFailure; }

  static Outcome Converged(std::string why) { return {Termination::kConvergence, std::move(why)}; }
  static Outcome NotConverged(std::string why) { return {Termination::kNoConvergence, std::move(why)}; }
  static Outcome Failed(std::string why) { return {Termination::kFailure, std::move(why)}; }
};

}  // namespace msk
