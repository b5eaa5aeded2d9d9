"""Chapter 13's bridge (Sec 13.2.1): the virtual VT6 streamed to the controller emulator over TCP."""

from __future__ import annotations

import time

import numpy as np
import pytest

from selfconf.chapters.ch13 import analysis
from selfconf.chapters.ch13 import bridge
from selfconf.config import load_params
from selfconf.replay import bags, spel
from selfconf.replay.client import Client
from selfconf.replay.server import ServerThread
from selfconf.robots import epson_vt6

BASE = load_params()


def _params(n_steps=60, **bridge_kw):
    c13 = BASE.ch13.model_copy(update={"weld": BASE.ch13.weld.model_copy(update={"n_steps": n_steps}),
                                       "bridge": BASE.ch13.bridge.model_copy(update=bridge_kw)})
    return BASE.model_copy(update={"ch13": c13})


def _policy(obs):
    """A smooth, deterministic stand-in for the VT6 policy (the trained one is the pipeline's)."""
    return 0.4 * np.sin(2.0 * obs[:, :6] + obs[:, 15:16])


def _replay(p):
    with ServerThread(clock=p.ch13.bridge.clock) as srv:
        return bridge.replay(p, _policy, srv.host, srv.port)


def test_lock_step_replay_repeats_and_follows_the_virtual_arm():
    p = _params()
    a, b = _replay(p), _replay(p)
    np.testing.assert_array_equal(np.array(a.real_q), np.array(b.real_q))
    np.testing.assert_array_equal(a.real_t, b.real_t)
    qv = np.array([s.q for s in a.virtual])
    qr = np.array(a.real_q)
    assert len(a.virtual) == 61 and a.summary["steps"] == 60
    np.testing.assert_allclose(qr[0], bridge.to_controller(qv[0]), atol=1e-6)  # brought to the start first
    np.testing.assert_allclose(a.real_t[:3], [0.0, 0.05, 0.1], atol=0.0041)  # one sample per control step
    # the real arm follows: its end effector tracks the virtual one, a little behind
    tv, tr = np.array([s.t for s in a.virtual]), np.array(a.real_t)
    pv = np.array([epson_vt6.ee_position(q) for q in qv])
    pr = np.array([epson_vt6.ee_position(q) for q in qr])
    fid = analysis.fidelity(tv, pv, tr, pr, max_lag_s=1.0)
    assert 0.0 <= fid["delay_s"] < 0.5
    assert fid["aligned"]["rms"] < fid["raw"]["rms"] or fid["raw"]["rms"] < 1e-3
    np.testing.assert_allclose(qr[-1], bridge.to_controller(qv[-1]), atol=1e-6)  # it ends where the virtual arm ends


def test_link_latency_adds_its_delay():
    lags = []
    for latency in (0, 6):
        rec = _replay(_params(latency_steps=latency))
        tv = np.array([s.t for s in rec.virtual])
        pv = np.array([epson_vt6.ee_position(s.q) for s in rec.virtual])
        pr = np.array([epson_vt6.ee_position(q) for q in rec.real_q])
        lags.append(analysis.estimate_delay(tv, pv, np.array(rec.real_t), pr, max_lag_s=1.5))
    assert lags[1] - lags[0] == pytest.approx(6 * BASE.ch9.env.control_dt, abs=0.03)


def test_bags_of_both_sides_read_back_and_repeat(tmp_path):
    p = _params(n_steps=30)
    rec = _replay(p)
    s1 = bridge.save(rec, tmp_path / "a", p)
    bridge.save(rec, tmp_path / "b", p)
    for side in ("virtual", "real"):
        for f in sorted((tmp_path / "a" / side).iterdir()):
            assert f.read_bytes() == (tmp_path / "b" / side / f.name).read_bytes(), f
    t, q = bags.read_joint_states(tmp_path / "a" / "real", p.ch13.replay.real_topic, epson_vt6.JOINT_NAMES)
    np.testing.assert_allclose(q, np.array(rec.real_q), atol=1e-12)
    np.testing.assert_allclose(t - t[0], rec.real_t, atol=1e-9)
    _, target = bags.read_points(tmp_path / "a" / "virtual", bridge.VIRTUAL_TOPICS["target"])
    np.testing.assert_allclose(target, [s.target for s in rec.virtual])
    assert s1["virtual_samples"] == 31 and s1["real_samples"] == len(rec.real_t)


def test_streamed_targets_are_clipped_only_near_the_range():
    lo, hi = epson_vt6.joint_limits().T
    q = (lo + hi) / 2
    near = q.copy()
    near[2] = lo[2] - np.deg2rad(0.02)  # MuJoCo's soft limit overshoot
    np.testing.assert_allclose(bridge.to_controller(near)[2], lo[2])
    far = q.copy()
    far[2] = lo[2] - np.deg2rad(5.0)
    assert bridge.to_controller(far)[2] == far[2]  # sent as is: the controller refuses it


def test_a_far_out_of_range_stream_target_stops_the_controller():
    with ServerThread(clock="external") as srv, Client(srv.host, srv.port) as c:
        lo = epson_vt6.joint_limits()[:, 0].copy()
        lo[2] -= np.deg2rad(5.0)
        before = c.joint_state().q
        reply = c.stream_joints(bridge.to_controller(lo))
        assert reply.startswith("ERR 20") and reply.endswith("e-stop")
        c.send("Wait 0.5")
        np.testing.assert_allclose(c.joint_state().q, before)  # never moved toward it
        assert c.send("Go JA(0, 0, 0, 0, 0, 0)").startswith("ERR 30")


def test_wait_command_and_the_two_clocks():
    assert spel.parse("Wait 0.25") == spel.Wait(0.25)
    for bad, code in (("Wait -1", spel.E_LIMIT), ("Wait 61", spel.E_LIMIT), ("Wait nan", spel.E_NONFINITE),
                      ("Wait", spel.E_PARSE)):
        with pytest.raises(spel.CommandError) as err:
            spel.parse(bad)
        assert err.value.code == code, bad
    with ServerThread(clock="external") as srv, Client(srv.host, srv.port) as c:
        t0 = c.joint_state().t
        assert c.send("Wait 0.5") == "OK"
        assert c.joint_state().t == pytest.approx(t0 + 0.5, abs=1e-9)  # the emulated clock, exactly
        time.sleep(0.05)
        assert c.joint_state().t == pytest.approx(t0 + 0.5, abs=1e-9)  # and nothing else moves it
    with ServerThread(clock="wall") as srv, Client(srv.host, srv.port) as c:
        start = time.monotonic()
        assert c.send("Wait 0.1") == "OK"
        assert time.monotonic() - start >= 0.1
    with pytest.raises(ValueError, match="clock"):
        ServerThread(clock="sundial")


#: a recording's names of J1..J6: the VT6 model's, a ROS driver's (matched by joint number, no
#: params), and a scheme of one's own mapped by ``ch13.replay.real_joint_names``
NAME_SCHEMES = {"model": (None, False), "driver": (["joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6"], False),
                "own": (["base", "shoulder", "elbow", "wrist_roll", "wrist_pitch", "flange"], True)}


@pytest.mark.parametrize("scheme", sorted(NAME_SCHEMES))
def test_summary_takes_a_users_ros1_recording_of_the_real_robot(tmp_path, scheme):
    """ch13.replay.real_bag: a real robot's JointState recording (ROS 1 here) replaces the emulator's,
    whatever its joints are called (``real_joint_names`` maps a scheme without joint numbers)."""
    from rosbags.rosbag1 import Writer as Writer1
    from rosbags.typesys import Stores, get_typestore

    from selfconf.chapters.ch13 import summary as summary_ch13

    p = _params(n_steps=40).model_copy(update={"data_dir": str(tmp_path)})
    rec = _replay(p)
    bridge.save(rec, tmp_path / "ch13" / "replay", p)
    ts = get_typestore(Stores.ROS1_NOETIC)
    js = "sensor_msgs/msg/JointState"
    hdr, time_cls = ts.types["std_msgs/msg/Header"], ts.types["builtin_interfaces/msg/Time"]
    user = tmp_path / "robot.bag"
    names, mapped = NAME_SCHEMES[scheme]
    recorded_names = names or list(epson_vt6.JOINT_NAMES)
    lag = 6  # the user's robot: the emulator's motion 6 samples (0.3 s) later, on an absolute clock,
    order = [5, 4, 3, 2, 1, 0]  # its joints listed in another order
    shifted = [rec.real_q[0]] * lag + list(rec.real_q[:-lag])
    with Writer1(user) as w:
        conn = w.add_connection("/joint_states", js, typestore=ts)
        for k, (t, q) in enumerate(zip(rec.real_t, shifted)):
            ns = int(round(t * 1e9)) + 1_700_000_000 * 10**9
            msg = ts.types[js](header=hdr(seq=k, stamp=time_cls(sec=ns // 10**9, nanosec=ns % 10**9), frame_id="base"),
                               name=[recorded_names[i] for i in order],
                               position=np.asarray(q)[order], velocity=np.zeros(0), effort=np.zeros(0))
            w.write(conn, ns, ts.serialize_ros1(msg, js))
    replay = {**p.ch13.replay.model_dump(), "real_bag": str(user), "real_topic": "/joint_states",
              "real_joint_names": recorded_names if mapped else []}
    c13 = p.ch13.model_copy(update={"replay": type(p.ch13.replay).model_validate(replay)})
    if mapped:  # without the mapping, such names are refused, naming what the recording has
        plain = p.ch13.model_copy(update={"replay": type(p.ch13.replay).model_validate({**replay, "real_joint_names": []})})
        with pytest.raises(ValueError, match=r"missing from a message with names \['flange'"):
            summary_ch13.load_sides(p.model_copy(update={"ch13": plain}))
    sides = summary_ch13.load_sides(p.model_copy(update={"ch13": c13}))
    np.testing.assert_allclose(sides["q_r"], np.array(shifted), atol=1e-12)  # reordered by name
    np.testing.assert_allclose(sides["t_r"], rec.real_t, atol=1e-6)  # its clock from its first message
    ours = summary_ch13.load_sides(p)
    d_user = analysis.estimate_delay(sides["t_v"], sides["p_v"], sides["t_r"], sides["p_r"], max_lag_s=1.5)
    d_ours = analysis.estimate_delay(ours["t_v"], ours["p_v"], ours["t_r"], ours["p_r"], max_lag_s=1.5)
    assert d_user - d_ours == pytest.approx(lag * BASE.ch9.env.control_dt, abs=0.03)
