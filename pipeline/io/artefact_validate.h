// Checks an ArtefactTree against its ArtefactSchema: the standard root
// attributes, every group/instance, every dataset's presence, dtype, rank,
// symbolic dims (bound consistently across the file, or per instance for
// local dims), units, finiteness and [min, max], and that nothing unknown is
// present. Each problem names the HDF5 path and what was expected.
#pragma once

#include <string>
#include <vector>

#include "pipeline/io/artefact_schema.h"
#include "pipeline/io/artefact_tree.h"

namespace msk::io {

struct Problem {
  std::string path;     // HDF5 path, "/@status" for a root attribute
  std::string message;  // what is wrong / expected
};

enum class Completeness {
  kComplete,    // a finished artefact: required instances must be present
  kCheckpoint,  // a .partial: only what is there is checked
};

// Root attributes every artefact carries (docs/design.md §3).
extern const char* const kRootAttributes[7];

std::vector<Problem> ValidateTree(const ArtefactTree& tree, const ArtefactSchema& schema,
                                  Completeness completeness);

// Checks only one group instance (used by the writer before checkpointing a
// unit): dims are bound against the whole tree, but only the values below
// `group_path` are scanned and only problems there are reported.
std::vector<Problem> ValidateGroup(const ArtefactTree& tree, const ArtefactSchema& schema,
                                   const std::string& group_path);

}  // namespace msk::io
