// Crash-safe file replacement (docs/design.md §3): content is written to a
// temporary sibling, fsync'ed, renamed over the target, and the directory is
// fsync'ed, so a reader sees either the old file, the new file, or nothing —
// never half a file, even after SIGKILL or power loss.
#pragma once

#include <functional>
#include <string>

namespace msk {

// Temporary name used while writing `target`: "<target>.tmp.<pid>".
std::string TemporarySibling(const std::string& target);

// fsync a file / the directory containing `path`. Errors → InternalError.
void FsyncFile(const std::string& path);
void FsyncParentDirectory(const std::string& path);

// Atomic rename (same file system) + directory fsync.
void AtomicRename(const std::string& from, const std::string& to);

// Calls write(tmp_path) to produce the content at a temporary sibling, then
// fsyncs and renames it to `target`. On exception the temporary is removed. The
// directory of `target` must exist and be writable (RequireWritableOutput, InputError).
void WriteFileAtomically(const std::string& target, const std::function<void(const std::string&)>& write);

// Writes `text` to `target` atomically.
void WriteTextAtomically(const std::string& target, const std::string& text);

// Publishes the directory `built` (a sibling of `target` on the same file
// system, e.g. TemporarySibling(target)) at `target`: its files are fsync'ed,
// then it is renamed into place, or, when `target` exists, exchanged with it in
// one renameat2(RENAME_EXCHANGE) and the old content removed. A reader sees the
// old directory or the new one, never a mixture. Without RENAME_EXCHANGE (a file
// system that lacks it) the old directory is first moved aside, leaving a moment
// with no `target`, never a half-written one. Errors → InternalError.
void ReplaceDirectoryAtomically(const std::string& built, const std::string& target);

// Removes stale "<target>.tmp.*" siblings (files or directories) left by killed writers.
void RemoveStaleTemporaries(const std::string& target);

}  // namespace msk
