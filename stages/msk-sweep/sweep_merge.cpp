// msk-sweep merge: the shard files of one sweep → the file an unsharded run writes. The
// shards must be complete, of one sweep (same inputs, seed and configuration but for the
// shard), each shard index 0…N−1 exactly once, and every point in the shard that owns it.
#include "stages/msk-sweep/sweep_stage.h"

#include <map>
#include <memory>

#include "pipeline/core/error.h"
#include "pipeline/io/artefact_reader.h"
#include "pipeline/io/artefact_writer.h"
#include "runners/parallel_units.h"
#include "stages/msk-sweep/sweep_records.h"

namespace msk::stage {
namespace {

nlohmann::json WithoutShard(nlohmann::json config) {
  config.erase("shard");
  return config;
}

}  // namespace

std::string RunSweepMerge(const MergeRequest& r, ProgressMode mode) {
  std::map<int, std::unique_ptr<io::ArtefactReader>> shards;  // by shard index
  int count = -1;
  const io::ArtefactReader* first = nullptr;
  for (const std::string& path : r.shards) {
    auto f = std::make_unique<io::ArtefactReader>(path, "sweep");
    const nlohmann::json shard = f->JsonAttribute("/", "shard");
    if (!shard.contains("index") || !shard.contains("count") || shard.contains("merged_from"))
      throw InputError(path, "/@shard", "is not the file of one shard (got " + shard.dump() + ")");
    const int index = shard.at("index"), n = shard.at("count");
    if (count < 0) count = n;
    if (n != count)
      throw InputError(path, "/@shard", "is shard " + std::to_string(index) + "/" + std::to_string(n) + ", the others are of " +
                                            std::to_string(count) + " shards");
    if (shards.count(index)) throw InputError(path, "/@shard", "shard " + std::to_string(index) + " is given twice");
    if (first) {
      if (WithoutShard(f->config()) != WithoutShard(first->config()) || f->seed() != first->seed())
        throw InputError(path, "/@config", "is from another sweep (configuration or seed) than " + first->path());
      if (InputsToJson(f->inputs()) != InputsToJson(first->inputs()))
        throw InputError(path, "/@inputs", "was computed from other inputs than " + first->path());
    }
    shards[index] = std::move(f);
    if (!first) first = shards[index].get();
  }
  if (!first) throw InputError("", "--in", "expected the shard files of one sweep");
  for (int i = 0; i < count; ++i)
    if (!shards.count(i))
      throw InputError("", "--in", "shard " + std::to_string(i) + "/" + std::to_string(count) + " is missing");

  Provenance prov;
  prov.tool = "msk-sweep";
  prov.inputs = first->inputs();
  prov.config = first->config();
  prov.config["shard"] = {{"index", 0}, {"count", 1}};  // what an unsharded run records
  prov.seed = first->seed();
  const GridRecord grid = GridRecord::Read(*first);
  Progress progress("sweep points", grid.size(), mode);
  io::ArtefactWriter w("sweep", r.out, prov);
  w.PutAttribute("/", "experiment", first->StringAttribute("/", "experiment"));
  nlohmann::json merged_from = nlohmann::json::array();
  for (const auto& [index, f] : shards) merged_from.push_back({{"path", f->path()}, {"sha256", DescribeInput("shard", f->path()).sha256}});
  w.PutJsonAttribute("/", "shard", {{"index", 0}, {"count", 1}, {"merged_from", merged_from}});
  w.PutStrings("/muscle_names", first->Strings("/muscle_names"));
  grid.Put(w);
  const runners::Shard all{0, count};
  int points = 0;
  for (const auto& [index, f] : shards) {
    runners::Shard mine = all;
    mine.index = index;
    for (const std::string& name : f->Instances("/points")) {
      const int p = std::stoi(name);
      if (p >= grid.size() || !mine.owns(static_cast<size_t>(p)))
        throw InputError(f->path(), "/points/" + name, "is not a point of shard " + std::to_string(index));
      PointRecord::Read(*f, "/points/" + name).Put(w, "/points/" + name);
      progress.Advance(1);
      ++points;
    }
  }
  // Every shard owns its points exactly once, so a full count means every point is there.
  if (points != grid.size())
    throw InputError("", "--in", "the shards hold " + std::to_string(points) + " of the sweep's " + std::to_string(grid.size()) +
                                     " points");
  w.Commit();
  progress.Finish();
  return "wrote " + r.out + ": " + std::to_string(points) + " points from " + std::to_string(count) + " shards";
}

}  // namespace msk::stage
