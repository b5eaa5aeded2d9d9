"""The DRL switching block of Chapter 6 as a dm_control environment over the compiled Chapter 5
simulation.

Why dm_control over a non-MuJoCo core: the plant and both ISM structures are the numba kernel of
:mod:`selfconf.control.switched` (the 3-DoF Comau Smart3-S2 model of Appendix A at 5e-5 s);
:class:`SwitchingPhysics` implements dm_control's ``rl.control.Physics`` on it, so the task is a
plain ``base.Task`` and :class:`selfconf.envs.gym_adapter.DmControlGym` gives SB3 its Gymnasium
view, like Chapter 9. One environment step (a decision, ``decision_dt`` = 0.05 s) is a single call
of the compiled ``run_segment`` over its 1000 simulation steps.

* Episode (Sec 6.4): an out-and-back TVP q0* -> q_tm* (reached at t_m) -> q0* over T_f = 5 s, q0*
  and q_tm* uniform in ``q_range_deg`` per joint, t_m uniform in ``t_m_range``, the robot starting
  at q(0) = q0* + ``initial_offset_deg``, at rest. The structure of the first interval [0, 0.05) s
  is drawn at random (1 or 2, "the control structure selected at the initial time instant is
  chosen randomly"); the agent then chooses the structure of each of the other 99 intervals, so an
  episode is 100 intervals of 0.05 s = 5 s and 99 agent steps. The end is a time limit
  (truncation), never a termination.
* Observation (6.15), an ``OrderedDict`` of five 3-vectors sampled at the decision instant:
  ``e`` = q* - q, ``e_dot`` = qd* - qd, ``e_ddot`` (computed numerically: the backward difference
  of e_dot over the last simulation step), ``eta`` (the active structure's ISM perturbation
  estimate, as a joint torque: the decentralized estimate directly in its torque domain, the
  centralized one through B_hat(q), so both structures report N m) and ``tau`` (joint torques).
  Each is divided by its scale of :class:`~selfconf.config.SwitchingRewardCfg` (``eta`` and
  ``tau`` by ``tau_scale``).
* Action (6.16): the flag sigma from one continuous value a in [1, 2] (NAF's output): sigma =
  round(a), i.e. 1 (decentralized) for a < 1.5 and 2 (centralized) otherwise. Actions outside
  [1, 2], or not finite, raise ``ValueError``.
* Reward (6.17): :func:`switching_reward` of the interval's terms (:func:`reward_terms`): each r_x
  is the Euclidean norm over the joints of the normalised RMS of x over the interval's 1000
  simulation steps (so that a switch's torque peak between two samples counts), plus ``cost``
  when the interval ran the centralized structure. The per-step quantities are in
  :attr:`ISMSwitching.last_info`.

A switch restarts the entering structure's integral sliding mode (Sigma = 0); with
``bumpless_transfer: false`` (the default here) its estimate restarts from zero too, so the torque
jumps at the switch, as in Fig 6.6.

Randomness comes only from the task's ``random`` (a ``numpy.random.Generator``), drawn at each
reset in the order q0*, q_tm*, t_m, sigma0.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
from dm_control.rl import control
from dm_env import specs

from selfconf.config import Ch6Cfg, ComauCaseCfg, SwitchingRewardCfg, SwitchingTrajectoryCfg, deg2rad
from selfconf.control import switched as core
from selfconf.control.cases import out_and_back
from selfconf.control.switched import Reference
from selfconf.envs.seeding import SeededTask
from selfconf.robots.planar import PlanarRobot, comau_planar

#: Observation keys of (6.15), in order (3 values each).
OBSERVATION_KEYS = ("e", "e_dot", "e_ddot", "eta", "tau")
#: Per-step quantities kept in ``last_info``.
INFO_KEYS = ("sigma", "switched", "r_tau", "r_e", "r_ed", "r_edd", "cost", "reward")
#: Below this the action selects the decentralized structure (sigma = round(a), a in [1, 2]).
ACTION_THRESHOLD = 1.5
DECENTRALIZED, CENTRALIZED = 1, 2


def structure_from_action(action) -> int:
    """sigma of (6.16) from NAF's continuous output a in [1, 2]: round(a) (1 below 1.5, else 2)."""
    a = np.asarray(action, dtype=np.float64).reshape(-1)
    if a.shape != (1,):
        raise ValueError(f"action must hold one value (the structure flag in [1, 2]), got shape {np.shape(action)}")
    v = float(a[0])
    if not (1.0 <= v <= 2.0):  # False for NaN too
        raise ValueError(f"action {v!r} is outside [1, 2] (1 decentralized, 2 centralized; never clipped)")
    return DECENTRALIZED if v < ACTION_THRESHOLD else CENTRALIZED


def reward_terms(rms: dict[str, np.ndarray], cfg: SwitchingRewardCfg) -> dict[str, float]:
    """r_torque, r_e, r_e_dot, r_e_ddot of (6.17): the Euclidean norm over the joints of each
    quantity's per-joint RMS divided by its scale. ``rms`` has keys tau, e, ed, edd (shape (3,))."""
    scale = {"tau": cfg.tau_scale, "e": cfg.e_scale, "ed": cfg.ed_scale, "edd": cfg.edd_scale}
    return {f"r_{k}": float(np.linalg.norm(np.asarray(rms[k], float) / np.asarray(scale[k], float)))
            for k in ("tau", "e", "ed", "edd")}


def switching_reward(terms: dict[str, float], cfg: SwitchingRewardCfg, cost: float, sigma: int) -> float:
    """Reward (6.17): r = -(c1 r_torque + c2 r_e + c3 r_e_dot + c4 r_e_ddot + cost), the cost
    counting only while the centralized structure (sigma = 2) runs. ``terms`` from
    :func:`reward_terms`."""
    penalty = cfg.c1 * terms["r_tau"] + cfg.c2 * terms["r_e"] + cfg.c3 * terms["r_ed"] + cfg.c4 * terms["r_edd"]
    return -(penalty + (cost if sigma == CENTRALIZED else 0.0))


@dataclass(frozen=True, eq=False)
class EpisodeSpec:
    """One episode's reference and start: TVP q0* -> q_tm* at t_m -> q0*, q(0), sigma(0)."""

    q0_ref: np.ndarray
    q_tm: np.ndarray
    t_m: float
    q0: np.ndarray
    sigma0: int

    @classmethod
    def from_cfg(cls, traj: SwitchingTrajectoryCfg) -> "EpisodeSpec":
        return cls(np.array(deg2rad(traj.q0_ref_deg)), np.array(deg2rad(traj.q_tm_deg)), float(traj.t_m),
                   np.array(deg2rad(traj.q0_deg)), int(traj.sigma0))


def sample_episode(rng: np.random.Generator, cfg: Ch6Cfg) -> EpisodeSpec:
    """A training episode of Sec 6.4, drawn in the order q0*, q_tm*, t_m, sigma0."""
    ep = cfg.episode
    lo, hi = np.deg2rad(np.array(ep.q_range_deg, float)).T
    q0_ref = rng.uniform(lo, hi)
    q_tm = rng.uniform(lo, hi)
    t_m = float(rng.uniform(*ep.t_m_range))
    sigma0 = int(rng.integers(1, 2, endpoint=True))
    return EpisodeSpec(q0_ref, q_tm, t_m, q0_ref + np.deg2rad(np.array(ep.initial_offset_deg, float)), sigma0)


def episode_reference(spec: EpisodeSpec, t_final: float, dt: float, cruise_factor: float) -> Reference:
    """q*, qd*, qdd* at t = 0, dt, ..., t_final (n + 1 samples: the last is the final decision's)."""
    n = int(round(t_final / dt))
    t = np.arange(n + 1) * dt
    return out_and_back(spec.q0_ref, spec.q_tm, spec.t_m, t, t_final, cruise_factor)


class SwitchingPhysics(control.Physics):
    """dm_control ``Physics`` over the compiled switched-structure loop (plant + both ISM
    structures). :meth:`load` starts an episode; :meth:`set_structure` chooses sigma for the
    coming steps; :meth:`step` runs ``n_sub_steps`` simulation steps in one compiled call and
    keeps their RMS values (:attr:`interval_rms`)."""

    def __init__(self, robot: PlanarRobot, comau: ComauCaseCfg, bumpless: bool):
        self.robot = robot
        self.ctrl = comau.control
        self.dt = float(comau.sim.dt)
        self.k_r_nominal = np.array(comau.robot.k_r, float)
        self.bumpless = bool(bumpless)
        self.dec_torque = self.ctrl.dec_domain == "torque"
        # the structure is set from outside between segments; no transient excluded from max |Sigma|
        self._law = core.law_args(self.ctrl, core.MODE_EXTERNAL, core.METHOD_ISM, 0.0, self.bumpless)
        self._ref: Reference | None = None
        self._k = 0
        self._trace_every = 0
        self._trace: list = []
        self.interval_rms: dict[str, np.ndarray] = {}
        self.n_switches = 0
        n = robot.n
        self._L1 = (np.zeros(1), np.zeros(1), np.zeros(1), np.zeros((12, 1, n)))
        self._sw = (np.zeros(1), np.zeros(1, dtype=np.int64))

    # -- dm_control Physics API -------------------------------------------------------------------
    def time(self) -> float:
        return self._k * self.dt

    def timestep(self) -> float:
        return self.dt

    def reset(self) -> None:
        self._ref, self._k, self._trace, self.interval_rms, self.n_switches = None, 0, [], {}, 0

    def after_reset(self) -> None:
        pass

    def step(self, n_sub_steps: int = 1) -> None:
        if self._ref is None:
            raise RuntimeError("no episode loaded (call load() first)")
        k0, k1 = self._k, self._k + int(n_sub_steps)
        if k1 > self.n_steps:
            raise ValueError(f"step to k = {k1} runs past the reference's {self.n_steps} simulation steps")
        n = self.robot.n
        acc = core.new_accumulators(n)
        every = self._trace_every
        if every:
            if k0 % every or (k1 - k0) % every:
                raise ValueError(f"trace_every={every} must divide the segment [{k0}, {k1})")
            m = (k1 - k0) // every
            logs = (np.zeros(m), np.zeros(m), np.zeros(m), np.zeros((12, m, n)))
        else:
            every, logs = 1 << 62, self._L1
        r = self._ref
        core.run_segment(self._plant, self._law, r.q, r.qd, r.qdd, self.dt, self._st, acc, k0, k1, every,
                         (*logs, *self._sw))
        self._k = k1
        steps = float(k1 - k0)
        self.interval_rms = {name: np.sqrt(acc[i] / steps) for name, i in (("e", 0), ("tau", 1), ("ed", 4), ("edd", 5))}
        if self._trace_every:
            self._trace.append(logs)

    # -- episode ------------------------------------------------------------------------------------
    def load(self, reference: Reference, q0, sigma0: int, trace_every: int = 0) -> None:
        """Start an episode on ``reference`` (n + 1 samples) from q0 at rest with structure sigma0;
        with ``trace_every`` > 0 every n-th step is logged (:meth:`trace`)."""
        if sigma0 not in (DECENTRALIZED, CENTRALIZED):
            raise ValueError(f"sigma0 must be 1 or 2, got {sigma0!r}")
        self.reset()
        self._ref = Reference(*(np.ascontiguousarray(a, dtype=float) for a in (reference.q, reference.qd, reference.qdd)))
        n = self.robot.n
        self._k_r = np.ascontiguousarray(np.broadcast_to(self.k_r_nominal, self._ref.q.shape))
        self._B_bar = np.diag(self.robot.B(self._ref.q[0]))
        self._plant = core.plant_args(self.robot, self._k_r, self.k_r_nominal, self._B_bar)
        self._st = core.new_state(n, np.asarray(q0, float), np.zeros(n), int(sigma0))
        self._trace_every = int(trace_every)

    @property
    def n_steps(self) -> int:
        """Simulation steps the loaded reference allows (its samples minus the last)."""
        return 0 if self._ref is None else self._ref.q.shape[0] - 1

    @property
    def sigma(self) -> int:
        return int(self._st[-1][core.F_SIGMA])

    def set_structure(self, sigma: int) -> bool:
        """Run ``sigma`` from the next step on; True if that is a switch."""
        if sigma not in (DECENTRALIZED, CENTRALIZED):
            raise ValueError(f"sigma must be 1 (decentralized) or 2 (centralized), got {sigma!r}")
        F = self._st[-1]
        if sigma == F[core.F_SIGMA]:
            return False
        F[core.F_SIGMA] = sigma
        F[core.F_ENTERING] = 1
        self.n_switches += 1
        return True

    def _field(self, name: str) -> np.ndarray:
        return self._st[core.STATE_FIELDS.index(name)]

    def errors(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(e, e_dot, e_ddot) at the current instant; e_ddot is the backward difference of e_dot
        over the last simulation step (qd of the previous step is qd - dt qdd: semi-implicit Euler)."""
        k, r = self._k, self._ref
        q, qd, qdd = self._field("q"), self._field("qd"), self._field("qdd")
        e = r.q[k] - q
        ed = r.qd[k] - qd
        if k == 0:
            return e, ed, np.zeros_like(e)
        ed_prev = r.qd[k - 1] - (qd - self.dt * qdd)
        return e, ed, (ed - ed_prev) / self.dt

    def torques(self) -> np.ndarray:
        """Joint torques of the last simulation step, N m."""
        return self._field("tau").copy()

    def estimate_torque(self) -> np.ndarray:
        """The active structure's perturbation estimate eta_hat as a joint torque, N m."""
        v = self._field("v")
        if self.sigma == DECENTRALIZED:
            if self.dec_torque:
                return v.copy()
            return (self.k_r_nominal ** 2 * self.robot.J_m + self._B_bar) * v
        return self.robot.B(self._field("q"), self.k_r_nominal) @ v

    def trace(self) -> dict[str, np.ndarray]:
        """The logged steps (``load(trace_every=...)``): t, sigma and the signals of
        :data:`selfconf.control.switched.LOG_SIGNALS`."""
        if not self._trace:
            return {}
        t, sig, _, L = (np.concatenate([seg[i] for seg in self._trace], axis=-1 if i < 3 else 1) for i in range(4))
        return {"t": t, "sigma": sig, **{name: L[i] for i, name in enumerate(core.LOG_SIGNALS)}}


class ISMSwitching(SeededTask):
    """Choose the control structure every ``decision_dt`` (Secs 6.2.3-6.3)."""

    def __init__(self, cfg: Ch6Cfg, cost: float, n_sub_steps: int, cruise_factor: float,
                 random: int | np.random.Generator | None = None,
                 trajectory: SwitchingTrajectoryCfg | EpisodeSpec | None = None, trace_every: int = 0):
        super().__init__(random=0)  # dm_control's RandomState is replaced by a Generator below
        if not (cost >= 0 and math.isfinite(cost)):
            raise ValueError(f"cost must be a finite value >= 0, got {cost!r}")
        self.reseed(random)
        self.cfg, self.cost = cfg, float(cost)
        self.fixed = EpisodeSpec.from_cfg(trajectory) if isinstance(trajectory, SwitchingTrajectoryCfg) else trajectory
        self.spec: EpisodeSpec | None = None
        self.n_sub_steps, self.cruise_factor, self.trace_every = int(n_sub_steps), float(cruise_factor), int(trace_every)
        self._switched = False
        self._sigma = DECENTRALIZED
        self._reward = 0.0
        self.last_info: dict = {}


    def action_spec(self, physics):
        return specs.BoundedArray(shape=(1,), dtype=np.float64, minimum=1.0, maximum=2.0,
                                  name="sigma (1 decentralized, 2 centralized; rounded)")

    def observation_spec(self, physics):
        return OrderedDict((k, specs.Array((3,), np.float64, name=k)) for k in OBSERVATION_KEYS)

    def initialize_episode(self, physics: SwitchingPhysics):
        spec = self.fixed if self.fixed is not None else sample_episode(self._random, self.cfg)
        ref = episode_reference(spec, self.cfg.episode.t_final, physics.dt, self.cruise_factor)
        physics.load(ref, spec.q0, spec.sigma0, self.trace_every)
        self.spec = spec
        # the randomly chosen structure runs the first interval; the agent decides from then on
        physics.step(self.n_sub_steps)
        self._sigma = spec.sigma0
        self._reward = 0.0
        self.last_info = {}

    def before_step(self, action, physics: SwitchingPhysics):
        sigma = structure_from_action(action)
        self._switched = physics.set_structure(sigma)
        self._sigma = sigma

    def after_step(self, physics: SwitchingPhysics):
        terms = reward_terms(physics.interval_rms, self.cfg.reward)
        self._reward = float(switching_reward(terms, self.cfg.reward, self.cost, self._sigma))
        self.last_info = {"sigma": self._sigma, "switched": bool(self._switched), **terms,
                          "cost": self.cost if self._sigma == CENTRALIZED else 0.0, "reward": self._reward}

    def get_observation(self, physics: SwitchingPhysics):
        r = self.cfg.reward
        e, ed, edd = physics.errors()
        tau_s = np.asarray(r.tau_scale, float)
        obs = OrderedDict()
        obs["e"] = e / np.asarray(r.e_scale, float)
        obs["e_dot"] = ed / np.asarray(r.ed_scale, float)
        obs["e_ddot"] = edd / np.asarray(r.edd_scale, float)
        obs["eta"] = physics.estimate_torque() / tau_s
        obs["tau"] = physics.torques() / tau_s
        return obs

    def get_reward(self, physics):
        return self._reward


def make_env(comau: ComauCaseCfg, cfg: Ch6Cfg, cost: float, seed: int | None = 0,
             trajectory: SwitchingTrajectoryCfg | EpisodeSpec | None = None,
             trace_every: int = 0) -> control.Environment:
    """The switching environment for one ``cost``: Chapter 5's Comau plant and gains
    (``comau``), Chapter 6's episodes and reward (``cfg``); a fixed ``trajectory`` for validation."""
    ep = cfg.episode
    n_sub = ep.decision_dt / comau.sim.dt
    if abs(n_sub - round(n_sub)) > 1e-6:
        raise ValueError(f"ch6.episode.decision_dt={ep.decision_dt} is not a multiple of ch5.comau.sim.dt={comau.sim.dt}")
    physics = SwitchingPhysics(comau_planar(comau.robot), comau, ep.bumpless_transfer)
    task = ISMSwitching(cfg, cost, int(round(n_sub)), comau.cruise_factor, random=seed,
                        trajectory=trajectory, trace_every=trace_every)
    # n_decisions intervals, the first run by sigma0 during reset: n_decisions - 1 agent steps; the
    # half step keeps float rounding from moving the end (dm_control ends at step_count >= limit)
    time_limit = (ep.n_decisions - 1 - 0.5) * ep.decision_dt
    return control.Environment(physics, task, time_limit=time_limit, n_sub_steps=task.n_sub_steps)


def make_gym_env(comau: ComauCaseCfg, cfg: Ch6Cfg, cost: float, seed: int | None = 0, **kw):
    """The Gymnasium view (:class:`~selfconf.envs.gym_adapter.DmControlGym`) of :func:`make_env`."""
    from selfconf.envs.gym_adapter import DmControlGym

    return DmControlGym(make_env(comau, cfg, cost, seed, **kw))
