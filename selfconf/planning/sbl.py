"""Joint-space planning with OMPL's SBL (Single-query Bi-directional PRM with Lazy collision checking,
Sanchez-Ante and Latombe [78]; Sec 11.2) and the time law of the planned path.

* OMPL 1.7.0's Python bindings have ``og.SBL`` (2.0.x has none). The wheel also leaves copies of
  ``libompl.so*`` at the site-packages root; a second copy gets loaded and the interpreter crashes
  at exit. ``make venv`` deletes them (:func:`stray_libraries` finds them; a test runs a planning
  interpreter and checks that it exits 0).
* Determinism: :func:`plan` seeds OMPL (``ompl.util.RNG.setSeed``) before it creates the space,
  the planner and the simplifier, so a query's result depends on its seed only, not on the queries
  before it in the process. The query stops at the first exact solution (or ``time_limit``).
* The state space is R^6 bounded by the joint ranges; validity is
  :meth:`~selfconf.planning.kinematics.KinematicModel.valid` (the obstacles of the planning model,
  none in the hybrid: Sec 11.2 plans "without accounting for the presence of obstacles").
* Time law (:class:`JointTrajectory`): the thesis used Reflexxes Type II (velocity and acceleration
  limits, point to point); its successor ruckig with infinite jerk gives the same time-optimal,
  synchronised trapezoidal profiles, one per path segment, starting from the arm's current velocity
  and stopping at each waypoint.
"""

from __future__ import annotations

import sysconfig
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from selfconf.config import PlannerCfg
from selfconf.planning.kinematics import KinematicModel


def stray_libraries() -> list[Path]:
    """The ``libompl.so*`` copies the ompl 1.7.0 wheel leaves at the site-packages root."""
    root = Path(sysconfig.get_paths()["purelib"])
    return sorted(root.glob("libompl.so*"))


def _ompl():
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    if not hasattr(og, "SBL"):
        raise ImportError("this OMPL build has no SBL planner (ompl 2.0.x); install ompl==1.7.0 (requirements.lock)")
    ou.setLogLevel(ou.LOG_NONE)
    return ob, og, ou


@dataclass
class PlanResult:
    """One SBL query: the waypoints (n, 6) from start to goal when ``solved``."""

    solved: bool
    path: np.ndarray
    checks: int  #: validity checks spent (machine-independent work)
    seconds: float  #: wall time of the query (never in a hashed output)
    status: str = ""


def plan(model: KinematicModel, q_start, q_goal, cfg: PlannerCfg, seed: int) -> PlanResult:
    """An SBL path from ``q_start`` to ``q_goal`` in the planning model ``model``."""
    ob, og, ou = _ompl()
    q_start, q_goal = np.asarray(q_start, float), np.asarray(q_goal, float)
    for name, q in (("start", q_start), ("goal", q_goal)):
        if q.shape != model.q_lo.shape or not np.all(np.isfinite(q)):
            raise ValueError(f"SBL {name} configuration must be {model.q_lo.shape[0]} finite joint angles, got {q!r}")
    t0 = time.perf_counter()
    checks0 = model.checks
    ou.RNG.setSeed(int(seed) % (2**31 - 1) + 1)  # OMPL refuses 0
    n = len(model.q_lo)
    space = ob.RealVectorStateSpace(n)
    bounds = ob.RealVectorBounds(n)
    for i in range(n):
        bounds.setLow(i, float(model.q_lo[i]))
        bounds.setHigh(i, float(model.q_hi[i]))
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    buf = np.empty(n)

    def valid(state) -> bool:
        for i in range(n):
            buf[i] = state[i]
        return model.valid(buf)

    if model.has_obstacles:
        si.setStateValidityChecker(ob.StateValidityCheckerFn(valid))
    else:  # inside the bounds is valid: no Python call per state (the hybrid's case, Sec 11.2)
        si.setStateValidityChecker(ob.AllValidStateValidityChecker(si))
    si.setStateValidityCheckingResolution(cfg.resolution)
    si.setup()
    start, goal = ob.State(space), ob.State(space)
    for i in range(n):
        start()[i], goal()[i] = float(q_start[i]), float(q_goal[i])
    pdef = ob.ProblemDefinition(si)
    pdef.setStartAndGoalStates(start, goal)
    planner = og.SBL(si)
    if cfg.range > 0:
        planner.setRange(cfg.range)
    planner.setProblemDefinition(pdef)
    planner.setup()
    status = planner.solve(cfg.time_limit)
    solved = bool(pdef.hasExactSolution())
    path = np.empty((0, n))
    if solved:
        p = pdef.getSolutionPath()
        if cfg.simplify:
            og.PathSimplifier(si).simplifyMax(p)
        path = np.array([[p.getState(k)[i] for i in range(n)] for k in range(p.getStateCount())])
    checks = model.checks - checks0 if model.has_obstacles else 0
    return PlanResult(solved, path, checks, time.perf_counter() - t0, str(status))


@dataclass
class JointTrajectory:
    """(q*, qdot*)(t) along ``waypoints``: one synchronised time-optimal trapezoidal profile per
    segment (ruckig, infinite jerk), the first starting at ``v0``, each ending at rest."""

    waypoints: np.ndarray
    v_max: np.ndarray
    a_max: np.ndarray
    v0: np.ndarray | None = None
    _segments: list = field(default_factory=list, init=False, repr=False)
    _starts: np.ndarray = field(default=None, init=False, repr=False)

    def __post_init__(self):
        from ruckig import InputParameter, Result, Ruckig, Trajectory

        w = np.asarray(self.waypoints, float)
        n = w.shape[1]
        otg = Ruckig(n)
        v = np.zeros(n) if self.v0 is None else np.clip(self.v0, -self.v_max, self.v_max)
        starts = [0.0]
        for a, b in zip(w[:-1], w[1:]):
            inp = InputParameter(n)
            inp.current_position, inp.current_velocity, inp.current_acceleration = list(a), list(v), [0.0] * n
            inp.target_position, inp.target_velocity, inp.target_acceleration = list(b), [0.0] * n, [0.0] * n
            inp.max_velocity, inp.max_acceleration = list(self.v_max), list(self.a_max)
            inp.max_jerk = [float("inf")] * n
            traj = Trajectory(n)
            res = otg.calculate(inp, traj)
            if res not in (Result.Working, Result.Finished):
                raise RuntimeError(f"ruckig could not time the segment {a} -> {b}: {res}")
            self._segments.append(traj)
            starts.append(starts[-1] + traj.duration)
            v = np.zeros(n)
        self._starts = np.array(starts)

    @property
    def duration(self) -> float:
        return float(self._starts[-1])

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(q*(t), qdot*(t)); after the end, the last waypoint at rest."""
        if not self._segments or t >= self.duration:
            return np.asarray(self.waypoints[-1], float).copy(), np.zeros(len(self.v_max))
        k = int(np.searchsorted(self._starts, t, side="right") - 1)
        pos, vel, _ = self._segments[k].at_time(max(0.0, t - self._starts[k]))
        return np.array(pos), np.array(vel)


def joint_trajectory(path: np.ndarray, v_max: np.ndarray, cfg: PlannerCfg, v0=None) -> JointTrajectory:
    """The time law of ``path`` with the planner's speed and acceleration limits (``cfg``)."""
    v = cfg.speed_scale * np.asarray(v_max, float)
    return JointTrajectory(path, v, cfg.accel_per_s * v, v0)
