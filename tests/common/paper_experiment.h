// The shipped paper experiment (datasets/experiments/paper.json), loaded once per test process.
#pragma once

#include <string>

#include "pipeline/core/experiment.h"

namespace msk::testing {

inline const Experiment& PaperExperiment() {
  static const Experiment e = LoadExperiment(std::string(MSK_SOURCE_DIR) + "/datasets/experiments/paper.json");
  return e;
}

}  // namespace msk::testing
