// A TBB arena of exactly the requested number of threads. TBB caps its workers at the
// machine's concurrency − 1 and prints "TBB Warning: The number of workers is currently
// limited to ..." when an arena asks for more (e.g. --threads 4 on two cores). An explicit
// thread count is the user's choice (results do not depend on it, docs/design.md §1), so the
// cap is raised for the arena's lifetime instead of warning.
#pragma once

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstddef>

namespace msk {

class ThreadArena {
 public:
  // threads ≤ 0: TBB's automatic choice (the machine's concurrency).
  explicit ThreadArena(int threads)
      : allow_(tbb::global_control::max_allowed_parallelism,
               std::max(static_cast<std::size_t>(threads > 0 ? threads : 1),
                        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism))),
        arena_(threads > 0 ? threads : tbb::task_arena::automatic) {}

  template <typename F>
  void execute(F&& f) {
    arena_.execute(std::forward<F>(f));
  }

 private:
  tbb::global_control allow_;
  tbb::task_arena arena_;
};

}  // namespace msk
