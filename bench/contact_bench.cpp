// Peg-hole contact timings (docs/contact.md §6): the cost of one contact
// detection, and the free-peg settle of RunContactCheck (CPodes) with its
// real-time factor (simulated time / wall time).
//   build-X/bench/contact_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cmath>

#include "pipeline/core/units.h"
#include "pipeline/model/contact_check.h"
#include "pipeline/model/peg_hole_contact_points.h"

namespace {

// One contact detection at the analytic three-point pose of a 17.3 deg tilt,
// 1 um lower (three contacts, the edge-edge Newton solves included).
void BM_FindContactsThreePoint(benchmark::State& st) {
  msk::PegHoleGeometry g;
  msk::ContactParameters p;
  msk::PegPose pose;
  pose.theta_x = 17.3 * msk::kRadPerDeg;
  const Eigen::Matrix3d R = msk::RotationFromPose(pose);
  Eigen::Vector3d pos = msk::AnalyticThreePointContact(g, pose.theta_x, 0).position;
  pos.z() -= 1e-6;
  size_t n = 0;
  for (auto _ : st) {
    auto c = msk::FindPegHoleContacts(g, p, R, pos);
    n = c.size();
    benchmark::DoNotOptimize(c.data());
  }
  st.counters["contacts"] = static_cast<double>(n);
}
BENCHMARK(BM_FindContactsThreePoint);

// The settle: tilt 17.3 deg about x; start at the hole centre (the steep side
// of the bowl) or at the paper's initial offset (-22.9, 35.8) mm (the shallow
// side, sliding a long way with friction).
void Settle(benchmark::State& st, double x, double y) {
  msk::PegHoleGeometry g;
  msk::ContactParameters p;
  msk::ContactCheckOptions o;
  o.theta_x = 17.3 * msk::kRadPerDeg;
  o.x = x;
  o.y = y;
  msk::ContactCheckResult r;
  for (auto _ : st) r = msk::RunContactCheck(g, p, o);
  st.counters["sim_time_s"] = r.sim_time;
  st.counters["wall_time_s"] = r.wall_time;
  st.counters["real_time_factor"] = r.sim_time / r.wall_time;
  st.counters["steps"] = static_cast<double>(r.steps);
  st.counters["error_um"] = r.error * 1e6;
  st.counters["at_rest"] = r.at_rest ? 1 : 0;
}
void BM_SettleFromCentre(benchmark::State& st) { Settle(st, 0, 0); }
void BM_SettleFromPaperStart(benchmark::State& st) { Settle(st, -22.9e-3, 35.8e-3); }
// Real-time factor of a peg held in contact: 2 s simulated from the centre
// start (impact, settle, then resting in the three-point state), reported
// every 10 ms (the integrator steps to each report time).
void BM_HoldInContact2s(benchmark::State& st) {
  msk::PegHoleGeometry g;
  msk::ContactParameters p;
  msk::ContactCheckOptions o;
  o.theta_x = 17.3 * msk::kRadPerDeg;
  o.max_time = 2.0;
  o.check_interval = 0.01;
  o.rest_duration = 10;  // never stop early
  msk::ContactCheckResult r;
  for (auto _ : st) r = msk::RunContactCheck(g, p, o);
  st.counters["sim_time_s"] = r.sim_time;
  st.counters["wall_time_s"] = r.wall_time;
  st.counters["real_time_factor"] = r.sim_time / r.wall_time;
  st.counters["steps"] = static_cast<double>(r.steps);
  st.counters["error_um"] = r.error * 1e6;
}
BENCHMARK(BM_HoldInContact2s)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_SettleFromCentre)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_SettleFromPaperStart)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
