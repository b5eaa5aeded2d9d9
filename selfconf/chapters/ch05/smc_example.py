"""Relay sliding-mode control of the perturbed double integrator, thesis Sec 5.1 (Eqs 5.2-5.6).

Plant (5.2): ``x1' = x2``, ``x2' = u + eta(t)``; sliding variable (5.3) ``s = c1 x1 + x2`` with
``c1 > 0``; relay control (5.4)/(5.6) ``u = -K sign(s)`` (``sign(0) = 0``); matched perturbation
``eta(t) = eta_amplitude sin(2 pi eta_frequency_hz t)``. Once sliding mode is enforced the
equivalent system is ``x1(t) = x1(t_r) exp(-c1 (t - t_r))`` (5.5), so ``x1`` decays at rate ``c1``.

Units: time in s, ``x1`` in a length/angle unit, ``x2`` in that unit per s, ``u`` and ``eta`` per
s^2. Sliding mode on ``s = 0`` exists only where the equivalent control ``u_eq = -c1 x2 - eta =
c1^2 x1 - eta`` is within the relay's reach, ``|c1^2 x1 - eta| <= K``: for large ``c1`` (e.g.
``c1 = 10``, ``K = 1``, ``x0 = (1, 0)``) the trajectory first crosses ``s = 0`` several times
(bang-bang arcs spiralling in) before it lands on the sliding segment.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["simulate_relay_smc", "decay_rate", "boundary_layer"]


def simulate_relay_smc(c1: float, K: float, x0, dt: float, t_end: float,
                       eta_amplitude: float = 0.0, eta_frequency_hz: float = 0.0) -> dict:
    """Simulate (5.2) under the relay law (5.6) with a fixed step ``dt`` up to ``t_end``.

    Integration is semi-implicit (symplectic) Euler with a zero-order hold on ``u``::

        s_k = c1 x1_k + x2_k,   u_k = -K sign(s_k),   eta_k = eta(t_k)
        x2_{k+1} = x2_k + dt (u_k + eta_k)
        x1_{k+1} = x1_k + dt x2_{k+1}

    so the switching frequency is at most ``1 / (2 dt)`` and the chattering stays inside a
    boundary layer of width :func:`boundary_layer` around ``s = 0``.

    Returns a dict of arrays of length ``N + 1`` (``N = round(t_end / dt)``) -- ``t``, ``x1``,
    ``x2``, ``s``, ``u``, ``eta`` (``u_k`` is the input applied on ``[t_k, t_k + dt)``) -- plus the
    scalars ``c1``, ``K``, ``dt``, ``eta_amplitude``, ``eta_frequency_hz``.
    """
    if not (c1 > 0 and K > 0 and dt > 0 and t_end > dt):
        raise ValueError(f"need c1 > 0, K > 0, dt > 0 and t_end > dt (got c1={c1}, K={K}, dt={dt}, t_end={t_end})")
    n = int(round(t_end / dt))
    t = np.arange(n + 1, dtype=float) * dt
    eta = eta_amplitude * np.sin(2.0 * math.pi * eta_frequency_hz * t) if eta_amplitude else np.zeros(n + 1)
    x1 = np.empty(n + 1)
    x2 = np.empty(n + 1)
    u = np.empty(n + 1)
    a, b = float(x0[0]), float(x0[1])
    c1f, Kf, dtf = float(c1), float(K), float(dt)
    eta_l = eta.tolist()
    for k in range(n + 1):
        x1[k] = a
        x2[k] = b
        s = c1f * a + b
        uk = -Kf if s > 0.0 else (Kf if s < 0.0 else 0.0)
        u[k] = uk
        b = b + dtf * (uk + eta_l[k])
        a = a + dtf * b
    return {
        "t": t, "x1": x1, "x2": x2, "s": c1f * x1 + x2, "u": u, "eta": eta,
        "c1": c1f, "K": Kf, "dt": dtf,
        "eta_amplitude": float(eta_amplitude), "eta_frequency_hz": float(eta_frequency_hz),
    }


def boundary_layer(K: float, dt: float, eta_amplitude: float = 0.0) -> float:
    """Half-width of the discrete boundary layer around ``s = 0`` for the scheme above.

    In one step ``s`` changes by ``dt (c1 x2_{k+1} + u_k + eta_k)``; in sliding mode
    ``|c1 x2| ~ |u_eq + eta| <= K + eta_amplitude``, so ``|Delta s| <= 2 dt (K + eta_amplitude)`` and,
    since ``s`` changes sign at every switch, ``|s|`` stays below that bound (a 0.1 % margin is
    added for rounding).
    """
    return 2.0 * dt * (K + eta_amplitude) * 1.001


def decay_rate(result: dict, floor_factor: float = 10.0, abs_floor: float = 1e-9) -> dict:
    """Reaching time and exponential decay rate of ``x1`` in sliding mode (to compare with 5.5).

    * ``t_reach``: the first sample time after which ``|s|`` stays inside the boundary layer
      (:func:`boundary_layer`) until the end of the run, i.e. sliding mode starts and persists.
      Earlier brief passages through ``s = 0`` (crossings, for ``c1^2 |x1| > K``) do not count;
      the first of them is reported as ``t_first_cross``.
    * ``rate``: ``-slope`` of the least-squares line through ``log|x1|`` versus ``t`` over the
      sliding phase, from ``t_reach`` until ``|x1|`` first falls below
      ``max(abs_floor, floor_factor (K + eta_amplitude) dt / c1)``. Below that level the relay's
      velocity quantum ``K dt`` is comparable to the required ``|x2| = c1 |x1|`` and the discrete
      decay turns linear (numerical chattering floor), so it is excluded. By (5.5) the rate equals
      ``c1`` (the Euler scheme gives ``-ln(1 - c1 dt)/dt = c1 (1 + c1 dt/2 + ...)``).

    Returns a dict: ``t_reach``, ``rate``, ``x1_reach`` (``x1(t_reach)``), ``t_first_cross``,
    ``t_fit_start``, ``t_fit_end``, ``n_fit`` (samples in the fit), ``fit_time_constants``
    (``rate * (t_fit_end - t_fit_start)``, how many e-folds the fit spans) and ``boundary_layer``.
    Values that cannot be determined (no persistent sliding, fewer than 3 samples) are NaN.
    """
    t, s, x1 = result["t"], result["s"], result["x1"]
    K, dt, c1 = result["K"], result["dt"], result["c1"]
    eta_amp = result.get("eta_amplitude", 0.0)
    delta = boundary_layer(K, dt, eta_amp)
    nan = float("nan")
    out = {"t_reach": nan, "rate": nan, "x1_reach": nan, "t_first_cross": nan, "t_fit_start": nan,
           "t_fit_end": nan, "n_fit": 0, "fit_time_constants": nan, "boundary_layer": delta}

    sign = np.sign(s)
    cross = np.nonzero(sign[1:] * sign[:-1] <= 0)[0]
    if cross.size:
        out["t_first_cross"] = float(t[cross[0] + 1])

    outside = np.nonzero(np.abs(s) > delta)[0]
    i0 = 0 if outside.size == 0 else int(outside[-1]) + 1
    if i0 >= t.size:
        return out  # sliding never persists up to the end of the run
    out["t_reach"] = float(t[i0])
    out["x1_reach"] = float(x1[i0])

    floor = max(abs_floor, floor_factor * (K + eta_amp) * dt / c1)
    below = np.nonzero(np.abs(x1[i0:]) < floor)[0]
    i1 = t.size if below.size == 0 else i0 + int(below[0])
    if i1 - i0 < 3:
        return out
    tt, y = t[i0:i1], np.log(np.abs(x1[i0:i1]))
    tm = tt.mean()
    slope = float(np.dot(tt - tm, y - y.mean()) / np.dot(tt - tm, tt - tm))
    out.update(rate=-slope, t_fit_start=float(tt[0]), t_fit_end=float(tt[-1]), n_fit=int(i1 - i0),
               fit_time_constants=-slope * float(tt[-1] - tt[0]))
    return out
