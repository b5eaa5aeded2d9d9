"""Operator trajectories as ROS 2 bags (selfconf.chapters.ch12.bags, Secs 12.3 and 12.5.1)."""

from __future__ import annotations

import os

import numpy as np
import pytest
from rosbags.rosbag2 import Reader, StoragePlugin, Writer

from conftest import repo_params
from selfconf.bagio import typestore
from selfconf.chapters.ch12 import bags
from selfconf.chapters.ch12 import operator as op

P = repo_params()

CFG = P.ch12.operator
TS = typestore()


@pytest.fixture(scope="module")
def trajectory():
    return op.generate_trajectory(CFG, P.ch12.scene, 300, op.set_rng(CFG, 1, 0))


def _raw_bag(path, stamps_ns, points, *, topic=CFG.topic, frame_id=CFG.frame_id, bag_ns=None,
             storage=StoragePlugin.MCAP):
    """A PointStamped bag with arbitrary header stamps (and bag times, default the same)."""
    cls, hdr = TS.types[bags.MSGTYPE], TS.types["std_msgs/msg/Header"]
    tm, pt = TS.types["builtin_interfaces/msg/Time"], TS.types["geometry_msgs/msg/Point"]
    bag_ns = stamps_ns if bag_ns is None else bag_ns
    with Writer(path, version=9, storage_plugin=storage) as w:
        c = w.add_connection(topic, bags.MSGTYPE, typestore=TS)
        for ns, when, (x, y, z) in zip(stamps_ns, bag_ns, np.asarray(points, float).tolist()):
            msg = cls(header=hdr(stamp=tm(sec=int(ns) // 10**9, nanosec=int(ns) % 10**9), frame_id=frame_id),
                      point=pt(x=x, y=y, z=z))
            w.write(c, int(when), TS.serialize_cdr(msg, bags.MSGTYPE))
    return path


def _files(path):
    return {p: (path / p).read_bytes() for p in sorted(os.listdir(path))}


# ----------------------------------------------------------------------------------------------
# Round trips


def test_round_trip_exact_with_stamps(tmp_path, trajectory):
    t0 = 1_700_000_000_123_456_789
    path = bags.write_bag(tmp_path / "one", trajectory, CFG, t0_ns=t0)
    assert sorted(os.listdir(path)) == ["metadata.yaml", "one.mcap"]      # MCAP storage
    back = bags.read_bag(path, CFG)
    assert back.dtype == np.float64 and np.array_equal(back, trajectory)
    with Reader(path) as r:
        (conn,) = r.connections
        assert (conn.topic, conn.msgtype) == (CFG.topic, "geometry_msgs/msg/PointStamped")
        msgs = [(t, TS.deserialize_cdr(raw, conn.msgtype)) for _, t, raw in r.messages()]
    expected = t0 + np.arange(len(trajectory)) * 50_000_000
    assert [t for t, _ in msgs] == expected.tolist()
    assert [m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for _, m in msgs] == expected.tolist()
    assert {m.header.frame_id for _, m in msgs} == {CFG.frame_id}


def test_write_is_byte_identical(tmp_path, trajectory):
    a = bags.write_bag(tmp_path / "a" / "bag", trajectory, CFG)
    b = bags.write_bag(tmp_path / "b" / "bag", trajectory, CFG)
    fa, fb = _files(a), _files(b)
    assert set(fa) == {"metadata.yaml", "bag.mcap"} and fa == fb


def test_set_round_trip_and_order(tmp_path, trajectory):
    trajs = [trajectory, trajectory[:150] + 0.01, trajectory[::2]]
    paths = bags.write_set(tmp_path / "set", trajs, CFG, prefix="test")
    assert [p.name for p in paths] == ["test_0000", "test_0001", "test_0002"]
    (tmp_path / "set" / ".gitignore").write_text("/test_0000\n")        # non-bag files are skipped
    back = bags.read_set(tmp_path / "set", CFG)
    assert len(back) == 3 and all(np.array_equal(x, y) for x, y in zip(back, trajs))
    with pytest.raises(FileExistsError, match="exists already"):
        bags.write_set(tmp_path / "set", trajs[:1], CFG, prefix="test")


def test_reads_sqlite3_bags(tmp_path, trajectory):
    """A real tracker recording may use Humble's default storage."""
    path = _raw_bag(tmp_path / "db", bags.stamps_ns(len(trajectory), 20.0), trajectory, storage=StoragePlugin.SQLITE3)
    assert np.array_equal(bags.read_bag(path, CFG), trajectory)


# ----------------------------------------------------------------------------------------------
# Resampling


def test_resample_from_100_hz(tmp_path):
    cfg100 = CFG.model_copy(update={"rate_hz": 100.0})
    t = np.arange(1001) / 100.0
    pts = np.stack([np.sin(2 * np.pi * 0.3 * t), np.cos(2 * np.pi * 0.2 * t), 0.1 * t], axis=1)
    path = bags.write_bag(tmp_path / "hf", pts, cfg100, t0_ns=5 * 10**9)
    back = bags.read_bag(path, CFG)
    tg = np.arange(201) / 20.0
    assert back.shape == (201, 3)
    expect = np.stack([np.sin(2 * np.pi * 0.3 * tg), np.cos(2 * np.pi * 0.2 * tg), 0.1 * tg], axis=1)
    assert np.abs(back - expect).max() < 1e-9


def test_resample_jitter_and_disorder(tmp_path):
    rng = np.random.default_rng(1)
    stamps = np.sort(rng.uniform(0, 10e9, 300)).astype(np.int64) + 3 * 10**9
    stamps[0], stamps[-1] = 3 * 10**9, 13 * 10**9 + 20_000_000             # 10.02 s: 201 grid points
    rel = (stamps - stamps[0]) / 1e9
    pts = np.stack([0.2 * rel - 0.5, 0.4 - 0.03 * rel, np.full_like(rel, 0.1)], axis=1)  # linear: exact
    perm = rng.permutation(len(stamps))                                      # bag order shuffled
    path = _raw_bag(tmp_path / "jit", stamps[perm], pts[perm], bag_ns=np.sort(stamps))
    back = bags.read_bag(path, CFG)
    tg = np.arange(201) / 20.0
    assert back.shape == (201, 3)
    assert np.abs(back - np.stack([0.2 * tg - 0.5, 0.4 - 0.03 * tg, np.full_like(tg, 0.1)], axis=1)).max() < 1e-9


# ----------------------------------------------------------------------------------------------
# Errors


def test_missing_and_unreadable(tmp_path, trajectory):
    with pytest.raises(FileNotFoundError, match="does not exist"):
        bags.read_bag(tmp_path / "nope", CFG)
    (tmp_path / "notes.txt").write_text("hello")
    (tmp_path / "empty").mkdir()
    good = bags.write_bag(tmp_path / "good", trajectory, CFG)
    cut = tmp_path / "cut"
    cut.mkdir()
    (cut / "metadata.yaml").write_bytes((good / "metadata.yaml").read_bytes().replace(b"good.mcap", b"cut.mcap"))
    raw = (good / "good.mcap").read_bytes()
    (cut / "cut.mcap").write_bytes(raw[: len(raw) // 2])
    (tmp_path / "junk.mcap").write_bytes(b"\x89MCAP0\r\n" + bytes(range(256)))
    for name in ("notes.txt", "empty", "cut", "junk.mcap"):
        with pytest.raises(ValueError, match=f"{name}: not a readable rosbag2"):
            bags.read_bag(tmp_path / name, CFG)


def test_topic_type_count_stamp_frame_errors(tmp_path, trajectory):
    ns = bags.stamps_ns(5, 20.0)
    other = _raw_bag(tmp_path / "other", ns, trajectory[:5], topic="/elsewhere")
    with pytest.raises(ValueError, match=r"other: no topic '/arm_tracker/hand'; topics present: \['/elsewhere'\]"):
        bags.read_bag(other, CFG)

    wrong = tmp_path / "wrong"
    s = TS.types["std_msgs/msg/String"]
    with Writer(wrong, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        c = w.add_connection(CFG.topic, "std_msgs/msg/String", typestore=TS)
        w.write(c, 0, TS.serialize_cdr(s(data="hi"), "std_msgs/msg/String"))
    with pytest.raises(ValueError, match="wrong: topic '/arm_tracker/hand' carries std_msgs/msg/String"):
        bags.read_bag(wrong, CFG)

    one = _raw_bag(tmp_path / "one", ns[:1], trajectory[:1])
    with pytest.raises(ValueError, match="one: 1 message"):
        bags.read_bag(one, CFG)

    dup = _raw_bag(tmp_path / "dup", np.array([0, 50, 50, 100]) * 10**6, trajectory[:4])
    with pytest.raises(ValueError, match="dup: header stamps not strictly increasing"):
        bags.read_bag(dup, CFG)

    frame = _raw_bag(tmp_path / "frame", ns, trajectory[:5], frame_id="world")
    with pytest.raises(ValueError, match=r"frame: header.frame_id \['world'\], expected 'base'"):
        bags.read_bag(frame, CFG)


def test_write_errors(tmp_path, trajectory):
    bags.write_bag(tmp_path / "b", trajectory, CFG)
    with pytest.raises(FileExistsError, match="b: exists already"):
        bags.write_bag(tmp_path / "b", trajectory, CFG)
    with pytest.raises(ValueError, match=r"shape \(10, 2\)"):
        bags.write_bag(tmp_path / "c", np.zeros((10, 2)), CFG)
    with pytest.raises(ValueError, match="finite"):
        bags.write_bag(tmp_path / "d", np.full((3, 3), np.nan), CFG)
    assert not (tmp_path / "c").exists() and not (tmp_path / "d").exists()


def test_read_set_errors(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such directory"):
        bags.read_set(tmp_path / "none", CFG)
    (tmp_path / "set").mkdir()
    (tmp_path / "set" / "readme.txt").write_text("no bags here")
    with pytest.raises(FileNotFoundError, match="no rosbag2 bags"):
        bags.read_set(tmp_path / "set", CFG)
