"""Structural properties of the planar models of Chapter 5 (Table 5.1; Appendix A, Table A.1).

Both robots are built from ``params.yaml``. For each: B(q) symmetric positive definite, dB = the
partial derivatives of B, C from Christoffel symbols (dB/dt - 2C skew, C qd = the Coriolis vector
of the Lagrangian), g = dU/dq for an explicit potential U, conservation of energy of the
unforced frictionless arm, plus the Comau's resolved B_23, the forward kinematics at q = 0 and
the compiled Cholesky solver.

Potential-energy conventions checked here (read off the gravity kernels of
``selfconf.robots.planar``):

* VGA arm (angles from the horizontal, gravity along -y):
  U(q) = grav [(m1 l1 + m2 a1) sin q1 + m2 l2 sin(q1 + q2)] = grav (m1 y_c1 + m2 y_c2),
  the heights of the two centres of mass.
* Comau, ``zero_pose = "upright"`` (q = 0 points up, g = -(A.5)):
  U(q) = +[g4' cos q1 + grav (gamma5 cos(q1+q2) + gamma6 cos(q1+q2+q3))], with g4' = gamma4
  ((A.5) as printed, ``gravity_on_gamma4 = False``) or grav gamma4 (True): U is largest at q = 0,
  the upright pose is an unstable equilibrium.
* Comau, ``zero_pose = "hanging"``: U is the negative of the above, smallest at q = 0 (stable).
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from selfconf.config import load_params
from selfconf.robots.planar import VGA, comau_planar, solve_spd, vga_arm

ROOT = Path(__file__).resolve().parents[1]
N_STATES = 200
H = 1e-6  # central finite-difference step (rad)


@pytest.fixture(scope="module")
def params():
    return load_params(ROOT / "params.yaml")


def _comau_cfg(params, **changes):
    cfg = params.ch5.comau.robot
    return cfg.model_copy(update=changes) if changes else cfg


@pytest.fixture(scope="module", params=["vga", "comau"])
def robot_case(request, params):
    """(name, robot, constant reduction ratios k_r)."""
    if request.param == "vga":
        cfg = params.ch5.vga.robot
        return "vga", vga_arm(cfg), np.full(2, cfg.k_r_nominal)
    cfg = params.ch5.comau.robot
    return "comau", comau_planar(cfg), np.array(cfg.k_r, float)


def potential(robot, q) -> float:
    """U(q) implied by the gravity kernels (see the module docstring for the conventions)."""
    q = np.asarray(q, float)
    rp = robot.rp
    if robot.robot == VGA:
        a1, l1, l2, m1, m2, grav = rp[0], rp[2], rp[3], rp[4], rp[5], rp[8]
        return grav * ((m1 * l1 + m2 * a1) * math.sin(q[0]) + m2 * l2 * math.sin(q[0] + q[1]))
    g4, g5, g6, sgrav, sgrav4 = rp[3], rp[4], rp[5], rp[9], rp[10]  # sgrav = -grav if upright
    return -(sgrav4 * g4 * math.cos(q[0])
             + sgrav * (g5 * math.cos(q[0] + q[1]) + g6 * math.cos(q[0] + q[1] + q[2])))


def kinetic(robot, q, qd, k_r) -> float:
    qd = np.asarray(qd, float)
    return 0.5 * qd @ robot.B(q, k_r) @ qd


def _states(n, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform(-math.pi, math.pi, (N_STATES, n)), rng.normal(0.0, 2.0, (N_STATES, n))


def _fd_grad(f, q, h=H):
    q = np.asarray(q, float)
    out = []
    for k in range(q.size):
        dq = np.zeros_like(q)
        dq[k] = h
        out.append((f(q + dq) - f(q - dq)) / (2 * h))
    return np.array(out)


def test_inertia_symmetric_positive_definite(robot_case):
    _, robot, k_r = robot_case
    Q, _ = _states(robot.n, 1)
    for q in Q:
        for B in (robot.B(q), robot.B(q, k_r)):
            np.testing.assert_array_equal(B, B.T)
            assert np.linalg.eigvalsh(B).min() > 0.0
        # the rotor terms k_r^2 J_m are added on the diagonal only
        np.testing.assert_allclose(robot.B(q, k_r) - robot.B(q), np.diag(k_r**2 * robot.J_m), atol=1e-12)


def test_dB_matches_finite_differences(robot_case):
    _, robot, _ = robot_case
    Q, _ = _states(robot.n, 2)
    for q in Q:
        dB = robot.dB(q)
        fd = _fd_grad(robot.B, q)
        scale = np.abs(robot.B(q)).max()
        np.testing.assert_allclose(dB, fd, rtol=0, atol=1e-7 * scale)
        for k in range(robot.n):
            np.testing.assert_array_equal(dB[k], dB[k].T)


def test_dBdt_minus_2C_is_skew_symmetric(robot_case):
    _, robot, _ = robot_case
    Q, QD = _states(robot.n, 3)
    for q, qd in zip(Q, QD):
        dB = robot.dB(q)
        Bdot = np.einsum("kij,k->ij", dB, qd)
        N = Bdot - 2.0 * robot.C(q, qd)
        scale = np.abs(Bdot).max() + 1.0
        np.testing.assert_allclose(N + N.T, 0.0, atol=1e-12 * scale)


def test_coriolis_vector_from_lagrangian(robot_case):
    """C(q, qd) qd = dB/dt qd - 1/2 d/dq (qd^T B(q) qd), the velocity terms of Euler-Lagrange."""
    _, robot, _ = robot_case
    Q, QD = _states(robot.n, 4)
    for q, qd in zip(Q, QD):
        Bdot = (robot.B(q + H * qd) - robot.B(q - H * qd)) / (2 * H)  # dB/dt by differences
        grad_T = _fd_grad(lambda x: qd @ robot.B(x) @ qd, q)
        expected = Bdot @ qd - 0.5 * grad_T
        got = robot.C(q, qd) @ qd
        scale = np.abs(robot.B(q)).max() * (np.abs(qd).max() ** 2 + 1.0)
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-7 * scale)


def _gravity_variants(params):
    cfg = params.ch5.vga.robot
    yield "vga", vga_arm(cfg)
    for pose in ("upright", "hanging"):
        for g4 in (False, True):
            yield f"comau-{pose}-g4{g4}", comau_planar(_comau_cfg(params, zero_pose=pose, gravity_on_gamma4=g4))


def test_gravity_is_gradient_of_potential(params):
    for name, robot in _gravity_variants(params):
        Q, _ = _states(robot.n, 5)
        for q in Q:
            fd = _fd_grad(lambda x: potential(robot, x), q)
            scale = np.abs(robot.g(q)).max() + 1.0
            np.testing.assert_allclose(robot.g(q), fd, rtol=0, atol=1e-7 * scale, err_msg=name)


def test_comau_zero_pose_sign_convention(params):
    """Upright: q = 0 is the top of the potential (unstable); hanging: the bottom (stable)."""
    for pose, sign in (("upright", -1.0), ("hanging", +1.0)):
        robot = comau_planar(_comau_cfg(params, zero_pose=pose))
        q0 = np.zeros(3)
        np.testing.assert_allclose(robot.g(q0), 0.0, atol=1e-12)
        hess = _fd_grad(robot.g, q0, h=1e-5)
        eig = np.linalg.eigvalsh(0.5 * (hess + hess.T))
        assert np.all(sign * eig > 0), (pose, eig)
        # tilt link 3 by +0.1 rad: upright, gravity pulls it further (the holding torque g_3 is
        # negative and U drops); hanging, it swings back (g_3 positive, U rises)
        tilt = np.array([0.0, 0.0, 0.1])
        assert sign * robot.g(tilt)[2] > 0
        assert sign * (potential(robot, tilt) - potential(robot, q0)) > 0
    up = comau_planar(_comau_cfg(params, zero_pose="upright"))
    assert potential(up, np.zeros(3)) > potential(up, np.array([math.pi, 0.0, 0.0]))


def _rk4_energy_drift(robot, k_r, q0, qd0, dt=1e-3, t_end=1.0):
    def f(x):
        n = robot.n
        q, qd = x[:n], x[n:]
        return np.concatenate([qd, robot.forward_dynamics(q, qd, np.zeros(n), k_r)])

    def energy(x):
        n = robot.n
        return kinetic(robot, x[:n], x[n:], k_r) + potential(robot, x[:n])

    x = np.concatenate([q0, qd0]).astype(float)
    E0 = energy(x)
    E = [E0]
    T = [kinetic(robot, x[: robot.n], x[robot.n:], k_r)]
    for _ in range(int(round(t_end / dt))):
        k1 = f(x)
        k2 = f(x + 0.5 * dt * k1)
        k3 = f(x + 0.5 * dt * k2)
        k4 = f(x + dt * k3)
        x = x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        E.append(energy(x))
        T.append(kinetic(robot, x[: robot.n], x[robot.n:], k_r))
    E = np.array(E)
    return np.abs(E - E0).max() / (np.max(T) + abs(E0)), np.ptp(T) / np.max(T)


def test_energy_conserved_without_input_and_friction(robot_case):
    """tau = 0, F_v = F_s = 0, constant k_r: T + U is conserved along the exact flow (RK4, 1 ms)."""
    name, robot, k_r = robot_case
    robot = dataclasses.replace(robot, F_v=np.zeros(robot.n), F_s=np.zeros(robot.n))
    q0 = np.array([0.3, -0.4]) if name == "vga" else np.array([0.2, -0.3, 0.5])
    qd0 = np.array([0.8, -1.0]) if name == "vga" else np.array([0.5, -0.6, 1.0])
    # the configured ratios (rotor inertia dominant) and k_r = 1 (link dynamics, hence C, dominant)
    for kr in (k_r, np.ones(robot.n)):
        drift, swing = _rk4_energy_drift(robot, kr, q0, qd0)
        assert drift < 1e-6, (kr, drift)
        assert swing > 0.1  # non-trivial motion: the kinetic energy changes along the run


def test_comau_B23_resolved_typo(params):
    """B_23 = gamma_1 + gamma_6 l_2 cos q_3 (the typo of (A.2) resolved), independent of q1, q2."""
    cfg = params.ch5.comau.robot
    robot = comau_planar(cfg)
    g1, g6, l2 = cfg.gamma[0], cfg.gamma[5], cfg.l[1]
    Q, _ = _states(3, 6)
    for q in Q:
        B = robot.B(q)
        assert B[1, 2] == pytest.approx(g1 + g6 * l2 * math.cos(q[2]), rel=1e-14, abs=1e-14)
        assert B[2, 1] == B[1, 2]
        assert B[2, 2] == pytest.approx(g1)


def test_forward_kinematics_at_zero(params):
    for pose, sign in (("upright", 1.0), ("hanging", -1.0)):
        cfg = _comau_cfg(params, zero_pose=pose)
        robot = comau_planar(cfg)
        np.testing.assert_allclose(robot.fk(np.zeros(3)), [0.0, sign * sum(cfg.l)], atol=1e-15)
    vcfg = params.ch5.vga.robot
    vga = vga_arm(vcfg)
    np.testing.assert_allclose(vga.fk(np.zeros(2)), [sum(vcfg.a), 0.0], atol=1e-15)  # horizontal
    np.testing.assert_allclose(vga.fk([math.pi / 2, 0.0]), [0.0, sum(vcfg.a)], atol=1e-12)  # vertical
    # vectorised over leading axes
    assert vga.fk(np.zeros((5, 2))).shape == (5, 2)


@pytest.mark.parametrize("n", [2, 3])
def test_solve_spd_matches_numpy(n):
    rng = np.random.default_rng(10 + n)
    for _ in range(200):
        M = rng.normal(size=(n, n))
        A = M @ M.T + 0.1 * np.eye(n)
        b = rng.normal(size=n)
        x = np.zeros(n)
        solve_spd(A, b, x)
        np.testing.assert_allclose(x, np.linalg.solve(A, b), rtol=1e-10, atol=1e-12)
