"""MJCF model of the Comau Smart3-S2 and the collision-avoidance scene of Chapter 9 (Sec 9.3).

The thesis ran the arm in V-Rep; the only public geometry is the identified vertical-planar model
of Appendix A (l1 = 0.65, l2 = 0.6576, l3 = 0.34 m, Table A.1). This module builds a 6-DoF
anthropomorphic arm around those lengths, with capsule collision geometry, and the scene of
Figure 9.3 (production line, target, spherical obstacle on a linear path).

Kinematics (q = 0, the thesis' home position: "each joint initialized at 0 rad")
--------------------------------------------------------------------------------
World frame: z up, the robot base on the floor at the origin, the production line in front (+x).
At q = 0 the arm is in the Comau calibration pose: upper arm vertical, forearm horizontal pointing
to +x, wrist straight, tool along +x. The home end-effector (tool tip) is then at
``(a1 + L_FA + L3, 0, H + L1 + e)`` = (1.14, 0, 1.445) m: above the far edge of the production
line and 0.60 m from its centre (the fixed target of Cases 1-2, Sec 9.4), with the obstacle path
passing underneath the forearm.

========  ============  =======================================  ===========================
joint     axis (q = 0)  positive direction                       role
========  ============  =======================================  ===========================
j1        +z (world)    counter-clockwise seen from above         base yaw
j2        +y            upper arm leans forward (towards +x)      shoulder
j3        +y            forearm turns down (towards the line)     elbow
j4        forearm axis  right-handed about the forearm            wrist roll
j5        +y            tool pitches down                         wrist pitch
j6        tool axis     right-handed about the tool               flange roll
========  ============  =======================================  ===========================

What is real and what is approximated
-------------------------------------
===============================  ==========================  ==========================================
quantity                         value                       source
===============================  ==========================  ==========================================
upper arm l1                     0.65 m                      thesis Table A.1 / Appendix A (real)
forearm l2                       0.6576 m = hypot(0.65, 0.10) thesis l2; split as an elbow offset
                                                             e = 0.10 m and a forearm of 0.65 m, the
                                                             DH a3 / d4 of the Smart S2 [S2] (real)
wrist centre -> tool tip l3      0.34 m                      thesis Table A.1 (real)
shoulder offset a1               0.15 m                      DH a1 of the Smart S2 [S2] (real)
shoulder height H                0.695 m above the floor     ours (base + riser; puts the home
                                                             end-effector 0.60 m from the line centre)
lateral offsets d3, d5           0 (S2: 0.147 / -0.037 m)    ours: dropped, as in the planar model
joint ranges j1, j2, j3, j5      +-152.5, +-105, [-215, 65],  Smart S2 controller table [S2] (real);
                                 +-125 deg                   j3's sign is ours: the 280 deg range is
                                                             mapped so that the forearm can turn
                                                             over the top (up/back), as Comau Smart
                                                             arms do, not fold into the upper arm
joint ranges j4, j6              +-180 deg                   ours: the S2 allows +-420 / +-2700 deg
                                                             (multi-turn rolls); one turn covers every
                                                             pose and keeps q (9.4) of order 1
max joint speeds                 160, 115, 200, 430, 360,    [S2] motor speed / gear ratio (real);
                                 300 deg/s                   j6's value is truncated in the source,
                                                             300 deg/s = 24000/80 is our reading
torque limits                    719, 1424, 413, 53.5, 38.9, [S2] k_t * i_max * gear ratio (derived,
                                 83.8 N m                    approximate: continuous vs peak unknown)
link masses                      50, 30, 18, 8, 3, 2 kg      ours, plausible for a ~6 kg payload arm;
                                 (turret .. tool)            forearm and wrist chosen so that
                                                             m2 lc2 + m3 l2 and m3 lc3 are close to
                                                             gamma_5 = 9.21 and gamma_6 = 0.316 kg m
                                                             of Table A.1 (the upper arm's gamma_4
                                                             absorbs the balancing spring: not matched)
link inertias                    from the capsule shapes     ours (MuJoCo computes them from the mass)
rotor (reflected) inertia        ARMATURE below              ours (order of J_m k_r^2)
velocity loop                    MuJoCo ``velocity``          ours: Sec 9.2.2 "near-perfect tracking";
                                 actuators, kv_i = velocity_  the gain is rescheduled every control
                                 gain * M_ii(q)               step (:class:`VelocityLoop`) from the
                                                             reflected inertia M_ii(q) (armature incl.)
gravity                          compensated (``gravcomp``)   ours: so gravity does not bias tracking
collision geometry               7 capsules                  ours; used for distance queries only
===============================  ==========================  ==========================================

[S2]: parameter table of the COMAU Smart S2 in the PRISMA-lab (Naples) controller source
``robot_const.c`` (DH d = 0.9/0/0.147/0.65/-0.037/0.13, a = 0.15/0.65/0.10/0/0/0 m; ranges; gear
ratios 81.869/207.114/60.004/37.152/37.152/80; motor speeds; k_t and i_max), found by search.

Deviations from the thesis' V-Rep scene
---------------------------------------
* Contacts are disabled (``<flag contact="disable"/>``): the capsules serve
  ``mujoco.mj_geomDistance`` (the d_O of (9.9)) only. In V-Rep the obstacle was collidable and the
  physics engine handled the contact reaction; here a collision is the event d_O <= 0 and the arm
  passes through the sphere. Joint limits are constraints (flag ``limit``) and stay enforced:
  soft ones (``solreflimit`` = 0.01 s), so an impact at full speed overshoots by about
  v_max * physics_dt (<= 0.05 rad) for a step and then rests within 0.005 rad of the limit.
* Combined fast motions can need more than the torque limits (j3's 413 N m first, against the
  centrifugal and Coriolis torques of j1/j2 at full speed); the loop then saturates and qdot lags
  the reference, which the observation (9.4) shows.
* The production line is a visual box (not collidable); the obstacle is a mocap body driven
  kinematically by the task.
* The velocity loop tracks a reference within one control step when the torque limits allow it
  (Sec 9.2.2 assumes so); large steps on the heavy joints are torque-limited.

Why the velocity gain is scheduled
----------------------------------
With ``implicitfast`` a velocity actuator is integrated implicitly (unconditionally stable) only
while its force is inside ``forcerange``; a clamped actuator is explicit. A clamped physics step
then changes qdot_i by tau_max dt / M_ii, which overshoots the reference unless
kv_i dt / M_ii < 1; past that the loop chatters between +-tau_max. M_ii(q) of the base joint
varies by a factor of about 6 between a folded and a stretched arm, so a constant kv is either
chattering somewhere or slow elsewhere. kv_i = velocity_gain * M_ii(q) with
velocity_gain * dt < 1 (checked by :class:`~selfconf.config.EnvCfg`) has neither problem: the
tracking error shrinks by 1 / (1 + velocity_gain dt) per unsaturated physics step at every pose.
"""

from __future__ import annotations

import functools
import math

import mujoco
import numpy as np

from selfconf.config import EnvCfg, SceneCfg

# ---------------------------------------------------------------------------------------------
# Geometry, m
# ---------------------------------------------------------------------------------------------
L1 = 0.65  #: upper arm, Table A.1
ELBOW_OFFSET = 0.10  #: forearm axis above the elbow axis at q = 0 ([S2] a3)
FOREARM = 0.65  #: elbow to wrist centre along the forearm axis ([S2] d4)
L2 = math.hypot(FOREARM, ELBOW_OFFSET)  #: 0.6576 m, Table A.1
L3 = 0.34  #: wrist centre to tool tip, Table A.1
SHOULDER_OFFSET = 0.15  #: j1 axis to j2 axis, horizontal ([S2] a1)
SHOULDER_HEIGHT = 0.695  #: floor to j2 axis (ours)
BASE_HEIGHT = 0.30  #: floor to the j1 turret (ours)
WRIST_ROLL_AT = 0.35  #: j4 along the forearm from the elbow (ours; any point on the axis)

JOINT_NAMES = ("j1", "j2", "j3", "j4", "j5", "j6")
#: Joint ranges, deg (see the module table).
JOINT_RANGE_DEG = np.array([[-152.5, 152.5], [-105.0, 105.0], [-215.0, 65.0],
                            [-180.0, 180.0], [-125.0, 125.0], [-180.0, 180.0]])
#: Maximum joint speeds, deg/s ([S2]; j6 read as 24000/80).
JOINT_VMAX_DEG = np.array([160.0, 115.0, 200.0, 430.0, 360.0, 300.0])
#: Joint torque limits, N m: k_t * i_max * gear ratio of [S2].
TORQUE_LIMIT = np.array([0.382 * 23 * 81.869, 0.382 * 18 * 207.114, 0.382 * 18 * 60.004,
                         0.262 * 5.5 * 37.152, 0.262 * 4 * 37.152, 0.262 * 4 * 80.0])
#: Reflected rotor inertia J_m k_r^2 per joint, kg m^2 (ours).
ARMATURE = np.array([2.0, 4.0, 1.0, 0.15, 0.15, 0.1])
#: Link masses, kg (ours; see the module table).
MASS = {"turret": 50.0, "upper_arm": 30.0, "forearm": 18.0, "forearm2": 8.0,
        "wrist": 3.0, "tool": 2.0}
#: Capsule radii, m (ours).
RADIUS = {"base": 0.18, "turret": 0.13, "upper_arm": 0.09, "forearm": 0.08, "forearm2": 0.065,
          "wrist": 0.06, "tool": 0.035}
JOINT_LIMIT_SOLREF = (0.01, 1.0)  #: stiff joint-limit constraint (timeconst = 2 physics steps)

#: Robot collision geoms (the robot's structure W(q) of (9.3)), base to tool.
COLLISION_GEOMS = ("base_col", "turret_col", "upper_arm_col", "forearm_col", "forearm2_col",
                   "wrist_col", "tool_col")
EE_SITE = "ee"  #: end-effector (tool tip) site, p_e of (9.4)
TARGET_BODY = "target"  #: mocap body carrying the target site
TARGET_SITE = "target"  #: p* of (9.4)
OBSTACLE_BODY = "obstacle"  #: mocap body of the sphere, p_o of (9.4)
OBSTACLE_GEOM = "obstacle"
LINE_GEOM = "production_line"
LINE_THICKNESS = 0.02  #: visual thickness of the production line plate, m (ours)


def home_qpos() -> np.ndarray:
    """Home position q = 0 (Sec 9.4, 'each joint initialized at 0 rad')."""
    return np.zeros(len(JOINT_NAMES))


def joint_limits() -> np.ndarray:
    """Joint ranges, rad, shape (6, 2) as [lower, upper]."""
    return np.deg2rad(JOINT_RANGE_DEG)


def velocity_limits() -> np.ndarray:
    """Maximum joint speeds, rad/s, shape (6,): the bounds of the action (9.5)."""
    return np.deg2rad(JOINT_VMAX_DEG)


def home_ee_position() -> np.ndarray:
    """End-effector position at q = 0, m (closed form of the chain below)."""
    return np.array([SHOULDER_OFFSET + FOREARM + L3, 0.0, SHOULDER_HEIGHT + L1 + ELBOW_OFFSET])


def line_centre(scene: SceneCfg) -> np.ndarray:
    """Centre of the production line's top surface, m: the fixed target of Cases 1-2."""
    return np.array([scene.line_x, 0.0, scene.line_height])


def obstacle_path(scene: SceneCfg) -> tuple[np.ndarray, np.ndarray]:
    """End points of the obstacle's linear path (along y, between the robot and the line), m."""
    half = 0.5 * scene.path_length
    return (np.array([scene.path_x, -half, scene.path_z]),
            np.array([scene.path_x, half, scene.path_z]))


def check_scene(scene: SceneCfg, tol: float = 0.01) -> None:
    """Raise ``ValueError`` if the scene contradicts Sec 9.3-9.4 for this arm.

    The fixed target (line centre) must be ``scene.target_distance`` (0.60 m) from the home
    end-effector, and the obstacle path must lie between the robot and the line.
    """
    d = float(np.linalg.norm(line_centre(scene) - home_ee_position()))
    if abs(d - scene.target_distance) > tol:
        raise ValueError(
            f"scene: the line centre ({scene.line_x}, 0, {scene.line_height}) is {d:.3f} m from the "
            f"home end-effector {tuple(np.round(home_ee_position(), 3))}; Sec 9.4 asks for "
            f"target_distance={scene.target_distance} m (+-{tol}): change line_x")
    near_edge = scene.line_x - 0.5 * scene.line_depth
    if not (SHOULDER_OFFSET < scene.path_x < near_edge + scene.obstacle_radius):
        raise ValueError(f"scene: path_x={scene.path_x} is not between the robot and the line "
                         f"(near edge at x={near_edge:.3f} m)")


def _f(*v) -> str:
    return " ".join(f"{float(x):.9g}" for x in v)


def _xml(scene: SceneCfg, env: EnvCfg, kv: np.ndarray) -> str:
    rng = joint_limits()
    vmax = velocity_limits()
    r, m = RADIUS, MASS
    p0, p1 = obstacle_path(scene)
    tgt = line_centre(scene)
    turret_top = SHOULDER_HEIGHT - BASE_HEIGHT
    # scene.obstacle_contacts: the sphere (contype 1) collides with the arm's links (conaffinity 1)
    # only; the links never collide with each other (contype 0), the line and floor with nothing.
    arm = ' conaffinity="1"' if scene.obstacle_contacts else ""
    flags = "" if scene.obstacle_contacts else '\n    <flag contact="disable"/>'

    def joint(i, axis):
        return (f'<joint name="{JOINT_NAMES[i]}" axis="{axis}" range="{_f(*rng[i])}" '
                f'armature="{ARMATURE[i]:.9g}"/>')

    actuators = "\n    ".join(
        f'<velocity name="v{i + 1}" joint="{JOINT_NAMES[i]}" kv="{kv[i]:.9g}" '
        f'ctrlrange="{_f(-vmax[i], vmax[i])}" forcerange="{_f(-TORQUE_LIMIT[i], TORQUE_LIMIT[i])}"/>'
        for i in range(len(JOINT_NAMES)))
    return f"""<mujoco model="comau_smart3_s2_collision_avoidance">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{env.physics_dt:.9g}" integrator="implicitfast" gravity="0 0 -9.81">{flags}
  </option>
  <default>
    <geom contype="0" conaffinity="0" group="0"/>
    <joint limited="true" damping="0" solreflimit="{_f(*JOINT_LIMIT_SOLREF)}"/>
  </default>
  <visual><global offwidth="640" offheight="480"/></visual>
  <asset>
    <material name="robot" rgba="0.95 0.55 0.1 1"/>
    <material name="dark" rgba="0.25 0.25 0.25 1"/>
    <material name="line" rgba="0.55 0.6 0.65 1"/>
    <material name="obstacle" rgba="0.2 0.4 0.9 0.6"/>
  </asset>
  <worldbody>
    <light name="top" pos="0.5 0 3.5" dir="0 0 -1"/>
    <camera name="overview" pos="2.9 -2.4 2.4" xyaxes="0.64 0.77 0 -0.35 0.29 0.89"/>
    <geom name="floor" type="plane" size="3 3 0.1" rgba="0.9 0.9 0.9 1"/>
    <geom name="{LINE_GEOM}" type="box" material="line"
          pos="{_f(scene.line_x, 0.0, scene.line_height - 0.5 * LINE_THICKNESS)}"
          size="{_f(0.5 * scene.line_depth, 0.5 * scene.line_width, 0.5 * LINE_THICKNESS)}"/>
    <site name="obstacle_path" type="capsule" size="0.006" rgba="0.9 0.1 0.1 1"
          fromto="{_f(*p0, *p1)}"/>
    <body name="{TARGET_BODY}" mocap="true" pos="{_f(*tgt)}">
      <site name="{TARGET_SITE}" type="sphere" size="0.03" rgba="0.05 0.05 0.05 1"/>
    </body>
    <body name="{OBSTACLE_BODY}" mocap="true" pos="{_f(*p0)}">
      <geom name="{OBSTACLE_GEOM}" type="sphere" size="{scene.obstacle_radius:.9g}" material="obstacle"{' contype="1"' if scene.obstacle_contacts else ""}/>
    </body>
    <geom name="base_col"{arm} type="capsule" material="dark" size="{r['base']}"
          fromto="{_f(0, 0, 0, 0, 0, BASE_HEIGHT)}"/>
    <body name="turret" pos="{_f(0, 0, BASE_HEIGHT)}" gravcomp="1">
      {joint(0, "0 0 1")}
      <geom name="turret_col"{arm} type="capsule" material="robot" size="{r['turret']}" mass="{m['turret']}"
            fromto="{_f(0, 0, 0, SHOULDER_OFFSET, 0, turret_top)}"/>
      <body name="upper_arm" pos="{_f(SHOULDER_OFFSET, 0, turret_top)}" gravcomp="1">
        {joint(1, "0 1 0")}
        <geom name="upper_arm_col"{arm} type="capsule" material="robot" size="{r['upper_arm']}"
              mass="{m['upper_arm']}" fromto="{_f(0, 0, 0, 0, 0, L1)}"/>
        <body name="forearm" pos="{_f(0, 0, L1)}" gravcomp="1">
          {joint(2, "0 1 0")}
          <geom name="forearm_col"{arm} type="capsule" material="robot" size="{r['forearm']}"
                mass="{m['forearm']}" fromto="{_f(-0.12, 0, ELBOW_OFFSET, WRIST_ROLL_AT, 0, ELBOW_OFFSET)}"/>
          <body name="forearm2" pos="{_f(WRIST_ROLL_AT, 0, ELBOW_OFFSET)}" gravcomp="1">
            {joint(3, "1 0 0")}
            <geom name="forearm2_col"{arm} type="capsule" material="robot" size="{r['forearm2']}"
                  mass="{m['forearm2']}" fromto="{_f(0, 0, 0, FOREARM - WRIST_ROLL_AT - 0.05, 0, 0)}"/>
            <body name="wrist" pos="{_f(FOREARM - WRIST_ROLL_AT, 0, 0)}" gravcomp="1">
              {joint(4, "0 1 0")}
              <geom name="wrist_col"{arm} type="capsule" material="dark" size="{r['wrist']}"
                    mass="{m['wrist']}" fromto="{_f(0, -0.05, 0, 0, 0.05, 0)}"/>
              <body name="tool" gravcomp="1">
                {joint(5, "1 0 0")}
                <geom name="tool_col"{arm} type="capsule" material="dark" size="{r['tool']}"
                      mass="{m['tool']}" fromto="{_f(0.06, 0, 0, L3 - 0.04, 0, 0)}"/>
                <site name="{EE_SITE}" pos="{_f(L3, 0, 0)}" size="0.015" rgba="0 0.8 0 1"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    {actuators}
  </actuator>
</mujoco>
"""


def reflected_inertia(xml: str, qpos: np.ndarray | None = None) -> np.ndarray:
    """Diagonal of the joint-space inertia matrix M(q) (armature included), kg m^2."""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    data.qpos[:] = home_qpos() if qpos is None else qpos
    mujoco.mj_forward(model, data)
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    return np.diag(full).copy()


class VelocityLoop:
    """The low-level velocity loop's gain schedule kv_i = gain * M_ii(q) (see the module notes).

    :meth:`update` writes the gains of the current configuration into the model's velocity
    actuators (``actuator_gainprm[:, 0] = kv``, ``actuator_biasprm[:, 2] = -kv``); it reads the
    joint-space inertia that MuJoCo's last position stage left in ``data.M``, so call it right
    after ``mj_forward`` / ``mj_step1`` / a dm_control ``Physics.step``, once per control step.
    """

    def __init__(self, model: mujoco.MjModel, gain: float):
        n = len(JOINT_NAMES)
        if not (model.nu == model.nv == n and np.array_equal(model.actuator_trnid[:, 0], np.arange(n))
                and np.array_equal(model.jnt_dofadr[:n], np.arange(n))):
            raise ValueError("VelocityLoop expects actuator i on joint i with dof i (build_mjcf's layout)")
        self.model, self.gain = model, float(gain)
        self._diag = (model.M_rowadr + model.M_rownnz - 1).copy()  # CSR rows end on the diagonal
        # Views into the model's own arrays (they live as long as the model): the per-step update
        # writes through them, without building the views again each control step.
        self._gain_kv = model.actuator_gainprm[:, 0]
        self._bias_kv = model.actuator_biasprm[:, 2]

    def update(self, data: mujoco.MjData) -> np.ndarray:
        """Write kv of the current configuration into the actuators; returns kv (a view of
        ``actuator_gainprm[:, 0]``)."""
        np.multiply(data.M[self._diag], self.gain, out=self._gain_kv)
        np.negative(self._gain_kv, out=self._bias_kv)
        return self._gain_kv


@functools.lru_cache(maxsize=16)
def build_mjcf(scene: SceneCfg, env: EnvCfg) -> str:
    """The MJCF (XML string) of the arm in the Sec 9.3 scene.

    Velocity actuators: kv_i = ``env.velocity_gain`` * M_ii(q = 0) (1/s times kg m^2), the
    schedule of :class:`VelocityLoop` at home (which a simulation must keep applying); force ranges are
    :data:`TORQUE_LIMIT`; timestep ``env.physics_dt``. Raises ``ValueError`` if the scene
    contradicts Sec 9.4 (see :func:`check_scene`).
    """
    check_scene(scene)
    provisional = _xml(scene, env, np.ones(len(JOINT_NAMES)))
    kv = env.velocity_gain * reflected_inertia(provisional)
    return _xml(scene, env, kv)
