// Speed of the whole arm (make bench; not a test). Reports simulated seconds
// per wall second ("real-time factor", counter rtf) for the peg resting in the
// hole with contact, constant excitations, per integrator and accuracy, plus
// the cost of one derivative evaluation (realize to Acceleration).
//   build/bench/arm_simulate_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>

#include "pipeline/model/arm_integrator.h"

namespace msk {
namespace {

const Arm& TheArm(bool contact) {
  static const Arm with(LoadModelSpec(DefaultModelPath()));
  static const Arm without(LoadModelSpec(DefaultModelPath()), [] {
    ArmOptions o;
    o.contact = false;
    return o;
  }());
  return contact ? with : without;
}

SimTK::State Start(const Arm& arm, double u) {
  SimTK::State s = arm.DefaultState();
  arm.SetExcitations(s, Eigen::VectorXd::Constant(arm.num_muscles(), u));
  arm.SetActivations(s, Eigen::VectorXd::Constant(arm.num_muscles(), u));
  arm.EquilibrateMuscles(s);
  return s;
}

// args: contact (0/1), method (0 cpodes, 1 rk-merson), accuracy exponent (-k), duration [ms],
// CPodes BDF order limit, pre-settle time [ms]. The start is the insertion posture (peg
// upright 30 mm deep in the bore), u = a = 0.05: the arm sags, the peg hits the bore wall
// within ~20 ms and then slides down it with friction. With pre-settle > 0 that first
// contact transient is simulated before the clock starts ("in contact"); with 0 it is
// included ("with impact").
void BM_Simulate(benchmark::State& bs) {
  const bool contact = bs.range(0) != 0;
  IntegratorOptions opt;
  opt.method = bs.range(1) == 0 ? IntegratorOptions::Method::kCPodes : IntegratorOptions::Method::kRungeKuttaMerson;
  opt.accuracy = std::pow(10.0, -static_cast<double>(bs.range(2)));
  const double duration = bs.range(3) / 1000.0;
  opt.bdf_order_limit = static_cast<int>(bs.range(4));
  const Arm& arm = TheArm(contact);
  SimTK::State s0 = Start(arm, 0.05);
  if (bs.range(5) > 0) {
    ArmIntegrator pre(arm, s0, opt);
    pre.StepTo(bs.range(5) / 1000.0);
    s0 = pre.state();
  }
  const double t_start = s0.getTime();
  double sim = 0, wall = 0, cpu = 0;
  long steps = 0;
  for (auto _ : bs) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    ArmIntegrator integ(arm, s0, opt);
    for (int k = 1; k <= static_cast<int>(bs.range(3) / 10); ++k) integ.StepTo(t_start + 0.01 * k);  // 100 Hz ticks
    cpu += double(std::clock() - c0) / CLOCKS_PER_SEC;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sim += duration;
    steps += integ.num_steps();
  }
  // rtf: simulated s per wall s; rtf_cpu: per CPU s of this (single-threaded) process,
  // the fair figure on a machine shared with other jobs.
  bs.counters["rtf"] = sim / wall;
  bs.counters["rtf_cpu"] = sim / cpu;
  bs.counters["steps_per_sim_s"] = steps / sim;
  bs.SetLabel(std::string(contact ? "contact " : "no-contact ") + ToString(opt.method) + " acc 1e-" +
              std::to_string(bs.range(2)) + " order " + std::to_string(bs.range(4)) +
              (bs.range(5) > 0 ? " in contact" : " with impact"));
}
BENCHMARK(BM_Simulate)
    ->Args({1, 0, 3, 1000, 2, 200})
    ->Args({1, 0, 3, 1000, 5, 200})
    ->Args({1, 0, 4, 1000, 2, 200})
    ->Args({1, 0, 4, 1000, 2, 0})
    ->Args({1, 0, 3, 1000, 2, 0})
    ->Args({1, 0, 3, 1000, 5, 0})
    ->Args({0, 0, 3, 1000, 5, 0})
    ->Args({0, 1, 3, 1000, 5, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

void BM_DerivativeEvaluation(benchmark::State& bs) {
  const Arm& arm = TheArm(bs.range(0) != 0);
  SimTK::State s = Start(arm, 0.05);
  double bump = 0;
  for (auto _ : bs) {
    bump += 1e-9;
    s.updQ()[1] = arm.spec().insertion_posture[1] + bump;  // invalidate
    arm.system().realize(s, SimTK::Stage::Acceleration);
    benchmark::DoNotOptimize(s.getUDot()[0]);
  }
}
BENCHMARK(BM_DerivativeEvaluation)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Building an Arm from a loaded spec (one per worker thread, arm.h).
void BM_BuildArm(benchmark::State& bs) {
  const ModelSpec spec = LoadModelSpec(DefaultModelPath());
  for (auto _ : bs) {
    Arm arm(spec);
    benchmark::DoNotOptimize(arm.DefaultState().getTime());
  }
}
BENCHMARK(BM_BuildArm)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace msk

BENCHMARK_MAIN();
