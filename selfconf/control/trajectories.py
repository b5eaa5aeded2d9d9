"""Joint-space reference trajectories of thesis Sec 2.4.1 (Eqs 2.20-2.30).

All functions are pure and vectorised over the time array ``t``. Time is measured from the
initial instant, i.e. ``t_i = 0`` in (2.20)-(2.30), and is in seconds. Positions may be in any
angular unit (rad or deg); velocities and accelerations come out in the same unit per s and per
s^2. Every function returns the triple ``(q, qd, qdd)`` with the shape of ``t`` (or
``(len(t), n)`` for :func:`tvp_sequence`).

Outside the motion interval ``[0, t_f]`` the trajectories are continued as follows:

* before ``t = 0`` the trajectory rests at the initial position (velocity and acceleration zero;
  for the polynomials with a non-zero initial velocity it is extended at constant velocity
  ``qd_i`` so that position and velocity stay consistent);
* after ``t = t_f`` it holds the final position (extended at constant velocity ``qd_f`` when
  ``qd_f != 0``), with zero acceleration.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "cubic",
    "quintic",
    "tvp",
    "tvp_timing",
    "tvp_sequence",
    "max_acceleration_tvp",
    "tvp_timing_from_samples",
    "cubic_coefficients",
    "quintic_coefficients",
]


# --------------------------------------------------------------------------------------------
# Polynomials (2.20)-(2.25)
# --------------------------------------------------------------------------------------------
def cubic_coefficients(q_i: float, q_f: float, t_f: float, qd_i: float = 0.0, qd_f: float = 0.0) -> np.ndarray:
    """Coefficients ``[a0, a1, a2, a3]`` of the cubic (2.22) meeting the boundary conditions (2.23).

    Closed-form solution of ``q(0) = q_i, qd(0) = qd_i, q(t_f) = q_f, qd(t_f) = qd_f``::

        a0 = q_i,  a1 = qd_i,
        a2 = (3 (q_f - q_i) - (2 qd_i + qd_f) t_f) / t_f^2,
        a3 = (-2 (q_f - q_i) + (qd_i + qd_f) t_f) / t_f^3.
    """
    _check_tf(t_f)
    h = q_f - q_i
    return np.array([
        q_i,
        qd_i,
        (3.0 * h - (2.0 * qd_i + qd_f) * t_f) / t_f**2,
        (-2.0 * h + (qd_i + qd_f) * t_f) / t_f**3,
    ], dtype=float)


def quintic_coefficients(q_i: float, q_f: float, t_f: float, qd_i: float = 0.0, qd_f: float = 0.0,
                         qdd_i: float = 0.0, qdd_f: float = 0.0) -> np.ndarray:
    """Coefficients ``[a0..a5]`` of the quintic (2.24) meeting the boundary conditions (2.25).

    With ``h = q_f - q_i`` and ``T = t_f``::

        a0 = q_i,  a1 = qd_i,  a2 = qdd_i / 2,
        a3 = (20 h - (8 qd_f + 12 qd_i) T - (3 qdd_i - qdd_f) T^2) / (2 T^3),
        a4 = (-30 h + (14 qd_f + 16 qd_i) T + (3 qdd_i - 2 qdd_f) T^2) / (2 T^4),
        a5 = (12 h - 6 (qd_f + qd_i) T + (qdd_f - qdd_i) T^2) / (2 T^5).
    """
    _check_tf(t_f)
    h, T = q_f - q_i, t_f
    return np.array([
        q_i,
        qd_i,
        qdd_i / 2.0,
        (20.0 * h - (8.0 * qd_f + 12.0 * qd_i) * T - (3.0 * qdd_i - qdd_f) * T**2) / (2.0 * T**3),
        (-30.0 * h + (14.0 * qd_f + 16.0 * qd_i) * T + (3.0 * qdd_i - 2.0 * qdd_f) * T**2) / (2.0 * T**4),
        (12.0 * h - 6.0 * (qd_f + qd_i) * T + (qdd_f - qdd_i) * T**2) / (2.0 * T**5),
    ], dtype=float)


def _poly_eval(a: np.ndarray, t_f: float, t, q_i: float, q_f: float, qd_i: float, qd_f: float):
    """Evaluate the polynomial (2.20) with coefficients ``a`` and its two derivatives on ``t``,
    continued outside ``[0, t_f]`` at constant velocity (the end velocity, normally zero)."""
    t = np.asarray(t, dtype=float)
    tau = np.clip(t, 0.0, t_f)
    j = np.arange(len(a), dtype=float)
    q = np.polynomial.polynomial.polyval(tau, a)
    da = a[1:] * j[1:]
    dda = da[1:] * j[1:-1]
    qd = np.polynomial.polynomial.polyval(tau, da)
    qdd = np.polynomial.polynomial.polyval(tau, dda)
    before, after = t < 0.0, t > t_f
    q = np.where(before, q_i + qd_i * t, np.where(after, q_f + qd_f * (t - t_f), q))
    qd = np.where(before, qd_i, np.where(after, qd_f, qd))
    qdd = np.where(before | after, 0.0, qdd)
    return q, qd, qdd


def cubic(q_i: float, q_f: float, t_f: float, t, qd_i: float = 0.0, qd_f: float = 0.0):
    """Cubic point-to-point trajectory, Eq. (2.22), with boundary conditions (2.23).

    ``q(t) = a0 + a1 t + a2 t^2 + a3 t^3`` on ``0 <= t <= t_f`` (``t_i = 0``), coefficients from
    :func:`cubic_coefficients`. The velocity profile is quadratic, the minimum-energy profile of
    (2.21); the acceleration is linear and in general jumps at the boundaries (Fig 2.9: for
    0 -> 30 deg in 1 s it is +-180 deg/s^2 at the ends).

    Parameters: ``q_i, q_f`` positions, ``t_f > 0`` duration [s], ``t`` times [s] (array or
    scalar), ``qd_i, qd_f`` boundary velocities. Returns ``(q, qd, qdd)`` shaped like ``t``.
    """
    a = cubic_coefficients(q_i, q_f, t_f, qd_i, qd_f)
    return _poly_eval(a, t_f, t, q_i, q_f, qd_i, qd_f)


def quintic(q_i: float, q_f: float, t_f: float, t, qd_i: float = 0.0, qd_f: float = 0.0,
            qdd_i: float = 0.0, qdd_f: float = 0.0):
    """Quintic point-to-point trajectory, Eq. (2.24), with boundary conditions (2.25).

    Imposes positions, velocities and accelerations at ``t = 0`` and ``t = t_f``, so the
    acceleration profile is continuous (Fig 2.10). Coefficients from :func:`quintic_coefficients`.
    Returns ``(q, qd, qdd)`` shaped like ``t``.
    """
    a = quintic_coefficients(q_i, q_f, t_f, qd_i, qd_f, qdd_i, qdd_f)
    return _poly_eval(a, t_f, t, q_i, q_f, qd_i, qd_f)


# --------------------------------------------------------------------------------------------
# Trapezoidal velocity profile (2.26)-(2.30)
# --------------------------------------------------------------------------------------------
def _check_tf(t_f: float) -> None:
    if not (np.isfinite(t_f) and t_f > 0):
        raise ValueError(f"t_f must be a positive duration in seconds (got {t_f!r})")


def _check_cruise_bound(q_i: float, q_f: float, t_f: float, qd_c: float) -> None:
    """Raise ``ValueError`` unless ``|q_f - q_i| / t_f < |qd_c| <= 2 |q_f - q_i| / t_f`` (2.27)."""
    span = abs(q_f - q_i)
    lo, hi = span / t_f, 2.0 * span / t_f
    if not (lo < abs(qd_c) <= hi):
        raise ValueError(
            f"cruise velocity |qd_c| = {abs(qd_c):g} violates the bound (2.27) "
            f"|q_f - q_i|/t_f < |qd_c| <= 2|q_f - q_i|/t_f: allowed interval ({lo:g}, {hi:g}] "
            f"for |q_f - q_i| = {span:g} and t_f = {t_f:g} s"
        )


def tvp_timing(q_i: float, q_f: float, t_f: float, qd_c: float) -> tuple[float, float]:
    """Blend time ``t_c`` (2.28) and acceleration ``qdd_c`` (2.29) of a TVP with cruise velocity ``qd_c``.

    ``qd_c`` is used with the sign of the displacement (only its magnitude is read), so that
    (2.28)-(2.29) hold for negative displacements as well::

        t_c   = (q_i - q_f + qd_c t_f) / qd_c            (2.28)
        qdd_c = qd_c^2 / (q_i - q_f + qd_c t_f)          (2.29)

    The returned ``qdd_c`` carries the sign of the displacement (it is the acceleration of the
    first arc). Raises ``ValueError`` if ``qd_c`` violates (2.27) (which also covers a zero
    displacement, for which the interval of (2.27) is empty).
    """
    _check_tf(t_f)
    _check_cruise_bound(q_i, q_f, t_f, qd_c)
    qd = np.copysign(abs(qd_c), q_f - q_i)
    den = q_i - q_f + qd * t_f
    return float(den / qd), float(qd * qd / den)


def _tvp_eval(tau, T, q_i, dq, qd_c, t_c, qdd_c):
    """Evaluate (2.26) on local times ``tau`` (broadcasting arrays), resting outside ``[0, T]``.

    ``qd_c`` and ``qdd_c`` are signed (sign of ``dq``); ``t_c`` is the blend time.
    """
    q_f = q_i + dq
    tau_c = np.clip(tau, 0.0, T)
    rem = T - tau_c
    arc1 = tau_c <= t_c
    arc2 = tau_c > T - t_c
    q = np.where(arc1, q_i + 0.5 * qdd_c * tau_c**2,
                 np.where(arc2, q_f - 0.5 * qdd_c * rem**2, q_i + qd_c * (tau_c - 0.5 * t_c)))
    qd = np.where(arc1, qdd_c * tau_c, np.where(arc2, qdd_c * rem, qd_c))
    qdd = np.where(arc1, qdd_c, np.where(arc2, -qdd_c, 0.0))
    outside = (tau < 0.0) | (tau > T)
    qd = np.where(outside, 0.0, qd)
    qdd = np.where(outside, 0.0, qdd)
    return q, qd, qdd


def tvp(q_i: float, q_f: float, t_f: float, t, qd_c: float | None = None, qdd_c: float | None = None):
    """Trapezoidal velocity profile, Eq. (2.26): parabolic blend, linear cruise, parabolic blend.

    Give exactly one of

    * ``qd_c`` -- cruise velocity; must satisfy (2.27)
      ``|q_f - q_i|/t_f < |qd_c| <= 2|q_f - q_i|/t_f``; then ``t_c`` by (2.28), ``qdd_c`` by (2.29);
    * ``qdd_c`` -- blend acceleration; must satisfy (2.30) ``|qdd_c| >= 4|q_f - q_i|/t_f^2``; then
      ``t_c = t_f/2 - sqrt((qdd_c t_f^2 - 4|q_f - q_i|)/qdd_c)/2`` (root of (2.29) with
      ``qd_c = qdd_c t_c``) and ``qd_c = qdd_c t_c``.

    Only the magnitudes of ``qd_c``/``qdd_c`` are read: their signs follow the displacement, so a
    negative displacement gives the mirrored profile. With ``|qd_c| = 2|q_f - q_i|/t_f`` (or the
    equality in (2.30)) the cruise phase vanishes (triangular velocity). A zero displacement
    gives the constant ``q_i`` (the bounds are then not checked). A violated bound raises
    ``ValueError`` naming the bound, the value and the allowed interval.

    Returns ``(q, qd, qdd)`` shaped like ``t``; at the blend instants the acceleration takes the
    value of the interval that (2.26) assigns them to.
    """
    _check_tf(t_f)
    if (qd_c is None) == (qdd_c is None):
        raise ValueError("tvp: give exactly one of qd_c (bound 2.27) or qdd_c (bound 2.30)")
    t = np.asarray(t, dtype=float)
    dq = q_f - q_i
    if dq == 0.0:
        z = np.zeros_like(t)
        return z + q_i, z, z.copy()
    if qd_c is not None:
        t_c, acc = tvp_timing(q_i, q_f, t_f, qd_c)
        vel = np.copysign(abs(qd_c), dq)
    else:
        lo = 4.0 * abs(dq) / t_f**2
        if not abs(qdd_c) >= lo:
            raise ValueError(
                f"blend acceleration |qdd_c| = {abs(qdd_c):g} violates the bound (2.30) "
                f"|qdd_c| >= 4|q_f - q_i|/t_f^2: allowed interval [{lo:g}, inf) "
                f"for |q_f - q_i| = {abs(dq):g} and t_f = {t_f:g} s"
            )
        a = abs(qdd_c)
        t_c = 0.5 * t_f - 0.5 * np.sqrt(max(a * t_f**2 - 4.0 * abs(dq), 0.0) / a)
        acc = float(np.copysign(a, dq))
        vel = acc * t_c
    return _tvp_eval(t, t_f, q_i, dq, vel, t_c, acc)


def max_acceleration_tvp(dq, T, cruise_factor: float):
    """Peak |acceleration| of a TVP over ``dq`` in time ``T`` with ``qd_c = cruise_factor |dq| / T``.

    From (2.29) with ``qd_c = c dq / T``: ``q_i - q_f + qd_c T = (c - 1) dq``, hence
    ``|qdd_c| = c^2 |dq| / ((c - 1) T^2)``. Requires ``1 < c <= 2`` (bound 2.27); at ``c = 2`` it is
    the minimum ``4 |dq| / T^2`` of (2.30). Broadcasts over ``dq`` and ``T``.
    """
    _check_cruise_factor(cruise_factor)
    c = float(cruise_factor)
    return c * c * np.abs(np.asarray(dq, dtype=float)) / ((c - 1.0) * np.asarray(T, dtype=float) ** 2)


def _check_cruise_factor(c: float) -> None:
    if not (1.0 < c <= 2.0):
        raise ValueError(
            f"cruise_factor = {c:g} violates the bound (2.27) with qd_c = cruise_factor |dq|/T: "
            f"allowed interval (1, 2]"
        )


def tvp_sequence(waypoints, times, t, cruise_factor: float = 1.5):
    """Piecewise TVP through joint-space waypoints (each joint, each segment by (2.26)-(2.29)).

    ``waypoints`` has shape ``(K+1, n)`` (joint positions), ``times`` shape ``(K+1,)`` strictly
    increasing. On segment ``k`` (``times[k] <= t <= times[k+1]``, duration ``T_k``) every joint
    follows a TVP from ``waypoints[k]`` to ``waypoints[k+1]`` with cruise velocity
    ``qd_c = cruise_factor dq / T_k`` (sign of ``dq``), which satisfies (2.27) for
    ``1 < cruise_factor <= 2``. Then, by (2.28)-(2.29), ``t_c = T_k (c - 1)/c`` (the same for every
    joint) and ``qdd_c = c^2 dq / ((c - 1) T_k^2)`` (:func:`max_acceleration_tvp`). Each segment
    starts and ends at rest, so position and velocity are continuous across waypoints. Before
    ``times[0]`` the trajectory holds ``waypoints[0]``, after ``times[-1]`` it holds
    ``waypoints[-1]``.

    The Chapter 5 pick-and-place references are ``waypoints = [q_start, q_goal, q_start]``,
    ``times = [0, t_inversion, t_end]``. Vectorised over samples (no loop over ``t``).
    Returns ``(q, qd, qdd)`` each of shape ``(len(t), n)``.
    """
    _check_cruise_factor(cruise_factor)
    W = np.atleast_2d(np.asarray(waypoints, dtype=float))
    if W.ndim != 2 or W.shape[0] < 2:
        raise ValueError(f"waypoints must have shape (K+1, n) with K >= 1 (got {np.shape(waypoints)})")
    times = np.asarray(times, dtype=float).ravel()
    if times.shape[0] != W.shape[0]:
        raise ValueError(f"times has {times.shape[0]} entries but waypoints has {W.shape[0]} rows")
    T_seg = np.diff(times)
    if np.any(~(T_seg > 0)):
        raise ValueError(f"times must be strictly increasing (got {times.tolist()})")
    t = np.asarray(t, dtype=float).ravel()

    c = float(cruise_factor)
    dq = np.diff(W, axis=0)                       # (K, n)
    qd_c = c * dq / T_seg[:, None]                 # (K, n), signed
    t_c = T_seg * (c - 1.0) / c                    # (K,), (2.28)
    qdd_c = c * c * dq / ((c - 1.0) * T_seg[:, None] ** 2)  # (K, n), (2.29), signed

    K = T_seg.shape[0]
    k = np.clip(np.searchsorted(times, t, side="right") - 1, 0, K - 1)
    tau = (t - times[k])[:, None]                 # (N, 1), may be <0 before / >T after
    q, qd, qdd = _tvp_eval(tau, T_seg[k][:, None], W[k], dq[k], qd_c[k], t_c[k][:, None], qdd_c[k])
    return q, qd, qdd


def tvp_timing_from_samples(t, q) -> tuple[float, float, float]:
    """Measure ``(t_c, qd_c, qdd_c)`` of a sampled TVP position profile (checks 2.28-2.29).

    Uses the position samples only: velocity by second-order central differences
    (``np.gradient``, exact on the parabolic and linear pieces of (2.26) away from the blend
    instants); cruise velocity ``qd_c`` = the sample velocity of largest magnitude (the plateau);
    ``qdd_c`` = least-squares slope of velocity versus time over the interior samples of the first
    arc (``|qd| < 0.9 |qd_c|`` before ``t_f/2``, the first sample excluded); ``t_c = qd_c / qdd_c``.
    ``t`` must be a uniform grid starting at the start of the motion. Signs follow the
    displacement.
    """
    t = np.asarray(t, dtype=float)
    q = np.asarray(q, dtype=float)
    v = np.gradient(q, t)
    i_peak = int(np.argmax(np.abs(v)))
    qd_c = float(v[i_peak])
    mid = 0.5 * (t[0] + t[-1])
    sel = (np.arange(t.size) > 0) & (t < mid) & (np.abs(v) < 0.9 * abs(qd_c))
    if sel.sum() < 2:
        raise ValueError("too few samples in the first blend arc to measure the TVP acceleration")
    ts, vs = t[sel], v[sel]
    tm = ts.mean()
    qdd_c = float(np.dot(ts - tm, vs - vs.mean()) / np.dot(ts - tm, ts - tm))
    return qd_c / qdd_c, qd_c, qdd_c
