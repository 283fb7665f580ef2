// The free-peg contact check (the ARIE "bowl", docs/method.md §2 stage 2): a peg
// whose orientation is held fixed and whose position is free (a Translation
// mobilizer) is pushed down onto the hole from a start offset and integrated
// with CPodes (BDF + Newton, docs/design.md §6; order limit 2 because BDF orders
// >= 3 sustain the lightly damped contact vibration; true integrator states at
// every check, no interpolation) until it comes to rest or drops into the hole. Its settled bottom-face centre is compared with the analytic
// three-point-contact position (AnalyticThreePointContact).
// SI units throughout (m, s, rad, N, kg). Frames and angles: peg_hole_geometry.h.
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/outcome.h"
#include "pipeline/model/peg_hole_contact_points.h"
#include "pipeline/model/peg_hole_geometry.h"

namespace msk {

struct ContactCheckOptions {
  double theta_x = 0.30194196;  // fixed orientation, rotation about hole x [rad] (17.3 deg)
  double theta_y = 0.0;         // then about the peg's y [rad]
  double x = 0.0, y = 0.0;      // start position of the bottom-face centre in H [m]
  double start_height = 1e-4;   // start this far above the height of first contact at (x, y)
                                // (if there is none: above lowest rim point at z = 0) [m]
  double peg_mass = 1.0;        // [kg] (solid aluminium peg of the default size: 1.4 kg)
  double push_force = 20.0;     // constant force along -z_H at the bottom-face centre [N]
  double lateral_force_x = 0.0; // constant horizontal force on the peg along x_H [N]
  double lateral_force_y = 0.0; // ... along y_H [N] (friction checks)
  double lateral_ramp_time = 0.1; // the lateral force rises linearly from 0 over this time [s]
  double gravity = 0.0;         // gravitational acceleration along -z_H [m/s^2]
  double accuracy = 1e-4;       // CPodes relative accuracy
  int bdf_order_limit = 2;      // CPodes BDF order limit (1..5; see docs/contact.md §4)
  double max_time = 3.0;        // give up after this simulated time [s]
  double rest_velocity = 1e-6;  // |v| below this ...            [m/s]
  double rest_duration = 0.02;  // ... for this long, in contact, is "at rest" [s]
  double check_interval = 1e-3; // interval of the rest/drop-in checks [s]
  // "Dropped in": the highest point of the peg's bottom rim is this far below
  // the top surface, i.e. the whole bottom face has passed the mouth (in every
  // three-point state the rim crosses z = 0, so this never mistakes one) [m].
  double drop_in_depth = 5e-4;
  bool record_trajectory = false;  // keep one ContactCheckSample per check interval

  void validate() const;  // InputError naming the field ("contact_check/<name>")
};

struct ContactCheckSample {
  double t = 0;                     // [s]
  double x = 0, y = 0, z = 0;       // bottom-face centre in H [m]
  double speed = 0;                 // [m/s]
  int num_contacts = 0;
  double max_penetration = 0;       // [m]
  long steps = 0;                   // integrator steps taken so far
};

struct ContactCheckResult {
  // Converged: the peg came to rest or dropped in (which one: at_rest, dropped_in);
  // NoConvergence: max_time ran out first. The message says which, when and at what speed.
  Outcome outcome;
  double x = 0, y = 0, z = 0;        // final bottom-face centre in H [m]
  double max_penetration = 0;        // largest contact depth over the run (impact peak) [m]
  double settled_penetration = 0;    // largest contact depth at the end [m]
  double final_speed = 0;            // |v| at the end [m/s]
  int num_contacts = 0;              // active contacts at the end
  std::vector<ContactPoint> final_contacts;
  bool dropped_in = false;
  bool at_rest = false;
  double sim_time = 0;               // simulated time [s]
  double wall_time = 0;              // [s]
  long steps = 0;                    // integrator steps taken
  ThreePointState analytic;          // for comparison (analytic.exists false: drops in)
  double error = 0;                  // |final - analytic position| when analytic.exists [m]
  std::vector<ContactCheckSample> trajectory;  // when options.record_trajectory
};

// Throws InputError for bad options/geometry/params, NumericalError if the
// integrator fails.
ContactCheckResult RunContactCheck(const PegHoleGeometry& geometry,
                                   const ContactParameters& params,
                                   const ContactCheckOptions& options);

// "at-rest" | "dropped-in" | "timeout".
const char* EndState(const ContactCheckResult& r);

}  // namespace msk
