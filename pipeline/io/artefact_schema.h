// The layout of one artefact kind, read from schemas/<kind>.schema.json (which
// is itself checked against schemas/artefact.meta.schema.json). This table is
// declared once and drives the writer's checks, the reader's checks,
// msk-inspect and docs/artefacts.md (docs/design.md §3, §7).
#pragma once

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "pipeline/io/artefact_tree.h"

namespace msk::io {

struct DimSpec {
  std::string description;
  std::optional<std::int64_t> value;  // fixed size, if any
};

struct DatasetSpec {
  std::string name;
  DType dtype = DType::kFloat64;
  std::vector<std::variant<std::string, std::int64_t>> dims;  // names or literals
  std::string units;
  std::string description;
  std::optional<double> min, max;
  bool allow_nonfinite = false;
  bool optional = false;
};

struct AttributeSpec {
  std::string name;
  std::string type;  // string | json | float64 | int64
  std::string units, description;
  bool optional = false;
};

struct GroupSpec {
  std::string path;      // "/movements/{movement}" or "/"
  std::string variable;  // "movement" ("" for a fixed group)
  std::string description;
  std::vector<std::string> instances;           // allowed instance names ("" list = any)
  std::string instance_pattern;                 // regex for instance names
  std::vector<std::string> required_instances;
  std::int64_t min_instances = 0;
  bool checkpoint_unit = false;
  bool optional = false;
  std::map<std::string, DimSpec> dims;  // local to each instance
  std::vector<AttributeSpec> attributes;
  std::vector<DatasetSpec> datasets;

  // "/movements" for "/movements/{movement}"; the path itself when fixed.
  std::string parent() const;
  // Concrete path of an instance.
  std::string instance_path(const std::string& instance) const;
  bool accepts_instance(const std::string& name) const;
  const DatasetSpec* dataset(const std::string& name) const;
};

struct ArtefactSchema {
  std::string kind;      // "activations" (file name stem)
  std::string artefact;  // "msk.activations"
  std::int64_t version = 1;
  std::string title, description, produced_by;
  std::map<std::string, DimSpec> dims;  // global
  std::vector<GroupSpec> groups;
  nlohmann::json document;

  // The group spec a concrete group path belongs to, and the instance name
  // (empty for fixed groups); nullptr if no spec matches.
  const GroupSpec* match_group(const std::string& path, std::string* instance = nullptr) const;
};

// Loads (and caches) schemas/<kind>.schema.json. Throws InternalError if the
// schema file itself is broken — that is a defect of msk, not user input.
const ArtefactSchema& GetArtefactSchema(const std::string& kind);

// "msk.activations" -> "activations"; InputError if not an msk artefact name.
std::string KindOfArtefactName(const std::string& artefact_name, const std::string& file);

// Every artefact kind that has a schema file (sorted).
std::vector<std::string> ArtefactKinds();

}  // namespace msk::io
