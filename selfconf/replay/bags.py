"""Recordings of the Chapter 13 bridge as rosbags: virtual and real robot, several topics per run.

The thesis streams the virtual robot's configuration q from V-Rep to Epson RC+ over TCP/IP, and
RC+ moves the Epson VT6 so that it reproduces it (Sec 13.2.1); the results compare the end-effector
paths of the real and the virtual robot (Sec 13.2.2, Figs 13.8-13.9). Its recordings are not
public. We store one run as one rosbag2 holding every stream of it, e.g. the virtual and the real
joint states (``sensor_msgs/msg/JointState``) and end-effector positions
(``geometry_msgs/msg/PointStamped``), so that :mod:`selfconf.chapters.ch13.analysis` can compare them and a
real recording can take the place of ours (ours: topics, frames and layout).

Writing (:func:`write_run_bag`) follows :mod:`selfconf.chapters.ch12.bags`: MCAP, rosbag2 version 9,
the ROS 2 Humble typestore, little-endian CDR, the header stamp equal to the bag stamp, so the
same streams give byte-identical files. Topics are registered in sorted order and the messages
of all topics are written merged by stamp (ties in topic order), as a recorder would log them.

Reading (:func:`read_joint_states`, :func:`read_points`) goes through ``rosbags.highlevel.AnyReader``
and takes a ROS 2 bag (directory, or a bare .mcap / .db3 file) or a ROS 1 bag (a ``.bag`` file;
its message definitions come from the bag). Messages are ordered by header stamp; times are
returned in seconds, float64 (absolute epoch stamps keep about 0.2 us resolution). Every problem
raises ``FileNotFoundError`` or :class:`~selfconf.artifacts.ArtifactError` (a ``ValueError``) naming
the bag and what is wrong.
"""

from __future__ import annotations

import re
import shutil
import struct
from pathlib import Path
from typing import Callable, NamedTuple, Sequence

import numpy as np
from rosbags.highlevel import AnyReader, AnyReaderError
from rosbags.rosbag1 import ReaderError as Reader1Error
from rosbags.rosbag2 import ReaderError as Reader2Error
from rosbags.rosbag2 import StoragePlugin, Writer

from selfconf.artifacts import ArtifactError
from selfconf.bagio import POINT_MSGTYPE, point_array, typestore

JOINT_MSGTYPE = "sensor_msgs/msg/JointState"
#: Message type, header frame_id and data columns of each stream kind (frames are ours).
KINDS = {"joint_state": (JOINT_MSGTYPE, "base", None), "point": (POINT_MSGTYPE, "world", 3)}
DEFAULT_JOINTS = ("j1", "j2", "j3", "j4", "j5", "j6")
_READ_ERRORS = (AnyReaderError, Reader1Error, Reader2Error, OSError, ValueError, KeyError, TypeError,
                IndexError, EOFError, AssertionError, struct.error, UnicodeDecodeError)


class Stream(NamedTuple):
    """One topic of a run: ``kind`` ("joint_state" or "point"), ``stamps_ns`` (n,) integer ns,
    strictly increasing and non-negative, ``data`` (n, k) rad for joint states (k = len(names),
    default the six ``DEFAULT_JOINTS``) or (n, 3) m for points; ``names`` the joint names."""

    kind: str
    stamps_ns: np.ndarray
    data: np.ndarray
    names: Sequence[str] | None = None


# ----------------------------------------------------------------------------------------------
# Writing


def _check_stream(what: str, s: Stream) -> tuple[str, np.ndarray, np.ndarray, tuple[str, ...]]:
    """(kind, stamps int64 (n,), data float64 (n, k), names) of a valid stream, else ValueError."""
    if s.kind not in KINDS:
        raise ValueError(f"{what}: kind {s.kind!r} is not one of {sorted(KINDS)}")
    stamps = np.asarray(s.stamps_ns)
    if stamps.ndim != 1 or len(stamps) == 0 or not np.issubdtype(stamps.dtype, np.integer):
        raise ValueError(f"{what}: stamps_ns must be a non-empty (n,) integer array, got "
                         f"shape {stamps.shape} dtype {stamps.dtype}")
    stamps = stamps.astype(np.int64)
    if stamps[0] < 0:
        raise ValueError(f"{what}: stamps_ns must not be negative, first is {int(stamps[0])}")
    if np.any(np.diff(stamps) <= 0):
        raise ValueError(f"{what}: stamps_ns are not strictly increasing")
    if s.kind == "point":
        if s.names is not None:
            raise ValueError(f"{what}: names are only for joint_state streams")
        data, names = point_array(s.data, what), ()
    else:
        names = tuple(DEFAULT_JOINTS if s.names is None else s.names)
        if not names or len(set(names)) != len(names) or not all(isinstance(n, str) and n for n in names):
            raise ValueError(f"{what}: joint names must be distinct non-empty strings, got {names}")
        data = np.asarray(s.data, dtype=np.float64)
        if data.ndim != 2 or data.shape[1] != len(names):
            raise ValueError(f"{what}: data must be (n, {len(names)}) for joints {names}, got shape {data.shape}")
        if not np.isfinite(data).all():
            raise ValueError(f"{what}: joint positions are not all finite")
    if len(data) != len(stamps):
        raise ValueError(f"{what}: {len(stamps)} stamps for {len(data)} samples")
    return s.kind, stamps, data, names


def write_run_bag(path, streams: dict[str, Stream]) -> Path:
    """Write the ``streams`` (topic -> :class:`Stream`) of one run as one MCAP rosbag2 directory at
    ``path`` (which must not exist); byte-identical when written twice with the same streams."""
    path = Path(path)
    if path.exists():
        raise FileExistsError(f"run bag {path}: exists already (bags are never overwritten)")
    if not streams:
        raise ValueError(f"run bag {path}: no streams to write")
    checked = {}
    for topic in sorted(streams):
        if not isinstance(topic, str) or not topic:
            raise ValueError(f"run bag {path}: topic names must be non-empty strings, got {topic!r}")
        checked[topic] = _check_stream(f"run bag {path}: topic {topic!r}", Stream(*streams[topic]))
    ts = typestore()
    t = ts.types
    header, time = t["std_msgs/msg/Header"], t["builtin_interfaces/msg/Time"]

    def message(kind: str, ns: int, row: list[float], names: tuple[str, ...]):
        hdr = header(stamp=time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000), frame_id=KINDS[kind][1])
        if kind == "point":
            return t[POINT_MSGTYPE](header=hdr, point=t["geometry_msgs/msg/Point"](x=row[0], y=row[1], z=row[2]))
        return t[JOINT_MSGTYPE](header=hdr, name=list(names), position=np.array(row, dtype=np.float64),
                                velocity=np.empty(0), effort=np.empty(0))

    # All messages merged by stamp, ties in sorted-topic order (a stable sort of the concatenation).
    topics = list(checked)
    which = np.concatenate([np.full(len(checked[tp][1]), i) for i, tp in enumerate(topics)])
    index = np.concatenate([np.arange(len(checked[tp][1])) for tp in topics])
    order = np.argsort(np.concatenate([checked[tp][1] for tp in topics]), kind="stable")
    try:
        with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
            conns = [writer.add_connection(tp, KINDS[checked[tp][0]][0], typestore=ts) for tp in topics]
            for i, k in zip(which[order].tolist(), index[order].tolist()):
                kind, stamps, data, names = checked[topics[i]]
                ns = int(stamps[k])
                msg = message(kind, ns, data[k].tolist(), names)
                writer.write(conns[i], ns, ts.serialize_cdr(msg, KINDS[kind][0], little_endian=True))
    except BaseException:
        shutil.rmtree(path, ignore_errors=True)
        raise
    return path


# ----------------------------------------------------------------------------------------------
# Reading


def _read(path, topic: str, msgtype: str, extract: Callable) -> tuple[np.ndarray, list]:
    """(header stamps ns (n,), [extract(msg)]) of the ``msgtype`` messages on ``topic``, in bag order."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"bag {path}: does not exist")
    try:
        reader = AnyReader([path], default_typestore=typestore())
        reader.open()
    except _READ_ERRORS as err:
        raise ArtifactError(path, f"not a readable rosbag ({type(err).__name__}: {err})") from err
    try:
        conns = [c for c in reader.connections if c.topic == topic]
        if not conns:
            raise ArtifactError(path, f"no topic {topic!r}; topics present: {sorted(reader.topics) or 'none'}")
        wrong = sorted({c.msgtype for c in conns} - {msgtype})
        if wrong:
            raise ArtifactError(path, f"topic {topic!r} carries {', '.join(wrong)}, not {msgtype}")
        stamps, values = [], []
        try:
            for conn, _, raw in reader.messages(connections=conns):
                msg = reader.deserialize(raw, conn.msgtype)
                stamps.append(msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec)
                values.append(extract(msg))
        except _READ_ERRORS as err:
            raise ArtifactError(path, f"corrupt messages on {topic!r} ({type(err).__name__}: {err})") from err
    finally:
        reader.close()
    if not stamps:
        raise ArtifactError(path, f"no messages on topic {topic!r}")
    return np.asarray(stamps, dtype=np.int64), values


def _ordered(path, topic: str, stamps: np.ndarray, x: np.ndarray, what: str) -> tuple[np.ndarray, np.ndarray]:
    """Sort by stamp; ValueError on repeated stamps or non-finite values. Returns (t_s, x)."""
    order = np.argsort(stamps, kind="stable")
    stamps, x = stamps[order], x[order]
    dup = np.flatnonzero(np.diff(stamps) == 0)
    if dup.size:
        raise ArtifactError(path, f"topic {topic!r}: {dup.size} duplicate header stamp(s), first "
                         f"{int(stamps[dup[0]])} ns")
    if not np.isfinite(x).all():
        raise ArtifactError(path, f"topic {topic!r}: {what} are not all finite")
    return stamps / 1e9, x


def _joint_number(name: str) -> int | None:
    """The joint number a name ends with (``j3``, ``J3``, ``joint_3``, ``joint3``, ``axis_3``, ``A3``
    -> 3), else None."""
    m = re.search(r"(?:^|[^0-9])([1-9][0-9]*)$", name)
    return int(m.group(1)) if m else None


def _columns(names: tuple[str, ...], want: list[str]) -> list[int] | None:
    """Column of each wanted joint in a message's ``names``: by name, else (every wanted joint
    missing by name) by joint number, when the message names each number once."""
    if all(j in names for j in want):
        return [names.index(j) for j in want]
    numbers = [_joint_number(n) for n in names]
    wanted = [_joint_number(j) for j in want]
    if None in wanted or None in numbers or len(set(numbers)) != len(numbers) or not set(wanted) <= set(numbers):
        return None
    if any(j in names for j in want):  # some by name, some not: a different robot, not a naming scheme
        return None
    return [numbers.index(k) for k in wanted]


def read_joint_states(path, topic: str, joint_names: Sequence[str] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(t_s (n,), q (n, k)) of the ``sensor_msgs/JointState`` messages on ``topic`` of a ROS 2 or
    ROS 1 bag, sorted by header stamp. With ``joint_names`` the columns are those joints, found by
    each message's ``name`` field; a recording that names its joints by another scheme with the same
    numbers (``joint_1``..``joint_6``, what ROS drivers of six-axis arms publish, ``J1``, ``axis_1``,
    ``A1`` for ``j1``..``j6``) is matched by joint number. ValueError if a joint is not found.
    Without ``joint_names``, the positions as stored, which then must have the same number and names
    of joints in every message."""
    t, msgs = _read(path, topic, JOINT_MSGTYPE, lambda m: (tuple(m.name), np.asarray(m.position, np.float64)))
    if joint_names is not None:
        want = list(joint_names)
        rows = []
        for names, pos in msgs:
            cols = _columns(names, want)
            if cols is None:
                missing = [j for j in want if j not in names]
                raise ArtifactError(path, f"topic {topic!r}: joint(s) {missing} missing from a message "
                                 f"with names {list(names)} (matched by name, or by joint number when every "
                                 "name ends in a distinct one: joint_1, J1, axis_1)")
            if len(pos) != len(names):
                raise ArtifactError(path, f"topic {topic!r}: {len(pos)} positions for {len(names)} names")
            rows.append(pos[cols])
        q = np.array(rows).reshape(len(rows), len(want))
    else:
        if len({len(pos) for _, pos in msgs}) > 1:
            raise ArtifactError(path, f"topic {topic!r}: varying number of joints "
                             f"{sorted({len(pos) for _, pos in msgs})}")
        if len({names for names, _ in msgs}) > 1:
            raise ArtifactError(path, f"topic {topic!r}: joint names vary between messages; pass joint_names")
        q = np.array([pos for _, pos in msgs]).reshape(len(msgs), -1)
    return _ordered(path, topic, t, q, "joint positions")


def read_points(path, topic: str) -> tuple[np.ndarray, np.ndarray]:
    """(t_s (n,), p (n, 3)) of the ``geometry_msgs/PointStamped`` messages on ``topic`` of a ROS 2
    or ROS 1 bag, sorted by header stamp (frames are not checked)."""
    t, p = _read(path, topic, POINT_MSGTYPE, lambda m: (m.point.x, m.point.y, m.point.z))
    return _ordered(path, topic, t, np.asarray(p, dtype=np.float64).reshape(-1, 3), "points")
