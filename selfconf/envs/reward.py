"""The collision-avoidance reward of Chapter 9, Eqs (9.6)-(9.10), and Chapter 12's scores built on it.

One home for the reward: the dm_control task, the reward-surface figures (9.1, 9.2) and the
later chapters (10-13) all call :func:`reward_terms` / :func:`reward`. Chapter 12's per-step scores:

* :func:`tracking_reward`: r + c3 R_O, the reward (9.6) without its obstacle component. Summed over
  n steps it is R_n of (12.2). (12.2) prints ``r - R_O``; the text says "without accounting for the
  obstacle component", which is r + c3 R_O = -(c1 R_T + c2 R_A) since r carries -c3 R_O: that
  reading is ours.
* :func:`quadratic_reward`: r̂ of (12.3), -c1 R̂_T - c2 R_A with R̂_T = d^2 / 2, the MPC's own
  objective. Summed over a run it is R̂_n of (12.6).
"""

from __future__ import annotations

import numpy as np

from selfconf.config import RewardCfg


def huber(d, delta: float):
    """Huber loss (9.7): 1/2 d^2 for |d| < delta, delta (|d| - delta/2) otherwise.

    A float (one environment step) takes Python arithmetic: the same IEEE operations in the same
    order as the array path (a test holds the two bit-equal), without numpy's per-call cost.
    """
    if isinstance(d, float):
        d = abs(d)
        return 0.5 * d * d if d < delta else delta * (d - 0.5 * delta)
    d = np.abs(np.asarray(d, dtype=float))
    return np.where(d < delta, 0.5 * d * d, delta * (d - 0.5 * delta))


def action_term(u) -> np.ndarray:
    """R_A = ||u||^2 of (9.8) over the last axis (the joints)."""
    u = np.asarray(u, dtype=float)
    return np.add.reduce(u * u, axis=-1)  # np.sum's own reduction, without its Python wrapper


def obstacle_term(d_obstacle, d_ref: float, p: float):
    """(d_ref / (d_O + d_ref))^p of (9.9); d_O <= 0 (contact or penetration) gives 1. A float
    takes Python arithmetic for the base, and the power through numpy's ufunc on one element, as
    the array path: on a CPU where numpy's power has a SIMD kernel (AVX-512) it can differ from
    libm's ``**`` in the last bit, elsewhere both are libm's."""
    if isinstance(d_obstacle, float):
        return float(np.power(np.array([d_ref / (max(d_obstacle, 0.0) + d_ref)]), p)[0])
    d = np.maximum(np.asarray(d_obstacle, dtype=float), 0.0)
    return (d_ref / (d + d_ref)) ** p


def reward_terms(d_target, u, d_obstacle, cfg: RewardCfg):
    """The three unweighted terms (R_T, R_A, R_O) of (9.6).

    Parameters
    ----------
    d_target : Euclidean end-effector to target distance d, m (scalar or array).
    u : the action qdot*, rad/s, shape (..., n_joints).
    d_obstacle : minimum robot-obstacle distance d_O, m (<= 0 is a collision).

    R_T is the Huber loss (9.7), R_A = ||u||^2 (9.8), and R_O the corrected obstacle term (9.10),
    max(k_r R_T / c3, (d_ref / (d_O + d_ref))^p), which keeps R_O at least k_r/c3 times R_T so that
    a collision far from the target is not penalised less than one near it.
    """
    r_t = huber(d_target, cfg.delta)
    r_a = action_term(u)
    floor, r_o = cfg.k_r * r_t / cfg.c3, obstacle_term(d_obstacle, cfg.d_ref, cfg.p)
    if isinstance(floor, float) and isinstance(r_o, float):  # one step: np.maximum's rule, in Python
        return r_t, r_a, (floor if floor >= r_o or floor != floor else r_o)
    return r_t, r_a, np.maximum(floor, r_o)


def weighted(r_t, r_a, r_o, cfg: RewardCfg):
    """r = -(c1 R_T + c2 R_A + c3 R_O), Eq. (9.6), from the terms of :func:`reward_terms`."""
    return -(cfg.c1 * r_t + cfg.c2 * r_a + cfg.c3 * r_o)


def reward(d_target, u, d_obstacle, cfg: RewardCfg):
    """r = -(c1 R_T + c2 R_A + c3 R_O), Eq. (9.6); always <= 0."""
    return weighted(*reward_terms(d_target, u, d_obstacle, cfg), cfg)


def tracking_reward(d_target, u, cfg: RewardCfg):
    """-(c1 R_T + c2 R_A): one step of R_n (12.2), the Huber tracking loss (9.7) and the action term."""
    return -(cfg.c1 * huber(d_target, cfg.delta) + cfg.c2 * action_term(u))


def quadratic_reward(d_target, u, cfg: RewardCfg):
    """r̂ of (12.3): -(c1 d^2 / 2 + c2 R_A), one step of R̂_n (12.6)."""
    d = np.asarray(d_target, dtype=float)
    return -(cfg.c1 * 0.5 * d * d + cfg.c2 * action_term(u))
