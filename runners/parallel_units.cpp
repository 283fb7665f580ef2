#include "runners/parallel_units.h"

#include "pipeline/core/error.h"

namespace msk::runners {

Shard ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    size_t used = 0;
    Shard s;
    s.index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("index");
    s.count = std::stoi(text.substr(slash + 1), &used);
    if (used != text.size() - slash - 1) throw std::invalid_argument("count");
    if (s.count < 1 || s.index < 0 || s.index >= s.count) throw std::invalid_argument("range");
    return s;
  } catch (const std::exception&) {
    throw InputError("", "--shard", "expected i/N with 0 <= i < N, got \"" + text + "\"");
  }
}

}  // namespace msk::runners
