// Fails the running test when a library prints a warning, as MuJoCo's test fixture does: a
// warning nobody reads is a defect nobody fixes. Linked into every test binary
// (CMakeLists.txt), it watches each test:
//  - the process's stderr (fd 2, so C stdio, iostreams and the libraries' own writes alike)
//    is captured while the test runs and copied back afterwards; a line with "warning" in any
//    case (Simbody, Ceres' stderr, ours) or HDF5's error-stack header "HDF5-DIAG" fails it;
//  - Ceres logs through glog, which writes WARNING to log files rather than stderr, so a glog
//    LogSink sees every message of severity WARNING and above.
// Child processes (the stages run by integration tests) have their stderr captured by the
// test itself (tests/common/run_tool.h), which applies the same rule (WarningLines).
#include <gtest/gtest.h>

#include <glog/logging.h>
#include <unistd.h>

#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

#include "tests/common/warnings.h"

namespace msk::testing {
namespace {

class GlogWarnings : public google::LogSink {
 public:
  void send(google::LogSeverity severity, const char*, const char* base_filename, int line,
            const google::LogMessageTime&, const char* message, size_t message_len) override {
    if (severity < google::GLOG_WARNING) return;
    std::lock_guard<std::mutex> lock(mutex_);
    seen_.push_back(std::string(base_filename) + ":" + std::to_string(line) + ": " +
                    std::string(message, message_len));
  }
  std::vector<std::string> Take() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> out;
    out.swap(seen_);
    return out;
  }

 private:
  std::mutex mutex_;
  std::vector<std::string> seen_;
};

class WarningListener : public ::testing::EmptyTestEventListener {
 public:
  WarningListener() { google::AddLogSink(&glog_); }
  ~WarningListener() override { google::RemoveLogSink(&glog_); }

  void OnTestStart(const ::testing::TestInfo&) override {
    std::fflush(stderr);
    capture_ = std::tmpfile();
    if (!capture_) return;
    saved_ = ::dup(2);
    ::dup2(::fileno(capture_), 2);
  }

  // Called before the result printer's OnTestEnd (end events run in reverse order), while the
  // test is still current, so ADD_FAILURE lands in this test's result.
  void OnTestEnd(const ::testing::TestInfo&) override {
    std::string text;
    if (capture_) {
      std::fflush(stderr);
      ::dup2(saved_, 2);
      ::close(saved_);
      std::rewind(capture_);
      char buffer[4096];
      size_t n;
      while ((n = std::fread(buffer, 1, sizeof buffer, capture_)) > 0) text.append(buffer, n);
      std::fclose(capture_);
      capture_ = nullptr;
      std::fwrite(text.data(), 1, text.size(), stderr);  // the output stays visible
    }
    for (const std::string& line : WarningLines(text)) ADD_FAILURE() << "printed a warning on stderr: " << line;
    for (const std::string& line : glog_.Take()) ADD_FAILURE() << "logged a glog warning: " << line;
  }

 private:
  GlogWarnings glog_;
  std::FILE* capture_ = nullptr;
  int saved_ = -1;
};

// Registered before main() runs the tests (gtest_main's main calls InitGoogleTest, which keeps
// listeners appended earlier).
const bool kRegistered = [] {
  ::testing::UnitTest::GetInstance()->listeners().Append(new WarningListener);
  return true;
}();

}  // namespace
}  // namespace msk::testing
