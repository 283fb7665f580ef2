#!/usr/bin/python3
"""Which insertion postures unload the elbow and still reach the paper's start?

    /usr/bin/python3 datasets/models/scan_postures.py [--bin build/bin] \
        [--experiment datasets/experiments/paper.json] [--posture PLANE,ELV,ROT,ELBOW ...]

For each posture (plane of elevation and shoulder elevation of the locked
girdle, insertion shoulder_rot and elbow_flexion, all in degrees) this derives
a variant of arm16.json with derive_arm16.py, computes the gravity torque about
shoulder_rot and elbow_flexion at the insertion posture (arm, hand and peg;
the static load the elbow/shoulder muscles must hold), and runs msk-movements
on the variant: "reached" means every movement of the experiment, from the
paper's initial state on, passes the inverse-kinematics checks.

The shipped posture's row is derived through the flags too, so its model
differs from arm16.json by < 1e-8 in a few values (derive_arm16.py says why).

Why this exists: issue 4 asks for the elbow/shoulder muscles to stay near their
minimum during the basic movements; docs/cmc.md §6 reports the scan.
The gravity torques here agree with Simbody's (mobility forces of
Force::Gravity on the C++ Arm) to 1e-3 N·m; the numbers are in docs/cmc.md §6.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import derive_arm16 as derive  # noqa: E402

# The shipped posture first, then the ones that lower the elbow load most
# (elbow near extension; upper arm hanging or slightly behind the trunk).
DEFAULT_POSTURES = [
    (0, 30, -20, 25),
    (0, 0, -20, 20), (0, 0, -20, 30), (0, 0, -40, 25), (0, 0, -60, 25),
    (-90, 20, -20, 15), (-90, 20, -40, 15), (-90, 25, -30, 10), (-90, 25, -30, 15),
    (-90, 30, -30, 15), (-90, 30, -20, 20), (-60, 20, -30, 15),
]


def gravity_torques(spec, q):
    """Gravity torque [N m] about shoulder_rot and elbow_flexion at q [rad]:
    tau_k = sum over bodies distal to joint k of ((c_b - o_k) x m_b g) . axis_k."""
    kin = derive.Kinematics(spec)
    P = kin.poses(q)
    g = spec["gravity"]
    masses = [(b["name"], b["mass"], b["mass_center"]) for b in spec["bodies"]]
    peg = spec["peg"]
    X_peg = P["hand"] * derive.X(peg["rotation_in_body"], peg["origin_in_body"])
    points = [(m, P[name].apply(c), name) for name, m, c in masses]
    points.append((peg["mass"], X_peg.apply(peg["mass_center"]), "hand"))
    out = []
    for joint, distal in (("shoulder", ("humerus", "ulna", "radius", "hand")),
                          ("elbow", ("ulna", "radius", "hand"))):
        j = kin.joint[joint]
        X_j = P[j["parent"]] * derive.X(j["parent_frame_rotation"], j["parent_frame_origin"])
        axis = X_j.rot(j["axis"])
        tau = 0.0
        for m, c, body in points:
            if body in distal:
                tau += derive.dot(derive.cross(derive.sub(c, X_j.t), [m * gi for gi in g]), axis)
        out.append(tau)
    return out


def derive_variant(plane, elv, rot, elbow, out):
    cmd = [sys.executable, os.path.join(HERE, "derive_arm16.py"), "--out", out,
           "--elv-angle-deg=%g" % plane, "--shoulder-elv-deg=%g" % elv,
           "--insertion-deg=%g,%g" % (rot, elbow)]
    subprocess.run(cmd, check=True)


def reach(bin_dir, experiment, model, tmp):
    r = subprocess.run([os.path.join(bin_dir, "msk-movements"), "--model", model, "--experiment", experiment,
                        "--threads", "1", "--out", os.path.join(tmp, "movements.h5")],
                       capture_output=True, text=True)
    if r.returncode == 0:
        return "reached"
    last = (r.stderr.strip().splitlines() or ["exit %d" % r.returncode])[-1]
    # "msk-movements: error: <experiment> on <model>: movement M: why; residuals ..."
    why = last.split(model + ": ", 1)[-1]
    return why.split(" (or the smoothness")[0].split("; target")[0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(REPO, "build", "bin"))
    ap.add_argument("--experiment", default=os.path.join(REPO, "datasets", "experiments", "paper.json"))
    ap.add_argument("--posture", action="append", help="PLANE,ELV,ROT,ELBOW in degrees (repeatable)")
    args = ap.parse_args()
    postures = ([tuple(float(v) for v in p.split(",")) for p in args.posture]
                if args.posture else DEFAULT_POSTURES)
    print("| elv_angle | shoulder_elv | shoulder_rot | elbow | gravity torque shoulder_rot / elbow [N m] | msk-movements |")
    print("| --- | --- | --- | --- | --- | --- |")
    for plane, elv, rot, elbow in postures:
        with tempfile.TemporaryDirectory() as tmp:
            model = os.path.join(tmp, "arm.json")
            derive_variant(plane, elv, rot, elbow, model)
            with open(model) as fh:
                spec = json.load(fh)
            ts = gravity_torques(spec, [math.radians(rot), math.radians(elbow), 0.0, 0.0, 0.0])
            print("| %g | %g | %g | %g | %.2f / %.2f | %s |" % (plane, elv, rot, elbow, ts[0], ts[1],
                                                               reach(args.bin, args.experiment, model, tmp)))
        sys.stdout.flush()


if __name__ == "__main__":
    main()
