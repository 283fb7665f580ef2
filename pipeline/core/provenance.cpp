#include "pipeline/core/provenance.h"

#include <filesystem>

#include "pipeline/core/error.h"
#include "pipeline/core/json_config.h"
#include "pipeline/core/sha256.h"
#include "pipeline/core/version.h"

namespace msk {

std::string CurrentSha256(const InputFile& input) {
  if (input.section.empty()) return Sha256OfFile(input.path);
  const nlohmann::json doc = ReadJsonFile(input.path);
  const nlohmann::json::json_pointer ptr(input.section);
  if (!doc.contains(ptr)) throw InputError(input.path, input.section, "section is missing");
  return Sha256OfString(doc.at(ptr).dump());
}

InputFile DescribeInput(const std::string& role, const std::string& path, const std::string& section) {
  // Absolute, so the artefact can be checked from any working directory.
  InputFile f{role, std::filesystem::absolute(path).lexically_normal().string(), section, ""};
  f.sha256 = CurrentSha256(f);
  return f;
}

std::string Provenance::CreatedBy() const { return tool + " " + Version() + " (" + GitDescribe() + ")"; }

nlohmann::json InputsToJson(const std::vector<InputFile>& inputs) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& f : inputs) {
    nlohmann::json e = {{"role", f.role}, {"path", f.path}, {"sha256", f.sha256}};
    if (!f.section.empty()) e["section"] = f.section;
    out.push_back(e);
  }
  return out;
}

std::vector<InputFile> InputsFromJson(const nlohmann::json& j, const std::string& file) {
  if (!j.is_array()) throw InputError(file, "/@inputs", "expected a JSON list of {role, path, sha256}");
  std::vector<InputFile> out;
  for (size_t i = 0; i < j.size(); ++i) {
    const auto& e = j[i];
    if (!e.is_object() || !e.contains("path") || !e.contains("sha256") || !e.contains("role"))
      throw InputError(file, "/@inputs/" + std::to_string(i), "expected {role, path, sha256}");
    out.push_back({e.at("role").get<std::string>(), e.at("path").get<std::string>(),
                   e.value("section", std::string()), e.at("sha256").get<std::string>()});
  }
  return out;
}

}  // namespace msk
