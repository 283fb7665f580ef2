#include "pipeline/core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "pipeline/core/error.h"
#include "pipeline/core/require.h"

namespace msk {
namespace fs = std::filesystem;

std::string TemporarySibling(const std::string& target) {
  return target + ".tmp." + std::to_string(::getpid());
}

void FsyncFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw InternalError("cannot open " + path + " to fsync: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw InternalError("fsync failed on " + path + ": " + std::strerror(errno));
}

void FsyncParentDirectory(const std::string& path) {
  fs::path parent = fs::absolute(fs::path(path)).parent_path();
  const int fd = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;  // not fatal: some file systems refuse directory fds
  ::fsync(fd);
  ::close(fd);
}

void AtomicRename(const std::string& from, const std::string& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0)
    throw InternalError("cannot rename " + from + " to " + to + ": " + std::strerror(errno));
  FsyncParentDirectory(to);
}

void WriteFileAtomically(const std::string& target, const std::function<void(const std::string&)>& write) {
  RequireWritableOutput(target, "");
  const std::string tmp = TemporarySibling(target);
  try {
    write(tmp);
    FsyncFile(tmp);
    AtomicRename(tmp, target);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
}

void WriteTextAtomically(const std::string& target, const std::string& text) {
  WriteFileAtomically(target, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(target, "", "cannot write output file");
    out << text;
    out.close();
    if (!out) throw InputError(target, "", "write failed (disk full?)");
  });
}

void ReplaceDirectoryAtomically(const std::string& built, const std::string& target) {
  std::error_code ec;
  for (const auto& entry : fs::recursive_directory_iterator(built, ec))
    if (entry.is_regular_file()) FsyncFile(entry.path().string());
  if (ec) throw InternalError("cannot list " + built + ": " + ec.message());
  FsyncFile(built);
  if (!fs::exists(target, ec)) {
    AtomicRename(built, target);
    return;
  }
  if (::renameat2(AT_FDCWD, built.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    FsyncParentDirectory(target);
    fs::remove_all(built, ec);  // now the old content
    return;
  }
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
    throw InternalError("cannot exchange " + built + " with " + target + ": " + std::strerror(errno));
  const std::string old = target + ".old." + std::to_string(::getpid());
  AtomicRename(target, old);
  AtomicRename(built, target);
  fs::remove_all(old, ec);
}

void RemoveStaleTemporaries(const std::string& target) {
  const fs::path t(target);
  const fs::path dir = t.parent_path().empty() ? fs::path(".") : t.parent_path();
  const std::string prefix = t.filename().string() + ".tmp.";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0) fs::remove_all(entry.path(), ec);  // a file, or a directory being built
  }
}

}  // namespace msk
