// ModelSpec: the arm model file (datasets/models/arm16.json, schema
// schemas/model.schema.json) as plain C++ data. SI units throughout
// (m, kg, s, rad, N). docs/model.md explains every field and every
// simplification of the source OpenSim model.
//
// Frames: every point, wrap surface and body is expressed in one of the
// reduced model's frames (ModelFrame). thorax, clavicle and scapula of the
// source are fixed to ground (the shoulder girdle is locked); LoadModelSpec
// re-expresses their points and surfaces in ground, so a ModelSpec only ever
// refers to ground, humerus, ulna, radius, proximal_row and hand.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace msk {

enum class ModelFrame : int { kGround = 0, kHumerus, kUlna, kRadius, kProximalRow, kHand };
inline constexpr int kNumModelFrames = 6;

inline constexpr int kNumArmDofs = 5;
// Coordinate order of every q, q̇, q̈, moment-arm column and reserve torque.
inline const std::array<const char*, kNumArmDofs> kArmCoordinateNames = {
    "shoulder_rot", "elbow_flexion", "pro_sup", "deviation", "flexion"};

using Vec3d = std::array<double, 3>;
using Mat3d = std::array<Vec3d, 3>;  // rows

struct FrameTransform {  // p_parent = rotation · p_child + origin
  Vec3d origin{};
  Mat3d rotation{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
};

struct BodySpec {
  std::string name;
  double mass = 0;             // [kg]
  Vec3d mass_center{};         // [m] in the body frame
  std::array<double, 6> inertia{};  // Ixx Iyy Izz Ixy Ixz Iyz [kg m²] about the mass centre
};

// One pin joint: child frame = parent · (parent_frame) · Rot(axis, q).
struct PinJointSpec {
  std::string name, coordinate;
  ModelFrame parent = ModelFrame::kGround, child = ModelFrame::kHumerus;
  FrameTransform parent_frame;  // joint frame in the parent body
  Vec3d axis{};                 // unit, in the joint frame
};

// The coupled wrist (source joints radiocarpal + wrist_hand, docs/method.md §1):
//   R_radius_proximalrow = Rot(a_dev, dev) · Rot(a_flex, k_rc·flex)
//   hand origin          = proximal_row · hand_origin_in_proximal_row
//   R_proximalrow_hand   = Rot(b_dev, g(dev)) · Rot(b_flex, k_wh·flex)
// g is the source's SimmSpline coupling (wrist_hand_r1 of deviation).
struct CoupledWristSpec {
  Vec3d origin_in_radius{};
  Vec3d radiocarpal_deviation_axis{}, radiocarpal_flexion_axis{};
  double radiocarpal_flexion_ratio = 0.5;
  Vec3d hand_origin_in_proximal_row{};
  Vec3d hand_deviation_axis{};
  std::vector<double> hand_deviation_coupling_x, hand_deviation_coupling_y;
  Vec3d hand_flexion_axis{};
  double hand_flexion_ratio = 0.5;
};

// OpenSim CoordinateLimitForce, converted to SI (docs/model.md):
//   τ = −K_up(q)(q − q_up) + K_low(q)(q_low − q) − c·q̇
//   K_up(q) = K_upper·stepUp((q − q_up)/w), K_low(q) = K_lower·stepUp((q_low − q)/w)
struct CoordinateSpec {
  std::string name;
  double range_min = 0, range_max = 0;  // [rad]
  double default_value = 0;             // [rad]
  double lower_limit = 0, upper_limit = 0;          // [rad]
  double lower_stiffness = 0, upper_stiffness = 0;  // [N m/rad]
  double transition = 1;                            // w [rad]
  double damping = 0;                               // c [N m s/rad]
};

enum class WrapType { kCylinder, kSphere, kEllipsoid, kTorus };
struct WrapSurfaceSpec {
  std::string name;
  WrapType type = WrapType::kCylinder;
  ModelFrame frame = ModelFrame::kGround;
  FrameTransform pose;  // surface frame in `frame`; cylinder axis = its z; ellipsoid axes = its x, y, z;
                        // torus: centre-line circle in its z = 0 plane about its z axis
  double radius = 0;    // [m] cylinder, sphere; torus: centre-line radius; ellipsoid: (a1 a2 a3)^(1/3), informative
  double tube_radius = 0;  // [m] torus only (< radius): the tendon passes through a hole of radius radius − tube_radius
  Vec3d semi_axes{};    // [m] ellipsoid only
  Vec3d side{};         // ellipsoid: the source quadrant as a unit axis of its frame, 0 for "all" (wrap_ellipsoid.h)
};

// One coordinate function of a moving path point (coordinate_function.h):
// knots x [rad] strictly increasing, values y [m], at least 2; a piecewise-
// linear one may round its inner knots over ±knot_rounding [rad] (C¹).
enum class CoordinateFunctionType { kSimmSpline, kPiecewiseLinear };
struct CoordinateFunctionSpec {
  CoordinateFunctionType type = CoordinateFunctionType::kPiecewiseLinear;
  std::vector<double> x, y;
  double knot_rounding = 0;
};

struct PathPointSpec {
  std::string name;
  ModelFrame frame = ModelFrame::kGround;
  Vec3d location{};  // [m] in `frame`; a moving point: its location at q_coordinate = 0
  // A moving point (the source's MovingPathPoint): location in `frame` =
  // (f_x(q_k), f_y(q_k), f_z(q_k)) with k = moving_coordinate (−1: fixed).
  int moving_coordinate = -1;
  std::array<CoordinateFunctionSpec, 3> moving_functions;
};

struct SegmentWrapSpec {
  int segment = 0;  // between path point `segment` and `segment + 1`
  int surface = 0;  // index into ModelSpec::wrap_surfaces
  int sense = 1;    // cylinders: +1 = path passes counter-clockwise about +z, −1 clockwise, 0 shorter side
};

struct MuscleSpec {
  std::string name;
  double max_isometric_force = 0;        // F0 [N]
  double optimal_fiber_length = 0;       // [m]
  double tendon_slack_length = 0;        // [m]
  double pennation_angle_at_optimal = 0; // [rad]
  double max_contraction_velocity = 10;  // [l_opt/s]
  std::vector<PathPointSpec> path;
  std::vector<SegmentWrapSpec> wraps;    // at most one per segment, sorted by segment
};

struct PegSpec {
  double radius = 0, length = 0, mass = 0;  // [m], [m], [kg]
  FrameTransform in_hand;                   // peg frame (bottom-face centre, z up the axis) in hand
  Vec3d mass_center{};                      // [m] in the peg frame
  std::array<double, 6> inertia{};          // about the mass centre, peg axes
};

struct HoleSpec {
  double radius = 0, depth = 0, top_outer_radius = 0;  // [m]
  FrameTransform in_ground;  // hole frame: origin at the top-surface centre, z up
};

struct ContactSpec {
  double stiffness = 0;            // Hunt–Crossley k [N/m^1.5]
  double dissipation = 0;          // Hunt–Crossley c [s/m]
  double static_friction = 0.15;   // μs
  double dynamic_friction = 0.10;  // μd
  double viscous_friction = 0.0;   // μv [s/m]
  double transition_velocity = 1e-3;  // [m/s]
};

struct ModelSpec {
  std::string file;  // where it was loaded from (error messages)
  std::string name;
  Vec3d gravity{};   // [m/s²] in ground
  std::array<FrameTransform, 3> fixed_frames;  // thorax, clavicle, scapula in ground
  std::array<BodySpec, 4> bodies;              // humerus, ulna, radius, hand
  std::array<PinJointSpec, 3> pins;            // shoulder, elbow, radioulnar
  CoupledWristSpec wrist;
  std::array<CoordinateSpec, kNumArmDofs> coordinates;
  std::vector<WrapSurfaceSpec> wrap_surfaces;
  double activation_time_constant = 0.015, deactivation_time_constant = 0.050;  // [s]
  double minimum_activation = 0.01;
  std::vector<MuscleSpec> muscles;
  PegSpec peg;
  HoleSpec hole;
  ContactSpec contact;
  Vec3d initial_position{};     // paper's initial peg position in the hole frame [m]
  Vec3d initial_orientation{};  // body-fixed XYZ angles [rad]
  std::array<double, kNumArmDofs> insertion_posture{};  // q with the peg upright, 30 mm deep [rad]
};

// Reads, validates against schemas/model.schema.json and cross-checks
// (unique names, segment indices in range, one wrap per segment, a sense for
// every cylinder wrap, orthonormal rotations). Throws InputError naming the
// file and the JSON pointer of the offending field.
ModelSpec LoadModelSpec(const std::string& path);

// datasets/models/arm16.json of the source tree (for tests and tools).
std::string DefaultModelPath();

}  // namespace msk
