"""Emulated VT6 controller (selfconf.replay.motion): TVP, CP (Fig. 13.4), Move, Till, e-stop."""

from __future__ import annotations

import math

import numpy as np
import pytest

from selfconf.replay import spel
from selfconf.replay.motion import JointState, MotionConfig, Profile, Robot, ik, pose, rot_exp, rot_log
from selfconf.replay.spel import CommandError

HOME = np.deg2rad([0.0, 0.0, 0.0, 0.0, -90.0, 0.0])
TILL1 = spel.Condition((((1, True),),))


def deg(*q) -> np.ndarray:
    return np.deg2rad(np.array(q, dtype=float))


def fast_robot(speed: float = 50.0, accel: float = 50.0) -> Robot:
    r = Robot()
    r.set_speed(speed)
    r.set_accel(accel)
    return r


# ------------------------------------------------------------------------------------ TVP
@pytest.mark.parametrize("dist, v, a", [(2.0, 1.0, 4.0), (0.3, 1.0, 2.0), (1.0, 0.5, 0.25)])
def test_tvp_matches_its_equations(dist, v, a):
    prof = Profile.plan(dist, v, a, a)
    if dist >= v * v / a:               # trapezoid: T = D/v + v/a, ta = td = v/a
        assert prof.vpeak == pytest.approx(v)
        assert prof.ta == pytest.approx(v / a) and prof.td == pytest.approx(v / a)
        assert prof.T == pytest.approx(dist / v + v / a)
    else:                               # triangle: vpeak = sqrt(a D), T = 2 sqrt(D/a)
        assert prof.tc == 0.0
        assert prof.vpeak == pytest.approx(math.sqrt(a * dist))
        assert prof.T == pytest.approx(2.0 * math.sqrt(dist / a))
    t = np.linspace(0.0, prof.T, 20001)
    vel = np.array([prof.vel(x) for x in t])
    pos = np.array([prof.pos(x) for x in t])
    assert vel.max() == pytest.approx(prof.vpeak, rel=1e-3)
    assert pos[-1] == dist and prof.pos(prof.T + 1.0) == dist
    assert np.all(np.diff(pos) >= 0.0)
    assert np.trapezoid(vel, t) == pytest.approx(dist, rel=1e-6)     # vel is pos' derivative
    acc = np.diff(vel) / np.diff(t)
    assert np.abs(acc).max() <= a * (1 + 1e-6)


def test_tvp_asymmetric_deceleration():
    prof = Profile.plan(3.0, 1.0, 2.0, 0.5)
    assert (prof.ta, prof.td) == pytest.approx((0.5, 2.0))
    assert prof.T == pytest.approx(3.0 / 1.0 + 1.0 / 4.0 + 1.0 / 1.0)   # D/v + v/2a + v/2d
    tri = Profile.plan(0.1, 1.0, 2.0, 0.5)
    assert tri.vpeak == pytest.approx(math.sqrt(2 * 0.1 * 2.0 * 0.5 / 2.5))


# ------------------------------------------------------------------------------------ PTP
def test_ptp_joints_synchronized_and_within_limits():
    r = fast_robot(50.0, 50.0)
    target = deg(60, -30, 40, 20, -60, 90)
    r.go(target)
    tr = r.record()
    assert np.allclose(tr.q[-1], target, atol=1e-12) and not r.busy
    dq = target - HOME
    vmax, amax = 0.5 * r.vmax, 0.5 * r.amax
    lead = int(np.argmax(np.abs(dq) / vmax))
    # the leading joint reaches its speed (trapezoid) and sets the duration T = D/v + v/a
    assert np.abs(tr.qd[:, lead]).max() == pytest.approx(vmax[lead], rel=1e-6)
    D, v = abs(dq[lead]), vmax[lead]
    a = float(np.min(amax / np.abs(dq))) * D
    assert abs(tr.t[-1] - (D / v + v / a)) <= r.h
    assert np.all(np.abs(tr.qd) <= vmax * (1 + 1e-9))
    assert np.all(np.abs(np.diff(tr.qd, axis=0)) / r.h <= amax * (1 + 1e-6) + 1e-9)
    # one normalized profile: every joint's progress fraction is the same at every tick
    frac = (tr.q - HOME) / dq
    assert np.allclose(frac, frac[:, :1], atol=1e-12)
    done = np.abs(tr.q - target) < 1e-12
    assert (done.argmax(axis=0) == done.argmax(axis=0)[0]).all()     # all joints end together


def test_ptp_triangular_profile():
    r = fast_robot(100.0, 20.0)
    r.go(deg(2, 0, 0, 0, -90, 0))
    tr = r.record()
    a, D = 0.2 * r.amax[0], math.radians(2.0)
    assert np.abs(tr.qd[:, 0]).max() == pytest.approx(math.sqrt(a * D), rel=0.02)
    assert abs(tr.t[-1] - 2.0 * math.sqrt(D / a)) <= r.h


def test_step_is_deterministic_in_servo_ticks():
    runs = []
    for chunks in ([1.0], [0.001] * 1000, [0.3, 0.0137, 0.6863]):
        r = fast_robot()
        r.go(deg(30, 10, 20, 0, -90, 0))
        for dt in chunks:
            r.step(dt)
        runs.append((r.t, r.q.copy()))
    assert all(t == pytest.approx(runs[0][0]) and np.array_equal(q, runs[0][1]) for t, q in runs)
    with pytest.raises(ValueError):
        Robot().step(float("nan"))


# ------------------------------------------------------------------------------------ CP
def _two_segments(cp: bool):
    r = fast_robot()
    r.set_cp(cp)
    r.go(deg(20, 0, 0, 0, -90, 0))
    r.go(deg(40, 0, 0, 0, -90, 0))
    first, second = r._segs
    return r, first, second, r.record()


def _between(tr, first, second) -> np.ndarray:
    """Ticks from the end of the first acceleration to the start of the second deceleration
    (qd is the mean speed over the tick before each sample, hence the one-tick margin)."""
    h = tr.t[1] - tr.t[0]
    return (tr.t > first.t0 + first.prof.ta + h) & (tr.t < second.t0 + second.prof.t_dec)


def test_cp_overlaps_profiles_and_never_stops():
    r, first, second, tr = _two_segments(cp=True)
    assert second.t0 == pytest.approx(first.t0 + first.prof.t_dec)   # Fig. 13.4
    speed = np.abs(tr.qd[:, 0])
    assert speed[_between(tr, first, second)].min() > 0.99 * speed.max()   # equal profiles: v held
    assert speed.max() <= 0.5 * r.vmax[0] * (1 + 1e-9)
    assert np.allclose(tr.q[-1], deg(40, 0, 0, 0, -90, 0), atol=1e-12)


def test_cp_off_stops_between_segments():
    r, first, second, tr = _two_segments(cp=False)
    assert second.t0 == pytest.approx(first.t_end)
    speed = np.abs(tr.qd[:, 0])
    assert speed[_between(tr, first, second)].min() <= 0.5 * r.amax[0] * r.h + 1e-12   # ~0
    _, _, _, tr_cp = _two_segments(cp=True)
    assert tr_cp.t[-1] < tr.t[-1]


def test_cp_blend_respects_speed_and_range_limits():
    """Blends whose plain superposition would exceed a joint speed start later, still overlapping."""
    r = fast_robot(50.0, 100.0)
    r.go(deg(-80, 0, 0, 0, -90, 0))
    r.record()
    r.set_cp(True)
    r.set_accel(100.0, 10.0)      # slow deceleration of the first, fast acceleration of the next
    r.go(deg(20, 0, 0, 0, -90, 0))
    r.go(deg(120, 0, 0, 0, -90, 0))
    r.go(deg(120, -50, 0, 0, -90, 0))      # another leading joint
    r.go(deg(169.9, 0, 0, 0, -90, 0))      # next to the j1 range end
    segs = list(r._segs)
    tr = r.record()
    assert segs[1].t0 > segs[0].t0 + segs[0].prof.t_dec + 1e-6          # delayed
    assert segs[1].t0 < segs[0].t_end                                    # but overlapping
    assert np.all(np.abs(tr.qd) <= 0.5 * r.vmax * (1 + 1e-6))
    assert np.all((tr.q >= r.lo) & (tr.q <= r.hi))
    assert np.all(np.linalg.norm(tr.qd, axis=1)[_between(tr, segs[0], segs[-1])] > 0.0)
    assert np.allclose(tr.q[-1], deg(169.9, 0, 0, 0, -90, 0), atol=1e-12)


def test_streamed_targets_blend_continuously():
    r = fast_robot(30.0, 100.0)
    path = [deg(k, -0.5 * k, 0.5 * k, 0, -90, k) for k in range(1, 21)]
    for q in path:
        r.stream(q)
    tr = r.record()
    assert np.allclose(tr.q[-1], path[-1], atol=1e-12)
    speed = np.linalg.norm(tr.qd, axis=1)
    inside = (tr.t > 0.05) & (tr.t < tr.t[-1] - 0.05)
    assert speed[inside].min() > 0.0
    assert np.all(np.abs(tr.qd) <= 0.3 * r.vmax * (1 + 1e-6))


# ------------------------------------------------------------------------------------ Move
def _deviation(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    d = (b - a) / np.linalg.norm(b - a)
    rel = points - a
    return float(np.max(np.linalg.norm(rel - np.outer(rel @ d, d), axis=1)))


def test_move_point_is_a_straight_line_at_speeds():
    r = Robot()
    r.set_speeds(200.0)
    p0, R0 = pose(r.q)
    p1 = np.array([0.62, 0.15, 0.6])
    r.move_point(p1)
    tr = r.record()
    assert _deviation(tr.p, p0, p1) < 1e-3 and _deviation(tr.p, p0, p1) < 1e-6
    assert np.allclose(tr.p[-1], p1, atol=1e-9)
    assert np.allclose(pose(r.q)[1], R0, atol=1e-8)                   # orientation held
    tcp = np.linalg.norm(np.diff(tr.p, axis=0), axis=1) / r.h
    assert tcp.max() == pytest.approx(0.2, rel=1e-3)


def test_move_ja_ends_at_the_joints_on_a_line():
    r = Robot()
    p0 = pose(r.q)[0]
    target = deg(15, 10, 5, 10, -80, 20)
    r.move_joints(target)
    tr = r.record()
    assert np.array_equal(r.q, target)
    assert _deviation(tr.p, p0, pose(target)[0]) < 1e-3


def test_move_cp_blends_cartesian_segments():
    r = Robot()
    r.set_cp(True)
    p0 = pose(r.q)[0]
    r.move_point(p0 + [0.05, 0.0, 0.0])
    r.move_point(p0 + [0.05, 0.05, 0.0])
    tr = r.record()
    tcp = np.linalg.norm(np.diff(tr.p, axis=0), axis=1) / r.h
    assert tcp[5:-5].min() > 0.0
    assert np.allclose(tr.p[-1], p0 + [0.05, 0.05, 0.0], atol=1e-9)


def test_move_refusals_leave_the_arm_alone():
    r = Robot()
    q0 = r.q.copy()
    with pytest.raises(CommandError) as err:          # outside the 920 mm reach
        r.move_point(np.array([1.5, 0.0, 0.5]))
    assert err.value.code == spel.E_REACH
    with pytest.raises(CommandError) as err:          # 170 deg of j6 over 4 mm
        r.move_joints(deg(0.5, 0, 0, 0, -90, 170))
    assert err.value.code == spel.E_LIMIT and "SpeedS" in err.value.reason
    with pytest.raises(CommandError) as err:          # pure reorientation
        r.move_joints(deg(0, 0, 0, 0, -90, 30))
    assert err.value.code == spel.E_REACH
    r.step(1.0)
    assert np.array_equal(r.q, q0) and not r.busy


def test_ik_and_rotation_helpers():
    rng = np.random.default_rng(7)
    for _ in range(20):
        axis = rng.normal(size=3)
        rv = axis / np.linalg.norm(axis) * rng.uniform(0.0, 3.14)
        assert np.allclose(rot_log(rot_exp(rv)), rv, atol=1e-9)
    q = deg(10, -20, 30, 40, -50, 60)
    p, R = pose(q)
    sol, ok = ik(p, R, q + 0.05)
    assert ok and np.allclose(pose(sol)[0], p, atol=1e-8)


# ------------------------------------------------------------------------------------ limits
def test_limits_refuse_and_never_move():
    r = Robot()
    q0 = r.q.copy()
    bad = [lambda: r.go(deg(171, 0, 0, 0, -90, 0)), lambda: r.go(deg(0, 66, 0, 0, -90, 0)),
           lambda: r.go(deg(0, 0, -52, 0, -90, 0)), lambda: r.go(deg(0, 0, 0, 0, -126, 0)),
           lambda: r.go(np.array([0, 0, np.nan, 0, 0, 0])), lambda: r.stream(np.full(6, np.inf)),
           lambda: r.go(np.zeros(5)), lambda: r.set_speed(101), lambda: r.set_speed(0),
           lambda: r.set_accel(50, 120), lambda: r.set_speeds(2001), lambda: r.set_speeds(0),
           lambda: r.set_accels(-1), lambda: r.set_accels(1000, 1e9), lambda: r.set_speed(np.nan)]
    codes = []
    for call in bad:
        with pytest.raises(CommandError) as err:
            call()
        codes.append(err.value.code)
    assert set(codes) <= {spel.E_RANGE, spel.E_LIMIT, spel.E_NONFINITE}
    assert (r.speed, r.speeds) == (10.0, 100.0)
    r.step(1.0)
    assert np.array_equal(r.q, q0) and not r.busy


def test_queue_bound():
    r = Robot(MotionConfig(max_queue=3))
    for k in range(3):
        r.go(deg(k + 1, 0, 0, 0, -90, 0))
    with pytest.raises(CommandError) as err:
        r.go(deg(10, 0, 0, 0, -90, 0))
    assert err.value.code == spel.E_QUEUE


# ------------------------------------------------------------------------------------ Till
def test_till_decelerates_and_stops_short():
    r = fast_robot(10.0, 20.0)
    r.go(deg(60, 0, 0, 0, -90, 0), till=TILL1)
    r.go(deg(0, 0, 0, 0, -90, 0))                     # discarded by the Till stop
    r.record(0.6)
    v, q_trig = r.qd[0], r.q[0]
    assert v == pytest.approx(0.1 * r.vmax[0])
    r.set_input(1, True)
    tr = r.record()
    d = 0.2 * r.amax[0]
    assert tr.q[-1, 0] - q_trig == pytest.approx(v * v / (2 * d), rel=1e-3)
    assert tr.t[-1] - 0.6 == pytest.approx(v / d, abs=2 * r.h)
    assert np.all(np.diff(tr.qd[:, 0]) <= 1e-9)                # only decelerates
    assert not r.busy and not r.estop and tr.q[-1, 0] < math.radians(60)


def test_till_already_true_never_moves():
    r = Robot()
    r.set_input(1, True)
    r.go(deg(30, 0, 0, 0, -90, 0), till=TILL1)
    r.record()
    assert np.array_equal(r.q, HOME)


def test_till_on_move_stops_on_the_line():
    r = Robot()
    p0 = pose(r.q)[0]
    p1 = p0 + [0.0, 0.2, 0.0]
    r.move_point(p1, till=TILL1)
    r.record(1.0)
    r.set_input(1, True)
    tr = r.record()
    assert _deviation(tr.p, p0, p1) < 1e-6
    # SpeedS 100 mm/s, AccelS 1 m/s^2: 95 mm at t = 1 s (0.1 s ramp), then v^2/2d = 5 mm
    assert np.linalg.norm(tr.p[-1] - p0) == pytest.approx(0.1 * (1.0 - 0.05) + 0.1 ** 2 / 2.0, abs=1e-6)
    assert tr.t[-1] - 1.0 == pytest.approx(0.1, abs=2 * r.h)


# ------------------------------------------------------------------------------------ e-stop
def test_estop_halts_latches_and_resets():
    r = fast_robot(100.0, 100.0)
    r.go(deg(120, 0, 0, 0, -90, 0))
    r.record(0.5)
    v = r.qd[0]
    r.emergency_stop("test")
    with pytest.raises(CommandError) as err:
        r.reset()
    assert err.value.code == spel.E_STOPPING
    tr = r.record()
    assert tr.t[-1] - 0.5 == pytest.approx(v / r.amax[0], abs=2 * r.h)
    assert np.all(np.abs(np.diff(tr.qd[:, 0])) / r.h <= r.amax[0] * (1 + 1e-6))
    for call in (lambda: r.go(HOME), lambda: r.stream(HOME), lambda: r.move_point(pose(HOME)[0])):
        with pytest.raises(CommandError) as err:
            call()
        assert err.value.code == spel.E_ESTOP and "test" in err.value.reason
    q_stop = r.q.copy()
    r.step(0.5)
    assert np.array_equal(r.q, q_stop)
    r.reset()
    assert not r.estop and r.fault == ""
    r.go(HOME)
    r.record()
    assert np.allclose(r.q, HOME, atol=1e-12)


def test_joint_state_line_round_trip():
    r = fast_robot()
    r.go(deg(10, 20, 30, 40, -50, 60))
    r.step(0.2)
    st = r.state()
    back = JointState.parse("PUSH " + st.line())
    assert back.t == pytest.approx(st.t) and back.busy and not back.estop
    assert np.allclose(back.q, st.q, atol=1e-7) and np.allclose(back.qd, st.qd, atol=1e-7)
    with pytest.raises(ValueError):
        JointState.parse("OK")
