// Provenance of an artefact (docs/design.md §3): which tool made it, from which
// inputs (each with the sha256 it had), with which effective configuration and
// seed. Stored as root attributes of every artefact.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace msk {

// One input file. When `section` is a JSON pointer (e.g. "/cmc"), the file is
// JSON and `sha256` is the digest of that section's canonical dump, so editing
// an unrelated section of an experiment file does not make artefacts stale.
struct InputFile {
  std::string role;     // "model", "experiment", "movements", ...
  std::string path;     // absolute path at the time the artefact was made
  std::string section;  // "" = whole file
  std::string sha256;
};

// Computes the sha256 of `path` (or of its JSON `section`).
InputFile DescribeInput(const std::string& role, const std::string& path,
                        const std::string& section = "");

// Recomputes the digest of `input` now; InputError if the file is gone or the
// section is missing.
std::string CurrentSha256(const InputFile& input);

struct Provenance {
  std::string tool;                 // e.g. "msk-cmc"
  std::vector<InputFile> inputs;
  nlohmann::json config = nlohmann::json::object();  // effective options
  std::uint64_t seed = 0;

  // "msk-cmc 0.1.0 (git describe)"
  std::string CreatedBy() const;
};

nlohmann::json InputsToJson(const std::vector<InputFile>& inputs);
// `file` names the artefact the JSON came from, for error messages.
std::vector<InputFile> InputsFromJson(const nlohmann::json& j, const std::string& file);

}  // namespace msk
