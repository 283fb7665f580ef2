// msk-model --model F <subcommand>: checks of the arm model, JSON on stdout.
//   moment-arms [--q-deg a,b,c,d,e]   R by virtual work and as −∂l/∂q (central differences)
//   moment-arms --sweep COORD:FROM:TO:STEP [--q-deg …] [--format json|csv]
//                                     R of every muscle along one coordinate (degrees),
//                                     the others at --q-deg (MomentArmSweep)
//   contact-check --theta-x-deg A --theta-y-deg B --x-mm X --y-mm Y
//                                     free peg pushed onto the hole (RunContactCheck)
//   simulate --duration S --excitation U [--settle S0] [--integrator esdirk|cpodes|rk-merson]
//            [--esdirk-order 2|3|4] [--accuracy A] [--control-rate HZ]
//                                     whole arm, constant excitations, peg in the hole:
//                                     S0 untimed seconds (the peg drops onto the bore wall
//                                     and rattles), then S timed seconds in contact
// Coordinates in docs/model.md; all numbers SI unless the key says _mm / _deg.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "pipeline/core/error.h"
#include "pipeline/core/units.h"
#include "pipeline/model/arm.h"
#include "pipeline/model/contact_check.h"
#include "pipeline/model/moment_arm_sweep.h"
#include "pipeline/sim/trial_simulator.h"
#include "stages/common/stage_main.h"

namespace {

using msk::kRadPerDeg;

std::vector<double> ToStd(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

msk::Vector5d ParseQDeg(const std::string& text, const msk::Arm& arm) {
  msk::Vector5d q;
  for (int k = 0; k < 5; ++k) q[k] = arm.spec().insertion_posture[k];
  if (text.empty()) return q;
  std::stringstream ss(text);
  std::string item;
  int k = 0;
  while (std::getline(ss, item, ',')) {
    if (k >= 5) throw msk::InputError("", "--q-deg", "expected 5 comma-separated angles in degrees");
    try {
      size_t used = 0;
      q[k] = std::stod(item, &used) * kRadPerDeg;
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw msk::InputError("", "--q-deg", "not a number: \"" + item + "\"");
    }
    ++k;
  }
  if (k != 5) throw msk::InputError("", "--q-deg", "expected 5 comma-separated angles in degrees");
  return q;
}

nlohmann::json MomentArms(const std::string& model, const std::string& q_deg) {
  msk::ArmOptions opt;
  opt.contact = false;
  const msk::Arm arm(msk::LoadModelSpec(model), opt);
  SimTK::State s = arm.DefaultState();
  const msk::Vector5d q = ParseQDeg(q_deg, arm);
  arm.SetQ(s, q);
  const Eigen::MatrixXd R = arm.MomentArms(s), Rfd = arm.MomentArmsByFiniteDifference(s);
  nlohmann::json out = {{"model", model}, {"coordinates", arm.coordinate_names()}, {"q_rad", ToStd(q)},
                        {"q_deg", ToStd(q / kRadPerDeg)}, {"finite_difference_step_rad", 1e-6}, {"units", "m"}};
  double worst = 0;
  nlohmann::json muscles = nlohmann::json::array();
  for (int i = 0; i < arm.num_muscles(); ++i) {
    const Eigen::VectorXd vw = R.row(i).transpose(), fd = Rfd.row(i).transpose();
    worst = std::max(worst, (vw - fd).cwiseAbs().maxCoeff());
    muscles.push_back({{"name", arm.muscle_names()[i]}, {"virtual_work", ToStd(vw)}, {"finite_difference", ToStd(fd)},
                       {"difference", ToStd(vw - fd)}});
  }
  out["muscles"] = muscles;
  out["max_abs_difference"] = worst;
  return out;
}

// "COORD:FROM:TO:STEP", angles in degrees, COORD a name of kArmCoordinateNames.
msk::MomentArmSweepOptions ParseSweep(const std::string& text, const msk::Arm& arm) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ':')) parts.push_back(item);
  if (parts.size() != 4) throw msk::InputError("", "--sweep", "expected COORD:FROM:TO:STEP, got \"" + text + "\"");
  msk::MomentArmSweepOptions o;
  const auto& names = arm.coordinate_names();
  const auto it = std::find(names.begin(), names.end(), parts[0]);
  if (it == names.end()) throw msk::InputError("", "--sweep", "unknown coordinate \"" + parts[0] + "\"");
  o.coordinate = static_cast<int>(it - names.begin());
  double v[3];
  for (int k = 0; k < 3; ++k) {
    try {
      size_t used = 0;
      v[k] = std::stod(parts[k + 1], &used);
      if (used != parts[k + 1].size()) throw std::invalid_argument(parts[k + 1]);
    } catch (const std::exception&) {
      throw msk::InputError("", "--sweep", "not a number: \"" + parts[k + 1] + "\"");
    }
  }
  o.from = v[0] * kRadPerDeg;
  o.to = v[1] * kRadPerDeg;
  o.step = v[2] * kRadPerDeg;
  try {
    o.validate();
  } catch (const msk::InputError& e) {
    throw msk::InputError("", "--sweep", e.what());
  }
  return o;
}

// JSON: per muscle, per coordinate, the curve [m]; CSV: one row per sample and
// muscle (long format, for gnuplot): COORD_deg,muscle,length_m,r_<coord>_m × 5.
std::string MomentArmSweepText(const std::string& model, const std::string& q_deg, const std::string& sweep,
                               const std::string& format) {
  if (format != "json" && format != "csv") throw msk::InputError("", "--format", "expected json or csv");
  msk::ArmOptions opt;
  opt.contact = false;
  const msk::Arm arm(msk::LoadModelSpec(model), opt);
  msk::MomentArmSweepOptions o = ParseSweep(sweep, arm);
  o.base = ParseQDeg(q_deg, arm);
  const msk::MomentArmSweep sw = msk::SweepMomentArms(arm, o);
  const auto& cn = arm.coordinate_names();
  const auto& mn = arm.muscle_names();
  if (format == "csv") {
    std::ostringstream out;
    out.precision(10);
    out << cn[o.coordinate] << "_deg,muscle,length_m";
    for (const auto& c : cn) out << ",r_" << c << "_m";
    out << "\n";
    for (size_t j = 0; j < sw.q.size(); ++j)
      for (int i = 0; i < arm.num_muscles(); ++i) {
        out << sw.q[j] / kRadPerDeg << "," << mn[i] << "," << sw.length[j][i];
        for (int c = 0; c < 5; ++c) out << "," << sw.R[j](i, c);
        out << "\n";
      }
    return out.str();
  }
  std::vector<double> qdeg;
  for (double q : sw.q) qdeg.push_back(q / kRadPerDeg);
  nlohmann::json muscles = nlohmann::json::object();
  for (int i = 0; i < arm.num_muscles(); ++i) {
    nlohmann::json m = {{"length_m", nlohmann::json::array()}};
    for (size_t j = 0; j < sw.q.size(); ++j) m["length_m"].push_back(sw.length[j][i]);
    nlohmann::json r = nlohmann::json::object();
    for (int c = 0; c < 5; ++c) {
      std::vector<double> curve;
      for (size_t j = 0; j < sw.q.size(); ++j) curve.push_back(sw.R[j](i, c));
      r[cn[c]] = curve;
    }
    m["moment_arm_m"] = r;
    muscles[mn[i]] = m;
  }
  const msk::StepChange worst = msk::MaxStepChange(sw);
  nlohmann::json out = {{"model", model},
                        {"coordinates", cn},
                        {"sweep", {{"coordinate", cn[o.coordinate]}, {"from_deg", o.from / kRadPerDeg},
                                   {"to_deg", o.to / kRadPerDeg}, {"step_deg", o.step / kRadPerDeg}}},
                        {"base_q_deg", ToStd(o.base / kRadPerDeg)},
                        {"q_deg", qdeg},
                        {"units", "m"},
                        {"muscles", muscles},
                        {"max_step_change_m", worst.value}};
  if (worst.muscle >= 0)
    out["max_step_change_at"] = {{"muscle", mn[worst.muscle]}, {"coordinate", cn[worst.coordinate]},
                                 {"between_deg", {sw.q[worst.sample] / kRadPerDeg, sw.q[worst.sample + 1] / kRadPerDeg}}};
  return out.dump(2) + "\n";
}

nlohmann::json ContactCheck(const std::string& model, double tx_deg, double ty_deg, double x_mm, double y_mm) {
  msk::ArmOptions opt;
  opt.muscles = false;
  const msk::Arm arm(msk::LoadModelSpec(model), opt);  // reads and checks the peg/hole/contact sections
  msk::ContactCheckOptions o;
  o.theta_x = tx_deg * kRadPerDeg;
  o.theta_y = ty_deg * kRadPerDeg;
  o.x = x_mm / 1000;
  o.y = y_mm / 1000;
  const msk::ContactCheckResult r = msk::RunContactCheck(arm.geometry(), arm.contact_parameters(), o);
  nlohmann::json out = {{"model", model},
                        {"theta_x_deg", tx_deg},
                        {"theta_y_deg", ty_deg},
                        {"start_x_mm", x_mm},
                        {"start_y_mm", y_mm},
                        {"termination", msk::ToString(r.outcome.termination)},
                        {"end_state", msk::EndState(r)},
                        {"message", r.outcome.message},
                        {"x_mm", r.x * 1000},
                        {"y_mm", r.y * 1000},
                        {"z_mm", r.z * 1000},
                        {"max_penetration_mm", r.max_penetration * 1000},
                        {"settled_penetration_mm", r.settled_penetration * 1000},
                        {"final_speed_m_per_s", r.final_speed},
                        {"num_contacts", r.num_contacts},
                        {"sim_time_s", r.sim_time},
                        {"wall_time_s", r.wall_time},
                        {"steps", r.steps}};
  out["analytic"] = {{"exists", r.analytic.exists},
                     {"tilt_deg", r.analytic.tilt / kRadPerDeg},
                     {"critical_tilt_deg", r.analytic.critical_tilt / kRadPerDeg},
                     {"x_mm", r.analytic.position.x() * 1000},
                     {"y_mm", r.analytic.position.y() * 1000},
                     {"z_mm", r.analytic.position.z() * 1000}};
  if (r.analytic.exists) out["error_mm"] = r.error * 1000;
  return out;
}

struct SimulateArgs {
  double duration = 1.0;    // timed [s]
  double settle = 0.2;      // untimed, before [s]
  double excitation = 0.05;
  std::string method = msk::ToString(msk::IntegratorOptions{}.method);
  int esdirk_order = msk::IntegratorOptions{}.esdirk_order;
  double accuracy = msk::IntegratorOptions{}.accuracy;
  double control_rate = 100;
};

// From the insertion posture (peg 30 mm deep, u = a = excitation): `settle` seconds
// untimed, in which the arm sags and the peg hits the bore wall and rattles in the
// 0.15 mm clearance for ~30 ms, then `duration` timed seconds of sustained contact —
// the issue-3 speed figure (docs/benchmarks.md §1). settle = 0 times the impact too.
nlohmann::json Simulate(const std::string& model, const SimulateArgs& a) {
  if (!(a.excitation >= 0 && a.excitation <= 1)) throw msk::InputError("", "--excitation", "expected 0 <= U <= 1");
  if (!(a.control_rate > 0)) throw msk::InputError("", "--control-rate", "expected a rate > 0 Hz");
  if (!(a.settle >= 0 && a.settle <= 3600)) throw msk::InputError("", "--settle", "expected 0 <= S0 <= 3600 s");
  if (a.esdirk_order < 2 || a.esdirk_order > 4) throw msk::InputError("", "--esdirk-order", "expected 2, 3 or 4");
  if (!(a.accuracy > 0 && a.accuracy < 1)) throw msk::InputError("", "--accuracy", "expected 0 < A < 1");
  // RunTrial runs whole control ticks (TrialOptions::ticks): a settle or
  // duration that is not a whole number of them would be floored silently (or
  // refused as trial/…).
  const double period = 1.0 / a.control_rate;
  const auto whole_ticks = [&](double t) {
    msk::TrialOptions o;
    o.duration = t;
    o.control_period = period;
    const int k = o.ticks();
    return k >= 1 && std::abs(t - k * period) <= 1e-9 * std::max(1.0, t);
  };
  if (a.settle > 0 && !whole_ticks(a.settle))
    throw msk::InputError("", "--settle", "expected 0 or a whole number of control periods (" +
                                              std::to_string(period) + " s)");
  if (!whole_ticks(a.duration))
    throw msk::InputError("", "--duration", "expected a whole number (>= 1) of control periods (" +
                                                std::to_string(period) + " s)");
  msk::IntegratorOptions::Method method;
  try {
    method = msk::ParseIntegratorMethod(a.method);
  } catch (const msk::InputError&) {
    throw msk::InputError("", "--integrator", "expected esdirk, cpodes or rk-merson, got \"" + a.method + "\"");
  }
  const msk::Arm arm(msk::LoadModelSpec(model));
  SimTK::State s = arm.DefaultState();
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(arm.num_muscles(), a.excitation);
  arm.SetExcitations(s, u);
  arm.SetActivations(s, u.cwiseMax(arm.spec().minimum_activation));
  arm.EquilibrateMuscles(s);
  msk::TrialOptions opt;
  opt.control_period = period;
  opt.integrator.method = method;
  opt.integrator.esdirk_order = a.esdirk_order;
  opt.integrator.accuracy = a.accuracy;
  msk::TrialSummary settle;
  if (a.settle > 0) {
    opt.duration = a.settle;
    opt.record = false;
    settle = msk::RunTrial(arm, s, opt, msk::ConstantExcitation(u), nullptr);
    if (settle.status == msk::TrialSummary::Status::kIntegratorFailed) throw msk::NumericalError(settle.message);
    s = settle.final_state;
  }
  opt.duration = a.duration;
  opt.record = true;
  msk::TrialRecord rec;
  const msk::TrialSummary sum = msk::RunTrial(arm, s, opt, msk::ConstantExcitation(u), &rec);
  if (sum.status == msk::TrialSummary::Status::kIntegratorFailed) throw msk::NumericalError(sum.message);
  int touching = 0;
  for (int t : rec.touching) touching += t;
  const msk::PegPose p = arm.PegPoseInHole(sum.final_state);
  nlohmann::json out = {{"model", model},
          {"integrator", a.method},
          {"accuracy", a.accuracy},
          {"control_rate_hz", a.control_rate},
          {"excitation", a.excitation},
          // The untimed part has the impact: its penetration and steps are reported
          // here and the top-level max_penetration_mm covers both parts.
          {"settle", {{"simulated_time_s", settle.sim_time}, {"wall_time_s", settle.wall_time},
                      {"steps", settle.steps}, {"max_penetration_mm", settle.max_penetration * 1000}}},
          {"simulated_time_s", sum.sim_time},
          {"wall_time_s", sum.wall_time},
          {"real_time_factor", sum.sim_time / sum.wall_time},
          {"steps", sum.steps},
          {"touching_fraction", rec.rows() ? double(touching) / rec.rows() : 0.0},
          {"max_penetration_mm", std::max(settle.max_penetration, sum.max_penetration) * 1000},
          {"final_q_deg", ToStd(arm.q(sum.final_state) / kRadPerDeg)},
          {"final_peg_position_mm", {p.x * 1000, p.y * 1000, p.z * 1000}},
          {"final_peg_orientation_deg", {p.theta_x / kRadPerDeg, p.theta_y / kRadPerDeg, p.theta_z / kRadPerDeg}}};
  if (opt.integrator.method == msk::IntegratorOptions::Method::kEsdirk) out["esdirk_order"] = a.esdirk_order;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string model = msk::DefaultModelPath(), q_deg, sweep, format = "json";
  double tx = 17.3, ty = 0, x_mm = 0, y_mm = 0;
  SimulateArgs sim;
  CLI::App* moment_arms = nullptr;
  CLI::App* contact = nullptr;
  CLI::App* simulate = nullptr;
  return msk::stage::MainWithApp(
      argc, argv, {"msk-model", "Check the arm model: moment arms, peg-hole contact, whole-arm simulation"},
      [&](CLI::App& app) {
        app.add_option("--model", model, "model file (datasets/models/arm16.json)");
        app.require_subcommand(1);
        moment_arms = app.add_subcommand("moment-arms", "moment arms by virtual work and as -dl/dq");
        moment_arms->add_option("--q-deg", q_deg, "5 joint angles [deg] (default: insertion posture)");
        moment_arms->add_option("--sweep", sweep, "COORD:FROM:TO:STEP [deg]: curves along one coordinate");
        moment_arms->add_option("--format", format, "with --sweep: json (default) or csv");
        contact = app.add_subcommand("contact-check", "free peg pushed down onto the hole (ARIE bowl)");
        contact->add_option("--theta-x-deg", tx, "fixed peg rotation about hole x [deg]");
        contact->add_option("--theta-y-deg", ty, "then about the peg's y [deg]");
        contact->add_option("--x-mm", x_mm, "start x of the bottom-face centre [mm]");
        contact->add_option("--y-mm", y_mm, "start y of the bottom-face centre [mm]");
        simulate = app.add_subcommand("simulate", "whole arm, constant excitations, peg in the hole");
        simulate->add_option("--duration", sim.duration, "timed simulated time [s]")->check(CLI::PositiveNumber);
        simulate->add_option("--settle", sim.settle, "untimed simulated time before it [s] (default 0.2)");
        simulate->add_option("--excitation", sim.excitation, "excitation of every muscle [0..1]");
        simulate->add_option("--integrator", sim.method, "esdirk (default) | cpodes | rk-merson");
        simulate->add_option("--esdirk-order", sim.esdirk_order, "ESDIRK order: 2 (TR-BDF2), 3 (default), 4");
        simulate->add_option("--accuracy", sim.accuracy, "integrator relative accuracy (default 1e-4)");
        simulate->add_option("--control-rate", sim.control_rate, "controller (zero-order hold) rate [Hz]");
      },
      [&](CLI::App&) {
        if (moment_arms->parsed() && !sweep.empty()) {
          std::cout << MomentArmSweepText(model, q_deg, sweep, format);
          return;
        }
        if (moment_arms->parsed() && format != "json")
          throw msk::InputError("", "--format", "only with --sweep");
        nlohmann::json out;
        if (moment_arms->parsed()) out = MomentArms(model, q_deg);
        if (contact->parsed()) out = ContactCheck(model, tx, ty, x_mm, y_mm);
        if (simulate->parsed()) out = Simulate(model, sim);
        std::cout << out.dump(2) << "\n";
      });
}
