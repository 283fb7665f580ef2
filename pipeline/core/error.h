// Typed errors of msk and the exit codes stages turn them into (docs/design.md §5).
//
//   InputError      bad user input: missing/corrupt file, wrong schema, NaN,
//                   wrong shape, unknown key, out-of-range value   -> exit 2
//   NumericalError  the computation itself failed: no convergence,
//                   infeasible problem, integrator failure          -> exit 3
//   InternalError   a broken invariant of msk itself                -> exit 1
//
// Every message names the file and the field (JSON path or HDF5 path) it is
// about, and says what was expected, e.g.
//   datasets/experiments/paper.json: /cmc/kp: expected a number >= 0, got -1
// Library code throws; only stages/ catch and map to exit codes. Never
// silently "fix" an input (docs/design.md §7).
#pragma once

#include <stdexcept>
#include <string>

namespace msk {

enum class ExitCode : int { kOk = 0, kInternal = 1, kBadInput = 2, kNumerical = 3 };

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
  virtual ExitCode exit_code() const = 0;
};

// Bad user input. `file` may be empty when the input is not a file (a flag);
// `field` is a JSON pointer ("/cmc/kp"), an HDF5 path ("/movements/theta_x/q")
// or a flag name ("--threads").
class InputError : public Error {
 public:
  InputError(std::string file, std::string field, const std::string& what);
  explicit InputError(const std::string& message);
  ExitCode exit_code() const override { return ExitCode::kBadInput; }
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  // The message without the "file: field: " prefix.
  const std::string& detail() const { return detail_; }

 private:
  std::string file_, field_, detail_;
};

class NumericalError : public Error {
 public:
  explicit NumericalError(const std::string& message) : Error(message) {}
  ExitCode exit_code() const override { return ExitCode::kNumerical; }
};

class InternalError : public Error {
 public:
  explicit InternalError(const std::string& message) : Error(message) {}
  ExitCode exit_code() const override { return ExitCode::kInternal; }
};

// Formats "file: field: what" leaving out empty parts.
std::string FormatInputMessage(const std::string& file, const std::string& field,
                               const std::string& what);

// A number for a message: 6 significant digits ("0.0003", "1.5e+07"), not
// std::to_string's fixed 6 decimals ("0.000300").
std::string FormatNumber(double v);

// Throws InternalError with file:line when an invariant of msk is broken.
// Use for programmer errors, never for user input (that is InputError).
[[noreturn]] void FailInvariant(const char* condition, const char* file, int line,
                                const std::string& message);

}  // namespace msk

#define MSK_DEMAND(cond, message)                                   \
  do {                                                              \
    if (!(cond)) ::msk::FailInvariant(#cond, __FILE__, __LINE__, (message)); \
  } while (0)
