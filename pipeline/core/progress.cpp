#include "pipeline/core/progress.h"

#include <unistd.h>

#include <cstdio>

namespace msk {

Progress::Progress(std::string what, long total, ProgressMode mode)
    : what_(std::move(what)), total_(total), mode_(mode), start_(std::chrono::steady_clock::now()) {
  if (mode_ == ProgressMode::kAuto) mode_ = isatty(STDERR_FILENO) ? ProgressMode::kBar : ProgressMode::kLines;
}

Progress::~Progress() {
  if (!finished_ && mode_ == ProgressMode::kBar && done_ > 0) std::fputc('\n', stderr);
}

Progress& Progress::Silent() {
  static Progress silent("", 0, ProgressMode::kQuiet);
  return silent;
}

void Progress::Advance(long n, const std::string& note) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += n;
  Draw(note);
}

void Progress::Note(const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (mode_ == ProgressMode::kQuiet) return;
  if (mode_ == ProgressMode::kBar) std::fputs("\r\033[K", stderr);
  std::fprintf(stderr, "%s\n", message.c_str());
  if (mode_ == ProgressMode::kBar) Draw("");
  std::fflush(stderr);
}

void Progress::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (mode_ == ProgressMode::kBar) std::fputc('\n', stderr);
  std::fflush(stderr);
}

void Progress::Draw(const std::string& note) {
  if (mode_ == ProgressMode::kQuiet) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (mode_ == ProgressMode::kLines) {
    std::fprintf(stderr, "[%s] %ld/%ld%s%s (%.1f s)\n", what_.c_str(), done_, total_,
                 note.empty() ? "" : " ", note.c_str(), elapsed);
  } else {
    const int width = 30;
    const int filled = total_ > 0 ? static_cast<int>(width * done_ / total_) : 0;
    std::string bar(static_cast<size_t>(filled), '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r\033[K%s [%s] %ld/%ld %s %.1f s", what_.c_str(), bar.c_str(), done_,
                 total_, note.c_str(), elapsed);
  }
  std::fflush(stderr);
}

}  // namespace msk
