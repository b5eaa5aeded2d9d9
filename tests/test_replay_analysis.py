"""Fidelity of the Chapter 13 replay: delay and tracking error (selfconf.chapters.ch13.analysis, Sec 13.2.2)."""

from __future__ import annotations

import numpy as np
import pytest

from selfconf.chapters.ch13.analysis import estimate_delay, fidelity, tracking_error, uniform
from selfconf.replay.bags import Stream, read_points, write_run_bag


def path(t):
    """A smooth 3-D end-effector path (m): at rest at HOME until t = 1 s, blended by a smoothstep
    over 2 s into sums of incommensurate sines plus a ramp."""
    t = np.asarray(t, dtype=np.float64)
    s = np.clip((t - 1.0) / 2.0, 0.0, 1.0)
    env = (s * s * (3 - 2 * s))[:, None]
    w = 2 * np.pi
    moving = np.stack([0.4 + 0.08 * np.sin(w * 0.31 * t + 0.3) + 0.03 * np.sin(w * 0.83 * t + 1.0) + 0.02 * t,
                       0.1 + 0.06 * np.sin(w * 0.23 * t + 2.0) + 0.025 * np.sin(w * 0.67 * t),
                       0.5 + 0.05 * np.sin(w * 0.41 * t + 0.7) - 0.015 * t], axis=1)
    return env * moving + (1 - env) * np.array([0.3, 0.0, 0.5])


def bridge(delay, noise=1e-3, seed=0, t_end=20.0, real_start=0.013, real_hz=50.0, offset=(0.0, 0.0, 0.0)):
    """Virtual path sampled at 20 Hz from 0; the real one, path(t - delay) + offset, at real_hz from
    real_start, with Gaussian noise (m)."""
    rng = np.random.default_rng(seed)
    tv = np.arange(0.0, t_end, 1 / 20)
    tr = real_start + np.arange(0.0, t_end + 1.0, 1 / real_hz)
    pr = path(tr - delay) + np.asarray(offset) + noise * rng.normal(size=(len(tr), 3))
    return tv, path(tv), tr, pr


def test_uniform_resampling():
    t = np.array([0.0, 0.3, 1.0, 1.05])
    g, x = uniform(t, np.stack([2 * t, -t], 1), 10.0)
    assert np.allclose(g, np.arange(11) / 10) and np.allclose(x, np.stack([2 * g, -g], 1))
    g, x = uniform(t, 5 * t, 4.0, t0=0.1, t1=0.9)                  # 1-D input, custom span
    assert np.allclose(g, [0.1, 0.35, 0.6, 0.85]) and x.shape == (4, 1) and np.allclose(x[:, 0], 5 * g)
    with pytest.raises(ValueError, match="not within the samples' span"):
        uniform(t, t, 10.0, t0=-0.5)
    with pytest.raises(ValueError, match="not strictly increasing"):
        uniform([0.0, 1.0, 1.0], [0.0, 1.0, 2.0], 10.0)


@pytest.mark.parametrize("delay", [0.0, 0.23, 0.5, 1.7])
def test_known_delay_recovered_across_rates_offsets_and_noise(delay):
    tv, pv, tr, pr = bridge(delay, seed=int(delay * 100))
    assert abs(estimate_delay(tv, pv, tr, pr) - delay) < 0.01


def test_negative_delay_and_joint_space_signals():
    tv, pv, tr, pr = bridge(-0.4)
    assert abs(estimate_delay(tv, pv, tr, pr) + 0.4) < 0.01
    qv = np.concatenate([pv, np.sin(pv)], 1)                           # 6 "joints"
    tr2 = tr[::2]
    qr = np.concatenate([path(tr2 - 0.5), np.sin(path(tr2 - 0.5))], 1)
    assert abs(estimate_delay(tv, qv, tr2, qr) - 0.5) < 0.01


def test_different_lengths_start_times_and_jitter():
    rng = np.random.default_rng(7)
    tv = np.arange(0.0, 30.0, 1 / 20)
    tr = np.sort(4.2 + np.arange(0.0, 14.0, 1 / 37) + rng.uniform(-3e-3, 3e-3, 518))   # later, shorter, jittery
    pr = path(tr - 0.5) + 5e-4 * rng.normal(size=(len(tr), 3))
    assert abs(estimate_delay(tv, path(tv), tr, pr) - 0.5) < 0.01
    assert abs(estimate_delay(tr, pr, tv, path(tv)) + 0.5) < 0.01      # roles swapped


def test_pure_delay_aligns_to_zero_error():
    tv, pv, tr, pr = bridge(0.5, noise=0.0)
    f = fidelity(tv, pv, tr, pr)
    assert abs(f["delay_s"] - 0.5) < 1e-3
    assert f["aligned"]["rms"] < 5e-4 and f["aligned"]["max"] < 1e-3        # 20 Hz linear-interpolation error
    assert f["raw"]["rms"] > 0.02 and f["raw"]["n"] > 900 and f["aligned"]["n"] > 900


def test_shifted_copy_error_is_the_offset():
    offset = np.array([0.012, -0.016, 0.0])                               # |offset| = 2 cm
    tv, pv, tr, pr = bridge(0.5, noise=0.0, offset=offset)
    f = fidelity(tv, pv, tr, pr)
    assert abs(f["delay_s"] - 0.5) < 1e-3                                   # velocities ignore the offset
    for key in ("rms", "max", "mean"):
        assert f["aligned"][key] == pytest.approx(0.02, abs=1e-3)
    e = tracking_error(tv, pv, tv, pv + offset)
    assert e["rms"] == pytest.approx(0.02) and e["max"] == pytest.approx(0.02) and e["n"] == len(tv)


def test_smoothed_velocities_beat_one_sample_differences_under_noise():
    errs = {s: [] for s in (0.1, 0.0)}
    for seed, delay in enumerate((0.0, 0.23, 0.5, 1.7, -0.3)):
        tv, pv, tr, pr = bridge(delay, noise=3e-3, seed=seed)
        for s in errs:
            errs[s].append(abs(estimate_delay(tv, pv, tr, pr, smooth_s=s) - delay))
    assert max(errs[0.1]) < 0.005 and max(errs[0.1]) < max(errs[0.0])


def test_flat_short_and_out_of_window_raise():
    tv, pv, tr, pr = bridge(0.5, noise=0.0)
    with pytest.raises(ValueError, match="virtual signal is flat"):
        estimate_delay(tv, np.full_like(pv, 0.3), tr, pr)
    late = tr > 4.0                                   # virtual moves only in [0, 0.5] s, never within +-3 s of real
    with pytest.raises(ValueError, match="flat within every overlap"):
        estimate_delay(tv, path(np.minimum(tv, 0.5) + 3.0), tr[late], pr[late])
    with pytest.raises(ValueError, match="do not follow each other"):
        estimate_delay(tv, pv, tr, np.random.default_rng(1).normal(size=pr.shape))
    short = (tr > 5.0) & (tr < 5.6)
    with pytest.raises(ValueError, match="overlap too short"):
        estimate_delay(tv, pv, tr[short], pr[short])
    with pytest.raises(ValueError, match="overlap too short"):
        estimate_delay(tv, pv, tr + 100.0, pr)
    with pytest.raises(ValueError, match="edge of the searchable window"):
        estimate_delay(tv, pv, tr, pr, max_lag_s=0.3)
    with pytest.raises(ValueError, match="no real sample overlaps"):
        tracking_error(tv, pv, tr + 100.0, pr)


def test_fidelity_of_a_run_bag(tmp_path):
    tv, pv, tr, pr = bridge(0.5)
    t0 = 1_700_000_000_000_000_000
    bag = write_run_bag(tmp_path / "run", {
        "/virtual/ee": Stream("point", t0 + np.round(tv * 1e9).astype(np.int64), pv),
        "/real/ee": Stream("point", t0 + np.round(tr * 1e9).astype(np.int64), pr)})
    f = fidelity(*read_points(bag, "/virtual/ee"), *read_points(bag, "/real/ee"))
    assert abs(f["delay_s"] - 0.5) < 0.01 and f["aligned"]["rms"] < 0.1 * f["raw"]["rms"]
