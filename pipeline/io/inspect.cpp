#include "pipeline/io/inspect.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "pipeline/core/error.h"
#include "pipeline/core/experiment.h"
#include "pipeline/core/json_config.h"
#include "pipeline/io/artefact_reader.h"
#include "pipeline/io/artefact_validate.h"
#include "pipeline/io/hdf5_store.h"

namespace msk::io {
namespace {

// JSON config schemas: schemas/*.schema.json that are not artefact layouts.
std::vector<std::string> ConfigSchemas() {
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::directory_iterator(SchemaDirectory())) {
    const std::string name = entry.path().filename().string();
    const std::string suffix = ".schema.json";
    if (name.size() <= suffix.size() || name.substr(name.size() - suffix.size()) != suffix) continue;
    const std::string stem = name.substr(0, name.size() - suffix.size());
    if (stem.find('.') != std::string::npos) continue;
    if (!LoadSchema(stem).contains("artefact")) out.push_back(stem);
  }
  std::sort(out.begin(), out.end());
  return out;
}

nlohmann::json DatasetSummary(const Dataset& d) {
  nlohmann::json j;
  j["dtype"] = DTypeName(d.dtype);
  j["dims"] = d.dims;
  if (!d.units.empty()) j["units"] = d.units;
  if (d.dtype == DType::kFloat64 && !d.f64.empty()) {
    double lo = INFINITY, hi = -INFINITY;
    size_t nonfinite = 0;
    for (double v : d.f64) {
      if (!std::isfinite(v)) {
        ++nonfinite;
        continue;
      }
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (nonfinite < d.f64.size()) {
      j["min"] = lo;
      j["max"] = hi;
    }
    if (nonfinite) j["nonfinite"] = nonfinite;
  } else if (d.dtype == DType::kInt64 && !d.i64.empty()) {
    j["min"] = *std::min_element(d.i64.begin(), d.i64.end());
    j["max"] = *std::max_element(d.i64.begin(), d.i64.end());
  } else if (d.dtype == DType::kString) {
    std::vector<std::string> head(d.str.begin(), d.str.begin() + std::min<size_t>(d.str.size(), 16));
    j["values"] = head;
  }
  return j;
}

InspectReport InspectHdf5(const std::string& path) {
  InspectReport r;
  r.file = path;
  r.format = "hdf5";
  const ArtefactTree tree = LoadHdf5(path);
  const Group* root = tree.find_group("/");
  for (const auto& [name, value] : root->attributes) {
    if (auto s = std::get_if<std::string>(&value)) {
      if ((name == "inputs" || name == "config") && nlohmann::json::accept(*s))
        r.summary["attributes"][name] = nlohmann::json::parse(*s);
      else
        r.summary["attributes"][name] = *s;
    } else if (auto d = std::get_if<double>(&value)) {
      r.summary["attributes"][name] = *d;
    } else {
      r.summary["attributes"][name] = std::get<std::int64_t>(value);
    }
  }
  for (const auto& [p, d] : tree.datasets()) r.summary["datasets"][p] = DatasetSummary(d);
  std::string kind;
  try {
    kind = DetectArtefactKind(tree, path);
  } catch (const InputError& e) {
    r.problems.push_back(e.detail());
    return r;
  }
  const ArtefactSchema& schema = GetArtefactSchema(kind);
  r.schema = schema.artefact;
  r.summary["title"] = schema.title;
  const bool partial = root->attributes.count("status") &&
                       std::get_if<std::string>(&root->attributes.at("status")) &&
                       std::get<std::string>(root->attributes.at("status")) == "partial";
  for (const auto& p : ValidateTree(tree, schema, partial ? Completeness::kCheckpoint : Completeness::kComplete))
    r.problems.push_back(p.path + ": " + p.message);
  if (partial) r.problems.push_back("/@status: unfinished checkpoint (status \"partial\")");
  if (root->attributes.count("inputs")) {
    try {
      const auto inputs = InputsFromJson(GetJsonAttribute(tree, "/", "inputs", path), path);
      for (const auto& s : StaleInputs(inputs)) r.problems.push_back("/@inputs: " + s);
    } catch (const InputError& e) {
      r.problems.push_back(e.detail());
    }
  }
  return r;
}

InspectReport InspectJson(const std::string& path, const std::string& hint) {
  InspectReport r;
  r.file = path;
  r.format = "json";
  const nlohmann::json doc = ReadJsonFile(path);
  std::vector<std::string> candidates = hint.empty() ? ConfigSchemas() : std::vector<std::string>{hint};
  if (!hint.empty() && !std::filesystem::exists(SchemaPath(hint)))
    throw InputError("", "--schema", "no schema named \"" + hint + "\" in " + SchemaDirectory());
  // A document that names its schema ("schema": "msk.summary") is checked
  // against that one; otherwise the config schema with fewest violations.
  if (hint.empty() && doc.is_object() && doc.contains("schema") && doc["schema"].is_string()) {
    const std::string named = doc["schema"];
    if (named.rfind("msk.", 0) == 0 && std::filesystem::exists(SchemaPath(named.substr(4))))
      candidates = {named.substr(4)};
  }
  std::vector<std::string> best;
  std::string best_name;
  for (const auto& name : candidates) {
    auto v = JsonViolations(doc, name);
    if (best_name.empty() || v.size() < best.size()) {
      best = v;
      best_name = name;
    }
    if (v.empty()) break;
  }
  r.schema = best_name;
  r.problems = best;
  r.summary["top_level_keys"] = nlohmann::json::array();
  if (doc.is_object())
    for (auto it = doc.begin(); it != doc.end(); ++it) r.summary["top_level_keys"].push_back(it.key());
  if (best_name == "experiment" && best.empty()) {
    try {
      ExperimentFromJson(doc, path);
    } catch (const InputError& e) {
      r.problems.push_back(e.field() + ": " + e.detail());
    }
  }
  return r;
}

}  // namespace

InspectReport InspectFile(const std::string& path, const std::string& schema_hint) {
  {
    std::ifstream probe(path);
    if (!probe) throw InputError(path, "", "cannot open file (missing or unreadable)");
  }
  if (LooksLikeHdf5(path)) return InspectHdf5(path);
  std::ifstream in(path);
  char c = 0;
  while (in.get(c) && std::isspace(static_cast<unsigned char>(c))) {
  }
  if (c == '{' || c == '[') return InspectJson(path, schema_hint);
  throw InputError(path, "", "neither an HDF5 artefact nor a JSON config");
}

std::string FormatReport(const InspectReport& r) {
  std::ostringstream os;
  os << "file:    " << r.file << "\n";
  os << "format:  " << r.format << "\n";
  os << "schema:  " << (r.schema.empty() ? "(unknown)" : r.schema);
  if (r.summary.contains("title")) os << " — " << r.summary["title"].get<std::string>();
  os << "\n";
  if (r.format == "hdf5" && r.summary.contains("attributes")) {
    const auto& a = r.summary["attributes"];
    for (const char* k : {"schema_version", "status", "created_by", "seed"})
      if (a.contains(k)) os << std::left << std::setw(9) << (std::string(k) + ":") << " " << a[k].dump() << "\n";
    if (a.contains("inputs") && a["inputs"].is_array()) {
      os << "inputs:\n";
      for (const auto& in : a["inputs"])
        os << "  " << std::left << std::setw(12) << in.value("role", "?") << " " << in.value("path", "?")
           << (in.contains("section") ? " " + in["section"].get<std::string>() : "") << "  sha256 "
           << in.value("sha256", "").substr(0, 16) << "…\n";
    }
    if (a.contains("config")) os << "config:  " << a["config"].dump() << "\n";
    if (r.summary.contains("datasets")) {
      os << "datasets:\n";
      for (auto it = r.summary["datasets"].begin(); it != r.summary["datasets"].end(); ++it) {
        const auto& d = it.value();
        os << "  " << std::left << std::setw(40) << it.key() << " " << std::setw(7) << d["dtype"].get<std::string>()
           << " " << std::setw(12) << d["dims"].dump();
        if (d.contains("units")) os << " [" << d["units"].get<std::string>() << "]";
        if (d.contains("min")) os << "  min " << std::setprecision(6) << d["min"].get<double>() << "  max " << d["max"].get<double>();
        if (d.contains("nonfinite")) os << "  NONFINITE " << d["nonfinite"].dump();
        if (d.contains("values")) os << "  " << d["values"].dump();
        os << "\n";
      }
    }
  } else if (r.summary.contains("top_level_keys")) {
    os << "keys:    " << r.summary["top_level_keys"].dump() << "\n";
  }
  if (r.problems.empty()) {
    os << "valid:   yes\n";
  } else {
    os << "valid:   no\n";
    for (const auto& p : r.problems) os << "  " << p << "\n";
  }
  return os.str();
}

}  // namespace msk::io
