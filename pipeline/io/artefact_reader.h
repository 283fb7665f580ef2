// Reads one artefact and refuses it, each with its own message (an
// InputError naming the file and the HDF5 path), when:
//   - the file is missing, not HDF5, or truncated/corrupt;
//   - it is another kind of artefact, or another schema version;
//   - it is a checkpoint (status "partial") of a run that did not finish;
//   - a required dataset/attribute is missing, has the wrong dtype or dims,
//     holds NaN/Inf where numbers are required, or is out of its range;
//   - an input it was computed from has changed since (sha256 differs), or
//     is gone — unless ReadOptions::verify_inputs is false.
// Accessors return Eigen types (matrices with the HDF5 dims as rows, cols).
#pragma once

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

#include "pipeline/core/provenance.h"
#include "pipeline/io/artefact_schema.h"
#include "pipeline/io/artefact_tree.h"
#include "pipeline/io/artefact_validate.h"

namespace msk::io {

struct ReadOptions {
  bool verify_inputs = true;  // recompute recorded input digests
  bool allow_partial = false; // accept a checkpoint (msk-inspect)
};

class ArtefactReader {
 public:
  ArtefactReader(std::string path, const std::string& kind, ReadOptions options = {});

  Eigen::MatrixXd Matrix(const std::string& path) const;  // 2-D float64
  Eigen::VectorXd Vector(const std::string& path) const;  // 1-D float64
  double Scalar(const std::string& path) const;           // 0-D float64
  std::vector<std::int64_t> Ints(const std::string& path) const;
  std::vector<std::string> Strings(const std::string& path) const;
  nlohmann::json JsonAttribute(const std::string& group, const std::string& name) const;
  std::string StringAttribute(const std::string& group, const std::string& name) const;
  bool Has(const std::string& dataset_path) const { return tree_.find(dataset_path) != nullptr; }

  // Names of the instances below `parent` (e.g. "/movements"), sorted.
  std::vector<std::string> Instances(const std::string& parent) const;

  // The artefact must have been computed from the file at `path` as input
  // `role` (same sha256): refuses e.g. a movement file made from another model.
  void RequireInput(const std::string& role, const std::string& path) const;

  const std::string& path() const { return path_; }
  const std::vector<InputFile>& inputs() const { return inputs_; }
  const nlohmann::json& config() const { return config_; }
  std::uint64_t seed() const { return seed_; }
  std::string status() const;
  std::string created_by() const;
  const ArtefactTree& tree() const { return tree_; }
  const ArtefactSchema& schema() const { return schema_; }

 private:
  const Dataset& Get(const std::string& path, DType dtype, size_t rank) const;

  std::string path_;
  const ArtefactSchema& schema_;
  ArtefactTree tree_;
  std::vector<InputFile> inputs_;
  nlohmann::json config_;
  std::uint64_t seed_ = 0;
};

// Identifies the kind of an artefact file from its root "schema" attribute.
std::string DetectArtefactKind(const ArtefactTree& tree, const std::string& file);

// A stage's --in files sorted by artefact kind: every kind of `kinds` ("activations",
// "movements", ...) exactly once, nothing else. InputError naming the file (a wrong kind, a
// kind given twice) or "--in" (a kind missing, with who makes it: `made_by[i]`).
std::map<std::string, std::string> SortInputsByKind(const std::vector<std::string>& files,
                                                    const std::vector<std::string>& kinds,
                                                    const std::vector<std::string>& made_by, const std::string& tool);

// The artefact must have been made from the same sections of the experiment file at
// `experiment` as it records (role "experiment"): refuses e.g. synergies made with another
// experiment's /synergies section (InputError naming the artefact and /@inputs).
void RequireSameExperimentSections(const ArtefactReader& artefact, const std::string& experiment);

// Recorded inputs whose digest no longer matches (or that are gone), as
// "role (path): reason" lines.
std::vector<std::string> StaleInputs(const std::vector<InputFile>& inputs);

}  // namespace msk::io
