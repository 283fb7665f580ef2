// Makers of bad inputs for the table-driven bad-input suite of the stages
// (tests/integration/stage_bad_input_test.cpp): each writes a new file next to a valid one,
// so the valid pipeline run stays intact for the other cases.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include "pipeline/io/hdf5_store.h"
#include "tests/common/edited_experiment.h"
#include "tests/common/run_tool.h"

namespace msk::testing {

// The first half of a valid file's bytes: an HDF5 file cut short (a copy interrupted, a full disk).
inline std::string TruncatedCopy(const std::string& valid, const std::string& out) {
  const std::string bytes = Slurp(valid);
  std::ofstream(out, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  return out;
}

// 4 KiB of seeded random bytes under an artefact's name.
inline std::string RandomBytes(const std::string& out, unsigned seed = 13) {
  std::mt19937 rng(seed);
  std::string bytes(4096, '\0');
  for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
  std::ofstream(out, std::ios::binary) << bytes;
  return out;
}

// A copy of an artefact with `edit` applied to its in-memory image.
inline std::string EditedArtefact(const std::string& valid, const std::string& out,
                                  const std::function<void(io::ArtefactTree&)>& edit) {
  io::ArtefactTree t = io::LoadHdf5(valid);
  edit(t);
  io::SaveHdf5(t, out);
  return out;
}

inline std::function<void(io::ArtefactTree&)> SetRootAttribute(const std::string& name, io::AttributeValue v) {
  return [name, v](io::ArtefactTree& t) { t.group("/").attributes[name] = v; };
}

// One value of a float dataset replaced by NaN.
inline std::function<void(io::ArtefactTree&)> PutNan(const std::string& dataset) {
  return [dataset](io::ArtefactTree& t) {
    const io::Dataset* found = t.find(dataset);
    ASSERT_NE(found, nullptr) << dataset;
    io::Dataset d = *found;
    d.f64[d.f64.size() / 2] = std::numeric_limits<double>::quiet_NaN();
    t.put(dataset, d);
  };
}

// A matrix dataset with its last column dropped (wrong dimensions, values still finite).
inline std::function<void(io::ArtefactTree&)> DropLastColumn(const std::string& dataset) {
  return [dataset](io::ArtefactTree& t) {
    const io::Dataset* found = t.find(dataset);
    ASSERT_NE(found, nullptr) << dataset;
    ASSERT_EQ(found->dims.size(), 2u) << dataset;
    io::Dataset d = *found;
    const std::uint64_t rows = d.dims[0], cols = d.dims[1];
    d.f64.clear();
    for (std::uint64_t i = 0; i < rows; ++i)
      for (std::uint64_t j = 0; j + 1 < cols; ++j) d.f64.push_back(found->f64[i * cols + j]);
    d.dims[1] = cols - 1;
    t.put(dataset, d);
  };
}

// A still-valid artefact whose content differs from the one the downstream artefact was made
// from (one value moved to the next double up): "the input changed after the downstream artefact was made".
inline std::function<void(io::ArtefactTree&)> Nudge(const std::string& dataset) {
  return [dataset](io::ArtefactTree& t) {
    const io::Dataset* found = t.find(dataset);
    ASSERT_NE(found, nullptr) << dataset;
    io::Dataset d = *found;
    double& x = d.f64[d.f64.size() / 2];
    x = std::nextafter(x, std::numeric_limits<double>::infinity());  // changes a 0 too (sparse W_C)
    t.put(dataset, d);
  };
}

}  // namespace msk::testing
