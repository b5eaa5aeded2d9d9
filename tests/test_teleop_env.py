"""The UR5 model and the teleoperation task of Chapter 12 (state 12.1, reward 9.6 with Table 12.1,
the indices of 12.2 and 12.6)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from conftest import repo_params, with_
from selfconf.config import load_params
from selfconf.envs import reward as reward_mod
from selfconf.envs import teleoperation as tel
from selfconf.envs.reward import quadratic_reward, tracking_reward
from selfconf.robots import ur5

P = repo_params()

# Chapter 12's scene and reward; the action bound widest (the UR5's own speeds), so that the tests
# reach every joint speed
SCENE, ENV = P.ch12.scene, with_(P.ch12.env, action_bound="speed_limits")
REWARD = P.ch12.reward


@pytest.fixture(scope="module")
def model():
    m = mujoco.MjModel.from_xml_string(ur5.build_mjcf(SCENE, ENV))
    return m, mujoco.MjData(m)


def test_mjcf_kinematics_equal_the_dh_table(model):
    m, d = model
    rng = np.random.default_rng(0)
    ee = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, ur5.EE_SITE)
    for q in [np.zeros(6), ur5.home_qpos(), *rng.uniform(-math.pi, math.pi, (5, 6))]:
        d.qpos[:] = q
        mujoco.mj_forward(m, d)
        np.testing.assert_allclose(d.site_xpos[ee], ur5.forward_kinematics(q), atol=1e-12)
        for i, (body, frame) in enumerate(zip(ur5.BODY_NAMES, ur5.link_frames(q))):
            b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, body)
            np.testing.assert_allclose(d.xpos[b], frame[:3, 3], atol=1e-12)
            np.testing.assert_allclose(d.xmat[b].reshape(3, 3), frame[:3, :3], atol=1e-12)


def test_dh_zero_pose_is_the_stretched_arm():
    # q = 0: the arm lies along -x at shoulder height; flange at (a2 + a3, -(d4 + d6), d1 - d5)
    np.testing.assert_allclose(ur5.forward_kinematics(np.zeros(6)),
                               [ur5.DH_A[1] + ur5.DH_A[2], -(ur5.DH_D[3] + ur5.DH_D[5]), ur5.DH_D[0] - ur5.DH_D[4]],
                               atol=1e-12)


def test_mjcf_limits_are_the_ur5_data_sheet(model):
    m, _ = model
    np.testing.assert_allclose(m.jnt_range, np.deg2rad([[-360.0, 360.0]] * 6))
    np.testing.assert_allclose(m.actuator_ctrlrange[:, 1], np.pi)
    np.testing.assert_allclose(m.actuator_forcerange[:, 1], [150, 150, 150, 28, 28, 28])
    ids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, b) for b in ur5.BODY_NAMES]
    np.testing.assert_allclose(m.body_mass[ids], ur5.MASS)
    assert m.opt.timestep == ENV.physics_dt


def test_home_flange_is_inside_the_reference_bounds_and_clear_of_obstacles():
    p = load_params().ch12
    pe = ur5.forward_kinematics(ur5.home_qpos())
    for x, (lo, hi) in zip(pe, p.operator.bounds):
        assert lo <= x <= hi
    env = tel.make_env(tel.fixed_reference(np.tile(pe, (3, 1))), 3, SCENE, ENV, REWARD)
    env.reset()
    assert env.physics.obstacle_distance() > 0.1


def _env(ref, **kw):
    return tel.make_env(tel.fixed_reference(ref), len(ref), SCENE, ENV, REWARD, **kw)


def _ref(n=6):
    home = ur5.forward_kinematics(ur5.home_qpos())
    return home + np.linspace(0, 0.05, n)[:, None] * np.array([1.0, 0.0, 0.0])


def test_observation_is_state_12_1_and_the_target_follows_the_reference():
    ref = _ref()
    env = _env(ref)
    ts = env.reset()
    assert list(ts.observation) == list(tel.OBSERVATION_KEYS)
    assert [v.size for v in ts.observation.values()] == [6, 3, 3, 3]
    np.testing.assert_allclose(ts.observation["q"], ur5.home_qpos())
    np.testing.assert_allclose(ts.observation["p_target"], ref[0])
    np.testing.assert_allclose(ts.observation["p_obstacle"], SCENE.box_centre_3d)
    for k in range(len(ref)):
        ts = env.step(np.zeros(6))
        np.testing.assert_allclose(ts.observation["p_target"], ref[k])  # step k is scored against ref[k]
    assert ts.last() and ts.discount == 1.0  # a time limit, never a termination


def test_reward_is_9_6_with_table_12_1_and_the_indices_12_2_12_6():
    ref = _ref()
    env = _env(ref)
    env.reset()
    u = np.array([0.2, -0.1, 0.05, 0.0, 0.3, -0.2])
    ts = env.step(u)
    info = env.task.last_info
    pe = ts.observation["p_e"]
    d = float(np.linalg.norm(pe - ref[0]))
    assert info["d_target"] == pytest.approx(d)
    r = reward_mod.reward(d, u, info["d_obstacle"], REWARD)
    assert ts.reward == pytest.approx(float(r))
    r_t, r_a, r_o = reward_mod.reward_terms(d, u, info["d_obstacle"], REWARD)
    # (12.2): the reward without its obstacle component; (12.3): quadratic tracking term
    assert info["r_n"] == pytest.approx(-(1000 * r_t + 200 * r_a))
    assert info["r_n"] == pytest.approx(ts.reward + 60 * r_o)
    assert info["r_hat"] == pytest.approx(-(1000 * 0.5 * d * d + 200 * float(u @ u)))
    assert tracking_reward(0.05, np.zeros(6), REWARD) == pytest.approx(-1000 * 0.5 * 0.05**2)  # Huber below delta
    assert tracking_reward(0.3, np.zeros(6), REWARD) == pytest.approx(-1000 * 0.1 * (0.3 - 0.05))
    assert quadratic_reward(0.3, np.ones(6), REWARD) == pytest.approx(-(1000 * 0.045 + 200 * 6))


def test_velocity_reference_is_tracked():
    env = _env(_ref(20))
    env.reset()
    u = np.array([0.5, 0.0, 0.0, 0.0, 0.0, 0.0])
    for _ in range(20):
        ts = env.step(u)
    # 1 s at 0.5 rad/s on the base joint, minus the velocity loop's rise time (1/190 s)
    assert ts.observation["q"][0] - ur5.home_qpos()[0] == pytest.approx(0.5, abs=0.01)


def test_box_and_table_both_count_as_collisions():
    env = _env(_ref())
    env.reset()
    phys = env.physics
    assert phys.obstacle_distances().shape == (len(ur5.COLLISION_GEOMS), 2)
    # lower the flange into the box: shoulder lift down with the elbow bent
    hits = []
    for q2 in np.linspace(-1.6, 0.4, 41):
        q = ur5.home_qpos().copy()
        q[1] = q2
        with phys.reset_context():
            phys.data.qpos[:] = q
        dist = phys.obstacle_distances()
        hits.append((dist[:, 0].min() <= 0, dist[:, 1].min() <= 0, phys.obstacle_distance()))
    assert any(box for box, _, _ in hits) and any(table for _, table, _ in hits)
    assert all((d <= 0) == (box or table) for box, table, d in hits)


def test_bad_actions_and_references_are_rejected():
    env = _env(_ref())
    env.reset()
    with pytest.raises(ValueError, match="wrist_2.*action bound"):
        env.step(np.array([0, 0, 0, 0, 4.0, 0]))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(5))
    with pytest.raises(ValueError, match=r"\(6, 3\) array"):
        tel.make_env(tel.fixed_reference(np.zeros((5, 3))), 6, SCENE, ENV, REWARD).reset()


def test_gym_view_flattens_state_12_1():
    g = tel.make_gym_env(tel.fixed_reference(_ref()), 6, SCENE, ENV, REWARD)
    obs, _ = g.reset(seed=0)
    assert obs.shape == (15,) and obs.dtype == np.float32
    np.testing.assert_allclose(g.action_space.high, np.pi, rtol=1e-6)
    obs2, r, term, trunc, info = g.step(np.zeros(6, np.float32))
    assert set(tel.INFO_KEYS) <= set(info) and not term and not trunc
