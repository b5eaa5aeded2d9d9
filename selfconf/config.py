"""``params.yaml`` -> validated, typed, frozen config objects (pydantic).

Only ``pipeline/`` reads ``params.yaml``; the library takes these objects. Every field names its
source in the thesis (table or equation) or says that it is a modelling choice of ours (then it is
listed in the Deviations section of ``thesis_tables.md``).

The models hold no values: every key is written in ``params.yaml`` (a missing one is an error
naming it; ``tests/test_config.py`` fails on a code default), so a value has one home. The only
keys a file may leave out are :class:`TaskCfg`'s that its target or obstacle motion does not use.
Where one chapter takes another's settings, ``params.yaml`` says so with a YAML anchor and merge
key (``ch12.naf: {<<: *ch9_naf, ...}``).

A bad file stops with one :class:`ConfigError` that names every offending key path and what is
allowed, before any stage writes output::

    params.yaml: invalid parameters
      - ch5.comau.control.dec.K_P.1: Input should be greater than 0 (got -1.0)
      - ch5.vga.control.switching.T_dw: Input should be greater than 0 (got 0.0)
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

PosFloat = Annotated[float, Field(gt=0)]
NonNegFloat = Annotated[float, Field(ge=0)]
PosInt = Annotated[int, Field(gt=0)]


#: Most time steps one simulation may take (a duration over a step): a guard against a typo in a
#: duration or a step (``t_end: 1e9``, ``dt: 1e-12``) that would otherwise surface as an hour of
#: simulation or an out-of-memory error instead of an error naming the key.
MAX_STEPS = 10_000_000


class ConfigError(ValueError):
    """A ``params.yaml`` that does not validate; the message names each bad key path."""


class Strict(BaseModel):
    """Base: unknown keys are errors, objects are immutable, and every number is finite (NaN and
    +-inf are refused with the key named; no key of params.yaml takes an infinite value)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


def step_count(duration: float, dt: float, duration_key: str, dt_key: str) -> int:
    """round(duration / dt), the steps of a simulation, or a ``ValueError`` naming both keys when it
    exceeds :data:`MAX_STEPS`."""
    n = duration / dt
    if not n <= MAX_STEPS:
        raise ValueError(f"{duration_key} / {dt_key} = {duration:g} / {dt:g} = {n:.3g} steps, "
                         f"more than the {MAX_STEPS:,} one simulation may take")
    return int(round(n))


# --------------------------------------------------------------------------------------------
# Chapter 2: trajectories (Figs 2.9-2.11)
# --------------------------------------------------------------------------------------------
class CubicCfg(Strict):
    """Cubic point-to-point, Eqs (2.22)-(2.23); Fig 2.9 uses 0 -> 30 deg in 1 s."""

    q_i_deg: float
    q_f_deg: float
    qd_i_deg: float
    qd_f_deg: float
    t_f: PosFloat


class QuinticCfg(CubicCfg):
    """Quintic point-to-point, Eqs (2.24)-(2.25); Fig 2.10."""

    qdd_i_deg: float
    qdd_f_deg: float


class TVPCfg(Strict):
    """Trapezoidal velocity profile, Eqs (2.26)-(2.29); Fig 2.11 uses 0 -> 60 deg, 66 deg/s, 1 s."""

    q_i_deg: float
    q_f_deg: float
    qd_c_deg: PosFloat
    t_f: PosFloat

    @model_validator(mode="after")
    def _cruise_bound(self) -> "TVPCfg":
        span = abs(self.q_f_deg - self.q_i_deg)
        lo, hi = span / self.t_f, 2.0 * span / self.t_f
        if span > 0 and not (lo < self.qd_c_deg <= hi):
            raise ValueError(
                f"qd_c_deg={self.qd_c_deg} violates the cruise-velocity bound (2.27): "
                f"{lo:g} < |qd_c| <= {hi:g} deg/s for this displacement and t_f"
            )
        return self


class Ch2Cfg(Strict):
    cubic: CubicCfg
    quintic: QuinticCfg
    tvp: TVPCfg
    n_samples: Annotated[int, Field(ge=2)]


# --------------------------------------------------------------------------------------------
# Chapter 5: sliding-mode example (Fig 5.1)
# --------------------------------------------------------------------------------------------
class SMCExampleCfg(Strict):
    """Relay SMC on the perturbed double integrator, Eqs (5.2)-(5.6)."""

    c1_values: list[PosFloat]
    K: PosFloat
    x0: tuple[float, float]
    eta_amplitude: NonNegFloat
    eta_frequency_hz: NonNegFloat
    dt: PosFloat
    t_end: PosFloat

    @model_validator(mode="after")
    def _relay_dominates(self) -> "SMCExampleCfg":
        step_count(self.t_end, self.dt, "t_end", "dt")
        if self.eta_amplitude >= self.K:
            raise ValueError(f"eta_amplitude={self.eta_amplitude} must be below the relay gain K={self.K} (5.6)")
        return self


# --------------------------------------------------------------------------------------------
# Chapter 5: robots
# --------------------------------------------------------------------------------------------
class VGAArmCfg(Strict):
    """2-DoF planar arm with Variable Gear Actuators: Table 5.1 ([26] Ch 7).

    ``J_m`` (rotor inertia, reflected as k_r^2 J_m) is not in Table 5.1: 0.01 kg m^2 is the value of
    the same example in Siciliano et al. The reduction ratio follows
    k_r(t) = mid + amp sin(2 pi t / k_r_period + phase) between ``k_r_min`` and ``k_r_nominal``,
    with k_r(0) = ``k_r_start`` and rising at t = 0 (Sec 5.5.1; period and direction are ours).
    """

    a: list[PosFloat]
    l: list[PosFloat]
    m_l: list[PosFloat]
    I_l: list[PosFloat]
    J_m: list[NonNegFloat]
    F_v: list[NonNegFloat]
    F_s: list[NonNegFloat]
    k_r_nominal: PosFloat
    k_r_min: PosFloat
    k_r_start: PosFloat
    k_r_period: PosFloat
    gravity: NonNegFloat

    @model_validator(mode="after")
    def _check(self) -> "VGAArmCfg":
        for name in ("a", "l", "m_l", "I_l", "J_m", "F_v", "F_s"):
            if len(getattr(self, name)) != 2:
                raise ValueError(f"{name} must have 2 entries (one per joint)")
        if not (self.k_r_min <= self.k_r_start <= self.k_r_nominal):
            raise ValueError("need k_r_min <= k_r_start <= k_r_nominal")
        return self


class ComauPlanarCfg(Strict):
    """Comau Smart3-S2, vertical planar 3-DoF model of Appendix A (Table A.1).

    ``gamma`` are gamma_1..gamma_12 of Table A.1 (gamma_7..12 = F_s1, F_v1, F_s2, F_v2, F_s3, F_v3).
    ``J_m`` and ``k_r`` (rotor inertias and reduction ratios, reflected into the joint inertia as
    k_r^2 J_m, Eqs 5.13-5.15) are not given by the thesis: plausible values of ours (Deviations).
    """

    gamma: list[float]
    l: list[PosFloat]
    J_m: list[NonNegFloat]
    k_r: list[PosFloat]
    gravity: NonNegFloat
    #: (A.5) prints g_1 = gamma_4 sin q_1 + g (gamma_5 ... + gamma_6 ...): the gamma_4 term has no g.
    #: False keeps (A.5) as printed; True multiplies it by ``gravity`` (dimensionally consistent).
    gravity_on_gamma4: bool
    #: Direction of q = 0. (A.5) as printed is the gravity torque of an arm hanging at q = 0; for an
    #: upright zero pose (params.yaml's choice) the same terms change sign, g = -(A.5).
    zero_pose: Literal["upright", "hanging"]

    @model_validator(mode="after")
    def _check(self) -> "ComauPlanarCfg":
        if len(self.gamma) != 12:
            raise ValueError("gamma must list the 12 parameters of Table A.1")
        if any(g <= 0 for g in self.gamma):
            raise ValueError("every gamma of Table A.1 is positive")
        for name in ("l", "J_m", "k_r"):
            if len(getattr(self, name)) != 3:
                raise ValueError(f"{name} must have 3 entries (one per joint)")
        return self


# --------------------------------------------------------------------------------------------
# Chapter 5: the switched-structure controller
# --------------------------------------------------------------------------------------------
class StructureGains(Strict):
    """Gains of one structure (Tables 5.2, 5.3): ISM gain K, PD gains K_P and K_D, per joint."""

    K: list[PosFloat]
    K_P: list[PosFloat]
    K_D: list[PosFloat]

    @model_validator(mode="after")
    def _same_length(self) -> "StructureGains":
        if not (len(self.K) == len(self.K_P) == len(self.K_D)):
            raise ValueError("K, K_P and K_D must have one entry per joint")
        return self


class SwitchingCfg(Strict):
    """Switching block (5.36)-(5.37). With two thresholds (Sec 5.5.2): decentralized -> centralized
    when J_1 > ``P_up``; centralized -> decentralized when J_2 < ``P_down``. Case study 1 uses one
    threshold P for both. ``sigma0`` is the initial structure (1 dec., 2 cen.)."""

    P_up: PosFloat
    P_down: PosFloat
    T_dw: PosFloat
    sigma0: Literal[1, 2]


class ADRCCfg(Strict):
    """Linear ESO-based ADRC (Sec 5.6, [60]): observer bandwidth per structure (rad/s); ESO gains
    beta = (3 w, 3 w^2, w^3). Values are ours (the thesis gives none)."""

    omega_o_dec: PosFloat
    omega_o_cen: PosFloat


class ControllerCfg(Strict):
    """Switched ISM controller (Secs 5.3-5.4)."""

    dec: StructureGains
    cen: StructureGains
    #: Domain of the decentralized discontinuous action u_11: "acceleration" as in (5.17)-(5.18), or
    #: "torque" (the Comau adaptation of Sec 5.5.2, where J_1 is compared with P_tau in N m).
    dec_domain: Literal["acceleration", "torque"]
    #: Sliding variable s = S x = lambda e + e_dot (5.39); lambda is ours.
    S_lambda: list[PosFloat]
    #: Time constant mu of the equivalent-control filter (5.49), seconds (ours).
    mu: PosFloat
    #: Relative error of the centralized model's friction replica: n_hat != n (5.26) (ours).
    friction_model_error: Annotated[float, Field(ge=0, le=1)]
    switching: SwitchingCfg
    adrc: ADRCCfg
    #: On a switch the entering structure starts with Sigma = 0 and, if True, an estimate chosen so
    #: that the torque is continuous (bumpless transfer, ours); if False, with a zero estimate, as at
    #: t = 0 (the torque then jumps: the peaks of Fig 6.6).
    bumpless: bool

    @model_validator(mode="after")
    def _lengths(self) -> "ControllerCfg":
        n = len(self.dec.K)
        if len(self.cen.K) != n or len(self.S_lambda) != n:
            raise ValueError("dec, cen and S_lambda must have the same number of joints")
        return self


class SimCfg(Strict):
    dt: PosFloat
    t_end: PosFloat
    #: Keep every n-th sample in the stored logs (RMS values always use every step).
    log_every: PosInt

    @model_validator(mode="after")
    def _steps(self) -> "SimCfg":
        step_count(self.t_end, self.dt, "t_end", "dt")
        if self.t_end < 10 * self.dt:
            raise ValueError("t_end must span at least 10 time steps")
        return self


class VGACaseCfg(Strict):
    """Case study 1 (Sec 5.5.1): constant reference of 10 rad from q(0) = 0, step 5e-4 s."""

    robot: VGAArmCfg
    control: ControllerCfg
    sim: SimCfg
    reference_rad: float
    q0: list[float]


class ComauExampleCfg(Strict):
    """One pick-and-place example (Sec 5.5.2): TVP from ``q_start_deg`` to ``q_goal_deg`` until
    ``t_inversion``, then back; robot starts at ``q0_deg``."""

    q0_deg: list[float]
    q_start_deg: list[float]
    q_goal_deg: list[float]
    t_inversion: PosFloat


class ProfilesCfg(Strict):
    """Table 5.5: ten out-and-back TVP references, one per q_ddot_max of the table (rad/s^2)."""

    qdd_max: list[PosFloat]


class SensitivityCfg(Strict):
    """Scales applied to the unknown rotor inertias J_m (Comau) to show how Table 5.4 moves."""

    J_m_scale: list[PosFloat]


class ComauCaseCfg(Strict):
    """Case study 2 (Sec 5.5.2): Comau Smart3-S2, step 5e-5 s, Table 5.3 gains."""

    robot: ComauPlanarCfg
    control: ControllerCfg
    sim: SimCfg
    #: TVP cruise velocity as a fraction of the (2.27) interval: qd_c = cruise_factor |dq| / t_f,
    #: with 1 < cruise_factor <= 2 (ours: the thesis gives no cruise velocities).
    cruise_factor: Annotated[float, Field(gt=1.0, le=2.0)]
    examples: dict[str, ComauExampleCfg]
    profiles: ProfilesCfg
    sensitivity: SensitivityCfg


class Ch5Cfg(Strict):
    smc: SMCExampleCfg
    vga: VGACaseCfg
    comau: ComauCaseCfg

    @model_validator(mode="after")
    def _joints(self) -> "Ch5Cfg":
        if len(self.vga.control.dec.K) != 2:
            raise ValueError("vga.control gains need 2 joints")
        if len(self.comau.control.dec.K) != 3:
            raise ValueError("comau.control gains need 3 joints")
        return self


# --------------------------------------------------------------------------------------------
# Chapter 9: end-to-end collision avoidance with NAF (Sec 9.2-9.4, Table 9.1)
# --------------------------------------------------------------------------------------------
class RewardCfg(Strict):
    """Reward (9.6)-(9.10); Table 9.1's values are in params.yaml (ch9.reward)."""

    c1: NonNegFloat  #: weight of the tracking term R_T (9.7)
    c2: NonNegFloat  #: weight of the action term R_A = ||qdot*||^2 (9.8)
    c3: PosFloat  #: weight of the obstacle term R_O (9.10)
    delta: PosFloat  #: Huber threshold of (9.7), m
    p: PosFloat  #: decay exponent of (9.9)
    d_ref: PosFloat  #: reference distance of (9.9), m
    k_r: NonNegFloat  #: minimum proportion R_O / R_T of (9.10)


class ObstacleMotionCfg(Strict):
    """Random obstacle motion of Cases 2 and 4 (Sec 9.4: 'can change direction at any time or
    stop for an interval of time'). The rates are ours."""

    p_reverse: Annotated[float, Field(ge=0, le=1)]  #: per control step
    p_stop: Annotated[float, Field(ge=0, le=1)]  #: per control step, while moving
    stop_steps: tuple[PosInt, PosInt]  #: uniform stop length, control steps


class SceneCfg(Strict):
    """The scene of Sec 9.3 (Figure 9.3). Sizes are the thesis'; placements are ours."""

    line_width: PosFloat  #: production line extent along y, m
    line_depth: PosFloat  #: production line extent along x, m
    line_height: PosFloat  #: production line height above the floor, m
    line_x: PosFloat  #: line centre, distance from the robot base along x, m (ours)
    target_distance: PosFloat  #: fixed target: distance from the home end-effector, m
    obstacle_radius: PosFloat  #: m
    obstacle_speed: PosFloat  #: m/s
    path_length: PosFloat  #: obstacle path along y, m
    path_x: PosFloat  #: obstacle path, distance from the base along x, m (ours)
    path_z: PosFloat  #: obstacle path height, m (ours)
    obstacle_motion: ObstacleMotionCfg
    #: The sphere collidable by the arm (V-Rep's "respondable", Sec 9.3): MuJoCo contacts between
    #: the obstacle and the arm's links, so the kinematic sphere pushes the arm (ours: D9.12).
    obstacle_contacts: bool


#: The TaskCfg keys each target or obstacle motion reads (the others leave them unset).
TASK_KEYS_FOR = {
    "conveyor": ("target_speed",),
    "random_plane": ("obstacle_area", "obstacle_area_x"),
    "random_3d": ("obstacle_area", "obstacle_area_x", "obstacle_height"),
}


class TaskCfg(Strict):
    """One collision-avoidance case (Secs 9.4, 10.2): target and obstacle behaviour, initial pose.

    Chapter 10's cases add a ``conveyor`` target (uniform start on the line, then along the line at
    ``target_speed``, back and forth between its ends; Case 5) and an obstacle moving at random in
    an area (``random_plane``: ``obstacle_area`` = (x extent, y extent) centred at
    (``obstacle_area_x``, 0) at the path height, Case 6) or a volume (``random_3d``: the same area
    between the heights ``obstacle_height``, Case 7)."""

    target: Literal["fixed", "random", "conveyor"]
    obstacle: Literal["deterministic", "random", "random_plane", "random_3d"]
    random_init: bool  #: q0 uniform over the joint ranges (Sec 9.4, 'Random initial configuration')
    #: The keys below apply to some motions only (:data:`TASK_KEYS_FOR`): a case writes exactly the
    #: ones its target and obstacle use; the others stay unset (None).
    target_speed: PosFloat | None = None  #: m/s, conveyor target (Sec 10.2, Case 5)
    obstacle_area: tuple[PosFloat, PosFloat] | None = None  #: m, x and y extents (Sec 10.2: 1.3 m x 0.75 m)
    obstacle_area_x: PosFloat | None = None  #: m, centre of the area along x (ours: overlaps the line)
    obstacle_height: tuple[PosFloat, PosFloat] | None = None  #: m, random_3d height range (ours)

    @model_validator(mode="after")
    def _applicable(self) -> "TaskCfg":
        wanted = set(TASK_KEYS_FOR.get(self.target, ())) | set(TASK_KEYS_FOR.get(self.obstacle, ()))
        for key in ("target_speed", "obstacle_area", "obstacle_area_x", "obstacle_height"):
            given = getattr(self, key) is not None
            if key in wanted and not given:
                raise ValueError(f"{key} is needed by target={self.target!r} / obstacle={self.obstacle!r}")
            if given and key not in wanted:
                users = sorted(m for m, keys in TASK_KEYS_FOR.items() if key in keys)
                raise ValueError(f"{key} applies only to {' or '.join(users)} (this case: target={self.target!r}, "
                                 f"obstacle={self.obstacle!r}); remove it")
        if self.obstacle_height is not None and not self.obstacle_height[0] < self.obstacle_height[1]:
            raise ValueError(f"obstacle_height must be (low, high), got {self.obstacle_height}")
        return self


class EnvCfg(Strict):
    """Timing of the episode (Table 9.1) and of the physics (Sec 9.3.1)."""

    n_steps: PosInt  #: control steps per episode
    control_dt: PosFloat  #: s
    physics_dt: PosFloat  #: s (200 Hz)
    #: Low-level velocity loop bandwidth, 1/s (ours: 'near-perfect tracking', Sec 9.2.2): the gain of
    #: joint i is velocity_gain * M_ii(q), rescheduled every control step. Must satisfy
    #: velocity_gain * physics_dt < 1, else a torque-saturated physics step overshoots the
    #: reference and the loop chatters between the torque limits.
    velocity_gain: PosFloat
    #: Bound on the action qdot* (9.5), rad/s: ``speed_limits`` (each joint's maximum speed), one
    #: value for every joint, or one per joint; a joint's bound is never above its speed limit. The
    #: policy's tanh output spans [-bound, bound] (the thesis gives no bound on qdot*: D9.11).
    action_bound: Literal["speed_limits"] | PosFloat | tuple[PosFloat, ...]
    #: A case's random initial configuration (``random_init``) is drawn uniformly from this fraction
    #: of each joint's range around home: 1 is the whole range (Sec 9.5, "sampling with a uniform
    #: distribution over each joint's motion range"); below 1, the "randomly perturbed" home of the
    #: same section (D9.16).
    random_init_range: PosFloat

    @model_validator(mode="after")
    def _substeps(self) -> "EnvCfg":
        if self.random_init_range > 1.0:
            raise ValueError(f"random_init_range={self.random_init_range:g} must be in (0, 1]: a fraction of each "
                             "joint's range")
        step_count(self.n_steps * self.control_dt, self.physics_dt, "n_steps * control_dt", "physics_dt")
        n = self.control_dt / self.physics_dt
        if abs(n - round(n)) > 1e-9:
            raise ValueError(f"control_dt={self.control_dt} is not a multiple of physics_dt={self.physics_dt}")
        if self.velocity_gain * self.physics_dt >= 1.0:
            raise ValueError(f"velocity_gain * physics_dt = {self.velocity_gain * self.physics_dt:g} must be < 1 "
                             f"(velocity_gain < {1.0 / self.physics_dt:g} 1/s at physics_dt={self.physics_dt})")
        return self


class NAFCfg(Strict):
    """NAF hyperparameters (Algorithm 2, Table 9.1; the network and batch are ours)."""

    learning_rate: PosFloat  #: eta, Table 9.1
    #: eta at the end of a training, reached linearly from ``learning_rate`` (ours; None: constant,
    #: as Table 9.1)
    learning_rate_final: PosFloat | None
    #: the TD loss of Algorithm 2: "mse" (its squared error) or "smooth_l1" (Huber, ours)
    loss: Literal["mse", "smooth_l1"]
    gamma: Annotated[float, Field(gt=0, lt=1)]  #: Table 9.1
    tau: Annotated[float, Field(gt=0, le=1)]  #: Table 9.1
    net_arch: tuple[PosInt, ...]
    #: one trunk of ``net_arch`` for V, mu and L (ours), or one each (theta^V, theta^mu, theta^P of
    #: Algorithm 2, Eq 3.20's "dedicated neural network")
    shared_trunk: bool
    batch_size: PosInt
    buffer_size: PosInt  #: holds a whole training (550 x 360 = 198,000 transitions)
    learning_starts: Annotated[int, Field(ge=0)]
    gradient_steps: PosInt  #: per environment step
    max_grad_norm: PosFloat
    reward_scale: PosFloat  #: rewards of (9.6) are O(1e3-1e4) per step (ours)
    normalize_input: bool  #: 'normalize the mini batch', Algorithm 2
    noise_scale: NonNegFloat  #: Table 9.1
    noise_decay: Annotated[float, Field(ge=0, lt=1)]  #: per episode, Table 9.1
    noise_theta: PosFloat  #: OU mean reversion (ours)
    noise_sigma: PosFloat  #: OU diffusion, in the scaled action space (ours)


class EvalCfg(Strict):
    """Tests of a trained policy (Sec 9.4.1, Figure 9.8)."""

    n_sims: PosInt  #: test simulations per case
    checkpoint_every: PosInt  #: episodes between the Figure 9.8 checkpoints (Case 4)
    converged_after: Annotated[int, Field(ge=0)]  #: Table 9.2 'mean after 300 episodes'
    seed_offset: Annotated[int, Field(ge=0)]  #: test seeds never overlap training seeds


class Ch9Cfg(Strict):
    episodes: PosInt  #: Sec 9.4
    seeds: tuple[Annotated[int, Field(ge=0)], ...]
    checkpoint_case: str  #: the case tested every ``eval.checkpoint_every`` episodes
    resume_every: PosInt  #: episodes between resume states of a training (ours)
    reward: RewardCfg
    scene: SceneCfg
    env: EnvCfg
    naf: NAFCfg
    eval: EvalCfg
    cases: dict[str, TaskCfg]

    @model_validator(mode="after")
    def _cases(self) -> "Ch9Cfg":
        if self.checkpoint_case not in self.cases:
            raise ValueError(f"checkpoint_case={self.checkpoint_case!r} is not one of the cases {sorted(self.cases)}")
        if len(set(self.seeds)) != len(self.seeds):
            raise ValueError(f"seeds must be distinct (got {list(self.seeds)})")
        return self


def merge_overrides(base: dict, overrides: dict, where: str) -> dict:
    """``base`` with the keys of ``overrides`` replaced, key by key into nested mappings; a key
    ``base`` does not have is an error naming its path (``where`` + the key)."""
    out = dict(base)
    for key, value in overrides.items():
        path = f"{where}.{key}"
        if key not in base:
            raise ValueError(f"{path}: no such key to override (has {sorted(base)})")
        if isinstance(value, dict) and isinstance(base[key], dict):
            out[key] = merge_overrides(base[key], value, path)
        else:
            out[key] = value
    return out


def ch9_variant(ch9: Ch9Cfg, overrides: dict, where: str = "overrides") -> Ch9Cfg:
    """``ch9`` with ``overrides`` (a nested mapping of ch9 keys) applied and validated again."""
    merged = merge_overrides(ch9.model_dump(), overrides, where)
    try:
        return Ch9Cfg.model_validate(merged)
    except ValidationError as exc:
        raise ConfigError(_format_errors(exc, where)) from None


class Ch9AblationCfg(Strict):
    """The ablation of why Chapter 9's agents collide: each variant is ``ch9`` with some keys
    replaced (``variants.<name>``: a nested mapping of ch9 keys), trained on ``cases`` x ``seeds``
    at ch9's budget and tested as Chapter 9's runs."""

    cases: tuple[str, ...]
    seeds: tuple[Annotated[int, Field(ge=0)], ...]
    variants: dict[str, dict[str, Any]]
    #: Episodes of the moving average whose maximum is the 'best' and whose last value is the
    #: 'late' reward of a training (late - best < 0: the curve fell after its best).
    window: PosInt
    #: The variant that is ch9 itself (its overrides change nothing): the setup every later
    #: chapter trains with; thesis_tables.md says whether the ablation supports it.
    chosen: str

    @model_validator(mode="after")
    def _chosen(self) -> "Ch9AblationCfg":
        if self.chosen not in self.variants:
            raise ValueError(f"chosen={self.chosen!r} is not one of the variants {sorted(self.variants)}")
        bad = [v for v in self.variants if not re.fullmatch(r"[a-z0-9_]+", v)]
        if bad:
            raise ValueError(f"variant names {bad} must be lower-case letters, digits and '_' (they name folders)")
        return self


# --------------------------------------------------------------------------------------------
# Chapter 10: transfer learning
# --------------------------------------------------------------------------------------------
class TransferCfg(Strict):
    """One transfer study: train ``target`` starting from run ``source`` (same seed) of Chapter 9."""

    source: str
    target: str
    modes: tuple[Literal["model", "experience", "both"], ...]


class ScalabilityRunCfg(Strict):
    """One row of Table 10.2: new case ``case`` (of ``ch10.cases``), transferred from ``source``
    (of ``ch9.cases``)."""

    case: str
    source: str


class Ch10Cfg(Strict):
    """Chapter 10: the Chapter 9 training (``ch9``: episodes, env, reward, NAF) started from a
    source run's model, experience or both. Ex-novo runs are Chapter 9's own."""

    seeds: tuple[Annotated[int, Field(ge=0)], ...]
    #: Eqs (10.1)-(10.2): means over training episodes window[0]..window[1] (1-based, inclusive).
    window: tuple[PosInt, PosInt]
    #: SB3's learn() restarts its step counter: the uniform-random warm-up after a transfer (ours: none,
    #: the transferred model acts and the transferred buffer is sampled from the first step).
    learning_starts_after_transfer: Annotated[int, Field(ge=0)]
    #: Replay capacity with experience transfer: the source's 198,000 transitions plus the new 198,000.
    experience_buffer_size: PosInt
    table_10_1: TransferCfg
    #: The scenarios of Sec 10.2 (Figure 10.1), trained like Chapter 9's cases.
    cases: dict[str, TaskCfg]
    #: Table 10.2: each new case with the Chapter 9 case it is transferred from.
    table_10_2: tuple[ScalabilityRunCfg, ...]
    table_10_2_modes: tuple[Literal["model", "experience", "both"], ...]
    #: Seeds of Table 10.2's runs (ours: the thesis reports one run per case; each seed here costs
    #: 9 trainings of 550 episodes, so this may be a subset of ``seeds``).
    table_10_2_seeds: tuple[Annotated[int, Field(ge=0)], ...]

    @model_validator(mode="after")
    def _check(self) -> "Ch10Cfg":
        extra = [s for s in self.table_10_2_seeds if s not in self.seeds]
        if extra or len(set(self.table_10_2_seeds)) != len(self.table_10_2_seeds) or not self.table_10_2_seeds:
            raise ValueError(f"table_10_2_seeds {list(self.table_10_2_seeds)} must be distinct seeds of ch10.seeds {list(self.seeds)}")
        if not self.window[0] <= self.window[1]:
            raise ValueError(f"window must be (first, last) episode, got {self.window}")
        for run in self.table_10_2:
            if run.case not in self.cases:
                raise ValueError(f"table_10_2 names case {run.case!r}, not one of ch10.cases {sorted(self.cases)}")
        return self


# --------------------------------------------------------------------------------------------
# Chapter 6: the DRL switching block
# --------------------------------------------------------------------------------------------
class SwitchingRewardCfg(Strict):
    """Reward (6.17): weights c1..c4 of the thesis and the per-joint scales that normalise the
    torques, position, velocity and acceleration errors (ours: the thesis does not give them).

    Scales: torques by the torque limits of the Smart S2 joints 2, 3, 5 (the planar model's
    shoulder, elbow, wrist; the controller table behind :mod:`selfconf.robots.comau_smart3`);
    position errors by the half-range of the sampled motion; velocity errors by the joints'
    maximum speeds; acceleration errors by 10 rad/s^2, the order of the training references'
    peak accelerations."""

    c1: NonNegFloat  #: torques
    c2: NonNegFloat  #: position errors
    c3: NonNegFloat  #: velocity errors
    c4: NonNegFloat  #: acceleration errors
    tau_scale: list[PosFloat]
    e_scale: list[PosFloat]
    ed_scale: list[PosFloat]
    edd_scale: list[PosFloat]

    @model_validator(mode="after")
    def _joints(self) -> "SwitchingRewardCfg":
        for name in ("tau_scale", "e_scale", "ed_scale", "edd_scale"):
            if len(getattr(self, name)) != 3:
                raise ValueError(f"{name} must have 3 entries (one per joint of the planar model)")
        return self


class SwitchingEpisodeCfg(Strict):
    """One training episode (Sec 6.4): a random out-and-back TVP q0* -> q_tm* (reached at t_m)
    -> q0* over ``t_final`` seconds, decisions every ``decision_dt`` on the Chapter 5 simulation
    (its ``sim.dt``: 5e-5 s, 1000 substeps per decision)."""

    t_final: PosFloat  #: T_f, Sec 6.4
    decision_dt: PosFloat  #: Sec 6.4
    #: Sampling range of q0* and q_tm* per joint, deg (ours: the thesis says 'within the motion
    #: range of the respective joints' without listing it for the planar model).
    q_range_deg: list[tuple[float, float]]
    #: Range of t_m, s (ours: the thesis samples [0, T_f]; the end points make one segment last
    #: 0 s, i.e. an infinite acceleration).
    t_m_range: tuple[PosFloat, PosFloat]
    #: q(0) = q0* + this, deg (Fig 6.3: q0 = [pi/15, 0, pi/2] for q0* = [0, 0, pi/2]).
    initial_offset_deg: list[float]
    #: Fig 6.6 shows a torque peak at every switch: no bumpless transfer (the Chapter 5 runs use one).
    bumpless_transfer: bool

    @model_validator(mode="after")
    def _check(self) -> "SwitchingEpisodeCfg":
        if len(self.q_range_deg) != 3 or len(self.initial_offset_deg) != 3:
            raise ValueError("q_range_deg and initial_offset_deg need 3 entries (one per joint)")
        for lo, hi in self.q_range_deg:
            if not lo < hi:
                raise ValueError(f"q_range_deg entry ({lo}, {hi}) is empty")
        lo, hi = self.t_m_range
        if not 0 < lo < hi < self.t_final:
            raise ValueError(f"t_m_range must satisfy 0 < lo < hi < t_final = {self.t_final} (got {self.t_m_range})")
        step_count(self.t_final, self.decision_dt, "t_final", "decision_dt")
        n = self.t_final / self.decision_dt
        if abs(n - round(n)) > 1e-9:
            raise ValueError(f"t_final={self.t_final} is not a multiple of decision_dt={self.decision_dt}")
        return self

    @property
    def n_decisions(self) -> int:
        return int(round(self.t_final / self.decision_dt))


class SwitchingTrajectoryCfg(Strict):
    """A predefined validation reference (Fig 6.3 / 6.5): q0* -> q_tm* at t_m -> q0*, start q0."""

    q0_ref_deg: list[float]
    q_tm_deg: list[float]
    t_m: PosFloat
    q0_deg: list[float]
    sigma0: Literal[1, 2]


class SwitchingValidationCfg(Strict):
    """Validation of a trained switching policy (Sec 6.4): the predefined trajectories plus
    ``n_random`` random ones drawn like the training episodes from seeds that never overlap them."""

    trajectories: dict[str, SwitchingTrajectoryCfg]
    figure_trajectory: str  #: the one Figures 6.3, 6.5, 6.6 show
    n_random: PosInt
    seed_offset: Annotated[int, Field(ge=0)]
    trace_every: PosInt  #: keep every n-th simulation step in the figure traces (2.5 ms)

    @model_validator(mode="after")
    def _check(self) -> "SwitchingValidationCfg":
        if self.figure_trajectory not in self.trajectories:
            raise ValueError(f"figure_trajectory={self.figure_trajectory!r} is not one of {sorted(self.trajectories)}")
        return self


class Ch6Cfg(Strict):
    """Chapter 6: NAF chooses the structure (1 decentralized, 2 centralized) of the Chapter 5
    controller every 0.05 s; 500 episodes per cost of the centralized structure."""

    episodes: PosInt  #: Sec 6.4
    #: Fig 6.4. Ints stay ints: a run is named ``cost<str(value)>``, as dvc.yaml's matrix spells it.
    costs: tuple[Annotated[int, Field(ge=0)] | NonNegFloat, ...]
    #: The costs of the thesis (Figs 6.4-6.6, claim C6.cost); the others of ``costs`` form a sweep (ours).
    thesis_costs: tuple[Annotated[int, Field(ge=0)] | NonNegFloat, ...]
    seeds: tuple[Annotated[int, Field(ge=0)], ...]
    resume_every: PosInt
    reward: SwitchingRewardCfg
    episode: SwitchingEpisodeCfg
    naf: NAFCfg
    validation: SwitchingValidationCfg
    #: Degree of the polynomial trend of Fig 6.4 (the thesis draws one, degree not given).
    trend_degree: PosInt

    @model_validator(mode="after")
    def _check(self) -> "Ch6Cfg":
        for name, vals in (("seeds", self.seeds), ("costs", self.costs)):
            if len(set(vals)) != len(vals):
                raise ValueError(f"{name} must be distinct (got {list(vals)})")
        missing = [c for c in self.thesis_costs if c not in self.costs]
        if missing or not self.thesis_costs:
            raise ValueError(f"thesis_costs {list(self.thesis_costs)} must be a non-empty subset of costs {list(self.costs)}")
        return self


# --------------------------------------------------------------------------------------------
# Chapter 12: UR5 teleoperation, DRL against MPC
# --------------------------------------------------------------------------------------------
class TeleopSceneCfg(Strict):
    """The UR5 scene of Figures 12.1-12.2 in the robot frame O-xyz (z up, +y in front of the
    robot, the operator sweeps along x). Sizes and placements are ours (the thesis gives none)."""

    #: The robot's base stands on a riser: the table top is this far below the base frame, m.
    pedestal_height: PosFloat
    table_size: tuple[PosFloat, PosFloat]  #: table top, x and y extents, m
    table_centre: tuple[float, float]  #: table top centre (x, y), m
    box_centre: tuple[float, float]  #: box footprint centre (x, y) on the table, m
    box_size: tuple[PosFloat, PosFloat, PosFloat]  #: box extents x, y, z, m

    @property
    def table_z(self) -> float:
        """Height of the table top in the robot frame, m."""
        return -self.pedestal_height

    @property
    def box_centre_3d(self) -> tuple[float, float, float]:
        """Box centre, m (p_o of (12.1))."""
        return (self.box_centre[0], self.box_centre[1], self.table_z + 0.5 * self.box_size[2])


class OperatorCfg(Strict):
    """The generated operator data set (Sec 12.3): the thesis recorded a human arm tracker [92];
    the generator and every number below are ours unless marked."""

    topic: str  #: geometry_msgs/PointStamped topic in the bags
    frame_id: str  #: header.frame_id: the robot frame O-xyz
    rate_hz: PosFloat  #: one point per control step (50 ms)
    #: p* bounds of Sec 12.3 per axis (thesis), m.
    bounds: tuple[tuple[float, float], tuple[float, float], tuple[float, float]]
    idle_s: PosFloat  #: idle at the start of each segment (thesis)
    train_points: PosInt  #: size of the training set (thesis)
    train_recordings: PosInt  #: recordings the training set is split into
    n_test: PosInt  #: test trajectories (thesis)
    test_steps: PosInt  #: 40 s each (thesis)
    n_experiments: PosInt  #: Table 12.2 runs (thesis)
    n_fast: PosInt  #: Set 2 runs on the faster reference
    fast_factor: Annotated[float, Field(gt=1)]  #: Set 2's reference speed-up
    sweep_s: tuple[PosFloat, PosFloat]  #: duration of one left-right sweep
    tremor_m: NonNegFloat  #: RMS of the hand tremor, m
    tremor_hz: tuple[PosFloat, PosFloat]  #: physiological tremor band
    seed: Annotated[int, Field(ge=0)]


class MPCCfg(Strict):
    """The MPC of Sec 12.4: FHOCP (12.5) with reward (12.3), solved by Gauss-Newton SQP."""

    horizon: PosInt  #: N (thesis)
    #: Robot spheres of (12.5d): (link, offset in the link frame x, y, z, radius), m (ours; 7 as the thesis).
    #: Ours; they cover ur5.CAPSULES (tests/test_mpc.py checks it): shoulder 1, upper arm 2,
    #: forearm 2 (two spheres of minimal radius per capsule), the wrist group 1 (body 3: its own
    #: capsule and wrist 2's, which lies on joint 5's axis and so is fixed in body 3's frame), wrist 3 1.
    spheres: tuple[tuple[int, float, float, float, PosFloat], ...]
    qpsol: Literal["qpoases", "osqp"]  #: the thesis' ACADO used qpOASES
    sqp_iterations: PosInt  #: SQP iterations per control step (ours)
    speed_window: PosInt  #: samples of the backward difference estimating p*-dot (ours)


class TeleopEvalCfg(Strict):
    n_test: PosInt  #: test trajectories run (Sec 12.3.1), the first of the test set
    first_steps: PosInt  #: the first 18 s (Sec 12.3.1)
    batch: PosInt  #: test runs side by side (one policy call per step for all)
    experiment_seed: Annotated[int, Field(ge=0)]  #: the trained agent of the Sec 12.5 experiments


class Ch12Cfg(Strict):
    """Chapter 12: UR5 teleoperation with NAF (Table 12.1) against MPC (Sec 12.4)."""

    episodes: PosInt  #: Sec 12.3
    seeds: tuple[Annotated[int, Field(ge=0)], ...]
    resume_every: PosInt
    #: Table 12.1: c1 1000, c2 200, c3 60, delta_T 0.1, g 8, delta_O 0.1.
    reward: RewardCfg
    env: EnvCfg  #: 360 steps of 50 ms, physics at 200 Hz (Sec 12.2.1)
    naf: NAFCfg
    scene: TeleopSceneCfg
    operator: OperatorCfg
    mpc: MPCCfg
    eval: TeleopEvalCfg

    @model_validator(mode="after")
    def _one_sample_per_step(self) -> "Ch12Cfg":
        # The task plays one reference point per control step, and the bags are read on the
        # operator.rate_hz grid: the two must be the same clock.
        if abs(self.operator.rate_hz * self.env.control_dt - 1.0) > 1e-9:
            raise ValueError(f"operator.rate_hz={self.operator.rate_hz} must be 1 / env.control_dt "
                             f"(= {1.0 / self.env.control_dt:g} Hz): one reference point per control step")
        if self.env.n_steps <= round(self.operator.idle_s / self.env.control_dt):
            raise ValueError(f"env.n_steps={self.env.n_steps} leaves no motion after the {self.operator.idle_s} s idle")
        return self


# --------------------------------------------------------------------------------------------
# Chapter 11: the hybrid dual-mode planner (SBL + DRL)
# --------------------------------------------------------------------------------------------
class Obstacle2Cfg(Strict):
    """The second obstacle of Case C and of the welding task (Sec 11.4): "different shape" (a box)
    at a different height (sizes and placement are ours; the thesis gives none)."""

    half_size: tuple[PosFloat, PosFloat, PosFloat]  #: m
    height: PosFloat  #: centre height, m (its bottom face 7.5 cm above the forearm at home)
    #: ``random_plane``: Case 6's motion in Case 6's area at ``height``; ``deterministic``: back and
    #: forth along y at ``x`` over ``path_length`` (the welding task's "different behaviour").
    motion: Literal["random_plane", "deterministic"]
    x: PosFloat  #: m
    path_length: PosFloat  #: m


class WeldCfg(Strict):
    """The spot-welding task (Figures 11.6-11.7; the path's size and the tolerance are ours)."""

    n_points: PosInt  #: weld points on the circle
    radius: PosFloat  #: m, about the production line's centre
    tolerance: PosFloat  #: m: a point is reached when d_t <= tolerance, then the target advances
    n_steps: PosInt  #: control steps per run (45 s)
    n_runs: PosInt  #: runs per strategy (seeds seed_offset + i)
    seed_offset: Annotated[int, Field(ge=0)]
    obstacle2_motion: Literal["random_plane", "deterministic"]


class PlannerCfg(Strict):
    """SBL (OMPL) in joint space, then a time law (Sec 11.2; the thesis used V-Rep's SBL and
    Reflexxes Type II; ours: OMPL's SBL and ruckig with infinite jerk, i.e. trapezoidal)."""

    time_limit: PosFloat  #: s per query (never reached without obstacles)
    range: NonNegFloat  #: SBL's maximum motion per tree extension, rad (0: OMPL's default)
    resolution: Annotated[float, Field(gt=0, lt=1)]  #: motion-validity step, fraction of the space extent
    simplify: bool  #: shortcut the path (OMPL's PathSimplifier)
    #: Trajectory speed and acceleration: fractions of the joint speed limits, and per second.
    speed_scale: Annotated[float, Field(gt=0, le=1)]
    accel_per_s: PosFloat  #: a_max,i = accel_per_s * speed_scale * v_max,i (1/s)
    ik_tolerance: PosFloat  #: m, position IK of the target
    ik_iterations: PosInt
    ik_damping: PosFloat  #: damped least squares lambda, m


class ProtocolCfg(Strict):
    """The evaluation of Sec 11.4: 500 targets spanning the workspace, each repeated 30 times with a
    random initial configuration and obstacle."""

    grid: tuple[PosInt, PosInt]  #: targets on the production line: x (depth) by y (width)
    n_reps: PosInt
    batch: PosInt  #: episodes side by side (one policy call per step)
    seed_offset: Annotated[int, Field(ge=0)]
    random_init: bool  #: q0 uniform over the joint ranges (Sec 9.4's definition)
    #: ours: the repetitions split into len(shards) contiguous blocks, one ch11_eval run each (a
    #: cluster spreads them; the stacked shards are one unsharded run's results byte for byte)
    shards: tuple[Annotated[int, Field(ge=0)], ...]

    @model_validator(mode="after")
    def _check_shards(self) -> "ProtocolCfg":
        if list(self.shards) != list(range(len(self.shards))):
            raise ValueError(f"shards must be 0, 1, ..., S-1 in order, got {list(self.shards)}")
        if len(self.shards) > self.n_reps:
            raise ValueError(f"{len(self.shards)} shards for {self.n_reps} repetitions: at most one shard per repetition")
        return self


class ScenarioCfg(Strict):
    """One scenario of Sec 11.4: the target and obstacle motion of a Chapter 10 ``case``, and the
    policy it deploys: a Chapter 10 run (``<case>_from_<source>_<mode>``, seed
    ``ch11.policy_seed``) or ``ch11``, Case C's own ex-novo training on the two-obstacle state."""

    case: str
    policy: str
    two_obstacles: bool


class APFCfg(Strict):
    """Khatib's Artificial Potential Fields [64] as the model-based avoidance (Sec 11.4.3; gains ours)."""

    k_att: PosFloat  #: 1/s^2, attractive stiffness of the end-effector (operational space)
    k_vel: PosFloat  #: 1/s, operational-space damping
    k_null: PosFloat  #: 1/s, joint-space damping (null space of the 3-D task)
    eta: PosFloat  #: m^3/s^2, repulsive gain (per unit of the point's operational inertia)
    rho0: PosFloat  #: m, influence distance of the obstacles
    v_att: PosFloat  #: m/s, speed bound of the attraction (saturated, as Khatib)
    n_runs: PosInt  #: Case C episodes per strategy
    seed_offset: Annotated[int, Field(ge=0)]


class StartProbeCfg(Strict):
    target_every: PosInt


class Ch11Cfg(Strict):
    """Chapter 11: Algorithm 3 (switch at m = min_i d_oi < epsilon) and its evaluation."""

    epsilon: PosFloat  #: m, Sec 11.4
    hold_steps: PosInt  #: control steps a mode is kept after a switch (ours: "a short transient")
    policy_seed: Annotated[int, Field(ge=0)]  #: the training seed of the deployed policies
    obstacle2: Obstacle2Cfg
    scenarios: dict[str, ScenarioCfg]
    planner: PlannerCfg
    protocol: ProtocolCfg
    #: Ours (D11.4): the end-to-end policy from the home pose against the protocol's random start,
    #: on every ``target_every``-th protocol target with repetition 0's scenes.
    start_probe: StartProbeCfg
    weld: WeldCfg
    apf: APFCfg
    #: Figure 11.1: planning problems with a static obstacle, planned with and without it.
    planning_problems: PosInt
    planning_seed: Annotated[int, Field(ge=0)]

    @model_validator(mode="after")
    def _check(self) -> "Ch11Cfg":
        for name, sc in self.scenarios.items():
            if sc.two_obstacles != (sc.policy == "ch11"):
                raise ValueError(f"ch11.scenarios.{name}: the two-obstacle state needs policy 'ch11' (Case C's "
                                 f"own training) and 'ch11' needs two_obstacles")
        return self


# --------------------------------------------------------------------------------------------
# Chapter 13: the Epson VT6 and the replay through the controller interface
# --------------------------------------------------------------------------------------------
class BridgeCfg(Strict):
    """The bridge of Sec 13.2.1 between the virtual VT6 and the controller (emulator); ours."""

    host: str  #: where the stage starts the controller emulator (loopback only)
    port: Annotated[int, Field(ge=0, le=65535)]  #: 0: an ephemeral port
    #: ``external``: lock-step replay (the emulator's clock advances by Wait, repeatable);
    #: ``wall``: both sides in real time (a live run; not repeatable byte for byte).
    clock: Literal["external", "wall"]
    stream_every: PosInt  #: control steps between two streamed joint configurations
    latency_steps: Annotated[int, Field(ge=0)]  #: samples held back before sending (link latency)
    speed: Annotated[float, Field(ge=1, le=100)]  #: the controller's Speed (% of Table 13.1)
    accel: Annotated[float, Field(ge=1, le=100)]  #: the controller's Accel (%)
    settle_s: PosFloat  #: longest wait for the arm to reach the start / come to rest, s


class ReplayCfg(Strict):
    """The comparison of the virtual and the real side (Sec 13.2.2, Figures 13.8-13.9)."""

    virtual_topic: str
    real_topic: str  #: sensor_msgs/JointState of the robot's side
    #: A user's recording of the real robot (ROS 1 .bag or ROS 2 bag; JointState on ``real_topic``)
    #: compared with the virtual run instead of the emulator's side; empty: the emulator's.
    real_bag: str
    #: The recording's names of J1..J6, in that order (a driver's own scheme, e.g. ``[shoulder,
    #: ...]``); empty: matched by name j1..j6, or by joint number (joint_1..joint_6, J1, axis_1).
    real_joint_names: tuple[str, ...]
    rate_hz: PosFloat  #: grid of the cross-correlation
    max_lag_s: PosFloat

    @model_validator(mode="after")
    def _six_names(self) -> "ReplayCfg":
        names = self.real_joint_names
        if names and (len(names) != 6 or len(set(names)) != 6 or not all(n.strip() for n in names)):
            raise ValueError(f"real_joint_names must be empty or 6 distinct names, J1..J6 in order (got {list(names)})")
        return self


class VT6SceneCfg(Strict):
    """Chapter 13's scene: the lengths of Sec 9.3's scene scaled to the VT6's reach (ours); the
    obstacle's motion and contacts are Chapter 9's (``ch9.scene``)."""

    line_width: PosFloat
    line_depth: PosFloat
    line_height: PosFloat
    line_x: PosFloat
    target_distance: PosFloat
    obstacle_radius: PosFloat
    obstacle_speed: PosFloat
    path_length: PosFloat
    path_x: PosFloat
    path_z: PosFloat


class VT6AreaCfg(Strict):
    """Chapter 10's obstacle region (Cases 6-7) scaled to the VT6 scene (ours): what the VT6 task
    puts in place of its case's ``obstacle_area``, ``obstacle_area_x`` and ``obstacle_height``."""

    obstacle_area: tuple[PosFloat, PosFloat]
    obstacle_area_x: PosFloat
    obstacle_height: tuple[PosFloat, PosFloat]


class Ch13Cfg(Strict):
    """Chapter 13: the VT6's collision-avoidance policy (Chapter 9's training, 550 episodes) and the
    hybrid spot-welding run replayed through the controller interface."""

    episodes: PosInt  #: Sec 13.2
    seed: Annotated[int, Field(ge=0)]
    resume_every: PosInt
    case: str  #: the Chapter 10 case whose target and obstacle motion the VT6 task scales
    naf: NAFCfg  #: Chapter 9's (``ch13.naf: *ch9_naf`` in params.yaml)
    scene: VT6SceneCfg
    area: VT6AreaCfg
    #: Algorithm 3's threshold in the VT6 scene (ours: Sec 11.4's 0.16 m scaled with the scene, x0.63);
    #: the planner and the hold-off are Chapter 11's.
    epsilon: PosFloat
    weld: WeldCfg
    bridge: BridgeCfg
    replay: ReplayCfg


class ReportCfg(Strict):
    """Where the report finds the thesis' own values and the claims to judge."""

    reference: str
    claims: str
    deviations: str
    output: str


class Params(Strict):
    """The whole ``params.yaml``."""

    ch2: Ch2Cfg
    ch5: Ch5Cfg
    ch6: Ch6Cfg
    ch9: Ch9Cfg
    ch9_ablation: Ch9AblationCfg | None
    ch10: Ch10Cfg
    ch12: Ch12Cfg
    ch11: Ch11Cfg
    ch13: Ch13Cfg
    report: ReportCfg
    #: Where stages write figures and metrics (one paths home for every stage).
    figures_dir: str
    metrics_dir: str
    data_dir: str

    @model_validator(mode="after")
    def _transfer_sources(self) -> "Params":
        t = self.ch10.table_10_1
        for case in (t.source, t.target):
            if case not in self.ch9.cases:
                raise ValueError(f"ch10.table_10_1 names case {case!r}, not one of ch9.cases {sorted(self.ch9.cases)}")
        for run in self.ch10.table_10_2:
            if run.source not in self.ch9.cases:
                raise ValueError(f"ch10.table_10_2: source {run.source!r} of {run.case} is not one of ch9.cases")
        clash = sorted(set(self.ch10.cases) & set(self.ch9.cases))
        if clash:
            raise ValueError(f"ch10.cases {clash} are already ch9.cases")
        for name, sc in self.ch11.scenarios.items():
            if sc.case not in self.ch10.cases:
                raise ValueError(f"ch11.scenarios.{name}.case {sc.case!r} is not one of ch10.cases {sorted(self.ch10.cases)}")
            if sc.policy != "ch11" and not sc.policy.startswith(f"{sc.case}_from_"):
                raise ValueError(f"ch11.scenarios.{name}.policy {sc.policy!r} must be a Chapter 10 run of "
                                 f"{sc.case} ('{sc.case}_from_<source>_<mode>') or 'ch11'")
            case = self.ch10.cases[sc.case]
            if sc.two_obstacles and (case.obstacle_area is None or case.target == "conveyor"):
                raise ValueError(f"ch11.scenarios.{name}: a two-obstacle scene needs a case whose obstacle moves in "
                                 f"an obstacle_area (random_plane or random_3d) and whose target is not the conveyor; "
                                 f"ch10.cases.{sc.case} has obstacle {case.obstacle!r}, target {case.target!r}")
        ab = self.ch9_ablation
        if ab is not None:
            unknown = [c for c in ab.cases if c not in self.ch9.cases]
            if unknown:
                raise ValueError(f"ch9_ablation.cases {unknown} are not ch9.cases {sorted(self.ch9.cases)}")
            for name, over in ab.variants.items():
                ch9_variant(self.ch9, over, f"ch9_ablation.variants.{name}")
            if ch9_variant(self.ch9, ab.variants[ab.chosen]) != self.ch9:
                raise ValueError(f"ch9_ablation.chosen = {ab.chosen!r} is not params.yaml's ch9: its overrides "
                                 f"{ab.variants[ab.chosen]} change ch9, which every later chapter trains with; "
                                 "write the chosen setup into ch9 (and the others' overrides relative to it)")
        if self.ch13.case not in self.ch10.cases:
            raise ValueError(f"ch13.case {self.ch13.case!r} is not one of ch10.cases {sorted(self.ch10.cases)}")
        missing = [s for s in self.ch10.seeds if s not in self.ch9.seeds]
        if missing:
            raise ValueError(f"ch10.seeds {missing} have no Chapter 9 source or ex-novo run (ch9.seeds {list(self.ch9.seeds)})")
        return self


def _format_errors(exc: ValidationError, source: str) -> str:
    lines = [f"{source}: invalid parameters"]
    for err in exc.errors():
        loc = ".".join(str(p) for p in err["loc"]) or "(top level)"
        msg = err["msg"]
        if err["type"] == "extra_forbidden":
            msg = "unknown key (check the spelling against params.yaml's documented keys)"
        got = err.get("input")
        got_s = "" if isinstance(got, dict) or err["type"] == "missing" else f" (got {got!r})"
        lines.append(f"  - {loc}: {msg}{got_s}")
    return "\n".join(lines)


def parse_params(data: dict[str, Any], source: str = "params.yaml") -> Params:
    """Validate a mapping; raise :class:`ConfigError` naming every bad key path."""
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: the top level must be a mapping of sections")
    try:
        return Params.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(_format_errors(exc, source)) from None


def load_params(path: str | Path = "params.yaml") -> Params:
    """Read and validate ``params.yaml``."""
    path = Path(path)
    if not path.exists():
        raise ConfigError(f"{path}: not found (run from the repository root)")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML ({exc})") from None
    return parse_params(data or {}, source=str(path))


def deg2rad(values):
    """Degrees (as written in params.yaml) to radians."""
    if isinstance(values, (list, tuple)):
        return [v * math.pi / 180.0 for v in values]
    return values * math.pi / 180.0
