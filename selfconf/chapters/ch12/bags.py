"""The operator references of Chapter 12 as ROS 2 bags (Secs 12.3, 12.5.1).

The thesis ran its controllers in ROS and received p* from the arm tracker on a ROS topic
(Sec 12.5.1); its recordings are not public. We store every trajectory, generated
(:mod:`selfconf.chapters.ch12.operator`) or recorded, as one rosbag2 so that real tracker recordings can
replace ours: one bag per trajectory, ``geometry_msgs/msg/PointStamped`` on ``cfg.topic``,
``header.frame_id = cfg.frame_id`` (the robot frame O-xyz), sample k stamped
``t0 + k / rate_hz`` in both the header and the bag (ours).

Storage (ours): MCAP, rosbag2 version 9, through the ``rosbags`` library (no ROS install needed;
ROS 2 Humble reads it with ``rosbag2_storage_mcap``, later distributions by default). Writing the
same points twice gives byte-identical files, metadata.yaml included, as DVC needs: the MCAP writer
records no wall-clock time (its only varying field is the rosbags version, pinned), and we
serialise little-endian explicitly. The sqlite3 plugin is as repeatable on one machine, but the
.db3 bytes carry the system SQLite library's version and page layout, and it writes about ten
times slower (0.15 s against 0.016 s per 900 messages here).

Reading (:func:`read_bag`) takes either storage, sorts the messages by header stamp and resamples
them by linear interpolation onto a uniform 1/rate_hz grid from the first stamp (a tracker may
publish at another rate or with jitter; ours). Every problem raises ``FileNotFoundError`` or
:class:`~selfconf.artifacts.ArtifactError` (a ``ValueError``) naming the bag and what is wrong.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Sequence

import numpy as np
from rosbags.rosbag2 import Reader, ReaderError, StoragePlugin, Writer

from selfconf.artifacts import ArtifactError
from selfconf.bagio import POINT_MSGTYPE, point_array, stamps_ns, typestore
from selfconf.config import OperatorCfg

MSGTYPE = POINT_MSGTYPE  #: the operator bags' message type
#: Bag files other than directories that :func:`read_set` takes (raw storage files).
STORAGE_SUFFIXES = (".mcap", ".db3")


# ----------------------------------------------------------------------------------------------
# Writing


def write_bag(path, points, cfg: OperatorCfg, t0_ns: int = 0) -> Path:
    """Write ``points`` (n, 3), m, as one MCAP rosbag2 directory at ``path`` (which must not exist):
    n PointStamped messages on ``cfg.topic`` at ``t0_ns + k / cfg.rate_hz``. Returns ``path``."""
    path = Path(path)
    p = point_array(points, f"operator bag {path}")
    if path.exists():
        raise FileExistsError(f"operator bag {path}: exists already (bags are never overwritten)")
    ts = typestore()
    msg_cls, header_cls = ts.types[MSGTYPE], ts.types["std_msgs/msg/Header"]
    time_cls, point_cls = ts.types["builtin_interfaces/msg/Time"], ts.types["geometry_msgs/msg/Point"]
    stamps = stamps_ns(len(p), cfg.rate_hz, t0_ns)
    if stamps[0] < 0:
        raise ValueError(f"operator bag {path}: t0_ns must not be negative, got {t0_ns}")
    try:
        with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
            conn = writer.add_connection(cfg.topic, MSGTYPE, typestore=ts)
            for ns, (x, y, z) in zip(stamps.tolist(), p.tolist()):
                stamp = time_cls(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)
                msg = msg_cls(header=header_cls(stamp=stamp, frame_id=cfg.frame_id), point=point_cls(x=x, y=y, z=z))
                writer.write(conn, ns, ts.serialize_cdr(msg, MSGTYPE, little_endian=True))
    except BaseException:
        shutil.rmtree(path, ignore_errors=True)
        raise
    return path


def write_set(directory, trajectories: Sequence[np.ndarray], cfg: OperatorCfg, prefix: str) -> list[Path]:
    """Write each trajectory k as the bag ``<directory>/<prefix>_<k:04d>/`` (t0 = 0); returns the
    bag paths. The directory is created if needed; existing bags are not overwritten."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    return [write_bag(directory / f"{prefix}_{k:04d}", t, cfg) for k, t in enumerate(trajectories)]


# ----------------------------------------------------------------------------------------------
# Reading


def _messages(path: Path, cfg: OperatorCfg) -> tuple[np.ndarray, np.ndarray, set[str]]:
    """(stamps ns (n,), points (n, 3), frame ids) of the topic's messages, in bag order."""
    ts = typestore()
    try:
        reader = Reader(path)
        reader.open()
    except (ReaderError, FileNotFoundError, OSError, ValueError, KeyError, TypeError, IndexError, EOFError) as err:
        raise ArtifactError(path, f"not a readable rosbag2 ({type(err).__name__}: {err})") from err
    try:
        conns = [c for c in reader.connections if c.topic == cfg.topic]
        if not conns:
            raise ArtifactError(path, f"no topic {cfg.topic!r}; topics present: "
                             f"{sorted(reader.topics) or 'none'}")
        wrong = sorted({c.msgtype for c in conns} - {MSGTYPE})
        if wrong:
            raise ArtifactError(path, f"topic {cfg.topic!r} carries {', '.join(wrong)}, not {MSGTYPE}")
        stamps, xyz, frames = [], [], set()
        try:
            for _, _, raw in reader.messages(connections=conns):
                msg = ts.deserialize_cdr(raw, MSGTYPE)
                stamps.append(msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec)
                xyz.append((msg.point.x, msg.point.y, msg.point.z))
                frames.add(msg.header.frame_id)
        except (ReaderError, OSError, ValueError, KeyError, TypeError, IndexError, EOFError) as err:
            raise ArtifactError(path, f"corrupt messages ({type(err).__name__}: {err})") from err
    finally:
        reader.close()
    return np.asarray(stamps, dtype=np.int64), np.asarray(xyz, dtype=np.float64).reshape(-1, 3), frames


def resample(stamps, points, rate_hz: float) -> np.ndarray:
    """``points`` at increasing ``stamps`` (ns) -> (m, 3) on the grid t0 + j / rate_hz (t0 the
    first stamp) up to the last stamp, by linear interpolation; exact where stamps lie on the grid."""
    stamps = np.asarray(stamps, dtype=np.int64)
    rel = stamps - stamps[0]
    step = 1e9 / rate_hz
    grid = np.round(np.arange(int(np.floor(rel[-1] / step + 1e-9)) + 1) * step).astype(np.int64)
    if len(grid) == len(rel) and np.array_equal(grid, rel):
        return np.array(points, dtype=np.float64)
    x = rel.astype(np.float64)
    return np.stack([np.interp(grid.astype(np.float64), x, points[:, i]) for i in range(3)], axis=1)


def read_bag(path, cfg: OperatorCfg) -> np.ndarray:
    """One operator trajectory (n, 3), m, from a rosbag2 (directory or raw .mcap/.db3 file): the
    PointStamped messages of ``cfg.topic`` in ``cfg.frame_id``, sorted by header stamp and
    resampled onto a uniform 1/cfg.rate_hz grid from the first stamp (:func:`resample`)."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"operator bag {path}: does not exist")
    stamps, points, frames = _messages(path, cfg)
    if len(stamps) < 2:
        raise ArtifactError(path, f"{len(stamps)} message(s) on {cfg.topic!r}, need at least 2")
    if frames != {cfg.frame_id}:
        raise ArtifactError(path, f"header.frame_id {sorted(frames)}, expected {cfg.frame_id!r}")
    order = np.argsort(stamps, kind="stable")
    stamps, points = stamps[order], points[order]
    dup = np.flatnonzero(np.diff(stamps) <= 0)
    if dup.size:
        raise ArtifactError(path, f"header stamps not strictly increasing: {dup.size} repeated "
                         f"stamp(s), first {int(stamps[dup[0]])} ns")
    if not np.isfinite(points).all():
        raise ArtifactError(path, f"points are not all finite")
    return resample(stamps, points, cfg.rate_hz)


def bag_paths(directory) -> list[Path]:
    """The bags of a set: every subdirectory and every .mcap/.db3 file directly under
    ``directory``, in sorted name order (other files, e.g. .gitignore, are skipped)."""
    directory = Path(directory)
    if not directory.is_dir():
        raise FileNotFoundError(f"operator set {directory}: no such directory")
    bags = sorted((p for p in directory.iterdir() if p.is_dir() or p.suffix in STORAGE_SUFFIXES),
                  key=lambda p: p.name)
    if not bags:
        raise FileNotFoundError(f"operator set {directory}: no rosbag2 bags in it")
    return bags


def read_set(directory, cfg: OperatorCfg) -> list[np.ndarray]:
    """Every bag of ``directory`` (:func:`bag_paths`) read by :func:`read_bag`."""
    return [read_bag(p, cfg) for p in bag_paths(directory)]
