// Strict JSON configuration files, validated against JSON Schema files in
// schemas/ with valijson (docs/design.md §5). Schemas are the single source of
// truth: they carry types, ranges, required keys and additionalProperties:false,
// so an unknown key, a missing key, a wrong type or an out-of-range value is
// reported as
//   <file>: <JSON pointer>: <what was expected>
// and thrown as InputError (exit 2). Nothing in msk hand-validates what a
// schema can say.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace msk {

// Directory holding *.schema.json: $MSK_SCHEMA_DIR if set, else <source>/schemas.
std::string SchemaDirectory();

// schemas/<name>.schema.json, e.g. SchemaPath("experiment").
std::string SchemaPath(const std::string& name);

// Parsed schema document (cached per process; thread-safe).
const nlohmann::json& LoadSchema(const std::string& name);

// Reads and parses a JSON file. Missing/unreadable file or a syntax error →
// InputError naming the file (and byte offset for syntax errors).
nlohmann::json ReadJsonFile(const std::string& path);

// Validates `doc` against schema `name`; on failure throws InputError whose
// file is `file_label` and whose field is the JSON pointer of the first (most
// specific) violation; the message lists every violation found.
void ValidateJson(const nlohmann::json& doc, const std::string& name,
                  const std::string& file_label);

// ReadJsonFile + ValidateJson.
nlohmann::json LoadValidatedJson(const std::string& path, const std::string& name);

// Returns the list of violations (empty when valid) without throwing; each is
// "<JSON pointer>: <description>".
std::vector<std::string> JsonViolations(const nlohmann::json& doc, const std::string& name);

}  // namespace msk
