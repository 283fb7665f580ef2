// Accuracy and cost of the arm's integrators (make bench; not a test; ~1 min),
// the tables of docs/model.md §6. For each case the peg pose at the end is
// compared with a reference run (ESDIRK order 4 at accuracy 1e-9; CPodes at
// 1e-7 reproduces it to < 0.01 µm, row "cpodes 1e-7"). Counters:
//   dpos_um     max |Δx|, |Δy|, |Δz| of the bottom-face centre [µm],
//   dangle_deg  max |Δθx|, |Δθy|, |Δθz| [deg],
//   realizations_per_sim_s, rtf_cpu (simulated s per CPU s).
// Every case runs 100 Hz ticks with an excitation edit at each (as RunTrial):
//   0 in contact   1 s after a 0.2 s pre-settle from the insertion posture, u = 0.05
//   1 with impact  1 s from the insertion posture (bounces in the bore), u = 0.05
//   2 u = 0.3      0.5 s from the insertion posture, co-contraction
//   3 random u     0.5 s, every excitation uniform in [0, 0.4] at every tick (seeded)
//   4 paper start  0.5 s from the paper's initial pose (docs/model.md §5), u = 0.05:
//                  the rim lands on the top face and the peg slides over it
//   build/bench/arm_accuracy_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <ctime>
#include <map>
#include <random>

#include "pipeline/core/units.h"
#include "pipeline/model/arm_integrator.h"

namespace msk {
namespace {

const Arm& TheArm() {
  static const Arm arm(LoadModelSpec(DefaultModelPath()));
  return arm;
}

double Duration(int c) { return c <= 1 ? 1.0 : 0.5; }

SimTK::State Initial(int c) {
  const Arm& arm = TheArm();
  SimTK::State s = arm.DefaultState();
  if (c == 4) {
    Vector5d q;
    q << -42.3 * kRadPerDeg, 34.9 * kRadPerDeg, 26.2 * kRadPerDeg, -3.5 * kRadPerDeg, 45.6 * kRadPerDeg;
    arm.SetQ(s, q);
  }
  const double u = c == 2 ? 0.3 : 0.05;
  arm.SetExcitations(s, Eigen::VectorXd::Constant(arm.num_muscles(), u));
  arm.SetActivations(s, Eigen::VectorXd::Constant(arm.num_muscles(), u));
  arm.EquilibrateMuscles(s);
  if (c == 0) {
    ArmIntegrator pre(arm, s);
    for (int k = 1; k <= 20; ++k) pre.StepTo(0.01 * k);
    s = pre.state();
  }
  return s;
}

struct Outcome {
  PegPose pose;
  double cpu = 0;
  long realizations = 0;
};

Outcome Simulate(int c, const IntegratorOptions& opt) {
  const Arm& arm = TheArm();
  const SimTK::State s0 = Initial(c);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(0.0, 0.4);
  const std::clock_t c0 = std::clock();
  ArmIntegrator integ(arm, s0, opt);
  const double u = c == 2 ? 0.3 : 0.05;
  for (int k = 1; k <= static_cast<int>(std::lround(Duration(c) / 0.01)); ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Constant(arm.num_muscles(), u);
    if (c == 3)
      for (int i = 0; i < e.size(); ++i) e[i] = uniform(rng);
    arm.SetExcitations(integ.UpdState(), e);
    integ.StepTo(s0.getTime() + 0.01 * k);
  }
  Outcome o;
  o.cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  o.realizations = integ.num_realizations();
  o.pose = arm.PegPoseInHole(integ.state());
  return o;
}

const PegPose& Reference(int c) {
  static std::map<int, PegPose> cache;
  auto it = cache.find(c);
  if (it != cache.end()) return it->second;
  IntegratorOptions ref;
  ref.accuracy = 1e-9;
  ref.esdirk_order = 4;
  return cache.emplace(c, Simulate(c, ref).pose).first->second;
}

// args: case, method (0 esdirk, 1 cpodes), accuracy exponent (-k), order.
void BM_Accuracy(benchmark::State& bs) {
  const int c = static_cast<int>(bs.range(0));
  IntegratorOptions opt;
  opt.method = bs.range(1) == 0 ? IntegratorOptions::Method::kEsdirk : IntegratorOptions::Method::kCPodes;
  opt.accuracy = std::pow(10.0, -static_cast<double>(bs.range(2)));
  if (bs.range(1) == 0)
    opt.esdirk_order = static_cast<int>(bs.range(3));
  else
    opt.bdf_order_limit = static_cast<int>(bs.range(3));
  const PegPose& ref = Reference(c);
  Outcome o;
  for (auto _ : bs) o = Simulate(c, opt);
  const PegPose& p = o.pose;
  bs.counters["dpos_um"] = 1e6 * std::max({std::abs(p.x - ref.x), std::abs(p.y - ref.y), std::abs(p.z - ref.z)});
  bs.counters["dangle_deg"] =
      std::max({std::abs(p.theta_x - ref.theta_x), std::abs(p.theta_y - ref.theta_y),
                std::abs(p.theta_z - ref.theta_z)}) / kRadPerDeg;
  bs.counters["realizations_per_sim_s"] = o.realizations / Duration(c);
  bs.counters["rtf_cpu"] = Duration(c) / o.cpu;
  static const char* names[] = {"in contact", "with impact", "u = 0.3", "random u", "paper start"};
  bs.SetLabel(std::string(names[c]) + ": " + ToString(opt.method) + " acc 1e-" + std::to_string(bs.range(2)) +
              " order " + std::to_string(bs.range(3)));
}

void Cases(benchmark::internal::Benchmark* b) {
  for (int c = 0; c < 5; ++c) {
    b->Args({c, 0, 4, 3});  // the default
    b->Args({c, 0, 3, 3});
    b->Args({c, 0, 4, 4});
    b->Args({c, 0, 4, 2});  // TR-BDF2
    b->Args({c, 0, 5, 2});
    b->Args({c, 1, 4, 2});  // the earlier default
    if (c <= 1) {
      b->Args({c, 1, 3, 2});
      b->Args({c, 1, 7, 2});  // cross-check of the reference
    }
  }
}
BENCHMARK(BM_Accuracy)->Apply(Cases)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace msk

BENCHMARK_MAIN();
