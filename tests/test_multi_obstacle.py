"""Chapter 11's two-obstacle scene (Case C, spot welding) and the APF baseline."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from selfconf.chapters.ch11 import scenarios as S
from selfconf.config import load_params
from selfconf.envs import collision_avoidance as ca
from selfconf.envs import multi_obstacle as mo
from selfconf.planning import apf as apf_mod
from selfconf.robots import comau_smart3 as robot

P = load_params()


def _env(seed=3, weld=False, n_steps=None):
    return S.make_env(P, "C", seed, random_init=False, weld=weld, n_steps=n_steps)


def test_state_is_9_4_plus_the_box():
    env = _env()
    obs, _ = env.reset(seed=3)
    assert obs.shape == (26,)
    ph = env.dm_env.physics
    np.testing.assert_allclose(obs[22:25], ph.obstacle2_position())
    assert obs[24] == pytest.approx(P.ch11.obstacle2.height)
    one, _ = S.make_env(P, "A", 3, random_init=False).reset(seed=3)
    assert one.shape == (22,)


def test_d_O_is_the_minimum_over_both_obstacles():
    nearest = set()
    for seed in range(4):
        env = _env(seed=seed)
        env.reset(seed=seed)
        for _ in range(60):  # the arm holds home; the obstacles wander past it
            _, _, _, _, info = env.step(np.zeros(6))
            assert info["d_obstacle"] == pytest.approx(min(info["d_obstacle1"], info["d_obstacle2"]))
            assert info["d_obstacle1"] == pytest.approx(ca.Physics.obstacle_distance(env.dm_env.physics))
            nearest.add(int(info["d_obstacle2"] < info["d_obstacle1"]))
    assert nearest == {0, 1}  # each obstacle is the nearest at some step


def test_box_moves_in_its_plane_at_its_height_and_stays_in_the_area():
    env = _env(seed=9)
    env.reset(seed=9)
    task = P.ch10.cases["case6"]
    (ax, ay), x0 = task.obstacle_area, task.obstacle_area_x
    pos = []
    for _ in range(300):
        env.step(np.zeros(6))
        pos.append(env.dm_env.physics.obstacle2_position().copy())
    pos = np.array(pos)
    assert np.allclose(pos[:, 2], P.ch11.obstacle2.height)
    assert np.all(np.abs(pos[:, 0] - x0) <= ax / 2 + 1e-9) and np.all(np.abs(pos[:, 1]) <= ay / 2 + 1e-9)
    step = np.linalg.norm(np.diff(pos, axis=0), axis=1)
    assert np.all(step <= P.ch9.scene.obstacle_speed * P.ch9.env.control_dt + 1e-9)
    assert np.ptp(pos[:, 0]) > 0.05 and np.ptp(pos[:, 1]) > 0.05


def test_same_seed_same_episode_and_first_obstacle_as_chapter_9():
    a, b = _env(seed=4), _env(seed=4)
    oa, _ = a.reset(seed=4)
    ob, _ = b.reset(seed=4)
    np.testing.assert_array_equal(oa, ob)
    one, _ = S.make_env(P, "A", 4, random_init=False).reset(seed=4)
    np.testing.assert_array_equal(oa[:22], one)  # Chapter 9's draws come first, unchanged


def test_weld_target_advances_once_reached():
    env = _env(seed=1, weld=True, n_steps=40)
    obs, _ = env.reset(seed=1)
    pts = mo.weld_points(P.ch9.scene, P.ch11.weld)
    np.testing.assert_allclose(obs[15:18], pts[0])
    assert np.allclose(np.linalg.norm(pts[:, :2] - robot.line_centre(P.ch9.scene)[:2], axis=1), P.ch11.weld.radius)
    task, ph = env.dm_env.task, env.dm_env.physics
    tol = P.ch11.weld.tolerance
    # put the tool on the current point by IK and let the task see it
    from selfconf.planning.kinematics import KinematicModel

    km = KinematicModel(robot.build_mjcf(P.ch9.scene, P.ch9.env))
    for k in range(3):
        q, err = km.ik(pts[k], ph.data.qpos.copy())
        assert err < tol
        ph.data.qpos[:] = q
        ph.data.qvel[:] = 0.0
        mujoco.mj_forward(ph.model.ptr, ph.data.ptr)
        task.after_step(ph)
        assert task.last_info["welds"] == k + 1
        obs, *_ = env.step(np.zeros(6))  # the next step's target is the next point
        np.testing.assert_allclose(obs[15:18], pts[k + 1])


def test_apf_repulsion_pushes_links_away_and_attraction_pulls_to_target():
    env = _env(seed=2)
    env.reset(seed=2)
    ph = env.dm_env.physics
    m, d = ph.model.ptr, ph.data.ptr
    cfg = P.ch11.apf
    target = ph.ee_position().copy()  # no attraction: the repulsion alone
    d.qvel[:] = 0.0
    ph.set_obstacle_position(ph.ee_position() + np.array([0.0, 0.0, P.ch9.scene.obstacle_radius + 0.1]))
    ph.set_obstacle2_position([5.0, 5.0, 5.0])
    mujoco.mj_forward(m, d)
    law = apf_mod.APF(m, cfg, (robot.OBSTACLE_GEOM, mo.OBSTACLE2_GEOM))
    tau = law.torque(d, target)
    assert np.linalg.norm(tau) > 0
    # the torque's instantaneous effect moves the tool away from the sphere above it (down)
    jac = np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jac, None, mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, robot.EE_SITE))
    full = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, full)
    acc = jac @ np.linalg.solve(full, tau - (d.qfrc_bias - d.qfrc_gravcomp))
    assert acc[2] < 0
    # far obstacles, target 0.3 m ahead: the tool accelerates towards it
    ph.set_obstacle_position([5.0, -5.0, 5.0])
    mujoco.mj_forward(m, d)
    goal = ph.ee_position() + np.array([0.0, 0.3, 0.0])
    tau = law.torque(d, goal)
    acc = jac @ np.linalg.solve(full, tau - (d.qfrc_bias - d.qfrc_gravcomp))
    assert acc[1] > 0 and abs(acc[1]) > abs(acc[0]) and abs(acc[1]) > abs(acc[2])
    assert np.all(np.abs(law.torque(d, goal)) <= robot.TORQUE_LIMIT)


def test_apf_episode_avoids_and_reaches():
    env = _env(seed=40000)
    env.reset(seed=40000)
    law = apf_mod.APF(env.dm_env.physics.model.ptr, P.ch11.apf, (robot.OBSTACLE_GEOM, mo.OBSTACLE2_GEOM))
    infos = [apf_mod.step_env(env, law, 10) for _ in range(200)]
    assert min(i["d_obstacle"] for i in infos) > 0.0
    assert infos[-1]["d_target"] < infos[0]["d_target"]
