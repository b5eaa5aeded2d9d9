"""The MPC of Sec 12.4 (selfconf.mpc.teleop_mpc): geometry of (12.5d), the p* predictor, and the
FHOCP (12.5) in a kinematic closed loop q_{t+1} = q_t + t_s u_t (the model (12.5c) itself)."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from conftest import repo_params, with_
from selfconf.mpc.teleop_mpc import (ReferencePredictor, TeleopMPC, casadi_fk, ellipsoid,
                                     inflated_semi_axes, sphere_centres)
from selfconf.envs.reward import quadratic_reward
from selfconf.robots import ur5

P = repo_params()

DT = 0.05
SCENE = P.ch12.scene
BOUND = "speed_limits"  # |u| <= the UR5's own speeds (ch12.env.action_bound; a number caps them)
SPHERES = P.ch12.mpc.spheres
QPSOLS = ("qpoases", "osqp")


def _random_q(rng, n):
    return rng.uniform(-np.pi, np.pi, size=(n, 6))


def _ik(p, q0, iters=60):
    """Damped least-squares position IK from q0 (test helper)."""
    q = np.array(q0, dtype=float)
    for _ in range(iters):
        e = p - ur5.forward_kinematics(q)
        J = np.zeros((3, 6))
        for i in range(6):
            d = np.zeros(6)
            d[i] = 1e-6
            J[:, i] = (ur5.forward_kinematics(q + d) - ur5.forward_kinematics(q - d)) / 2e-6
        q = q + J.T @ np.linalg.solve(J @ J.T + 1e-6 * np.eye(3), e)
    assert np.linalg.norm(ur5.forward_kinematics(q) - p) < 1e-9
    return q


def _margins(q):
    """(12.5d) at q, computed independently of the MPC: ellipsoid and table margins (>= 0 is safe)."""
    c, a = ellipsoid(SCENE)
    S = sphere_centres(q, SPHERES)
    r = np.array([s[4] for s in SPHERES])
    b = np.array([inflated_semi_axes(a, ri) for ri in r])
    ell = np.sum(((S - c) / b) ** 2, axis=1) - 1.0
    off_base = np.array([s[0] != 0 for s in SPHERES])
    table = (S[:, 2] - r - SCENE.table_z)[off_base]
    return ell, table


def test_the_objective_is_minus_the_sum_of_r_hat_of_12_3():
    """The Gauss-Newton residuals spell r̂ (12.3) as squares, sqrt(c1) (k(q) - p*) and sqrt(2 c2) u:
    half their squared norm must be -sum_k r̂_k, r̂ from its one home (envs.reward.quadratic_reward)."""
    mpc = TeleopMPC(P.ch12.mpc, P.ch12.reward, SCENE, DT, bound=BOUND)
    rng = np.random.default_rng(3)
    Q, U = _random_q(rng, mpc.N), rng.uniform(-1.0, 1.0, size=(mpc.N, 6))
    pref = rng.uniform(-0.6, 0.6, size=(3, mpc.N))  # column k: p* of q_{k+1} = Q[k]
    cost = float(mpc._cost(mpc._pack(Q, U), pref))
    d = np.linalg.norm(np.array([ur5.forward_kinematics(q) for q in Q]) - pref.T, axis=1)
    assert cost == pytest.approx(-np.sum(quadratic_reward(d, U, P.ch12.reward)), rel=1e-10)
    assert cost > 0


# ------------------------------------------------------------------------------------------ geometry
def test_casadi_fk_matches_numpy():
    qs = ca.SX.sym("q", 6)
    pe, S = casadi_fk(qs, SPHERES)
    f = ca.Function("f", [qs], [pe, S])
    for q in _random_q(np.random.default_rng(0), 25):
        pe_n, S_n = f(q)
        np.testing.assert_allclose(np.asarray(pe_n).ravel(), ur5.forward_kinematics(q), atol=1e-12)
        np.testing.assert_allclose(np.asarray(S_n), sphere_centres(q, SPHERES), atol=1e-12)
    # the flange (0, 0, d6) of body 5 through sphere_centres is k(q)
    q = _random_q(np.random.default_rng(1), 1)[0]
    np.testing.assert_allclose(sphere_centres(q, [(5, 0.0, 0.0, ur5.DH_D[5], 0.01)])[0],
                               ur5.forward_kinematics(q), atol=1e-12)


def _capsule_points(p0, p1, r, rng, n=4000):
    """Points on the surface (cylinder and both caps) and in the volume of a capsule."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    ax = p1 - p0
    axis = ax / np.linalg.norm(ax)
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    perp = d - (d @ axis)[:, None] * axis
    perp /= np.linalg.norm(perp, axis=1, keepdims=True)
    t = rng.uniform(0, 1, size=(n, 1))
    cyl = p0 + t * ax + r * perp
    cap0 = p0 + r * np.where((d @ axis)[:, None] <= 0, d, -d)
    cap1 = p1 + r * np.where((d @ axis)[:, None] >= 0, d, -d)
    vol = p0 + t * ax + r * rng.uniform(0, 1, size=(n, 1)) ** (1 / 3) * d
    ends = np.array([p0 - r * axis, p1 + r * axis])           # the poles of the caps
    return np.vstack([cyl, cap0, cap1, vol, ends])


def _to_body(q, b_from, b_to, pts):
    """Points given in body b_from's frame, written in body b_to's frame, at configuration q."""
    F = ur5.link_frames(q)
    T = np.linalg.inv(F[b_to]) @ F[b_from]
    return pts @ T[:3, :3].T + T[:3, 3]


def test_default_spheres_are_seven_and_cover_every_capsule():
    assert len(SPHERES) == 7
    rng = np.random.default_rng(2)
    bodies = {int(s[0]) for s in SPHERES}
    for name, b, p0, p1, r in ur5.CAPSULES:
        # the covering body: the capsule's own, or (wrist 2) the parent, in whose frame the capsule
        # is fixed because its segment lies on the joint axis between them (checked here: a capsule
        # is its segment and radius, so fixed end points make the whole capsule fixed)
        cover = b if b in bodies else b - 1
        assert cover in bodies, name
        ends = _to_body(np.zeros(6), b, cover, np.array([p0, p1], dtype=float))
        for q in _random_q(rng, 20):
            np.testing.assert_allclose(_to_body(q, b, cover, np.array([p0, p1], dtype=float)), ends,
                                       atol=1e-12, err_msg=f"{name} is not fixed in body {cover}'s frame")
        ref = _capsule_points(ends[0], ends[1], r, rng)
        own = [s for s in SPHERES if s[0] == cover]
        c = np.array([s[1:4] for s in own])
        R = np.array([s[4] for s in own])
        dist = np.linalg.norm(ref[:, None, :] - c[None, :, :], axis=2) - R[None, :]
        assert np.all(dist.min(axis=1) <= 1e-12), f"{name}: {np.sum(dist.min(axis=1) > 0)} points uncovered"
    # and, redundantly, in the base frame at random configurations with all 7 spheres
    Rall = np.array([s[4] for s in SPHERES])
    for q in _random_q(rng, 10):
        F = ur5.link_frames(q)
        S = sphere_centres(q, SPHERES)
        for name, b, p0, p1, r in ur5.CAPSULES:
            w = _capsule_points(p0, p1, r, rng, 500) @ F[b][:3, :3].T + F[b][:3, 3]
            d = np.linalg.norm(w[:, None, :] - S[None], axis=2) - Rall[None, :]
            assert np.all(d.min(axis=1) <= 1e-12), name


def test_ellipsoid_contains_box_and_inflation_is_conservative():
    c, a = ellipsoid(SCENE)
    np.testing.assert_allclose(c, SCENE.box_centre_3d)
    half = 0.5 * np.array(SCENE.box_size)
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half + c
    vals = np.sum(((corners - c) / a) ** 2, axis=1)
    np.testing.assert_allclose(vals, 1.0, atol=1e-12)           # on the surface: the smallest one
    rng = np.random.default_rng(3)
    box_pts = c + rng.uniform(-1, 1, size=(5000, 3)) * half
    assert np.all(np.sum(((box_pts - c) / a) ** 2, axis=1) <= 1.0 + 1e-12)
    # support functions: h_E(b)(n) >= h_E(a)(n) + r for every direction n, so E(a) + B(r) lies in
    # E(b) and a ball whose centre satisfies the (12.5d) condition does not meet the ellipsoid;
    # with b = a + r the inequality fails off the axes (the plain inflation is not conservative)
    n = rng.normal(size=(20000, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    h = lambda semi: np.sqrt((n ** 2) @ (np.asarray(semi) ** 2))  # noqa: E731
    for r in sorted({s[4] for s in SPHERES}):
        b = inflated_semi_axes(a, r)
        assert np.all(h(b) >= h(a) + r - 1e-12)
        assert np.max(h(a) + r - h(a + r)) > 1e-3                # a + r: a few mm inside
        assert np.prod(b) < 1.05 * np.prod(a + r)                # ... and b is barely larger
        s = c + rng.normal(size=(400, 3)) * 0.4
        s = s[np.sum(((s - c) / b) ** 2, axis=1) >= 1.0]
        d = n[:200]
        ball = (s[:, None, :] + r * d[None, :, :]).reshape(-1, 3)
        assert np.all(np.sum(((ball - c) / a) ** 2, axis=1) >= 1.0 - 1e-12)


def test_reference_predictor_is_exact_on_a_ramp():
    v = np.array([0.2, -0.1, 0.05])
    p0 = np.array([0.1, 0.4, 0.3])
    for window in (1, 3):
        pred = ReferencePredictor(DT, window)
        for t in range(8):
            p = p0 + t * DT * v
            vh = pred.update(p)
            if t < window:
                np.testing.assert_array_equal(vh, 0.0)
                np.testing.assert_allclose(pred.predict(p, 4), np.tile(p, (4, 1)))
            else:
                np.testing.assert_allclose(vh, v, atol=1e-12)
                ks = np.arange(1, 21)[:, None]
                np.testing.assert_allclose(pred.predict(p, 20), p + ks * DT * v, atol=1e-12)
        pred.reset()
        np.testing.assert_array_equal(pred.update(p0), 0.0)


# ------------------------------------------------------------------------------------------ the MPC
def _mpc(qpsol, **kw):
    return TeleopMPC(with_(P.ch12.mpc, qpsol=qpsol, **kw), P.ch12.reward, SCENE, DT, bound=BOUND)


@pytest.mark.parametrize("qpsol", QPSOLS)
def test_mpc_goes_around_the_box_and_every_plan_is_feasible(qpsol):
    start, target = np.array([-0.35, 0.42, 0.0]), np.array([0.35, 0.42, 0.0])
    # the straight path of the flange crosses the box
    c, half = np.array(SCENE.box_centre_3d), 0.5 * np.array(SCENE.box_size)
    seg = start + np.linspace(0, 1, 101)[:, None] * (target - start)
    assert np.any(np.all(np.abs(seg - c) <= half, axis=1))
    q = _ik(start, ur5.home_qpos())
    ell, tab = _margins(q)
    assert ell.min() > 0 and tab.min() > 0
    mpc = _mpc(qpsol)
    mpc.reset(q)
    vmax = ur5.velocity_limits()
    radii = np.array([s[4] for s in SPHERES])
    min_ell = np.inf
    for _ in range(60):
        u = mpc.act(q, target)
        st, plan = mpc.last_stats, mpc.plan
        assert not st["fallback"] and not st["qp_failed"], st
        assert st["violation"] <= 1e-6
        np.testing.assert_array_equal(u, plan.u[0])
        np.testing.assert_array_equal(plan.q[0], q)                           # (12.5b)
        np.testing.assert_allclose(plan.q[1:], plan.q[:-1] + DT * plan.u, rtol=0, atol=1e-12)  # (12.5c)
        assert np.all(np.abs(plan.u) <= vmax)
        for qk in plan.q[1:]:                                                   # (12.5d), k = 1..N
            ell, tab = _margins(qk)
            assert ell.min() >= -1e-6 and tab.min() >= -1e-6
            min_ell = min(min_ell, ell.min())
            # what (12.5d) stands for: every sphere clear of the box itself
            S = sphere_centres(qk, SPHERES)
            gap = np.linalg.norm(np.maximum(np.abs(S - c) - half, 0.0), axis=1) - radii
            assert gap.min() > 0
        q = q + DT * u
    assert min_ell < 1e-3                                  # the box constraint was active
    assert ur5.forward_kinematics(q)[0] > 0.15             # ... and the flange got past the box


@pytest.mark.parametrize("qpsol", QPSOLS)
def test_mpc_tracks_a_reachable_target(qpsol):
    q = ur5.home_qpos()
    target = ur5.forward_kinematics(q) + np.array([0.0, 0.10, -0.05])
    mpc = _mpc(qpsol)
    mpc.reset(q)
    errs = [np.linalg.norm(ur5.forward_kinematics(q) - target)]
    for _ in range(200):
        q = q + DT * mpc.act(q, target)
        assert mpc.last_stats["violation"] <= 1e-6
        errs.append(np.linalg.norm(ur5.forward_kinematics(q) - target))
    # slow but steady: with c1 = 1000, c2 = 200 and N = 20 the static error decays by only ~1 % a
    # step once small (the action penalty dominates); 0.112 m -> about 0.011 m in 10 s
    assert np.all(np.diff(errs) < 0)
    assert errs[-1] < 0.015 and errs[-1] < 0.15 * errs[0], errs[-1]


def test_qp_solvers_and_condensing_agree():
    q = _ik(np.array([-0.3, 0.42, 0.05]), ur5.home_qpos())
    target = np.array([0.3, 0.42, 0.0])
    us = []
    for qpsol, condensed in (("qpoases", True), ("qpoases", False), ("osqp", False)):
        mpc = TeleopMPC(with_(P.ch12.mpc, qpsol=qpsol), P.ch12.reward, SCENE, DT, condensed=condensed, bound=BOUND)
        mpc.reset(q)
        qq = q.copy()
        for _ in range(5):
            qq = qq + DT * mpc.act(qq, target)
        us.append(mpc.plan.u)
    np.testing.assert_allclose(us[1], us[0], atol=1e-6)
    np.testing.assert_allclose(us[2], us[0], atol=1e-6)


@pytest.mark.parametrize("qpsol", QPSOLS)
def test_infeasible_start_falls_back_without_raising(qpsol):
    q = _ik(np.array([-0.05, 0.42, 0.02]), ur5.home_qpos())      # flange inside the box
    assert _margins(q)[0].min() < -0.5
    mpc = _mpc(qpsol)
    mpc.reset(q)
    for _ in range(3):
        u = mpc.act(q, np.array([0.3, 0.42, 0.0]))
        st = mpc.last_stats
        assert st["qp_failed"] and st["fallback"]
        np.testing.assert_array_equal(u, 0.0)                       # no previous plan: stand still
        assert st["violation"] > 0                                  # reported, not hidden
        q = q + DT * u
    # a failure after a good step falls back on the previous plan, shifted
    # (after failures the same solver recovers: the QP memory is not left broken)
    q = _ik(np.array([-0.35, 0.42, 0.0]), ur5.home_qpos())
    target = np.array([0.35, 0.42, 0.0])
    mpc.reset(q)
    mpc.act(q, target)
    assert not mpc.last_stats["qp_failed"]
    prev = mpc.plan.u.copy()
    assert np.abs(prev[1]).max() > 0
    q_bad = _ik(np.array([-0.05, 0.42, 0.02]), ur5.home_qpos())
    u = mpc.act(q_bad, target)
    assert mpc.last_stats["fallback"] and mpc.last_stats["failed"]
    np.testing.assert_array_equal(u, prev[1])
    np.testing.assert_array_equal(mpc.plan.u[-1], 0.0)
    assert mpc.last_stats["solve_s"] > 0
    u = mpc.act(q, target)                                           # feasible again
    assert not mpc.last_stats["qp_failed"] and mpc.last_stats["violation"] <= 1e-6


def test_the_action_bound_of_the_task_bounds_the_mpc_too():
    """ch12.env.action_bound caps the MPC's u as it caps the DRL agent's action (D12.5): the plan
    keeps within it and a far target saturates it."""
    mpc = TeleopMPC(P.ch12.mpc, P.ch12.reward, SCENE, DT, bound=0.5)
    np.testing.assert_array_equal(mpc.vmax, np.minimum(0.5, ur5.velocity_limits()))
    q = _ik(np.array([-0.35, 0.42, 0.0]), ur5.home_qpos())
    mpc.reset(q)
    peak = 0.0
    for _ in range(8):
        u = mpc.act(q, np.array([0.35, 0.42, 0.3]))
        assert np.all(np.abs(mpc.plan.u) <= 0.5 + 1e-9)
        peak = max(peak, float(np.abs(u).max()))
        q = q + DT * u
    assert peak > 0.45  # the bound is what limits it
    with pytest.raises(ValueError, match="ch12.env.action_bound"):
        TeleopMPC(P.ch12.mpc, P.ch12.reward, SCENE, DT, bound="fast")
