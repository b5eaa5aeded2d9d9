"""The Chapter 10 scenarios (Sec 10.2): conveyor target (Case 5), obstacle in an area (Case 6)
and in a volume (Case 7)."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import repo_params, with_
from selfconf.envs.collision_avoidance import make_env

P = repo_params()
CASES = P.ch10.cases
SCENE, ENV, REWARD = P.ch9.scene, with_(P.ch9.env, n_steps=200), P.ch9.reward


def _run(case, seed=0, steps=200):
    env = make_env(CASES[case], SCENE, ENV, REWARD, seed=seed)
    ts = env.reset()
    targets, obstacles, speeds = [ts.observation["p_target"]], [ts.observation["p_obstacle"]], []
    for _ in range(steps):
        ts = env.step(np.zeros(6))
        targets.append(ts.observation["p_target"])
        obstacles.append(ts.observation["p_obstacle"])
        speeds.append(float(ts.observation["obstacle_speed"][0]))
        if ts.last():
            break
    return np.array(targets), np.array(obstacles), np.array(speeds)


def test_case5_target_rides_the_conveyor():
    t, o, _ = _run("case5")
    step = CASES["case5"].target_speed * ENV.control_dt
    dy = np.abs(np.diff(t[:, 1]))
    assert np.all(dy <= step + 1e-12) and np.median(dy) == pytest.approx(step)
    assert np.ptp(t[:, 0]) == 0 and np.ptp(t[:, 2]) == 0  # along the line only, on its surface
    assert np.all(np.abs(t[:, 1]) <= 0.5 * SCENE.line_width + 1e-12)
    assert np.ptp(o[:, 0]) == 0 and np.ptp(o[:, 2]) == 0  # the obstacle keeps its 1-D path


@pytest.mark.parametrize("case, dims", [("case6", 2), ("case7", 3)])
def test_obstacle_moves_at_random_inside_its_region(case, dims):
    cfg = CASES[case]
    t, o, v = _run(case, steps=200)
    ax, ay = cfg.obstacle_area
    assert np.all(o[:, 0] >= cfg.obstacle_area_x - ax / 2 - 1e-12) and np.all(o[:, 0] <= cfg.obstacle_area_x + ax / 2 + 1e-12)
    assert np.all(np.abs(o[:, 1]) <= ay / 2 + 1e-12)
    if dims == 2:
        assert np.ptp(o[:, 2]) == 0 and o[0, 2] == SCENE.path_z
    else:
        lo, hi = cfg.obstacle_height
        assert np.all((o[:, 2] >= lo - 1e-12) & (o[:, 2] <= hi + 1e-12)) and np.ptp(o[:, 2]) > 0
    step = np.linalg.norm(np.diff(o, axis=0), axis=1)
    moving = v > 0
    assert np.all(step[~moving] == 0)
    assert np.all(step[moving] <= SCENE.obstacle_speed * ENV.control_dt + 1e-12)  # reflections shorten a step
    assert np.median(step[moving]) == pytest.approx(SCENE.obstacle_speed * ENV.control_dt)
    assert np.ptp(o[:, 0]) > 0 and np.ptp(o[:, 1]) > 0  # it leaves the 1-D path
    assert np.ptp(t, axis=0).max() == 0  # a fixed (random per episode) target


@pytest.mark.parametrize("case", ["case5", "case6", "case7"])
def test_same_seed_same_scenario(case):
    a, b, c = _run(case, seed=3, steps=50), _run(case, seed=3, steps=50), _run(case, seed=4, steps=50)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    assert not np.array_equal(a[1], c[1])


def test_transfer_keeps_the_observation_space():
    shapes = {case: make_env(CASES[case], SCENE, ENV, REWARD, seed=0).observation_spec() for case in CASES}
    assert len({tuple((k, v.shape) for k, v in s.items()) for s in shapes.values()}) == 1
