// What msk-inspect reports about a file: for an HDF5 artefact its schema,
// status, provenance (with each input's digest checked now) and a per-dataset
// summary (dims, units, min/max); for a JSON config the schema it matches.
// Validation problems are collected, not thrown, so a broken file can still
// be described.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace msk::io {

struct InspectReport {
  std::string file;
  std::string format;  // "hdf5" | "json"
  std::string schema;  // "msk.activations" / "experiment"
  nlohmann::json summary = nlohmann::json::object();  // everything printable
  std::vector<std::string> problems;                  // empty = valid
};

// Missing or unreadable file / unknown format → InputError. `schema_hint`
// forces the schema name for JSON files (e.g. "experiment").
InspectReport InspectFile(const std::string& path, const std::string& schema_hint = "");

// Human-readable text of the report.
std::string FormatReport(const InspectReport& report);

}  // namespace msk::io
