#include "pipeline/model/simbody_guard.h"

#include "stages/msk-movements/movements_stage.h"

#include <cstdio>
#include <map>

#include "pipeline/control/experiment_options.h"
#include "pipeline/control/movement_plan.h"
#include "pipeline/core/error.h"
#include "pipeline/core/experiment.h"
#include "pipeline/core/provenance.h"
#include "pipeline/core/units.h"
#include "pipeline/io/artefact_writer.h"
#include "pipeline/kinematics/arm_kinematics.h"
#include "pipeline/model/arm.h"

namespace msk::stage {
namespace {

nlohmann::json PlanJson(const MovementPlanOptions& o) {
  auto basic = [](const BasicMovementOptions& b) {
    return nlohmann::json{{"amplitude_rad", b.amplitude}, {"duration_s", b.duration},
                          {"profile", BasicProfileName(b.profile)},
                          {"centre_rad", b.centre ? nlohmann::json{(*b.centre)[0], (*b.centre)[1]} : nlohmann::json(nullptr)}};
  };
  return {{"sample_interval_s", o.sample_interval},
          {"initial_pose", std::vector<double>(o.initial_pose.data(), o.initial_pose.data() + 6)},
          {"peg_radius_m", o.peg_radius},
          {"approach", {{"speed_m_per_s", o.approach.speed},
                        {"stop_above_contact_m", o.approach.stop_above_contact},
                        {"ramp_time_s", o.approach.ramp_time}}},
          {"theta_x", basic(o.theta_x)},
          {"theta_y", basic(o.theta_y)},
          {"held_joints", o.held_joints},
          {"basic_start_lift_m", o.basic_start_lift},
          {"basic_position_m", o.basic_position ? nlohmann::json{(*o.basic_position)[0], (*o.basic_position)[1], (*o.basic_position)[2]} : nlohmann::json(nullptr)}};
}

nlohmann::json IkJson(const IkOptions& o) {
  return {{"position_weight", o.position_weight}, {"orientation_weight", o.orientation_weight},
          {"joint_weight", o.joint_weight}, {"smoothness_weight", o.smoothness_weight},
          {"enforce_joint_limits", o.enforce_joint_limits}, {"max_iterations", o.max_iterations},
          {"max_position_residual_m", o.max_position_residual},
          {"max_orientation_residual_rad", o.max_orientation_residual},
          {"max_joint_residual_rad", o.max_joint_residual}};
}

struct Setup {
  Experiment experiment;
  MovementPlanOptions plan;
  IkOptions ik;
  nlohmann::json config;
};

Setup MakeSetup(const MovementsRequest& r, const Arm& arm) {
  Setup s{LoadExperiment(r.experiment), {}, {}, {}};
  s.plan = MovementPlanOptionsFrom(s.experiment, arm.geometry().peg_radius);
  s.ik = IkOptionsFrom(s.experiment);
  s.config = {{"experiment", StageConfig(s.experiment, "msk-movements")},
              {"plan", PlanJson(s.plan)},
              {"inverse_kinematics", IkJson(s.ik)}};
  return s;
}

}  // namespace

nlohmann::json MovementsConfig(const MovementsRequest& r) {
  const std::unique_ptr<Arm> arm = Arm::Load(r.model);
  return MakeSetup(r, *arm).config;
}

std::string RunMovements(const MovementsRequest& r, Progress& progress) {
  const std::unique_ptr<Arm> arm = Arm::Load(r.model);
  const Setup s = MakeSetup(r, *arm);
  Provenance prov;
  prov.tool = "msk-movements";
  prov.inputs = {DescribeInput("model", r.model)};
  for (auto& f : DescribeExperimentInputs("msk-movements", r.experiment)) prov.inputs.push_back(f);
  prov.config = s.config;
  prov.seed = r.seed ? *r.seed : s.experiment.seed;
  if (!r.force && io::IsUpToDate(r.out, "movements", prov)) return r.out + " is up to date (use --force to recompute)";

  ArmPoseKinematics kinematics(*arm);
  MovementSet set;
  try {
    set = PlanMovements(kinematics, s.plan, s.ik, arm->q(arm->DefaultState()));
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    throw InputError(r.experiment + ": " + e.what());  // the planner names the field
  } catch (const NumericalError& e) {
    throw NumericalError(r.experiment + " on " + r.model + ": " + e.what());
  }
  progress.Advance(static_cast<long>(set.movements.size()));

  // The basic movements must stay clear of the joint-limit springs in every joint they move
  // (the held shoulder and elbow included, as a check): a spring's torque is fought by
  // co-contraction that the synergies would then carry (docs/cmc.md §1, §6).
  Eigen::VectorXd lower(5), upper(5);
  for (int c = 0; c < 5; ++c) {
    lower[c] = arm->spec().coordinates[c].lower_limit;
    upper[c] = arm->spec().coordinates[c].upper_limit;
  }
  std::map<std::string, Eigen::VectorXd> margins;
  for (const Movement& m : set.movements) {
    margins[m.name] = LimitSpringMargins(m.solution.q, lower, upper);
    if (m.name == "approach") continue;
    Eigen::Index worst = 0;
    if (margins[m.name].minCoeff(&worst) < 0)
      throw InputError(r.experiment, "/movements/" + m.name,
                       "the movement enters the " + arm->coordinate_names()[worst] + " limit spring by " +
                           FormatNumber(-margins[m.name][worst] * kDegPerRad) +
                           " deg; choose centre_deg and amplitude_deg so that it stays inside [" +
                           FormatNumber(lower[worst] * kDegPerRad) + ", " +
                           FormatNumber(upper[worst] * kDegPerRad) + "] deg");
  }

  io::ArtefactWriter w("movements", r.out, prov);
  w.PutStrings("/coordinate_names", arm->coordinate_names());
  const auto& names = PoseComponentNames();
  w.PutStrings("/pose_names", std::vector<std::string>(names.begin(), names.end()));
  std::string account = "wrote " + r.out + ":";
  for (const Movement& m : set.movements) {
    const std::string g = "/movements/" + m.name;
    // Components the IK leaves free (weight 0) carry no target: store what was achieved.
    PoseTrajectory target = m.targets.pose;
    for (int c = 0; c < 6; ++c)
      if (m.targets.pose_weight[c] == 0) target.col(c) = m.solution.pose.col(c);
    w.PutVector(g + "/t", m.time());
    w.PutMatrix(g + "/pose_target", target);
    w.PutMatrix(g + "/pose_achieved", m.solution.pose);
    w.PutMatrix(g + "/q_d", m.solution.q);
    w.PutMatrix(g + "/qdot_d", m.solution.qdot);
    w.PutMatrix(g + "/qddot_d", m.solution.qddot);
    const IkSummary& ik = m.solution.summary;
    std::vector<std::string> targeted, held;
    for (int c = 0; c < 6; ++c)
      if (m.targets.pose_weight[c] > 0) targeted.push_back(names[c]);
    for (Eigen::Index j = 0; j < m.targets.joint_weight.size(); ++j)
      if (m.targets.joint_weight[j] > 0) held.push_back(arm->coordinate_names()[j]);
    w.PutJsonAttribute(g, "ik_summary",
                       {{"termination", ToString(ik.outcome.termination)}, {"message", ik.outcome.message},
                        {"iterations", ik.iterations}, {"initialization_iterations", ik.initialization_iterations},
                        {"initial_cost", ik.initial_cost}, {"final_cost", ik.final_cost},
                        {"worst_position_residual_m", ik.worst_position_residual},
                        {"worst_orientation_residual_rad", ik.worst_orientation_residual},
                        {"worst_joint_residual_rad", ik.worst_joint_residual},
                        {"worst_sample", ik.worst_sample}, {"wall_time_s", ik.wall_time_s},
                        {"targeted_pose_components", targeted}, {"held_joints", held},
                        {"min_lowest_point_height_m", set.min_lowest_point_height},
                        {"limit_spring_margin_rad", std::vector<double>(margins.at(m.name).data(),
                                                                        margins.at(m.name).data() + 5)}});
    w.PutAttribute(g, "worst_position_residual", ik.worst_position_residual);
    w.PutAttribute(g, "worst_orientation_residual", ik.worst_orientation_residual);
    char line[160];
    std::snprintf(line, sizeof line, " %s %d samples (IK worst %.2g m, %.2g rad)", m.name.c_str(),
                  m.targets.num_samples(), ik.worst_position_residual, ik.worst_orientation_residual);
    account += line;
  }
  w.Commit();
  return account;
}

}  // namespace msk::stage
