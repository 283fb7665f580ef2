// Fan-out of independent units of work (movements, trials of different
// conditions, restarts...) over TBB with a fixed thread count, with results
// handed to a serial `store` callback — the place where a stage writes the
// unit into its artefact and checkpoints it.
//
// Determinism: each unit's result depends only on its own inputs (derive its
// seed from the unit, never from a shared generator), and `store` runs under
// a lock, so the artefact is the same whatever the thread count or the order
// in which units finish (the artefact tree is keyed by path).
// Resume: units listed in `done` (from ArtefactWriter::Resume) are skipped.
// Failure: the first exception thrown by `compute` or `store` is rethrown
// after running units have finished; units stored before it stay in the
// checkpoint, so nothing already computed is lost.
#pragma once

#include <tbb/parallel_for.h>

#include <exception>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "pipeline/core/progress.h"
#include "pipeline/core/thread_arena.h"

namespace msk::runners {

template <typename Result>
void RunUnits(const std::vector<std::string>& units, const std::set<std::string>& done, int threads,
              const std::function<Result(const std::string&)>& compute,
              const std::function<void(const std::string&, Result&&)>& store, Progress& progress) {
  std::vector<std::string> todo;
  for (const auto& u : units)
    if (!done.count(u)) todo.push_back(u);
  if (todo.size() < units.size()) progress.Advance(static_cast<long>(units.size() - todo.size()), "(from checkpoint)");
  std::mutex store_mutex;
  std::exception_ptr failure;
  ThreadArena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(size_t{0}, todo.size(), size_t{1}, [&](size_t i) {
      {
        std::lock_guard<std::mutex> lock(store_mutex);
        if (failure) return;
      }
      try {
        Result r = compute(todo[i]);
        std::lock_guard<std::mutex> lock(store_mutex);
        if (failure) return;
        store(todo[i], std::move(r));
        progress.Advance(1, todo[i]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(store_mutex);
        if (!failure) failure = std::current_exception();
      }
    });
  });
  if (failure) std::rethrow_exception(failure);
}

// Splits "i/N" (0 <= i < N) for --shard; InputError on a malformed value.
struct Shard {
  int index = 0;
  int count = 1;
  bool owns(size_t unit_index) const { return static_cast<int>(unit_index % static_cast<size_t>(count)) == index; }
};
Shard ParseShard(const std::string& text);

}  // namespace msk::runners
