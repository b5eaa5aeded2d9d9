"""Property tests of the joint-space trajectories, Eqs (2.22)-(2.30)."""

import time

import numpy as np
import pytest

from selfconf.control.trajectories import (
    cubic,
    cubic_coefficients,
    max_acceleration_tvp,
    quintic,
    quintic_coefficients,
    tvp,
    tvp_sequence,
    tvp_timing,
    tvp_timing_from_samples,
)

TOL = 1e-9
CASES = [  # q_i, q_f, t_f, qd_i, qd_f
    (0.0, 30.0, 1.0, 0.0, 0.0),
    (0.3, -1.2, 2.5, 0.4, -0.7),
    (10.0, 10.0, 0.7, 1.0, 2.0),
]


@pytest.mark.parametrize("q_i,q_f,t_f,qd_i,qd_f", CASES)
def test_cubic_boundary_conditions(q_i, q_f, t_f, qd_i, qd_f):
    q, qd, _ = cubic(q_i, q_f, t_f, np.array([0.0, t_f]), qd_i, qd_f)
    np.testing.assert_allclose(q, [q_i, q_f], atol=TOL)
    np.testing.assert_allclose(qd, [qd_i, qd_f], atol=TOL)


@pytest.mark.parametrize("q_i,q_f,t_f,qd_i,qd_f", CASES)
def test_cubic_coefficients_match_linear_solve(q_i, q_f, t_f, qd_i, qd_f):
    T = t_f
    A = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [1, T, T**2, T**3], [0, 1, 2 * T, 3 * T**2]], float)
    a = np.linalg.solve(A, [q_i, qd_i, q_f, qd_f])
    np.testing.assert_allclose(cubic_coefficients(q_i, q_f, t_f, qd_i, qd_f), a, rtol=1e-12, atol=1e-12)


def test_cubic_fig_2_9_values():
    # 0 -> 30 deg in 1 s: peak velocity 1.5 h/T = 45 deg/s, end accelerations +-6 h/T^2 = +-180.
    t = np.linspace(0, 1, 1001)
    q, qd, qdd = cubic(0.0, 30.0, 1.0, t)
    assert qd.max() == pytest.approx(45.0)
    assert qdd[0] == pytest.approx(180.0) and qdd[-1] == pytest.approx(-180.0)


def test_polynomials_hold_outside_interval():
    t = np.array([-1.0, 2.0, 5.0])
    for fn in (cubic, quintic):
        q, qd, qdd = fn(0.0, 30.0, 1.0, t)
        np.testing.assert_array_equal(q, [0.0, 30.0, 30.0])
        np.testing.assert_array_equal(qd, 0.0)
        np.testing.assert_array_equal(qdd, 0.0)


QCASES = [  # q_i, q_f, t_f, qd_i, qd_f, qdd_i, qdd_f
    (0.0, 30.0, 1.0, 0.0, 0.0, 0.0, 0.0),
    (0.5, -2.0, 3.0, 0.2, -0.1, 0.3, -0.4),
]


@pytest.mark.parametrize("case", QCASES)
def test_quintic_boundary_conditions(case):
    q_i, q_f, t_f, qd_i, qd_f, qdd_i, qdd_f = case
    q, qd, qdd = quintic(q_i, q_f, t_f, np.array([0.0, t_f]), qd_i, qd_f, qdd_i, qdd_f)
    np.testing.assert_allclose(q, [q_i, q_f], atol=TOL)
    np.testing.assert_allclose(qd, [qd_i, qd_f], atol=TOL)
    np.testing.assert_allclose(qdd, [qdd_i, qdd_f], atol=TOL)
    T = t_f
    rows = [[T**j for j in range(6)], [j * T ** (j - 1) if j else 0 for j in range(6)],
            [j * (j - 1) * T ** (j - 2) if j > 1 else 0 for j in range(6)]]
    A = np.array([[1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0], [0, 0, 2, 0, 0, 0]] + rows, float)
    a = np.linalg.solve(A, [q_i, qd_i, qdd_i, q_f, qd_f, qdd_f])
    np.testing.assert_allclose(quintic_coefficients(q_i, q_f, t_f, qd_i, qd_f, qdd_i, qdd_f), a, atol=1e-12)


def test_quintic_zero_end_accelerations_and_derivatives_consistent():
    t = np.linspace(0, 1, 20001)
    q, qd, qdd = quintic(0.0, 30.0, 1.0, t)
    assert abs(qdd[0]) < TOL and abs(qdd[-1]) < TOL
    # derivatives consistent with the position (central differences)
    np.testing.assert_allclose(np.gradient(q, t)[1:-1], qd[1:-1], atol=1e-5)
    np.testing.assert_allclose(np.gradient(qd, t)[1:-1], qdd[1:-1], atol=1e-4)
    assert np.abs(qdd).max() == pytest.approx(10 * np.sqrt(3) / 3 * 30.0, rel=1e-6)


# ------------------------------------------------------------------------------------------ TVP
@pytest.mark.parametrize("q_i,q_f,qd_c", [(0.0, 60.0, 66.0), (0.0, 60.0, 120.0), (1.0, 0.2, 1.3)])
def test_tvp_profile_properties(q_i, q_f, qd_c):
    t_f = 1.0
    t_c, acc = tvp_timing(q_i, q_f, t_f, qd_c)
    sgn = np.sign(q_f - q_i)
    v = sgn * qd_c
    assert t_c == pytest.approx((q_i - q_f + v * t_f) / v)          # (2.28)
    assert acc == pytest.approx(v**2 / (q_i - q_f + v * t_f))      # (2.29)
    eps = 1e-9
    ts = np.array([t_c - eps, t_c + eps, t_f - t_c - eps, t_f - t_c + eps])
    q, qd, _ = tvp(q_i, q_f, t_f, ts, qd_c=qd_c)
    assert abs(q[0] - q[1]) < 1e-6 and abs(q[2] - q[3]) < 1e-6    # position continuous
    assert abs(qd[0] - qd[1]) < 1e-6 and abs(qd[2] - qd[3]) < 1e-6  # velocity continuous
    t = np.linspace(0, t_f, 2001)
    q, qd, qdd = tvp(q_i, q_f, t_f, t, qd_c=qd_c)
    cruise = (t > t_c + 1e-9) & (t <= t_f - t_c)
    np.testing.assert_allclose(qd[cruise], v, rtol=1e-12)
    np.testing.assert_allclose(qdd[t <= t_c], acc)
    np.testing.assert_allclose(qdd[t > t_f - t_c], -acc)
    assert q[0] == q_i and abs(q[-1] - q_f) < TOL and qd[0] == 0 and abs(qd[-1]) < TOL
    assert sgn * acc > 0


def test_tvp_fig_2_11_values_and_sampled_timing():
    t = np.linspace(0, 1, 1001)
    q, _, _ = tvp(0.0, 60.0, 1.0, t, qd_c=66.0)
    t_c, qd_c, qdd_c = tvp_timing_from_samples(t, q)
    assert t_c == pytest.approx(1 / 11, rel=1e-9)  # 6/66 s
    assert qd_c == pytest.approx(66.0, rel=1e-9)
    assert qdd_c == pytest.approx(726.0, rel=1e-9)


def test_tvp_negative_displacement_symmetric():
    t = np.linspace(-0.2, 1.3, 777)
    qp, qdp, qddp = tvp(1.0, 61.0, 1.0, t, qd_c=66.0)
    qn, qdn, qddn = tvp(1.0, -59.0, 1.0, t, qd_c=66.0)
    np.testing.assert_allclose(qn - 1.0, -(qp - 1.0), atol=1e-12)
    np.testing.assert_allclose(qdn, -qdp, atol=1e-12)
    np.testing.assert_allclose(qddn, -qddp, atol=1e-12)
    qn2, _, _ = tvp(1.0, -59.0, 1.0, t, qd_c=-66.0)  # sign of qd_c follows the displacement
    np.testing.assert_array_equal(qn2, qn)


def test_tvp_with_acceleration_matches_velocity_form():
    t = np.linspace(0, 1, 501)
    _, acc = tvp_timing(0.0, 60.0, 1.0, 66.0)
    for a, b in zip(tvp(0.0, 60.0, 1.0, t, qd_c=66.0), tvp(0.0, 60.0, 1.0, t, qdd_c=acc)):
        np.testing.assert_allclose(a, b, atol=1e-9)
    q, qd, _ = tvp(0.0, 60.0, 1.0, t, qdd_c=240.0)  # (2.30) equality: triangular profile
    assert qd.max() == pytest.approx(120.0) and q[-1] == pytest.approx(60.0)


def test_tvp_bounds_raise():
    with pytest.raises(ValueError, match=r"= 60 violates the bound \(2\.27\).*\(60, 120\]"):
        tvp(0.0, 60.0, 1.0, [0.0], qd_c=60.0)
    with pytest.raises(ValueError, match=r"\(2\.27\).*\(60, 120\]"):
        tvp_timing(0.0, -60.0, 1.0, 121.0)
    with pytest.raises(ValueError, match=r"= 200 violates the bound \(2\.30\).*\[240, inf\)"):
        tvp(0.0, 60.0, 1.0, [0.0], qdd_c=200.0)
    with pytest.raises(ValueError, match="exactly one"):
        tvp(0.0, 60.0, 1.0, [0.0])


def test_tvp_zero_displacement_constant():
    q, qd, qdd = tvp(5.0, 5.0, 1.0, np.linspace(0, 1, 11), qd_c=3.0)
    np.testing.assert_array_equal(q, 5.0)
    np.testing.assert_array_equal(qd, 0.0)
    np.testing.assert_array_equal(qdd, 0.0)


# ------------------------------------------------------------------------------- TVP sequence
W = np.array([[0.0, 0.0, 90.0], [90.0, 90.0, 0.0], [0.0, 0.0, 90.0]]) * np.pi / 180
TIMES = np.array([0.0, 13.125, 15.0])


def test_tvp_sequence_waypoints_continuity_and_peak_acceleration():
    t = np.concatenate([[-1.0], np.linspace(0, 15, 150001), [16.0]])
    q, qd, qdd = tvp_sequence(W, TIMES, t, cruise_factor=1.5)
    assert q.shape == qd.shape == qdd.shape == (t.size, 3)
    for qk, tk in zip(W, TIMES):
        qa, qda, _ = tvp_sequence(W, TIMES, [tk], 1.5)
        np.testing.assert_allclose(qa[0], qk, atol=1e-12)
        np.testing.assert_allclose(qda[0], 0.0, atol=1e-12)
    np.testing.assert_array_equal(q[0], W[0])
    np.testing.assert_array_equal(q[-1], W[-1])
    # velocity continuous: the largest step between samples is bounded by |qdd| dt
    dt = t[2] - t[1]
    assert np.abs(np.diff(qd[1:-1], axis=0)).max() <= np.abs(qdd).max() * dt * (1 + 1e-9)
    dq = np.abs(np.diff(W, axis=0))
    expected = max_acceleration_tvp(dq, np.diff(TIMES)[:, None], 1.5).max(axis=0)
    np.testing.assert_allclose(np.abs(qdd).max(axis=0), expected, rtol=1e-12)
    # each segment is the single-joint TVP of (2.26)-(2.29)
    seg = (t >= 13.125) & (t <= 15.0)
    qs, _, _ = tvp(W[1, 0], W[2, 0], 1.875, t[seg] - 13.125, qd_c=1.5 * dq[1, 0] / 1.875)
    np.testing.assert_allclose(q[seg, 0], qs, atol=1e-12)


def test_max_acceleration_tvp_formula():
    # c = 2 gives the minimum of (2.30): 4 |dq| / T^2
    assert max_acceleration_tvp(-3.0, 2.0, 2.0) == pytest.approx(3.0)
    with pytest.raises(ValueError, match="2.27"):
        max_acceleration_tvp(1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match="2.27"):
        tvp_sequence(W, TIMES, [0.0], cruise_factor=2.5)
    with pytest.raises(ValueError, match="increasing"):
        tvp_sequence(W, [0.0, 2.0, 2.0], [0.0])


def test_tvp_sequence_is_fast():
    t = np.linspace(0, 15, 300_000)
    t0 = time.perf_counter()
    q, _, _ = tvp_sequence(W, TIMES, t)
    assert q.shape == (300_000, 3)
    assert time.perf_counter() - t0 < 2.0
