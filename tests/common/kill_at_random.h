// kill -9 of a stage at random points, for the resume tests: runs a shell command in the
// background, kills it after a random delay, and says whether it was still running then.
// The delays come from a seeded generator; the seed is MSK_KILL_SEED when set (to replay a
// failure) and otherwise drawn fresh, and is printed so a failing run can be repeated.
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <random>
#include <string>
#include <thread>

#include "pipeline/io/hdf5_store.h"
#include "tests/common/kill_at_checkpoint.h"

namespace msk::testing {

inline unsigned KillSeed() {
  if (const char* s = std::getenv("MSK_KILL_SEED")) return static_cast<unsigned>(std::strtoul(s, nullptr, 10));
  return std::random_device{}();
}

// Starts `command` (stdout/stderr discarded), waits `delay_s`, then kill -9. True when the
// process was still running at the kill (false: it had already finished on its own).
inline bool RunAndKillAfter(const std::string& command, double delay_s, const std::string& pid_file) {
  const BackgroundRun run = StartInBackground(command, pid_file);
  if (run.pid == 0) return false;
  std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
  return KillAndWait(run);
}

// Wall time of a command [s].
inline double TimeCommand(const std::string& command) {
  const auto t0 = std::chrono::steady_clock::now();
  std::system((command + " >/dev/null 2>&1").c_str());
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// h5diff (hdf5-tools) of two artefacts: 0 when equal. Every dataset is compared value for
// value with its own attributes (units); the groups' attributes are excluded, because they hold
// the run's wall times (summary JSON), its created_by and the inputs' paths.
inline int H5Diff(const std::string& a, const std::string& b) {
  std::string cmd = "h5diff -q";
  const io::ArtefactTree tree = io::LoadHdf5(a);  // (a range-for over a temporary's groups() dangles)
  for (const auto& [path, group] : tree.groups()) cmd += " --exclude-attribute '" + path + "'";
  cmd += " '" + a + "' '" + b + "' >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

}  // namespace msk::testing
