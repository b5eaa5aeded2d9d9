"""The MPC of Sec 12.4 for the UR5 teleoperation scene: the FHOCP (12.5) with the reward (12.3).

At time t, with the measured configuration q_t and the received reference p*_t, the controller
solves

    max  sum_{k=0}^{N-1} r_hat_{t+k+1|t},   r_hat = -c1 1/2 ||k(q) - p*||^2 - c2 ||u||^2   (12.3)-(12.5a)
    s.t. q_{t|t} = q_t                                                                  (12.5b)
         q_{t+k+1|t} = q_{t+k|t} + t_s u_{t+k|t},           k = 0..N-1                 (12.5c)
         d_hat_O(q_{t+k|t}, O) >= 0,                        k = 1..N                   (12.5d)
         |u| <= qdot_max,  q within the joint ranges

(k(q): the flange position :func:`selfconf.robots.ur5.forward_kinematics`; the reward indices are
those of (12.4), the tracking term is charged on the predicted states q_{t+1..t+N|t}, the action term
on u_{t..t+N-1|t}), and applies u*_{t|t} (the policy mu_hat(x | theta^MPC) of Sec 12.4).

What replaces what (Sec 12.5.1 used ACADO):

================================  ============================================================
thesis (ACADO Toolkit)            here
================================  ============================================================
multiple shooting, t_s = 50 ms    the same: w = (q_1..q_N, u_0..u_{N-1}), 12 N variables, the
                                  dynamics (12.5c) as equality constraints
Gauss-Newton Hessian              the same: the cost is 1/2 ||R(w)||^2 with the residuals
                                  R = (sqrt(c1) (k(q_k) - p*_k), sqrt(2 c2) u_k); H = J_R^T J_R
                                  (plus a 1e-6 Levenberg-Marquardt term, ours, which leaves the
                                  SQP fixed point unchanged), no second derivatives of (12.5d)
SQP, generated C code             SQP in Python around CasADi SX Functions built once in the
                                  constructor (ours: no code generation); ``sqp_iterations``
                                  iterations per control step (1 = real-time iteration), stopping
                                  early when the step is below ``STEP_TOL`` (ours)
condensed QP, qpOASES             ``casadi.conic``, built once (sparsity fixed), hot-started by
                                  CasADi from one call to the next: ``qpsol: qpoases`` solves the
                                  condensed QP in du (6 N variables; dq = t_s L du, exact since
                                  (12.5c) is linear), as ACADO did, with qpOASES' dense active
                                  set; ``qpsol: osqp`` (ours) solves the sparse multiple-shooting
                                  QP in (dq, du) with OSQP (ADMM, polished, eps 1e-4, one retry at
                                  eps 1e-6 when the answer is not exact). ``condensed=`` swaps
                                  the pairings (slower: ~35 ms a step for qpOASES uncondensed)
7 test points / spheres [91]      7 spheres ``MPCCfg.spheres`` covering ``ur5.CAPSULES`` (ours,
                                  see the config and the tests)
box as an ellipsoid [91, II.C]    the smallest axis-aligned ellipsoid E(a) containing the box,
                                  semi-axes a = sqrt(3) * half-extents (ours); the sphere (centre
                                  s, radius r) avoids it if sum_j ((s_j - c_j) / b_j(r))^2 >= 1,
                                  E(b) an ellipsoid containing the Minkowski sum E(a) + B(r)
                                  (ours, :func:`inflated_semi_axes`; b_j = a_j + r would not
                                  contain it: E(a + r) lies *inside* the Minkowski sum)
table plane [91, II.C]            s_z - r >= table_z for each sphere not on the base link (body
                                  0 turns about the vertical axis: its heights are constant)
p* prediction [91]                p*_{t+k} = p*_t + k t_s v_hat, v_hat a backward difference over
                                  ``speed_window`` steps of the received reference (ours: the
                                  window), zero until that many samples have arrived
================================  ============================================================

Further choices (ours): the warm start is the previous control sequence shifted by one step with a
zero last input, rolled out from the measured q_t (in the kinematic loop it is feasible, so dw = 0 is
feasible for the first QP); each QP solution is rolled out again through (12.5c) (the QP satisfies
it to its tolerance; the rollout makes it exact). A QP fails when the solver says so or when its
answer violates the QP's own constraints by more than ``QP_FEAS_TOL``; a failure never raises: the
step keeps the last successful SQP iterate of this step or, if none, the warm start (the previous
plan shifted; zero velocity at the first step), and is counted in :attr:`TeleopMPC.last_stats`.
Where q_t itself lies deep inside an inflated ellipsoid the QP is infeasible and the robot stands
still (zero velocity, every step a failure) until q_t changes. The OSQP bounds on u are tightened
by ``OSQP_U_MARGIN``; a QP answer outside the velocity bounds counts as a failure, so the applied u
is inside them by construction, never clipped. The linearised (12.5d) is conservative in the
sphere centres (the ellipsoid term is convex in s), so the returned plans meet the nonlinear
(12.5d) to rounding in practice; ``last_stats['violation']`` reports it for each plan.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from selfconf.config import MPCCfg, RewardCfg, TeleopSceneCfg
from selfconf.envs.actions import action_bound
from selfconf.robots import ur5

#: SQP stops early when max |dw| falls below this (rad and rad/s; ours).
STEP_TOL = 1e-6
#: Levenberg-Marquardt term added to the Gauss-Newton Hessian (ours; the fixed point is unchanged).
LM_REG = 1e-6
#: OSQP's u bounds are this much inside qdot_max (rad/s; ours: above the QP_FEAS_TOL slack).
OSQP_U_MARGIN = 1e-5
#: A QP answer violating its own (linearised) constraints by more than this counts as a failure
#: (ours: OSQP stops at eps 1e-4 and its polishing makes the answer exact when it succeeds).
QP_FEAS_TOL = 1e-8


# ------------------------------------------------------------------------------------------------
# Geometry
# ------------------------------------------------------------------------------------------------
def _dh_sym(theta, d: float, a: float, alpha: float):
    ct, st = ca.cos(theta), ca.sin(theta)
    ca_, sa = math.cos(alpha), math.sin(alpha)
    return ca.vertcat(
        ca.horzcat(ct, -st * ca_, st * sa, a * ct),
        ca.horzcat(st, ct * ca_, -ct * sa, a * st),
        ca.horzcat(0, sa, ca_, d),
        ca.horzcat(0, 0, 0, 1))


def _rz_sym(theta):
    ct, st = ca.cos(theta), ca.sin(theta)
    return ca.vertcat(ca.horzcat(ct, -st, 0, 0), ca.horzcat(st, ct, 0, 0),
                      ca.horzcat(0, 0, 1, 0), ca.horzcat(0, 0, 0, 1))


def casadi_fk(q, spheres=()):
    """Symbolic k(q) and sphere centres from the DH constants of :mod:`selfconf.robots.ur5`.

    ``q``: a 6-vector of CasADi symbols (SX or MX); ``spheres``: rows (body, x, y, z, radius) as in
    ``MPCCfg.spheres``, offsets in the body frame of :func:`ur5.link_frames`. Returns ``(p_e, S)``:
    the flange position (3x1) and the sphere centres (n x 3) in the base frame O-xyz.
    """
    T = ca.SX.eye(4) if isinstance(q, ca.SX) else ca.MX.eye(4)
    frames = []
    for i in range(6):
        frames.append(ca.mtimes(T, _rz_sym(q[i])))
        T = ca.mtimes(T, _dh_sym(q[i], ur5.DH_D[i], ur5.DH_A[i], ur5.DH_ALPHA[i]))
    p_e = T[:3, 3]
    rows = []
    for body, x, y, z, _r in spheres:
        Tb = frames[int(body)]
        rows.append((ca.mtimes(Tb[:3, :3], ca.DM([x, y, z])) + Tb[:3, 3]).T)
    S = ca.vertcat(*rows) if rows else type(T)(0, 3)
    return p_e, S


def sphere_centres(q, spheres) -> np.ndarray:
    """The sphere centres (n, 3) in the base frame at configuration q, through ur5.link_frames."""
    frames = ur5.link_frames(np.asarray(q, dtype=float))
    return np.array([frames[int(b)][:3, :3] @ np.array([x, y, z]) + frames[int(b)][:3, 3]
                     for b, x, y, z, _r in spheres]).reshape(-1, 3)


def ellipsoid(scene: TeleopSceneCfg) -> tuple[np.ndarray, np.ndarray]:
    """(centre, semi_axes) of the box's ellipsoid of (12.5d): the smallest axis-aligned ellipsoid
    containing the box, semi-axes sqrt(3) times the half-extents (ours)."""
    centre = np.array(scene.box_centre_3d, dtype=float)
    semi = math.sqrt(3.0) * 0.5 * np.array(scene.box_size, dtype=float)
    return centre, semi


def inflated_semi_axes(semi, r: float, n_grid: int = 401) -> np.ndarray:
    """Semi-axes b of an axis-aligned ellipsoid E(b) containing E(a) + B(r) (Minkowski sum), so that
    sum_j ((s_j - c_j) / b_j)^2 >= 1 keeps the ball of centre s and radius r off E(a): (12.5d).

    b_j^2 = a_j^2 + r^2 + r (sigma + a_j^2 / sigma), any sigma > 0 (ours). Proof: with x_j = n_j^2
    for a unit normal n, the support functions satisfy sum_j b_j^2 x_j = A + r^2 + r (sigma +
    A / sigma) >= A + 2 r sqrt(A) + r^2 = (sqrt(A) + r)^2, A = sum_j a_j^2 x_j (AM-GM), i.e.
    h_E(b) >= h_E(a) + r. sigma is chosen on a grid over [min a, max a] to minimise the volume.
    The plain b_j = a_j + r is *not* conservative (its support is below h_E(a) + r off the axes:
    a ball can enter E(a) by about 4 mm for the default box and spheres).
    """
    a = np.asarray(semi, dtype=float)
    sig = np.linspace(a.min(), a.max(), n_grid)[:, None]
    b2 = a[None, :] ** 2 + r * r + r * (sig + a[None, :] ** 2 / sig)
    return np.sqrt(b2[np.argmin(np.sum(np.log(b2), axis=1))])


# ------------------------------------------------------------------------------------------------
# Reference prediction (Sec 12.4, from [91])
# ------------------------------------------------------------------------------------------------
class ReferencePredictor:
    """Linear extrapolation of the operator's reference: p*_{t+k} = p*_t + k t_s v_hat, with v_hat
    the backward difference (p*_t - p*_{t-W}) / (W t_s) over the last W = ``window`` steps (ours),
    zero until W + 1 samples have been received."""

    def __init__(self, dt: float, window: int):
        if window < 1:
            raise ValueError("window must be >= 1")
        self.dt, self.window = float(dt), int(window)
        self.reset()

    def reset(self) -> None:
        self._hist: list[np.ndarray] = []
        self.v_hat = np.zeros(3)

    def update(self, p) -> np.ndarray:
        """Receive p*_t; return the speed estimate v_hat."""
        self._hist.append(np.asarray(p, dtype=float).reshape(3).copy())
        if len(self._hist) > self.window + 1:
            self._hist.pop(0)
        if len(self._hist) == self.window + 1:
            self.v_hat = (self._hist[-1] - self._hist[0]) / (self.window * self.dt)
        else:
            self.v_hat = np.zeros(3)
        return self.v_hat.copy()

    def predict(self, p, N: int) -> np.ndarray:
        """(N, 3): p*_{t+k|t} = p + k t_s v_hat, k = 1..N, with the current v_hat."""
        k = np.arange(1, N + 1, dtype=float)[:, None]
        return np.asarray(p, dtype=float).reshape(1, 3) + k * self.dt * self.v_hat[None, :]


# ------------------------------------------------------------------------------------------------
# The MPC
# ------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Plan:
    """The last solution of (12.5): q (N+1, 6) with q[0] = q_t, u (N, 6), p_ref (N, 3) = p*_{t+1..t+N|t}."""

    q: np.ndarray
    u: np.ndarray
    p_ref: np.ndarray


class TeleopMPC:
    """Gauss-Newton SQP on the multiple-shooting FHOCP (12.5); see the module docstring.

    ``act(q, p_star)`` returns u*_{t|t}; :attr:`plan` holds the predicted q and u sequences;
    :attr:`last_stats` of the last step: ``solve_s`` (wall time of ``act``, time.perf_counter),
    ``sqp_iterations``, ``qp_solved`` (successful QPs), ``qp_failed`` = ``failed`` (a QP of this
    step failed), ``qp_retries`` (OSQP re-solves), ``qp_status`` (the last QP's status),
    ``fallback`` (no QP succeeded: the previous plan shifted was applied), ``last_step`` (max |dw|
    of the last SQP step), ``violation`` (largest violation of (12.5c), (12.5d) and the bounds by
    the returned plan), ``cost`` (-R_hat_t of (12.4) for the plan) and ``v_hat``.
    """

    def __init__(self, cfg: MPCCfg, reward: RewardCfg, scene: TeleopSceneCfg, dt: float,
                 condensed: bool | None = None, *, bound: object):
        """``bound``: ``EnvCfg.action_bound``, the bound on u (capped by the UR5's speed limits).
        ``condensed``: solve the condensed QP in du (ACADO's way) instead of the sparse one in
        (dq, du); by default (None) condensed with qpOASES, sparse with OSQP (ours, the faster
        pairing of each: a dense active-set solver scales with the cube of the variables)."""
        if len(cfg.spheres) == 0:
            raise ValueError("MPCCfg.spheres is empty: (12.5d) needs the robot's spheres")
        self.cfg, self.dt, self.N = cfg, float(dt), int(cfg.horizon)
        self.condensed = (cfg.qpsol == "qpoases") if condensed is None else bool(condensed)
        self.spheres = tuple(tuple(s) for s in cfg.spheres)
        self.radii = np.array([s[4] for s in self.spheres])
        self.e_centre, self.e_semi = ellipsoid(scene)
        self.table_z = float(scene.table_z)
        # |u| <= the bound of the task's action (ours: (12.5) has none): the DRL agent's own, so that
        # both controllers command the arm through the same velocity references (D12.5)
        self.vmax = action_bound(ur5.velocity_limits(), bound, "ch12.env.action_bound")
        self.qlim = ur5.joint_limits()
        self.predictor = ReferencePredictor(dt, cfg.speed_window)
        N, n = self.N, 6
        self.nw = 2 * n * N

        # -------------------------------------------------------------- symbolic problem (SX)
        w = ca.SX.sym("w", self.nw)
        q0 = ca.SX.sym("q0", n)
        pref = ca.SX.sym("pref", 3, N)
        Q = ca.reshape(w[: n * N], n, N)          # columns q_1..q_N
        U = ca.reshape(w[n * N:], n, N)           # columns u_0..u_{N-1}
        qs = ca.SX.sym("q", n)
        pe_s, S_s = casadi_fk(qs, self.spheres)
        fk_fun = ca.Function("fk", [qs], [pe_s, S_s])

        res, dyn, ell, tab = [], [], [], []
        on_base = [int(s[0]) == 0 for s in self.spheres]
        denom = np.array([inflated_semi_axes(self.e_semi, r) for r in self.radii])  # (n_s, 3)
        self.e_inflated = denom
        q_prev = q0
        for k in range(N):
            qk, uk = Q[:, k], U[:, k]
            dyn.append(qk - q_prev - self.dt * uk)                   # (12.5c), k -> k+1
            pe, S = fk_fun(qk)
            res.append(math.sqrt(reward.c1) * (pe - pref[:, k]))     # c1/2 ||k(q) - p*||^2
            res.append(math.sqrt(2.0 * reward.c2) * uk)              # c2 ||u||^2
            rel = (S - ca.DM(np.tile(self.e_centre, (len(self.spheres), 1)))) / ca.DM(denom)
            ell.append(ca.sum2(rel * rel) - 1.0)                      # (12.5d) box, >= 0
            for j, base in enumerate(on_base):
                if not base:
                    tab.append(S[j, 2] - self.radii[j] - self.table_z)  # (12.5d) table, >= 0
            q_prev = qk
        R = ca.vertcat(*res)
        G_dyn, G_in = ca.vertcat(*dyn), ca.vertcat(*ell, *tab)
        self.n_dyn, self.n_ell, self.n_tab = G_dyn.numel(), len(self.spheres) * N, len(tab)
        G = ca.vertcat(G_dyn, G_in)
        J_R, J_G = ca.jacobian(R, w), ca.jacobian(G, w)
        H = ca.mtimes(J_R.T, J_R) + LM_REG * ca.SX.eye(self.nw)      # Gauss-Newton (+ LM, ours)
        grad = ca.mtimes(J_R.T, R)
        cost = 0.5 * ca.sumsqr(R)
        self._cons = ca.Function("cons", [w, q0], [G])
        self._cost = ca.Function("cost", [w, pref], [cost])

        # simple bounds of (12.5): q within the joint ranges, |u| <= qdot_max
        u_margin = OSQP_U_MARGIN if cfg.qpsol == "osqp" else 0.0
        lbw = np.concatenate([np.tile(self.qlim[:, 0], N), np.tile(-self.vmax + u_margin, N)])
        ubw = np.concatenate([np.tile(self.qlim[:, 1], N), np.tile(self.vmax - u_margin, N)])
        inf_in = ca.DM.inf(G_in.numel())
        J_in = J_G[self.n_dyn:, :]
        if self.condensed:
            # dq = dt L du (the linearised (12.5c) with dq_0 = 0, exact since w is always rolled
            # out); the QP is in du alone, as ACADO's condensing; the joint ranges become rows dt L.
            # With M = [dt L; I] the condensed data are M^T H M, M^T grad and J_in M; H has no
            # cross-stage or q-u terms, so M^T H M is built from suffix sums of the q blocks.
            Lb = self.dt * np.kron(np.tril(np.ones((N, N))), np.eye(n))
            blk = lambda m, i: m[n * i: n * (i + 1), n * i: n * (i + 1)]  # noqa: E731
            Hq = [blk(H, k) for k in range(N)]                      # the block of q_{k+1}
            Hu = [blk(H, N + k) for k in range(N)]                  # the block of u_k
            gq = [grad[n * k: n * (k + 1)] for k in range(N)]
            gu = [grad[n * (N + k): n * (N + k + 1)] for k in range(N)]
            Hs, gs = [None] * N, [None] * N                         # sums over k >= m
            Hs[N - 1], gs[N - 1] = Hq[N - 1], gq[N - 1]
            for m in range(N - 2, -1, -1):
                Hs[m], gs[m] = Hs[m + 1] + Hq[m], gs[m + 1] + gq[m]
            dt2 = self.dt ** 2
            qp_h = ca.blockcat([[dt2 * Hs[max(i, j)] + (Hu[i] if i == j else 0)
                                 for j in range(N)] for i in range(N)])
            qp_g = ca.vertcat(*[gu[j] + self.dt * gs[j] for j in range(N)])
            qp_a = ca.vertcat(ca.mtimes(J_in[:, : n * N], ca.DM(Lb)), ca.DM(Lb))
            Qf, Uf = w[: n * N], w[n * N:]
            qp_lba = ca.vertcat(-G_in, ca.DM(lbw[: n * N]) - Qf)
            qp_uba = ca.vertcat(inf_in, ca.DM(ubw[: n * N]) - Qf)
            qp_lbx, qp_ubx = ca.DM(lbw[n * N:]) - Uf, ca.DM(ubw[n * N:]) - Uf
        else:
            # the sparse multiple-shooting QP in dw = (dq, du)
            qp_h, qp_g, qp_a = H, grad, J_G
            qp_lba = ca.vertcat(-G_dyn, -G_in)
            qp_uba = ca.vertcat(-G_dyn, inf_in)
            qp_lbx, qp_ubx = ca.DM(lbw) - w, ca.DM(ubw) - w
        self._qp_data = ca.Function("qp_data", [w, q0, pref],
                                    [qp_h, qp_g, qp_a, qp_lba, qp_uba, qp_lbx, qp_ubx])
        self.n_x, self.n_a = qp_h.size1(), qp_a.size1()

        # -------------------------------------------------------------- QP solver, built once
        if cfg.qpsol == "qpoases":
            opts = {"printLevel": "none", "error_on_fail": False, "sparse": not self.condensed}
        elif cfg.qpsol == "osqp":
            opts = {"error_on_fail": False, "warm_start_primal": True, "warm_start_dual": True,
                    "osqp": {"verbose": False, "polish": True, "eps_abs": 1e-4, "eps_rel": 1e-4,
                             "max_iter": 4000, "polish_refine_iter": 5}}
        else:  # pragma: no cover - the config's Literal forbids it
            raise ValueError(cfg.qpsol)
        qp_sp = {"h": qp_h.sparsity(), "a": qp_a.sparsity()}
        self._qp = ca.conic("mpc_qp", cfg.qpsol, qp_sp, opts)
        # OSQP's polishing (exact answers) can fail on a wrong active-set guess: one retry with
        # tighter tolerances, whose guess is better (ours)
        self._qp_retry = None
        if cfg.qpsol == "osqp":
            tight = dict(opts, osqp=dict(opts["osqp"], eps_abs=1e-6, eps_rel=1e-6, max_iter=4000))
            self._qp_retry = ca.conic("mpc_qp_retry", "osqp", qp_sp, tight)
        self._lam_x = np.zeros(self.n_x)
        self._lam_a = np.zeros(self.n_a)
        self.reset(ur5.home_qpos())

    # ---------------------------------------------------------------------------------- helpers
    def _rollout(self, q0: np.ndarray, U: np.ndarray) -> np.ndarray:
        """(12.5b)-(12.5c): q_1..q_N (N, 6) from q_0 and u_0..u_{N-1} (N, 6)."""
        return q0[None, :] + self.dt * np.cumsum(U, axis=0)

    def _pack(self, Q: np.ndarray, U: np.ndarray) -> np.ndarray:
        return np.concatenate([Q.reshape(-1), U.reshape(-1)])      # column-major = row of (N, 6)

    def _unpack(self, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        n, N = 6, self.N
        return w[: n * N].reshape(N, n), w[n * N:].reshape(N, n)

    def violation(self, q0, Q: np.ndarray, U: np.ndarray) -> float:
        """Largest violation of (12.5c), (12.5d) and the bounds by the plan (q0, Q, U) (0 if none)."""
        G = np.asarray(self._cons(self._pack(Q, U), np.asarray(q0, float))).ravel()
        v = [np.max(np.abs(G[: self.n_dyn])), np.max(np.maximum(0.0, -G[self.n_dyn:]))]
        v.append(np.max(np.maximum(0.0, np.abs(U) - self.vmax[None, :])))
        v.append(np.max(np.maximum(0.0, self.qlim[:, 0][None, :] - Q)))
        v.append(np.max(np.maximum(0.0, Q - self.qlim[:, 1][None, :])))
        return float(max(v))

    @staticmethod
    def _solve_qp(solver, data):
        """One QP; ok only if the solver succeeded and its answer meets the QP's own constraints
        within QP_FEAS_TOL. Returns (ok, status, dx, solution)."""
        sol = solver(**data)
        st = solver.stats()
        status = str(st.get("return_status", ""))
        dx = np.asarray(sol["x"]).ravel()
        ok = bool(st.get("success", False)) and bool(np.all(np.isfinite(dx)))
        if ok:
            Ax = np.asarray(ca.mtimes(data["a"], ca.DM(dx))).ravel()
            lin = max(np.max(np.asarray(data["lba"]).ravel() - Ax),
                      np.max(Ax - np.asarray(data["uba"]).ravel()),
                      np.max(np.asarray(data["lbx"]).ravel() - dx),
                      np.max(dx - np.asarray(data["ubx"]).ravel()))
            if lin > QP_FEAS_TOL:
                ok, status = False, f"{status} (its constraints violated by {lin:.1e})"
        return ok, status, dx, sol

    # ---------------------------------------------------------------------------------- API
    def reset(self, q0) -> None:
        """Forget the reference history and the plan; the robot rests at q0."""
        q0 = np.asarray(q0, dtype=float).reshape(6)
        self.predictor.reset()
        self._U = np.zeros((self.N, 6))
        self._plan = Plan(np.tile(q0, (self.N + 1, 1)), self._U.copy(),
                          np.tile(ur5.forward_kinematics(q0), (self.N, 1)))
        self._lam_x[:] = 0.0
        self._lam_a[:] = 0.0
        self.last_stats: dict = {}

    @property
    def plan(self) -> Plan:
        """The last predicted sequences q_{t..t+N|t}, u_{t..t+N-1|t} and p*_{t+1..t+N|t}."""
        return self._plan

    def act(self, q, p_star) -> np.ndarray:
        """Solve (12.5) at the measured q_t and the received p*_t; return u*_{t|t} (6,), rad/s."""
        t0 = time.perf_counter()
        q = np.asarray(q, dtype=float).reshape(6)
        self.predictor.update(p_star)
        pref = self.predictor.predict(p_star, self.N)               # (N, 3)
        pref_dm = pref.T                                             # (3, N)

        # warm start (ours): previous u shifted, zero last input, rolled out from q_t
        U = np.vstack([self._U[1:], np.zeros((1, 6))])
        Q = self._rollout(q, U)
        w = self._pack(Q, U)
        w_fallback = w.copy()

        n_ok = n_fail = n_retry = iters = 0
        status, step = "", float("nan")
        for _ in range(self.cfg.sqp_iterations):
            iters += 1
            H, g, A, lba, uba, lbx, ubx = self._qp_data(w, q, pref_dm)
            data = dict(h=H, g=g, a=A, lba=lba, uba=uba, lbx=lbx, ubx=ubx,
                        x0=np.zeros(self.n_x), lam_x0=self._lam_x, lam_a0=self._lam_a)
            ok, status, dx, sol = self._solve_qp(self._qp, data)
            if not ok and self._qp_retry is not None:
                n_retry += 1
                ok, status, dx, sol = self._solve_qp(self._qp_retry, data)
            if ok:
                dU = dx if self.condensed else dx[6 * self.N:]
                U_new = self._unpack(w)[1] + dU.reshape(self.N, 6)
                ok = bool(np.all(np.abs(U_new) <= self.vmax[None, :]))
            if not ok:
                n_fail += 1
                break
            n_ok += 1
            self._lam_x = np.asarray(sol["lam_x"]).ravel()
            self._lam_a = np.asarray(sol["lam_a"]).ravel()
            Q_new = self._rollout(q, U_new)                           # (12.5c) exactly (ours)
            w_new = self._pack(Q_new, U_new)
            step = float(np.max(np.abs(w_new - w)))
            w = w_new
            if step < STEP_TOL:
                break

        fallback = n_ok == 0
        if fallback:                                                  # previous plan shifted
            w = w_fallback
            self._lam_x[:] = 0.0
            self._lam_a[:] = 0.0
        Q, U = self._unpack(w)
        u0 = U[0].copy()
        assert np.all(np.abs(u0) <= self.vmax), "u*_{t|t} outside the velocity bounds"
        self._U = U.copy()
        self._plan = Plan(np.vstack([q, Q]), U.copy(), pref.copy())
        solve_s = time.perf_counter() - t0
        self.last_stats = {
            "solve_s": solve_s,
            "sqp_iterations": iters,
            "qp_solved": n_ok,
            "qp_failed": n_fail > 0,
            "failed": n_fail > 0,                                     # alias of qp_failed
            "qp_retries": n_retry,
            "qp_status": status,
            "fallback": fallback,
            "last_step": step,
            "violation": self.violation(q, Q, U),
            "cost": float(self._cost(w, pref_dm)),
            "v_hat": self.predictor.v_hat.copy(),
        }
        return u0
