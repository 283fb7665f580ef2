#include "pipeline/io/artefact_tree.h"

#include "pipeline/core/error.h"

namespace msk::io {

const char* DTypeName(DType t) {
  switch (t) {
    case DType::kFloat64: return "float64";
    case DType::kInt64: return "int64";
    case DType::kString: return "string";
  }
  return "?";
}

std::uint64_t Dataset::size() const {
  std::uint64_t n = 1;
  for (auto d : dims) n *= d;
  return n;
}

std::string ParentPath(const std::string& path) {
  const auto pos = path.find_last_of('/');
  if (pos == std::string::npos || pos == 0) return "/";
  return path.substr(0, pos);
}

std::string BaseName(const std::string& path) {
  const auto pos = path.find_last_of('/');
  return pos == std::string::npos ? path : path.substr(pos + 1);
}

std::string JoinPath(const std::string& parent, const std::string& child) {
  return parent == "/" ? "/" + child : parent + "/" + child;
}

Group& ArtefactTree::group(const std::string& path) {
  MSK_DEMAND(!path.empty() && path[0] == '/', "group path must be absolute: " + path);
  if (path != "/") group(ParentPath(path));
  MSK_DEMAND(datasets_.count(path) == 0, "a dataset already exists at " + path);
  return groups_[path];
}

const Group* ArtefactTree::find_group(const std::string& path) const {
  if (path == "/" && groups_.count("/") == 0) {
    static const Group empty;
    return &empty;
  }
  auto it = groups_.find(path);
  return it == groups_.end() ? nullptr : &it->second;
}

void ArtefactTree::put(const std::string& path, Dataset d) {
  MSK_DEMAND(!path.empty() && path[0] == '/' && path != "/", "bad dataset path: " + path);
  MSK_DEMAND(groups_.count(path) == 0, "a group already exists at " + path);
  const std::uint64_t n = d.size();
  const std::uint64_t held = d.dtype == DType::kFloat64 ? d.f64.size()
                             : d.dtype == DType::kInt64 ? d.i64.size()
                                                        : d.str.size();
  MSK_DEMAND(n == held, "dataset " + path + ": dims do not match the number of values");
  group(ParentPath(path));
  datasets_[path] = std::move(d);
}

const Dataset* ArtefactTree::find(const std::string& path) const {
  auto it = datasets_.find(path);
  return it == datasets_.end() ? nullptr : &it->second;
}

std::vector<std::string> ArtefactTree::child_groups(const std::string& path) const {
  std::vector<std::string> out;
  for (const auto& [p, g] : groups_)
    if (p != "/" && ParentPath(p) == path) out.push_back(BaseName(p));
  return out;
}

std::vector<std::string> ArtefactTree::child_datasets(const std::string& path) const {
  std::vector<std::string> out;
  for (const auto& [p, d] : datasets_)
    if (ParentPath(p) == path) out.push_back(BaseName(p));
  return out;
}

namespace {
bool IsAtOrBelow(const std::string& p, const std::string& root) {
  if (root == "/") return true;
  return p == root || (p.size() > root.size() && p.compare(0, root.size(), root) == 0 && p[root.size()] == '/');
}
}  // namespace

void ArtefactTree::erase_group(const std::string& path) {
  for (auto it = datasets_.begin(); it != datasets_.end();)
    it = IsAtOrBelow(it->first, path) ? datasets_.erase(it) : std::next(it);
  for (auto it = groups_.begin(); it != groups_.end();)
    it = (IsAtOrBelow(it->first, path) && it->first != "/") ? groups_.erase(it) : std::next(it);
}

void ArtefactTree::copy_subtree(const ArtefactTree& other, const std::string& path) {
  erase_group(path);
  for (const auto& [p, g] : other.groups_)
    if (IsAtOrBelow(p, path)) group(p).attributes = g.attributes;
  for (const auto& [p, d] : other.datasets_)
    if (IsAtOrBelow(p, path)) put(p, d);
}

namespace {
const AttributeValue& Find(const ArtefactTree& t, const std::string& group, const std::string& name,
                           const std::string& file) {
  const Group* g = t.find_group(group);
  if (!g) throw InputError(file, group, "missing group");
  auto it = g->attributes.find(name);
  if (it == g->attributes.end()) throw InputError(file, JoinPath(group, "@" + name), "missing attribute");
  return it->second;
}
}  // namespace

std::string GetStringAttribute(const ArtefactTree& t, const std::string& group, const std::string& name,
                               const std::string& file) {
  const auto& v = Find(t, group, name, file);
  if (auto s = std::get_if<std::string>(&v)) return *s;
  throw InputError(file, JoinPath(group, "@" + name), "expected a string attribute");
}

std::int64_t GetIntAttribute(const ArtefactTree& t, const std::string& group, const std::string& name,
                             const std::string& file) {
  const auto& v = Find(t, group, name, file);
  if (auto i = std::get_if<std::int64_t>(&v)) return *i;
  throw InputError(file, JoinPath(group, "@" + name), "expected an int64 attribute");
}

double GetFloatAttribute(const ArtefactTree& t, const std::string& group, const std::string& name,
                         const std::string& file) {
  const auto& v = Find(t, group, name, file);
  if (auto d = std::get_if<double>(&v)) return *d;
  if (auto i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  throw InputError(file, JoinPath(group, "@" + name), "expected a float64 attribute");
}

nlohmann::json GetJsonAttribute(const ArtefactTree& t, const std::string& group, const std::string& name,
                                const std::string& file) {
  const std::string text = GetStringAttribute(t, group, name, file);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    throw InputError(file, JoinPath(group, "@" + name), "attribute is not valid JSON");
  }
}

}  // namespace msk::io
