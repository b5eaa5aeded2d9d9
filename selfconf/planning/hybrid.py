"""Algorithm 3: the hybrid dual-mode controller (Sec 11.1).

Every control step, with m = min_i d_oi (the switching metric of Sec 11.4):

* m < epsilon: the DRL policy drives, qdot* = u_t as in (9.5);
* otherwise the SBL planner's trajectory drives: on entering this mode (and whenever the target
  moves) SBL plans from the current configuration to the IK solution of the target, in a planning
  model without obstacles (Sec 11.2), and the joints follow (q*, qdot*)^diamond.

Reading of Algorithm 3 (ours, D11.2): lines 7-9 re-initialise the planner "once this condition is no
longer satisfied" (Sec 11.1), i.e. on each switch from DRL back to planning, not at every step; the
plan is followed in between. A switch is allowed only ``hold_steps`` control steps after the
previous one ("a short time transient ... to prevent high-frequency switching").

Following the plan: the local joint controllers are ideal in the thesis (q = q*); here the arm's
velocity loop receives qdot*_k = (q*(t_{k+1}) - q_k) / dt, clipped to the joint speed limits, which
is the plan's velocity plus a correction of the tracking error within one step.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from selfconf.config import PlannerCfg
from selfconf.planning import sbl
from selfconf.planning.kinematics import KinematicModel

PLAN, DRL = 0, 1  #: the mode logged every step


def plan_seed(episode_seed: int, k: int) -> int:
    """The OMPL seed of the k-th plan of an episode (independent of everything before it)."""
    return int(np.random.SeedSequence([int(episode_seed), int(k)]).generate_state(1)[0])


@dataclass
class SwitchLogic:
    """The metric test of Algorithm 3 (line 4) with the hold-off between switches."""

    epsilon: float
    hold_steps: int
    mode: int | None = None
    since_switch: int = 0
    switches: int = 0

    def reset(self) -> None:
        self.mode, self.since_switch, self.switches = None, 0, 0

    def update(self, m: float) -> tuple[int, bool]:
        """(the mode for this step, whether it was just entered)."""
        wanted = DRL if m < self.epsilon else PLAN
        if self.mode is None:  # the first step takes the wanted mode at once
            self.mode, self.since_switch = wanted, 0
            return wanted, True
        self.since_switch += 1
        if wanted != self.mode and self.since_switch >= self.hold_steps:
            self.mode, self.since_switch = wanted, 0
            self.switches += 1
            return wanted, True
        return self.mode, False


@dataclass
class HybridController:
    """Algorithm 3 for one arm. :meth:`act` returns qdot* for the next control step.

    ``v_max``: the joints' speed limits (the planner's time law runs at ``speed_scale`` of them);
    ``v_bound``: the bound on qdot* of the task (``EnvCfg.action_bound``), which caps both the time
    law's speeds and every command."""

    model: KinematicModel
    cfg: PlannerCfg
    v_max: np.ndarray
    v_bound: np.ndarray
    dt: float
    logic: SwitchLogic
    seed: int = 0
    plans: int = 0
    plan_failures: int = 0
    ik_failures: int = 0
    plan_checks: int = 0
    _traj: sbl.JointTrajectory | None = field(default=None, repr=False)
    _t: float = 0.0
    _target: np.ndarray | None = field(default=None, repr=False)

    def reset(self, seed: int) -> None:
        self.seed, self.plans, self.plan_failures, self.ik_failures, self.plan_checks = int(seed), 0, 0, 0, 0
        self._traj, self._t, self._target = None, 0.0, None
        self.logic.reset()

    def _replan(self, q, qdot, target) -> None:
        c = self.cfg
        q = np.clip(q, self.model.q_lo, self.model.q_hi)  # a soft joint limit lets q overshoot slightly
        q_goal, err = self.model.ik(target, q, c.ik_tolerance, c.ik_iterations, c.ik_damping)
        if err > c.ik_tolerance:
            self.ik_failures += 1  # plan to the closest configuration found
        res = sbl.plan(self.model, q, q_goal, c, seed=plan_seed(self.seed, self.plans))
        self.plans += 1
        self.plan_checks += res.checks
        if not res.solved:
            self.plan_failures += 1
            path = np.stack([q, q])  # hold position until the next switch
        else:
            path = res.path
        limits = np.minimum(self.v_max, np.asarray(self.v_bound, float) / c.speed_scale)  # time-law speeds <= v_bound
        self._traj = sbl.joint_trajectory(path, limits, c, v0=qdot)
        self._t = 0.0
        self._target = np.array(target, float)

    def act(self, q, qdot, m: float, target, drl_action) -> tuple[np.ndarray, int]:
        """qdot* and the mode, from the joint state, the metric m, the target and u_t."""
        mode, entered = self.logic.update(m)
        if mode == DRL:
            self._traj = None
            return np.asarray(drl_action, float), mode
        if entered or self._traj is None or not np.array_equal(target, self._target):
            self._replan(np.asarray(q, float), np.asarray(qdot, float), target)
        self._t += self.dt
        q_next, _ = self._traj.at(self._t)
        return np.clip((q_next - q) / self.dt, -self.v_bound, self.v_bound), mode
