"""Fidelity of the Chapter 13 replay: how closely, and how late, the real robot follows the virtual one.

Sec 13.2.2 states that the end-effector position of the real Epson VT6, driven through the bridge of
Sec 13.2.1 (V-Rep streams q to Epson RC+, which reissues it as motion commands), reproduces the
virtual one "with a delay of about 0.5 s" (Fig 13.8), without saying how the delay was measured.
We measure it (ours): :func:`estimate_delay` finds the lag that best aligns the two recorded paths,
:func:`tracking_error` the distance between them with and without that alignment, and
:func:`fidelity` reports both. The inputs are any two time-stamped signals, e.g. the virtual and the
real end-effector positions or joint states read by :mod:`selfconf.replay.bags`.
"""

from __future__ import annotations

import numpy as np


def _signal(t, x, what: str) -> tuple[np.ndarray, np.ndarray]:
    """(t (n,), x (n, d)) as float arrays; ValueError unless t is strictly increasing and all finite."""
    t, x = np.asarray(t, dtype=np.float64), np.asarray(x, dtype=np.float64)
    x = x[:, None] if x.ndim == 1 else x
    if t.ndim != 1 or x.ndim != 2 or len(t) != len(x) or len(t) < 2:
        raise ValueError(f"{what}: need t (n,) and x (n, d) with n >= 2, got shapes {t.shape} and {x.shape}")
    if not (np.isfinite(t).all() and np.isfinite(x).all()):
        raise ValueError(f"{what}: t and x must be finite")
    if np.any(np.diff(t) <= 0):
        raise ValueError(f"{what}: t is not strictly increasing")
    return t, x


def uniform(t, x, rate_hz: float, t0: float | None = None, t1: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Linear resampling of ``x`` (n, d) (or (n,)) at times ``t`` onto the grid t0 + k / rate_hz,
    k = 0.. up to t1 (defaults: the first and the last sample time). Returns (grid (m,), x (m, d));
    the grid must lie within [t[0], t[-1]] (no extrapolation)."""
    t, x = _signal(t, x, "uniform")
    if not rate_hz > 0:
        raise ValueError(f"uniform: rate_hz must be positive, got {rate_hz}")
    t0 = t[0] if t0 is None else float(t0)
    t1 = t[-1] if t1 is None else float(t1)
    eps = 1e-9 * max(1.0, abs(t[0]), abs(t[-1]))
    if t0 < t[0] - eps or t1 > t[-1] + eps or t1 < t0:
        raise ValueError(f"uniform: [{t0}, {t1}] is not within the samples' span [{t[0]}, {t[-1]}]")
    grid = t0 + np.arange(int(np.floor((t1 - t0) * rate_hz + 1e-9)) + 1) / rate_hz
    grid = np.clip(grid, t[0], t[-1])
    return grid, np.stack([np.interp(grid, t, x[:, i]) for i in range(x.shape[1])], axis=1)


def estimate_delay(t_virtual, x_virtual, t_real, x_real, rate_hz: float = 100.0, max_lag_s: float = 3.0,
                   min_overlap_s: float = 1.0, smooth_s: float = 0.1, min_corr: float = 0.5) -> float:
    """Delay (s) of the real signal behind the virtual one, x_real(t) ~ x_virtual(t - delay):
    positive when the real robot lags (Sec 13.2.2: about 0.5 s).

    Method (ours). Each signal is resampled linearly (:func:`uniform`) over its own span at
    ``rate_hz`` and differentiated by central differences over ``smooth_s`` (0.1 s, at least two
    samples: a short moving average of the velocity, the same filter on both signals, so it
    shifts neither), then for every lag in [-max_lag_s, max_lag_s] whose overlap lasts at least
    ``min_overlap_s`` we take the normalised cross-correlation of the velocities, summed over the axes,
    c = sum v_virtual . v_real / sqrt(sum |v_virtual|^2 sum |v_real|^2), over the overlapping
    samples; the lag of the largest c, refined to sub-sample by a parabola through it and its two
    neighbours, is the delay. The two grids are not aligned (each starts at its first sample), so
    any start times and lengths work and nothing is extrapolated.

    Why velocities rather than demeaned positions: the two robots start and end at rest, but the
    recording windows cut the motion at different phases (the real one is still at rest while the
    virtual one moves); positions then differ in mean window by window and a slow drift or a
    ramp dominates a position correlation with a broad, biased peak. Velocities are zero at rest,
    insensitive to a constant offset (calibration, frames) and to a drift's level, and give a
    sharp peak; the price, noise amplification, is what the ``smooth_s`` baseline limits (with
    3 mm noise at 50 Hz the worst error over our synthetic cases falls from 10-16 ms with
    two-sample differences to 0.5-1.5 ms; tests/test_replay_analysis.py). Normalising per lag
    removes the bias towards the lags of largest overlap. A constant-velocity motion carries no
    delay information (any lag fits), and periodic motion is ambiguous beyond a period, so keep ``max_lag_s`` below it.

    Raises ValueError when no lag has ``min_overlap_s`` of overlap, when either signal does not
    move (flat, also within every overlap), when the best correlation is below ``min_corr`` (the
    signals do not describe the same motion) or when the best lag lies at the edge of the lag
    window (the delay may exceed ``max_lag_s``)."""
    tv, xv = _signal(t_virtual, x_virtual, "virtual signal")
    tr, xr = _signal(t_real, x_real, "real signal")
    if xv.shape[1] != xr.shape[1]:
        raise ValueError(f"estimate_delay: virtual has {xv.shape[1]} axes, real {xr.shape[1]}")
    for name, x in (("virtual", xv), ("real", xr)):
        if np.ptp(x, axis=0).max() <= 1e-9 * (1.0 + np.abs(x).max()):
            raise ValueError(f"estimate_delay: the {name} signal is flat (no motion to correlate)")
    h = 1.0 / rate_hz
    _, gv = uniform(tv, xv, rate_hz)
    _, gr = uniform(tr, xr, rate_hz)
    w = max(1, int(round(smooth_s * rate_hz / 2)))
    if min(len(gv), len(gr)) <= 2 * w + 2:
        raise ValueError(f"estimate_delay: overlap too short: a signal spans fewer than {2 * w + 3} "
                         f"samples at {rate_hz} Hz")
    # Both velocities drop w samples at each end, so the pairing of grid indices below is unchanged.
    dv, dr = ((g[2 * w:] - g[:-2 * w]) / (2 * w * h) for g in (gv, gr))
    nv, nr = len(dv), len(dr)
    # Sample k of the virtual grid is tv0 + k h, sample j of the real one tr0 + j h; pairing
    # k with j = k + m means delay = (tr0 - tv0) + m h.
    off = tr[0] - tv[0]
    lags = np.arange(int(np.ceil((-max_lag_s - off) / h - 1e-9)),
                     int(np.floor((max_lag_s - off) / h + 1e-9)) + 1)
    c = np.full(len(lags), -np.inf)
    need = max(3, int(np.ceil(min_overlap_s * rate_hz - 1e-9)))
    for i, m in enumerate(lags.tolist()):
        k0, k1 = max(0, -m), min(nv, nr - m)
        if k1 - k0 < need:
            continue
        a, b = dv[k0:k1], dr[k0 + m:k1 + m]
        ea, eb = np.einsum("ij,ij->", a, a), np.einsum("ij,ij->", b, b)
        if ea > 0 and eb > 0:
            c[i] = np.einsum("ij,ij->", a, b) / np.sqrt(ea * eb)
    if not np.isfinite(c).any():
        if not np.any([min(nv, nr - m) - max(0, -m) >= need for m in lags.tolist()]):
            raise ValueError(f"estimate_delay: overlap too short: no lag within +-{max_lag_s} s leaves "
                             f"{min_overlap_s} s of overlap (virtual {tv[0]:.3f}-{tv[-1]:.3f} s, "
                             f"real {tr[0]:.3f}-{tr[-1]:.3f} s)")
        raise ValueError("estimate_delay: the signals are flat within every overlap (no motion to correlate)")
    i = int(np.argmax(c))
    if c[i] < min_corr:
        raise ValueError(f"estimate_delay: best velocity correlation {c[i]:.2f} < {min_corr} (at lag "
                         f"{off + lags[i] * h:.3f} s): the signals do not follow each other")
    if i == 0 or i == len(c) - 1 or not (np.isfinite(c[i - 1]) and np.isfinite(c[i + 1])):
        raise ValueError(f"estimate_delay: the best lag {off + lags[i] * h:.3f} s is at the edge of the searchable "
                         f"window (+-{max_lag_s} s, overlap >= {min_overlap_s} s); the delay may be larger")
    den = c[i - 1] - 2.0 * c[i] + c[i + 1]
    frac = 0.5 * (c[i - 1] - c[i + 1]) / den if den < 0 else 0.0
    return float(off + (lags[i] + frac) * h)


def tracking_error(t_virtual, p_virtual, t_real, p_real, delay_s: float = 0.0) -> dict:
    """|p_real(t) - p_virtual(t - delay_s)| at the real samples t whose t - delay_s lies within the
    virtual span (p_virtual linearly interpolated): {"rms", "max", "mean"} (units of p, m for
    end-effector positions) and "n" the number of samples. ValueError without overlap."""
    tv, pv = _signal(t_virtual, p_virtual, "virtual signal")
    tr, pr = _signal(t_real, p_real, "real signal")
    if pv.shape[1] != pr.shape[1]:
        raise ValueError(f"tracking_error: virtual has {pv.shape[1]} axes, real {pr.shape[1]}")
    ts = tr - float(delay_s)
    keep = (ts >= tv[0]) & (ts <= tv[-1])
    if not keep.any():
        raise ValueError(f"tracking_error: no real sample overlaps the virtual span with delay {delay_s} s")
    ref = np.stack([np.interp(ts[keep], tv, pv[:, i]) for i in range(pv.shape[1])], axis=1)
    e = np.linalg.norm(pr[keep] - ref, axis=1)
    return {"rms": float(np.sqrt(np.mean(e**2))), "max": float(e.max()), "mean": float(e.mean()), "n": int(keep.sum())}


def fidelity(t_virtual, p_virtual, t_real, p_real, rate_hz: float = 100.0, max_lag_s: float = 3.0) -> dict:
    """The replay's fidelity (Sec 13.2.2): {"delay_s": :func:`estimate_delay`, "raw": the
    :func:`tracking_error` without alignment, "aligned": the tracking error with the delay removed}."""
    d = estimate_delay(t_virtual, p_virtual, t_real, p_real, rate_hz=rate_hz, max_lag_s=max_lag_s)
    return {"delay_s": d,
            "raw": tracking_error(t_virtual, p_virtual, t_real, p_real),
            "aligned": tracking_error(t_virtual, p_virtual, t_real, p_real, delay_s=d)}
