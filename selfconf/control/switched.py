"""The self-configuring switched-structure controller of Chapter 5, compiled (numba).

Structures (sigma = 1 decentralized, 2 centralized), errors e = q* - q, x = (e, e_dot) (5.9):

* Decentralized (5.16)-(5.19), (5.23): each joint is a SISO inertia
  m_j = k_rj^2 J_mj + B_jj(q_bar) (K_r M K_r of (5.17) with the link inertia frozen at the initial
  reference configuration q_bar), tau = m qdd* + W (K_D1 e_dot + K_P1 e + v). With
  ``dec_domain="acceleration"`` W = m, i.e. (5.17)-(5.19) literally, and the ISM action lives in the
  acceleration units of (5.18); with ``"torque"`` W = 1: the PD gains and the ISM action are
  torques (the Comau adaptation of Sec 5.5.2, where J_1 is compared with P_tau in N m; Table 5.3's
  K_1 = 1000 only exceeds the Comau's perturbation torques in these units).
* Centralized (5.26)-(5.29), (5.33): tau = B_hat(q) (qdd* + K_D2 e_dot + K_P2 e + v) + n_hat(q, qd),
  with B_hat using the nominal reduction ratios and n_hat the model's replica of n (5.8), whose
  friction is off by ``friction_model_error``.

Integral sliding mode (5.38)-(5.41), (5.49)-(5.50), per joint: s = lambda e + e_dot,
Sigma = s + phi, phi(0) = -s(0); u_1 = K sgn(Sigma) (discontinuous, auxiliary); the plant receives
its low-pass filtered version v (5.49), time constant mu; the integral term is
phi_dot = -(lambda e_dot + f_nom), f_nom = -W (K_D e_dot + K_P e + v - u_1) / m, the nominal error
dynamics driven by the input *minus* the discontinuous part (5.50). Then
Sigma_dot = (d - W u_1) / m: with K W > |d| sliding holds from t = 0 (Theorem 2) and the
equivalent control, hence v, estimates the matched perturbation (Theorem 3): eta_hat = v.
Sign convention: eta_hat is the perturbation the controller must supply (torque or acceleration),
so that J = RMS_j(eta_hat_j) of (5.36) is compared with the thresholds of (5.37).

Switching block (5.36)-(5.37): J_1 > P_up switches 1 -> 2, J_2 < P_down switches 2 -> 1, never
before T_dw has elapsed since the last switch (t = 0 counts as one). On a switch the entering
structure starts with Sigma = 0 and a filter state chosen so that the torque is continuous
(bumpless transfer; ours, the thesis does not say).

``method = ADRC`` replaces ISM by a linear extended state observer per joint (Sec 5.6): on
y = q, ydd = f + b0 u with b0 = 1/m (dec., torque input) or 1 (cen., after inverse dynamics),
z' = (z2 + b1 eps, z3 + b0 u + b2 eps, b3 eps), eps = q - z1, (b1, b2, b3) = (3w, 3w^2, w^3);
u = (qdd* + K_D (qd* - z2) + K_P (q* - z1) - z3) / b0 and eta_hat = -z3 (times m for a torque-domain dec.).

Every step runs at the simulation step dt; the plant is integrated by semi-implicit Euler.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from selfconf.robots.planar import coriolis_from_mass, link_terms, solve_spd

MODE_SWITCHED, MODE_DEC, MODE_CEN = 0, 1, 2
#: run_segment only: the structure is set from outside between segments (Chapter 6).
MODE_EXTERNAL = 3
MODES = {"sw": MODE_SWITCHED, "dec": MODE_DEC, "cen": MODE_CEN}
METHOD_ISM, METHOD_ADRC = 0, 1
METHODS = {"ism": METHOD_ISM, "adrc": METHOD_ADRC}
MAX_SWITCHES = 4096

#: Names of the logged signals (each (n_log, n) except t, sigma, J, which are (n_log,)).
LOG_SIGNALS = ("q", "qd", "qdd", "qr", "qdr", "qddr", "tau", "Sigma", "s", "phi", "eta", "k_r")


@njit(cache=True)
def _sgn(x):
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return 0.0


@njit(cache=True)
def _input_weight(sigma, dec_torque, m):
    """W of the module docstring: 1 for the centralized structure and a torque-domain
    decentralized one, the joint inertia m for an acceleration-domain decentralized one."""
    if sigma == 1 and not dec_torque:
        return m
    return 1.0


#: Entries of the integer state ``F``: active structure, entering flag, first-step flag, switches so far.
F_SIGMA, F_ENTERING, F_FIRST, F_NSW = range(4)
#: Names of the kernel state's arrays, in the order of :func:`new_state`'s tuple.
STATE_FIELDS = ("q", "qd", "qdd", "tau", "tau_prev", "v", "phi", "Sig", "s", "z1", "z2", "z3", "u1",
                "t_last", "F")
#: Accumulators of :func:`run_segment` (each (n,) except cnt (2,)): sums over the steps run of
#: e^2, tau^2, eta^2 while decentralized / centralized, e_dot^2, e_ddot^2 (e_ddot = qdd* - qdd).
ACC_FIELDS = ("e2", "tau2", "eta1", "eta2", "ed2", "edd2", "cnt", "max_Sigma", "max_Sigma_after")


@njit(cache=True)
def new_state(n, q0, qd0, sigma0):
    """Kernel state at q0, qd0 with structure ``sigma0`` about to enter: a tuple of arrays named by
    :data:`STATE_FIELDS` (t_last: time of the last switch; F: the integer flags)."""
    F = np.zeros(4, dtype=np.int64)
    F[F_SIGMA] = sigma0
    F[F_ENTERING] = 1  # first step of a structure: initialise Sigma (and, after a switch, the estimate)
    F[F_FIRST] = 1
    return (q0.copy(), qd0.copy(), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n),
            np.zeros(n), np.zeros(n), q0.copy(), qd0.copy(), np.zeros(n), np.zeros(n), np.zeros(1), F)


@njit(cache=True)
def new_accumulators(n):
    """Zeroed accumulators (:data:`ACC_FIELDS`)."""
    return (np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(2),
            np.zeros(n), np.zeros(n))


def plant_args(robot, k_r, k_r_nominal, B_bar) -> tuple:
    """The plant as the kernels take it (:data:`PLANT_FIELDS`): the planar robot's compiled model
    and drive inertias, the reduction ratios at every step ``k_r`` (n_steps, n), the nominal ones
    the centralized model assumes, and the frozen link inertia of the decentralized structure."""
    return (robot.robot, robot.rp, robot.F_v, robot.F_s, robot.J_m, np.ascontiguousarray(k_r, dtype=float),
            np.asarray(k_r_nominal, float), np.asarray(B_bar, float))


#: What :func:`plant_args` packs, in order.
PLANT_FIELDS = ("robot", "rp", "F_v", "F_s", "J_m", "k_r", "k_r_nom", "B_bar")
#: What :func:`law_args` packs, in order.
LAW_FIELDS = ("dec_K", "dec_KP", "dec_KD", "cen_K", "cen_KP", "cen_KD", "lam", "mu", "dec_torque", "fric_scale",
              "P_up", "P_down", "T_dw", "mode", "method", "w_dec", "w_cen", "t_transient", "bumpless")


def law_args(ctrl, mode: int, method: int, t_transient: float, bumpless: bool) -> tuple:
    """The control law of a ``ControllerCfg`` as the kernels take it (:data:`LAW_FIELDS`): both
    structures' gains, the ISM filter, the switching block (5.37), ``mode`` (``MODE_*``) and
    ``method`` (``METHOD_ISM`` or ``METHOD_ADRC``) with its observer bandwidths; ``bumpless``:
    whether an entering structure starts with a continuous torque."""
    return (*gain_arrays(ctrl), float(ctrl.mu), ctrl.dec_domain == "torque", 1.0 - ctrl.friction_model_error,
            float(ctrl.switching.P_up), float(ctrl.switching.P_down), float(ctrl.switching.T_dw), int(mode),
            int(method), float(ctrl.adrc.omega_o_dec), float(ctrl.adrc.omega_o_cen), float(t_transient),
            bool(bumpless))


@njit(cache=True)
def run_segment(plant, law, qr, qdr, qddr, dt, st, acc, k0, k1, log_every, logs):
    """Advance the closed loop of ``plant`` (:func:`plant_args`) under ``law`` (:func:`law_args`)
    over reference steps k0 <= k < k1 from state ``st`` (:func:`new_state`, updated in place),
    adding to the accumulators ``acc`` and writing the logs (L_t, L_sigma, L_J, L, sw_t, sw_to) of
    the steps with k % log_every == 0 at row k // log_every - k0 // log_every of L_* (sized for the
    segment by the caller).

    The structure is F[F_SIGMA]; with ``mode == MODE_SWITCHED`` the switching block (5.37) may
    change it after each step (recorded in sw_t, sw_to); other modes keep it. A caller that sets
    F[F_SIGMA] itself between segments also sets F[F_ENTERING] = 1 (a switch).
    Returns J (5.36) of the last step.
    """
    n = qr.shape[1]
    (robot, rp, F_v, F_s, J_m, k_r, k_r_nom, B_bar) = plant
    (dec_K, dec_KP, dec_KD, cen_K, cen_KP, cen_KD, lam, mu, dec_torque, fric_scale,
     P_up, P_down, T_dw, mode, method, w_dec, w_cen, t_transient, bumpless) = law
    (L_t, L_sigma, L_J, L, sw_t, sw_to) = logs
    (q, qd, qdd, tau, tau_prev, v, phi, Sig, s, z1, z2, z3, u1, t_last_arr, F) = st
    (acc_e2, acc_tau2, acc_eta1, acc_eta2, acc_ed2, acc_edd2, cnt, max_Sigma, max_Sigma_after) = acc
    B = np.zeros((n, n))
    dB = np.zeros((n, n, n))
    g = np.zeros(n)
    C = np.zeros((n, n))
    Bp = np.zeros((n, n))
    Bh = np.zeros((n, n))
    rhs = np.zeros(n)
    tmp = np.zeros(n)
    acc_cmd = np.zeros(n)
    nh = np.zeros(n)
    m_dec = np.zeros(n)
    sigma = F[F_SIGMA]
    entering = F[F_ENTERING] == 1
    first = F[F_FIRST] == 1
    t_last = t_last_arr[0]
    n_sw = F[F_NSW]
    r0 = k0 // log_every
    J = 0.0

    for k in range(k0, k1):
        t = k * dt
        link_terms(robot, rp, q, B, dB, g)
        coriolis_from_mass(dB, qd, C)
        for i in range(n):
            cq = 0.0
            for j in range(n):
                cq += C[i, j] * qd[j]
                Bp[i, j] = B[i, j]
                Bh[i, j] = B[i, j]
            Bp[i, i] += k_r[k, i] * k_r[k, i] * J_m[i]
            Bh[i, i] += k_r_nom[i] * k_r_nom[i] * J_m[i]
            fr = F_v[i] * qd[i] + F_s[i] * _sgn(qd[i])
            rhs[i] = cq + fr + g[i]              # n(q, qd) of the plant (5.8) + static friction
            nh[i] = cq + fric_scale * fr + g[i]  # the centralized replica n_hat (5.26)
            m_dec[i] = k_r[k, i] * k_r[k, i] * J_m[i] + B_bar[i]

        # ---------------------------------------------------------------- control
        for i in range(n):
            e = qr[k, i] - q[i]
            ed = qdr[k, i] - qd[i]
            s[i] = lam[i] * e + ed
        if sigma == 1:
            KP, KD, K = dec_KP, dec_KD, dec_K
        else:
            KP, KD, K = cen_KP, cen_KD, cen_K
        if entering:
            for i in range(n):
                phi[i] = -s[i]
                z1[i] = q[i]
                z2[i] = qd[i]
            if not first and bumpless:  # bumpless transfer: choose the estimate so that tau is continuous
                if sigma == 2:
                    for i in range(n):
                        tmp[i] = tau_prev[i] - nh[i]
                    solve_spd(Bh, tmp, acc_cmd)
                for i in range(n):
                    e = qr[k, i] - q[i]
                    ed = qdr[k, i] - qd[i]
                    u0 = qddr[k, i] + KD[i] * ed + KP[i] * e
                    if sigma == 1:
                        w = _input_weight(1, dec_torque, m_dec[i])
                        pd = u0 - qddr[k, i]
                        v[i] = (tau_prev[i] - m_dec[i] * qddr[k, i]) / w - pd
                        z3[i] = (m_dec[i] * qddr[k, i] + w * pd - tau_prev[i]) / m_dec[i]
                    else:
                        v[i] = acc_cmd[i] - u0
                        z3[i] = u0 - acc_cmd[i]
            elif not first:  # no bumpless transfer: the entering structure starts afresh, as at t = 0
                for i in range(n):
                    v[i] = 0.0
                    z3[i] = 0.0
            entering = False
            first = False

        for i in range(n):
            e = qr[k, i] - q[i]
            ed = qdr[k, i] - qd[i]
            if method == METHOD_ISM:
                Sig[i] = s[i] + phi[i]
                u1[i] = K[i] * _sgn(Sig[i])
                acc_cmd[i] = qddr[k, i] + KD[i] * ed + KP[i] * e
            else:
                acc_cmd[i] = qddr[k, i] + KD[i] * (qdr[k, i] - z2[i]) + KP[i] * (qr[k, i] - z1[i])
        if sigma == 1:
            for i in range(n):
                w = _input_weight(1, dec_torque, m_dec[i])
                if method == METHOD_ISM:
                    tau[i] = m_dec[i] * qddr[k, i] + w * (acc_cmd[i] - qddr[k, i] + v[i])
                else:
                    tau[i] = m_dec[i] * qddr[k, i] + w * (acc_cmd[i] - qddr[k, i]) - m_dec[i] * z3[i]
        else:
            for i in range(n):
                if method == METHOD_ISM:
                    tmp[i] = acc_cmd[i] + v[i]
                else:
                    tmp[i] = acc_cmd[i] - z3[i]
            for i in range(n):
                acc = nh[i]
                for j in range(n):
                    acc += Bh[i, j] * tmp[j]
                tau[i] = acc

        # estimate (eta_hat) and metric J (5.36): RMS over the joints
        Jsq = 0.0
        for i in range(n):
            if method == METHOD_ADRC:  # in the units of the ISM estimate: torque only for a torque-domain dec.
                v[i] = -z3[i] * (m_dec[i] if (sigma == 1 and dec_torque) else 1.0)
            Jsq += v[i] * v[i]
        J = math.sqrt(Jsq / n)

        # ---------------------------------------------------------------- logging & accumulators
        for i in range(n):
            e = qr[k, i] - q[i]
            ed = qdr[k, i] - qd[i]
            acc_e2[i] += e * e
            acc_ed2[i] += ed * ed
            acc_tau2[i] += tau[i] * tau[i]
            if sigma == 1:
                acc_eta1[i] += v[i] * v[i]
            else:
                acc_eta2[i] += v[i] * v[i]
            if method == METHOD_ISM:
                a = abs(Sig[i])
                if a > max_Sigma[i]:
                    max_Sigma[i] = a
                if t >= t_transient and a > max_Sigma_after[i]:
                    max_Sigma_after[i] = a
        cnt[sigma - 1] += 1.0

        if k % log_every == 0:
            r = k // log_every - r0
            L_t[r] = t
            L_sigma[r] = sigma
            L_J[r] = J
            for i in range(n):
                L[0, r, i] = q[i]
                L[1, r, i] = qd[i]
                L[3, r, i] = qr[k, i]
                L[4, r, i] = qdr[k, i]
                L[5, r, i] = qddr[k, i]
                L[6, r, i] = tau[i]
                L[7, r, i] = Sig[i]
                L[8, r, i] = s[i]
                L[9, r, i] = phi[i]
                L[10, r, i] = v[i]
                L[11, r, i] = k_r[k, i]

        # ---------------------------------------------------------------- controller state update
        for i in range(n):
            e = qr[k, i] - q[i]
            ed = qdr[k, i] - qd[i]
            if method == METHOD_ISM:
                w = _input_weight(sigma, dec_torque, m_dec[i])
                mm = m_dec[i] if sigma == 1 else 1.0
                f_nom = -w * (KD[i] * ed + KP[i] * e + v[i] - u1[i]) / mm
                phi[i] -= dt * (lam[i] * ed + f_nom)
                v[i] += dt / mu * (u1[i] - v[i])
            else:
                wo = w_dec if sigma == 1 else w_cen
                b0 = 1.0 / m_dec[i] if sigma == 1 else 1.0
                u_in = tau[i] if sigma == 1 else tmp[i]
                eps = q[i] - z1[i]
                z1n = z1[i] + dt * (z2[i] + 3.0 * wo * eps)
                z2n = z2[i] + dt * (z3[i] + b0 * u_in + 3.0 * wo * wo * eps)
                z3[i] += dt * (wo * wo * wo * eps)
                z1[i] = z1n
                z2[i] = z2n

        # ---------------------------------------------------------------- plant (2.19) + (5.15)
        for i in range(n):
            tmp[i] = tau[i] - rhs[i]
        solve_spd(Bp, tmp, qdd)

        for i in range(n):
            edd = qddr[k, i] - qdd[i]
            acc_edd2[i] += edd * edd
        if k % log_every == 0:
            for i in range(n):
                L[2, k // log_every - r0, i] = qdd[i]

        for i in range(n):
            qd[i] += dt * qdd[i]
            q[i] += dt * qd[i]
            tau_prev[i] = tau[i]

        # ---------------------------------------------------------------- switching block (5.37)
        if mode == MODE_SWITCHED and k < qr.shape[0] - 1 and (t + dt) - t_last >= T_dw - 1e-12:
            new = sigma
            if sigma == 1 and J > P_up:
                new = 2
            elif sigma == 2 and J < P_down:
                new = 1
            if new != sigma:
                sigma = new
                t_last = t + dt
                entering = True
                if n_sw < MAX_SWITCHES:
                    sw_t[n_sw] = t + dt
                    sw_to[n_sw] = new
                    n_sw += 1


    F[F_SIGMA] = sigma
    F[F_ENTERING] = 1 if entering else 0
    F[F_FIRST] = 1 if first else 0
    F[F_NSW] = n_sw
    t_last_arr[0] = t_last
    return J


@njit(cache=True)
def simulate_core(plant, law, q0, qd0, qr, qdr, qddr, dt, sigma0, log_every):
    """The whole reference in one segment (:func:`run_segment`) from structure ``sigma0``, logs
    every ``log_every`` steps."""
    n_steps, n = qr.shape
    n_log = (n_steps + log_every - 1) // log_every
    L_t = np.zeros(n_log)
    L_sigma = np.zeros(n_log)
    L_J = np.zeros(n_log)
    L = np.zeros((12, n_log, n))  # order of LOG_SIGNALS
    sw_t = np.zeros(MAX_SWITCHES)
    sw_to = np.zeros(MAX_SWITCHES, dtype=np.int64)
    st = new_state(n, q0, qd0, sigma0)
    acc = new_accumulators(n)
    run_segment(plant, law, qr, qdr, qddr, dt, st, acc, 0, n_steps, log_every, (L_t, L_sigma, L_J, L, sw_t, sw_to))
    q = st[0]
    n_sw = st[14][F_NSW]
    (acc_e2, acc_tau2, acc_eta1, acc_eta2, acc_ed2, acc_edd2, cnt, max_Sigma, max_Sigma_after) = acc
    final_err = np.zeros(n)
    for i in range(n):
        final_err[i] = abs(qr[n_steps - 1, i] - q[i])
    return (L_t, L_sigma, L_J, L, acc_e2, acc_tau2, acc_eta1, acc_eta2, cnt, max_Sigma,
            max_Sigma_after, sw_t[:n_sw].copy(), sw_to[:n_sw].copy(), final_err)


@dataclass
class SimResult:
    """A closed-loop run: decimated logs plus full-rate RMS summaries."""

    t: np.ndarray
    sigma: np.ndarray
    J: np.ndarray
    logs: dict[str, np.ndarray]
    summary: dict = field(default_factory=dict)

    def arrays(self) -> dict[str, np.ndarray]:
        """Everything as flat arrays, for :func:`selfconf.io.save_npz`."""
        return {"t": self.t, "sigma": self.sigma, "J": self.J, **self.logs}


@dataclass(frozen=True)
class Reference:
    """Joint reference sampled at every simulation step: q*, qd*, qdd*, shape (n_steps, n)."""

    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray


def gain_arrays(ctrl) -> tuple[np.ndarray, ...]:
    """dec K, K_P, K_D, cen K, K_P, K_D and S_lambda of a ``ControllerCfg`` as float arrays, in
    the kernels' argument order."""
    return tuple(np.asarray(x, float) for x in (ctrl.dec.K, ctrl.dec.K_P, ctrl.dec.K_D, ctrl.cen.K,
                                                ctrl.cen.K_P, ctrl.cen.K_D, ctrl.S_lambda))


def simulate(robot, ctrl, reference: Reference, dt: float, q0, *, k_r=None, k_r_nominal=None,
             mode: str = "sw", method: str = "ism", log_every: int = 1,
             t_transient: float = 0.5) -> SimResult:
    """Run the switched-structure closed loop.

    Parameters
    ----------
    robot : :class:`selfconf.robots.planar.PlanarRobot`
    ctrl : :class:`selfconf.config.ControllerCfg`
    reference : joint reference at every step
    k_r : reduction ratios of the plant at every step, shape (n_steps, n) (VGAs); default the
        constant ``k_r_nominal``
    k_r_nominal : ratios assumed by the centralized model, shape (n,)
    mode : "sw" (switched), "dec" or "cen" (one structure throughout)
    method : "ism" or "adrc"
    t_transient : Sigma is also reported as max |Sigma| after this time (filter start-up excluded)
    """
    if mode not in MODES:
        raise ValueError(f"mode must be one of {sorted(MODES)}, got {mode!r}")
    if method not in METHODS:
        raise ValueError(f"method must be 'ism' or 'adrc', got {method!r}")
    n_steps, n = reference.q.shape
    if robot.n != n:
        raise ValueError(f"reference has {n} joints, robot has {robot.n}")
    for name in ("qd", "qdd"):
        if getattr(reference, name).shape != (n_steps, n):
            raise ValueError(f"reference.{name} has shape {getattr(reference, name).shape}, expected {(n_steps, n)}")
    for name, vals in (("dec.K", ctrl.dec.K), ("dec.K_P", ctrl.dec.K_P), ("dec.K_D", ctrl.dec.K_D),
                       ("cen.K", ctrl.cen.K), ("cen.K_P", ctrl.cen.K_P), ("cen.K_D", ctrl.cen.K_D),
                       ("S_lambda", ctrl.S_lambda)):
        if len(vals) != n:
            raise ValueError(f"controller {name} has {len(vals)} entries, the robot has {n} joints")
    k_r_nominal = np.ones(n) if k_r_nominal is None else np.asarray(k_r_nominal, float)
    if k_r_nominal.shape != (n,):
        raise ValueError(f"k_r_nominal has shape {k_r_nominal.shape}, expected ({n},)")
    if k_r is None:
        k_r = np.broadcast_to(k_r_nominal, (n_steps, n))
    k_r = np.ascontiguousarray(k_r, dtype=float)
    if k_r.shape != (n_steps, n):
        raise ValueError(f"k_r has shape {k_r.shape}, expected (n_steps, n) = {(n_steps, n)}")
    q0 = np.asarray(q0, float)
    if q0.shape != (n,):
        raise ValueError(f"q0 has shape {q0.shape}, expected ({n},)")
    B_bar = np.diag(robot.B(reference.q[0]))
    # a fixed structure starts as itself; the switched loop from the configured sigma0
    sigma0 = {MODE_DEC: 1, MODE_CEN: 2}.get(MODES[mode], int(ctrl.switching.sigma0))
    out = simulate_core(
        plant_args(robot, k_r, k_r_nominal, B_bar), law_args(ctrl, MODES[mode], METHODS[method], t_transient, ctrl.bumpless),
        q0, np.zeros(n), np.ascontiguousarray(reference.q), np.ascontiguousarray(reference.qd),
        np.ascontiguousarray(reference.qdd), float(dt), sigma0, int(log_every))
    (L_t, L_sigma, L_J, L, e2, tau2, eta1, eta2, cnt, max_S, max_S_after, sw_t, sw_to, final_err) = out
    logs = {name: L[i] for i, name in enumerate(LOG_SIGNALS)}
    rms = lambda acc, c: (np.sqrt(acc / c).tolist() if c > 0 else None)  # noqa: E731
    summary = {
        "e_rms": rms(e2, n_steps),
        "tau_rms": rms(tau2, n_steps),
        "eta1_rms": rms(eta1, cnt[0]),
        "eta2_rms": rms(eta2, cnt[1]),
        "eta1_rms_all": (math.sqrt(eta1.sum() / (n * cnt[0])) if cnt[0] > 0 else None),
        "eta2_rms_all": (math.sqrt(eta2.sum() / (n * cnt[1])) if cnt[1] > 0 else None),
        "fraction_centralized": float(cnt[1] / n_steps),
        "sigma0": int(L_sigma[0]),
        "switch_times": sw_t.tolist(),
        "switch_to": sw_to.tolist(),
        "max_abs_Sigma": max_S.tolist(),
        "max_abs_Sigma_after_transient": max_S_after.tolist(),
        "final_abs_error": final_err.tolist(),
    }
    return SimResult(L_t, L_sigma, L_J, logs, summary)
