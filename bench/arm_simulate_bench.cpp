// Speed of the whole arm (make bench; not a test), docs/model.md §6. Counters:
//   rtf_cpu  simulated seconds per CPU second of this single-threaded process
//            (the fair figure on a machine shared with other jobs),
//   rtf      simulated seconds per wall second,
//   steps_per_sim_s, realizations_per_sim_s (derivative evaluations, the cost
//            that does not depend on the machine's load).
// Cases:
//   BM_RunTrial      RunTrial (what `msk-model simulate` runs) with its default
//                    TrialOptions, peg in contact: THE issue-3 figure;
//   BM_Simulate      ArmIntegrator per method/accuracy, 100 Hz ticks with an
//                    excitation edit at each tick (as RunTrial does), "in
//                    contact" (after a 0.2 s pre-settle) or "with impact";
//   BM_DerivativeEvaluation, BM_Jacobian (structured vs finite differences),
//   BM_BuildArm.
//   build/bench/arm_simulate_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <map>

#include "pipeline/model/arm_integrator.h"
#include "pipeline/model/arm_ode.h"
#include "pipeline/sim/trial_simulator.h"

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

// The insertion posture (peg upright, 30 mm deep in the bore), u = a = 0.05:
// the arm sags, the peg hits the bore wall within ~15 ms (a few bounces in
// the 0.15 mm clearance) and then slides down it with friction.
SimTK::State Start(const Arm& arm, double u) {
  SimTK::State s = arm.DefaultState();
  arm.SetExcitations(s, Eigen::VectorXd::Constant(arm.num_muscles(), u));
  arm.SetActivations(s, Eigen::VectorXd::Constant(arm.num_muscles(), u));
  arm.EquilibrateMuscles(s);
  return s;
}

// The same start after `pre` seconds with the default integrator, so every
// case of the "in contact" rows starts from the same state.
const SimTK::State& StartAfter(bool contact, int pre_ms) {
  static std::map<std::pair<bool, int>, SimTK::State> cache;
  auto it = cache.find({contact, pre_ms});
  if (it != cache.end()) return it->second;
  const Arm& arm = TheArm(contact);
  SimTK::State s = Start(arm, 0.05);
  if (pre_ms > 0) {
    ArmIntegrator pre(arm, s);
    for (int k = 1; k <= pre_ms / 10; ++k) pre.StepTo(0.01 * k);
    s = pre.state();
  }
  return cache.emplace(std::make_pair(contact, pre_ms), s).first->second;
}

struct Clock {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  std::clock_t cpu = std::clock();
  double CpuSeconds() const { return double(std::clock() - cpu) / CLOCKS_PER_SEC; }
  double WallSeconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
  }
};

// args: contact (0/1), method (0 esdirk, 1 cpodes, 2 rk-merson), accuracy
// exponent (-k), duration [ms], pre-settle [ms], ESDIRK order (3/4) or CPodes
// BDF order limit.
void BM_Simulate(benchmark::State& bs) {
  const bool contact = bs.range(0) != 0;
  IntegratorOptions opt;
  opt.method = bs.range(1) == 0   ? IntegratorOptions::Method::kEsdirk
               : bs.range(1) == 1 ? IntegratorOptions::Method::kCPodes
                                  : IntegratorOptions::Method::kRungeKuttaMerson;
  opt.accuracy = std::pow(10.0, -static_cast<double>(bs.range(2)));
  const double duration = bs.range(3) / 1000.0;
  if (opt.method == IntegratorOptions::Method::kEsdirk)
    opt.esdirk_order = static_cast<int>(bs.range(5));
  else
    opt.bdf_order_limit = static_cast<int>(bs.range(5));
  const Arm& arm = TheArm(contact);
  const SimTK::State& s0 = StartAfter(contact, static_cast<int>(bs.range(4)));
  const double t_start = s0.getTime();
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(arm.num_muscles(), 0.05);
  double sim = 0, wall = 0, cpu = 0;
  long steps = 0, realizations = 0, jacobians = 0, newton = 0, failures = 0;
  for (auto _ : bs) {
    const Clock clock;
    ArmIntegrator integ(arm, s0, opt);
    for (int k = 1; k <= static_cast<int>(bs.range(3) / 10); ++k) {
      arm.SetExcitations(integ.UpdState(), u);  // the controller's edit (zero-order hold)
      integ.StepTo(t_start + 0.01 * k);
    }
    cpu += clock.CpuSeconds();
    wall += clock.WallSeconds();
    sim += duration;
    steps += integ.num_steps();
    realizations += integ.num_realizations();
    if (const EsdirkStats* st = integ.esdirk_stats()) {
      jacobians += st->jacobian_evaluations;
      newton += st->newton_iterations;
      failures += st->newton_failures + st->error_test_failures;
    }
  }
  bs.counters["rtf"] = sim / wall;
  bs.counters["rtf_cpu"] = sim / cpu;
  bs.counters["steps_per_sim_s"] = steps / sim;
  bs.counters["realizations_per_sim_s"] = realizations / sim;
  if (opt.method == IntegratorOptions::Method::kEsdirk) {
    // Where the evaluations go: Newton iterations, Jacobians (10 FD columns
    // each), rejected attempts.
    bs.counters["newton_per_sim_s"] = newton / sim;
    bs.counters["jacobians_per_sim_s"] = jacobians / sim;
    bs.counters["rejections_per_sim_s"] = failures / sim;
  }
  std::string order = opt.method == IntegratorOptions::Method::kEsdirk
                          ? " order " + std::to_string(opt.esdirk_order)
                          : (opt.method == IntegratorOptions::Method::kCPodes
                                 ? " order<=" + std::to_string(opt.bdf_order_limit)
                                 : "");
  bs.SetLabel(std::string(contact ? "contact " : "no-contact ") + ToString(opt.method) + " acc 1e-" +
              std::to_string(bs.range(2)) + order + (bs.range(4) > 0 ? " in contact" : " with impact"));
}
BENCHMARK(BM_Simulate)
    // in contact (after the 0.2 s pre-settle)
    ->Args({1, 0, 4, 1000, 200, 3})  // the default
    ->Args({1, 0, 3, 1000, 200, 3})
    ->Args({1, 0, 4, 1000, 200, 4})
    ->Args({1, 0, 3, 1000, 200, 4})
    ->Args({1, 0, 4, 1000, 200, 2})  // TR-BDF2
    ->Args({1, 0, 5, 1000, 200, 2})
    ->Args({1, 1, 4, 1000, 200, 2})  // the earlier default
    ->Args({1, 1, 3, 1000, 200, 2})
    // with the first impact
    ->Args({1, 0, 4, 1000, 0, 3})
    ->Args({1, 0, 3, 1000, 0, 3})
    ->Args({1, 0, 4, 1000, 0, 4})
    ->Args({1, 0, 4, 1000, 0, 2})  // TR-BDF2
    ->Args({1, 0, 5, 1000, 0, 2})
    ->Args({1, 1, 4, 1000, 0, 2})
    // no contact
    ->Args({0, 0, 4, 1000, 0, 3})
    ->Args({0, 1, 3, 1000, 0, 5})
    ->Args({0, 2, 3, 1000, 0, 5})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);  // the counters average over the three runs (the machine is shared)

// RunTrial with default TrialOptions (ESDIRK order 3, 1e-4, 100 Hz controller holding
// u = 0.05, full record), 1 s: in contact (arg 1: after the 0.2 s pre-settle)
// or including the first impact (arg 0).
void BM_RunTrial(benchmark::State& bs) {
  const Arm& arm = TheArm(true);
  const SimTK::State& s0 = StartAfter(true, bs.range(0) ? 200 : 0);
  const Controller c = ConstantExcitation(Eigen::VectorXd::Constant(arm.num_muscles(), 0.05));
  double sim = 0, wall = 0, cpu = 0;
  long steps = 0;
  for (auto _ : bs) {
    const Clock clock;
    TrialRecord rec;
    const TrialSummary sum = RunTrial(arm, s0, TrialOptions{}, c, &rec);
    cpu += clock.CpuSeconds();
    wall += clock.WallSeconds();
    sim += sum.sim_time;
    steps += sum.steps;
    if (sum.status != TrialSummary::Status::kCompleted) bs.SkipWithError(sum.message.c_str());
  }
  bs.counters["rtf"] = sim / wall;
  bs.counters["rtf_cpu"] = sim / cpu;
  bs.counters["steps_per_sim_s"] = steps / sim;
  bs.SetLabel(std::string("RunTrial defaults (") + ToString(TrialOptions{}.integrator.method) + ") " +
              (bs.range(0) ? "in contact" : "with impact"));
}
BENCHMARK(BM_RunTrial)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_DerivativeEvaluation(benchmark::State& bs) {
  const Arm& arm = TheArm(bs.range(0) != 0);
  SimTK::State s = StartAfter(bs.range(0) != 0, bs.range(0) ? 200 : 0);
  const double q1 = s.getQ()[1];
  double bump = 0;
  for (auto _ : bs) {
    bump += 1e-12;
    s.updQ()[1] = q1 + bump;  // invalidate
    arm.system().realize(s, SimTK::Stage::Acceleration);
    benchmark::DoNotOptimize(s.getUDot()[0]);
  }
}
BENCHMARK(BM_DerivativeEvaluation)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// ∂f/∂y of the 42-state arm in contact: structured (arg 0) or all columns by
// finite differences (arg 1).
void BM_Jacobian(benchmark::State& bs) {
  const Arm& arm = TheArm(true);
  const SimTK::State& s = StartAfter(true, 200);
  ArmOde ode(arm, s, bs.range(0) ? ArmOde::JacobianMode::kFiniteDifference : ArmOde::JacobianMode::kStructured);
  const Eigen::VectorXd y = ode.Pack(s);
  Eigen::VectorXd f;
  Eigen::MatrixXd J;
  for (auto _ : bs) {
    ode.Invalidate();
    ode.Derivative(s.getTime(), y, &f);
    ode.Jacobian(s.getTime(), y, f, &J);
    benchmark::DoNotOptimize(J(0, 0));
  }
  bs.SetLabel(bs.range(0) ? "finite differences (42 columns)" : "structured");
}
BENCHMARK(BM_Jacobian)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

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
