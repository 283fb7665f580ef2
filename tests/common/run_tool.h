// Runs an msk executable (from build/bin) and captures exit code, stdout and
// stderr — for the table-driven command-line tests.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/common/warnings.h"

namespace msk::testing {

struct ToolResult {
  int exit_code = -1;
  std::string out, err;
};

inline std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `tool` is the executable name ("msk-inspect"); args are passed verbatim.
inline ToolResult RunTool(const std::string& tool, const std::vector<std::string>& args,
                          const std::string& scratch_dir) {
  std::string cmd = ShellQuote(std::string(MSK_BIN_DIR) + "/" + tool);
  for (const auto& a : args) cmd += " " + ShellQuote(a);
  const std::string out = scratch_dir + "/.stdout", err = scratch_dir + "/.stderr";
  cmd += " >" + ShellQuote(out) + " 2>" + ShellQuote(err);
  const int status = std::system(cmd.c_str());
  ToolResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = Slurp(out);
  r.err = Slurp(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  // The stages' libraries must not print warnings either (tests/common/warning_guard.cpp).
  for (const std::string& line : WarningLines(r.err)) ADD_FAILURE() << tool << " printed a warning: " << line;
  return r;
}

}  // namespace msk::testing
