"""The generated operator data of Chapter 12 (selfconf.chapters.ch12.operator, Sec 12.3)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from conftest import repo_params, with_
from selfconf.chapters.ch12 import operator as op

P = repo_params()

SCENE = P.ch12.scene
SMALL = with_(P.ch12.operator, train_points=24_000, train_recordings=12, n_test=60, n_experiments=5, n_fast=60)
STILL = SMALL.model_copy(update={"tremor_m": 0.0})  # no tremor: the motion alone
N_IDLE = op.idle_steps(SMALL)
#: The motion part of a training episode: 360 steps less the 5 s idle (Table 12.1, Sec 12.3).
WINDOW = P.ch12.env.n_steps - int(round(SMALL.idle_s / P.ch12.env.control_dt))


@pytest.fixture(scope="module")
def full_sets():
    return op.generate_sets(P.ch12.operator, SCENE)


@pytest.fixture(scope="module")
def small_sets():
    return op.generate_sets(SMALL, SCENE)


@pytest.fixture(scope="module")
def still_sets():
    return op.generate_sets(STILL, SCENE)


def _speeds(p, rate):
    return np.linalg.norm(np.diff(p, axis=0), axis=1) * rate


def _every_window_crosses(points, window):
    """Brute force: each of the len - window + 1 windows holds a crossing point."""
    hits = np.concatenate([[0], np.cumsum(op.crossing_mask(points, SCENE))])
    return bool(np.all(hits[window:] - hits[:-window] > 0))


# ----------------------------------------------------------------------------------------------
# The thesis-sized sets


def test_full_sets_sizes_and_crossings(full_sets):
    cfg = P.ch12.operator
    assert set(full_sets) == {"train", "test", "experiments", "fast"}
    train = full_sets["train"]
    assert len(train) == cfg.train_recordings and sum(len(r) for r in train) == cfg.train_points == 447_500
    for name, n in (("test", cfg.n_test), ("experiments", cfg.n_experiments), ("fast", cfg.n_fast)):
        assert len(full_sets[name]) == n
        assert all(t.shape == (cfg.test_steps, 3) and t.dtype == np.float64 for t in full_sets[name])
        assert all(op.crosses_obstacle(t, SCENE) for t in full_sets[name])
    assert WINDOW == 260
    assert op.free_run_bound(cfg) < WINDOW
    runs = [op.longest_free_run(r, SCENE) for r in train]
    assert max(runs) <= op.free_run_bound(cfg) < WINDOW  # every 260-step motion window crosses
    assert max(op.longest_free_run(t, SCENE) for t in full_sets["fast"]) <= op.free_run_bound(cfg, cfg.fast_factor)


def test_full_sets_bounds_and_reach(full_sets):
    b = np.asarray(P.ch12.operator.bounds)
    pts = np.concatenate([t for s in full_sets.values() for t in s])
    assert np.all(pts >= b[:, 0]) and np.all(pts <= b[:, 1])
    assert np.linalg.norm(pts - op.SHOULDER, axis=1).max() <= op.REACH_M
    # The data span most of the thesis' ranges (Sec 12.3).
    assert np.all(pts.max(0) - pts.min(0) > 0.85 * (b[:, 1] - b[:, 0]))


# ----------------------------------------------------------------------------------------------
# Geometry


def test_crossing_mask_semantics():
    c = np.asarray(SCENE.box_centre_3d)
    top = SCENE.table_z + SCENE.box_size[2]
    pts = np.array([c,                                       # box centre: inside
                    [c[0], c[1], top - 0.005],               # within 1 cm of the top: not
                    [c[0] + 0.5 * SCENE.box_size[0] - 0.02, c[1], c[2]],  # 2 cm in from a side: inside
                    [c[0] + 0.5 * SCENE.box_size[0] - 0.005, c[1], c[2]],  # 5 mm in: not
                    [0.4, 0.2, SCENE.table_z - 0.01],        # below the table: crossing
                    [0.4, 0.2, 0.3]])                        # free
    assert op.crossing_mask(pts, SCENE).tolist() == [True, False, True, False, True, False]
    assert op.crosses_obstacle(pts, SCENE) and not op.crosses_obstacle(pts[[1, 3, 5]], SCENE)
    assert op.longest_free_run(pts[[5, 5, 0, 5, 5, 5]], SCENE) == 3
    assert op.longest_free_run(pts[[5, 5]], SCENE) == 2


def test_small_sets_bounds_reach_and_windows(small_sets):
    b = np.asarray(SMALL.bounds)
    for name, trajectories in small_sets.items():
        for t in trajectories:
            assert np.all(t >= b[:, 0]) and np.all(t <= b[:, 1]), name
            assert np.linalg.norm(t - op.SHOULDER, axis=1).max() <= op.REACH_M, name
            assert op.crosses_obstacle(t, SCENE), name
    for r in small_sets["train"]:
        assert _every_window_crosses(r, WINDOW)
        assert op.longest_free_run(r, SCENE) < WINDOW


def test_idle_at_first_point(small_sets):
    for trajectories in small_sets.values():
        for t in trajectories:
            assert np.all(t[:N_IDLE + 1] == t[0])      # the idle, then the motion from that point
            assert np.any(t[N_IDLE + 2] != t[0])       # ... which moves (tremor at least)


# ----------------------------------------------------------------------------------------------
# Motion


def test_min_jerk_blend():
    tau = np.linspace(0, 1, 1001)
    s = op.min_jerk(tau)
    assert s[0] == 0 and s[-1] == 1 and op.min_jerk(0.5) == pytest.approx(0.5)
    assert np.all(np.diff(s) >= 0)
    ds = np.gradient(s, tau)
    assert ds.max() == pytest.approx(op.BLEND_PEAK, rel=1e-4) and abs(ds[0]) < 1e-4 and abs(ds[-1]) < 1e-4
    assert op.min_jerk(-1.0) == 0 and op.min_jerk(2.0) == 1
    assert op._inverse_min_jerk(op.min_jerk(0.3)) == pytest.approx(0.3, abs=1e-5)


def test_smooth_human_like_speeds(still_sets):
    rate = STILL.rate_hz
    peaks, means = {}, {}
    for name in ("test", "fast"):
        v = [_speeds(t[N_IDLE:], rate) for t in still_sets[name]]
        peaks[name] = np.array([x.max() for x in v])
        means[name] = np.mean([x.mean() for x in v])
        # Velocity continuous: per-step speed changes well below the peak speeds.
        dv = max(np.abs(np.diff(np.diff(t[N_IDLE:], axis=0), axis=0)).max() * rate for t in still_sets[name])
        assert dv < (0.1 if name == "test" else 0.4)  # m/s per step; peaks are 0.4-1.7 m/s
    assert peaks["test"].min() > 0.2 and peaks["test"].max() < 1.5
    assert means["fast"] / means["test"] == pytest.approx(STILL.fast_factor, rel=0.15)
    assert np.median(peaks["fast"]) / np.median(peaks["test"]) == pytest.approx(STILL.fast_factor, rel=0.2)


def test_sweeps_left_right(still_sets):
    """The hand goes from one side of the box to the other, again and again (Sec 12.3)."""
    bx = SCENE.box_centre[0]
    for t in still_sets["test"][:20]:
        side = np.sign(t[N_IDLE:, 0] - bx)
        side = side[np.abs(t[N_IDLE:, 0] - bx) > op.SIDE_GAP_M - 0.01]
        assert np.count_nonzero(np.diff(side)) >= 4  # 700 steps = 35 s: several sweeps


def test_tremor_rms_and_band(small_sets):
    sos = signal.butter(8, 7.0, "highpass", fs=SMALL.rate_hz, output="sos")
    lo, hi = op.tremor_band(SMALL)
    assert (lo, hi) == (8.0, 9.5)
    rms, peaks = [], []
    for t in small_sets["test"][:30]:
        motion = t[N_IDLE:]
        rms.append(np.sqrt(np.mean(signal.sosfiltfilt(sos, motion, axis=0)[50:-50] ** 2, axis=0)))
        f, pxx = signal.welch(motion, fs=SMALL.rate_hz, nperseg=128, axis=0, detrend="linear")
        above = f >= 3.0
        assert np.all(pxx[f >= lo - 0.5].sum(0) / pxx[above].sum(0) > 0.99)  # tremor power is in the band
        peaks.append(f[np.argmax(np.where(above[:, None], pxx, 0), axis=0)])
    assert np.mean(rms, axis=0) == pytest.approx(np.full(3, SMALL.tremor_m), rel=0.1)
    assert np.all((np.array(peaks) >= lo - 0.2) & (np.array(peaks) <= hi + 0.2))


def test_tremor_helper_exact():
    rng = np.random.default_rng(3)
    freqs = rng.uniform(8, 9.5, (3, op.N_TREMOR))
    t = np.arange(200_000) / 20.0
    x = op._tremor(t, freqs, rng.uniform(0, 2 * np.pi, (3, op.N_TREMOR)), 0.002 * np.sqrt(2 / op.N_TREMOR))
    assert np.sqrt(np.mean(x ** 2, axis=0)) == pytest.approx(np.full(3, 0.002), rel=0.01)
    assert np.abs(x).max() <= op.tremor_peak(P.ch12.operator)


def test_tremor_band_above_nyquist():
    with pytest.raises(ValueError, match="Nyquist"):
        op.tremor_band(with_(P.ch12.operator, rate_hz=10.0))


# ----------------------------------------------------------------------------------------------
# Determinism and sizes


def test_deterministic_and_independent(small_sets):
    again = op.generate_sets(SMALL, SCENE)
    for name in small_sets:
        assert all(np.array_equal(a, b) for a, b in zip(small_sets[name], again[name]))
    # Each trajectory has its own stream: other sets' sizes do not move it.
    other = op.generate_sets(SMALL.model_copy(update={"n_test": 3, "n_fast": 2}), SCENE)
    assert all(np.array_equal(a, b) for a, b in zip(small_sets["train"], other["train"]))
    assert all(np.array_equal(a, b) for a, b in zip(small_sets["test"][:3], other["test"]))
    t = small_sets["test"]
    assert not np.array_equal(t[0], t[1])
    assert not np.array_equal(t[0], small_sets["experiments"][0])
    assert not np.array_equal(small_sets["train"][0][:800], op.generate_trajectory(
        SMALL, SCENE, 800, op.set_rng(SMALL.model_copy(update={"seed": 7}), 0, 0)))
    assert np.array_equal(t[4], op.generate_trajectory(SMALL, SCENE, SMALL.test_steps, op.set_rng(SMALL, 1, 4)))


def test_train_lengths_exact_sum():
    cfg = with_(P.ch12.operator, train_points=10_007, train_recordings=7)
    lengths = op.train_lengths(cfg)
    assert lengths.sum() == 10_007 and len(lengths) == 7 and lengths.min() > op.idle_steps(cfg)
    assert np.array_equal(lengths, op.train_lengths(cfg))
    with pytest.raises(ValueError, match="idle"):
        op.train_lengths(with_(P.ch12.operator, train_points=500, train_recordings=10))


def test_generate_trajectory_errors():
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match="idle"):
        op.generate_trajectory(SMALL, SCENE, N_IDLE, rng)
    with pytest.raises(ValueError, match="speed"):
        op.generate_trajectory(SMALL, SCENE, 800, rng, speed=0.0)


# ----------------------------------------------------------------------------------------------
# Training episodes


def test_training_reference(small_sets):
    recs = small_sets["train"]
    rng = np.random.default_rng(5)
    n, idle = 360, 100
    for _ in range(50):
        ref = op.training_reference(recs, rng, n, idle)
        assert ref.shape == (n, 3) and ref.dtype == np.float64
        assert np.all(ref[:idle + 1] == ref[idle])      # the idle at the segment's first point
        motion = ref[idle:]
        hits = [(i, s) for i, r in enumerate(recs) for s in np.flatnonzero(np.all(r == motion[0], axis=1))
                if s + len(motion) <= len(r) and np.array_equal(r[s:s + len(motion)], motion)]
        assert hits                                      # a contiguous piece of one recording
        assert op.crosses_obstacle(motion, SCENE)        # the guarantee of Sec 12.3


def test_training_reference_picks_long_enough_and_errors():
    short, long = np.zeros((10, 3)), np.arange(900, dtype=float).reshape(300, 3)
    rng = np.random.default_rng(0)
    starts = set()
    for _ in range(1000):
        ref = op.training_reference([short, long], rng, 360, 100)
        assert ref[100, 0] in long[:, 0]
        starts.add(int(ref[100, 0]) // 3)
    assert starts == set(range(300 - 260 + 1))            # every start index, uniformly available
    with pytest.raises(ValueError, match="260 points"):
        op.training_reference([short], rng, 360, 100)
    with pytest.raises(ValueError, match="idle_steps"):
        op.training_reference([long], rng, 100, 100)
    ref = op.training_reference([long], rng, 5, 0)
    assert ref.shape == (5, 3)
