"""Epson VT6 (VT6-A901S): kinematics, limits and the MJCF of the collision-avoidance scene (Ch. 13).

Chapter 13 runs the DRL collision avoidance of Chapters 9-11 on an Epson VT6 (virtual replica in
V-Rep, mirrored on the real arm). This module mirrors the public API of
:mod:`selfconf.robots.comau_smart3` (``build_mjcf(scene, env)``, :class:`VelocityLoop`, the geom /
site / body names, ``home_qpos``, ``home_ee_position``, ``line_centre``, ``obstacle_path``,
``check_scene``, ``reflected_inertia``), so that :mod:`selfconf.envs.collision_avoidance` can run
the VT6 by swapping its ``robot`` module and passing :func:`scaled_scene` (the Comau's
``ch9.scene`` is out of the VT6's reach and is rejected by :func:`check_scene`).

Kinematics: exactly the standard-DH table ``DH`` (a, alpha, d, theta offset)
----------------------------------------------------------------------------
d1 = 0.412, a1 = 0.100, a2 = 0.420, d4 = 0.400, d6 = 0.080 m: the public DH lengths of the
VT6-A901S (920 mm reach to the wrist centre: a1 + a2 + d4). ``fk(q)`` is the flange pose in the
robot's base frame (the mounting surface, z up, +x forward); in the scene the base stands on a
pedestal, so world = base frame + (0, 0, :data:`PEDESTAL_HEIGHT`). The MJCF chain is built from the
same rows (body i+1 sits at the constant part Rz(offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i) of row i
in body i, whose hinge is its own z axis), so MuJoCo's frames are the DH product to rounding.

Zero pose and signs (the alphas and the j2 offset are ours; the lengths are the public ones).
At q = 0: upper arm vertical, forearm horizontal pointing forward (+x), wrist straight, flange
and tool along +x; the flange is at (0.58, 0, 0.832) m in the base frame. The pitch joints j2,
j3, j5 share one axis direction, -y at q1 = 0, so a positive angle turns the link up / back:

========  ==============  =======================================  ======================
joint     axis (q = 0)    positive direction                       Table 13.1 range, deg
========  ==============  =======================================  ======================
j1        +z              counter-clockwise seen from above        [-170, 170]
j2        -y              upper arm leans back (towards -x)        [-160, 65]
j3        -y              forearm turns up (over the top)          [-51, 190]
j4        +x (forearm)    right-handed about the forearm           [-200, 200]
j5        -y              tool pitches up                          [-125, 125]
j6        +x (tool)       right-handed about the tool              [-360, 360]
========  ==============  =======================================  ======================

This is the convention under which Table 13.1 makes sense for an in-line elbow: j3's 190 deg can
only be "up and over the top" (turning the forearm 190 deg down would pass it through the upper
arm, which it meets at about 90 deg), so -51 deg is the downward fold. Since j2's axis is
parallel to and co-directed with j3's (alpha2 = 0), j2 then reaches 160 deg forward and 65 deg
back (the forward lean that lets the arm reach below its base). This module's first DH rows
(alpha = -pi/2, 0, -pi/2, pi/2, -pi/2, 0 with a -pi/2 offset on j2) had the same lengths and
zero pose but turned j2, j3, j5 about +y, which would give the forearm 190 deg of downward fold;
only the signs of the alphas and of j2's offset changed. NB the Comau model's j2/j3 run the
other way (positive = forward / down): a policy's actions do not transfer joint for joint.

What is real and what is approximated
-------------------------------------
===============================  =============================  =====================================
quantity                         value                          source
===============================  =============================  =====================================
link lengths                     d1 .412, a1 .1, a2 .42,        public DH of the VT6-A901S (real)
                                 d4 .4, d6 .08 m
joint ranges, max speeds,        Table 13.1                     thesis (real)
torque limits                    (50, 50, 50, 12, 12, 7 N m)
joint signs / zero pose          see above                      ours (inferred from the ranges)
tool                             0.12 m along the flange axis   ours: a short spot-welding tip (Sec
                                                                11.4.2); the end-effector p_e
pedestal                         0.35 m                         ours: the arm is "anchored to a
                                                                base" (Sec 13.1); puts the line of
                                                                the thesis' height 0.875 m 0.11 m
                                                                above the shoulder (Comau: 0.18 m)
link masses                      base 18 (controller inside),   ours: Epson gives about 40 kg in all
                                 turret 7, upper arm 6,         for the VT6 with its built-in
                                 forearm 4.5, forearm2 2,       controller; 22 kg move
                                 wrist 1.5, tool 1 kg
link inertias                    from the capsule shapes        ours (MuJoCo computes them)
rotor (reflected) inertia        ARMATURE below                 ours (order of J_m k_r^2)
capsule radii                    turret .09, upper arm .08,     ours, plausible for the VT6's
                                 forearm .075, forearm2 .06,    castings; distance queries only
                                 wrist .055, tool .035, base .12
velocity loop                    as the Comau's                 ours: kv_i = velocity_gain * M_ii(q),
                                                                :class:`VelocityLoop` (imported)
gravity                          compensated (``gravcomp``)      ours. NB with these masses j2's
                                                                gravity torque is 49 N m with the
                                                                arm stretched horizontally, all of
                                                                Table 13.1's 50 N m: with gravity
                                                                compensated, the table's torques
                                                                are the budget for motion
scene                            ``ch13.scene``                 ours: Sec 9.3 scaled to the reach
===============================  =============================  =====================================

As in the Comau model, contacts are disabled (the capsules serve ``mujoco.mj_geomDistance``, the
d_O of (9.9)), joint limits are soft constraints (``solreflimit`` = 0.01 s), the production line
is a visual box and the obstacle and target are mocap bodies. With 50 N m on j1-j3 a large speed
step on the heavy joints is torque-limited: the loop reaches it in a few control steps, not one
(M_11 is 1.7 kg m^2 at home and 3.7 stretched, M_22 3.2, armature included; in the tests a
half-speed step of all joints at once settles within 3 control steps, a full-speed one in 4-7).

Mass bookkeeping: the base's 18 kg sit in the world body (fixed, no dynamic effect) and are
listed for the 40 kg total only; the obstacle sphere's mass (default density) is that of a mocap
body and has no effect either.
"""

from __future__ import annotations

import functools
import math

import mujoco
import numpy as np

from selfconf.config import EnvCfg, SceneCfg, TaskCfg, VT6AreaCfg, VT6SceneCfg
from selfconf.robots.comau_smart3 import VelocityLoop, line_centre, obstacle_path, reflected_inertia

__all__ = [
    "JOINT_NAMES", "JOINT_RANGE_DEG", "JOINT_VMAX_DEG", "TORQUE_LIMIT", "DH", "TOOL_LENGTH",
    "PEDESTAL_HEIGHT", "ARMATURE", "MASS", "RADIUS", "COLLISION_GEOMS", "EE_SITE", "FLANGE_SITE",
    "TARGET_BODY", "TARGET_SITE", "OBSTACLE_BODY", "OBSTACLE_GEOM", "LINE_GEOM", "joint_limits",
    "velocity_limits", "dh_transform", "fk", "dh_frames", "ee_position", "home_qpos",
    "home_ee_position", "line_centre", "obstacle_path", "scaled_scene", "scaled_task",
    "check_scene", "ik_position", "reflected_inertia", "VelocityLoop", "build_mjcf",
    "BODIES", "MAX_REACH", "shoulder_height",
]

JOINT_NAMES = ("j1", "j2", "j3", "j4", "j5", "j6")

#: Table 13.1: position range (deg), velocity limit (deg/s), torque (N m).
JOINT_RANGE_DEG = np.array([[-170.0, 170.0], [-160.0, 65.0], [-51.0, 190.0],
                            [-200.0, 200.0], [-125.0, 125.0], [-360.0, 360.0]])
JOINT_VMAX_DEG = np.array([166.2, 122.2, 118.8, 271.4, 296.8, 293.2])
TORQUE_LIMIT = np.array([50.0, 50.0, 50.0, 12.0, 12.0, 7.0])

#: Standard DH rows (a, alpha, d, theta_offset), m and rad; the signs give the zero pose and the
#: joint directions of the module table (j2, j3, j5 positive = up / back).
DH = np.array([
    [0.100, np.pi / 2, 0.412, 0.0],
    [0.420, 0.0, 0.0, np.pi / 2],
    [0.0, np.pi / 2, 0.0, 0.0],
    [0.0, -np.pi / 2, 0.400, 0.0],
    [0.0, np.pi / 2, 0.0, 0.0],
    [0.0, 0.0, 0.080, 0.0],
])
D1, A1, A2, D4, D6 = 0.412, 0.100, 0.420, 0.400, 0.080  #: the DH lengths, m

# ---------------------------------------------------------------------------------------------
# Ours: tool, pedestal, dynamics, collision geometry (see the module table)
# ---------------------------------------------------------------------------------------------
TOOL_LENGTH = 0.12  #: flange to tool tip (p_e) along the flange z axis, m
PEDESTAL_HEIGHT = 0.35  #: floor to the base mounting surface, m
BASE_TOP = 0.15  #: base frame: top of the (fixed) base casting, m
FOREARM_ROLL_AT = 0.12  #: j4's body along the forearm from the elbow, m (any point on the axis)
#: Reflected rotor inertia J_m k_r^2 per joint, kg m^2.
ARMATURE = np.array([0.5, 0.5, 0.25, 0.03, 0.03, 0.02])
#: Masses, kg: ``base`` is fixed (its controller included), the rest move; 40 kg in all.
MASS = {"base": 18.0, "turret": 7.0, "upper_arm": 6.0, "forearm": 4.5, "forearm2": 2.0,
        "wrist": 1.5, "tool": 1.0}
#: Capsule radii, m.
RADIUS = {"base": 0.12, "turret": 0.09, "upper_arm": 0.08, "forearm": 0.075, "forearm2": 0.06,
          "wrist": 0.055, "tool": 0.035}
JOINT_LIMIT_SOLREF = (0.01, 1.0)  #: stiff joint-limit constraint (timeconst = 2 physics steps)

#: Robot collision geoms (the robot's structure W(q) of (9.3)), base to tool.
COLLISION_GEOMS = ("base_col", "turret_col", "upper_arm_col", "forearm_col", "forearm2_col",
                   "wrist_col", "tool_col")
BODIES = ("turret", "upper_arm", "forearm", "forearm2", "wrist", "tool")  #: body of joint i
EE_SITE = "ee"  #: end-effector (tool tip) site, p_e of (9.4)
FLANGE_SITE = "flange"  #: DH frame 6, the pose ``fk(q)`` (in the world frame)
TARGET_BODY = "target"  #: mocap body carrying the target site
TARGET_SITE = "target"  #: p* of (9.4)
OBSTACLE_BODY = "obstacle"  #: mocap body of the sphere, p_o of (9.4)
OBSTACLE_GEOM = "obstacle"
LINE_GEOM = "production_line"
LINE_THICKNESS = 0.02  #: visual thickness of the production line plate, m (ours)

#: The largest tool-tip distance from the j2 axis: arm, wrist and tool in line, m.
MAX_REACH = A2 + D4 + D6 + TOOL_LENGTH


def joint_limits() -> np.ndarray:
    """Joint ranges, rad, shape (6, 2) as [lower, upper] (Table 13.1)."""
    return np.deg2rad(JOINT_RANGE_DEG)


def velocity_limits() -> np.ndarray:
    """Maximum joint speeds, rad/s, shape (6,) (Table 13.1): the bounds of the action (9.5)."""
    return np.deg2rad(JOINT_VMAX_DEG)


def dh_transform(a: float, alpha: float, d: float, theta: float) -> np.ndarray:
    """Homogeneous transform of one standard-DH row: Rz(theta) Tz(d) Tx(a) Rx(alpha)."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct],
                     [st, ct * ca, -ct * sa, a * st],
                     [0.0, sa, ca, d],
                     [0.0, 0.0, 0.0, 1.0]])


def _check_q(q) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    if q.shape != (6,):
        raise ValueError(f"q must have shape (6,), got {q.shape}")
    return q


def dh_frames(q) -> np.ndarray:
    """The DH frames 0..6 (base .. flange) at ``q`` in the base frame, shape (7, 4, 4)."""
    q = _check_q(q)
    out = np.empty((7, 4, 4))
    out[0] = t = np.eye(4)
    for i, ((a, alpha, d, off), qi) in enumerate(zip(DH, q)):
        t = t @ dh_transform(a, alpha, d, qi + off)
        out[i + 1] = t
    return out


def fk(q) -> np.ndarray:
    """Flange pose (4x4) in the base frame at joint angles ``q`` (rad), by the DH product."""
    q = _check_q(q)
    t = np.eye(4)
    for (a, alpha, d, off), qi in zip(DH, q):
        t = t @ dh_transform(a, alpha, d, qi + off)
    return t


def _base_to_world(p: np.ndarray) -> np.ndarray:
    return p + np.array([0.0, 0.0, PEDESTAL_HEIGHT])


def ee_position(q, tool: float = TOOL_LENGTH) -> np.ndarray:
    """Tool-tip position in the world frame (the ``ee`` site), m: ``tool`` along the flange z."""
    t = fk(q)
    return _base_to_world(t[:3, 3] + tool * t[:3, 2])


def home_qpos() -> np.ndarray:
    """Home position q = 0 (Sec 9.4, 'each joint initialized at 0 rad')."""
    return np.zeros(len(JOINT_NAMES))


def home_ee_position() -> np.ndarray:
    """End-effector position at q = 0 in the world frame, m (closed form)."""
    return np.array([A1 + D4 + D6 + TOOL_LENGTH, 0.0, PEDESTAL_HEIGHT + D1 + A2])


def shoulder_height() -> float:
    """Floor to the j2 axis, m."""
    return PEDESTAL_HEIGHT + D1


# ---------------------------------------------------------------------------------------------
# The scene of Sec 9.3 scaled to the VT6
# ---------------------------------------------------------------------------------------------
def scaled_scene(base: SceneCfg, lengths: VT6SceneCfg) -> SceneCfg:
    """Chapter 9's scene ``base`` with the VT6's ``lengths`` (``ch13.scene``: Sec 9.3 scaled to the
    reach, ours); the obstacle's random motion and its contacts stay ``base``'s."""
    return base.model_copy(update=lengths.model_dump())


def scaled_task(task: TaskCfg, area: VT6AreaCfg) -> TaskCfg:
    """``task`` with Chapter 10's obstacle region (Cases 6-7) replaced by ``area`` (``ch13.area``:
    scaled to :func:`scaled_scene`), for the keys ``task``'s motion uses; the rest is kept."""
    return task.model_copy(update={k: v for k, v in area.model_dump().items() if getattr(task, k) is not None})


def _xyz(p) -> str:
    return "(" + ", ".join(f"{float(x):.4g}" for x in p) + ")"


def _tip_distance_from_shoulder(p: np.ndarray) -> float:
    """Distance of a world point from the nearest point of the j2 axis' circle about j1, m."""
    rho = math.hypot(p[0], p[1])
    return math.hypot(rho - A1, p[2] - shoulder_height())


def check_scene(scene: SceneCfg, tol: float = 0.01, reach_margin: float = 0.05) -> None:
    """Raise ``ValueError`` if the scene contradicts Sec 9.3-9.4 for this arm.

    The fixed target (line centre) must be ``scene.target_distance`` from the home end-effector,
    the obstacle path must lie between the robot and the line, and the whole production line must
    be inside the reach (its corners within :data:`MAX_REACH` - ``reach_margin`` of the shoulder).
    """
    home = home_ee_position()
    d = float(np.linalg.norm(line_centre(scene) - home))
    if abs(d - scene.target_distance) > tol:
        raise ValueError(
            f"scene: the line centre ({scene.line_x}, 0, {scene.line_height}) is {d:.3f} m from the "
            f"home end-effector {_xyz(home)}; Sec 9.4 asks for "
            f"target_distance={scene.target_distance} m (+-{tol}): change line_x or target_distance "
            f"(the Epson VT6 needs its own scene: selfconf.robots.epson_vt6.scaled_scene(ch9.scene, ch13.scene))")
    near_edge = scene.line_x - 0.5 * scene.line_depth
    if not (A1 < scene.path_x < near_edge + scene.obstacle_radius):
        raise ValueError(f"scene: path_x={scene.path_x} is not between the robot and the line "
                         f"(near edge at x={near_edge:.3f} m)")
    for sx in (-0.5, 0.5):
        for sy in (-0.5, 0.5):
            corner = np.array([scene.line_x + sx * scene.line_depth, sy * scene.line_width,
                               scene.line_height])
            r = _tip_distance_from_shoulder(corner)
            if r > MAX_REACH - reach_margin:
                raise ValueError(
                    f"scene: the production line corner {_xyz(corner)} is {r:.3f} m "
                    f"from the shoulder, beyond the VT6's reach {MAX_REACH:.3f} m less a "
                    f"{reach_margin} m margin (Sec 9.3: the line is inside the operative space)")


# ---------------------------------------------------------------------------------------------
# Position inverse kinematics
# ---------------------------------------------------------------------------------------------
def _tip_and_jacobian(q: np.ndarray, tool: float) -> tuple[np.ndarray, np.ndarray]:
    """Tool-tip position (world) and its 3x6 position Jacobian at ``q``."""
    fr = dh_frames(q)
    p = fr[6, :3, 3] + tool * fr[6, :3, 2]
    jac = np.empty((3, 6))
    for i in range(6):
        jac[:, i] = np.cross(fr[i, :3, 2], p - fr[i, :3, 3])
    return _base_to_world(p), jac


def _ik_seeds(target: np.ndarray, q0: np.ndarray) -> list[np.ndarray]:
    """q0, then a fixed set of poses facing the target (elbow up, wrist down / level / up)."""
    yaw = float(np.clip(math.atan2(target[1], target[0]), *np.deg2rad([-170.0, 170.0])))
    seeds = [q0]
    for q2, q3, q5 in ((-0.4, -0.3, -0.9), (-0.8, 0.3, -1.2), (0.0, 0.0, 0.0), (-1.2, 0.9, -1.0),
                       (0.3, 0.5, -1.5), (-0.4, -0.8, 0.5)):
        seeds.append(np.array([yaw, q2, q3, 0.0, q5, 0.0]))
    return seeds


def _dls(target, q, lo, hi, tool, tol, max_iter, damping, max_step):
    """Damped least squares with an active set at the joint limits; returns (q, error)."""
    p, jac = _tip_and_jacobian(q, tool)
    err = float(np.linalg.norm(target - p))
    lam = damping
    eye = np.eye(3)
    for _ in range(max_iter):
        if err < tol:
            break
        e = target - p
        free = np.ones(6, dtype=bool)
        for _ in range(6):  # drop the joints that sit on a limit and would be pushed past it
            jf = jac[:, free]
            dq = np.zeros(6)
            dq[free] = jf.T @ np.linalg.solve(jf @ jf.T + lam ** 2 * eye, e)
            blocked = free & (((q <= lo + 1e-12) & (dq < 0)) | ((q >= hi - 1e-12) & (dq > 0)))
            if not blocked.any():
                break
            free &= ~blocked
        n = float(np.linalg.norm(dq))
        if n > max_step:
            dq *= max_step / n
        q_new = np.clip(q + dq, lo, hi)
        p_new, jac_new = _tip_and_jacobian(q_new, tool)
        err_new = float(np.linalg.norm(target - p_new))
        if err_new < err:
            q, p, jac, err = q_new, p_new, jac_new, err_new
            lam = max(0.5 * lam, 1e-6)
        else:
            lam *= 4.0
            if lam > 1e2:  # no descent direction left inside the limits
                break
    return q, err


def ik_position(target_xyz, q0=None, *, tool: float = TOOL_LENGTH, tol: float = 1e-6,
                max_iter: int = 200, damping: float = 1e-2, max_step: float = 0.3) -> np.ndarray:
    """Joint angles that put the tool tip at ``target_xyz`` (world frame, m), orientation free.

    Damped least squares (Levenberg-Marquardt damping, steps of at most ``max_step`` rad, joints
    held at a limit they would cross) from ``q0`` (default: home), then, if that does not converge,
    from a fixed list of poses facing the target; the first solution within ``tol`` is returned,
    always inside the joint ranges of Table 13.1. Deterministic. ``tool`` = 0 solves for the
    flange. Raises ``ValueError`` if the target is out of reach or no start converges.
    """
    target = np.asarray(target_xyz, dtype=float)
    if target.shape != (3,) or not np.all(np.isfinite(target)):
        raise ValueError(f"target_xyz must be 3 finite numbers, got {target_xyz!r}")
    lim = joint_limits()
    lo, hi = lim[:, 0], lim[:, 1]
    q0 = home_qpos() if q0 is None else _check_q(q0)
    q0 = np.clip(q0, lo, hi)
    reach = A2 + D4 + D6 + tool
    r = _tip_distance_from_shoulder(target)
    if r > reach + tol:
        raise ValueError(f"ik_position: target {_xyz(target)} is {r:.4f} m from the "
                         f"shoulder, beyond the reach {reach:.4f} m (tool {tool} m)")
    best = (np.inf, q0)
    for seed in _ik_seeds(target, q0):
        q, err = _dls(target, seed.copy(), lo, hi, tool, tol, max_iter, damping, max_step)
        if err < tol:
            return q
        if err < best[0]:
            best = (err, q)
    raise ValueError(f"ik_position: target {_xyz(target)} not reached inside the joint "
                     f"ranges (best error {best[0]:.3g} m at q = {np.round(best[1], 3).tolist()})")


# ---------------------------------------------------------------------------------------------
# MJCF
# ---------------------------------------------------------------------------------------------
def _f(*v) -> str:
    """Numbers at full precision (the chain must match the DH product), rounding noise as 0."""
    return " ".join(f"{0.0 if abs(float(x)) < 1e-15 else float(x):.17g}" for x in v)


def _pose_attrs(t: np.ndarray) -> str:
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(t[:3, :3]).ravel())
    return f'pos="{_f(*t[:3, 3])}" quat="{_f(*quat)}"'


def _row_constant(i: int) -> np.ndarray:
    """Row i's transform without the joint angle: Rz(offset) Tz(d) Tx(a) Rx(alpha)."""
    a, alpha, d, off = DH[i]
    return dh_transform(a, alpha, d, off)


def _capsules_at_zero() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Capsule end points at q = 0 in the base frame (x forward, z up), m."""
    elbow = np.array([A1, 0.0, D1 + A2])
    wrist = elbow + np.array([D4, 0.0, 0.0])
    x = np.array([1.0, 0.0, 0.0])
    return {
        "turret": (np.array([0.0, 0.0, BASE_TOP]), np.array([0.0, 0.0, D1])),
        "upper_arm": (np.array([A1, 0.0, D1]), elbow),
        "forearm": (elbow - 0.05 * x, elbow + FOREARM_ROLL_AT * x),
        "forearm2": (elbow + FOREARM_ROLL_AT * x, wrist - 0.06 * x),
        "wrist": (wrist - np.array([0.0, 0.05, 0.0]), wrist + np.array([0.0, 0.05, 0.0])),
        "tool": (wrist + 0.05 * x, wrist + (D6 + TOOL_LENGTH - 0.02) * x),
    }


def _xml(scene: SceneCfg, env: EnvCfg, kv: np.ndarray) -> str:
    # scene.obstacle_contacts: as the Comau model (sphere contype 1, links conaffinity 1)
    arm = ' conaffinity="1"' if scene.obstacle_contacts else ""
    flags = "" if scene.obstacle_contacts else '\n    <flag contact="disable"/>'
    rng = joint_limits()
    vmax = velocity_limits()
    r, m = RADIUS, MASS
    p0, p1 = obstacle_path(scene)
    tgt = line_centre(scene)
    zero = dh_frames(home_qpos())  # frame i-1 at q = 0 is body i's frame at q = 0
    caps = _capsules_at_zero()

    def capsule(i: int, name: str, material: str) -> str:
        inv = np.linalg.inv(zero[i])
        a, b = ((inv @ np.append(p, 1.0))[:3] for p in caps[name])
        return (f'<geom name="{name}_col"{arm} type="capsule" material="{material}" size="{r[name]}" '
                f'mass="{m[name]}" fromto="{_f(*a, *b)}"/>')

    def joint(i: int) -> str:
        return (f'<joint name="{JOINT_NAMES[i]}" axis="0 0 1" range="{_f(*rng[i])}" '
                f'armature="{ARMATURE[i]:.17g}"/>')

    materials = ("robot", "robot", "robot", "robot", "dark", "dark")
    flange = _row_constant(5)
    tip = flange @ np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, TOOL_LENGTH], [0, 0, 0, 1.0]])
    inner = (f'<site name="{FLANGE_SITE}" {_pose_attrs(flange)} size="0.01" rgba="0.8 0.8 0 1"/>\n'
             f'<site name="{EE_SITE}" {_pose_attrs(tip)} size="0.015" rgba="0 0.8 0 1"/>')
    for i in range(5, -1, -1):  # wrap from the tool inwards
        placement = (f'pos="{_f(0, 0, PEDESTAL_HEIGHT)}"' if i == 0
                     else _pose_attrs(_row_constant(i - 1)))
        inner = (f'<body name="{BODIES[i]}" {placement} gravcomp="1">\n'
                 f'{joint(i)}\n{capsule(i, BODIES[i], materials[i])}\n{inner}\n</body>')

    actuators = "\n    ".join(
        f'<velocity name="v{i + 1}" joint="{JOINT_NAMES[i]}" kv="{kv[i]:.17g}" '
        f'ctrlrange="{_f(-vmax[i], vmax[i])}" forcerange="{_f(-TORQUE_LIMIT[i], TORQUE_LIMIT[i])}"/>'
        for i in range(len(JOINT_NAMES)))
    base_top = PEDESTAL_HEIGHT + BASE_TOP
    return f"""<mujoco model="epson_vt6_collision_avoidance">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{env.physics_dt:.17g}" integrator="implicitfast" gravity="0 0 -9.81">{flags}
  </option>
  <default>
    <geom contype="0" conaffinity="0" group="0"/>
    <joint limited="true" damping="0" solreflimit="{_f(*JOINT_LIMIT_SOLREF)}"/>
  </default>
  <visual><global offwidth="640" offheight="480"/></visual>
  <asset>
    <material name="robot" rgba="0.92 0.92 0.9 1"/>
    <material name="dark" rgba="0.25 0.25 0.25 1"/>
    <material name="line" rgba="0.55 0.6 0.65 1"/>
    <material name="obstacle" rgba="0.2 0.4 0.9 0.6"/>
  </asset>
  <worldbody>
    <light name="top" pos="0.3 0 2.5" dir="0 0 -1"/>
    <camera name="overview" pos="1.8 -1.5 1.7" xyaxes="0.64 0.77 0 -0.35 0.29 0.89"/>
    <geom name="floor" type="plane" size="2 2 0.1" rgba="0.9 0.9 0.9 1"/>
    <geom name="{LINE_GEOM}" type="box" material="line"
          pos="{_f(scene.line_x, 0.0, scene.line_height - 0.5 * LINE_THICKNESS)}"
          size="{_f(0.5 * scene.line_depth, 0.5 * scene.line_width, 0.5 * LINE_THICKNESS)}"/>
    <site name="obstacle_path" type="capsule" size="0.006" rgba="0.9 0.1 0.1 1"
          fromto="{_f(*p0, *p1)}"/>
    <body name="{TARGET_BODY}" mocap="true" pos="{_f(*tgt)}">
      <site name="{TARGET_SITE}" type="sphere" size="0.02" rgba="0.05 0.05 0.05 1"/>
    </body>
    <body name="{OBSTACLE_BODY}" mocap="true" pos="{_f(*p0)}">
      <geom name="{OBSTACLE_GEOM}" type="sphere" size="{scene.obstacle_radius:.17g}" material="obstacle"{' contype="1"' if scene.obstacle_contacts else ""}/>
    </body>
    <geom name="base_col"{arm} type="capsule" material="dark" size="{r['base']}"
          fromto="{_f(0, 0, 0, 0, 0, base_top)}"/>
    {inner}
  </worldbody>
  <actuator>
    {actuators}
  </actuator>
</mujoco>
"""


@functools.lru_cache(maxsize=16)
def build_mjcf(scene: SceneCfg, env: EnvCfg) -> str:
    """The MJCF (XML string) of the VT6 in ``scene`` (use :func:`scaled_scene`).

    Velocity actuators: kv_i = ``env.velocity_gain`` * M_ii(q = 0), the schedule of
    :class:`VelocityLoop` at home (which a simulation must keep applying); force ranges are
    :data:`TORQUE_LIMIT`, control ranges the speed limits; timestep ``env.physics_dt``. Raises
    ``ValueError`` if the scene does not fit this arm (see :func:`check_scene`).
    """
    check_scene(scene)
    provisional = _xml(scene, env, np.ones(len(JOINT_NAMES)))
    kv = env.velocity_gain * reflected_inertia(provisional)
    return _xml(scene, env, kv)
