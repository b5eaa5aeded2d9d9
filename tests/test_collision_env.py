"""The Chapter 9 collision-avoidance task (dm_control) and its Gymnasium adapter."""

from __future__ import annotations

import dm_env
import mujoco
import numpy as np
import pytest

from conftest import repo_params, with_
from selfconf.envs import collision_avoidance as ca
from selfconf.envs import reward as reward_mod
from selfconf.envs.gym_adapter import DmControlGym, make_gym_env
from selfconf.robots import comau_smart3 as robot

P = repo_params()
# Chapter 9's scene and reward; the action bound widest (each joint's speed limit), so that these
# tests reach every joint speed
SCENE, REWARD = P.ch9.scene, P.ch9.reward
ENV = with_(P.ch9.env, action_bound="speed_limits")


def _case(name: str, seed: int, random_init: bool = False):
    return ca.make_env(with_(P.ch9.cases[name], random_init=random_init), SCENE, ENV, REWARD, seed)
VMAX = robot.velocity_limits()


def _actions(seed, n, scale=0.3):
    rng = np.random.default_rng(seed)
    return [scale * VMAX * rng.uniform(-1, 1, 6) for _ in range(n)]


def _rollout(env, actions):
    ts = env.reset()
    obs = [np.concatenate(list(ts.observation.values()))]
    rewards, infos = [], []
    for a in actions:
        ts = env.step(a)
        obs.append(np.concatenate(list(ts.observation.values())))
        rewards.append(ts.reward)
        infos.append(dict(env.task.last_info))
    return np.array(obs), np.array(rewards), infos


def _segment_distance(p, a, b):
    t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
    return np.linalg.norm(p - (a + t * (b - a)))


def test_observation_order_shape_and_values():
    env = _case("case4", 3, random_init=True)
    ts = env.reset()
    for a in _actions(0, 5):
        ts = env.step(a)
    obs, ph = ts.observation, env.physics
    assert list(obs) == list(ca.OBSERVATION_KEYS)
    assert [obs[k].shape for k in obs] == [(n,) for n in ca.OBSERVATION_SIZES]
    assert sum(ca.OBSERVATION_SIZES) == 22
    np.testing.assert_array_equal(obs["q"], ph.data.qpos)
    np.testing.assert_array_equal(obs["qdot"], ph.data.qvel)
    np.testing.assert_array_equal(obs["p_e"], ph.named.data.site_xpos[robot.EE_SITE])
    np.testing.assert_array_equal(obs["p_target"], ph.named.data.site_xpos[robot.TARGET_SITE])
    np.testing.assert_array_equal(obs["p_obstacle"], ph.named.data.geom_xpos[robot.OBSTACLE_GEOM])
    assert obs["obstacle_speed"][0] in (0.0, SCENE.obstacle_speed)
    spec = env.observation_spec()
    assert list(spec) == list(ca.OBSERVATION_KEYS)


def test_home_start_and_fixed_target():
    env = _case("case1", 0)
    obs = env.reset().observation
    np.testing.assert_array_equal(obs["q"], np.zeros(6))
    np.testing.assert_array_equal(obs["qdot"], np.zeros(6))
    np.testing.assert_allclose(obs["p_target"], robot.line_centre(SCENE))
    assert np.linalg.norm(obs["p_e"] - obs["p_target"]) == pytest.approx(0.60, abs=0.01)


def test_random_target_is_uniform_over_the_line_surface():
    env = _case("case3", 11)
    pts = np.array([env.reset().observation["p_target"] for _ in range(200)])
    assert np.all(np.abs(pts[:, 0] - SCENE.line_x) <= 0.5 * SCENE.line_depth)
    assert np.all(np.abs(pts[:, 1]) <= 0.5 * SCENE.line_width)
    np.testing.assert_allclose(pts[:, 2], SCENE.line_height)
    assert np.ptp(pts[:, 1]) > 0.8 * SCENE.line_width and np.ptp(pts[:, 0]) > 0.8 * SCENE.line_depth


def test_random_init_samples_within_the_joint_ranges():
    env = _case("case2", 5, random_init=True)
    lim = robot.joint_limits()
    qs = np.array([env.reset().observation["q"] for _ in range(100)])
    assert np.all(qs >= lim[:, 0]) and np.all(qs <= lim[:, 1])
    span = np.ptp(qs, axis=0) / np.diff(lim, axis=1)[:, 0]
    assert np.all(span > 0.8)  # covers each range, not a neighbourhood of home


def test_random_init_range_is_a_fraction_of_each_joints_range_around_home():
    """EnvCfg.random_init_range (D9.16): q0 uniform over f of each joint's range around home; at 1
    the whole range with the very same draws; outside (0, 1] an error naming the key."""
    lim, home = robot.joint_limits(), robot.home_qpos()
    task = with_(P.ch9.cases["case2"], random_init=True)

    def starts(f, seed=5, n=100):
        env = ca.make_env(task, SCENE, with_(ENV, random_init_range=f), REWARD, seed)
        return np.array([env.reset().observation["q"] for _ in range(n)])

    whole = starts(1.0)
    for f in (0.25, 0.5):
        qs = starts(f)
        lo, hi = home + f * (lim[:, 0] - home), home + f * (lim[:, 1] - home)
        assert np.all(qs >= lo - 1e-12) and np.all(qs <= hi + 1e-12)
        assert np.all(np.ptp(qs, axis=0) > 0.8 * (hi - lo))  # covers the fraction
        np.testing.assert_allclose(qs - home, f * (whole - home), rtol=0, atol=1e-12)  # the same draws, scaled
    env = ca.make_env(task, SCENE, ENV, REWARD, 5)
    assert ENV.random_init_range == 1.0
    np.testing.assert_array_equal(whole, np.array([env.reset().observation["q"] for _ in range(100)]))
    with pytest.raises(ValueError, match="random_init_range"):
        with_(P.ch9.env, random_init_range=1.5)


def test_d_obstacle_matches_capsule_sphere_geometry():
    env = _case("case4", 2, random_init=True)
    ph = env.physics
    rng = np.random.default_rng(0)
    for _ in range(5):
        env.reset()
        for a in _actions(int(rng.integers(1 << 30)), 3, scale=0.8):
            env.step(a)
        c = ph.named.data.geom_xpos[robot.OBSTACLE_GEOM]
        r_o = ph.named.model.geom_size[robot.OBSTACLE_GEOM][0]
        ref = []
        for g in robot.COLLISION_GEOMS:
            pos, mat = ph.named.data.geom_xpos[g], ph.named.data.geom_xmat[g].reshape(3, 3)
            radius, half = ph.named.model.geom_size[g][:2]
            a, b = pos - half * mat[:, 2], pos + half * mat[:, 2]
            ref.append(_segment_distance(c, a, b) - radius - r_o)
        np.testing.assert_allclose(ph.obstacle_distances(), ref, atol=1e-6)
        assert env.task.last_info["d_obstacle"] == pytest.approx(min(ref), abs=1e-6)


def test_deterministic_obstacle_moves_back_and_forth_at_0p2():
    env = _case("case1", 0)
    ts = env.reset()
    ys, speeds = [ts.observation["p_obstacle"].copy()], []
    while not ts.last():
        ts = env.step(np.zeros(6))
        ys.append(ts.observation["p_obstacle"].copy())
        speeds.append(ts.observation["obstacle_speed"][0])
    p = np.array(ys)
    np.testing.assert_allclose(p[:, 0], SCENE.path_x)
    np.testing.assert_allclose(p[:, 2], SCENE.path_z)
    half = 0.5 * SCENE.path_length
    assert np.all(np.abs(p[:, 1]) <= half + 1e-12)
    assert p[0, 1] == pytest.approx(-half)
    step = SCENE.obstacle_speed * ENV.control_dt
    dy = np.abs(np.diff(p[:, 1]))
    turns = np.abs(np.abs(p[1:, 1]) - half) < step  # steps that touch an end
    np.testing.assert_allclose(dy[~turns[:len(dy)]], step, atol=1e-12)
    np.testing.assert_allclose(speeds, SCENE.obstacle_speed)
    # 18 s at 0.2 m/s over a 2.25 m path: one reversal at the far end, and back past the middle
    assert p[:, 1].max() == pytest.approx(half, abs=step)
    assert p[-1, 1] < 0.0
    assert np.sum(np.diff(np.sign(np.diff(p[:, 1]))) != 0) == 1


def test_random_obstacle_reverses_and_stops_inside_its_path():
    env = _case("case2", 4)
    half = 0.5 * SCENE.path_length
    step = SCENE.obstacle_speed * ENV.control_dt
    stops = reversals = 0
    for _ in range(3):
        ts = env.reset()
        y_prev, v_prev = ts.observation["p_obstacle"][1], None
        while not ts.last():
            ts = env.step(np.zeros(6))
            y, speed = ts.observation["p_obstacle"][1], ts.observation["obstacle_speed"][0]
            assert abs(y) <= half + 1e-12
            if speed == 0.0:
                assert y == y_prev
                stops += 1
            else:
                assert speed == SCENE.obstacle_speed
                v = np.sign(y - y_prev)
                if v_prev is not None and v != v_prev and half - abs(y) > step:
                    reversals += 1
                v_prev = v
            y_prev = y
    assert stops > 0 and reversals > 0


def test_collision_flag_and_reward_in_a_colliding_pose():
    env = _case("case1", 0)
    env.reset()
    ph = env.physics
    with ph.reset_context():  # leaning over the path, the forearm down through the sphere's height
        ph.data.qpos[:] = [0.0, 0.55, 0.35, 0.0, 0.0, 0.0]
    # the obstacle reaches y = 0 (in front of the arm) at the end of the next control step
    env.task._obs_pos[1] = -SCENE.obstacle_speed * ENV.control_dt  # noqa: SLF001
    env.step(np.zeros(6))
    assert env.physics.obstacle_position()[1] == pytest.approx(0.0, abs=1e-12)
    info = env.task.last_info
    assert info["d_obstacle"] <= 0.0 and info["collision"]
    assert info["R_O"] == pytest.approx(1.0)  # (9.9) at d_O <= 0


def test_reward_equals_the_reward_module_of_the_logged_quantities():
    env = _case("case4", 9)
    acts = _actions(1, 40, scale=0.6)
    obs, rewards, infos = _rollout(env, acts)
    for a, r, info, o in zip(acts, rewards, infos, obs[1:]):
        assert info["d_target"] == pytest.approx(np.linalg.norm(o[12:15] - o[15:18]), abs=1e-12)
        assert set(ca.INFO_KEYS) <= set(info)
        assert r == reward_mod.reward(info["d_target"], a, info["d_obstacle"], REWARD)
        terms = reward_mod.reward_terms(info["d_target"], a, info["d_obstacle"], REWARD)
        np.testing.assert_allclose([info["R_T"], info["R_A"], info["R_O"]], terms)
        assert info["collision"] == (info["d_obstacle"] <= 0.0)
        assert r <= 0.0 and info["reward"] == r


def test_same_seed_same_trajectory_different_seed_differs():
    acts = _actions(2, 60)
    a1 = _rollout(_case("case4", 21, random_init=True), acts)
    a2 = _rollout(_case("case4", 21, random_init=True), acts)
    b = _rollout(_case("case4", 22, random_init=True), acts)
    np.testing.assert_array_equal(a1[0], a2[0])
    np.testing.assert_array_equal(a1[1], a2[1])
    assert not np.array_equal(a1[0], b[0])


@pytest.mark.parametrize("bad, joint", [((np.nan, 1), "j2"), ((np.inf, 0), "j1"),
                                        ((-np.inf, 5), "j6"), ((1.01, 3), "j4")])
def test_out_of_spec_action_raises(bad, joint):
    env = _case("case1", 0)
    env.reset()
    value, i = bad
    a = np.zeros(6)
    a[i] = value * VMAX[i] if np.isfinite(value) else value
    with pytest.raises(ValueError, match=rf"joint {joint}.*action bound"):
        env.step(a)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(5))
    spec = env.action_spec()
    np.testing.assert_array_equal(spec.maximum, VMAX)
    np.testing.assert_array_equal(spec.minimum, -VMAX)
    env.step(spec.maximum)  # the bounds themselves are valid


def test_episode_is_360_steps_and_ends_by_time_limit():
    env = _case("case3", 0)
    ts = env.reset()
    n = 0
    while not ts.last():
        ts = env.step(np.zeros(6))
        n += 1
        assert ts.discount == 1.0
    assert n == ENV.n_steps == 360
    assert ts.step_type == dm_env.StepType.LAST


def test_velocity_reference_is_tracked_in_the_env():
    env = _case("case1", 0)
    env.reset()
    ref = 0.2 * VMAX * np.array([1, -1, 1, -1, 1, -1])
    ts = env.step(ref)
    np.testing.assert_allclose(ts.observation["qdot"], ref, rtol=0.05)


def test_gym_adapter_passes_sb3_check_and_flattens_in_94_order():
    from stable_baselines3.common.env_checker import check_env

    g = make_gym_env(P.ch9.cases["case4"], SCENE, ENV, REWARD, seed=0)
    assert isinstance(g, DmControlGym) and g.dm_env is not None
    with pytest.warns(UserWarning, match="symmetric and normalized"):
        check_env(g, warn=True)
    assert g.observation_space.shape == (22,) and g.observation_space.dtype == np.float32
    assert np.all(g.action_space.high.astype(np.float64) <= VMAX)
    obs, info = g.reset(seed=5)
    dm_obs = g.dm_env.task.get_observation(g.dm_env.physics)
    np.testing.assert_array_equal(obs, np.concatenate([dm_obs[k] for k in ca.OBSERVATION_KEYS]).astype(np.float32))
    o2, r, term, trunc, info = g.step(g.action_space.high)  # the float32 bound passes the task's check
    assert set(ca.INFO_KEYS) <= set(info) and r == info["reward"]


def test_gym_reset_seed_is_deterministic_and_truncates_at_360():
    g = make_gym_env(P.ch9.cases["case4_random_init"], SCENE, ENV, REWARD, seed=0)
    acts = _actions(3, ENV.n_steps, scale=0.2)

    def run(seed):
        obs, _ = g.reset(seed=seed)
        out = [obs]
        for k, a in enumerate(acts):
            obs, r, term, trunc, _ = g.step(a)
            out.append(obs)
            assert not term
            assert trunc == (k == ENV.n_steps - 1)
        return np.array(out)

    x1, x2, y = run(7), run(7), run(8)
    np.testing.assert_array_equal(x1, x2)
    assert not np.array_equal(x1, y)
    # the gym episode of seed s is the dm_control episode of make_env(seed=s)
    dm = ca.make_env(P.ch9.cases["case4_random_init"], SCENE, ENV, REWARD, seed=7)
    np.testing.assert_array_equal(x1[0], np.concatenate(list(dm.reset().observation.values())).astype(np.float32))


def test_physics_pickles_and_copies_with_its_velocity_loop():
    import pickle

    env = _case("case1", 0)
    env.reset()
    env.step(0.2 * VMAX)
    for ph in (pickle.loads(pickle.dumps(env.physics)), env.physics.copy()):
        np.testing.assert_array_equal(ph.data.qpos, env.physics.data.qpos)
        ph.update_velocity_gains()
        np.testing.assert_allclose(ph.model.actuator_gainprm[:, 0],
                                   env.physics.velocity_loop.update(env.physics.data.ptr))


def test_load_builds_a_thesis_case_by_name_from_params():
    env = ca.load("case3", P, seed=11)
    ref = ca.make_env(P.ch9.cases["case3"], P.ch9.scene, P.ch9.env, P.ch9.reward, seed=11)
    np.testing.assert_array_equal(env.reset().observation["p_target"], ref.reset().observation["p_target"])
    assert ca.load("case7", P).task.cfg == P.ch10.cases["case7"]
    with pytest.raises(KeyError, match="no case 'case9'.*case1"):
        ca.load("case9", P)


def test_physics_step_is_dm_controls_step_bit_for_bit():
    """The task's Physics.step (MuJoCo calls without the wrapper's per-call cost) leaves mjData as
    dm_control's own Physics.step does, for the legacy step, RK4 and the plain mj_step."""
    from dm_control.mujoco import engine

    for integrator, legacy in ((mujoco.mjtIntegrator.mjINT_EULER, True),
                               (mujoco.mjtIntegrator.mjINT_RK4, True),
                               (mujoco.mjtIntegrator.mjINT_EULER, False)):
        states = []
        for step in (ca.Physics.step, engine.Physics.step):
            env = _case("case4", 3)
            env.reset()
            ph = env.physics
            ph.model.opt.integrator = integrator
            ph.legacy_step = legacy
            for a in _actions(1, 40):
                ph.data.ctrl[:] = a
                ph.update_velocity_gains()
                step(ph, 10)
            states.append(np.concatenate([ph.data.qpos, ph.data.qvel, ph.data.qacc, ph.data.site_xpos.ravel(),
                                          ph.data.M, [ph.data.time]]))
        assert states[0].tobytes() == states[1].tobytes(), (integrator, legacy)


def test_physics_step_reports_an_invalid_state_as_dm_control_does(caplog):
    from dm_control.rl import control

    env = _case("case1", 0)
    env.reset()
    env.physics.data.qpos[2] = np.nan  # MuJoCo warns (bad qpos) and resets the state
    with pytest.raises(control.PhysicsError, match="Physics state is invalid. Warning.*BADQPOS"):
        env.physics.step(10)
    env = _case("case1", 0)  # a fresh count (MuJoCo's reset clears it, then counts this one)
    env.reset()
    env.physics.data.qpos[2] = np.inf
    with env.physics.suppress_physics_errors(), caplog.at_level("WARNING"):
        env.physics.step(10)  # a logged warning, no error
    assert "Physics state is invalid. Warning(s) raised: mjWARN_BADQPOS" in caplog.text
    assert np.isfinite(env.physics.data.qpos).all()
