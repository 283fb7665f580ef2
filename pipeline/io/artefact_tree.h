// In-memory image of an HDF5 artefact: groups with attributes, and datasets
// (float64, int64 or string) stored row-major with their dims — exactly what
// the HDF5 file holds, so validation, inspection and checkpointing work on one
// representation (pipeline/io/hdf5_store.h converts both ways).
//
// Paths are absolute HDF5 paths: "/" (root), "/movements/theta_x",
// "/movements/theta_x/q". Artefacts are small enough (MBs) to hold whole.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace msk::io {

enum class DType { kFloat64, kInt64, kString };
const char* DTypeName(DType t);

struct Dataset {
  DType dtype = DType::kFloat64;
  std::vector<std::uint64_t> dims;  // empty = scalar
  std::vector<double> f64;          // row-major, when dtype == kFloat64
  std::vector<std::int64_t> i64;    // when dtype == kInt64
  std::vector<std::string> str;     // when dtype == kString
  std::string units;                // "units" attribute ("" = none)

  std::uint64_t size() const;  // product of dims (1 for a scalar)
};

using AttributeValue = std::variant<std::string, double, std::int64_t>;

struct Group {
  std::map<std::string, AttributeValue> attributes;
};

class ArtefactTree {
 public:
  // Creates the group and its parents if needed.
  Group& group(const std::string& path);
  const Group* find_group(const std::string& path) const;
  bool has_group(const std::string& path) const { return find_group(path) != nullptr; }

  // Creates or replaces a dataset (parents created).
  void put(const std::string& path, Dataset d);
  const Dataset* find(const std::string& path) const;

  // Names of the direct child groups / datasets of `path`.
  std::vector<std::string> child_groups(const std::string& path) const;
  std::vector<std::string> child_datasets(const std::string& path) const;

  // Removes a group, everything below it and its datasets.
  void erase_group(const std::string& path);

  // Copies group `path` and everything below from `other` (replacing).
  void copy_subtree(const ArtefactTree& other, const std::string& path);

  const std::map<std::string, Group>& groups() const { return groups_; }
  const std::map<std::string, Dataset>& datasets() const { return datasets_; }

 private:
  std::map<std::string, Group> groups_;      // always holds "/"
  std::map<std::string, Dataset> datasets_;
};

// "/a/b" -> "/a"; "/a" -> "/"
std::string ParentPath(const std::string& path);
// "/a/b" -> "b"
std::string BaseName(const std::string& path);
// Join("/a", "b") -> "/a/b"; Join("/", "b") -> "/b"
std::string JoinPath(const std::string& parent, const std::string& child);

// Attribute helpers: typed get with a clear error (InputError naming
// `file`, the group path and the attribute) when missing or of another type.
std::string GetStringAttribute(const ArtefactTree& t, const std::string& group, const std::string& name,
                               const std::string& file);
std::int64_t GetIntAttribute(const ArtefactTree& t, const std::string& group, const std::string& name,
                             const std::string& file);
double GetFloatAttribute(const ArtefactTree& t, const std::string& group, const std::string& name,
                         const std::string& file);
nlohmann::json GetJsonAttribute(const ArtefactTree& t, const std::string& group, const std::string& name,
                                const std::string& file);

}  // namespace msk::io
