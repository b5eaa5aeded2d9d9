"""Closed-loop properties of the compiled switched ISM / ADRC controller (Secs 5.3-5.6).

Short runs only (at most 24,000 steps each). The "true" matched perturbation is recomputed here
from the logged state with the Python model (never from the controller's own signals):

* decentralized: m qdd = tau - d with m_j = k_rj^2 J_mj + B_jj(q_bar) and
  d = (B_p(q) - diag m) qdd + n(q, qd); ISM estimates d / W (W = 1 torque domain, m acceleration
  domain), ADRC estimates d;
* centralized: eta = B_hat^-1 ((B_p - B_hat) qdd + n - n_hat), n - n_hat = e_f (F_v qd + F_s sgn qd)
  with e_f = ``friction_model_error``.

With those, Sigma_dot = (d - W u_1) / m (dec.) or eta - u_1 (cen.), the law stated in
``selfconf.control.switched``, is checked step by step, then the consequences: sliding from t = 0
when Theorem 2's hypothesis |d| < K W holds, the estimate recovers the perturbation (Theorem 3;
ESO for ADRC), the dwell time, bumpless transfer, the sign/units of eta_hat.
"""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from selfconf.chapters.ch05.experiments import run_case, sliding_band
from selfconf.config import deg2rad, load_params
from selfconf.control.cases import CaseSetup, comau_example, vga_case
from selfconf.control.switched import Reference, simulate
from selfconf.robots.planar import comau_planar

ROOT = Path(__file__).resolve().parents[1]


# ---------------------------------------------------------------------------------------------
# fixtures and helpers
# ---------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def params():
    return load_params(ROOT / "params.yaml")


def vga_setup(params, t_end=2.0, reference_rad=None) -> tuple[CaseSetup, object]:
    v = params.ch5.vga
    upd = {"sim": v.sim.model_copy(update={"t_end": t_end})}
    if reference_rad is not None:
        upd["reference_rad"] = reference_rad
    cfg = v.model_copy(update=upd)
    return vga_case(cfg), cfg.control


def truncate(setup: CaseSetup, n_steps: int) -> CaseSetup:
    r = setup.reference
    ref = Reference(*(np.ascontiguousarray(a[:n_steps]) for a in (r.q, r.qd, r.qdd)))
    k_r = None if setup.k_r is None else np.ascontiguousarray(setup.k_r[:n_steps])
    return dataclasses.replace(setup, reference=ref, k_r=k_r)


def comau_const_velocity(params, n_steps=10_000, robot=None) -> CaseSetup:
    """Comau tracking q* = q_a + w t (qdd* = 0) from rest at q_a: after the start-up every joint
    moves at constant velocity, so sgn(qd) is constant and the friction perturbation known."""
    c = params.ch5.comau
    dt = c.sim.dt
    t = np.arange(n_steps) * dt
    qa = np.array(deg2rad([10.0, 20.0, 80.0]))
    w = np.array([0.2, 0.2, -0.2])
    ref = Reference(qa + t[:, None] * w, np.tile(w, (n_steps, 1)), np.zeros((n_steps, 3)))
    return CaseSetup(robot or comau_planar(c.robot), ref, qa, dt, None, np.array(c.robot.k_r, float))


def comau_hold(params, n_steps=10_000, robot=None) -> CaseSetup:
    """Comau holding q* = q0 = (12, 0, 90) deg (the Example 1 start) at rest."""
    c = params.ch5.comau
    qh = np.array(deg2rad([12.0, 0.0, 90.0]))
    z = np.zeros((n_steps, 3))
    ref = Reference(np.tile(qh, (n_steps, 1)), z, z.copy())
    return CaseSetup(robot or comau_planar(c.robot), ref, qh, c.sim.dt, None, np.array(c.robot.k_r, float))


def k_r_of(setup: CaseSetup) -> np.ndarray:
    n_steps, n = setup.reference.q.shape
    return setup.k_r if setup.k_r is not None else np.broadcast_to(setup.k_r_nominal, (n_steps, n))


def true_perturbation(setup: CaseSetup, ctrl, res, mode: str, method: str = "ism") -> np.ndarray:
    """The matched perturbation, in the units of ``logs["eta"]`` for ``mode`` and ``method``
    (needs ``log_every = 1``)."""
    rob = setup.robot
    L = res.logs
    assert L["q"].shape[0] == setup.reference.q.shape[0], "needs log_every = 1"
    B_bar = np.diag(rob.B(setup.reference.q[0]))
    fe = ctrl.friction_model_error
    out = np.zeros_like(L["q"])
    for k in range(out.shape[0]):
        q, qd, qdd, kr = L["q"][k], L["qd"][k], L["qdd"][k], L["k_r"][k]
        Bp = rob.B(q, kr)
        fr = rob.friction(qd)
        n = rob.C(q, qd) @ qd + fr + rob.g(q)
        if mode == "dec":
            m = kr**2 * rob.J_m + B_bar
            d = (Bp - np.diag(m)) @ qdd + n
            W = 1.0 if (ctrl.dec_domain == "torque" or method == "adrc") else m
            out[k] = d / W
        else:
            Bh = rob.B(q, setup.k_r_nominal)
            out[k] = np.linalg.solve(Bh, (Bp - Bh) @ qdd + fe * fr)
    return out


def lpf(x: np.ndarray, dt: float, mu: float) -> np.ndarray:
    """The estimator's own discrete filter (5.49): y_{k+1} = y_k + dt/mu (x_k - y_k), y_0 = 0."""
    y = np.zeros_like(x)
    a = dt / mu
    for k in range(x.shape[0] - 1):
        y[k + 1] = y[k] + a * (x[k] - y[k])
    return y


def relay_gain(ctrl, mode: str) -> np.ndarray:
    """The relay amplitude K in the estimator's units: Theorem 2 asks |eta| < K there
    (|d / W| < K_1 dec., |eta_2| < K_2 cen.)."""
    return np.asarray(ctrl.cen.K if mode == "cen" else ctrl.dec.K, float)


# ---------------------------------------------------------------------------------------------
# the plant and the ISM law, step by step
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("mode", ["dec", "cen"])
def test_plant_is_the_model_integrated_by_semi_implicit_euler(params, mode):
    setup, ctrl = vga_setup(params, t_end=0.5)
    res = run_case(setup, ctrl, mode)
    L, dt = res.logs, setup.dt
    for k in range(0, L["q"].shape[0], 50):
        qdd = setup.robot.forward_dynamics(L["q"][k], L["qd"][k], L["tau"][k], L["k_r"][k])
        np.testing.assert_allclose(L["qdd"][k], qdd, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(L["qd"][1:], L["qd"][:-1] + dt * L["qdd"][:-1], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(L["q"][1:], L["q"][:-1] + dt * L["qd"][1:], rtol=1e-12, atol=1e-12)


def _sigma_law_residual(setup, ctrl, mode, res):
    """Sigma_{k+1} - Sigma_k - [dt (eta_k - K sgn Sigma_k) + R_k] with the reference-consistency
    term R_k = lam (dqr - dt qd*_k) - lam dt^2 qdd_k + (dqd* - dt qdd*_k) of semi-implicit Euler."""
    L, dt = res.logs, setup.dt
    lam = np.asarray(ctrl.S_lambda, float)
    K = relay_gain(ctrl, mode)
    eta = true_perturbation(setup, ctrl, res, mode)
    S = L["Sigma"]
    if mode == "dec":  # eta = d / W: Sigma_dot = (d - W u_1) / m = (W / m) (eta - u_1)
        m = L["k_r"] ** 2 * setup.robot.J_m + np.diag(setup.robot.B(setup.reference.q[0]))
        gain = np.ones_like(m) if ctrl.dec_domain == "acceleration" else 1.0 / m
    else:
        gain = np.ones_like(S)
    R = (lam * (np.diff(L["qr"], axis=0) - dt * L["qdr"][:-1]) - lam * dt**2 * L["qdd"][:-1]
         + np.diff(L["qdr"], axis=0) - dt * L["qddr"][:-1])
    pred = dt * gain[:-1] * (eta[:-1] - K * np.sign(S[:-1])) + R
    return np.diff(S, axis=0) - pred, dt * (gain * (np.abs(eta) + K)).max(0)


@pytest.mark.parametrize("mode", ["dec", "cen"])
@pytest.mark.parametrize("case", ["vga", "comau"])
def test_sigma_obeys_the_ism_law(params, case, mode):
    """Sigma_dot = (d - W u_1) / m (dec.) / eta - u_1 (cen.), to rounding, at every step, also
    while sliding is lost (the VGA 10-rad step, where the relay saturates)."""
    if case == "vga":
        setup, ctrl = vga_setup(params, t_end=1.0)
    else:
        setup, ctrl = truncate(comau_example(params.ch5.comau, "ex1"), 6000), params.ch5.comau.control
    res = run_case(setup, ctrl, mode)
    resid, step_scale = _sigma_law_residual(setup, ctrl, mode, res)
    assert np.abs(resid).max(0).max() < 1e-9 * step_scale.max(), (np.abs(resid).max(0), step_scale)


# ---------------------------------------------------------------------------------------------
# (a) ISM: Sigma(0) = 0 and sliding from t = 0 (Theorem 2)
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("mode", ["dec", "cen"])
def test_sigma_is_zero_at_t0(params, mode):
    setup, ctrl = vga_setup(params, t_end=0.2)
    res = run_case(setup, ctrl, mode)
    assert np.all(res.logs["Sigma"][0] == 0.0)
    assert np.all(res.logs["s"][0] == 10.0)  # s(0) = lambda e(0) itself is far from zero


@pytest.mark.parametrize("case", ["vga", "comau"])
def test_logged_ism_signals_are_simultaneous(params, case):
    """Every logged sample k holds the signals of the same instant t_k: Sigma = s + phi and
    J = RMS_j(eta) (5.36), to rounding. (Fails: phi and eta are logged after the k-th controller
    update, i.e. at t_k + dt, while Sigma, s, J, tau are those of t_k.)"""
    if case == "vga":
        setup, ctrl = vga_setup(params, t_end=0.5)
    else:
        setup, ctrl = truncate(comau_example(params.ch5.comau, "ex1"), 4000), params.ch5.comau.control
    res = run_case(setup, ctrl, "dec")
    L = res.logs
    np.testing.assert_allclose(L["Sigma"], L["s"] + L["phi"], rtol=0, atol=1e-9 * (1 + np.abs(L["s"]).max()))
    np.testing.assert_allclose(res.J, np.sqrt((L["eta"] ** 2).mean(1)), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("mode", ["dec", "cen"])
def test_vga_sliding_from_t0_when_theorem2_holds(params, mode):
    """VGA arm (varying k_r) with a 0.5 rad step: |eta| < K along the run (Theorem 2's hypothesis,
    checked from the logged state), so max |Sigma| over the whole run, t = 0 included, stays within
    the discrete sliding band 2 dt K of ``experiments.sliding_band``."""
    setup, ctrl = vga_setup(params, t_end=2.0, reference_rad=0.5)
    res = run_case(setup, ctrl, mode)
    eta = true_perturbation(setup, ctrl, res, mode)
    assert np.all(np.abs(eta).max(0) < 0.9 * relay_gain(ctrl, mode))  # hypothesis
    band = sliding_band(setup, ctrl)
    np.testing.assert_array_less(np.abs(res.logs["Sigma"]).max(0), band)
    np.testing.assert_array_less(res.summary["max_abs_Sigma"], band)
    assert max(res.summary["final_abs_error"]) < 1e-3


def test_vga_10rad_step_violates_theorem2_at_start(params):
    """The configured VGA case (10 rad step, K = 100): at t = 0 the perturbation is several times
    K (|d/m| ~ 7.6 K on joint 1 in dec., |eta| ~ 16 K on joint 2 in cen.), so sliding cannot hold
    from t = 0 and Sigma overshoots (the thesis notes "an overshoot ... at the beginning", Fig 5.6).
    Centralized, sliding is recovered after the transient: max |Sigma| (t >= 0.5 s) < band."""
    setup, ctrl = vga_setup(params, t_end=2.0)
    band = sliding_band(setup, ctrl)
    for mode in ("dec", "cen"):
        res = run_case(setup, ctrl, mode)
        eta = true_perturbation(setup, ctrl, res, mode)
        assert np.abs(eta[0]).max() > 5 * relay_gain(ctrl, mode).max()
        assert np.abs(res.logs["Sigma"]).max() > 10 * band.max()
        if mode == "cen":
            np.testing.assert_array_less(res.summary["max_abs_Sigma_after_transient"], band)


# ---------------------------------------------------------------------------------------------
# (b), (e) the estimate recovers a known perturbation (Theorem 3; ESO)
# ---------------------------------------------------------------------------------------------
WINDOW_T0 = 0.25  # s: 25 mu and 75 / omega_o after the start


@pytest.mark.parametrize("method", ["ism", "adrc"])
@pytest.mark.parametrize("mode", ["cen", "dec"])
def test_estimate_recovers_known_perturbation(params, mode, method):
    """Comau at constant joint velocity (0.2 rad/s). cen.: the only perturbation is the 5 %
    friction error of n_hat, eta = B^-1 (0.05 (F_v qd + F_s sgn qd)); dec. (torque domain):
    eta = d = (B_p - m) qdd + n. The window mean (t >= 0.25 s) of logs["eta"] equals that of the
    truth within 1 % (ISM: truth passed through the estimator's filter, mean over the window
    = mean of the equivalent control; ADRC: pointwise within 1 % of max |eta|, no ripple)."""
    c = params.ch5.comau
    ctrl = c.control.model_copy(update={"friction_model_error": 0.05})
    setup = comau_const_velocity(params)
    res = simulate(setup.robot, ctrl, setup.reference, setup.dt, setup.q0,
                   k_r_nominal=setup.k_r_nominal, mode=mode, method=method)
    eta_hat = res.logs["eta"]
    truth = true_perturbation(setup, ctrl, res, mode, method)
    win = res.t >= WINDOW_T0
    np.testing.assert_array_less(0.19, np.abs(res.logs["qd"][win]))  # moving, sgn(qd) constant
    scale = np.abs(truth[win]).max()
    assert scale > (0.05 if mode == "cen" else 5.0)  # a perturbation worth estimating
    ref = lpf(truth, setup.dt, ctrl.mu) if method == "ism" else truth
    np.testing.assert_allclose(eta_hat[win].mean(0), ref[win].mean(0), rtol=0.01, atol=0.005 * scale)
    # and against the unfiltered truth, "within a few %"
    np.testing.assert_allclose(eta_hat[win].mean(0), truth[win].mean(0), rtol=0.02, atol=0.01 * scale)
    if method == "adrc":
        assert np.abs(eta_hat[win] - truth[win]).max() < 0.01 * scale
    if mode == "cen":  # explicitly: B^-1 (e_f friction)
        q, qd = res.logs["q"][-1], res.logs["qd"][-1]
        expect = np.linalg.solve(setup.robot.B(q, setup.k_r_nominal), 0.05 * setup.robot.friction(qd))
        np.testing.assert_allclose(truth[-1], expect, rtol=1e-6, atol=1e-6 * scale)


# ---------------------------------------------------------------------------------------------
# (f) sign and units of eta_hat
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("method", ["ism", "adrc"])
def test_eta_at_rest_is_the_holding_torque(params, method):
    """Comau, dec. structure in the torque domain, holding q* = (12, 0, 90) deg: at rest eta_hat is
    the static torque the controller must supply, g(q*) (N m, same sign as tau; g_3 = -3.04 N m
    here), within 1 % (window mean). Friction is zero at rest: the robot has its Coulomb term
    removed (F_s = 0), since with sgn(qd) a dithering qd ~ 1e-4 rad/s makes the static friction
    torque anything in [-F_s, F_s]; the viscous term F_v qd is kept and vanishes."""
    assert params.ch5.comau.control.dec_domain == "torque"
    base = comau_planar(params.ch5.comau.robot)
    robot = dataclasses.replace(base, F_s=np.zeros(3))
    setup = comau_hold(params, robot=robot)
    ctrl = params.ch5.comau.control
    res = simulate(robot, ctrl, setup.reference, setup.dt, setup.q0, k_r_nominal=setup.k_r_nominal,
                   mode="dec", method=method)
    win = res.t >= WINDOW_T0
    assert np.abs(res.logs["qd"][win]).max() < 1e-3  # at rest
    g = robot.g(setup.reference.q[0])
    assert g[2] < -3.0  # link 3 beyond the horizontal: it must be held back
    eta = res.logs["eta"][win].mean(0)
    np.testing.assert_allclose(eta[2], g[2], rtol=0.01)
    np.testing.assert_allclose(eta, g, rtol=0.01)
    # the torque itself is the holding torque (sign convention of tau, eta and g agree)
    np.testing.assert_allclose(res.logs["tau"][win].mean(0), g, rtol=0.01)


# ---------------------------------------------------------------------------------------------
# (c) dwell time; (d) bumpless transfer
# ---------------------------------------------------------------------------------------------
def _forced_switching(params, T_dw=0.05):
    """Comau Example 1, first 0.5 s, thresholds that always ask for a switch: P_up tiny (dec ->
    cen whenever allowed), P_down huge (cen -> dec whenever allowed)."""
    c = params.ch5.comau
    sw = c.control.switching.model_copy(update={"P_up": 1e-9, "P_down": 1e9, "T_dw": T_dw, "sigma0": 1})
    ctrl = c.control.model_copy(update={"switching": sw})
    return truncate(comau_example(c, "ex1"), 10_000), ctrl


def _check_dwell(res, T_dw):
    times = np.array(res.summary["switch_times"])
    assert times.size > 0
    assert times[0] >= T_dw - 1e-9
    assert np.all(np.diff(times) >= T_dw - 1e-9)
    # the logged structure changes exactly at the reported switches (within the run)
    idx = np.flatnonzero(np.diff(res.sigma)) + 1
    inside = times < res.t[-1] + 0.5 * (res.t[1] - res.t[0])
    np.testing.assert_allclose(res.t[idx], times[inside], atol=1e-9)
    np.testing.assert_array_equal(res.sigma[idx], np.array(res.summary["switch_to"])[inside])
    return times


def test_vga_case_respects_dwell_time(params):
    setup, ctrl = vga_setup(params, t_end=12.0)
    res = run_case(setup, ctrl, "sw")
    times = _check_dwell(res, ctrl.switching.T_dw)
    assert res.sigma[0] == ctrl.switching.sigma0 == 2
    assert len(times) >= 3


@pytest.mark.parametrize("method", ["ism", "adrc"])
def test_forced_switching_waits_for_dwell_time(params, method):
    setup, ctrl = _forced_switching(params)
    T_dw = ctrl.switching.T_dw
    res = run_case(setup, ctrl, "sw", method)
    times = _check_dwell(res, T_dw)
    # the thresholds want a switch at every step, so it happens exactly each time it is allowed
    np.testing.assert_allclose(times, T_dw * np.arange(1, times.size + 1), atol=1e-9)
    # every allowed instant strictly inside the run (a switch decided after the last step never acts)
    assert times.size == int(round(setup.reference.q.shape[0] * setup.dt / T_dw)) - 1
    for mode, sigma in (("dec", 1), ("cen", 2)):
        r = run_case(setup, ctrl, mode, method)
        assert r.summary["switch_times"] == [] and np.all(r.sigma == sigma)


def _typical_step(tau):
    return np.median(np.abs(np.diff(tau, axis=0)), axis=0)


def _naive_torque(setup, ctrl, res, i):
    """The torque of the entering structure at switch index i had its estimate started at zero."""
    rob, L = setup.robot, res.logs
    q, qd, kr = L["q"][i], L["qd"][i], L["k_r"][i]
    e, ed, qddr = L["qr"][i] - q, L["qdr"][i] - qd, L["qddr"][i]
    if res.sigma[i] == 1:
        m = kr**2 * rob.J_m + np.diag(rob.B(setup.reference.q[0]))
        W = 1.0 if ctrl.dec_domain == "torque" else m
        return m * qddr + W * (np.asarray(ctrl.dec.K_D) * ed + np.asarray(ctrl.dec.K_P) * e)
    nh = rob.C(q, qd) @ qd + (1.0 - ctrl.friction_model_error) * rob.friction(qd) + rob.g(q)
    u0 = qddr + np.asarray(ctrl.cen.K_D) * ed + np.asarray(ctrl.cen.K_P) * e
    return rob.B(q, setup.k_r_nominal) @ u0 + nh


@pytest.mark.parametrize("case", ["vga", "comau-ism", "comau-adrc"])
def test_bumpless_transfer(params, case):
    """At every switch instant the torque is continuous: |tau_k - tau_{k-1}| <= 1e-9 (1 + |tau|),
    far below the run's median step-to-step change (and below it, as asserted). Non-vacuous (Comau
    forced switching): had the entering structure started its estimate at zero, the torque would
    have jumped by more than 100 medians at every switch. The entering ISM starts afresh: Sigma = 0
    at the switch step. (After the instant the estimate relaxes to the new structure's equivalent
    control at rate 1/mu, or 1/omega_o for the ESO, and the centralized n_hat adds its own
    F_s sgn(qd) steps: those are not transfer bumps and are not bounded here.)"""
    if case == "vga":
        setup, ctrl = vga_setup(params, t_end=12.0)
        method = "ism"
    else:
        setup, ctrl = _forced_switching(params)
        method = case.split("-")[1]
    res = run_case(setup, ctrl, "sw", method)
    tau = res.logs["tau"]
    typical = _typical_step(tau)
    assert np.all(typical > 0)
    idx = np.flatnonzero(np.diff(res.sigma)) + 1
    assert idx.size >= 3
    for i in idx:
        jump = np.abs(tau[i] - tau[i - 1])
        assert np.all(jump <= 1e-9 * (1.0 + np.abs(tau[i - 1]))), (res.t[i], jump)
        assert np.all(jump <= typical)
        if case != "vga":  # VGA: near rest dec. and cen. torques nearly agree anyway
            naive = np.abs(_naive_torque(setup, ctrl, res, i) - tau[i - 1])
            assert np.max(naive / typical) > 100, (res.t[i], naive, typical)
        if method == "ism":
            assert np.all(res.logs["Sigma"][i] == 0.0)


# ---------------------------------------------------------------------------------------------
# (g) argument checks
# ---------------------------------------------------------------------------------------------
def test_simulate_rejects_bad_mode_method_and_joint_count(params):
    setup, ctrl = vga_setup(params, t_end=0.01)
    args = (setup.robot, ctrl, setup.reference, setup.dt, setup.q0)
    kw = dict(k_r=setup.k_r, k_r_nominal=setup.k_r_nominal)
    with pytest.raises(ValueError) as exc:
        simulate(*args, mode="switched", **kw)
    assert all(m in str(exc.value) for m in ("'sw'", "'dec'", "'cen'")) and "'switched'" in str(exc.value)
    with pytest.raises(ValueError) as exc:
        simulate(*args, method="smc", **kw)
    assert all(m in str(exc.value) for m in ("'ism'", "'adrc'")) and "'smc'" in str(exc.value)
    n = setup.reference.q.shape[0]
    ref3 = Reference(np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3)))
    with pytest.raises(ValueError, match="3 joints.*robot has 2"):
        simulate(setup.robot, ctrl, ref3, setup.dt, np.zeros(3), k_r_nominal=setup.k_r_nominal)


_SHAPE_SCRIPT = textwrap.dedent("""
    import sys
    import numpy as np
    from selfconf.config import load_params
    from selfconf.control.switched import Reference, simulate
    from selfconf.robots.planar import comau_planar
    p = load_params("params.yaml")
    c = p.ch5.comau
    rob = comau_planar(c.robot)
    N = 2000
    ref = Reference(np.zeros((N, 3)), np.zeros((N, 3)), np.zeros((N, 3)))
    kw = dict(k_r_nominal=np.array(c.robot.k_r), mode="dec")
    case = sys.argv[1]
    try:
        if case == "ctrl":     # a 2-joint controller on the 3-joint robot
            simulate(rob, p.ch5.vga.control, ref, 5e-5, np.zeros(3), **kw)
        elif case == "k_r":    # k_r with 10 rows for a 2000-step reference
            simulate(rob, c.control, ref, 5e-5, np.zeros(3), k_r=np.ones((10, 3)), **kw)
        elif case == "q0":     # q0 with 2 entries for the 3-joint robot
            simulate(rob, c.control, ref, 5e-5, np.zeros(2), **kw)
    except ValueError as exc:
        print("VALUEERROR", exc)
        sys.exit(0)
    print("ACCEPTED")
""")


@pytest.mark.parametrize("case", ["ctrl", "k_r", "q0"])
def test_simulate_rejects_mismatched_shapes(case):
    """Shapes the compiled core indexes without bounds checks must be validated by ``simulate``:
    controller gains with one entry per joint, k_r of shape (n_steps, n), q0 of length n. Run in a
    subprocess: an unchecked call reads (and for q0 writes) past the arrays."""
    out = subprocess.run([sys.executable, "-c", _SHAPE_SCRIPT, case], cwd=ROOT, capture_output=True,
                         text=True, timeout=120, env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert "VALUEERROR" in out.stdout, (out.returncode, out.stdout[-500:], out.stderr[-500:])
