"""The spot-welding target (Figure 11.7; Sec 13.2 on the VT6): the target advances along a circle
of weld points on the production line once the tool tip has reached the current one.

:class:`WeldSequence` is the rule, shared by every scene that welds: ``n_points`` equally spaced
points on a circle of ``radius`` about the line's centre, on its surface, counter-clockwise from the
point nearest the robot; a point is reached when d_t <= ``tolerance`` after a step, and the next
step's target is the next point (after the last, the target stays). ``welds`` counts the points
reached.
"""

from __future__ import annotations

import numpy as np

from selfconf.config import SceneCfg, WeldCfg


def weld_points(scene: SceneCfg, weld: WeldCfg, centre=None) -> np.ndarray:
    """The weld points (n, 3), m, about ``centre`` (default: the line's centre)."""
    c = np.array([scene.line_x, 0.0, scene.line_height]) if centre is None else np.asarray(centre, float)
    a = np.pi + 2.0 * np.pi * np.arange(weld.n_points) / weld.n_points
    return np.stack([c[0] + weld.radius * np.cos(a), c[1] + weld.radius * np.sin(a),
                     np.full(weld.n_points, c[2])], axis=1)


class WeldSequence:
    """The welding task's target sequence (see the module notes)."""

    def __init__(self, points: np.ndarray, tolerance: float):
        self.points, self.tolerance = np.asarray(points, float), float(tolerance)
        self.index = self.welds = 0

    def reset(self) -> np.ndarray:
        """Back to the first point; returns it."""
        self.index = self.welds = 0
        return self.points[0]

    def advance(self) -> np.ndarray | None:
        """Before a step: the new target if the last one was reached, else ``None``."""
        if self.index < self.welds:
            self.index = min(self.welds, len(self.points) - 1)
            return self.points[self.index]
        return None

    def update(self, d_target: float) -> int:
        """After a step, with d_t: count the current point if reached; returns ``welds``."""
        if self.welds == self.index and d_target <= self.tolerance and self.welds < len(self.points):
            self.welds += 1
        return self.welds


class WeldTarget:
    """Mixin of a Chapter 9 task (before it in the bases) that makes its target a
    :class:`WeldSequence` when ``self._weld`` is one (``None``: the task's own target)."""

    _weld: WeldSequence | None = None

    def initialize_episode(self, physics):
        super().initialize_episode(physics)
        if self._weld is not None:
            self._target_pos[:] = self._weld.reset()
            physics.set_target_position(self._target_pos)

    def before_step(self, action, physics):
        super().before_step(action, physics)
        nxt = None if self._weld is None else self._weld.advance()
        if nxt is not None:
            self._target_pos[:] = nxt
            physics.set_target_position(self._target_pos)

    def after_step(self, physics):
        super().after_step(physics)
        if self._weld is not None:
            self.last_info["welds"] = self._weld.update(self.last_info["d_target"])
