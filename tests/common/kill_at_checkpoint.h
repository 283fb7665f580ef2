// Starts a stage in the background and SIGKILLs it as soon as its checkpoint
// (`<out>.partial`) holds a given unit: the fixture of the kill + resume tests.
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

// `command` is a shell command line (quoted); `pid_file` a scratch path. Returns true when
// the process was killed after `unit` reached the checkpoint; false when it ended first (or
// `timeout_s` passed). Waits until the process is gone either way.
inline bool KillWhenCheckpointHolds(const std::string& command, const std::string& partial, const std::string& unit,
                                    const std::string& pid_file, double timeout_s = 120) {
  std::remove(pid_file.c_str());
  if (std::system((command + " >/dev/null 2>&1 & echo $! > " + ShellQuote(pid_file)).c_str()) != 0) return false;
  long pid = 0;
  for (int i = 0; i < 500 && pid == 0; ++i) {
    std::ifstream(pid_file) >> pid;
    if (pid == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (pid == 0) return false;
  bool killed = false;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!killed && std::chrono::steady_clock::now() < end) {
    if (std::filesystem::exists(partial)) {
      try {
        if (io::LoadHdf5(partial).has_group(unit)) {
          killed = std::system(("kill -9 " + std::to_string(pid) + " 2>/dev/null").c_str()) == 0;
          break;
        }
      } catch (...) {  // being replaced right now: try again
      }
    }
    if (std::system(("kill -0 " + std::to_string(pid) + " 2>/dev/null").c_str()) != 0) break;  // ended by itself
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::system(("while kill -0 " + std::to_string(pid) + " 2>/dev/null; do sleep 0.01; done").c_str());
  return killed;
}

}  // namespace msk::testing
