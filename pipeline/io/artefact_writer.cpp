#include "pipeline/io/artefact_writer.h"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "pipeline/core/atomic_file.h"
#include "pipeline/core/error.h"
#include "pipeline/core/require.h"
#include "pipeline/io/artefact_validate.h"
#include "pipeline/io/hdf5_store.h"

namespace msk::io {
namespace {

std::string ProblemsText(const std::vector<Problem>& problems) {
  std::ostringstream os;
  for (const auto& p : problems) os << "\n  " << p.path << ": " << p.message;
  return os.str();
}

// Same run ⇔ same schema version, config, seed and input digests.
bool SameRun(const ArtefactTree& tree, const ArtefactSchema& schema, const Provenance& p, std::string* why) {
  const Group* root = tree.find_group("/");
  auto str = [&](const char* name) -> std::string {
    auto it = root->attributes.find(name);
    if (it == root->attributes.end()) return "";
    auto s = std::get_if<std::string>(&it->second);
    return s ? *s : "";
  };
  auto num = [&](const char* name) -> std::int64_t {
    auto it = root->attributes.find(name);
    if (it == root->attributes.end()) return -1;
    auto v = std::get_if<std::int64_t>(&it->second);
    return v ? *v : -1;
  };
  if (str("schema") != schema.artefact || num("schema_version") != schema.version) {
    *why = "it was written for another schema or version";
    return false;
  }
  if (!nlohmann::json::accept(str("config")) || nlohmann::json::parse(str("config")) != p.config) {
    *why = "its configuration differs";
    return false;
  }
  if (static_cast<std::uint64_t>(num("seed")) != p.seed) {
    *why = "its seed differs";
    return false;
  }
  if (!nlohmann::json::accept(str("inputs"))) {
    *why = "its input list is unreadable";
    return false;
  }
  const auto recorded = nlohmann::json::parse(str("inputs"));
  nlohmann::json now = InputsToJson(p.inputs);
  // Compare digests and roles; paths may be spelled differently.
  if (recorded.size() != now.size()) {
    *why = "its inputs differ";
    return false;
  }
  for (size_t i = 0; i < now.size(); ++i) {
    if (recorded[i].value("role", "") != now[i].value("role", "") ||
        recorded[i].value("sha256", "") != now[i].value("sha256", "") ||
        recorded[i].value("section", "") != now[i].value("section", "")) {
      *why = "input " + now[i].value("role", "") + " (" + now[i].value("path", "") + ") changed";
      return false;
    }
  }
  return true;
}

}  // namespace

ArtefactWriter::ArtefactWriter(const std::string& kind, std::string path, Provenance provenance)
    : schema_(GetArtefactSchema(kind)), path_(std::move(path)), provenance_(std::move(provenance)) {
  RequireWritableOutput(path_);
  RemoveStaleTemporaries(path_);
  RemoveStaleTemporaries(partial_path());
}

std::set<std::string> ArtefactWriter::Resume(std::string* note) {
  completed_units_.clear();
  tree_ = ArtefactTree();
  if (!std::filesystem::exists(partial_path())) return {};
  std::string why;
  try {
    ArtefactTree loaded = LoadHdf5(partial_path());
    const auto problems = ValidateTree(loaded, schema_, Completeness::kCheckpoint);
    if (!problems.empty()) {
      why = "it is not a valid checkpoint:" + ProblemsText(problems);
    } else if (SameRun(loaded, schema_, provenance_, &why)) {
      for (const auto& g : schema_.groups) {
        if (!g.checkpoint_unit || !loaded.has_group(g.parent())) continue;
        if (g.variable.empty()) {  // a fixed unit (e.g. a measurement made once before the others)
          if (loaded.find_group(g.path)->attributes.count("complete")) completed_units_.insert(g.path);
          continue;
        }
        for (const auto& name : loaded.child_groups(g.parent())) {
          const std::string p = g.instance_path(name);
          const Group* unit = loaded.find_group(p);
          if (g.accepts_instance(name) && unit->attributes.count("complete")) completed_units_.insert(p);
        }
      }
      tree_ = std::move(loaded);
      if (note) *note = "resuming from " + partial_path() + " (" + std::to_string(completed_units_.size()) + " units done)";
      return completed_units_;
    }
  } catch (const InputError& e) {
    why = std::string("it is unreadable: ") + e.what();
  }
  std::remove(partial_path().c_str());
  if (note) *note = "discarded checkpoint " + partial_path() + " because " + why;
  return {};
}

void ArtefactWriter::Put(const std::string& path, Dataset d) {
  std::string instance;
  const GroupSpec* g = schema_.match_group(ParentPath(path), &instance);
  MSK_DEMAND(g != nullptr, "no schema group for " + path + " in " + schema_.artefact);
  const DatasetSpec* spec = g->dataset(BaseName(path));
  MSK_DEMAND(spec != nullptr, "dataset " + path + " is not in schema " + schema_.artefact);
  MSK_DEMAND(spec->dtype == d.dtype, "dataset " + path + ": wrong dtype for the schema");
  MSK_DEMAND(spec->dims.size() == d.dims.size(),
             "dataset " + path + ": rank " + std::to_string(d.dims.size()) + " but the schema says " +
                 std::to_string(spec->dims.size()));
  d.units = spec->units;
  tree_.put(path, std::move(d));
  const auto problems = ValidateGroup(tree_, schema_, path);
  for (const auto& p : problems)
    MSK_DEMAND(p.path != path, "dataset " + path + " breaks schema " + schema_.artefact + ": " + p.message);
}

void ArtefactWriter::PutMatrix(const std::string& path, const Eigen::MatrixXd& m) {
  Dataset d;
  d.dtype = DType::kFloat64;
  d.dims = {static_cast<std::uint64_t>(m.rows()), static_cast<std::uint64_t>(m.cols())};
  d.f64.resize(static_cast<size_t>(m.size()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) d.f64[static_cast<size_t>(i * m.cols() + j)] = m(i, j);
  Put(path, std::move(d));
}

void ArtefactWriter::PutVector(const std::string& path, const Eigen::VectorXd& v) {
  Dataset d;
  d.dtype = DType::kFloat64;
  d.dims = {static_cast<std::uint64_t>(v.size())};
  d.f64.assign(v.data(), v.data() + v.size());
  Put(path, std::move(d));
}

void ArtefactWriter::PutScalar(const std::string& path, double value) {
  Dataset d;
  d.dtype = DType::kFloat64;
  d.f64 = {value};
  Put(path, std::move(d));
}

void ArtefactWriter::PutInts(const std::string& path, const std::vector<std::int64_t>& values) {
  Dataset d;
  d.dtype = DType::kInt64;
  d.dims = {values.size()};
  d.i64 = values;
  Put(path, std::move(d));
}

void ArtefactWriter::PutStrings(const std::string& path, const std::vector<std::string>& values) {
  Dataset d;
  d.dtype = DType::kString;
  d.dims = {values.size()};
  d.str = values;
  Put(path, std::move(d));
}

void ArtefactWriter::PutAttribute(const std::string& group, const std::string& name, const std::string& value) {
  tree_.group(group).attributes[name] = value;
}
void ArtefactWriter::PutAttribute(const std::string& group, const std::string& name, double value) {
  tree_.group(group).attributes[name] = value;
}
void ArtefactWriter::PutAttribute(const std::string& group, const std::string& name, std::int64_t value) {
  tree_.group(group).attributes[name] = value;
}
void ArtefactWriter::PutJsonAttribute(const std::string& group, const std::string& name, const nlohmann::json& value) {
  tree_.group(group).attributes[name] = value.dump();
}

void ArtefactWriter::StampRoot(ArtefactTree& tree, const std::string& status) const {
  auto& attrs = tree.group("/").attributes;
  attrs["schema"] = schema_.artefact;
  attrs["schema_version"] = schema_.version;
  attrs["created_by"] = provenance_.CreatedBy();
  attrs["inputs"] = InputsToJson(provenance_.inputs).dump();
  attrs["config"] = provenance_.config.dump();
  attrs["seed"] = static_cast<std::int64_t>(provenance_.seed);
  attrs["status"] = status;
}

void ArtefactWriter::Save(const ArtefactTree& tree, const std::string& target) const {
  WriteFileAtomically(target, [&](const std::string& tmp) { SaveHdf5(tree, tmp); });
}

void ArtefactWriter::Checkpoint(const std::string& group) {
  std::string instance;
  const GroupSpec* g = schema_.match_group(group, &instance);
  MSK_DEMAND(g && g->checkpoint_unit, group + " is not a checkpoint unit of " + schema_.artefact);
  tree_.group(group).attributes["complete"] = std::int64_t{1};
  const auto problems = ValidateGroup(tree_, schema_, group);
  MSK_DEMAND(problems.empty(), "unit " + group + " breaks schema " + schema_.artefact + ":" + ProblemsText(problems));
  completed_units_.insert(group);
  // The checkpoint holds the fixed groups and completed units only.
  ArtefactTree snapshot;
  for (const auto& spec : schema_.groups) {
    if (!spec.checkpoint_unit) {
      if (spec.variable.empty() && tree_.has_group(spec.path)) {
        for (const auto& name : tree_.child_datasets(spec.path))
          snapshot.put(JoinPath(spec.path, name), *tree_.find(JoinPath(spec.path, name)));
        snapshot.group(spec.path).attributes = tree_.find_group(spec.path)->attributes;
      } else if (!spec.variable.empty() && tree_.has_group(spec.parent())) {
        for (const auto& name : tree_.child_groups(spec.parent()))
          if (spec.accepts_instance(name)) snapshot.copy_subtree(tree_, spec.instance_path(name));
      }
    }
  }
  for (const auto& unit : completed_units_) snapshot.copy_subtree(tree_, unit);
  StampRoot(snapshot, "partial");
  Save(snapshot, partial_path());
}

void ArtefactWriter::Commit() {
  ArtefactTree final_tree = tree_;
  for (const auto& unit : completed_units_) final_tree.group(unit).attributes.erase("complete");
  StampRoot(final_tree, "complete");
  const auto problems = ValidateTree(final_tree, schema_, Completeness::kComplete);
  if (!problems.empty())
    throw InternalError("refusing to publish " + path_ + ": it breaks schema " + schema_.artefact + ":" +
                        ProblemsText(problems));
  Save(final_tree, path_);
  std::remove(partial_path().c_str());
}

bool IsUpToDate(const std::string& path, const std::string& kind, const Provenance& provenance) {
  if (!std::filesystem::exists(path)) return false;
  try {
    const ArtefactSchema& schema = GetArtefactSchema(kind);
    ArtefactTree tree = LoadHdf5(path);
    if (!ValidateTree(tree, schema, Completeness::kComplete).empty()) return false;
    std::string why;
    return SameRun(tree, schema, provenance, &why);
  } catch (const InputError&) {
    return false;
  }
}

}  // namespace msk::io
