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

// An output a stage is about to write (a file, or a directory such as msk-report's) can be
// created: the directory it goes into exists, is a directory and accepts a new file (tried
// with a probe file, since permission bits do not tell for root, /sys or a read-only mount).
// Never creates a directory: a mistyped --out must not grow a tree. Otherwise an InputError
// naming `path` and `field` (docs/design.md §5: exit 2, nothing written).
void RequireWritableOutput(const std::string& path, const std::string& field = "--out");

}  // namespace msk
