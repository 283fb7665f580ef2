// A copy of an experiment file with some keys edited, written into a test's scratch folder
// (the bad-input tests of the stages).
#pragma once

#include <fstream>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/common/run_tool.h"

namespace msk::testing {

inline std::string EditedExperiment(const std::string& base, const std::string& dir, const std::string& name,
                                    const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json e = nlohmann::json::parse(Slurp(base));
  edit(e);
  const std::string path = dir + "/" + name;
  std::ofstream(path) << e.dump(2);
  return path;
}

}  // namespace msk::testing
