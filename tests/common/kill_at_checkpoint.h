// Background runs of a stage and kill -9 of them, for the kill + resume tests:
//   StartInBackground / Running / KillAndWait the primitives;
//   KillWhenCheckpointHolds                   SIGKILL as soon as the checkpoint (`<out>.partial`)
//                                             holds a given unit;
//   tests/common/kill_at_random.h             SIGKILL after a random delay.
#pragma once

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "pipeline/io/hdf5_store.h"
#include "tests/common/run_tool.h"

namespace msk::testing {

// A stage started in the background by a subshell that waits for it and then writes its exit
// status to `status_file` (137: killed by SIGKILL). Whether a run was interrupted is read from
// there, not from `kill`: a process that has just exited (a zombie not yet reaped) still takes
// signals, so "kill succeeded" does not mean "the run was cut short".
struct BackgroundRun {
  long pid = 0;  // 0: could not be started
  std::string status_file;
};

// Starts the shell command line `command` (quoted) with stdout/stderr discarded. `pid_file`
// is a scratch path (the status goes to `<pid_file>.status`).
inline BackgroundRun StartInBackground(const std::string& command, const std::string& pid_file) {
  BackgroundRun run{0, pid_file + ".status"};
  std::remove(pid_file.c_str());
  std::remove(run.status_file.c_str());
  const std::string tmp = ShellQuote(run.status_file + ".tmp");
  const std::string sh = "( " + command + " >/dev/null 2>&1 & echo $! > " + ShellQuote(pid_file) + "; wait $!; echo $? > " +
                         tmp + "; mv " + tmp + " " + ShellQuote(run.status_file) + " ) >/dev/null 2>&1 &";
  if (std::system(sh.c_str()) != 0) return run;
  for (int i = 0; i < 500 && run.pid == 0; ++i) {
    std::ifstream(pid_file) >> run.pid;
    if (run.pid == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return run;
}

inline bool Running(const BackgroundRun& run) { return !std::filesystem::exists(run.status_file); }

// Waits until the run has ended; its exit status.
inline int WaitForExit(const BackgroundRun& run) {
  while (Running(run)) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  int status = -1;
  std::ifstream(run.status_file) >> status;
  return status;
}

// kill -9 unless it has ended already, then waits for the end; true when the SIGKILL ended it.
inline bool KillAndWait(const BackgroundRun& run) {
  if (Running(run)) std::system(("kill -9 " + std::to_string(run.pid) + " 2>/dev/null").c_str());
  return WaitForExit(run) == 128 + 9;
}

// Returns true when the process was killed after `unit` reached the checkpoint; false when it
// ended first (or `timeout_s` passed). Waits until the process is gone either way.
inline bool KillWhenCheckpointHolds(const std::string& command, const std::string& partial, const std::string& unit,
                                    const std::string& pid_file, double timeout_s = 120) {
  const BackgroundRun run = StartInBackground(command, pid_file);
  if (run.pid == 0) return false;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (Running(run) && std::chrono::steady_clock::now() < end) {
    if (std::filesystem::exists(partial)) {
      try {
        if (io::LoadHdf5(partial).has_group(unit)) return KillAndWait(run);
      } catch (...) {  // being replaced right now: try again
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  WaitForExit(run);
  return false;
}

}  // namespace msk::testing
