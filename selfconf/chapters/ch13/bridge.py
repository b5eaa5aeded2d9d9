"""The bridge of Sec 13.2.1: the hybrid algorithm runs on the virtual VT6 while a second thread
streams the virtual joint configuration to the robot's controller over TCP.

Two threads, as in the thesis:

1. the control thread (:func:`run_virtual`) runs Algorithm 3 (:mod:`selfconf.planning.hybrid`:
   SBL without obstacles, the VT6 policy while m = d_O < ``ch13.epsilon``) on the spot-welding task of
   Sec 11.4.2 in the virtual scene (:mod:`selfconf.envs.vt6`) and emits every step's state;
2. the streaming thread (:func:`stream`) samples the virtual configuration every
   ``BridgeCfg.stream_every`` control steps and sends it as a joint-position string (``J j1 ... j6``,
   degrees) to the controller, which decodes it and moves the arm with its own continuous-path
   trapezoidal profiles (:mod:`selfconf.replay.motion`); it reads the controller's joint state back
   after each sample (``Where``), which is the real robot's side of the recording.

Clocks (``BridgeCfg.clock``): ``external`` is the lock-step replay the pipeline uses: after each
sample the streamer sends ``Wait dt`` and the emulator advances by exactly dt, so both sides are
repeatable byte for byte; ``wall`` runs the control thread paced in real time against an emulator
(or a controller) on its own clock. ``latency_steps`` holds samples back before sending (a link or
program-cycle latency, ours; 0 by default).

Before streaming, the arm is brought to the virtual start configuration with ``Go JA(...)``
and the recording's time starts there. The virtual side is stamped k * dt; the real side with the
controller's own clock from that instant.
"""

from __future__ import annotations

import queue
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from selfconf.config import Params
from selfconf.envs.actions import action_bound
from selfconf.replay.client import Client

#: Slices of the VT6 state (9.4).
Q, QDOT, P_E, P_TARGET, P_OBSTACLE = slice(0, 6), slice(6, 12), slice(12, 15), slice(15, 18), slice(18, 21)


@dataclass
class VirtualSample:
    """The virtual robot after a control step (t = k dt)."""

    t: float
    q: np.ndarray
    p_e: np.ndarray
    target: np.ndarray
    obstacle: np.ndarray
    d_target: float
    d_obstacle: float
    mode: int
    welds: int


@dataclass
class Recording:
    """Both sides of one replay."""

    virtual: list[VirtualSample] = field(default_factory=list)
    real_t: list[float] = field(default_factory=list)
    real_q: list[np.ndarray] = field(default_factory=list)
    summary: dict = field(default_factory=dict)


#: Virtual joint angles up to this far outside Table 13.1's ranges are clipped into them before
#: streaming (MuJoCo's joint limits are soft: a joint at its limit overshoots by ~v_max dt); farther
#: ones are sent as they are, so the controller refuses them and stops (its e-stop), rad.
CLIP_TOLERANCE = np.deg2rad(1.0)


def to_controller(q) -> np.ndarray:
    """The configuration streamed for virtual ``q`` (see :data:`CLIP_TOLERANCE`)."""
    from selfconf.robots import epson_vt6

    lo, hi = epson_vt6.joint_limits().T
    q = np.asarray(q, float)
    near = (q >= lo - CLIP_TOLERANCE) & (q <= hi + CLIP_TOLERANCE)
    return np.where(near, np.clip(q, lo, hi), q)


def _deg(q) -> str:
    return " ".join(f"{v:.6f}" for v in np.rad2deg(np.asarray(q, float)))


def run_virtual(p: Params, predict: Callable[[np.ndarray], np.ndarray], emit: Callable[[VirtualSample], None],
                pace: bool = False) -> dict:
    """The control thread: Algorithm 3 on the virtual VT6's welding task (``ch13.weld``), emitting
    the state of every step (the first at t = 0). ``pace``: one step per ``control_dt`` of wall
    time. Returns the run's summary (welds, collision steps, plans, switches, DRL share)."""
    from selfconf.chapters.ch13 import specs as vt6
    from selfconf.planning.hybrid import DRL, HybridController, SwitchLogic
    from selfconf.planning.kinematics import KinematicModel
    from selfconf.robots import epson_vt6

    w, dt = p.ch13.weld, p.ch9.env.control_dt
    seed = w.seed_offset
    env = vt6.make_env(p, seed, weld=True, n_steps=w.n_steps)
    obs, _ = env.reset(seed=seed)
    physics = env.dm_env.physics
    model = KinematicModel(epson_vt6.build_mjcf(vt6.scene(p), p.ch9.env),
                           joint_limits=epson_vt6.joint_limits())
    v_max = epson_vt6.velocity_limits()
    ctrl = HybridController(model, p.ch11.planner, v_max, action_bound(v_max, p.ch9.env.action_bound, "ch9.env.action_bound"), dt,
                            SwitchLogic(p.ch13.epsilon, p.ch11.hold_steps))
    ctrl.reset(seed)
    metric = float(physics.obstacle_distance())

    def sample(t, o, d_t, d_o, mode, welds):
        return VirtualSample(t, o[Q].copy(), o[P_E].copy(), o[P_TARGET].copy(), o[P_OBSTACLE].copy(),
                             float(d_t), float(d_o), int(mode), int(welds))

    emit(sample(0.0, obs, np.linalg.norm(obs[P_E] - obs[P_TARGET]), metric, -1, 0))
    collisions, modes, welds, min_d = 0, [], 0, metric
    t_next = time.perf_counter()
    for k in range(w.n_steps):
        u = np.asarray(predict(obs[None].astype(np.float32)), float)[0]
        a, mode = ctrl.act(obs[Q], obs[QDOT], metric, obs[P_TARGET], u)
        obs, _, _, _, info = env.step(a)
        metric = float(info["d_obstacle"])
        collisions += metric <= 0.0
        min_d = min(min_d, metric)
        welds = int(info["welds"])
        modes.append(mode)
        emit(sample((k + 1) * dt, obs, info["d_target"], metric, mode, welds))
        if pace:
            t_next += dt
            time.sleep(max(0.0, t_next - time.perf_counter()))
    env.close()
    return {"welds": welds, "n_points": w.n_points, "collision_steps": int(collisions), "min_d_obstacle": min_d,
            "plans": ctrl.plans, "plan_failures": ctrl.plan_failures, "switches": ctrl.logic.switches,
            "drl_share": float(np.mean(np.asarray(modes) == DRL)), "steps": w.n_steps, "seed": seed}


def _advance(client: Client, clock: str, dt: float) -> None:
    if clock == "external":
        _ok(client.send(f"Wait {dt:.9g}"), "Wait")


def _ok(reply: str, what: str) -> str:
    if not reply.startswith(("OK", "JS")):
        raise RuntimeError(f"controller refused {what}: {reply}")
    return reply


def _settle(client: Client, clock: str, dt: float, limit_s: float, rec: Recording | None = None, t0: float = 0.0):
    """Wait (stepping the emulator on an external clock) until the arm is at rest."""
    waited = 0.0
    while True:
        js = client.joint_state()
        if rec is not None:
            rec.real_t.append(js.t - t0)
            rec.real_q.append(js.q)
        if not js.busy:
            return js
        if waited >= limit_s:
            raise RuntimeError(f"the arm did not come to rest within {limit_s} s")
        if clock == "external":
            _advance(client, clock, dt)
        else:
            time.sleep(dt)
        waited += dt


def stream(client: Client, samples: "queue.Queue[VirtualSample | None]", p: Params, rec: Recording) -> None:
    """The streaming thread: configure the controller, bring the arm to the start, then send every
    ``stream_every``-th virtual configuration and record the controller's joint state after each."""
    b, dt = p.ch13.bridge, p.ch9.env.control_dt
    for cmd in (f"Speed {b.speed:g}", f"Accel {b.accel:g}, {b.accel:g}", "CP On"):
        _ok(client.send(cmd), cmd)
    first = samples.get()
    if first is None:
        return
    _ok(client.send(f"Go JA({_deg(to_controller(first.q)).replace(' ', ', ')})"), "Go to the start configuration")
    start = _settle(client, b.clock, dt, b.settle_s)
    t0 = start.t
    rec.real_t.append(0.0)
    rec.real_q.append(start.q)
    pending: deque = deque()
    k = 0
    while True:
        s = samples.get()
        if s is None:
            break
        k += 1
        if k % b.stream_every == 0:
            pending.append(s)
        if len(pending) > b.latency_steps:
            _ok(client.stream_joints(to_controller(pending.popleft().q)), "a streamed configuration")
        _tick(client, b.clock, dt, rec, t0)
    while pending:
        _ok(client.stream_joints(to_controller(pending.popleft().q)), "a streamed configuration")
        _tick(client, b.clock, dt, rec, t0)
    _advance(client, b.clock, dt)
    _settle(client, b.clock, dt, b.settle_s, rec, t0)


def _tick(client: Client, clock: str, dt: float, rec: Recording, t0: float) -> None:
    """One sample period on the controller's side, then its joint state into the recording."""
    _advance(client, clock, dt)
    js = client.joint_state()
    rec.real_t.append(js.t - t0)
    rec.real_q.append(js.q)


def replay(p: Params, predict: Callable[[np.ndarray], np.ndarray], host: str, port: int) -> Recording:
    """Run both threads against the controller at ``host:port``; returns both sides."""
    rec = Recording()
    samples: queue.Queue = queue.Queue()
    errors: list[BaseException] = []

    def control():
        try:
            def emit(s):
                rec.virtual.append(s)
                samples.put(s)

            rec.summary = run_virtual(p, predict, emit, pace=p.ch13.bridge.clock == "wall")
        except BaseException as exc:  # noqa: BLE001 - re-raised in the caller's thread
            errors.append(exc)
        finally:
            samples.put(None)

    def streamer():
        try:
            with Client(host, port) as client:
                stream(client, samples, p, rec)
        except BaseException as exc:  # noqa: BLE001
            errors.append(exc)
            while threads[0].is_alive():  # let the control thread finish (it may block on nothing)
                try:
                    samples.get(timeout=0.1)
                except queue.Empty:
                    pass

    threads = [threading.Thread(target=control, name="control"), threading.Thread(target=streamer, name="stream")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if errors:
        raise errors[0]
    return rec


#: Topics of the recordings (the virtual side's; the real side's is ``ch13.replay.real_topic``).
VIRTUAL_TOPICS = {"ee": "/virtual/ee", "target": "/virtual/target", "obstacle": "/virtual/obstacle"}


def _ns(t) -> np.ndarray:
    return np.round(np.asarray(t, float) * 1e9).astype(np.int64)


def save(rec: Recording, out_dir, p: Params) -> dict:
    """Write both sides as ROS 2 bags under ``out_dir`` (``virtual/``, ``real/``) and the run's
    summary as ``run.json``; returns the summary."""
    import shutil
    from pathlib import Path

    from selfconf.io import write_json
    from selfconf.replay.bags import Stream, write_run_bag

    out = Path(out_dir)
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    v = rec.virtual
    tv = _ns([s.t for s in v])
    write_run_bag(out / "virtual", {
        p.ch13.replay.virtual_topic: Stream("joint_state", tv, np.array([s.q for s in v])),
        VIRTUAL_TOPICS["ee"]: Stream("point", tv, np.array([s.p_e for s in v])),
        VIRTUAL_TOPICS["target"]: Stream("point", tv, np.array([s.target for s in v])),
        VIRTUAL_TOPICS["obstacle"]: Stream("point", tv, np.array([s.obstacle for s in v])),
    })
    write_run_bag(out / "real", {p.ch13.replay.real_topic: Stream("joint_state", _ns(rec.real_t), np.array(rec.real_q))})
    summary = {**rec.summary, "virtual_samples": len(v), "real_samples": len(rec.real_t),
               "bridge": p.ch13.bridge.model_dump()}
    write_json(out / "run.json", summary)
    return summary
