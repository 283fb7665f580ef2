#include "pipeline/core/require.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "pipeline/core/atomic_file.h"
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

void RequireWritableOutput(const std::string& path, const std::string& field) {
  namespace fs = std::filesystem;
  if (path.empty()) throw InputError("", field, "expected an output path");
  const fs::path parent = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  std::error_code ec;
  if (!fs::exists(parent, ec))
    throw InputError(path, field, "the directory " + parent.string() + " does not exist (msk creates no directories)");
  if (!fs::is_directory(parent, ec)) throw InputError(path, field, parent.string() + " is not a directory");
  // The probe has the name of a writer's temporary (RemoveStaleTemporaries removes a left-over one).
  const std::string probe = TemporarySibling(path);
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0 && errno != EEXIST)
    throw InputError(path, field, "cannot create files in the directory " + parent.string() + ": " + std::strerror(errno));
  if (fd >= 0) {
    ::close(fd);
    ::unlink(probe.c_str());
  }
}

}  // namespace msk
