"""The Chapter 5 case studies as small named factories: robot, reference, reduction ratios.

* :func:`vga_case` - Case study 1 (Sec 5.5.1): 2-DoF arm with VGAs, constant 10 rad reference.
* :func:`comau_example` - Case study 2 (Sec 5.5.2), Examples 1 and 2: out-and-back TVP sequences.
* :func:`comau_profile` - one of the ten references of Table 5.5, built so that its largest
  reference acceleration equals the table's q_ddot_max.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from selfconf.config import ComauCaseCfg, VGACaseCfg, VGAArmCfg, deg2rad
from selfconf.control.switched import Reference
from selfconf.control.trajectories import max_acceleration_tvp, tvp_sequence
from selfconf.robots.planar import PlanarRobot, comau_planar, vga_arm


@dataclass(frozen=True)
class CaseSetup:
    """Everything :func:`selfconf.control.switched.simulate` needs besides the controller."""

    robot: PlanarRobot
    reference: Reference
    q0: np.ndarray
    dt: float
    k_r: np.ndarray | None
    k_r_nominal: np.ndarray

    @property
    def t(self) -> np.ndarray:
        return np.arange(self.reference.q.shape[0]) * self.dt


def time_grid(dt: float, t_end: float) -> np.ndarray:
    """Simulation instants 0, dt, ..., < t_end (n = round(t_end / dt) steps)."""
    return np.arange(int(round(t_end / dt))) * dt


def vga_reduction_ratio(cfg: VGAArmCfg, t: np.ndarray) -> np.ndarray:
    """k_r(t) sinusoidal between ``k_r_min`` and ``k_r_nominal``, k_r(0) = ``k_r_start``, rising."""
    mid = 0.5 * (cfg.k_r_nominal + cfg.k_r_min)
    amp = 0.5 * (cfg.k_r_nominal - cfg.k_r_min)
    phase = math.asin((cfg.k_r_start - mid) / amp) if amp > 0 else 0.0
    return mid + amp * np.sin(2.0 * math.pi * t / cfg.k_r_period + phase)


def vga_case(cfg: VGACaseCfg) -> CaseSetup:
    """Case study 1: both joints track a constant q* = ``reference_rad`` from q(0) = ``q0``."""
    t = time_grid(cfg.sim.dt, cfg.sim.t_end)
    n = 2
    ref = Reference(np.full((t.size, n), cfg.reference_rad), np.zeros((t.size, n)), np.zeros((t.size, n)))
    k_r = np.repeat(vga_reduction_ratio(cfg.robot, t)[:, None], n, axis=1)
    return CaseSetup(vga_arm(cfg.robot), ref, np.array(cfg.q0, float), cfg.sim.dt, k_r,
                     np.full(n, cfg.robot.k_r_nominal))


def out_and_back(q_start, q_goal, t_inversion: float, t: np.ndarray, t_end: float,
                  cruise_factor: float) -> Reference:
    way = np.array([q_start, q_goal, q_start], float)
    q, qd, qdd = tvp_sequence(way, np.array([0.0, t_inversion, t_end]), t, cruise_factor)
    return Reference(q, qd, qdd)


def comau_example(cfg: ComauCaseCfg, name: str) -> CaseSetup:
    """Example ``name`` of Sec 5.5.2: TVP q_start -> q_goal until t_inversion, then back."""
    if name not in cfg.examples:
        raise KeyError(f"unknown Comau example {name!r}; params.yaml defines {sorted(cfg.examples)}")
    ex = cfg.examples[name]
    t = time_grid(cfg.sim.dt, cfg.sim.t_end)
    ref = out_and_back(deg2rad(ex.q_start_deg), deg2rad(ex.q_goal_deg), ex.t_inversion, t,
                        cfg.sim.t_end, cfg.cruise_factor)
    return CaseSetup(comau_planar(cfg.robot), ref, np.array(deg2rad(ex.q0_deg)), cfg.sim.dt, None,
                     np.array(cfg.robot.k_r, float))


def profile_timing(qdd_max: float, span: float, t_end: float, cruise_factor: float) -> tuple[float, float]:
    """(t_inversion, amplitude scale) of the out-and-back profile whose peak reference
    acceleration is ``qdd_max`` (Table 5.5; the rule is ours).

    With qd_c = c |dq| / T on a segment of duration T, (2.29) gives qdd = c^2 |dq| / ((c-1) T^2).
    The shorter (return) segment carries the peak: its duration is the one that gives qdd_max at
    full amplitude, capped at t_end / 2; below that cap the amplitude is scaled down instead.
    """
    c = cruise_factor
    t_short = math.sqrt(c * c * span / ((c - 1.0) * qdd_max))
    if t_short >= 0.5 * t_end:
        t_short = 0.5 * t_end
        scale = qdd_max * (c - 1.0) * t_short ** 2 / (c * c * span)
    else:
        scale = 1.0
    return t_end - t_short, scale


def comau_profile(cfg: ComauCaseCfg, qdd_max: float, example: str = "ex1") -> CaseSetup:
    """Reference of one Table 5.5 row: ``example``'s waypoints, retimed/rescaled for ``qdd_max``."""
    ex = cfg.examples[example]
    q_start = np.array(deg2rad(ex.q_start_deg))
    dq = np.array(deg2rad(ex.q_goal_deg)) - q_start
    span = float(np.abs(dq).max())
    t_inv, scale = profile_timing(qdd_max, span, cfg.sim.t_end, cfg.cruise_factor)
    t = time_grid(cfg.sim.dt, cfg.sim.t_end)
    ref = out_and_back(q_start, q_start + scale * dq, t_inv, t, cfg.sim.t_end, cfg.cruise_factor)
    peak = max_acceleration_tvp(scale * span, cfg.sim.t_end - t_inv, cfg.cruise_factor)
    assert abs(peak - qdd_max) <= 1e-9 * max(1.0, qdd_max), (peak, qdd_max)
    return CaseSetup(comau_planar(cfg.robot), ref, np.array(deg2rad(ex.q0_deg)), cfg.sim.dt, None,
                     np.array(cfg.robot.k_r, float))
