"""Emulated Epson VT6 on its RC700 controller: motion queue, TVP, continuous path, Till, e-stop.

What the thesis states and this module reproduces (Sec. 13.1.1, Appendix B):

* the controller moves with trapezoidal velocity profiles (TVP); PTP motion (``Go``) interpolates
  the joints, linear motion (``Move``) the end effector on a straight line at a set speed (mm/s) and
  acceleration (mm/s^2);
* with continuous path (``CP On``) two consecutive profiles overlap, with no full deceleration and
  acceleration in between (Fig. 13.4);
* ``Till`` stops a motion when its condition holds; joint targets are degrees on the wire
  (Appendix B) and the Table 13.1 ranges and speeds bound the motion.

What is ours (the thesis gives no controller internals):

* servo rate :attr:`MotionConfig.servo_hz` = 250 Hz; :meth:`Robot.step` advances in whole servo
  ticks, so the emulation is deterministic for a given command/step sequence;
* joint acceleration limits = :attr:`MotionConfig.accel_factor` (5 /s) x the Table 13.1 speeds,
  i.e. full speed in 0.2 s at ``Accel 100``; ``SpeedS`` <= 2000 mm/s, ``AccelS`` <= 10000 mm/s^2;
  power-on settings ``Speed 10``, ``Accel 10, 10``, ``SpeedS 100``, ``AccelS 1000, 1000``, ``CP Off``;
* PTP joints are synchronized on one normalized profile s(t) in [0, 1]: every joint i moves
  dq_i s(t) with the largest s-speed/acceleration that keeps every joint within Speed% / Accel% of
  its limits, so all joints start and end together;
* CP blend (Fig. 13.4): segment k+1 starts accelerating at the instant segment k starts
  decelerating, and the two displacements superpose (joint space for PTP, Cartesian space for
  ``Move``). For PTP the start is delayed (never past the end of the earlier motion) if the
  superposed motion would exceed a joint speed or leave the joint range; the check is exact at the
  profiles' breakpoints and the joint velocity zero crossings. ``J`` stream targets always blend.
  Accelerations of the two overlapping profiles add up during a blend;
* ``Move`` holds the flange on the straight line by a damped-least-squares IK (numeric Jacobian)
  every servo tick, with the orientation interpolated on SO(3) (Move P holds it). Before queueing,
  the line is sampled every 5 mm / 2 deg and refused if IK fails, a joint leaves its range, the
  Table 13.1 speeds would be exceeded at SpeedS, or (Move JA) it ends in another arm configuration;
* Till: checked every servo tick while the motion runs; when it holds, the arm decelerates to rest
  along its current direction (joint or Cartesian) at the set deceleration and the rest of the
  queue is discarded (the client resends: the emulator has no program counter);
* emergency stop (``EStop``, a refused stream target, a runtime fault): the queue is cleared, the
  arm decelerates along its current joint velocity at the full acceleration limit to rest, every
  motion command is refused until ``Reset``, which is itself refused until the arm is at rest.
  As a last line of defence, each servo tick clips the joints to their ranges and e-stops on a
  range or speed violation (Table 13.1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from selfconf.replay.spel import (E_ESTOP, E_LIMIT, E_NONFINITE, E_QUEUE, E_RANGE, E_REACH,
                                  E_STOPPING, N_INPUTS, CommandError, Condition)
from selfconf.robots.epson_vt6 import JOINT_NAMES, fk, joint_limits, velocity_limits

#: Power-on joint configuration, deg: flange at (500, 0, 752) mm pointing down.
HOME_DEG = (0.0, 0.0, 0.0, 0.0, -90.0, 0.0)
#: Sampling of a Move line when it is checked before queueing (m, rad).
MOVE_CHECK_STEP = (0.005, math.radians(2.0))
#: A Move shorter than this (m) with a rotation is refused (pure reorientation: use Go).
MIN_MOVE = 1e-4
_EPS = 1e-12


@dataclass(frozen=True)
class MotionConfig:
    """Emulator parameters (ours; the thesis gives none, see the module docstring)."""

    servo_hz: float = 250.0
    accel_factor: float = 5.0      # joint acceleration limit / Table 13.1 speed, 1/s
    max_speeds: float = 2000.0     # SpeedS bound, mm/s
    max_accels: float = 10000.0    # AccelS bound, mm/s^2
    max_queue: int = 10000         # queued motion segments
    home_deg: tuple[float, ...] = HOME_DEG
    speed: float = 10.0            # power-on Speed, percent
    accel: tuple[float, float] = (10.0, 10.0)       # power-on Accel, percent
    speeds: float = 100.0          # power-on SpeedS, mm/s
    accels: tuple[float, float] = (1000.0, 1000.0)  # power-on AccelS, mm/s^2


@dataclass(frozen=True)
class Profile:
    """Trapezoidal velocity profile (Sec. 13.1.1) over a distance ``dist``.

    Phases: acceleration ``ta``, constant speed ``tc`` at ``vpeak``, deceleration ``td``. For a
    cruise speed v, acceleration a and deceleration d, the trapezoid (D >= v^2/2a + v^2/2d) lasts
    T = D/v + v/2a + v/2d (= D/v + v/a when a = d); otherwise the profile is triangular with
    vpeak = sqrt(2 D a d / (a + d)) (= sqrt(a D), T = 2 sqrt(D/a) when a = d).
    """

    dist: float
    ta: float
    tc: float
    td: float
    vpeak: float

    @classmethod
    def plan(cls, dist: float, v: float, a: float, d: float) -> Profile:
        """The time-optimal TVP over ``dist`` with speed bound ``v``, accel ``a``, decel ``d``."""
        if dist <= 0.0:
            return cls(0.0, 0.0, 0.0, 0.0, 0.0)
        if v * v * (0.5 / a + 0.5 / d) <= dist:
            ta, td = v / a, v / d
            return cls(dist, ta, (dist - 0.5 * v * (ta + td)) / v, td, v)
        vp = math.sqrt(2.0 * dist * a * d / (a + d))
        return cls(dist, vp / a, 0.0, vp / d, vp)

    @classmethod
    def ramp_down(cls, duration: float) -> Profile:
        """Pure deceleration over a unit distance in ``duration`` (a stop, speed 2/duration)."""
        return cls(1.0, 0.0, 0.0, duration, 2.0 / duration)

    @property
    def T(self) -> float:
        return self.ta + self.tc + self.td

    @property
    def t_dec(self) -> float:
        """Start of the deceleration phase (where a CP successor starts, Fig. 13.4)."""
        return self.ta + self.tc

    def pos(self, t: float) -> float:
        if t <= 0.0:
            return 0.0
        if t < self.ta:
            return 0.5 * self.vpeak / self.ta * t * t
        if t < self.ta + self.tc:
            return self.vpeak * (t - 0.5 * self.ta)
        if t < self.T:
            r = self.T - t
            return self.dist - 0.5 * self.vpeak / self.td * r * r
        return self.dist

    def vel(self, t: float) -> float:
        if t <= 0.0 or t >= self.T:
            return 0.0
        if t < self.ta:
            return self.vpeak * t / self.ta
        if t < self.ta + self.tc:
            return self.vpeak
        return self.vpeak * (self.T - t) / self.td

    def breakpoints(self, t0: float) -> tuple[float, ...]:
        return (t0, t0 + self.ta, t0 + self.ta + self.tc, t0 + self.T)


# ---------------------------------------------------------------------------- kinematics helpers
def rot_exp(r: np.ndarray) -> np.ndarray:
    """Rotation matrix of the rotation vector ``r`` (Rodrigues)."""
    th = float(np.linalg.norm(r))
    k = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    if th < 1e-9:
        return np.eye(3) + k
    return np.eye(3) + math.sin(th) / th * k + (1.0 - math.cos(th)) / th ** 2 * (k @ k)


def rot_log(R: np.ndarray) -> np.ndarray:
    """Rotation vector of the rotation matrix ``R`` (inverse of :func:`rot_exp`)."""
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    th = math.acos(min(1.0, max(-1.0, 0.5 * (np.trace(R) - 1.0))))
    if th < 1e-7:
        return 0.5 * w
    if th > math.pi - 1e-4:
        b = 0.5 * (R + np.eye(3))
        k = int(np.argmax(np.diag(b)))
        axis = b[:, k] / math.sqrt(b[k, k])
        return th * (axis if axis @ w >= 0.0 else -axis)
    return th / (2.0 * math.sin(th)) * w


def pose(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Flange position (m) and rotation of the VT6 at ``q`` (rad), by ``epson_vt6.fk``."""
    t = fk(q)
    return t[:3, 3].copy(), t[:3, :3].copy()


def ik(p: np.ndarray, R: np.ndarray, seed: np.ndarray, iters: int = 30, tol: float = 1e-9,
       damping: float = 1e-3, max_step: float = 0.2) -> tuple[np.ndarray, bool]:
    """Damped-least-squares IK of the flange pose (p, R) from ``seed``; returns (q, converged).

    The 6x6 Jacobian (position; world-frame rotation) is numeric, by forward differences of
    ``epson_vt6.fk``; steps are clamped to ``max_step`` rad. Joint ranges are not imposed here.
    """
    q = np.array(seed, dtype=float)
    for it in range(iters + 1):
        t = fk(q)
        err = np.concatenate([p - t[:3, 3], rot_log(R @ t[:3, :3].T)])
        if np.max(np.abs(err)) < tol:
            return q, True
        if it == iters:
            break
        jac = np.empty((6, 6))
        for i in range(6):
            qi = q.copy()
            qi[i] += 1e-7
            ti = fk(qi)
            m = ti[:3, :3] @ t[:3, :3].T
            jac[:3, i] = (ti[:3, 3] - t[:3, 3]) / 1e-7
            jac[3:, i] = 0.5 * np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]]) / 1e-7
        dq = jac.T @ np.linalg.solve(jac @ jac.T + damping ** 2 * np.eye(6), err)
        q += dq * min(1.0, max_step / max(float(np.max(np.abs(dq))), _EPS))
    return q, False


# ---------------------------------------------------------------------------- queue and robot
@dataclass
class Segment:
    """One queued motion: a normalized profile s(t - t0) in [0, 1] along a joint or TCP line."""

    kind: str                      # "joint" (q = q_start + s dq) or "cart" (TCP line, IK)
    prof: Profile
    q_start: np.ndarray
    q_end: np.ndarray
    vlim: np.ndarray               # joint speed bound of the blend check (joint kind)
    till: Condition | None = None
    blendable: bool = True         # False for the stop ramps of Till / e-stop
    p_start: np.ndarray | None = None
    dp: np.ndarray | None = None
    R_start: np.ndarray | None = None
    r: np.ndarray | None = None    # rotation vector in the start frame
    t0: float = 0.0

    @property
    def t_end(self) -> float:
        return self.t0 + self.prof.T

    @property
    def dq(self) -> np.ndarray:
        return self.q_end - self.q_start

    @property
    def p_end(self) -> np.ndarray:
        return self.p_start + self.dp

    @property
    def R_end(self) -> np.ndarray:
        return self.R_start @ rot_exp(self.r)


@dataclass(frozen=True)
class JointState:
    """The ``JS`` report: time (s), joints (rad), joint speeds (rad/s), busy and e-stop flags."""

    t: float
    q: np.ndarray
    qd: np.ndarray
    busy: bool
    estop: bool

    def line(self) -> str:
        """``JS t=<s> q=<6 deg> qd=<6 deg/s> busy=<0|1> estop=<0|1>`` (no newline)."""
        deg = _deg_csv
        return (f"JS t={self.t:.6f} q={deg(self.q)} qd={deg(self.qd)} busy={int(self.busy)} "
                f"estop={int(self.estop)}")

    @classmethod
    def parse(cls, line: str) -> JointState:
        """Inverse of :meth:`line`; a leading ``PUSH`` (server push) is accepted."""
        words = line.split()
        if words[:1] == ["PUSH"]:
            words = words[1:]
        if words[:1] != ["JS"]:
            raise ValueError(f"not a JS line: {line[:60]!r}")
        kv = dict(w.split("=", 1) for w in words[1:])
        q, qd = (np.deg2rad(np.array([float(x) for x in kv[k].split(",")])) for k in ("q", "qd"))
        return cls(float(kv["t"]), q, qd, kv["busy"] == "1", kv["estop"] == "1")


@dataclass
class Trace:
    """Servo-tick samples recorded by :meth:`Robot.record`: t (n,), q and qd (n, 6), TCP p (n, 3)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    p: np.ndarray = field(repr=False)


class Robot:
    """The emulated VT6 with its controller: settings, input bits, motion queue, servo loop.

    Motion commands plan a :class:`Segment` against the end of the queue and raise
    :class:`~selfconf.replay.spel.CommandError` (nothing queued, the arm unaffected) when refused.
    :meth:`step` advances the emulation by whole servo ticks.
    """

    def __init__(self, cfg: MotionConfig | None = None):
        self.cfg = cfg = cfg or MotionConfig()
        self.h = 1.0 / cfg.servo_hz
        self.lo, self.hi = joint_limits().T
        self.vmax = velocity_limits()
        self.amax = cfg.accel_factor * self.vmax
        self.t = 0.0
        self.q = np.deg2rad(np.array(cfg.home_deg, dtype=float))
        self.qd = np.zeros(6)
        self.estop, self.fault = False, ""
        self.inputs = [False] * N_INPUTS
        self.cp = False
        self.speed, (self.accel, self.decel) = cfg.speed, cfg.accel
        self.speeds, (self.accels, self.decels) = cfg.speeds, cfg.accels
        self._segs: list[Segment] = []
        self._t_free = 0.0     # upper bound of every queued segment's end
        self._max_T = 0.0      # upper bound of every queued segment's duration
        self._clock = 0.0      # time not yet consumed by whole ticks
        self._check_joints(self.q, "home")

    # -------------------------------------------------------------- settings and queries
    @property
    def busy(self) -> bool:
        return bool(self._segs)

    @property
    def queued(self) -> int:
        return len(self._segs)

    def state(self) -> JointState:
        return JointState(self.t, self.q.copy(), self.qd.copy(), self.busy, self.estop)

    def set_speed(self, percent: float) -> None:
        """``Speed``: PTP speed, percent of the Table 13.1 speeds."""
        self.speed = _bounded(percent, 1.0, 100.0, "Speed", "percent")

    def set_accel(self, accel: float, decel: float | None = None) -> None:
        """``Accel``: PTP acceleration and deceleration, percent of the acceleration limits."""
        self.accel = _bounded(accel, 1.0, 100.0, "Accel", "percent")
        self.decel = _bounded(accel if decel is None else decel, 1.0, 100.0, "Accel decel", "percent")

    def set_speeds(self, mm_s: float) -> None:
        """``SpeedS``: Move (TCP) speed, mm/s."""
        self.speeds = _bounded(mm_s, 0.0, self.cfg.max_speeds, "SpeedS", "mm/s", open_lo=True)

    def set_accels(self, accel: float, decel: float | None = None) -> None:
        """``AccelS``: Move acceleration and deceleration, mm/s^2."""
        hi = self.cfg.max_accels
        self.accels = _bounded(accel, 0.0, hi, "AccelS", "mm/s^2", open_lo=True)
        self.decels = _bounded(accel if decel is None else decel, 0.0, hi, "AccelS decel", "mm/s^2",
                               open_lo=True)

    def set_input(self, bit: int, on: bool) -> None:
        """``SetSw``: set emulated input bit ``bit`` (read by ``Till`` conditions)."""
        if not 0 <= bit < N_INPUTS:
            raise CommandError(E_RANGE, f"input bit {bit} outside 0..{N_INPUTS - 1}")
        self.inputs[bit] = bool(on)

    # -------------------------------------------------------------- motion commands
    def go(self, q, till: Condition | None = None, cp: bool | None = None) -> None:
        """PTP (``Go JA``) to joints ``q`` (rad): one synchronized TVP at Speed / Accel percent."""
        self._ready()
        q = self._check_joints(q, "target")
        q0 = self._plan_end()[0]
        dq = q - q0
        moving = np.abs(dq) > _EPS
        if not moving.any():
            return
        def rate(pct: float, lim: np.ndarray) -> float:   # s-rate that keeps every joint in pct
            return float(np.min(pct / 100.0 * lim[moving] / np.abs(dq[moving])))

        prof = Profile.plan(1.0, rate(self.speed, self.vmax), rate(self.accel, self.amax),
                            rate(self.decel, self.amax))
        self._queue(Segment("joint", prof, q0, q, self.speed / 100.0 * self.vmax, till),
                    self.cp if cp is None else cp)

    def stream(self, q) -> None:
        """A streamed joint target (Sec. 13.2.1, ``J``): a PTP segment that always blends (CP)."""
        self.go(q, cp=True)

    def go_point(self, p, till: Condition | None = None) -> None:
        """PTP (``Go P``) to the flange position ``p`` (m), orientation held, via IK."""
        self._ready()
        q0, _, R0 = self._plan_end()
        q, ok = ik(self._finite(p, "P"), R0, q0, iters=200)
        if not ok:
            raise CommandError(E_REACH, f"no IK solution for P{_mm(p)} mm")
        self.go(q, till)

    def move_joints(self, q, till: Condition | None = None) -> None:
        """Linear motion (``Move JA``) to the flange pose FK(q), ending at the joints ``q`` (rad)."""
        self._ready()
        q = self._check_joints(q, "target")
        self._move(*pose(q), q, till)

    def move_point(self, p, till: Condition | None = None) -> None:
        """Linear motion (``Move P``) to the flange position ``p`` (m), orientation held."""
        self._ready()
        self._move(self._finite(p, "P"), self._plan_end()[2], None, till)

    def set_cp(self, on: bool) -> None:
        self.cp = bool(on)

    def emergency_stop(self, reason: str = "EStop command") -> None:
        """E-stop: clear the queue, decelerate along the joint velocity at the full limits, latch.

        The first reason is kept (``fault``) until :meth:`reset`.
        """
        if not self.estop:
            self.estop, self.fault = True, reason
        self._replace(self._joint_ramp(self.qd, self.amax))

    def reset(self) -> None:
        """``Reset``: clear the e-stop; refused while the arm still decelerates."""
        if self.estop and self._segs:
            raise CommandError(E_STOPPING, "arm still decelerating after the e-stop; retry when busy=0")
        self.estop, self.fault = False, ""

    # -------------------------------------------------------------- servo loop
    def step(self, dt: float) -> None:
        """Advance the emulation by ``dt`` seconds, in whole servo ticks (the rest is carried)."""
        if not (math.isfinite(dt) and dt >= 0.0):
            raise ValueError(f"dt must be finite and >= 0, got {dt}")
        self._clock += dt
        n = int(self._clock / self.h + 1e-9)
        self._clock -= n * self.h
        for _ in range(n):
            self._tick()

    def record(self, duration: float | None = None, max_time: float = 120.0) -> Trace:
        """Step tick by tick for ``duration`` s (None: until idle, at most ``max_time``); sample it."""
        n = round(duration / self.h) if duration is not None else round(max_time / self.h)
        rows = [(self.t, self.q.copy(), self.qd.copy())]
        for _ in range(n):
            if duration is None and not self._segs:
                break
            self._tick()
            rows.append((self.t, self.q.copy(), self.qd.copy()))
        q = np.array([r[1] for r in rows])
        return Trace(np.array([r[0] for r in rows]), q, np.array([r[2] for r in rows]),
                     np.array([fk(x)[:3, 3] for x in q]))

    def _tick(self) -> None:
        t1 = self.t + self.h
        self._check_till(t1)
        q1, fault = self._target_at(t1)
        if fault is None:
            fault = self._limit_fault(q1)
        if fault is not None:
            self.emergency_stop(fault)
            q1, _ = self._target_at(t1)
        q1 = np.clip(q1, self.lo, self.hi)
        self.qd = (q1 - self.q) / self.h
        self.q, self.t = q1, t1
        self._fold(t1)

    def _group(self, t: float) -> list[Segment]:
        """The started segments of the front group (same kind, superposed), at time ``t``."""
        out = []
        for s in self._segs:
            if s.t0 >= t or s.kind != self._segs[0].kind:
                break
            out.append(s)
        return out

    def _target_at(self, t: float) -> tuple[np.ndarray, str | None]:
        group = self._group(t)
        if not group:
            return self.q.copy(), None
        s0 = group[0]
        if s0.kind == "joint":
            return s0.q_start + sum(s.dq * s.prof.pos(t - s.t0) for s in group), None
        p = s0.p_start + sum(s.dp * s.prof.pos(t - s.t0) for s in group)
        R = s0.R_start
        for s in group:
            R = R @ rot_exp(s.r * s.prof.pos(t - s.t0))
        q, ok = ik(p, R, self.q)
        return q, None if ok else f"no IK solution on the Move line at p={_mm(p)} mm"

    def _limit_fault(self, q1: np.ndarray) -> str | None:
        out = (q1 < self.lo - 1e-9) | (q1 > self.hi + 1e-9)
        if out.any():
            i = int(np.argmax(out))
            return f"{JOINT_NAMES[i]} reached its range limit during motion"
        fast = np.abs(q1 - self.q) > 1.05 * self.vmax * self.h + 1e-9
        if fast.any():
            i = int(np.argmax(fast))
            return f"{JOINT_NAMES[i]} speed above its Table 13.1 limit during motion"
        return None

    def _check_till(self, t1: float) -> None:
        for s in self._group(t1):
            if s.till is not None and t1 <= s.t_end and s.till.holds(self.inputs):
                self._till_stop()
                return

    def _till_stop(self) -> None:
        """Decelerate to rest along the current direction at the set deceleration; drop the queue."""
        group, t = self._group(self.t + self.h), self.t
        if group[0].kind == "joint":
            qd = sum(s.dq * s.prof.vel(t - s.t0) for s in group)
            self._replace(self._joint_ramp(qd, self.decel / 100.0 * self.amax))
            return
        v = sum(s.dp * s.prof.vel(t - s.t0) for s in group)
        w = sum(s.r * s.prof.vel(t - s.t0) for s in group)
        self._replace(self._cart_ramp(v, w, self.decels / 1e3))

    def _joint_ramp(self, qd: np.ndarray, decel: np.ndarray) -> Segment | None:
        """A stop from the current joints at speed ``qd``, synchronized at decelerations ``decel``."""
        ts = float(np.max(np.abs(qd) / decel))
        if ts < 0.5 * self.h:
            return None
        return Segment("joint", Profile.ramp_down(ts), self.q.copy(), self.q + 0.5 * ts * qd,
                       self.vmax, blendable=False)

    def _cart_ramp(self, v: np.ndarray, w: np.ndarray, decel: float) -> Segment | None:
        """A stop on the TCP line from TCP speed ``v`` (m/s), body rate ``w`` at ``decel`` m/s^2."""
        ts = float(np.linalg.norm(v)) / decel
        if ts < 0.5 * self.h:
            return None
        p, R = pose(self.q)
        dp, r = 0.5 * ts * v, 0.5 * ts * w
        q_end, ok = ik(p + dp, R @ rot_exp(r), self.q)
        if not ok:    # no IK at the stop point: stop in joint space instead
            return self._joint_ramp(self.qd, self.decel / 100.0 * self.amax)
        return Segment("cart", Profile.ramp_down(ts), self.q.copy(), q_end, self.vmax,
                       blendable=False, p_start=p, dp=dp, R_start=R, r=r)

    def _replace(self, seg: Segment | None) -> None:
        self._segs = []
        self._t_free = self._max_T = 0.0
        if seg is not None:
            seg.t0 = self.t
            self._append(seg)

    def _fold(self, t: float) -> None:
        """Drop finished front segments; at rest, snap to the planned end (IK rounding)."""
        while self._segs and t >= self._segs[0].t_end - 1e-12:
            s = self._segs.pop(0)
            nxt = self._segs[0] if self._segs else None
            at_rest = nxt is None or nxt.t0 >= t or nxt.kind != s.kind
            if at_rest and np.max(np.abs(self.q - s.q_end)) < 1e-3:
                self.q = s.q_end.copy()

    # -------------------------------------------------------------- planning
    def _ready(self) -> None:
        if self.estop:
            raise CommandError(E_ESTOP, f"e-stop active ({self.fault}); send Reset once busy=0")
        if len(self._segs) >= self.cfg.max_queue:
            raise CommandError(E_QUEUE, f"motion queue full ({self.cfg.max_queue} segments)")

    def _finite(self, x, what: str) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if not np.isfinite(x).all():
            raise CommandError(E_NONFINITE, f"{what} has a non-finite value")
        return x

    def _check_joints(self, q, what: str) -> np.ndarray:
        q = self._finite(q, what)
        if q.shape != (6,):
            raise CommandError(E_RANGE, f"{what} needs 6 joint values, got shape {q.shape}")
        bad = (q < self.lo) | (q > self.hi)
        if bad.any():
            i = int(np.argmax(bad))
            raise CommandError(E_RANGE, f"{what} {JOINT_NAMES[i]} = {math.degrees(q[i]):.3f} deg outside "
                               f"[{math.degrees(self.lo[i]):g}, {math.degrees(self.hi[i]):g}] (Table 13.1)")
        return q

    def _plan_end(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Joints, flange position and rotation where the queued motion ends."""
        if not self._segs:
            return (self.q.copy(), *pose(self.q))
        s = self._segs[-1]
        if s.kind == "cart":
            return s.q_end.copy(), s.p_end, s.R_end
        return (s.q_end.copy(), *pose(s.q_end))

    def _move(self, p1: np.ndarray, R1: np.ndarray, q_goal: np.ndarray | None,
              till: Condition | None) -> None:
        q0, p0, R0 = self._plan_end()
        dp, r = p1 - p0, rot_log(R0.T @ R1)
        length, angle = float(np.linalg.norm(dp)), float(np.linalg.norm(r))
        if length < MIN_MOVE:
            if angle < 1e-6 and (q_goal is None or np.max(np.abs(q_goal - q0)) < 1e-6):
                return
            raise CommandError(E_REACH, f"Move of {length * 1e3:.3f} mm is a pure reorientation; use Go")
        prof = Profile.plan(1.0, self.speeds / 1e3 / length, self.accels / 1e3 / length,
                            self.decels / 1e3 / length)
        n = int(np.clip(math.ceil(length / MOVE_CHECK_STEP[0]) + math.ceil(angle / MOVE_CHECK_STEP[1]),
                        2, 2000))
        qs, q = [q0], q0
        for s in np.linspace(0.0, 1.0, n + 1)[1:]:
            q, ok = ik(p0 + s * dp, R0 @ rot_exp(s * r), q)
            if not ok:
                raise CommandError(E_REACH, f"Move line leaves the workspace near p={_mm(p0 + s * dp)} mm")
            qs.append(q)
        qs = np.array(qs)
        for qi in qs:
            self._check_joints(qi, "Move line")
        need = np.max(np.abs(np.diff(qs, axis=0)), axis=0) * n * prof.vpeak
        if (need > self.vmax).any():
            i = int(np.argmax(need / self.vmax))
            raise CommandError(E_LIMIT, f"Move needs {JOINT_NAMES[i]} at {math.degrees(need[i]):.1f} deg/s "
                               f"> {math.degrees(self.vmax[i]):.1f} (Table 13.1); lower SpeedS")
        if q_goal is not None and np.max(np.abs(qs[-1] - q_goal)) > 1e-4:
            raise CommandError(E_REACH, "Move JA: the straight line ends in another arm configuration")
        seg = Segment("cart", prof, q0, q_goal if q_goal is not None else qs[-1], self.vmax, till,
                      p_start=p0, dp=dp, R_start=R0, r=r)
        self._queue(seg, self.cp)

    def _queue(self, seg: Segment, cp: bool) -> None:
        seg.t0 = self._start_time(seg, cp)
        self._append(seg)

    def _append(self, seg: Segment) -> None:
        self._segs.append(seg)
        self._t_free = max(self._t_free, seg.t_end)
        self._max_T = max(self._max_T, seg.prof.T)

    def _start_time(self, seg: Segment, cp: bool) -> float:
        """When ``seg`` starts: at once, after the queue (CP Off), or blended (CP On, Fig. 13.4)."""
        now = self.t
        if not self._segs:
            return now
        last, t_free = self._segs[-1], max(now, self._t_free)
        if not (cp and last.blendable and last.kind == seg.kind):
            return t_free
        t_lo = max(now, last.t0 + last.prof.t_dec)
        if seg.kind == "cart" or self._blend_ok(seg, t_lo):
            return t_lo
        window = self._window(t_lo)
        cands = set(np.linspace(t_lo, t_free, 17)[1:].tolist())
        cands.update(b for s in window for b in s.prof.breakpoints(s.t0) if t_lo < b < t_free)
        return next((c for c in sorted(cands) if self._blend_ok(seg, c)), t_free)

    def _window(self, t0: float) -> list[Segment]:
        """Queued segments still moving after ``t0`` (the tail of the queue)."""
        out = []
        for s in reversed(self._segs):
            if s.t0 + self._max_T <= t0:
                break
            if s.t_end > t0:
                out.append(s)
        return out

    def _blend_ok(self, seg: Segment, t0: float) -> bool:
        """Whether a joint segment starting at ``t0`` keeps the superposed motion in the limits.

        Velocities are piecewise linear, so they are checked at all breakpoints; positions are
        piecewise quadratic, so they are checked at breakpoints and joint velocity zero crossings.
        """
        segs = [*self._window(t0), seg]
        starts = [s.t0 for s in segs[:-1]] + [t0]
        t_end = t0 + seg.prof.T
        times = sorted({t0, t_end, *(b for s, s0 in zip(segs, starts)
                                     for b in s.prof.breakpoints(s0) if t0 < b < t_end)})
        def vel(t: float) -> np.ndarray:
            return sum(s.dq * s.prof.vel(t - s0) for s, s0 in zip(segs, starts))

        def pos(t: float) -> np.ndarray:   # plan end + the motion still to come at t
            return seg.q_start + seg.dq + sum(s.dq * (s.prof.pos(t - s0) - s.prof.dist)
                                              for s, s0 in zip(segs, starts))

        v = np.array([vel(t) for t in times])
        vlim = np.max([s.vlim for s in segs], axis=0)
        if (np.abs(v) > vlim * (1 + 1e-9) + 1e-12).any():
            return False
        checks = list(times)
        for (ta, tb), va, vb in zip(zip(times, times[1:]), v, v[1:]):
            flip = va * vb < 0.0
            checks += (ta + (tb - ta) * va[flip] / (va[flip] - vb[flip])).tolist()
        qs = np.array([pos(t) for t in checks])
        return bool(((qs >= self.lo - 1e-9) & (qs <= self.hi + 1e-9)).all())


def _bounded(val: float, lo: float, hi: float, what: str, unit: str, open_lo: bool = False) -> float:
    val = float(val)
    if not math.isfinite(val):
        raise CommandError(E_NONFINITE, f"{what} is non-finite")
    if val > hi or val < lo or (open_lo and val == lo):
        rng = f"({lo:g}, {hi:g}]" if open_lo else f"[{lo:g}, {hi:g}]"
        raise CommandError(E_LIMIT, f"{what} {val:g} {unit} outside {rng}")
    return val


def _deg_csv(v: np.ndarray) -> str:
    return ",".join(f"{x:.6f}" for x in np.rad2deg(v))


def _mm(p) -> str:
    return "(" + ", ".join(f"{x * 1e3:.1f}" for x in np.asarray(p, dtype=float)) + ")"
