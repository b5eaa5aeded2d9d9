"""ROS 2 bag basics that Chapters 12 (operator recordings) and 13 (replay runs) share: the message
type store, the stamps of a uniform clock and the check of a point series. Reading and writing
bags of each kind stays with its chapter (:mod:`selfconf.chapters.ch12.bags`, :mod:`selfconf.replay.bags`)."""

from __future__ import annotations

import functools

import numpy as np
from rosbags.typesys import Stores, get_typestore

POINT_MSGTYPE = "geometry_msgs/msg/PointStamped"


@functools.lru_cache(maxsize=1)
def typestore():
    """The ROS 2 (Humble) message types every bag here is written with."""
    return get_typestore(Stores.ROS2_HUMBLE)


def stamps_ns(n: int, rate_hz: float, t0_ns: int = 0) -> np.ndarray:
    """Stamps (n,) int64 ns of a uniform 1/rate_hz grid from t0_ns: t0 + round(k 1e9 / rate)."""
    return int(t0_ns) + np.round(np.arange(int(n)) * (1e9 / rate_hz)).astype(np.int64)


def point_array(points, what: str) -> np.ndarray:
    """``points`` as a float64 (n, 3) array; a clear error naming ``what`` if it is empty, of
    another shape or not finite."""
    p = np.asarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) == 0:
        raise ValueError(f"{what}: points must be a non-empty (n, 3) array, got shape {p.shape}")
    if not np.isfinite(p).all():
        raise ValueError(f"{what}: points are not all finite")
    return p
