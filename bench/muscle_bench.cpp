// Evaluations per second of the Thelen 2003 muscle functions
// (pipeline/model/thelen_muscle.h) on a 16-muscle-like parameter set.
// Run: build/bench/muscle_bench   (items_per_second = muscle evaluations/s)
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "pipeline/model/thelen_muscle.h"

namespace {

// Spread of parameters like the arm's (F0 100–1300 N, l_opt 3–13 cm,
// l_s 0.5–27 cm, α0 0–0.42 rad); values, not the reference file, so the
// benchmark needs no data.
std::vector<msk::ThelenParameters> Muscles() {
  std::vector<msk::ThelenParameters> out;
  for (int i = 0; i < 16; ++i) {
    msk::ThelenParameters p;
    p.max_isometric_force = 100.0 + 80.0 * i;
    p.optimal_fiber_length = 0.03 + 0.006 * i;
    p.tendon_slack_length = 0.005 + 0.017 * ((i * 7) % 16);
    p.pennation_angle_at_optimal = 0.028 * ((i * 5) % 16);
    out.push_back(p);
  }
  return out;
}

struct State {
  double a, l, lmt;
};

std::vector<State> States(const std::vector<msk::ThelenParameters>& muscles) {
  std::vector<State> out;
  for (const auto& p : muscles) {
    for (int k = 0; k < 64; ++k) {
      const double a = 0.01 + 0.99 * ((k * 37) % 64) / 63.0;
      const double l = p.optimal_fiber_length * (0.6 + 0.9 * k / 63.0);
      const double lmt = p.tendon_slack_length * (1.0 + 0.03 * ((k * 11) % 64) / 63.0) +
                         l * std::cos(msk::PennationAngle(l, p));
      out.push_back({a, l, lmt});
    }
  }
  return out;
}

void BM_EvaluateMuscle(benchmark::State& state) {
  const auto muscles = Muscles();
  const auto states = States(muscles);
  size_t i = 0;
  for (auto _ : state) {
    const State& s = states[i];
    benchmark::DoNotOptimize(msk::EvaluateMuscle(s.a, s.l, s.lmt, muscles[i / 64]));
    i = (i + 1) % states.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EvaluateMuscle);

void BM_ActivationDerivative(benchmark::State& state) {
  const auto muscles = Muscles();
  double u = 0.3, a = 0.01;
  for (auto _ : state) {
    benchmark::DoNotOptimize(msk::ActivationDerivative(u, a, muscles[3]));
    a = a > 0.99 ? 0.01 : a + 0.013;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ActivationDerivative);

void BM_SolveEquilibrium(benchmark::State& state) {
  const auto muscles = Muscles();
  const auto states = States(muscles);
  const double speed = state.range(0) * 1e-3;  // m/s
  size_t i = 0;
  long iterations = 0;
  for (auto _ : state) {
    const State& s = states[i];
    const auto sol = msk::SolveEquilibriumFiberLength(s.a, s.lmt, speed, muscles[i / 64]);
    iterations += sol.iterations;
    benchmark::DoNotOptimize(sol.fiber_length);
    i = (i + 1) % states.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["newton_iters"] =
      benchmark::Counter(static_cast<double>(iterations) / state.iterations());
}
BENCHMARK(BM_SolveEquilibrium)->Arg(0)->Arg(50);

void BM_ActuationAtState(benchmark::State& state) {
  const auto muscles = Muscles();
  const auto states = States(muscles);
  size_t i = 0;
  for (auto _ : state) {
    const State& s = states[i];
    benchmark::DoNotOptimize(msk::ActuationAtState(s.a, s.l, 0.01, s.lmt, muscles[i / 64]));
    i = (i + 1) % states.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ActuationAtState);

}  // namespace

BENCHMARK_MAIN();
