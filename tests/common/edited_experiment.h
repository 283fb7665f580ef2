// A copy of a JSON file (an experiment, a model) with some keys edited, written into a test's
// scratch folder (the bad-input tests of the stages, the make cache test).
#pragma once

#include <fstream>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/common/run_tool.h"

namespace msk::testing {

// `valid` parsed, `edit` applied, written to `out` (which may be `valid` itself); returns `out`.
inline std::string EditedJson(const std::string& valid, const std::string& out,
                              const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json j = nlohmann::json::parse(Slurp(valid));
  edit(j);
  std::ofstream(out) << j.dump(2);
  return out;
}

inline std::string EditedExperiment(const std::string& base, const std::string& dir, const std::string& name,
                                    const std::function<void(nlohmann::json&)>& edit) {
  return EditedJson(base, dir + "/" + name, edit);
}

}  // namespace msk::testing
