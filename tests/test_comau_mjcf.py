"""The Comau Smart3-S2 MJCF and the Sec 9.3 scene: joints, velocity loop, limits, geometry."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from conftest import repo_params
from selfconf.robots import comau_smart3 as robot

P = repo_params()
SCENE, ENV = P.ch9.scene, P.ch9.env
N_SUB = int(round(ENV.control_dt / ENV.physics_dt))


@pytest.fixture(scope="module")
def model():
    return mujoco.MjModel.from_xml_string(robot.build_mjcf(SCENE, ENV))


def _data(model, q=None):
    d = mujoco.MjData(model)
    if q is not None:
        d.qpos[:] = q
    mujoco.mj_forward(model, d)
    return d


def _id(model, kind, name):
    i = mujoco.mj_name2id(model, kind, name)
    assert i >= 0, name
    return i


def ik(model, target, q0, iters=300, damping=1e-2):
    """Damped least squares on the tool-tip position, inside the joint ranges."""
    d = mujoco.MjData(model)
    lim = robot.joint_limits()
    site = _id(model, mujoco.mjtObj.mjOBJ_SITE, robot.EE_SITE)
    jac = np.zeros((3, model.nv))
    q = np.array(q0, dtype=float)
    for _ in range(iters):
        d.qpos[:] = q
        mujoco.mj_kinematics(model, d)
        mujoco.mj_comPos(model, d)
        err = target - d.site_xpos[site]
        if np.linalg.norm(err) < 1e-4:
            break
        mujoco.mj_jacSite(model, d, jac, None, site)
        dq = jac.T @ np.linalg.solve(jac @ jac.T + damping ** 2 * np.eye(3), err)
        q = np.clip(q + dq, lim[:, 0], lim[:, 1])
    d.qpos[:] = q
    mujoco.mj_forward(model, d)
    return q, float(np.linalg.norm(target - d.site_xpos[site])), d


def test_compiles_with_six_revolute_joints_in_range(model):
    assert model.njnt == 6 and model.nu == 6 and model.nv == 6
    assert all(model.jnt_type[i] == mujoco.mjtJoint.mjJNT_HINGE for i in range(6))
    assert [model.joint(i).name for i in range(6)] == list(robot.JOINT_NAMES)
    np.testing.assert_allclose(model.jnt_range, robot.joint_limits())
    assert model.jnt_limited.all()
    np.testing.assert_allclose(model.actuator_ctrlrange[:, 1], robot.velocity_limits())
    np.testing.assert_allclose(model.actuator_forcerange[:, 1], robot.TORQUE_LIMIT)
    assert model.opt.timestep == ENV.physics_dt
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    assert not model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_LIMIT
    for g in robot.COLLISION_GEOMS:
        assert model.geom_type[_id(model, mujoco.mjtObj.mjOBJ_GEOM, g)] == mujoco.mjtGeom.mjGEOM_CAPSULE
    assert np.all(np.diff(robot.joint_limits(), axis=1) > 0)
    np.testing.assert_array_equal(robot.home_qpos(), np.zeros(6))


def test_kv_is_gain_times_reflected_inertia(model):
    kv = model.actuator_gainprm[:, 0]
    np.testing.assert_allclose(kv, ENV.velocity_gain * robot.reflected_inertia(robot.build_mjcf(SCENE, ENV)))
    # velocity actuator: force = kv (u - qdot)
    np.testing.assert_allclose(model.actuator_biasprm[:, 2], -kv)


def test_planar_lengths_of_table_a1():
    assert robot.L1 == 0.65 and robot.L3 == 0.34
    assert robot.L2 == pytest.approx(0.6576, abs=5e-5)


def test_home_ee_matches_closed_form_and_is_above_the_line(model):
    d = _data(model)
    p = d.site_xpos[_id(model, mujoco.mjtObj.mjOBJ_SITE, robot.EE_SITE)]
    np.testing.assert_allclose(p, robot.home_ee_position(), atol=1e-9)
    assert p[2] > SCENE.line_height + 0.3
    assert abs(p[0] - SCENE.line_x) <= 0.5 * SCENE.line_depth  # over the line


def test_fixed_target_is_060_from_home_ee(model):
    d = _data(model)
    p_e = d.site_xpos[_id(model, mujoco.mjtObj.mjOBJ_SITE, robot.EE_SITE)]
    p_t = d.site_xpos[_id(model, mujoco.mjtObj.mjOBJ_SITE, robot.TARGET_SITE)]
    np.testing.assert_allclose(p_t, robot.line_centre(SCENE))
    assert np.linalg.norm(p_e - p_t) == pytest.approx(SCENE.target_distance, abs=0.01)
    line = model.geom(_id(model, mujoco.mjtObj.mjOBJ_GEOM, robot.LINE_GEOM))
    top = mujoco.MjData(model)
    mujoco.mj_forward(model, top)
    assert top.geom_xpos[line.id][2] + line.size[2] == pytest.approx(SCENE.line_height)
    np.testing.assert_allclose(2 * line.size[:2], [SCENE.line_depth, SCENE.line_width])


def test_scene_contradicting_sec94_is_rejected():
    with pytest.raises(ValueError, match="target_distance"):
        robot.build_mjcf(SCENE.model_copy(update={"line_x": 0.7}), ENV)


@pytest.mark.parametrize("q0", [np.zeros(6), np.array([0.6, 0.5, 0.4, 0.3, 0.8, -0.2]),
                                np.array([-1.2, -0.4, -1.0, -1.0, -0.5, 1.0]),
                                np.array([2.0, 0.9, -0.2, 2.0, 1.2, 0.0])])
def test_velocity_tracking_within_one_control_step(model, q0):
    """Sec 9.2.2: the reference is reached in the following 50 ms step, with gravity on."""
    rng = np.random.default_rng(7)
    d = _data(model, q0)
    loop = robot.VelocityLoop(model, ENV.velocity_gain)
    for frac in (0.25, 0.0, -0.3):
        ref = frac * robot.velocity_limits() * rng.choice([-1.0, 1.0], 6)
        before = d.qvel.copy()
        d.ctrl[:] = ref
        loop.update(d)
        mujoco.mj_step(model, d, N_SUB)
        mujoco.mj_forward(model, d)
        # within 5 % of the requested change of speed
        assert np.all(np.abs(d.qvel - ref) <= 0.05 * np.abs(ref - before) + 1e-3), (d.qvel, ref)


def test_gravity_does_not_bias_a_held_pose(model):
    q0 = np.array([0.3, 0.9, 0.5, 0.0, 0.6, 0.0])  # arm far out: large gravity torques
    d = _data(model, q0)
    d.ctrl[:] = 0.0
    mujoco.mj_step(model, d, 200)  # 1 s
    np.testing.assert_allclose(d.qpos, q0, atol=1e-4)


def test_joint_limits_hold_under_a_reference_past_them(model):
    """Soft constraints: an impact at full speed overshoots by about v_max dt; at rest < 0.005 rad."""
    lim = robot.joint_limits()
    loop = robot.VelocityLoop(model, ENV.velocity_gain)
    transient = 0.06  # rad: v_max(j4) * physics_dt = 0.0375 plus the constraint's softness
    for sign in (1.0, -1.0):
        d = _data(model, np.clip(0.5 * sign * np.ones(6), lim[:, 0], lim[:, 1]))
        d.ctrl[:] = sign * robot.velocity_limits()
        for _ in range(40):  # 2 s at full speed: every joint reaches its limit
            loop.update(d)
            for _ in range(N_SUB):
                mujoco.mj_step(model, d)
                assert np.all(d.qpos >= lim[:, 0] - transient) and np.all(d.qpos <= lim[:, 1] + transient)
            mujoco.mj_forward(model, d)
        bound = lim[:, 0] if sign < 0 else lim[:, 1]
        np.testing.assert_allclose(d.qpos, bound, atol=0.005)


def _line_grid(nx=3, ny=7):
    xs = SCENE.line_x + 0.5 * SCENE.line_depth * np.linspace(-1, 1, nx)
    ys = 0.5 * SCENE.line_width * np.linspace(-1, 1, ny)
    return [np.array([x, y, SCENE.line_height]) for x in xs for y in ys]


def _reach(model, p):
    """IK from home (or from a pose facing the point when home's basin misses it)."""
    q, err, d = ik(model, p, robot.home_qpos())
    if err > 0.02:
        q, err, d = ik(model, p, np.array([np.arctan2(p[1], p[0]), 0.4, 0.6, 0.0, 0.8, 0.0]))
    return q, err, d


def test_whole_production_line_is_reachable(model):
    """Sec 9.3: the line is 'entirely contained in the robot's operative space'."""
    errs = [_reach(model, p)[1] for p in _line_grid()]
    assert max(errs) < 0.02, np.round(errs, 3)


def test_obstacle_path_obstructs_reaching(model):
    """A straight reaching pose to a line point behind the path meets the sphere for some p_o."""
    obs = _id(model, mujoco.mjtObj.mjOBJ_GEOM, robot.OBSTACLE_GEOM)
    mocap = model.body_mocapid[_id(model, mujoco.mjtObj.mjOBJ_BODY, robot.OBSTACLE_BODY)]
    geoms = [_id(model, mujoco.mjtObj.mjOBJ_GEOM, g) for g in robot.COLLISION_GEOMS]
    p0, p1 = robot.obstacle_path(SCENE)
    for target in (robot.line_centre(SCENE), np.array([SCENE.line_x, 0.6, SCENE.line_height])):
        q, err, d = _reach(model, target)
        assert err < 0.02
        d_min = []
        for s in np.linspace(0.0, 1.0, 46):
            d.mocap_pos[mocap] = p0 + s * (p1 - p0)
            mujoco.mj_kinematics(model, d)
            d_min.append(min(mujoco.mj_geomDistance(model, d, g, obs, 10.0, None) for g in geoms))
        assert min(d_min) <= 0.0  # obstructed when the sphere passes in front of the target
        assert max(d_min) > 0.1  # and free when it is away


def test_home_pose_is_clear_of_the_whole_path(model):
    d = _data(model)
    obs = _id(model, mujoco.mjtObj.mjOBJ_GEOM, robot.OBSTACLE_GEOM)
    mocap = model.body_mocapid[_id(model, mujoco.mjtObj.mjOBJ_BODY, robot.OBSTACLE_BODY)]
    p0, p1 = robot.obstacle_path(SCENE)
    for s in np.linspace(0.0, 1.0, 11):
        d.mocap_pos[mocap] = p0 + s * (p1 - p0)
        mujoco.mj_kinematics(model, d)
        for g in robot.COLLISION_GEOMS:
            assert mujoco.mj_geomDistance(model, d, _id(model, mujoco.mjtObj.mjOBJ_GEOM, g), obs, 10.0, None) > 0.0
