"""The Epson VT6 model (Chapter 13): DH kinematics, Table 13.1 limits, velocity loop, scene, IK."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from conftest import repo_params, with_
from selfconf.robots import epson_vt6 as robot

P = repo_params()
# the VT6 scene; the action bound widest (each joint's speed limit), so that the tests reach every speed
SCENE, ENV = robot.scaled_scene(P.ch9.scene, P.ch13.scene), with_(P.ch9.env, action_bound="speed_limits")
N_SUB = int(round(ENV.control_dt / ENV.physics_dt))
LIFT = np.array([0.0, 0.0, robot.PEDESTAL_HEIGHT])  # base frame -> world frame

#: Table 13.1, typed from the thesis: range (deg), speed (deg/s), torque (N m).
TABLE_13_1 = [((-170, 170), 166.2, 50), ((-160, 65), 122.2, 50), ((-51, 190), 118.8, 50),
              ((-200, 200), 271.4, 12), ((-125, 125), 296.8, 12), ((-360, 360), 293.2, 7)]


@pytest.fixture(scope="module")
def model():
    return mujoco.MjModel.from_xml_string(robot.build_mjcf(SCENE, ENV))


def _random_q(n, seed=0):
    lim = robot.joint_limits()
    return np.random.default_rng(seed).uniform(lim[:, 0], lim[:, 1], size=(n, 6))


def _obstacle_distances(model, d, p_o):
    obs = model.geom(robot.OBSTACLE_GEOM).id
    d.mocap_pos[model.body_mocapid[model.body(robot.OBSTACLE_BODY).id]] = p_o
    mujoco.mj_kinematics(model, d)
    return min(mujoco.mj_geomDistance(model, d, model.geom(g).id, obs, 10.0, None)
               for g in robot.COLLISION_GEOMS)


# -- kinematics -----------------------------------------------------------------------------------
def test_zero_pose_upper_arm_vertical_forearm_forward():
    fr = robot.dh_frames(np.zeros(6))
    np.testing.assert_allclose(fr[1, :3, 3], [0.1, 0, 0.412], atol=1e-12)  # shoulder
    np.testing.assert_allclose(fr[2, :3, 3], [0.1, 0, 0.832], atol=1e-12)  # elbow straight above
    np.testing.assert_allclose(fr[4, :3, 3], [0.5, 0, 0.832], atol=1e-12)  # wrist centre in front
    np.testing.assert_allclose(fr[6, :3, 3], [0.58, 0, 0.832], atol=1e-12)  # flange
    np.testing.assert_allclose(fr[6, :3, 2], [1, 0, 0], atol=1e-12)  # tool along +x
    np.testing.assert_allclose(robot.ee_position(np.zeros(6)), robot.home_ee_position(), atol=1e-12)


@pytest.mark.parametrize("joint, up", [(1, False), (2, True), (4, True)])
def test_positive_pitch_turns_up_or_back(joint, up):
    """j2 > 0 leans back, j3 > 0 lifts the forearm (over the top at 190 deg), j5 > 0 lifts the tool."""
    q = np.zeros(6)
    q[joint] = 0.3
    p = robot.ee_position(q)
    p0 = robot.home_ee_position()
    assert p[2] > p0[2] if up else p[0] < p0[0] - 0.05
    # the ranges of Table 13.1 read in this convention: j3 at +180 deg folds the forearm back
    # over the top, horizontal towards -x; j3 at -51 deg points it 51 deg below horizontal
    q = np.zeros(6)
    q[2] = np.pi
    np.testing.assert_allclose(robot.dh_frames(q)[4, :3, 3], [0.1 - 0.4, 0, 0.832], atol=1e-12)
    q[2] = np.deg2rad(-51)
    z = robot.dh_frames(q)[3, :3, 2]  # forearm axis
    assert np.degrees(np.arcsin(-z[2])) == pytest.approx(51.0)


def test_mujoco_frames_equal_the_dh_product(model):
    d = mujoco.MjData(model)
    flange, ee = model.site(robot.FLANGE_SITE).id, model.site(robot.EE_SITE).id
    bodies = [model.body(b).id for b in robot.BODIES]
    for q in _random_q(300):
        d.qpos[:] = q
        mujoco.mj_kinematics(model, d)
        fr = robot.dh_frames(q)
        np.testing.assert_allclose(fr[6], robot.fk(q), atol=1e-15)
        np.testing.assert_allclose(d.site_xpos[flange], fr[6, :3, 3] + LIFT, atol=1e-9)
        np.testing.assert_allclose(d.site_xmat[flange].reshape(3, 3), fr[6, :3, :3], atol=1e-9)
        np.testing.assert_allclose(d.site_xpos[ee], robot.ee_position(q), atol=1e-9)
        for i, b in enumerate(bodies):  # body of joint i+1: at DH frame i, turned by q_{i+1} about z_i
            np.testing.assert_allclose(d.xpos[b], fr[i, :3, 3] + LIFT, atol=1e-9)
            np.testing.assert_allclose(d.xmat[b].reshape(3, 3)[:, 2], fr[i, :3, 2], atol=1e-9)
            rz = np.array([[np.cos(q[i]), -np.sin(q[i]), 0], [np.sin(q[i]), np.cos(q[i]), 0], [0, 0, 1]])
            np.testing.assert_allclose(d.xmat[b].reshape(3, 3), fr[i, :3, :3] @ rz, atol=1e-9)
            np.testing.assert_allclose(d.xaxis[i], fr[i, :3, 2], atol=1e-9)


# -- limits and model ------------------------------------------------------------------------------
def test_limits_equal_table_13_1(model):
    rng = np.deg2rad([t[0] for t in TABLE_13_1])
    vmax = np.deg2rad([t[1] for t in TABLE_13_1])
    tau = np.array([t[2] for t in TABLE_13_1], dtype=float)
    np.testing.assert_allclose(robot.joint_limits(), rng, rtol=1e-15)
    np.testing.assert_allclose(robot.velocity_limits(), vmax, rtol=1e-15)
    np.testing.assert_array_equal(robot.TORQUE_LIMIT, tau)
    assert [model.joint(i).name for i in range(6)] == list(robot.JOINT_NAMES)
    assert all(model.jnt_type[i] == mujoco.mjtJoint.mjJNT_HINGE for i in range(6))
    assert model.jnt_limited.all()
    np.testing.assert_allclose(model.jnt_range, rng, rtol=1e-12)
    np.testing.assert_allclose(model.actuator_ctrlrange, np.c_[-vmax, vmax], rtol=1e-12)
    np.testing.assert_allclose(model.actuator_forcerange, np.c_[-tau, tau], rtol=1e-12)
    assert model.actuator_ctrllimited.all() and model.actuator_forcelimited.all()


def test_model_options_masses_and_gains(model):
    assert model.opt.timestep == ENV.physics_dt
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    assert not model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_LIMIT
    assert sum(robot.MASS.values()) == pytest.approx(40.0)  # Epson: about 40 kg
    for b in robot.BODIES:
        assert model.body_mass[model.body(b).id] == pytest.approx(robot.MASS[b])
        assert model.body_gravcomp[model.body(b).id] == 1.0
    np.testing.assert_allclose(model.dof_armature, robot.ARMATURE)
    kv = model.actuator_gainprm[:, 0]
    np.testing.assert_allclose(kv, ENV.velocity_gain * robot.reflected_inertia(robot.build_mjcf(SCENE, ENV)))
    np.testing.assert_allclose(model.actuator_biasprm[:, 2], -kv)
    assert robot.build_mjcf(SCENE, ENV) is robot.build_mjcf(robot.scaled_scene(P.ch9.scene, P.ch13.scene), with_(ENV))  # cached


def test_home_pose_inside_limits():
    lim = robot.joint_limits()
    q = robot.home_qpos()
    assert np.all(lim[:, 0] < q) and np.all(q < lim[:, 1])


# -- velocity loop ---------------------------------------------------------------------------------
POSES = [np.zeros(6), np.array([0.6, -0.8, 0.4, 0.3, 0.8, -0.2]),
         np.array([-1.2, -1.5, -0.5, -1.0, -0.5, 1.0]), np.array([2.0, 0.5, 1.5, 2.0, 1.2, 0.0])]


@pytest.mark.parametrize("q0", POSES)
def test_velocity_loop_tracks_a_step_within_a_few_control_steps(model, q0):
    """Half-speed steps on all joints at once: within 5 % after 3 control steps (0.15 s), then held;
    a quarter-speed step within 2. The 50 N m of j1-j3 limit the acceleration, not the loop."""
    rng = np.random.default_rng(3)
    d = mujoco.MjData(model)
    d.qpos[:] = q0
    mujoco.mj_forward(model, d)
    loop = robot.VelocityLoop(model, ENV.velocity_gain)
    for frac, k in ((0.5, 3), (0.0, 3), (-0.25, 2)):
        ref = frac * robot.velocity_limits() * rng.choice([-1.0, 1.0], 6)
        step = np.abs(ref - d.qvel)
        d.ctrl[:] = ref
        for i in range(k + 2):
            loop.update(d)
            mujoco.mj_step(model, d, N_SUB)
            mujoco.mj_forward(model, d)
            if i >= k - 1:
                assert np.all(np.abs(d.qvel - ref) <= 0.05 * step + 1e-3), (i, d.qvel, ref)


def test_gravity_does_not_bias_a_held_pose(model):
    q0 = np.array([0.3, -1.4, -0.3, 0.0, -0.6, 0.0])  # arm stretched forward
    d = mujoco.MjData(model)
    d.qpos[:] = q0
    mujoco.mj_forward(model, d)
    mujoco.mj_step(model, d, 200)  # 1 s at ctrl = 0
    np.testing.assert_allclose(d.qpos, q0, atol=1e-4)


def test_joint_limits_hold_under_a_reference_past_them(model):
    lim = robot.joint_limits()
    loop = robot.VelocityLoop(model, ENV.velocity_gain)
    transient = 0.06  # rad: v_max * physics_dt <= 0.026 plus the constraint's softness
    for sign in (1.0, -1.0):
        d = mujoco.MjData(model)
        d.qpos[:] = np.clip(0.5 * sign * np.ones(6), lim[:, 0], lim[:, 1])
        mujoco.mj_forward(model, d)
        d.ctrl[:] = sign * robot.velocity_limits()
        for _ in range(50):  # 2.5 s at full speed: every joint reaches its limit
            loop.update(d)
            for _ in range(N_SUB):
                mujoco.mj_step(model, d)
                assert np.all(d.qpos >= lim[:, 0] - transient) and np.all(d.qpos <= lim[:, 1] + transient)
            mujoco.mj_forward(model, d)
        np.testing.assert_allclose(d.qpos, lim[:, 1] if sign > 0 else lim[:, 0], atol=0.005)


# -- collision geometry ----------------------------------------------------------------------------
def _dh_skeleton(q, n=12):
    """Points on the DH segments (d along z_{i-1}, then a along x_i) and the tool, world frame."""
    fr = robot.dh_frames(q)
    pts = []
    for i, (a, _, dd, _) in enumerate(robot.DH):
        o, z = fr[i, :3, 3], fr[i, :3, 2]
        mid = o + dd * z
        pts += [o + s * (mid - o) for s in np.linspace(0, 1, n)]
        pts += [mid + s * (fr[i + 1, :3, 3] - mid) for s in np.linspace(0, 1, n)]
    tip = fr[6, :3, 3] + robot.TOOL_LENGTH * fr[6, :3, 2]
    pts += [fr[6, :3, 3] + s * (tip - fr[6, :3, 3]) for s in np.linspace(0, 1, n)]
    return np.array(pts) + LIFT


def test_collision_capsules_cover_the_links(model):
    d = mujoco.MjData(model)
    geoms = [model.geom(g).id for g in robot.COLLISION_GEOMS]
    assert all(model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE for g in geoms)
    radii = model.geom_size[geoms, 0]
    assert np.all((radii >= 0.03) & (radii <= 0.12))
    for q in _random_q(50, seed=1):
        d.qpos[:] = q
        mujoco.mj_kinematics(model, d)
        axis = d.geom_xmat[geoms].reshape(-1, 3, 3)[:, :, 2]
        a = d.geom_xpos[geoms] - axis * model.geom_size[geoms, 1:2]
        b = d.geom_xpos[geoms] + axis * model.geom_size[geoms, 1:2]
        for p in _dh_skeleton(q):
            t = np.clip(np.einsum("gk,gk->g", p - a, b - a) / np.einsum("gk,gk->g", b - a, b - a), 0, 1)
            gap = np.linalg.norm(p - (a + t[:, None] * (b - a)), axis=1) - radii
            assert gap.min() < -0.01, (q, p)  # at least 1 cm inside some capsule


# -- scene -----------------------------------------------------------------------------------------
def _line_grid(nx=3, ny=7):
    xs = SCENE.line_x + 0.5 * SCENE.line_depth * np.linspace(-1, 1, nx)
    ys = 0.5 * SCENE.line_width * np.linspace(-1, 1, ny)
    return [np.array([x, y, SCENE.line_height]) for x in xs for y in ys]


def test_scene_geometry(model):
    d = mujoco.MjData(model)
    mujoco.mj_forward(model, d)
    p_e, p_t = d.site_xpos[model.site(robot.EE_SITE).id], d.site_xpos[model.site(robot.TARGET_SITE).id]
    np.testing.assert_allclose(p_e, robot.home_ee_position(), atol=1e-9)
    np.testing.assert_allclose(p_t, robot.line_centre(SCENE))
    assert np.linalg.norm(p_e - p_t) == pytest.approx(SCENE.target_distance, abs=0.01)
    line = model.geom(robot.LINE_GEOM)
    assert d.geom_xpos[line.id][2] + line.size[2] == pytest.approx(SCENE.line_height)
    np.testing.assert_allclose(2 * line.size[:2], [SCENE.line_depth, SCENE.line_width])
    assert 0.12 <= SCENE.obstacle_radius <= 0.15
    p0, p1 = robot.obstacle_path(SCENE)
    assert p1[1] - p0[1] == pytest.approx(SCENE.path_length)
    assert robot.A1 < SCENE.path_x < SCENE.line_x - 0.5 * SCENE.line_depth  # between robot and line


def test_scenes_that_do_not_fit_the_vt6_are_rejected():
    with pytest.raises(ValueError, match="target_distance"):
        robot.build_mjcf(P.ch9.scene, ENV)  # the Comau's scene
    with pytest.raises(ValueError, match="target_distance"):
        robot.check_scene(SCENE.model_copy(update={"line_x": 0.7}))
    with pytest.raises(ValueError, match="between the robot and the line"):
        robot.check_scene(SCENE.model_copy(update={"path_x": 0.05}))
    with pytest.raises(ValueError, match="reach"):
        robot.check_scene(SCENE.model_copy(update={"line_width": 2.25}))


def test_whole_line_is_reachable_by_ik():
    """Sec 9.3: the line is inside the operative space; IK from home, FK of the result hits it."""
    lim = robot.joint_limits()
    for p in _line_grid(3, 9):
        q = robot.ik_position(p, robot.home_qpos())
        assert np.all(q >= lim[:, 0]) and np.all(q <= lim[:, 1])
        assert np.linalg.norm(robot.ee_position(q) - p) < 1e-4
        np.testing.assert_array_equal(q, robot.ik_position(p, robot.home_qpos()))  # deterministic


def test_ik_flange_option_and_unreachable_targets():
    q_ref = np.array([0.4, -0.6, 0.3, 0.5, -0.7, 0.2])
    p = robot.fk(q_ref)[:3, 3] + LIFT
    q = robot.ik_position(p, np.zeros(6), tool=0.0)
    np.testing.assert_allclose(robot.fk(q)[:3, 3] + LIFT, p, atol=1e-6)
    with pytest.raises(ValueError, match="beyond the reach"):
        robot.ik_position([1.3, 0.0, 0.9], np.zeros(6))
    shoulder = np.array([robot.A1, 0.0, robot.shoulder_height()])  # j3 >= -51 deg: cannot fold there
    with pytest.raises(ValueError, match="not reached"):
        robot.ik_position(shoulder, np.zeros(6))
    with pytest.raises(ValueError, match="3 finite"):
        robot.ik_position([0.5, np.nan, 1.0], np.zeros(6))


def test_path_obstructs_reaching_and_home_is_clear(model):
    d = mujoco.MjData(model)
    p0, p1 = robot.obstacle_path(SCENE)
    s = np.linspace(0.0, 1.0, 46)
    d.qpos[:] = robot.home_qpos()
    assert min(_obstacle_distances(model, d, p0 + t * (p1 - p0)) for t in s) > 0.03
    for target in (robot.line_centre(SCENE), np.array([SCENE.line_x, 0.35, SCENE.line_height])):
        d.qpos[:] = robot.ik_position(target, robot.home_qpos())
        dist = [_obstacle_distances(model, d, p0 + t * (p1 - p0)) for t in s]
        assert min(dist) <= 0.0 and max(dist) > 0.1


# -- the Chapter 9 environment with the VT6 swapped in ---------------------------------------------
@pytest.mark.parametrize("case", ["case1", "case4", "case7"])
def test_collision_env_runs_with_the_vt6(monkeypatch, case):
    from selfconf.envs import collision_avoidance as ca

    monkeypatch.setattr(ca, "robot", robot)
    env = ca.make_env(robot.scaled_task({**P.ch9.cases, **P.ch10.cases}[case], P.ch13.area), SCENE, ENV, P.ch9.reward, seed=0)
    ts = env.reset()
    np.testing.assert_allclose(ts.observation["p_e"], robot.home_ee_position(), atol=1e-9)
    rng = np.random.default_rng(0)
    spec = env.action_spec()
    for _ in range(5):
        ts = env.step(rng.uniform(spec.minimum, spec.maximum))
    assert np.all(np.isfinite(ts.observation["q"])) and np.isfinite(ts.reward)
    assert env.task.last_info["d_obstacle"] < ca.DISTANCE_CAP
