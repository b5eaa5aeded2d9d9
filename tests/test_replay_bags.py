"""Run recordings of the Chapter 13 bridge as rosbags (selfconf.replay.bags, Secs 13.2.1-13.2.2)."""

from __future__ import annotations

import os

import numpy as np
import pytest
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import Reader, StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

from selfconf.replay import bags
from selfconf.replay.bags import Stream, read_joint_states, read_points, write_run_bag
from selfconf.bagio import stamps_ns, typestore

TS2, TS1 = typestore(), get_typestore(Stores.ROS1_NOETIC)
JS = bags.JOINT_MSGTYPE
T0 = 1_700_000_000_000_000_000
RNG = np.random.default_rng(13)
Q = RNG.uniform(-2, 2, (120, 6))
P = RNG.uniform(-1, 1, (75, 3))
STREAMS = {"/virtual/joint_states": Stream("joint_state", stamps_ns(120, 50.0, T0), Q),
           "/real/joint_states": Stream("joint_state", stamps_ns(120, 50.0, T0 + 7_000_000), Q + 0.01),
           "/virtual/ee": Stream("point", stamps_ns(75, 30.0, T0 + 1), P),
           "/real/ee": Stream("point", stamps_ns(75, 30.0, T0 + 500_000_000), P - 0.02)}


def _files(path):
    return {p: (path / p).read_bytes() for p in sorted(os.listdir(path))}


def _joint_msg(ts, ns, names, pos):
    t = ts.types
    kw = {"seq": 0} if ts is TS1 else {}
    hdr = t["std_msgs/msg/Header"](**kw, stamp=t["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9),
                                   frame_id="base")
    return t[JS](header=hdr, name=list(names), position=np.asarray(pos, float), velocity=np.empty(0),
                 effort=np.empty(0))


def _raw_joint_bag(path, stamps, names, positions, topic="/js", storage=StoragePlugin.MCAP, ros1=False):
    """JointState messages with arbitrary stamps, names and positions per message (ROS 2, or ROS 1)."""
    names = [names] * len(stamps) if isinstance(names[0], str) else names
    if ros1:
        with Writer1(path) as w:
            c = w.add_connection(topic, JS, typestore=TS1)
            for ns, nm, pos in zip(stamps, names, positions):
                w.write(c, int(ns), TS1.serialize_ros1(_joint_msg(TS1, int(ns), nm, pos), JS))
    else:
        with Writer(path, version=9, storage_plugin=storage) as w:
            c = w.add_connection(topic, JS, typestore=TS2)
            for ns, nm, pos in zip(stamps, names, positions):
                w.write(c, int(ns), TS2.serialize_cdr(_joint_msg(TS2, int(ns), nm, pos), JS))
    return path


# ----------------------------------------------------------------------------------------------
# Round trips


def test_run_bag_round_trip_several_topics_and_byte_identical(tmp_path):
    a = write_run_bag(tmp_path / "1" / "run", STREAMS)
    b = write_run_bag(tmp_path / "2" / "run", dict(reversed(list(STREAMS.items()))))   # dict order irrelevant
    assert sorted(os.listdir(a)) == ["metadata.yaml", "run.mcap"]
    assert _files(a) == _files(b)
    for topic, s in STREAMS.items():
        read = read_joint_states if s.kind == "joint_state" else read_points
        t, x = read(a, topic)
        assert np.array_equal(t, s.stamps_ns / 1e9) and np.array_equal(x, s.data)
    with Reader(a) as r:
        assert {c.topic: c.msgtype for c in r.connections} == {
            "/virtual/joint_states": JS, "/real/joint_states": JS,
            "/virtual/ee": "geometry_msgs/msg/PointStamped", "/real/ee": "geometry_msgs/msg/PointStamped"}
        logged = [(t, TS2.deserialize_cdr(raw, c.msgtype)) for c, t, raw in r.messages()]
    times = [t for t, _ in logged]
    assert times == sorted(times) and len(times) == 2 * 120 + 2 * 75              # merged by stamp
    assert all(t == m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for t, m in logged)
    joints = [m for _, m in logged if hasattr(m, "position")]
    assert {m.header.frame_id for m in joints} == {"base"} and all(m.name == list(bags.DEFAULT_JOINTS) for m in joints)
    assert all(len(m.velocity) == 0 and len(m.effort) == 0 for m in joints)
    assert {m.header.frame_id for _, m in logged if hasattr(m, "point")} == {"world"}


def test_custom_joint_names_reordering_and_bare_mcap(tmp_path):
    names = ("shoulder", "elbow", "wrist")
    q = Q[:, :3]
    path = write_run_bag(tmp_path / "run", {"/js": Stream("joint_state", stamps_ns(120, 100.0), q, names)})
    t, back = read_joint_states(path / "run.mcap", "/js", joint_names=["wrist", "shoulder"])   # bare file
    assert np.array_equal(back, q[:, [2, 0]]) and np.allclose(np.diff(t), 0.01)
    with pytest.raises(ValueError, match=r"joint\(s\) \['j1'\] missing"):
        read_joint_states(path, "/js", joint_names=["wrist", "j1"])


def test_standard_driver_joint_names_are_matched_by_number(tmp_path):
    """A recording of the real arm names its joints joint_1..joint_6 (ROS drivers of six-axis arms),
    in any order: read as j1..j6 by joint number; a scheme that does not number each joint once is
    refused naming what it found."""
    pos = np.arange(12, dtype=float).reshape(2, 6)
    names = ("joint_3", "joint_1", "joint_2", "joint_6", "joint_4", "joint_5")
    path = _raw_joint_bag(tmp_path / "drv", [10, 20], names, pos)
    t, q = read_joint_states(path, "/js", joint_names=("j1", "j2", "j3", "j4", "j5", "j6"))
    np.testing.assert_array_equal(q, pos[:, [1, 2, 0, 4, 5, 3]])
    for other in (("J1", "J2", "J3", "J4", "J5", "J6"), ("axis_1", "axis_2", "axis_3", "axis_4", "axis_5", "axis_6")):
        back = read_joint_states(_raw_joint_bag(tmp_path / other[0], [10, 20], other, pos), "/js",
                                 joint_names=("j1", "j2", "j3", "j4", "j5", "j6"))[1]
        np.testing.assert_array_equal(back, pos)
    twice = _raw_joint_bag(tmp_path / "twice", [10], ("a_1", "b_1", "joint_2", "joint_3", "joint_4", "joint_5"), pos[:1])
    with pytest.raises(ValueError, match=r"joint\(s\) \['j1', .*names \['a_1', 'b_1'.*by joint number"):
        read_joint_states(twice, "/js", joint_names=("j1", "j2", "j3", "j4", "j5", "j6"))
    mixed = _raw_joint_bag(tmp_path / "mixed", [10], ("j1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6"), pos[:1])
    with pytest.raises(ValueError, match="missing from a message"):  # j1 by name, the rest not: no guessing
        read_joint_states(mixed, "/js", joint_names=("j1", "j2", "j3", "j4", "j5", "j6"))


def test_names_vary_per_message_reordered_by_name(tmp_path):
    names = [("a", "b", "c"), ("c", "a", "b"), ("b", "c", "a", "gripper")]
    pos = [[1, 2, 3], [3, 1, 2], [2, 3, 1, 9]]
    path = _raw_joint_bag(tmp_path / "v", [30, 10, 20], names, pos)
    t, q = read_joint_states(path, "/js", joint_names=("a", "b", "c"))
    assert np.array_equal(t, [1e-8, 2e-8, 3e-8]) and np.array_equal(q, [[1, 2, 3]] * 3)   # sorted by stamp
    with pytest.raises(ValueError, match="varying number of joints"):
        read_joint_states(path, "/js")
    same_n = _raw_joint_bag(tmp_path / "w", [1, 2], names[:2], pos[:2])
    with pytest.raises(ValueError, match="names vary between messages; pass joint_names"):
        read_joint_states(same_n, "/js")


def test_ros1_bag_and_sqlite_bag(tmp_path):
    stamps = [T0 + 2 * 10**8, T0, T0 + 10**8]                     # out of order on purpose
    pos = [[2.0, 20.0], [0.0, 0.0], [1.0, 10.0]]
    bag1 = _raw_joint_bag(tmp_path / "run.bag", stamps, ("x", "y"), pos, ros1=True)
    t, q = read_joint_states(bag1, "/js", joint_names=["y", "x"])
    assert np.allclose(t - T0 / 1e9, [0.0, 0.1, 0.2], atol=1e-6) and np.array_equal(q, [[0, 0], [10, 1], [20, 2]])
    db3 = _raw_joint_bag(tmp_path / "sq", stamps, ("x", "y"), pos, storage=StoragePlugin.SQLITE3)
    for p in (db3, db3 / "sq.db3"):
        t2, q2 = read_joint_states(p, "/js")
        assert np.array_equal(t2, t) and np.array_equal(q2, [[0, 0], [1, 10], [2, 20]])


# ----------------------------------------------------------------------------------------------
# Reading errors


def test_missing_and_corrupt_bags(tmp_path):
    with pytest.raises(FileNotFoundError, match="nope: does not exist"):
        read_points(tmp_path / "nope", "/ee")
    (tmp_path / "bad.mcap").write_bytes(b"\x89MCAP0\r\n" + b"\0" * 64)
    (tmp_path / "bad.bag").write_bytes(b"#ROSBAG V2.0\n" + b"\xff" * 64)
    (tmp_path / "bad.txt").write_text("not a bag")
    (tmp_path / "dir").mkdir()
    good = write_run_bag(tmp_path / "good", STREAMS)
    (tmp_path / "trunc.mcap").write_bytes((good / "good.mcap").read_bytes()[:300])
    for name in ("bad.mcap", "bad.bag", "bad.txt", "dir", "trunc.mcap"):
        with pytest.raises(ValueError, match=rf"{name}: (not a readable rosbag|corrupt messages)"):
            read_joint_states(tmp_path / name, "/virtual/joint_states")


def test_wrong_topic_type_and_empty_topic(tmp_path):
    path = write_run_bag(tmp_path / "run", STREAMS)
    with pytest.raises(ValueError, match=r"no topic '/tcp'; topics present: \['/real/ee', '/real/joint_states', "
                                         r"'/virtual/ee', '/virtual/joint_states'\]"):
        read_points(path, "/tcp")
    with pytest.raises(ValueError, match="'/real/ee' carries geometry_msgs/msg/PointStamped, not sensor_msgs/msg/Joi"):
        read_joint_states(path, "/real/ee")
    with pytest.raises(ValueError, match="carries sensor_msgs/msg/JointState, not geometry_msgs/msg/PointStamped"):
        read_points(path, "/real/joint_states")
    empty = _raw_joint_bag(tmp_path / "empty", [], ("a",), [])
    with pytest.raises(ValueError, match="no messages on topic '/js'"):
        read_joint_states(empty, "/js")


def test_non_finite_and_duplicate_stamps(tmp_path):
    nan = _raw_joint_bag(tmp_path / "nan", [1, 2, 3], ("a", "b"), [[0, 0], [np.nan, 0], [0, 0]])
    with pytest.raises(ValueError, match="joint positions are not all finite"):
        read_joint_states(nan, "/js")
    dup = _raw_joint_bag(tmp_path / "dup.bag", [5, 7, 5], ("a", "b"), [[0, 0]] * 3, ros1=True)
    with pytest.raises(ValueError, match=r"1 duplicate header stamp\(s\), first 5 ns"):
        read_joint_states(dup, "/js")
    t = TS2.types
    with Writer(tmp_path / "pts", version=9, storage_plugin=StoragePlugin.MCAP) as w:
        c = w.add_connection("/ee", "geometry_msgs/msg/PointStamped", typestore=TS2)
        for ns, z in ((1, 0.0), (2, np.inf)):
            hdr = t["std_msgs/msg/Header"](stamp=t["builtin_interfaces/msg/Time"](sec=0, nanosec=ns), frame_id="world")
            msg = t["geometry_msgs/msg/PointStamped"](header=hdr, point=t["geometry_msgs/msg/Point"](x=0.0, y=0.0, z=z))
            w.write(c, ns, TS2.serialize_cdr(msg, "geometry_msgs/msg/PointStamped"))
    with pytest.raises(ValueError, match="topic '/ee': points are not all finite"):
        read_points(tmp_path / "pts", "/ee")


# ----------------------------------------------------------------------------------------------
# Writing errors


@pytest.mark.parametrize("stream, message", [
    (Stream("pose", [0, 1], np.zeros((2, 3))), "kind 'pose' is not one of"),
    (Stream("point", [0, 1], np.zeros((2, 2))), r"non-empty \(n, 3\) array"),
    (Stream("point", [0, 1], [[0, 0, 0], [0, np.nan, 0]]), "not all finite"),
    (Stream("point", [0, 1, 2], np.zeros((2, 3))), "3 stamps for 2 samples"),
    (Stream("point", [0.0, 1.0], np.zeros((2, 3))), "integer array"),
    (Stream("point", [], np.zeros((0, 3))), "non-empty"),
    (Stream("point", [1, 1], np.zeros((2, 3))), "not strictly increasing"),
    (Stream("point", [-5, 1], np.zeros((2, 3))), "must not be negative"),
    (Stream("joint_state", [0, 1], np.zeros((2, 5))), r"must be \(n, 6\) for joints"),
    (Stream("joint_state", [0, 1], np.zeros((2, 2)), ("a", "a")), "distinct non-empty strings"),
    (Stream("joint_state", [0, 1], [[0] * 6, [np.inf] * 6]), "joint positions are not all finite"),
])
def test_write_validation_names_the_topic(tmp_path, stream, message):
    with pytest.raises(ValueError, match=rf"topic '/bad': .*{message}"):
        write_run_bag(tmp_path / "x", {"/ok": STREAMS["/real/ee"], "/bad": stream})
    assert not (tmp_path / "x").exists()


def test_write_refuses_existing_path_and_no_streams(tmp_path):
    with pytest.raises(ValueError, match="no streams"):
        write_run_bag(tmp_path / "x", {})
    write_run_bag(tmp_path / "x", {"/ee": STREAMS["/real/ee"]})
    with pytest.raises(FileExistsError, match="exists already"):
        write_run_bag(tmp_path / "x", {"/ee": STREAMS["/real/ee"]})
