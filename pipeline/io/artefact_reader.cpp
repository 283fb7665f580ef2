#include <algorithm>
#include "pipeline/io/artefact_reader.h"

#include <filesystem>
#include <sstream>

#include "pipeline/core/error.h"
#include "pipeline/io/hdf5_store.h"

namespace msk::io {

std::string DetectArtefactKind(const ArtefactTree& tree, const std::string& file) {
  return KindOfArtefactName(GetStringAttribute(tree, "/", "schema", file), file);
}

std::vector<std::string> StaleInputs(const std::vector<InputFile>& inputs) {
  std::vector<std::string> out;
  for (const auto& in : inputs) {
    const std::string who = in.role + " (" + in.path + (in.section.empty() ? "" : " " + in.section) + ")";
    if (!std::filesystem::exists(in.path)) {
      out.push_back(who + ": no longer exists");
      continue;
    }
    try {
      const std::string now = CurrentSha256(in);
      if (now != in.sha256) out.push_back(who + ": changed since (sha256 " + in.sha256.substr(0, 12) + "… now " +
                                          now.substr(0, 12) + "…)");
    } catch (const InputError& e) {
      out.push_back(who + ": " + e.detail());
    }
  }
  return out;
}

ArtefactReader::ArtefactReader(std::string path, const std::string& kind, ReadOptions options)
    : path_(std::move(path)), schema_(GetArtefactSchema(kind)) {
  tree_ = LoadHdf5(path_);
  const Group* root = tree_.find_group("/");
  // Kind and version first: a wrong kind would otherwise drown in a list of
  // "missing dataset" problems.
  if (!root->attributes.count("schema"))
    throw InputError(path_, "/@schema", "not an msk artefact (no schema attribute)");
  const std::string found = GetStringAttribute(tree_, "/", "schema", path_);
  if (found != schema_.artefact)
    throw InputError(path_, "/@schema", "is a \"" + found + "\" artefact, expected \"" + schema_.artefact + "\"");
  if (root->attributes.count("schema_version")) {
    const auto v = GetIntAttribute(tree_, "/", "schema_version", path_);
    if (v != schema_.version)
      throw InputError(path_, "/@schema_version", "written with schema version " + std::to_string(v) +
                                                     ", this msk reads version " + std::to_string(schema_.version));
  }
  if (root->attributes.count("status") && status() == "partial" && !options.allow_partial)
    throw InputError(path_, "/@status", "is an unfinished checkpoint (status \"partial\"); re-run the stage that makes it");
  const auto problems = ValidateTree(tree_, schema_, options.allow_partial && status() == "partial"
                                                         ? Completeness::kCheckpoint
                                                         : Completeness::kComplete);
  if (!problems.empty()) {
    std::string what = problems.front().message;
    if (problems.size() > 1) {
      what += " (and " + std::to_string(problems.size() - 1) + " more:";
      for (size_t i = 1; i < problems.size() && i < 6; ++i) what += " " + problems[i].path + ": " + problems[i].message + ";";
      what += ")";
    }
    throw InputError(path_, problems.front().path, what);
  }
  inputs_ = InputsFromJson(GetJsonAttribute(tree_, "/", "inputs", path_), path_);
  config_ = GetJsonAttribute(tree_, "/", "config", path_);
  seed_ = static_cast<std::uint64_t>(GetIntAttribute(tree_, "/", "seed", path_));
  if (options.verify_inputs) {
    const auto stale = StaleInputs(inputs_);
    if (!stale.empty())
      throw InputError(path_, "/@inputs", "was computed from an input that " + stale.front().substr(stale.front().find(": ") + 2) +
                                              ": " + stale.front().substr(0, stale.front().find(": ")) +
                                              "; re-run the stage that makes this file");
  }
}

std::string ArtefactReader::status() const { return GetStringAttribute(tree_, "/", "status", path_); }
std::string ArtefactReader::created_by() const { return GetStringAttribute(tree_, "/", "created_by", path_); }

const Dataset& ArtefactReader::Get(const std::string& path, DType dtype, size_t rank) const {
  const Dataset* d = tree_.find(path);
  if (!d) throw InputError(path_, path, "missing dataset");
  if (d->dtype != dtype) throw InputError(path_, path, std::string("expected ") + DTypeName(dtype));
  if (d->dims.size() != rank)
    throw InputError(path_, path, "expected a " + std::to_string(rank) + "-D dataset, found " +
                                      std::to_string(d->dims.size()) + "-D");
  return *d;
}

Eigen::MatrixXd ArtefactReader::Matrix(const std::string& path) const {
  const Dataset& d = Get(path, DType::kFloat64, 2);
  const auto rows = static_cast<Eigen::Index>(d.dims[0]), cols = static_cast<Eigen::Index>(d.dims[1]);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j) m(i, j) = d.f64[static_cast<size_t>(i * cols + j)];
  return m;
}

Eigen::VectorXd ArtefactReader::Vector(const std::string& path) const {
  const Dataset& d = Get(path, DType::kFloat64, 1);
  return Eigen::Map<const Eigen::VectorXd>(d.f64.data(), static_cast<Eigen::Index>(d.f64.size()));
}

double ArtefactReader::Scalar(const std::string& path) const { return Get(path, DType::kFloat64, 0).f64.at(0); }

std::vector<std::int64_t> ArtefactReader::Ints(const std::string& path) const {
  return Get(path, DType::kInt64, 1).i64;
}

std::vector<std::string> ArtefactReader::Strings(const std::string& path) const {
  return Get(path, DType::kString, 1).str;
}

nlohmann::json ArtefactReader::JsonAttribute(const std::string& group, const std::string& name) const {
  return GetJsonAttribute(tree_, group, name, path_);
}
std::string ArtefactReader::StringAttribute(const std::string& group, const std::string& name) const {
  return GetStringAttribute(tree_, group, name, path_);
}

std::vector<std::string> ArtefactReader::Instances(const std::string& parent) const {
  return tree_.has_group(parent) ? tree_.child_groups(parent) : std::vector<std::string>{};
}

void ArtefactReader::RequireInput(const std::string& role, const std::string& path) const {
  for (const auto& in : inputs_) {
    if (in.role != role) continue;
    InputFile now = in;
    now.path = path;
    const std::string sha = CurrentSha256(now);
    if (sha != in.sha256)
      throw InputError(path_, "/@inputs", "was made from another " + role + " (" + in.path + ", sha256 " +
                                              in.sha256.substr(0, 12) + "…) than " + path + " (sha256 " +
                                              sha.substr(0, 12) + "…)");
    return;
  }
  throw InputError(path_, "/@inputs", "records no " + role + " input");
}

std::map<std::string, std::string> SortInputsByKind(const std::vector<std::string>& files,
                                                    const std::vector<std::string>& kinds,
                                                    const std::vector<std::string>& made_by, const std::string& tool) {
  MSK_DEMAND(kinds.size() == made_by.size(), "SortInputsByKind: one producer per kind");
  std::map<std::string, std::string> sorted;
  for (const auto& f : files) {
    const std::string kind = DetectArtefactKind(LoadHdf5(f), f);
    if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) {
      std::string expected;
      for (const auto& k : kinds) expected += (expected.empty() ? "" : " and ") + k + ".h5";
      throw InputError(f, "/@schema", tool + " reads " + expected + ", not msk." + kind);
    }
    if (sorted.count(kind)) throw InputError(f, "--in", "two msk." + kind + " inputs given (" + sorted[kind] + " and " + f + ")");
    sorted[kind] = f;
  }
  for (size_t i = 0; i < kinds.size(); ++i)
    if (!sorted.count(kinds[i]))
      throw InputError("", "--in", "a" + std::string(kinds[i][0] == 'a' ? "n " : " ") + kinds[i] + ".h5 (from " +
                                       made_by[i] + ") is required");
  return sorted;
}

void RequireSameExperimentSections(const ArtefactReader& a, const std::string& experiment) {
  for (const InputFile& in : a.inputs()) {
    if (in.role != "experiment") continue;
    const InputFile now = DescribeInput("experiment", experiment, in.section);
    if (now.sha256 != in.sha256)
      throw InputError(a.path(), "/@inputs",
                       "was made with another experiment section " + in.section + " (" + in.path + ") than " +
                           experiment + "'s: re-run the upstream stage");
  }
}

}  // namespace msk::io
