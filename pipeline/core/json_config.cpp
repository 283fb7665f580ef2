#include "pipeline/core/json_config.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include "pipeline/core/error.h"

namespace msk {
namespace {

// valijson reports a violation's location as {"<root>", "[cmc]", "[0]", ...}.
std::string ToJsonPointer(const std::vector<std::string>& context) {
  std::string out;
  for (const auto& part : context) {
    if (part == "<root>") continue;
    std::string key = part;
    if (key.size() >= 2 && key.front() == '[' && key.back() == ']') key = key.substr(1, key.size() - 2);
    out += "/" + key;
  }
  return out.empty() ? "/" : out;
}

struct CompiledSchema {
  nlohmann::json document;
  valijson::Schema schema;
};

std::mutex& CacheMutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, std::unique_ptr<CompiledSchema>>& Cache() {
  static std::map<std::string, std::unique_ptr<CompiledSchema>> c;
  return c;
}

const CompiledSchema& Compiled(const std::string& name) {
  std::lock_guard<std::mutex> lock(CacheMutex());
  auto& cache = Cache();
  auto it = cache.find(name);
  if (it != cache.end()) return *it->second;
  auto entry = std::make_unique<CompiledSchema>();
  const std::string path = SchemaPath(name);
  try {
    entry->document = LoadSchema(name);
    valijson::SchemaParser parser;
    valijson::adapters::NlohmannJsonAdapter adapter(entry->document);
    parser.populateSchema(adapter, entry->schema);
  } catch (const InternalError&) {
    throw;
  } catch (const std::exception& e) {
    throw InternalError("schema " + path + " could not be compiled: " + e.what());
  }
  auto& ref = *entry;
  cache.emplace(name, std::move(entry));
  return ref;
}

}  // namespace

std::string SchemaDirectory() {
  if (const char* env = std::getenv("MSK_SCHEMA_DIR"); env && *env) return env;
  return std::string(MSK_SOURCE_DIR) + "/schemas";
}

std::string SchemaPath(const std::string& name) { return SchemaDirectory() + "/" + name + ".schema.json"; }

const nlohmann::json& LoadSchema(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, nlohmann::json> documents;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = documents.find(name);
  if (it != documents.end()) return it->second;
  try {
    return documents.emplace(name, ReadJsonFile(SchemaPath(name))).first->second;
  } catch (const InputError& e) {
    throw InternalError(std::string("schema ") + name + " unusable: " + e.what());
  }
}

nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file (missing or unreadable)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  try {
    return nlohmann::json::parse(buffer.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, "", std::string("not valid JSON (byte ") + std::to_string(e.byte) +
                                   "): " + e.what());
  }
}

namespace {

// The subschema that governs `pointer` in a document (following properties,
// patternProperties, items and local $refs), or null if it cannot be found.
const nlohmann::json* SubschemaAt(const nlohmann::json& root, const nlohmann::json* node,
                                  const std::vector<std::string>& parts, size_t i) {
  while (node && node->is_object() && node->contains("$ref")) {
    const std::string ref = (*node)["$ref"];
    if (ref.rfind("#/", 0) != 0) return nullptr;
    const nlohmann::json::json_pointer ptr(ref.substr(1));
    node = root.contains(ptr) ? &root.at(ptr) : nullptr;
  }
  if (!node || i == parts.size()) return node;
  const std::string& key = parts[i];
  if (node->contains("properties") && (*node)["properties"].contains(key))
    return SubschemaAt(root, &(*node)["properties"][key], parts, i + 1);
  if (node->contains("patternProperties"))
    for (auto it = (*node)["patternProperties"].begin(); it != (*node)["patternProperties"].end(); ++it)
      if (std::regex_search(key, std::regex(it.key()))) return SubschemaAt(root, &it.value(), parts, i + 1);
  if (node->contains("items") && (*node)["items"].is_object()) return SubschemaAt(root, &(*node)["items"], parts, i + 1);
  return nullptr;
}

std::vector<std::string> SplitPointer(const std::string& pointer) {
  std::vector<std::string> parts;
  std::string cur;
  for (size_t i = 1; i < pointer.size(); ++i) {
    if (pointer[i] == '/') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += pointer[i];
    }
  }
  if (pointer.size() > 1) parts.push_back(cur);
  return parts;
}

std::string Expected(const nlohmann::json& schema_doc, const std::string& pointer) {
  const nlohmann::json* sub = SubschemaAt(schema_doc, &schema_doc, SplitPointer(pointer), 0);
  if (!sub || !sub->is_object()) return "";
  std::string out;
  if (sub->contains("type")) out += "expected " + ((*sub)["type"].is_string() ? (*sub)["type"].get<std::string>() : (*sub)["type"].dump());
  if (sub->contains("enum")) out += (out.empty() ? "expected one of " : " in ") + (*sub)["enum"].dump();
  for (const char* k : {"minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum", "minItems", "maxItems", "pattern"})
    if (sub->contains(k)) out += std::string(out.empty() ? "" : ", ") + k + " " + (*sub)[k].dump();
  if (sub->contains("description")) out += " (" + (*sub)["description"].get<std::string>() + ")";
  return out;
}

const char* JsonTypeName(const nlohmann::json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "boolean";
  if (v.is_number_integer()) return "integer";
  if (v.is_number()) return "number";
  if (v.is_string()) return "string";
  if (v.is_array()) return "array";
  return "object";
}

}  // namespace

std::vector<std::string> JsonViolations(const nlohmann::json& doc, const std::string& name) {
  const CompiledSchema& compiled = Compiled(name);
  valijson::Validator validator(valijson::Validator::kStrongTypes);
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter target(doc);
  std::vector<std::string> out;
  if (validator.validate(compiled.schema, target, &results)) return out;
  valijson::ValidationResults::Error error;
  static const std::regex unknown("could not be validated using 'properties' or 'additionalProperties' constraints: '(.*)'\\.");
  static const std::regex missing("Missing required property '(.*)'\\.");
  while (results.popError(error)) {
    const std::string& d = error.description;
    // Parent-level echoes of a nested failure add nothing for the user.
    if (d.rfind("Failed to validate against schema associated with property name", 0) == 0) continue;
    if (d.rfind("Failed to validate item #", 0) == 0) continue;
    if (d.rfind("Failed to validate against child schema", 0) == 0) continue;
    const std::string where = ToJsonPointer(error.context);
    std::smatch m;
    if (std::regex_search(d, m, unknown)) {
      out.push_back((where == "/" ? "" : where) + "/" + m[1].str() + ": unknown key (not in schema " + name + ")");
    } else if (std::regex_search(d, m, missing)) {
      const std::string key = (where == "/" ? "" : where) + "/" + m[1].str();
      const std::string exp = Expected(compiled.document, key);
      out.push_back(key + ": missing required key" + (exp.empty() ? "" : "; " + exp));
    } else if (d.rfind("Value type not permitted", 0) == 0) {
      const nlohmann::json::json_pointer ptr(where == "/" ? "" : where);
      const std::string got = doc.contains(ptr) ? JsonTypeName(doc.at(ptr)) : "?";
      out.push_back(where + ": wrong type " + got + "; " + Expected(compiled.document, where));
    } else {
      const std::string exp = Expected(compiled.document, where);
      const nlohmann::json::json_pointer ptr(where == "/" ? "" : where);
      const std::string got = doc.contains(ptr) ? doc.at(ptr).dump() : "";
      out.push_back(where + ": " + d + (got.empty() || got.size() > 60 ? "" : " (got " + got + ")") +
                    (exp.empty() ? "" : "; " + exp));
    }
  }
  return out;
}

void ValidateJson(const nlohmann::json& doc, const std::string& name, const std::string& file_label) {
  const auto violations = JsonViolations(doc, name);
  if (violations.empty()) return;
  // valijson reports the outermost failing context first ("/" for "an object
  // property failed"); the deepest pointer is the field the user must fix.
  size_t best = 0;
  for (size_t i = 0; i < violations.size(); ++i) {
    const auto depth = [](const std::string& v) {
      return std::count(v.begin(), v.begin() + v.find(": "), '/');
    };
    if (depth(violations[i]) > depth(violations[best])) best = i;
  }
  const std::string& v = violations[best];
  const auto sep = v.find(": ");
  std::string what = v.substr(sep + 2);
  if (violations.size() > 1) {
    what += "; all violations:";
    for (const auto& each : violations) what += "\n  " + each;
  }
  throw InputError(file_label, v.substr(0, sep), what);
}

nlohmann::json LoadValidatedJson(const std::string& path, const std::string& name) {
  nlohmann::json doc = ReadJsonFile(path);
  ValidateJson(doc, name, path);
  return doc;
}

}  // namespace msk
