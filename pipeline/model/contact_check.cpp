#include "pipeline/model/simbody_guard.h"

#include "pipeline/model/contact_check.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "pipeline/core/error.h"
#include "pipeline/core/require.h"
#include "pipeline/model/peg_hole_contact.h"

namespace msk {
namespace {

// Highest bottom-face-centre height at which the peg, moved straight down at
// (x, y) with orientation R_HP, first touches the hole; NaN if it never does
// above z_min. The hole occupies z <= 0, so no contact exists while the
// lowest rim point (at z - r sin(tilt)) is above the top surface.
double FirstContactHeight(const PegHoleGeometry& g, const ContactParameters& prm,
                          const Eigen::Matrix3d& R_HP, double x, double y, double z_min) {
  const Eigen::Vector3d a = R_HP.col(2);
  const double z_top = g.peg_radius * std::hypot(a.x(), a.y()) + 1e-6;
  auto touching = [&](double z) {
    return !FindPegHoleContacts(g, prm, R_HP, Eigen::Vector3d(x, y, z)).empty();
  };
  const double step = 5e-5;  // far below any feature of the bowl
  double hi = z_top;
  for (double z = z_top - step; z > z_min; z -= step) {
    if (touching(z)) {
      double lo = z;  // touching at lo, free at hi
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        if (touching(mid)) lo = mid; else hi = mid;
      }
      return hi;
    }
    hi = z;
  }
  return std::nan("");
}

// Constant horizontal force on the peg's body origin that rises linearly from
// zero over `ramp` seconds, so a friction check starts from rest in contact
// (a step force would set the peg sliding before the normal force builds up).
class RampedLateralForce : public SimTK::Force::Custom::Implementation {
 public:
  RampedLateralForce(const SimTK::MobilizedBody& body, SimTK::Vec3 force, double ramp)
      : body_(body), force_(force), ramp_(ramp) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    const double f = ramp_ > 0 ? std::min(1.0, s.getTime() / ramp_) : 1.0;
    body_.applyForceToBodyPoint(s, SimTK::Vec3(0), f * force_, body_forces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  SimTK::MobilizedBody body_;
  SimTK::Vec3 force_;
  double ramp_;
};

}  // namespace

void ContactCheckOptions::validate() const {
  const double kHalfPi = 1.5707963267948966;
  RequireInput(std::abs(theta_x) < kHalfPi, "contact_check/theta_x", "|angle| < pi/2 [rad]", theta_x);
  RequireInput(std::abs(theta_y) < kHalfPi, "contact_check/theta_y", "|angle| < pi/2 [rad]", theta_y);
  RequireInput(true, "contact_check/x", "a finite position [m]", x);
  RequireInput(true, "contact_check/y", "a finite position [m]", y);
  RequireInput(start_height >= 0, "contact_check/start_height", "a height >= 0 [m]", start_height);
  RequireInput(peg_mass > 0, "contact_check/peg_mass", "a mass > 0 [kg]", peg_mass);
  RequireInput(push_force >= 0, "contact_check/push_force", "a force >= 0 [N]", push_force);
  RequireInput(true, "contact_check/lateral_force_x", "a finite force [N]", lateral_force_x);
  RequireInput(true, "contact_check/lateral_force_y", "a finite force [N]", lateral_force_y);
  RequireInput(lateral_ramp_time >= 0, "contact_check/lateral_ramp_time", "a time >= 0 [s]", lateral_ramp_time);
  RequireInput(gravity >= 0, "contact_check/gravity", "an acceleration >= 0 [m/s^2]", gravity);
  RequireInput(push_force > 0 || gravity > 0, "contact_check/push_force", "push_force > 0 or gravity > 0",
          push_force);
  RequireInput(accuracy > 0 && accuracy < 1, "contact_check/accuracy", "0 < accuracy < 1", accuracy);
  RequireInput(bdf_order_limit >= 1 && bdf_order_limit <= 5, "contact_check/bdf_order_limit", "an order 1..5",
          bdf_order_limit);
  RequireInput(max_time > 0, "contact_check/max_time", "a time > 0 [s]", max_time);
  RequireInput(rest_velocity > 0, "contact_check/rest_velocity", "a speed > 0 [m/s]", rest_velocity);
  RequireInput(rest_duration >= 0, "contact_check/rest_duration", "a duration >= 0 [s]", rest_duration);
  RequireInput(check_interval > 0 && check_interval <= max_time, "contact_check/check_interval",
          "0 < interval <= max_time [s]", check_interval);
  RequireInput(drop_in_depth > 0, "contact_check/drop_in_depth", "a depth > 0 [m]", drop_in_depth);
}

const char* EndState(const ContactCheckResult& r) {
  return r.dropped_in ? "dropped-in" : r.at_rest ? "at-rest" : "timeout";
}

ContactCheckResult RunContactCheck(const PegHoleGeometry& geometry,
                                   const ContactParameters& params,
                                   const ContactCheckOptions& opt) {
  geometry.validate();
  params.validate();
  opt.validate();
  using namespace SimTK;
  const auto wall_start = std::chrono::steady_clock::now();

  ContactCheckResult res;
  res.analytic = AnalyticThreePointContact(geometry, opt.theta_x, opt.theta_y);

  // Hole frame = Ground. The peg's body frame is the peg frame P; its
  // orientation R_HP is fixed by the mobilizer's M frame (X_FM is a pure
  // translation, so R_GB = R_MB = R_HP) and q is the bottom-face centre in H.
  PegPose pose0;
  pose0.theta_x = opt.theta_x;
  pose0.theta_y = opt.theta_y;
  const Eigen::Matrix3d R_HP = RotationFromPose(pose0);
  Mat33 R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = R_HP(i, j);
  const Rotation R_GB(R, true);

  MultibodySystem system;
  SimbodyMatterSubsystem matter(system);
  GeneralForceSubsystem forces(system);
  const double r = geometry.peg_radius, L = geometry.peg_length;
  const Vec3 com(0, 0, L / 2);
  const Inertia inertia =
      opt.peg_mass * UnitInertia::cylinderAlongZ(r, L / 2).shiftFromCentroid(-com);
  Body::Rigid peg_body(MassProperties(opt.peg_mass, com, inertia));
  MobilizedBody::Translation peg(matter.Ground(), Transform(), peg_body,
                                 Transform(~R_GB, Vec3(0)));
  PegHoleContact* contact =
      AddPegHoleContact(forces, peg, Transform(), Transform(), geometry, params);
  const double down = opt.push_force + opt.peg_mass * opt.gravity;
  Force::ConstantForce(forces, peg, Vec3(0), Vec3(0, 0, -down));
  if (opt.lateral_force_x != 0 || opt.lateral_force_y != 0) {
    Force::Custom(forces, new RampedLateralForce(
                              peg, Vec3(opt.lateral_force_x, opt.lateral_force_y, 0),
                              opt.lateral_ramp_time));
  }
  system.realizeTopology();

  State state = system.getDefaultState();
  // Look for the first contact only down to where the peg counts as dropped
  // in (a peg that passes the mouth untouched starts above it and falls).
  const double z_touch =
      FirstContactHeight(geometry, params, R_HP, opt.x, opt.y,
                         -opt.drop_in_depth - r * std::hypot(R_HP(0, 2), R_HP(1, 2)));
  const Eigen::Vector3d a = R_HP.col(2);
  const double z0 = opt.start_height +
                    (std::isnan(z_touch) ? r * std::hypot(a.x(), a.y()) : z_touch);
  peg.setQToFitTranslation(state, Vec3(opt.x, opt.y, z0));
  peg.setUToFitLinearVelocity(state, Vec3(0));

  CPodesIntegrator integ(system, CPodes::BDF, CPodes::Newton);
  integ.setAccuracy(opt.accuracy);
  integ.setOrderLimit(opt.bdf_order_limit);
  integ.setReturnEveryInternalStep(false);
  // Report true integrator states, not interpolants: while creeping along the
  // bowl CPodes takes steps of seconds, and the interpolated path between two
  // states on the curved contact surface leaves it (wrong touching flag,
  // penetration and rest decisions).
  integ.setAllowInterpolation(false);
  // CPODES stops (and prints "mxstep steps taken before reaching tout" to
  // stderr) after its per-call step limit, 500 unless set; a long fall or a
  // landing needs more steps than that between two checks. The limit here is
  // only a guard against a stuck integration (reported as NumericalError).
  constexpr int kStepLimit = 1000000;
  integ.setInternalStepLimit(kStepLimit);
  TimeStepper stepper(system, integ);
  try {
    stepper.initialize(state);
  } catch (const std::exception& e) {
    throw NumericalError(std::string("contact-check: CPodes initialisation failed: ") + e.what());
  }

  double rest_since = -1;
  const int n_checks = static_cast<int>(std::ceil(opt.max_time / opt.check_interval));
  for (int k = 1; k <= n_checks; ++k) {
    const double t = std::min(opt.max_time, k * opt.check_interval);
    try {
      const Integrator::SuccessfulStepStatus status = stepper.stepTo(t);
      if (status == Integrator::ReachedStepLimit)
        throw NumericalError("contact-check: CPodes took more than " + std::to_string(kStepLimit) +
                             " steps before t = " + std::to_string(t) + " s");
    } catch (const NumericalError&) {
      throw;
    } catch (const std::exception& e) {
      throw NumericalError(std::string("contact-check: CPodes failed at t = ") +
                           std::to_string(integ.getTime()) + ": " + e.what());
    }
    const State& s = integ.getState();
    system.realize(s, Stage::Velocity);
    const ContactReport rep = contact->Evaluate(s);
    res.max_penetration = std::max(res.max_penetration, rep.max_penetration);
    const Vec3 p = peg.getBodyOriginLocation(s);
    const double speed = peg.getBodyOriginVelocity(s).norm();
    res.x = p[0];
    res.y = p[1];
    res.z = p[2];
    res.final_speed = speed;
    res.settled_penetration = rep.max_penetration;
    res.num_contacts = rep.num_contacts;
    res.final_contacts = rep.contacts;
    res.sim_time = s.getTime();
    if (opt.record_trajectory) {
      res.trajectory.push_back(ContactCheckSample{s.getTime(), p[0], p[1], p[2], speed,
                                                  rep.num_contacts, rep.max_penetration,
                                                  integ.getNumStepsTaken()});
    }
    if (p[2] + r * std::hypot(a.x(), a.y()) < -opt.drop_in_depth) {
      res.dropped_in = true;
      break;
    }
    if (rep.touching && speed < opt.rest_velocity) {
      if (rest_since < 0) rest_since = s.getTime();
      if (s.getTime() - rest_since >= opt.rest_duration - 1e-12) {
        res.at_rest = true;
        break;
      }
    } else {
      rest_since = -1;
    }
  }
  res.steps = integ.getNumStepsTaken();
  res.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (res.analytic.exists) {
    res.error = (Eigen::Vector3d(res.x, res.y, res.z) - res.analytic.position).norm();
  }
  std::ostringstream msg;
  msg << EndState(res) << " after " << res.sim_time << " s simulated, " << res.steps
      << " steps; final |v| = " << res.final_speed << " m/s, " << res.num_contacts
      << " contacts";
  res.outcome = res.dropped_in || res.at_rest ? Outcome::Converged(msg.str()) : Outcome::NotConverged(msg.str());
  return res;
}

}  // namespace msk
