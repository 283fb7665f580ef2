#include "pipeline/core/json_config.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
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
    entry->document = ReadJsonFile(path);
    valijson::SchemaParser parser;
    valijson::adapters::NlohmannJsonAdapter adapter(entry->document);
    parser.populateSchema(adapter, entry->schema);
  } catch (const InputError& e) {
    throw InternalError(std::string("schema ") + name + " unusable: " + e.what());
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

const nlohmann::json& LoadSchema(const std::string& name) { return Compiled(name).document; }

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

std::vector<std::string> JsonViolations(const nlohmann::json& doc, const std::string& name) {
  const CompiledSchema& compiled = Compiled(name);
  valijson::Validator validator(valijson::Validator::kStrongTypes);
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter target(doc);
  std::vector<std::string> out;
  if (validator.validate(compiled.schema, target, &results)) return out;
  valijson::ValidationResults::Error error;
  while (results.popError(error)) out.push_back(ToJsonPointer(error.context) + ": " + error.description);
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
  std::string what = v.substr(sep + 2) + " (schema " + name + ")";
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
