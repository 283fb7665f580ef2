// Compares a fresh artefact with a stored reference one (datasets/reference/), dataset by
// dataset, with per-dataset tolerances read from datasets/reference/ci/tolerances.json:
//   {"tolerances": [{"datasets": "<glob>", "rms": a, "max": b, "why": "..."}, ...]}
// the first entry whose glob (fnmatch, '*' also crossing '/') matches a dataset's path applies;
// rms bounds sqrt(mean((fresh − stored)²)) and max bounds max|fresh − stored| over the
// dataset's values, both absolute, in the dataset's units. Integer and string datasets must
// be equal; both files must hold the same datasets with the same dims.
#pragma once

#include <fnmatch.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "pipeline/io/hdf5_store.h"
#include "tests/common/run_tool.h"

namespace msk::testing {

struct Tolerance {
  double rms = 0, max = 0;
};

class Tolerances {
 public:
  explicit Tolerances(const std::string& file) : file_(file) {
    const nlohmann::json j = nlohmann::json::parse(Slurp(file));
    for (const auto& e : j.at("tolerances"))
      entries_.push_back({e.at("datasets").get<std::string>(), {e.at("rms").get<double>(), e.at("max").get<double>()}});
  }
  // The tolerance of `kind:path` (e.g. "activations:/movements/theta_x/A").
  Tolerance For(const std::string& key) const {
    for (const auto& [glob, tol] : entries_)
      if (::fnmatch(glob.c_str(), key.c_str(), 0) == 0) return tol;
    ADD_FAILURE() << file_ << " has no tolerance for " << key;
    return {};
  }

 private:
  std::string file_;
  std::vector<std::pair<std::string, Tolerance>> entries_;
};

struct Difference {
  double rms = 0, max = 0;
};

inline Difference Differ(const std::vector<double>& a, const std::vector<double>& b) {
  Difference d;
  double sum = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    const double e = a[k] - b[k];
    // NaN where the reference has NaN too (e.g. an all-zero row's VAF) counts as equal.
    if (std::isnan(a[k]) && std::isnan(b[k])) continue;
    const double ae = std::isfinite(e) ? std::abs(e) : INFINITY;
    sum += ae * ae;
    d.max = std::max(d.max, ae);
  }
  d.rms = a.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(a.size()));
  return d;
}

// `kind` prefixes the dataset paths in the tolerance globs ("movements", "trials", ...).
inline void ExpectWithinTolerances(const io::ArtefactTree& fresh, const io::ArtefactTree& stored,
                                   const std::string& kind, const Tolerances& tolerances) {
  for (const auto& [path, s] : stored.datasets())
    EXPECT_NE(fresh.find(path), nullptr) << kind << ": " << path << " is no longer written";
  for (const auto& [path, f] : fresh.datasets()) {
    const io::Dataset* s = stored.find(path);
    if (!s) {
      ADD_FAILURE() << kind << ": " << path << " is new (not in the reference)";
      continue;
    }
    if (f.dims != s->dims || f.dtype != s->dtype) {
      ADD_FAILURE() << kind << ": " << path << " changed its dims or type";
      continue;
    }
    EXPECT_EQ(f.i64, s->i64) << kind << ": " << path;
    EXPECT_EQ(f.str, s->str) << kind << ": " << path;
    if (f.f64.empty()) continue;
    const Tolerance tol = tolerances.For(kind + ":" + path);
    const Difference d = Differ(f.f64, s->f64);
    EXPECT_LE(d.rms, tol.rms) << kind << ": " << path << " RMS difference from the reference";
    EXPECT_LE(d.max, tol.max) << kind << ": " << path << " largest difference from the reference";
  }
}

}  // namespace msk::testing
