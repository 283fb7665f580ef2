// The experiment's /task applied to the model's peg–hole contact (docs/experiments.md §1).
// The model file holds the arm, the peg and hole solids and a contact law; the experiment holds
// the task the arm performs. Both state the friction and the clearance (docs/method.md §1:
// μs 0.15, μd 0.1, μv 0; clearance 0.15 mm), so one of them has to win, and a user who edits
// one must see it take effect or be told why not:
//  * friction: the experiment's /task/friction replaces the model's contact.{static,dynamic,
//    viscous}_friction (the stiffness, dissipation and transition velocity stay the model's);
//  * clearance: the geometry is the model's (its hole and peg radii), so /task/clearance_mm
//    must equal hole.radius − peg.radius to 1 nm; otherwise InputError naming the experiment's
//    /task/clearance_mm and both values (another clearance needs another model file).
// Used by the stages that simulate the peg in contact (msk-trials, msk-sweep).
#pragma once

#include "pipeline/core/experiment.h"
#include "pipeline/model/model_spec.h"

namespace msk {

ModelSpec WithExperimentTask(ModelSpec spec, const Experiment& experiment);

}  // namespace msk
