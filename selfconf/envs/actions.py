"""The bound on the action qdot* of (9.5), one home for every arm's task (Comau, VT6, UR5)."""

from __future__ import annotations

import numpy as np


def action_bound(speed_limits: np.ndarray, bound, key: str = "env.action_bound") -> np.ndarray:
    """Per-joint bound on the joint-velocity reference, rad/s.

    ``bound`` is ``EnvCfg.action_bound``: ``"speed_limits"`` (the joints' own maximum speeds), one
    number for every joint, or one number per joint. Each joint's bound is ``min(bound_i,
    speed_limit_i)``: the velocity loop cannot follow more than the joint's speed.
    """
    limits = np.asarray(speed_limits, dtype=np.float64)
    if isinstance(bound, str):
        if bound != "speed_limits":
            raise ValueError(f"{key}: {bound!r} is neither 'speed_limits' nor a number of rad/s")
        return limits.copy()
    b = np.broadcast_to(np.asarray(bound, dtype=np.float64), np.shape(bound)).ravel()
    if b.size == 1:
        b = np.full_like(limits, float(b[0]))
    if b.shape != limits.shape:
        raise ValueError(f"{key}: {b.size} values for an arm of {limits.size} joints "
                         "(give one value, one per joint, or 'speed_limits')")
    if not np.all(np.isfinite(b) & (b > 0)):
        raise ValueError(f"{key}: bounds must be finite and > 0 rad/s (got {b.tolist()})")
    return np.minimum(b, limits)
