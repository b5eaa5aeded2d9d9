"""The collision-avoidance reward, Eqs (9.6)-(9.10), as assertions."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import repo_params
from selfconf.envs.reward import huber, obstacle_term, reward, reward_terms, weighted

CFG = repo_params().ch9.reward  # Table 9.1


def test_params_yaml_holds_table_9_1():
    assert (CFG.c1, CFG.c2, CFG.c3, CFG.delta, CFG.p, CFG.d_ref, CFG.k_r) == (1000, 200, 60, 0.1, 8, 0.2, 2)


def test_huber_is_eq_9_7_and_continuous_at_delta():
    d = 0.05
    assert huber(d, 0.1) == pytest.approx(0.5 * d * d)
    assert huber(0.6, 0.1) == pytest.approx(0.1 * (0.6 - 0.05))
    eps = 1e-9
    assert huber(0.1 - eps, 0.1) == pytest.approx(huber(0.1 + eps, 0.1), abs=1e-9)
    # slope continuous too: both branches have slope delta at |d| = delta
    g_lo = (huber(0.1 - eps, 0.1) - huber(0.1 - 2 * eps, 0.1)) / eps
    g_hi = (huber(0.1 + 2 * eps, 0.1) - huber(0.1 + eps, 0.1)) / eps
    assert g_lo == pytest.approx(g_hi, rel=1e-3)


def test_obstacle_term_is_eq_9_9():
    assert obstacle_term(0.0, 0.2, 8) == 1.0
    assert obstacle_term(-0.1, 0.2, 8) == 1.0  # penetration counts as contact
    assert obstacle_term(0.2, 0.2, 8) == pytest.approx(0.5**8)
    d = np.linspace(0, 2, 50)
    assert np.all(np.diff(obstacle_term(d, 0.2, 8)) < 0)
    assert np.all((obstacle_term(d[1:], 0.2, 8) > 0) & (obstacle_term(d[1:], 0.2, 8) < 1))


def test_corrected_obstacle_term_eq_9_10_keeps_the_proportion_far_from_target():
    # far from the obstacle, R_O falls to k_r R_T / c3: the floor of (9.10)
    r_t, _, r_o = reward_terms(1.5, np.zeros(6), 5.0, CFG)
    assert r_o == pytest.approx(CFG.k_r * r_t / CFG.c3)
    # at contact near the target the (9.9) term (= 1) wins
    _, _, r_o = reward_terms(0.0, np.zeros(6), 0.0, CFG)
    assert r_o == 1.0


def test_reward_is_eq_9_6():
    u = np.array([0.1, -0.2, 0.3, 0.0, 0.5, -0.1])
    d, d_o = 0.3, 0.15
    r_t = 0.1 * (0.3 - 0.05)
    r_a = float(u @ u)
    r_o = max(2 * r_t / 60, (0.2 / 0.35) ** 8)
    assert reward(d, u, d_o, CFG) == pytest.approx(-(1000 * r_t + 200 * r_a + 60 * r_o))


def test_reward_never_positive_and_maximal_on_target_at_rest():
    rng = np.random.default_rng(0)
    d = rng.uniform(0, 3, 1000)
    u = rng.uniform(-3, 3, (1000, 6))
    d_o = rng.uniform(-0.3, 2, 1000)
    r = reward(d, u, d_o, CFG)
    assert np.all(r <= 0)
    best = reward(0.0, np.zeros(6), 10.0, CFG)
    assert best == pytest.approx(-60 * (0.2 / 10.2) ** 8)
    assert np.all(r <= best)


def test_one_step_of_floats_is_bit_equal_to_the_array_path():
    """The environment's per-step floats take a scalar path: it must give the array path's bits."""
    rng = np.random.default_rng(7)
    d_t = np.concatenate([rng.uniform(0.0, 2.0, 400), [0.0, CFG.delta, np.nextafter(CFG.delta, 0.0), 1e-12]])
    d_o = np.concatenate([rng.uniform(-0.2, 1.5, 400), [0.0, -0.0, -1e-9, CFG.d_ref]])
    u = rng.uniform(-1.0, 1.0, (d_t.size, 6))
    arr_t, arr_a, arr_o = reward_terms(d_t, u, d_o, CFG)
    arr_r = reward(d_t, u, d_o, CFG)
    for i in range(d_t.size):
        x, y = float(d_t[i]), float(d_o[i])
        assert huber(x, CFG.delta) == huber(d_t, CFG.delta)[i]
        assert obstacle_term(y, CFG.d_ref, CFG.p) == obstacle_term(d_o, CFG.d_ref, CFG.p)[i]
        terms = reward_terms(x, u[i], y, CFG)
        assert terms == (arr_t[i], arr_a[i], arr_o[i])
        assert reward(x, u[i], y, CFG) == weighted(*terms, CFG) == arr_r[i]
    floor = CFG.k_r * arr_t / CFG.c3  # both sides of R_O's max (9.10) are exercised
    assert 0 < np.sum(floor >= obstacle_term(d_o, CFG.d_ref, CFG.p)) < d_t.size
