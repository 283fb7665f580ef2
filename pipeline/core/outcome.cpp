#include "pipeline/core/outcome.h"

namespace msk {

const char* ToString(Termination t) {
  switch (t) {
    case Termination::kConvergence: return "CONVERGENCE";
    case Termination::kNoConvergence: return "NO_CONVERGENCE";
    case Termination::kFailure: return "FAILURE";
  }
  return "?";
}

}  // namespace msk
