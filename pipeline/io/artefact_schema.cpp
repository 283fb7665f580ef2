#include "pipeline/io/artefact_schema.h"

#include <filesystem>
#include <mutex>
#include <regex>

#include "pipeline/core/error.h"
#include "pipeline/core/json_config.h"

namespace msk::io {
namespace {

std::map<std::string, DimSpec> ParseDims(const nlohmann::json& j) {
  std::map<std::string, DimSpec> out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    DimSpec d;
    d.description = it.value().at("description").get<std::string>();
    if (it.value().contains("value")) d.value = it.value().at("value").get<std::int64_t>();
    out[it.key()] = d;
  }
  return out;
}

DType ParseDType(const std::string& s) {
  if (s == "float64") return DType::kFloat64;
  if (s == "int64") return DType::kInt64;
  return DType::kString;
}

GroupSpec ParseGroup(const nlohmann::json& j) {
  GroupSpec g;
  g.path = j.at("path").get<std::string>();
  g.description = j.at("description").get<std::string>();
  const auto open = g.path.find('{');
  if (open != std::string::npos) {
    const auto close = g.path.find('}', open);
    g.variable = g.path.substr(open + 1, close - open - 1);
    if (close != g.path.size() - 1)
      throw InternalError("artefact schema: the {variable} must be the last segment of " + g.path);
  }
  g.instances = j.value("instances", std::vector<std::string>{});
  g.instance_pattern = j.value("instance_pattern", std::string());
  g.required_instances = j.value("required_instances", std::vector<std::string>{});
  g.min_instances = j.value("min_instances", std::int64_t{0});
  g.checkpoint_unit = j.value("checkpoint_unit", false);
  g.optional = j.value("optional", false);
  if (j.contains("dims")) g.dims = ParseDims(j.at("dims"));
  if (j.contains("attributes")) {
    for (auto it = j.at("attributes").begin(); it != j.at("attributes").end(); ++it) {
      AttributeSpec a;
      a.name = it.key();
      a.type = it.value().at("type").get<std::string>();
      a.description = it.value().at("description").get<std::string>();
      a.units = it.value().value("units", std::string());
      a.optional = it.value().value("optional", false);
      g.attributes.push_back(a);
    }
  }
  if (j.contains("datasets")) {
    for (auto it = j.at("datasets").begin(); it != j.at("datasets").end(); ++it) {
      const auto& v = it.value();
      DatasetSpec d;
      d.name = it.key();
      d.dtype = ParseDType(v.at("dtype").get<std::string>());
      for (const auto& dim : v.at("dims")) {
        if (dim.is_string())
          d.dims.emplace_back(dim.get<std::string>());
        else
          d.dims.emplace_back(dim.get<std::int64_t>());
      }
      d.units = v.value("units", std::string());
      d.description = v.at("description").get<std::string>();
      if (v.contains("min")) d.min = v.at("min").get<double>();
      if (v.contains("max")) d.max = v.at("max").get<double>();
      d.allow_nonfinite = v.value("allow_nonfinite", false);
      d.optional = v.value("optional", false);
      if (d.dtype == DType::kFloat64 && d.units.empty())
        throw InternalError("artefact schema: float64 dataset " + d.name + " of " + g.path + " has no units");
      g.datasets.push_back(d);
    }
  }
  return g;
}

ArtefactSchema Parse(const std::string& kind) {
  ArtefactSchema s;
  s.kind = kind;
  s.document = LoadSchema(kind);
  const auto violations = JsonViolations(s.document, "artefact.meta");
  if (!violations.empty())
    throw InternalError("schema " + SchemaPath(kind) + " breaks artefact.meta.schema.json: " + violations.front());
  s.artefact = s.document.at("artefact").get<std::string>();
  if (s.artefact != "msk." + kind)
    throw InternalError("schema " + SchemaPath(kind) + " declares artefact " + s.artefact);
  s.version = s.document.at("version").get<std::int64_t>();
  s.title = s.document.at("title").get<std::string>();
  s.description = s.document.at("description").get<std::string>();
  s.produced_by = s.document.at("produced_by").get<std::string>();
  s.dims = ParseDims(s.document.at("dims"));
  for (const auto& g : s.document.at("groups")) s.groups.push_back(ParseGroup(g));
  return s;
}

}  // namespace

std::string GroupSpec::parent() const { return variable.empty() ? path : ParentPath(path); }

std::string GroupSpec::instance_path(const std::string& instance) const {
  return variable.empty() ? path : JoinPath(parent(), instance);
}

bool GroupSpec::accepts_instance(const std::string& name) const {
  if (variable.empty()) return false;
  if (!instances.empty() && std::find(instances.begin(), instances.end(), name) == instances.end()) return false;
  if (!instance_pattern.empty() && !std::regex_match(name, std::regex(instance_pattern))) return false;
  return !name.empty();
}

const DatasetSpec* GroupSpec::dataset(const std::string& name) const {
  for (const auto& d : datasets)
    if (d.name == name) return &d;
  return nullptr;
}

const GroupSpec* ArtefactSchema::match_group(const std::string& path, std::string* instance) const {
  for (const auto& g : groups) {
    if (g.variable.empty() && g.path == path) {
      if (instance) instance->clear();
      return &g;
    }
  }
  for (const auto& g : groups) {
    if (!g.variable.empty() && ParentPath(path) == g.parent() && g.accepts_instance(BaseName(path))) {
      if (instance) *instance = BaseName(path);
      return &g;
    }
  }
  return nullptr;
}

const ArtefactSchema& GetArtefactSchema(const std::string& kind) {
  static std::mutex mutex;
  static std::map<std::string, ArtefactSchema> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(kind);
  if (it != cache.end()) return it->second;
  if (!std::filesystem::exists(SchemaPath(kind)))
    throw InternalError("no artefact schema " + SchemaPath(kind));
  return cache.emplace(kind, Parse(kind)).first->second;
}

std::string KindOfArtefactName(const std::string& artefact_name, const std::string& file) {
  if (artefact_name.rfind("msk.", 0) != 0 || artefact_name.size() <= 4)
    throw InputError(file, "/@schema", "\"" + artefact_name + "\" is not an msk artefact name (msk.<kind>)");
  const std::string kind = artefact_name.substr(4);
  for (const auto& k : ArtefactKinds())
    if (k == kind) return kind;
  throw InputError(file, "/@schema", "unknown artefact kind \"" + artefact_name + "\"");
}

std::vector<std::string> ArtefactKinds() {
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::directory_iterator(SchemaDirectory())) {
    const std::string name = entry.path().filename().string();
    const std::string suffix = ".schema.json";
    if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string stem = name.substr(0, name.size() - suffix.size());
    if (stem.find('.') != std::string::npos) continue;  // artefact.meta
    const nlohmann::json& doc = LoadSchema(stem);
    if (doc.contains("artefact")) out.push_back(stem);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace msk::io
