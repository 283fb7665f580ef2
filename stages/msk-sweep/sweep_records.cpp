#include "stages/msk-sweep/sweep_records.h"

#include <cmath>
#include <cstdio>

namespace msk::stage {

std::string PointGroup(int index) {
  char name[24];
  std::snprintf(name, sizeof name, "/points/%06d", index);
  return name;
}

GridRecord GridRecord::From(const std::vector<SweepPoint>& points, const nlohmann::json& definition, int num_muscles,
                            double peg_radius, double hole_radius) {
  const Eigen::Index n = static_cast<Eigen::Index>(points.size());
  GridRecord g;
  g.tilt.resize(n);
  g.direction.resize(n);
  g.lowest_point.resize(n, 2);
  g.start_pose.resize(n, 6);
  g.hole_offset.resize(n, 2);
  g.dysfunctional = Eigen::MatrixXd::Zero(n, num_muscles);
  for (const SweepPoint& p : points) {
    const Eigen::Index i = p.index;
    g.part.push_back(static_cast<std::int64_t>(p.part));
    g.feedback.push_back(p.feedback);
    g.controller.push_back(p.controller.learned ? "learned" : "ilc");
    g.trials.push_back(p.controller.trials());
    g.tilt[i] = p.start.tilt;
    g.direction[i] = p.start.direction;
    g.lowest_point.row(i) = p.start.lowest_point.transpose();
    g.start_pose.row(i) = p.start_pose.transpose();
    g.hole_offset.row(i) = p.hole_offset.transpose();
    g.inside_mouth.push_back(p.start.lowest_point.norm() < hole_radius ? 1 : 0);
    for (int m : p.dysfunctional) g.dysfunctional(i, m) = 1;
    g.set_index.push_back(p.set_index);
  }
  g.peg_radius = peg_radius;
  g.hole_radius = hole_radius;
  g.definition = definition;
  return g;
}

GridRecord GridRecord::Read(const io::ArtefactReader& f) {
  GridRecord g;
  g.part = f.Ints("/grid/part");
  g.feedback = f.Strings("/grid/feedback");
  g.controller = f.Strings("/grid/controller");
  g.trials = f.Ints("/grid/trials");
  g.tilt = f.Vector("/grid/tilt");
  g.direction = f.Vector("/grid/tilt_direction");
  g.lowest_point = f.Matrix("/grid/lowest_point");
  g.start_pose = f.Matrix("/grid/start_pose");
  g.hole_offset = f.Matrix("/grid/hole_offset");
  g.inside_mouth = f.Ints("/grid/inside_mouth");
  g.dysfunctional = f.Matrix("/grid/dysfunctional");
  g.set_index = f.Ints("/grid/set_index");
  g.peg_radius = f.Scalar("/grid/peg_radius");
  g.hole_radius = f.Scalar("/grid/hole_radius");
  g.definition = f.JsonAttribute("/grid", "definition");
  return g;
}

void GridRecord::Put(io::ArtefactWriter& w) const {
  w.PutJsonAttribute("/grid", "definition", definition);
  w.PutInts("/grid/part", part);
  w.PutStrings("/grid/feedback", feedback);
  w.PutStrings("/grid/controller", controller);
  w.PutInts("/grid/trials", trials);
  w.PutVector("/grid/tilt", tilt);
  w.PutVector("/grid/tilt_direction", direction);
  w.PutMatrix("/grid/lowest_point", lowest_point);
  w.PutMatrix("/grid/start_pose", start_pose);
  w.PutMatrix("/grid/hole_offset", hole_offset);
  w.PutInts("/grid/inside_mouth", inside_mouth);
  w.PutMatrix("/grid/dysfunctional", dysfunctional);
  w.PutInts("/grid/set_index", set_index);
  w.PutScalar("/grid/peg_radius", peg_radius);
  w.PutScalar("/grid/hole_radius", hole_radius);
}

PointRecord PointRecord::From(const SweepPointResult& r, double wall_time_s) {
  PointRecord p;
  p.status = r.status;
  const Eigen::Index n = std::max<Eigen::Index>(1, static_cast<Eigen::Index>(r.trials.size()));
  p.depth = p.error = p.penetration = Eigen::VectorXd::Constant(n, std::nan(""));
  p.success.assign(static_cast<size_t>(n), 0);
  nlohmann::json per_trial = nlohmann::json::array();
  for (size_t k = 0; k < r.trials.size(); ++k) {
    const AssemblyTrialMetrics& m = r.trials[k];
    const Eigen::Index i = static_cast<Eigen::Index>(k);
    p.success[k] = m.success ? 1 : 0;
    p.depth[i] = m.insertion_depth;
    p.error[i] = m.mean_orientation_error;
    p.penetration[i] = m.max_penetration;
    per_trial.push_back({{"status", m.status}, {"contact_force_peak_N", m.contact_force_peak}, {"touched", m.touched}});
  }
  p.touched = r.touched ? 1 : 0;
  p.start_q = r.start_q;
  p.touch_pose = r.touch_pose;
  p.final_pose = r.final_pose;
  p.metrics = {{"status", r.status}, {"message", r.message}, {"wall_time_s", wall_time_s}, {"trials", per_trial}};
  return p;
}

PointRecord PointRecord::Read(const io::ArtefactReader& f, const std::string& g) {
  PointRecord p;
  p.status = f.Strings(g + "/status").at(0);
  p.success = f.Ints(g + "/success");
  p.depth = f.Vector(g + "/insertion_depth");
  p.error = f.Vector(g + "/orientation_error");
  p.penetration = f.Vector(g + "/max_penetration");
  p.touched = f.Ints(g + "/touched").at(0);
  p.start_q = f.Vector(g + "/start_q");
  p.touch_pose = f.Vector(g + "/touch_pose");
  p.final_pose = f.Vector(g + "/final_pose");
  p.metrics = f.JsonAttribute(g, "metrics");
  return p;
}

void PointRecord::Put(io::ArtefactWriter& w, const std::string& g) const {
  w.PutStrings(g + "/status", {status});
  w.PutInts(g + "/success", success);
  w.PutVector(g + "/insertion_depth", depth);
  w.PutVector(g + "/orientation_error", error);
  w.PutVector(g + "/max_penetration", penetration);
  w.PutInts(g + "/touched", {touched});
  w.PutVector(g + "/start_q", start_q);
  w.PutVector(g + "/touch_pose", touch_pose);
  w.PutVector(g + "/final_pose", final_pose);
  w.PutJsonAttribute(g, "metrics", metrics);
}

}  // namespace msk::stage
