// The one check of user-supplied values (options, parameters, problem data), in the spirit of
// Drake's DRAKE_THROW_UNLESS but with the offending value in the message:
//
//   RequireInput(kp >= 0, "/cmc/kp", "a gain >= 0", kp);
//   → InputError "/cmc/kp: expected a gain >= 0, got -1"
//
// A non-finite value never passes (NaN compares false anyway; ±inf is never a valid option), so
// callers state only the range. `file` names the input file when the value came from one.
// Broken invariants of msk itself are MSK_DEMAND (error.h), not this.
#pragma once

#include <string>

namespace msk {

void RequireInput(bool ok, const std::string& field, const std::string& expected, double value,
                  const std::string& file = "");

// The same for integer values (counts, orders, indices), printed without a decimal point.
void RequireInputCount(bool ok, const std::string& field, const std::string& expected, long long value,
                       const std::string& file = "");

}  // namespace msk
