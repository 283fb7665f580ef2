#include "pipeline/model/model_spec.h"

#include <cmath>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "pipeline/core/error.h"
#include "pipeline/core/json_config.h"
#include "pipeline/model/coordinate_function.h"

namespace msk {
namespace {

using nlohmann::json;

Vec3d ReadVec3(const json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

Mat3d ReadMat3(const json& j, const std::string& file, const std::string& field) {
  Mat3d m{};
  for (int i = 0; i < 3; ++i) m[i] = ReadVec3(j[i]);
  // Orthonormality (the schema can only bound the entries).
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      double d = 0;
      for (int c = 0; c < 3; ++c) d += m[c][i] * m[c][k];
      if (std::abs(d - (i == k ? 1.0 : 0.0)) > 1e-9)
        throw InputError(file, field, "expected an orthonormal rotation matrix");
    }
  return m;
}

FrameTransform ReadFrame(const json& origin, const json& rotation, const std::string& file,
                         const std::string& field) {
  FrameTransform f;
  f.origin = ReadVec3(origin);
  f.rotation = ReadMat3(rotation, file, field);
  return f;
}

Vec3d Apply(const FrameTransform& X, const Vec3d& p) {
  Vec3d out{};
  for (int i = 0; i < 3; ++i)
    out[i] = X.origin[i] + X.rotation[i][0] * p[0] + X.rotation[i][1] * p[1] + X.rotation[i][2] * p[2];
  return out;
}

FrameTransform Compose(const FrameTransform& A, const FrameTransform& B) {
  FrameTransform C;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      double s = 0;
      for (int c = 0; c < 3; ++c) s += A.rotation[i][c] * B.rotation[c][k];
      C.rotation[i][k] = s;
    }
  C.origin = Apply(A, B.origin);
  return C;
}

Vec3d ReadUnit(const json& j, const std::string& file, const std::string& field) {
  Vec3d v = ReadVec3(j);
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (std::abs(n - 1.0) > 1e-6) throw InputError(file, field, "expected a unit vector");
  return v;
}

// A moving path point's functions (the schema has checked the shape): knots
// strictly increasing, as many values as knots, a body that moves, and the
// point's `location` equal to the functions at q = 0 (derive_arm16.py writes
// it so; a hand-edited file that changed one and not the other is refused).
void ReadMovingPoint(const json& j, ModelFrame frame, const std::string& file, const std::string& field,
                     PathPointSpec* pp) {
  if (frame == ModelFrame::kGround)
    throw InputError(file, field + "/moving", "a moving point needs a moving body (humerus, ulna, radius, proximal_row, hand)");
  const std::string coordinate = j["coordinate"].get<std::string>();
  for (int k = 0; k < kNumArmDofs; ++k)
    if (coordinate == kArmCoordinateNames[k]) pp->moving_coordinate = k;
  for (int a = 0; a < 3; ++a) {
    const json& f = j["functions"][a];
    const std::string ff = field + "/moving/functions/" + std::to_string(a);
    CoordinateFunctionSpec& fs = pp->moving_functions[a];
    fs.type = f["type"].get<std::string>() == "simm_spline" ? CoordinateFunctionType::kSimmSpline
                                                            : CoordinateFunctionType::kPiecewiseLinear;
    fs.x = f["x"].get<std::vector<double>>();
    fs.y = f["y"].get<std::vector<double>>();
    if (fs.y.size() != fs.x.size()) throw InputError(file, ff + "/y", "expected as many values as knots");
    for (size_t i = 1; i < fs.x.size(); ++i)
      if (!(fs.x[i] > fs.x[i - 1])) throw InputError(file, ff + "/x/" + std::to_string(i), "expected increasing knots");
    if (f.contains("knot_rounding")) {
      if (fs.type != CoordinateFunctionType::kPiecewiseLinear)
        throw InputError(file, ff + "/knot_rounding", "only a piecewise_linear function has knots to round");
      fs.knot_rounding = f["knot_rounding"].get<double>();
      for (size_t i = 1; i < fs.x.size(); ++i)
        if (!(2 * fs.knot_rounding < fs.x[i] - fs.x[i - 1]))
          throw InputError(file, ff + "/knot_rounding", "expected less than half of every knot interval");
    }
    const double at_zero = CoordinateFunction(fs).Value(0.0);
    if (std::abs(at_zero - pp->location[a]) > 1e-9)
      throw InputError(file, field + "/location/" + std::to_string(a),
                       "expected the moving point's function at q = 0 (" + std::to_string(at_zero) + ")");
  }
}

}  // namespace

std::string DefaultModelPath() { return std::string(MSK_SOURCE_DIR) + "/datasets/models/arm16.json"; }

ModelSpec LoadModelSpec(const std::string& path) {
  const json doc = LoadValidatedJson(path, "model");
  ModelSpec spec;
  spec.file = path;
  spec.name = doc["name"].get<std::string>();
  spec.gravity = ReadVec3(doc["gravity"]);

  const char* fixed_names[3] = {"thorax", "clavicle", "scapula"};
  for (int i = 0; i < 3; ++i) {
    const json& f = doc["fixed_frames"][fixed_names[i]];
    spec.fixed_frames[i] = ReadFrame(f["origin"], f["rotation"], path,
                                     std::string("/fixed_frames/") + fixed_names[i] + "/rotation");
  }
  // Where a source body lives in the reduced model, and the transform from the
  // source body frame to that model frame.
  std::map<std::string, std::pair<ModelFrame, FrameTransform>> frame_of = {
      {"ground", {ModelFrame::kGround, {}}},
      {"thorax", {ModelFrame::kGround, spec.fixed_frames[0]}},
      {"clavicle", {ModelFrame::kGround, spec.fixed_frames[1]}},
      {"scapula", {ModelFrame::kGround, spec.fixed_frames[2]}},
      {"humerus", {ModelFrame::kHumerus, {}}},
      {"ulna", {ModelFrame::kUlna, {}}},
      {"radius", {ModelFrame::kRadius, {}}},
      {"proximal_row", {ModelFrame::kProximalRow, {}}},
      {"hand", {ModelFrame::kHand, {}}},
  };

  const char* body_names[4] = {"humerus", "ulna", "radius", "hand"};
  for (int i = 0; i < 4; ++i) {
    const json& b = doc["bodies"][i];
    const std::string field = "/bodies/" + std::to_string(i);
    if (b["name"] != body_names[i])
      throw InputError(path, field + "/name", std::string("expected \"") + body_names[i] + "\" here (chain order)");
    spec.bodies[i].name = body_names[i];
    spec.bodies[i].mass = b["mass"].get<double>();
    spec.bodies[i].mass_center = ReadVec3(b["mass_center"]);
    for (int k = 0; k < 6; ++k) spec.bodies[i].inertia[k] = b["inertia"][k].get<double>();
  }

  const char* joint_names[3] = {"shoulder", "elbow", "radioulnar"};
  const char* joint_coords[3] = {"shoulder_rot", "elbow_flexion", "pro_sup"};
  const ModelFrame parents[3] = {ModelFrame::kGround, ModelFrame::kHumerus, ModelFrame::kUlna};
  for (int i = 0; i < 3; ++i) {
    const json& j = doc["joints"][i];
    const std::string field = "/joints/" + std::to_string(i);
    if (j["name"] != joint_names[i] || j["coordinate"] != joint_coords[i])
      throw InputError(path, field + "/name", std::string("expected joint \"") + joint_names[i] +
                                                  "\" of \"" + joint_coords[i] + "\" here (chain order)");
    PinJointSpec& pin = spec.pins[i];
    pin.name = joint_names[i];
    pin.coordinate = joint_coords[i];
    pin.parent = parents[i];
    pin.child = static_cast<ModelFrame>(i + 1);
    pin.parent_frame = ReadFrame(j["parent_frame_origin"], j["parent_frame_rotation"], path,
                                 field + "/parent_frame_rotation");
    pin.axis = ReadUnit(j["axis"], path, field + "/axis");
  }

  const json& w = doc["wrist"];
  CoupledWristSpec& wrist = spec.wrist;
  wrist.origin_in_radius = ReadVec3(w["origin_in_radius"]);
  wrist.radiocarpal_deviation_axis = ReadUnit(w["radiocarpal_deviation_axis"], path, "/wrist/radiocarpal_deviation_axis");
  wrist.radiocarpal_flexion_axis = ReadUnit(w["radiocarpal_flexion_axis"], path, "/wrist/radiocarpal_flexion_axis");
  wrist.radiocarpal_flexion_ratio = w["radiocarpal_flexion_ratio"].get<double>();
  wrist.hand_origin_in_proximal_row = ReadVec3(w["hand_origin_in_proximal_row"]);
  wrist.hand_deviation_axis = ReadUnit(w["hand_deviation_axis"], path, "/wrist/hand_deviation_axis");
  wrist.hand_flexion_axis = ReadUnit(w["hand_flexion_axis"], path, "/wrist/hand_flexion_axis");
  wrist.hand_flexion_ratio = w["hand_flexion_ratio"].get<double>();
  wrist.hand_deviation_coupling_x = w["hand_deviation_coupling"]["x"].get<std::vector<double>>();
  wrist.hand_deviation_coupling_y = w["hand_deviation_coupling"]["y"].get<std::vector<double>>();
  if (wrist.hand_deviation_coupling_x.size() != wrist.hand_deviation_coupling_y.size())
    throw InputError(path, "/wrist/hand_deviation_coupling/y", "expected as many values as x");
  for (size_t i = 1; i < wrist.hand_deviation_coupling_x.size(); ++i)
    if (!(wrist.hand_deviation_coupling_x[i] > wrist.hand_deviation_coupling_x[i - 1]))
      throw InputError(path, "/wrist/hand_deviation_coupling/x/" + std::to_string(i), "expected increasing knots");

  for (int i = 0; i < kNumArmDofs; ++i) {
    const json& c = doc["coordinates"][i];
    const std::string field = "/coordinates/" + std::to_string(i);
    if (c["name"] != kArmCoordinateNames[i])
      throw InputError(path, field + "/name", std::string("expected \"") + kArmCoordinateNames[i] +
                                                  "\" here (coordinate order)");
    CoordinateSpec& cs = spec.coordinates[i];
    cs.name = kArmCoordinateNames[i];
    cs.range_min = c["range"][0].get<double>();
    cs.range_max = c["range"][1].get<double>();
    if (!(cs.range_min < cs.range_max)) throw InputError(path, field + "/range", "expected min < max");
    cs.default_value = c["default_value"].get<double>();
    const json& lf = c["limit_force"];
    cs.lower_limit = lf["lower_limit"].get<double>();
    cs.upper_limit = lf["upper_limit"].get<double>();
    cs.lower_stiffness = lf["lower_stiffness"].get<double>();
    cs.upper_stiffness = lf["upper_stiffness"].get<double>();
    cs.transition = lf["transition"].get<double>();
    cs.damping = lf["damping"].get<double>();
    if (!(cs.lower_limit <= cs.upper_limit))
      throw InputError(path, field + "/limit_force/upper_limit", "expected lower_limit <= upper_limit");
  }

  std::map<std::string, int> surface_index;
  for (size_t i = 0; i < doc["wrap_surfaces"].size(); ++i) {
    const json& s = doc["wrap_surfaces"][i];
    const std::string field = "/wrap_surfaces/" + std::to_string(i);
    WrapSurfaceSpec ws;
    ws.name = s["name"].get<std::string>();
    if (surface_index.count(ws.name)) throw InputError(path, field + "/name", "duplicate surface name");
    ws.type = s["type"] == "cylinder" ? WrapType::kCylinder
              : s["type"] == "sphere"   ? WrapType::kSphere
              : s["type"] == "torus"    ? WrapType::kTorus
                                        : WrapType::kEllipsoid;
    const auto& where = frame_of.at(s["body"].get<std::string>());
    ws.frame = where.first;
    ws.pose = Compose(where.second, ReadFrame(s["origin"], s["rotation"], path, field + "/rotation"));
    ws.radius = s["radius"].get<double>();
    if (ws.type == WrapType::kEllipsoid) {
      if (!s.contains("semi_axes")) throw InputError(path, field + "/semi_axes", "an ellipsoid needs its three semi-axes");
      ws.semi_axes = ReadVec3(s["semi_axes"]);
      for (int k = 0; k < 3; ++k)
        if (!(ws.semi_axes[k] > 0)) throw InputError(path, field + "/semi_axes", "expected three positive semi-axes");
      if (!s.contains("quadrant"))
        throw InputError(path, field + "/quadrant", "an ellipsoid needs its side rule (the source quadrant, or \"all\")");
      const std::string q = s["quadrant"].get<std::string>();
      if (q != "all") {
        const double sign = q[0] == '-' ? -1.0 : 1.0;
        ws.side[static_cast<size_t>(q.back() - 'x')] = sign;
      }
    } else if (s.contains("semi_axes") || s.contains("quadrant")) {
      throw InputError(path, field + (s.contains("semi_axes") ? "/semi_axes" : "/quadrant"),
                       "only an ellipsoid has semi-axes and a quadrant");
    }
    if (ws.type == WrapType::kTorus) {
      if (!s.contains("tube_radius")) throw InputError(path, field + "/tube_radius", "a torus needs its tube radius");
      ws.tube_radius = s["tube_radius"].get<double>();
      if (!(ws.tube_radius > 0 && ws.tube_radius < ws.radius))
        throw InputError(path, field + "/tube_radius", "expected 0 < tube_radius < radius (the tendon's hole is radius - tube_radius)");
    } else if (s.contains("tube_radius")) {
      throw InputError(path, field + "/tube_radius", "only a torus has a tube radius");
    }
    surface_index[ws.name] = static_cast<int>(i);
    spec.wrap_surfaces.push_back(ws);
  }

  const json& md = doc["muscle_defaults"];
  spec.activation_time_constant = md["activation_time_constant"].get<double>();
  spec.deactivation_time_constant = md["deactivation_time_constant"].get<double>();
  spec.minimum_activation = md["minimum_activation"].get<double>();

  std::set<std::string> muscle_names;
  for (size_t i = 0; i < doc["muscles"].size(); ++i) {
    const json& m = doc["muscles"][i];
    const std::string field = "/muscles/" + std::to_string(i);
    MuscleSpec ms;
    ms.name = m["name"].get<std::string>();
    if (!muscle_names.insert(ms.name).second) throw InputError(path, field + "/name", "duplicate muscle name");
    ms.max_isometric_force = m["max_isometric_force"].get<double>();
    ms.optimal_fiber_length = m["optimal_fiber_length"].get<double>();
    ms.tendon_slack_length = m["tendon_slack_length"].get<double>();
    ms.pennation_angle_at_optimal = m["pennation_angle_at_optimal"].get<double>();
    ms.max_contraction_velocity = m["max_contraction_velocity"].get<double>();
    for (const json& p : m["path"]) {
      PathPointSpec pp;
      pp.name = p["name"].get<std::string>();
      const auto& where = frame_of.at(p["body"].get<std::string>());
      pp.frame = where.first;
      pp.location = Apply(where.second, ReadVec3(p["location"]));
      if (p.contains("moving")) ReadMovingPoint(p["moving"], where.first, path, field + "/path/" + std::to_string(ms.path.size()), &pp);
      ms.path.push_back(pp);
    }
    int last_segment = -1;
    for (size_t k = 0; k < m["wraps"].size(); ++k) {
      const json& wj = m["wraps"][k];
      const std::string wfield = field + "/wraps/" + std::to_string(k);
      SegmentWrapSpec sw;
      sw.segment = wj["segment"].get<int>();
      if (sw.segment >= static_cast<int>(ms.path.size()) - 1)
        throw InputError(path, wfield + "/segment", "expected a segment index < number of path points - 1");
      if (sw.segment <= last_segment)
        throw InputError(path, wfield + "/segment", "expected increasing segments, at most one wrap per segment");
      last_segment = sw.segment;
      const auto it = surface_index.find(wj["surface"].get<std::string>());
      if (it == surface_index.end()) throw InputError(path, wfield + "/surface", "no wrap surface of that name");
      sw.surface = it->second;
      if (spec.wrap_surfaces[sw.surface].type == WrapType::kCylinder) {
        if (!wj.contains("sense"))
          throw InputError(path, wfield + "/sense", "a cylinder wrap needs a winding sense (+1, -1, or 0 for the shorter side)");
        sw.sense = wj["sense"].get<int>();
      }
      ms.wraps.push_back(sw);
    }
    spec.muscles.push_back(ms);
  }

  const json& peg = doc["peg"];
  spec.peg.radius = peg["radius"].get<double>();
  spec.peg.length = peg["length"].get<double>();
  spec.peg.mass = peg["mass"].get<double>();
  spec.peg.in_hand = ReadFrame(peg["origin_in_body"], peg["rotation_in_body"], path, "/peg/rotation_in_body");
  spec.peg.mass_center = ReadVec3(peg["mass_center"]);
  for (int k = 0; k < 6; ++k) spec.peg.inertia[k] = peg["inertia"][k].get<double>();

  const json& hole = doc["hole"];
  spec.hole.radius = hole["radius"].get<double>();
  spec.hole.depth = hole["depth"].get<double>();
  spec.hole.top_outer_radius = hole["top_outer_radius"].get<double>();
  spec.hole.in_ground = ReadFrame(hole["origin_in_ground"], hole["rotation_in_ground"], path, "/hole/rotation_in_ground");
  if (!(spec.hole.radius > spec.peg.radius))
    throw InputError(path, "/hole/radius", "expected a hole radius larger than the peg radius");
  if (!(spec.hole.top_outer_radius > spec.hole.radius))
    throw InputError(path, "/hole/top_outer_radius", "expected top_outer_radius > radius");

  const json& c = doc["contact"];
  spec.contact.stiffness = c["stiffness"].get<double>();
  spec.contact.dissipation = c["dissipation"].get<double>();
  spec.contact.static_friction = c["static_friction"].get<double>();
  spec.contact.dynamic_friction = c["dynamic_friction"].get<double>();
  spec.contact.viscous_friction = c["viscous_friction"].get<double>();
  spec.contact.transition_velocity = c["transition_velocity"].get<double>();
  if (spec.contact.dynamic_friction > spec.contact.static_friction)
    throw InputError(path, "/contact/dynamic_friction", "expected dynamic_friction <= static_friction");

  spec.initial_position = ReadVec3(doc["initial_state"]["position"]);
  spec.initial_orientation = ReadVec3(doc["initial_state"]["orientation"]);
  for (int i = 0; i < kNumArmDofs; ++i) spec.insertion_posture[i] = doc["insertion_posture"][i].get<double>();
  return spec;
}

}  // namespace msk
