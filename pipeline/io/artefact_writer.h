// Writes one artefact (docs/design.md §3) through its schema:
//   ArtefactWriter w("activations", "out/activations.h5", provenance);
//   auto done = w.Resume();                 // completed units of a killed run
//   for (movement not in done) {
//     w.PutMatrix("/movements/theta_x/U", U);  ...
//     w.Checkpoint("/movements/theta_x");   // unit → out/activations.h5.partial
//   }
//   w.Commit();                             // → out/activations.h5, .partial removed
//
// Guarantees:
//  - `X.h5` appears only at Commit, complete and valid against the schema
//    (status "complete"); a run that dies leaves no `X.h5` (an older X.h5 is
//    replaced atomically or left untouched).
//  - `X.h5.partial` is only ever replaced atomically (temporary + fsync +
//    rename), so after SIGKILL it is either absent or a valid checkpoint
//    (status "partial") holding the units completed so far.
//  - Resume() reuses a checkpoint only if its schema version, config, seed
//    and inputs (sha256) equal this run's, so a resumed run produces the same
//    file as an uninterrupted one.
// Every Put* checks the dataset against the schema at once (dtype, rank,
// dims, units come from the schema) — a mismatch is a defect of the caller
// (InternalError), not user input.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "pipeline/core/provenance.h"
#include "pipeline/io/artefact_schema.h"
#include "pipeline/io/artefact_tree.h"

namespace msk::io {

class ArtefactWriter {
 public:
  ArtefactWriter(const std::string& kind, std::string path, Provenance provenance);
  ~ArtefactWriter() = default;
  ArtefactWriter(const ArtefactWriter&) = delete;
  ArtefactWriter& operator=(const ArtefactWriter&) = delete;

  // Loads `<path>.partial` if it was made by an identical run and returns the
  // group paths of its completed checkpoint units; otherwise discards it and
  // returns {}. `note` (optional) receives a human-readable account.
  std::set<std::string> Resume(std::string* note = nullptr);

  // Matrices are stored with their rows/cols as HDF5 dims [rows, cols].
  void PutMatrix(const std::string& path, const Eigen::MatrixXd& m);
  void PutVector(const std::string& path, const Eigen::VectorXd& v);
  void PutScalar(const std::string& path, double value);
  void PutInts(const std::string& path, const std::vector<std::int64_t>& values);
  void PutStrings(const std::string& path, const std::vector<std::string>& values);

  void PutAttribute(const std::string& group, const std::string& name, const std::string& value);
  void PutAttribute(const std::string& group, const std::string& name, double value);
  void PutAttribute(const std::string& group, const std::string& name, std::int64_t value);
  void PutJsonAttribute(const std::string& group, const std::string& name, const nlohmann::json& value);

  // Marks the unit at `group` (a checkpoint_unit instance) complete, checks it
  // and atomically rewrites `<path>.partial` with everything completed so far.
  void Checkpoint(const std::string& group);

  // Validates the whole artefact (required instances present) and atomically
  // publishes it at `path`; removes the checkpoint. Problems → InternalError
  // listing them (nothing is published).
  void Commit();

  // What has been put so far, including the units restored by Resume() (a resumed
  // stage reads the state it continues from here, e.g. the last ILC trial).
  const ArtefactTree& tree() const { return tree_; }
  const std::string& path() const { return path_; }
  std::string partial_path() const { return path_ + ".partial"; }
  const ArtefactSchema& schema() const { return schema_; }

 private:
  void Put(const std::string& path, Dataset d);
  void StampRoot(ArtefactTree& tree, const std::string& status) const;
  void Save(const ArtefactTree& tree, const std::string& target) const;

  const ArtefactSchema& schema_;
  std::string path_;
  Provenance provenance_;
  ArtefactTree tree_;
  std::set<std::string> completed_units_;
};

// True when `path` exists, is a complete valid artefact of `kind`, and was
// made with the same config, seed and input digests as `provenance` — i.e.
// re-running would reproduce it (used for "up to date" without --force).
bool IsUpToDate(const std::string& path, const std::string& kind, const Provenance& provenance);

}  // namespace msk::io
