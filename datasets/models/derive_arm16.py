#!/usr/bin/python3
"""Derive datasets/models/arm16.json from the reference OpenSim data.

    /usr/bin/python3 datasets/models/derive_arm16.py \
        [--reference datasets/reference/mobl_arms_16muscle_subset.json] \
        [--out datasets/models/arm16.json]

Pure Python (no numpy) so it runs on a bare Debian python3. Every
simplification of the source model made here is listed in docs/model.md; the
short form is in the "derivation" section of the output. The script is
deterministic: the same reference gives the same bytes.

What it does:
  * folds the locked shoulder girdle (r_z, the clavicle/scapula couplings at
    shoulder_elv = 30 deg, elv_angle = 0) into fixed ground poses of thorax,
    clavicle, scapula and the shoulder joint frame (humphant1);
  * keeps humerus, ulna, radius, hand as moving bodies (mass properties
    verbatim), proximal_row as a massless frame of the coupled wrist;
  * converts CoordinateLimitForce units (deg, N*m/deg) to SI;
  * rewrites muscle paths: MovingPathPoints kept moving (functions verbatim),
    ConditionalPathPoints handled per docs/model.md, ellipsoids -> cylinders or
    spheres, tori -> rings (a tendon through a hole), at most one wrap per
    segment, each cylinder with a fixed winding sense chosen at a reference
    pose from the source's quadrant;
  * places the peg in the hand and the hole in the world so that a chosen
    insertion posture holds the peg upright 30 mm deep in the hole.
"""
import argparse
import hashlib
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
# The repository's copy of the reference (identical to shared/reference/...).
DEFAULT_REF = os.path.join(REPO, "datasets", "reference", "mobl_arms_16muscle_subset.json")

# ----------------------------------------------------------------- choices
LOCKED = {"r_z": 0.17453293, "elv_angle": 0.0, "shoulder_elv": 0.52359878}
DOF_NAMES = ["shoulder_rot", "elbow_flexion", "pro_sup", "deviation", "flexion"]
# Posture used to fix each cylinder's winding sense from its source quadrant.
Q_REF = [0.0, math.radians(90.0), 0.0, 0.0, 0.0]
# Insertion posture: the peg is upright, its bottom face 30 mm below the
# hole's top surface, centred. The hole frame is built from it.
Q_INSERT = [math.radians(-20.0), math.radians(25.0), 0.0, 0.0, 0.0]
INSERT_DEPTH = 0.030
# Peg: a 37.5 mm radius cylinder held in the palm. Grasp point (on the peg
# axis) in the hand frame; the bottom face is PEG_BELOW below it.
PEG = {"radius": 0.0375, "length": 0.110, "mass": 0.10}
GRASP_IN_HAND = [0.0, -0.070, -0.045]
PEG_BELOW = 0.080
HOLE = {"radius": 0.03765, "depth": 0.080, "top_outer_radius": 0.150}
CONTACT = {"stiffness": 1.0e11, "dissipation": 2.0, "static_friction": 0.15,
           "dynamic_friction": 0.10, "viscous_friction": 0.0, "transition_velocity": 1.0e-3}

# Wrap assignment: muscle -> list of (segment index (0-based, between point i
# and i+1 of the rewritten point list), wrap object name). Anything in the
# source not listed here is dropped (docs/model.md says why).
WRAP_ASSIGNMENT = {
    "SUBSC": [(0, "SUBSCAP")],
    "TMIN": [(0, "INFSP_and_TMIN_hum_head")],
    "BIClong": [(1, "BIClong"), (2, "BIClong"), (3, "BIClong"), (7, "Elbow_BIC_BRD")],
    "BRA": [(0, "Elbow_BIC_BRD")],
    "TRIlong": [(0, "TRIlonghh"), (3, "TRI")],
    "TRIlat": [(3, "TRI")],
    "TRImed": [(3, "TRI")],
    "SUP": [(1, "SUP")],
    "PT": [(0, "Elbow_PT_ECRL")],
    "PQ": [(0, "PQ2")],
    "ECRL": [(0, "Elbow_PT_ECRL")],
    "ECRB": [],
    "ECU": [],
    "FCR": [(0, "Elbow_PT_ECRL")],
    "FCU": [(0, "Elbow_PT_ECRL")],
    "PL": [(0, "Elbow_PT_ECRL"), (1, "PL")],
}
# Tori (the wrist's retinacula) are rings on the segment that ends at the given
# source point: the tendon runs through the hole, radius outer - inner, and
# bends over its rim only where its straight line would pass outside
# (muscle_path.h WrapRing; docs/model.md §4). They were via points at the
# torus centre, which held ECRL's and ECU's tendons at the centre of an 8 and
# a 3 mm hole (flexion moment arms 40-50 % above the source, issue 11).
TORUS_RING = {"ECRL": ("ECRL", "ECRL-P4"), "ECRB": ("ECRB", "ECRB-P4"), "ECU": ("ECU", "ECU-P6"),
             "FCR": ("FCR", "FCR-P3"), "FCU": ("FCU", "FCU-P4")}
# Ellipsoid -> cylinder when longest/middle semi-axis >= this, else sphere.
ELONGATION_FOR_CYLINDER = 1.3
# Exceptions to that rule. Elbow_PT_ECRL (long axis through both epicondyles,
# where PT, ECRL, FCR, FCU and PL originate) stays an ellipsoid: the geodesic
# wrap of pipeline/model/wrap_ellipsoid.h (issue 11; the 25.1 mm sphere it had
# been left PT, ECRL, FCR, FCU and PL 2-15 mm short below 40 deg of elbow
# flexion). BIClong (25 x 20 x 20 mm over the humeral head, quadrant -y)
# stays an ellipsoid too: its 21.5 mm sphere took the shorter great circle,
# which switched sides where the segment passed through the centre (a 1.9 mm
# jump of the shoulder-rotation moment arm at 86.6 deg); the ellipsoid's side
# rule keeps the -y side. TRIlong's origin entered the TRIlonghh cylinder in
# external rotation, so that one is a sphere.
ELLIPSOID_AS = {"Elbow_PT_ECRL": "ellipsoid", "BIClong": "ellipsoid", "TRIlonghh": "sphere"}
# Cylinder wraps without a fixed winding sense ("sense": 0, the shorter side,
# only where the segment cuts the cylinder: OpenSim's quadrant "all"). A fixed
# sense carries the path round when the line P-S crosses the axis *between*
# P and S (C1 there) but must jump where it crosses it *beyond* an end, because
# the winding angle of the straight segment passes through 0 there: PQ's line
# does that at 65 deg of pronation (PQ-P2 sits 0.2 mm outside PQ2, the axis
# beyond it), which forced a 270 deg wrap and made l jump by 40 mm. PQ's
# segment never cuts PQ2 within the pro_sup range, so the source's rule is C1.
SHORTER_SIDE = {("PQ", "PQ2")}
MUSCLE_ORDER = ["SUBSC", "TMIN", "BIClong", "BRA", "TRIlong", "TRIlat", "TRImed", "SUP", "PT",
                "PQ", "ECRL", "ECRB", "ECU", "FCR", "FCU", "PL"]


# ----------------------------------------------------------------- 3-vector/matrix helpers
def add(a, b): return [a[i] + b[i] for i in range(3)]
def sub(a, b): return [a[i] - b[i] for i in range(3)]
def scale(a, s): return [x * s for x in a]
def dot(a, b): return sum(a[i] * b[i] for i in range(3))
def cross(a, b): return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
def norm(a): return math.sqrt(dot(a, a))
def unit(a): n = norm(a); return [x / n for x in a]
def matmul(A, B): return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
def matvec(A, v): return [sum(A[i][k] * v[k] for k in range(3)) for i in range(3)]
def transpose(A): return [[A[j][i] for j in range(3)] for i in range(3)]
def eye(): return [[1.0 if i == j else 0.0 for j in range(3)] for i in range(3)]
def col(A, j): return [A[i][j] for i in range(3)]


def axis_angle(axis, angle):
    """Rotation matrix of `angle` [rad] about `axis` (normalised here)."""
    k = unit(axis)
    c, s, v = math.cos(angle), math.sin(angle), 1.0 - math.cos(angle)
    x, y, z = k
    return [[c + x * x * v, x * y * v - z * s, x * z * v + y * s],
            [y * x * v + z * s, c + y * y * v, y * z * v - x * s],
            [z * x * v - y * s, z * y * v + x * s, c + z * z * v]]


def body_xyz(angles):
    """Body-fixed X-Y-Z Euler angles -> R = Rx(a) Ry(b) Rz(c)."""
    return matmul(matmul(axis_angle([1, 0, 0], angles[0]), axis_angle([0, 1, 0], angles[1])),
                  axis_angle([0, 0, 1], angles[2]))


class X:
    """Rigid transform: p_parent = R p_child + t."""
    def __init__(self, R=None, t=None):
        self.R = R if R is not None else eye()
        self.t = t if t is not None else [0.0, 0.0, 0.0]
    def __mul__(self, o): return X(matmul(self.R, o.R), add(matvec(self.R, o.t), self.t))
    def apply(self, p): return add(matvec(self.R, p), self.t)
    def rot(self, v): return matvec(self.R, v)
    def inv(self):
        Rt = transpose(self.R)
        return X(Rt, scale(matvec(Rt, self.t), -1.0))


# ----------------------------------------------------------------- OpenSim functions
def simm_spline(xs, ys):
    """OpenSim SimmSpline (Forsythe-Malcolm-Moler cubic, divided-difference
    end conditions). Returns f(x) -> (value, d1, d2); linear extrapolation
    with the end slopes outside [x0, xn]."""
    n = len(xs)
    if n == 2:
        s = (ys[1] - ys[0]) / (xs[1] - xs[0])
        return lambda x: (ys[0] + s * (x - xs[0]), s, 0.0)
    b, c, d = [0.0] * n, [0.0] * n, [0.0] * n
    nm1 = n - 1
    d[0] = xs[1] - xs[0]
    c[1] = (ys[1] - ys[0]) / d[0]
    for i in range(1, nm1):
        d[i] = xs[i + 1] - xs[i]
        b[i] = 2.0 * (d[i - 1] + d[i])
        c[i + 1] = (ys[i + 1] - ys[i]) / d[i]
        c[i] = c[i + 1] - c[i]
    b[0] = -d[0]
    b[nm1] = -d[n - 2]
    c[0] = c[nm1] = 0.0
    if n > 3:
        c[0] = c[2] / (xs[3] - xs[1]) - c[1] / (xs[2] - xs[0])
        c[nm1] = c[n - 2] / (xs[nm1] - xs[n - 3]) - c[n - 3] / (xs[n - 2] - xs[n - 4])
        c[0] = c[0] * d[0] * d[0] / (xs[3] - xs[0])
        c[nm1] = -c[nm1] * d[n - 2] * d[n - 2] / (xs[nm1] - xs[n - 4])
    for i in range(1, n):
        t = d[i - 1] / b[i - 1]
        b[i] -= t * d[i - 1]
        c[i] -= t * c[i - 1]
    c[nm1] /= b[nm1]
    for j in range(nm1):
        i = n - 2 - j
        c[i] = (c[i] - d[i] * c[i + 1]) / b[i]
    b[nm1] = (ys[nm1] - ys[n - 2]) / d[n - 2] + d[n - 2] * (c[n - 2] + 2.0 * c[nm1])
    for i in range(nm1):
        b[i] = (ys[i + 1] - ys[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i])
        d[i] = (c[i + 1] - c[i]) / d[i]
        c[i] = 3.0 * c[i]
    c[nm1] = 3.0 * c[nm1]
    d[nm1] = d[n - 2]

    def f(x):
        if x < xs[0]:
            return ys[0] + b[0] * (x - xs[0]), b[0], 0.0
        if x > xs[nm1]:
            return ys[nm1] + b[nm1] * (x - xs[nm1]), b[nm1], 0.0
        i = 0
        while i < nm1 - 1 and x > xs[i + 1]:
            i += 1
        h = x - xs[i]
        return (ys[i] + h * (b[i] + h * (c[i] + h * d[i])), b[i] + h * (2 * c[i] + 3 * h * d[i]),
                2 * c[i] + 6 * h * d[i])
    return f


# The source's function types of a MovingPathPoint, as the model schema names them.
MOVING_FUNCTION_TYPE = {"SimmSpline": "simm_spline", "PiecewiseLinearFunction": "piecewise_linear"}
# A piecewise-linear function's inner knots are rounded over +-5 deg (C1): BIClong's
# y(pro_sup) has a kink at 0 that would make its pro_sup moment arm step by
# 1.1-1.3 mm (docs/model.md section 4); the rounding leaves the chords by <= 0.04 mm.
KNOT_ROUNDING = round(math.radians(5.0), 9)


def eval_rounded(fn, rounding, x):
    """eval_function, with a piecewise-linear function's inner knots rounded
    over +-rounding by the parabola tangent to both chords (as
    pipeline/model/coordinate_function.h)."""
    if fn["type"] == "PiecewiseLinearFunction" and rounding > 0:
        xs, ys = fn["x"], fn["y"]
        for i in range(1, len(xs) - 1):
            if abs(x - xs[i]) < rounding:
                s1 = (ys[i] - ys[i - 1]) / (xs[i] - xs[i - 1])
                s2 = (ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i])
                e = x - xs[i] + rounding
                return ys[i] + s1 * (x - xs[i]) + (s2 - s1) * e * e / (4 * rounding)
    return eval_function(fn, x)


def eval_function(fn, x):
    t = fn["type"]
    if t == "Constant":
        return fn["value"]
    if t == "LinearFunction":
        return fn["coefficients"][0] * x + fn["coefficients"][1]
    if t == "SimmSpline":
        return simm_spline(fn["x"], fn["y"])(x)[0]
    if t == "PiecewiseLinearFunction":
        xs, ys = fn["x"], fn["y"]
        if x <= xs[0]:
            i = 0
        elif x >= xs[-1]:
            i = len(xs) - 2
        else:
            i = max(k for k in range(len(xs) - 1) if xs[k] <= x)
        return ys[i] + (ys[i + 1] - ys[i]) * (x - xs[i]) / (xs[i + 1] - xs[i])
    raise ValueError("unsupported function " + t)


# ----------------------------------------------------------------- source model
def custom_joint_transform(joint, coord_values):
    """X_parent_child of an OpenSim CustomJoint at the given coordinate values."""
    R = eye()
    t = [0.0, 0.0, 0.0]
    for st in joint["spatial_transform"]:
        arg = coord_values[st["coordinates"][0]] if st["coordinates"] else 0.0
        val = eval_function(st["function"], arg)
        if st["transform_axis"].startswith("rotation"):
            if val != 0.0:
                R = matmul(R, axis_angle(st["axis"], val))
        else:
            t = add(t, scale(unit(st["axis"]), val))
    po, co = joint["parent_offset_frame"], joint["child_offset_frame"]
    assert po["orientation"] == [0, 0, 0] and co["orientation"] == [0, 0, 0]
    X_PF = X(eye(), list(po["translation"]))
    X_CM = X(eye(), list(co["translation"]))
    return X_PF * X(R, t) * X_CM.inv()


def girdle_coordinates(ref):
    vals = {}
    for name, c in ref["coordinates"].items():
        vals[name] = c["default_value"]
    vals.update(LOCKED)
    for con in ref["coordinate_coupler_constraints"]:
        ind = con["independent_coordinate_names"][0]
        vals[con["dependent_coordinate_name"]] = eval_function(con["coupled_coordinates_function"], vals[ind]) * con["scale_factor"]
    return vals


def fixed_poses(ref):
    """Ground poses of every body proximal to the humerus, and of humphant1."""
    vals = girdle_coordinates(ref)
    joints = {j["child_body"]: j for j in ref["joints"]}
    poses = {"ground": X()}
    for body in ["thorax", "clavicle", "clavphant", "scapula", "scapphant", "humphant", "humphant1"]:
        j = joints[body]
        poses[body] = poses[j["parent_body"]] * custom_joint_transform(j, vals)
    return poses, vals


# ----------------------------------------------------------------- reduced-model kinematics
class Kinematics:
    """Forward kinematics of the reduced model (mirrors pipeline/model/arm)."""
    def __init__(self, spec):
        self.spec = spec
        self.joint = {j["name"]: j for j in spec["joints"]}
        self.wrist = spec["wrist"]
        self.dev_coupling = simm_spline(self.wrist["hand_deviation_coupling"]["x"],
                                        self.wrist["hand_deviation_coupling"]["y"])

    def poses(self, q):
        P = {}
        for name in self.spec["fixed_frames"]:
            f = self.spec["fixed_frames"][name]
            P[name] = X(f["rotation"], f["origin"])
        P["ground"] = X()
        for j, qi in zip(["shoulder", "elbow", "radioulnar"], q[:3]):
            jj = self.joint[j]
            X_PF = X(jj["parent_frame_rotation"], jj["parent_frame_origin"])
            P[jj["child"]] = P[jj["parent"]] * X_PF * X(axis_angle(jj["axis"], qi))
        w = self.wrist
        dev, flex = q[3], q[4]
        X_rf = X(eye(), w["origin_in_radius"])
        R1 = axis_angle(w["radiocarpal_deviation_axis"], dev)
        R3 = axis_angle(w["radiocarpal_flexion_axis"], w["radiocarpal_flexion_ratio"] * flex)
        P["proximal_row"] = P["radius"] * X_rf * X(matmul(R1, R3))
        Rb1 = axis_angle(w["hand_deviation_axis"], self.dev_coupling(dev)[0])
        Rb2 = axis_angle(w["hand_flexion_axis"], w["hand_flexion_ratio"] * flex)
        P["hand"] = P["proximal_row"] * X(eye(), w["hand_origin_in_proximal_row"]) * X(matmul(Rb1, Rb2))
        return P


def limit_force_si(ref, coord):
    lig = next(f for f in ref["coordinate_limit_forces"] if f["name"] == coord + "_ligaments")
    dmp = next(f for f in ref["coordinate_limit_forces"] if f["name"] == coord + "_damping")
    d2r = math.pi / 180.0
    return {
        "lower_limit": lig["lower_limit"] * d2r,
        "upper_limit": lig["upper_limit"] * d2r,
        "lower_stiffness": lig["lower_stiffness"] / d2r,
        "upper_stiffness": lig["upper_stiffness"] / d2r,
        "transition": lig["transition"] * d2r,
        "damping": dmp["damping"] / d2r,
    }


def inertia_list(b):
    i = b["inertia"]
    return [i["xx"], i["yy"], i["zz"], i["xy"], i["xz"], i["yz"]]


# ----------------------------------------------------------------- wraps
def ellipsoid_to_primitive(w):
    """Ellipsoid -> cylinder along its longest semi-axis (radius: geometric
    mean of the two others) when elongated, else sphere (geometric mean);
    the ones ELLIPSOID_AS keeps stay ellipsoids (frame and semi-axes verbatim)."""
    dims = w["dimensions"]
    order = sorted(range(3), key=lambda k: dims[k])  # small, middle, long
    small, mid, long_ = order
    R_e = body_xyz(w["xyz_body_rotation"])
    if ELLIPSOID_AS.get(w["name"]) == "ellipsoid":
        return "ellipsoid", R_e, (dims[0] * dims[1] * dims[2]) ** (1.0 / 3.0)
    as_cylinder = dims[long_] >= ELONGATION_FOR_CYLINDER * dims[mid]
    as_cylinder = {"sphere": False, "cylinder": True}.get(ELLIPSOID_AS.get(w["name"]), as_cylinder)
    if as_cylinder:
        # Cylinder frame: z along the long axis, x along the smallest.
        ez = col(R_e, long_)
        ex = col(R_e, small)
        ey = cross(ez, ex)
        R_c = [[ex[i], ey[i], ez[i]] for i in range(3)]
        radius = math.sqrt(dims[small] * dims[mid])
        return "cylinder", R_c, radius
    return "sphere", R_e, (dims[0] * dims[1] * dims[2]) ** (1.0 / 3.0)


def quadrant_direction(quadrant, R_src_in_body):
    """Unit vector (body frame) of an OpenSim quadrant such as 'x' or '-y'."""
    if quadrant == "all":
        return None
    sign = -1.0 if quadrant.startswith("-") else 1.0
    k = "xyz".index(quadrant[-1])
    return scale(col(R_src_in_body, k), sign)


def winding_sense(p_body, s_body, X_bc, radius, quad_dir_body):
    """+1 if the path p->s passes counter-clockwise about the cylinder's +z
    (centre on the path's left), -1 otherwise; from the quadrant, or for
    'all' the side the straight line already passes on."""
    inv = X_bc.inv()
    p, s = inv.apply(p_body), inv.apply(s_body)
    D = [s[0] - p[0], s[1] - p[1]]
    if quad_dir_body is not None:
        e = inv.rot(quad_dir_body)
        e2 = [e[0], e[1]]
        ne = math.hypot(*e2)
        if ne > 0.5:
            e2 = [e2[0] / ne, e2[1] / ne]
            # Path passes on the +e side: centre lies at -e from the path.
            c = D[0] * (-e2[1]) - D[1] * (-e2[0])
            return 1 if c > 0 else -1
    # Shorter side at the reference pose: the side of the centre (origin).
    c = D[0] * (0 - p[1]) - D[1] * (0 - p[0])
    return 1 if c > 0 else -1


# ----------------------------------------------------------------- main derivation
def derive(ref_path):
    with open(ref_path, "rb") as fh:
        raw = fh.read()
    ref = json.loads(raw)
    poses, girdle = fixed_poses(ref)
    bodies = {b["name"]: b for b in ref["bodies"]}
    joints = {j["name"]: j for j in ref["joints"]}
    coords = ref["coordinates"]

    spec = {
        "schema": "msk.model",
        "schema_version": 1,
        "name": "arm16",
        "description": "16-muscle 5-DoF arm reduced from MoBL-ARMS (docs/model.md)",
        "source": {
            "reference": os.path.basename(ref_path),
            "reference_sha256": hashlib.sha256(raw).hexdigest(),
            "osim": ref["source"]["repo"] + ":" + ref["source"]["path"] + "@" + ref["source"]["commit"],
            "derived_by": "datasets/models/derive_arm16.py",
        },
        "gravity": list(ref["source"]["gravity"]),
        "locked_coordinates": {k: girdle[k] for k in sorted(girdle)
                               if k not in DOF_NAMES and not k.startswith("wrist_hand")},
    }
    spec["fixed_frames"] = {
        name: {"origin": poses[name].t, "rotation": poses[name].R}
        for name in ["thorax", "clavicle", "scapula"]
    }
    spec["bodies"] = [
        {"name": n, "mass": bodies[n]["mass"], "mass_center": bodies[n]["mass_center"],
         "inertia": inertia_list(bodies[n])}
        for n in ["humerus", "ulna", "radius", "hand"]
    ]
    X_hp1 = poses["humphant1"]
    sh = joints["shoulder2"]["spatial_transform"][0]
    el = joints["elbow"]
    ru = joints["radioulnar"]
    spec["joints"] = [
        {"name": "shoulder", "coordinate": "shoulder_rot", "parent": "ground", "child": "humerus",
         "parent_frame_origin": X_hp1.t, "parent_frame_rotation": X_hp1.R, "axis": unit(sh["axis"])},
        {"name": "elbow", "coordinate": "elbow_flexion", "parent": "humerus", "child": "ulna",
         "parent_frame_origin": el["parent_offset_frame"]["translation"], "parent_frame_rotation": eye(),
         "axis": unit(el["spatial_transform"][0]["axis"])},
        {"name": "radioulnar", "coordinate": "pro_sup", "parent": "ulna", "child": "radius",
         "parent_frame_origin": ru["parent_offset_frame"]["translation"], "parent_frame_rotation": eye(),
         "axis": unit(ru["spatial_transform"][0]["axis"])},
    ]
    rc = joints["radiocarpal"]
    wh = joints["wrist_hand"]
    wh_r1 = next(c for c in ref["coordinate_coupler_constraints"] if c["dependent_coordinate_name"] == "wrist_hand_r1")
    wh_r3 = next(c for c in ref["coordinate_coupler_constraints"] if c["dependent_coordinate_name"] == "wrist_hand_r3")
    rc_dev, rc_flex = rc["spatial_transform"][0], rc["spatial_transform"][2]
    assert rc_dev["coordinates"] == ["deviation"] and rc_flex["coordinates"] == ["flexion"]
    # radiocarpal deviation spline is the identity (collinear knots) and the
    # flexion spline / wrist_hand_r3 coupling are 2-knot lines: ratios.
    f_rc_dev = simm_spline(rc_dev["function"]["x"], rc_dev["function"]["y"])
    assert all(abs(f_rc_dev(x)[0] - x) < 1e-12 for x in [-0.17, 0.0, 0.2, 0.43])
    rc_ratio = (rc_flex["function"]["y"][1] - rc_flex["function"]["y"][0]) / (rc_flex["function"]["x"][1] - rc_flex["function"]["x"][0])
    f3 = wh_r3["coupled_coordinates_function"]
    wh_ratio = (f3["y"][1] - f3["y"][0]) / (f3["x"][1] - f3["x"][0])
    spec["wrist"] = {
        "parent": "radius",
        "origin_in_radius": rc["parent_offset_frame"]["translation"],
        "radiocarpal_deviation_axis": unit(rc_dev["axis"]),
        "radiocarpal_flexion_axis": unit(rc_flex["axis"]),
        "radiocarpal_flexion_ratio": rc_ratio,
        "hand_origin_in_proximal_row": wh["parent_offset_frame"]["translation"],
        "hand_deviation_axis": unit(wh["spatial_transform"][0]["axis"]),
        "hand_deviation_coupling": {"x": wh_r1["coupled_coordinates_function"]["x"],
                                    "y": wh_r1["coupled_coordinates_function"]["y"]},
        "hand_flexion_axis": unit(wh["spatial_transform"][1]["axis"]),
        "hand_flexion_ratio": wh_ratio,
    }
    spec["coordinates"] = []
    for name, q0 in zip(DOF_NAMES, Q_INSERT):
        c = coords[name]
        spec["coordinates"].append({"name": name, "range": c["range"], "default_value": q0,
                                    "limit_force": limit_force_si(ref, name)})

    kin = Kinematics(spec)
    P_ref = kin.poses(Q_REF)

    # ------------------------------------------------------------ wrap surfaces
    wraps_src = {w["name"]: w for w in ref["wrap_objects"]}
    used = sorted({name for lst in WRAP_ASSIGNMENT.values() for _, name in lst} |
                  {tor for tor, _ in TORUS_RING.values()})
    surfaces = {}
    for name in used:
        w = wraps_src[name]
        R_src = body_xyz(w["xyz_body_rotation"])
        if w["type"] == "WrapCylinder":
            kind, R, radius = "cylinder", R_src, w["radius"]
        elif w["type"] == "WrapEllipsoid":
            kind, R, radius = ellipsoid_to_primitive(w)
        elif w["type"] == "WrapTorus":
            kind, R, radius = "torus", R_src, w["outer_radius"]
        else:
            raise ValueError(name + ": unexpected wrap type " + w["type"])
        surfaces[name] = {"kind": kind, "body": w["body"], "origin": w["translation"], "rotation": R,
                          "radius": radius, "source_type": w["type"], "quadrant": w["quadrant"],
                          "quad_dir": quadrant_direction(w["quadrant"], R_src)}
        if kind == "ellipsoid":
            surfaces[name]["semi_axes"] = list(w["dimensions"])
        if kind == "torus":
            surfaces[name]["tube_radius"] = w["inner_radius"]

    # ------------------------------------------------------------ muscles
    muscles_src = {m["name"]: m for m in ref["muscles"]}
    muscles = []
    for mname in MUSCLE_ORDER:
        m = muscles_src[mname]
        pts = []
        ring_wraps = []
        for p in m["path_points"]:
            if mname in TORUS_RING and p["name"] == TORUS_RING[mname][1]:
                ring_wraps.append((len(pts) - 1, TORUS_RING[mname][0]))
            if p["type"] == "ConditionalPathPoint" and mname == "BRA":
                continue  # replaced by the Elbow_BIC_BRD cylinder
            if p["type"] == "MovingPathPoint":
                # Kept moving (issue 11): x, y, z in the body as the source's functions of
                # their coordinate; "location" is their value at 0 (the loader checks it).
                coords = {p[k + "_coordinate"] for k in "xyz"}
                assert len(coords) == 1, (mname, p["name"], coords)
                name = p["name"] if p["name"] != "default" else mname + "-P9"
                functions = []
                for k in "xyz":
                    fn = p[k + "_location"]
                    f = {"type": MOVING_FUNCTION_TYPE[fn["type"]], "x": list(fn["x"]), "y": list(fn["y"])}
                    if fn["type"] == "PiecewiseLinearFunction" and len(fn["x"]) > 2:
                        f["knot_rounding"] = KNOT_ROUNDING
                    functions.append(f)
                loc = [eval_rounded(p[k + "_location"], f.get("knot_rounding", 0.0), 0.0)
                       for k, f in zip("xyz", functions)]
                pts.append({"name": name, "body": p["body"], "location": loc,
                            "moving": {"coordinate": coords.pop(), "functions": functions}})
                continue
            pts.append({"name": p["name"], "body": p["body"], "location": p["location"]})
        wraps = []
        for seg, sname in sorted(WRAP_ASSIGNMENT[mname] + ring_wraps):
            s = surfaces[sname]
            assert 0 <= seg < len(pts) - 1, (mname, seg)
            entry = {"segment": seg, "surface": sname}
            if s["kind"] == "cylinder" and (mname, sname) in SHORTER_SIDE:
                entry["sense"] = 0
            elif s["kind"] == "cylinder":
                # Winding from the quadrant at the reference posture, in the
                # surface body's frame.
                Xb = P_ref[s["body"]]
                a = P_ref[pts[seg]["body"]].apply(pts[seg]["location"])
                b = P_ref[pts[seg + 1]["body"]].apply(pts[seg + 1]["location"])
                a_b, b_b = Xb.inv().apply(a), Xb.inv().apply(b)
                entry["sense"] = winding_sense(a_b, b_b, X(s["rotation"], s["origin"]), s["radius"], s["quad_dir"])
            wraps.append(entry)
        muscles.append({
            "name": mname,
            "max_isometric_force": m["max_isometric_force"],
            "optimal_fiber_length": m["optimal_fiber_length"],
            "tendon_slack_length": m["tendon_slack_length"],
            "pennation_angle_at_optimal": m["pennation_angle_at_optimal"],
            "max_contraction_velocity": 10.0,
            "path": pts,
            "wraps": wraps,
        })
    spec["wrap_surfaces"] = []
    for n in used:
        entry = {"name": n, "type": surfaces[n]["kind"], "body": surfaces[n]["body"], "origin": surfaces[n]["origin"],
                 "rotation": surfaces[n]["rotation"], "radius": surfaces[n]["radius"]}
        if "tube_radius" in surfaces[n]:
            entry["tube_radius"] = surfaces[n]["tube_radius"]
        if "semi_axes" in surfaces[n]:
            entry["semi_axes"] = surfaces[n]["semi_axes"]
            # The side rule of the geodesic wrap (wrap_ellipsoid.h): the source quadrant, in
            # the ellipsoid's own frame (its frame is the source's, verbatim).
            entry["quadrant"] = surfaces[n]["quadrant"]
        entry["source"] = surfaces[n]["source_type"] + " quadrant " + surfaces[n]["quadrant"]
        spec["wrap_surfaces"].append(entry)
    spec["muscle_defaults"] = {"activation_time_constant": 0.015, "deactivation_time_constant": 0.050,
                               "minimum_activation": 0.01}
    spec["muscles"] = muscles

    # ------------------------------------------------------------ peg and hole
    P_ins = kin.poses(Q_INSERT)
    X_h = P_ins["hand"]
    up_G = [0.0, 1.0, 0.0]
    # Hole x: horizontal projection of the wrist flexion axis at the insertion
    # posture, so rotations about hole-x are mostly wrist flexion.
    flex_axis_G = P_ins["proximal_row"].rot(spec["wrist"]["hand_flexion_axis"])
    hx = unit(sub(flex_axis_G, scale(up_G, dot(flex_axis_G, up_G))))
    hy = cross(up_G, hx)
    R_GH = [[hx[i], hy[i], up_G[i]] for i in range(3)]
    grasp_G = X_h.apply(GRASP_IN_HAND)
    bottom_G = sub(grasp_G, scale(up_G, PEG_BELOW))
    hole_origin_G = add(bottom_G, scale(up_G, INSERT_DEPTH))
    # Peg frame in the hand: origin at the bottom-face centre, z up the axis;
    # orientation equal to the hole frame's at the insertion posture.
    X_hand_peg = X_h.inv() * X(R_GH, bottom_G)
    r, L, m = PEG["radius"], PEG["length"], PEG["mass"]
    spec["peg"] = {
        "body": "hand", "radius": r, "length": L, "mass": m,
        "origin_in_body": X_hand_peg.t, "rotation_in_body": X_hand_peg.R,
        # Solid cylinder about its centroid, peg frame axes.
        "mass_center": [0.0, 0.0, L / 2],
        "inertia": [m * (3 * r * r + L * L) / 12, m * (3 * r * r + L * L) / 12, m * r * r / 2, 0.0, 0.0, 0.0],
    }
    spec["hole"] = dict(HOLE)
    spec["hole"].update({"origin_in_ground": hole_origin_G, "rotation_in_ground": R_GH})
    spec["contact"] = dict(CONTACT)
    spec["initial_state"] = {
        "comment": "paper's initial state (METHOD.md §6), peg bottom-face centre in the hole frame",
        "position": [-0.0229, 0.0358, 0.0227],
        "orientation": [math.radians(17.3), math.radians(0.3), 0.0],
    }
    spec["insertion_posture"] = Q_INSERT
    spec["derivation"] = [
        "shoulder girdle locked: r_z=%s, shoulder_elv=%s, elv_angle=%s; thorax, clavicle, scapula fixed to ground"
        % tuple(("%g deg" % round(math.degrees(LOCKED[k]), 6)) if LOCKED[k] else "0"
                for k in ("r_z", "shoulder_elv", "elv_angle")),
        "proximal_row is a massless frame of the coupled wrist mobilizer (2 dof)",
        "MovingPathPoints kept moving (their functions of pro_sup verbatim)",
        "BRA ConditionalPathPoints replaced by the Elbow_BIC_BRD cylinder; PT-P4 kept unconditionally",
        "ellipsoids -> cylinders (elongated) or spheres, except Elbow_PT_ECRL (geodesic ellipsoid wrap); tori -> rings (the tendon passes through the hole, radius outer - inner, and bends over its rim)",
        "at most one wrap per path segment; cylinders infinite with fixed winding sense",
        "Schutte1993 muscles -> Thelen 2003 with OpenSim 4 defaults",
    ]
    return spec


def round_floats(o, nd=12):
    if isinstance(o, float):
        r = round(o, nd)
        return 0.0 if r == 0 else r
    if isinstance(o, list):
        return [round_floats(x, nd) for x in o]
    if isinstance(o, dict):
        return {k: round_floats(v, nd) for k, v in o.items()}
    return o


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--reference", default=DEFAULT_REF)
    ap.add_argument("--out", default=os.path.join(HERE, "arm16.json"))
    # Other postures, for studies such as datasets/models/scan_postures.py
    # (docs/cmc.md §6). Only the call without these flags gives the shipped
    # arm16.json byte for byte: a flag's degrees go through math.radians, which
    # differs from the stored literals by < 1e-8 rad even for the default values.
    ap.add_argument("--shoulder-elv-deg", type=float, help="locked shoulder elevation (default 30)")
    ap.add_argument("--elv-angle-deg", type=float, help="locked plane of elevation (default 0)")
    ap.add_argument("--insertion-deg", metavar="ROT,ELBOW",
                    help="insertion posture shoulder_rot,elbow_flexion; write --insertion-deg=-20,25 "
                         "(with '=': the value starts with '-')")
    args = ap.parse_args()
    if args.insertion_deg is not None:
        try:
            rot, elbow = (float(v) for v in args.insertion_deg.split(","))
        except ValueError:
            ap.error("--insertion-deg: expected two numbers ROT,ELBOW in degrees, got %r" % args.insertion_deg)
    if args.shoulder_elv_deg is not None:
        LOCKED["shoulder_elv"] = math.radians(args.shoulder_elv_deg)
    if args.elv_angle_deg is not None:
        LOCKED["elv_angle"] = math.radians(args.elv_angle_deg)
    if args.insertion_deg is not None:
        Q_INSERT[0], Q_INSERT[1] = math.radians(rot), math.radians(elbow)
    spec = round_floats(derive(args.reference))
    with open(args.out, "w") as fh:
        json.dump(spec, fh, indent=1)
        fh.write("\n")


if __name__ == "__main__":
    main()
