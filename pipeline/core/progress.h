// Progress reporting on stderr (docs/design.md §5): a redrawn bar when stderr is a
// TTY, plain lines otherwise (logs, CI), nothing when quiet. Thread-safe, so
// runners can report from TBB tasks. Library code receives a Progress& and
// never prints directly.
#pragma once

#include <chrono>
#include <mutex>
#include <string>

namespace msk {

enum class ProgressMode { kAuto, kBar, kLines, kQuiet };

class Progress {
 public:
  // `total` units of work named `what` (e.g. "movements", "ILC trials").
  Progress(std::string what, long total, ProgressMode mode = ProgressMode::kAuto);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Adds `n` finished units; `note` (optional) names what just finished.
  void Advance(long n = 1, const std::string& note = "");
  // A free-form status line (always a line, never part of the bar).
  void Note(const std::string& message);
  void Finish();

  long done() const { return done_; }
  ProgressMode mode() const { return mode_; }

  // A progress sink that prints nothing (for library calls in tests).
  static Progress& Silent();

 private:
  void Draw(const std::string& note);

  std::string what_;
  long total_;
  long done_ = 0;
  ProgressMode mode_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
};

}  // namespace msk
