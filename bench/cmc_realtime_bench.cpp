// Speed of msk-cmc's work on one core: CMC of each movement of paper.json on the real arm
// (ArmPlant, contact enabled as in the stage), and the whole-trajectory IK of msk-movements.
// Run: build/bench/cmc_realtime_bench
//   real_time_factor = simulated movement time / wall time (goal: >= 1, GitHub issue 4);
//   cpu_real_time_factor = the same with the process's CPU time (what a free core would give).
#include "pipeline/model/simbody_guard.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <memory>

#include "pipeline/control/arm_plant.h"
#include "pipeline/control/cmc.h"
#include "pipeline/control/experiment_options.h"
#include "pipeline/control/movement_plan.h"
#include "pipeline/core/experiment.h"
#include "pipeline/kinematics/arm_kinematics.h"
#include "pipeline/model/arm.h"

namespace {

struct Setup {
  msk::Experiment experiment;
  std::unique_ptr<msk::Arm> arm;
  msk::MovementSet movements;
};

const Setup& Shared() {
  static const Setup s = [] {
    Setup x;
    x.experiment = msk::LoadExperiment(std::string(MSK_SOURCE_DIR) + "/datasets/experiments/paper.json");
    x.arm = msk::Arm::Load(msk::DefaultModelPath());
    msk::ArmPoseKinematics kin(*x.arm);
    x.movements = msk::PlanMovements(kin, msk::MovementPlanOptionsFrom(x.experiment, x.arm->geometry().peg_radius),
                                     msk::IkOptionsFrom(x.experiment), x.arm->q(x.arm->DefaultState()));
    return x;
  }();
  return s;
}

// arg: 0 approach, 1 theta_x, 2 theta_y.
void BM_CmcMovement(benchmark::State& state) {
  const Setup& s = Shared();
  const msk::Movement& m = s.movements.movements[static_cast<size_t>(state.range(0))];
  const msk::JointTrajectory traj{m.targets.dt, m.solution.q, m.solution.qdot, m.solution.qddot};
  const msk::CmcOptions options = msk::CmcOptionsFrom(s.experiment);
  double simulated = 0, wall = 0, cpu = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    msk::ArmPlant plant(*s.arm);
    const msk::CmcResult r = msk::RunCmc(plant, traj, options);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    cpu += static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    simulated += r.summary.duration_s;
    benchmark::DoNotOptimize(r.activation.data());
  }
  state.SetLabel(m.name);
  state.counters["simulated_s"] = simulated / static_cast<double>(state.iterations());
  state.counters["real_time_factor"] = simulated / wall;  // wall clock (shared machine: load counts)
  state.counters["cpu_real_time_factor"] = simulated / cpu;  // this process's CPU time
}
BENCHMARK(BM_CmcMovement)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_PlanMovements(benchmark::State& state) {
  const Setup& s = Shared();
  msk::ArmPoseKinematics kin(*s.arm);
  const msk::MovementPlanOptions plan = msk::MovementPlanOptionsFrom(s.experiment, s.arm->geometry().peg_radius);
  for (auto _ : state) {
    const msk::MovementSet set =
        msk::PlanMovements(kin, plan, msk::IkOptionsFrom(s.experiment), s.arm->q(s.arm->DefaultState()));
    benchmark::DoNotOptimize(set.movements.data());
  }
}
BENCHMARK(BM_PlanMovements)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
