#include "pipeline/core/require.h"

#include <cmath>

#include "pipeline/core/error.h"

namespace msk {

void RequireInput(bool ok, const std::string& field, const std::string& expected, double value,
                  const std::string& file) {
  if (ok && std::isfinite(value)) return;
  throw InputError(file, field, "expected " + expected + ", got " + FormatNumber(value));
}

void RequireInputCount(bool ok, const std::string& field, const std::string& expected, long long value,
                       const std::string& file) {
  if (ok) return;
  throw InputError(file, field, "expected " + expected + ", got " + std::to_string(value));
}

}  // namespace msk
