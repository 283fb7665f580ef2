// Muscle paths: via points on the arm's frames plus at most one wrap surface
// per straight segment (cylinder, sphere, ellipsoid or torus), docs/model.md §4.
//
// Geometry (all in ground, [m]):
//   * cylinder (axis z of its frame, radius R, winding sense s = ±1): the
//     shortest path from P to S that passes the axis with the given sense
//     (counter-clockwise about +z for s = +1). Unrolled on the cylinder the
//     wrapped path is one straight line, so
//       l = sqrt(L_p² + Δz²),  L_p = √(ρ_P² − R²) + R·φ + √(ρ_S² − R²)
//     (ρ = distance from the axis, φ = arc angle, Δz = axial rise). The wrap is
//     off when the straight segment already clears the cylinder on the right
//     side; at lift-off φ → 0 and l is C¹. A fixed sense is continuous where
//     the line P–S crosses the axis between P and S (the path is carried
//     round) but not where it crosses it beyond an end (the straight
//     segment's winding angle passes through 0 there and the rule then forces
//     a full turn). Sense 0: the shorter side, on only where the segment cuts
//     the circle (C¹ except where the line passes through the axis while
//     cutting it).
//   * sphere (radius R, centre C): the great-circle path in the plane (P, S, C)
//     on the shorter side; active when the segment cuts the sphere (φ > 0).
//   * ellipsoid (semi-axes a along its frame's axes): a geodesic with tangent
//     ends, wrap_ellipsoid.h.
//   * torus (a retinaculum, the source's WrapTorus: centre-line circle of
//     radius R_c in its frame's z = 0 plane, tube radius r): the tendon runs
//     through the hole, of radius ρ = R_c − r. Where the straight segment
//     crosses the plane inside the hole the ring is slack; otherwise the path
//     bends over the hole's rim at
//       X(φ*) = ρ(cos φ*, sin φ*, 0),  φ* = argmin_φ |P − X(φ)| + |X(φ) − S|
//     (a via point that slides round the rim; Newton from the crossing
//     point's direction). At the rim the bend is 0, so l is C¹ at lift-off.
//     The tube's rounding is left out: over a bend θ it would move the
//     apex of the two straight pieces towards the ring's axis by
//     r(1/cos(θ/2) − 1). (OpenSim wraps a cylinder of radius r on the
//     tangent at the circle point nearest the line; an infinite cylinder
//     there jumps where a path point comes within r of its axis,
//     docs/model.md §4.)
// A path's length is the sum over its pieces; its lengthening speed is
// Σ_straight u·(v_end − v_start) with the tangent points taken as material
// points of the wrap body (the envelope theorem: sliding of the contact
// points does not change the length to first order). Tension T is applied
// as point forces T·u at both ends of every straight piece, which gives
// generalised forces −T·∂l/∂q (virtual work), i.e. moment arms −∂l/∂q.
#pragma once

#include "pipeline/model/simbody_guard.h"

#include <array>
#include <vector>

#include "pipeline/model/coordinate_function.h"
#include "pipeline/model/model_spec.h"

namespace msk {

// Pose of every ModelFrame in ground at one configuration.
using FramePoses = std::array<SimTK::Transform, kNumModelFrames>;

struct WrapResult {
  bool active = false;
  SimTK::Vec3 t1, t2;  // tangent points in ground (valid when active)
  double length = 0;   // P → (T1 → T2) → S [m]
  double angle = 0;    // arc angle φ [rad] (0 when inactive)
  bool inside = false; // P or S inside the surface (wrap then ignored)
  bool converged = true; // WrapEllipsoid: the geodesic's end conditions were met
};
// P, S: segment ends in ground; X_GC: cylinder frame in ground.
WrapResult WrapCylinder(const SimTK::Vec3& P, const SimTK::Vec3& S, const SimTK::Transform& X_GC, double radius,
                        int sense);
WrapResult WrapSphere(const SimTK::Vec3& P, const SimTK::Vec3& S, const SimTK::Vec3& center, double radius);
// X_GT: torus frame in ground; rho: the hole's radius R_c − r [m]. When
// active, t1 = t2 = the rim point and angle is the bend θ = acos(u_in·u_out).
// `inside` when P and S are on the same side of the ring's plane (the segment
// does not pass through it).
WrapResult WrapRing(const SimTK::Vec3& P, const SimTK::Vec3& S, const SimTK::Transform& X_GT, double rho);

struct PathNode {
  ModelFrame frame = ModelFrame::kGround;
  SimTK::Vec3 p_G;  // [m]
  // A moving path point: it moves in its frame with coordinate `moving`
  // (−1: fixed in its frame), at dp_dq_G [m/rad] (in ground) per unit of it.
  // Tension then adds the generalised force f·dp_dq_G on that coordinate, and
  // the point's lengthening speed dp_dq_G·q̇ (virtual work stays −∂l/∂q).
  int moving = -1;
  SimTK::Vec3 dp_dq_G{0};
};

struct PathGeometry {
  double length = 0;              // musculotendon length l_mt [m]
  std::vector<PathNode> nodes;    // via points and active tangent points, in order
  std::vector<char> straight;     // straight[i]: piece node i → i+1 is a line (else an arc)
  std::vector<double> wrap_angle; // per SegmentWrapSpec of the muscle: φ [rad]
  bool degenerate = false;        // a path point inside a wrap surface (wrap then ignored)
};

class MusclePath {
 public:
  MusclePath(const MuscleSpec& muscle, const std::vector<WrapSurfaceSpec>& surfaces);
  // The path at the frames' poses and the coordinates q (the arm's 5, order
  // kArmCoordinateNames; only moving points read them).
  PathGeometry Evaluate(const FramePoses& poses, const SimTK::Vector& q) const;
  // The same into *g, reusing its buffers (no allocation once they have grown:
  // the muscle force element evaluates 16 paths per realisation).
  void Evaluate(const FramePoses& poses, const SimTK::Vector& q, PathGeometry* g) const;

 private:
  struct Point {
    ModelFrame frame;
    SimTK::Vec3 location;             // fixed point; a moving point's at q = 0
    int moving = -1;                  // coordinate of a moving point
    std::array<CoordinateFunction, 3> f;  // its x, y, z in `frame`
  };
  struct Wrap { bool present = false; WrapType type = WrapType::kCylinder; ModelFrame frame = ModelFrame::kGround;
                SimTK::Transform pose; double radius = 0, tube_radius = 0;
                SimTK::Vec3 semi_axes, side; int sense = 1; int index = -1;
                // Ellipsoid whose segment ends both sit on its body: the wrap, in the
                // surface frame, is a constant (computed once).
                bool fixed = false; WrapResult fixed_local; };
  std::vector<Point> points_;
  std::vector<Wrap> segment_wrap_;  // one per segment
  int num_wraps_ = 0;
};

}  // namespace msk
