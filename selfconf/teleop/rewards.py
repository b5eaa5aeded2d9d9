"""The per-step scores of Chapter 12: the terms of (12.2) and (12.6), built on the reward of (9.6).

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
from selfconf.envs.reward import action_term, huber


def tracking_reward(d_target, u, cfg: RewardCfg):
    """-(c1 R_T + c2 R_A): one step of R_n (12.2), the Huber tracking loss (9.7) and the action term."""
    return -(cfg.c1 * huber(d_target, cfg.delta) + cfg.c2 * action_term(u))


def quadratic_reward(d_target, u, cfg: RewardCfg):
    """r̂ of (12.3): -(c1 d^2 / 2 + c2 R_A), one step of R̂_n (12.6)."""
    d = np.asarray(d_target, dtype=float)
    return -(cfg.c1 * 0.5 * d * d + cfg.c2 * action_term(u))
