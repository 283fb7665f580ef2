#include "pipeline/core/error.h"

#include <sstream>

namespace msk {

std::string FormatInputMessage(const std::string& file, const std::string& field,
                               const std::string& what) {
  std::string out;
  if (!file.empty()) out += file + ": ";
  if (!field.empty()) out += field + ": ";
  return out + what;
}

InputError::InputError(std::string file, std::string field, const std::string& what)
    : Error(FormatInputMessage(file, field, what)),
      file_(std::move(file)),
      field_(std::move(field)),
      detail_(what) {}

InputError::InputError(const std::string& message) : Error(message), detail_(message) {}

std::string FormatNumber(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

void FailInvariant(const char* condition, const char* file, int line, const std::string& message) {
  throw InternalError(std::string("internal error: ") + file + ":" + std::to_string(line) +
                      ": invariant (" + condition + ") failed: " + message);
}

}  // namespace msk
