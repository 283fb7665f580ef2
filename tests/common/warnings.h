// What counts as a library warning in captured output (tests/common/warning_guard.cpp and
// the stages' stderr in run_tool.h): a line containing "warning" in any case (Simbody,
// Ceres, our own), HDF5's error-stack header "HDF5-DIAG", or a glog WARNING line
// ("W20261217 07:56:00.123 ..." / "W1217 07:56:00.123 ...").
#pragma once

#include <cctype>
#include <sstream>
#include <string>
#include <vector>

namespace msk::testing {

inline bool IsWarningLine(const std::string& line) {
  std::string lower(line);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower.find("warning") != std::string::npos) return true;
  if (line.find("HDF5-DIAG") != std::string::npos) return true;
  // glog: severity letter, then MMDD or YYYYMMDD, then a space.
  size_t digits = 0;
  while (digits + 1 < line.size() && std::isdigit(static_cast<unsigned char>(line[digits + 1]))) ++digits;
  return line.size() > digits + 1 && line[0] == 'W' && (digits == 4 || digits == 8) && line[digits + 1] == ' ';
}

inline std::vector<std::string> WarningLines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (IsWarningLine(line)) out.push_back(line);
  return out;
}

}  // namespace msk::testing
