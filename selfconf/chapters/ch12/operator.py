"""A generated human operator for Chapter 12: hand positions p* like the arm tracker's (Sec 12.3).

The thesis trained and tested on points recorded from a 7-DOF human arm tracker [92] (447,500
training points; 500 test trajectories of 800 steps; 25 experiments; a faster Set 2, Sec 12.5.2).
We have no recordings, so this module draws human-like ones; :mod:`selfconf.chapters.ch12.bags` stores
them as ROS 2 bags, where real tracker bags can take their place. Every number below that the
thesis does not give is ours.

The model (ours unless marked), in the robot frame O-xyz of
:class:`~selfconf.config.TeleopSceneCfg` (z up, operator in front at +y):

* Motion: "movements of the arm from left to right and vice-versa, while varying the height of the
  hand" (Sec 12.3). The hand moves between via points alternately left and right of the box, each
  move a straight minimum-jerk segment (the 10 t^3 - 15 t^4 + 6 t^5 blend: zero velocity and
  acceleration at both ends, bell-shaped speed, as human reaching [Flash and Hogan]) lasting
  ``sweep_s`` (uniform) divided by ``speed``, followed by a dwell of :data:`DWELL_S` / ``speed``.
* Obstacle crossing: "all trajectories ... are such that, if the robot had to perfectly follow the
  provided end-effector reference, a collision with the obstacles would happen" (Sec 12.3). Moves
  come in cycles: a *low sweep*, built to pass through the box, then a *return* to the start side
  of the next low sweep, straight, or through a free via point drawn uniformly in the workspace
  when the time allows (about 40% of the returns; there the hand goes high, low, near or far: "while
  varying the height"). A low sweep is drawn as its crossing point c (x = box centre, y and z
  inside the box shrunk by :data:`BOX_SHRINK_M`), the fraction s* of its length at which it
  reaches c (:data:`CROSS_FRACTION`) and its rises D_y, D_z; its ends follow (start = c - s* D,
  end = c + (1 - s*) D). Candidates are drawn in a batch and the first that fits is kept
  (rejection sampling). The fit test makes the crossing certain *on the sampled grid*: the sample
  nearest to the crossing instant is at most 1/(2 rate) s away, so its blend differs from s* by at
  most 1.875/(2 rate T) (1.875 is the peak slope of the blend) and its position from c by that
  times |D| per axis; that plus the tremor's peak must stay inside the shrunk box.
* Crossing density: each trajectory starts with a low sweep (first crossing within the idle plus
  0.6 of a sweep: 7.7 s), and a return goes through a free point only if the crossing-free time it
  makes (the rest of the low sweep, the dwells, the return's moves and the approach to the next
  crossing) fits :data:`RETURN_BUDGET_S` / speed; a direct return makes at most 11.9 s with the
  default ``sweep_s`` and dwells. So at most 242 consecutive points are free of a crossing
  (:func:`free_run_bound`): every 260-step motion window of a training episode (360 steps less the
  100-step idle) holds a crossing, and so does every test trajectory. Longer ``sweep_s`` or a
  shorter episode can break this: check :func:`free_run_bound` against the window.
* Workspace: every point lies in ``bounds`` (Sec 12.3, thesis) and within :data:`REACH_M` of the
  UR5's shoulder (0, 0, 0.089159) (the UR5 reaches 0.85 m; 5 cm of margin, ours). Via points keep
  a margin of the tremor's peak plus 2 mm from both; the box and the ball are convex, so the
  straight segments between via points stay in both and the tremor cannot leave them. A final
  clip to ``bounds`` is a guard that moves nothing.
* Tremor: the sum of :data:`N_TREMOR` sinusoids per axis of random phase and frequency, uniform in
  ``tremor_hz`` below :data:`NYQUIST_FRACTION` of the Nyquist frequency (at 20 Hz the part of
  8-12 Hz a 20 Hz tracker can represent is 8-9.5 Hz; higher tremor would alias into it anyway),
  amplitude ``tremor_m sqrt(2 / N_TREMOR)`` each, so the RMS per axis is ``tremor_m`` and the peak
  at most ``tremor_m sqrt(2 N_TREMOR)``.
* Idle: every trajectory opens with ``idle_s`` (5 s, thesis) at its first point, constant (no
  tremor: the robot is to reach the starting point, Sec 12.3), then the motion from that point.
* Streams: trajectory k of set s is drawn from ``default_rng(SeedSequence([seed, s, k]))`` with s
  in :data:`SET_INDEX`, so the sets are independent and each trajectory stable under changes of the
  others; the training recordings' lengths come from the stream ``[seed, LENGTHS_STREAM, 0]``.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from selfconf.config import OperatorCfg, TeleopSceneCfg

#: UR5 shoulder (joint 2 axis) in the base frame: d1 of the DH table (selfconf.robots.ur5.DH_D[0]).
SHOULDER = np.array([0.0, 0.0, 0.089159])
#: Largest distance of p* from the shoulder, m (ours: the UR5 reaches 0.85 m).
REACH_M = 0.80
#: A crossing is a point inside the box shrunk by this much on every side (or below the table), m (ours).
BOX_SHRINK_M = 0.01
#: Turning points of the sweeps are at least this far left/right of the box centre, m (ours).
SIDE_GAP_M = 0.20
#: A low sweep reaches the box between these fractions of its length (ours).
CROSS_FRACTION = (0.3, 0.7)
#: Largest change of y and of z over one low sweep, m (ours).
SLOPE_Y_M, SLOPE_Z_M = 0.5, 1.0
#: Dwell after each move, s (ours).
DWELL_S = (0.2, 1.0)
#: A return goes through a free via point when the crossing-free time it makes fits this, s (ours).
RETURN_BUDGET_S = 12.0
#: Sinusoids per axis in the tremor, and the highest tremor frequency as a fraction of Nyquist (ours).
N_TREMOR, NYQUIST_FRACTION = 4, 0.95
#: Candidates drawn per low sweep and per free point (ours; about 1 in 6 low sweeps and 29 in 30
#: free points fit with the default scene: 128 all failing has odds below 1e-9).
CANDIDATES = 128
#: Via points keep this much room beyond the tremor's peak from the bounds and the reach, m (ours).
EXTRA_MARGIN_M = 0.002
#: Training recordings' lengths: the mean times 1 +- this, rescaled to sum to train_points (ours).
TRAIN_LENGTH_SPREAD = 0.25
#: Stream index of each set (see the module docstring) and of the training lengths.
SET_INDEX = {"train": 0, "test": 1, "experiments": 2, "fast": 3}
LENGTHS_STREAM = 4
#: Peak slope of the minimum-jerk blend, ds/dtau at tau = 1/2.
BLEND_PEAK = 1.875


# ----------------------------------------------------------------------------------------------
# Small pieces


def min_jerk(tau) -> np.ndarray:
    """The minimum-jerk blend 10 t^3 - 15 t^4 + 6 t^5 on tau clipped to [0, 1]."""
    t = np.clip(np.asarray(tau, dtype=float), 0.0, 1.0)
    return t * t * t * (10.0 + t * (-15.0 + 6.0 * t))


def idle_steps(cfg: OperatorCfg) -> int:
    """Points of the ``idle_s`` idle that opens every trajectory (Sec 12.3: 5 s, 100 at 20 Hz)."""
    return int(round(cfg.idle_s * cfg.rate_hz))


def tremor_band(cfg: OperatorCfg) -> tuple[float, float]:
    """The tremor frequencies drawn: ``tremor_hz`` cut at NYQUIST_FRACTION of Nyquist (ours)."""
    lo, hi = cfg.tremor_hz
    hi = min(hi, NYQUIST_FRACTION * 0.5 * cfg.rate_hz)
    if hi <= lo:
        raise ValueError(f"tremor band {cfg.tremor_hz} Hz lies above the Nyquist frequency of "
                         f"{cfg.rate_hz} Hz sampling")
    return lo, hi


def tremor_peak(cfg: OperatorCfg) -> float:
    """Bound on the tremor's magnitude per axis, m: N amplitudes of tremor_m sqrt(2/N)."""
    return cfg.tremor_m * math.sqrt(2.0 * N_TREMOR)


def _margin(cfg: OperatorCfg) -> float:
    return tremor_peak(cfg) + EXTRA_MARGIN_M


def _box(scene: TeleopSceneCfg) -> tuple[np.ndarray, np.ndarray, float]:
    """(footprint centre x y, half extents x y, top z) of the box."""
    centre = np.asarray(scene.box_centre, dtype=float)
    half = 0.5 * np.asarray(scene.box_size[:2], dtype=float)
    return centre, half, scene.table_z + scene.box_size[2]


# ----------------------------------------------------------------------------------------------
# Obstacle crossings (Sec 12.3)


def crossing_mask(points, scene: TeleopSceneCfg) -> np.ndarray:
    """Per point: inside the box shrunk by BOX_SHRINK_M, or below the table top (ours)."""
    p = np.asarray(points, dtype=float)
    centre, half, top = _box(scene)
    inside = np.all(np.abs(p[:, :2] - centre) < half - BOX_SHRINK_M, axis=1) & (p[:, 2] < top - BOX_SHRINK_M)
    return inside | (p[:, 2] < scene.table_z)


def crosses_obstacle(points, scene: TeleopSceneCfg) -> bool:
    """Whether perfect tracking of ``points`` would hit the box or the table (Sec 12.3)."""
    return bool(crossing_mask(points, scene).any())


def longest_free_run(points, scene: TeleopSceneCfg) -> int:
    """The most consecutive points without a crossing: every window of w points holds a crossing
    iff this is below w."""
    hit = np.flatnonzero(crossing_mask(points, scene))
    n = len(points)
    if hit.size == 0:
        return n
    return int(max(hit[0], n - 1 - hit[-1], (np.diff(hit) - 1).max(initial=0)))


def free_run_bound(cfg: OperatorCfg, speed: float = 1.0) -> int:
    """A bound on :func:`longest_free_run` of a generated trajectory, points (module docstring):
    the longest of the idle plus the approach to the first crossing; a direct return (the rest of
    a low sweep after its crossing, a dwell, the return, a dwell, the approach to the next
    crossing); a return through a free point (at most RETURN_BUDGET_S / speed by construction);
    +2 points because the crossing sample is the one nearest to the crossing instant."""
    tau = float(_inverse_min_jerk(max(CROSS_FRACTION[1], 1.0 - CROSS_FRACTION[0])))
    t_max, w_max = cfg.sweep_s[1] / speed, DWELL_S[1] / speed
    direct = 2.0 * tau * t_max + 2.0 * w_max + t_max
    first = cfg.idle_s + tau * t_max
    return int(math.ceil(max(direct, first, RETURN_BUDGET_S / speed) * cfg.rate_hz)) + 2


# ----------------------------------------------------------------------------------------------
# The generator


def _feasible(v: np.ndarray, cfg: OperatorCfg) -> np.ndarray:
    """Via points (..., 3) inside bounds and reach with the tremor margin."""
    m = _margin(cfg)
    b = np.asarray(cfg.bounds, dtype=float)
    in_box = np.all((v >= b[:, 0] + m) & (v <= b[:, 1] - m), axis=-1)
    return in_box & (np.linalg.norm(v - SHOULDER, axis=-1) <= REACH_M - m)


def _side_ranges(cfg: OperatorCfg, scene: TeleopSceneCfg) -> np.ndarray:
    """x ranges [[left lo, left hi], [right lo, right hi]] of the turning points."""
    m, (xlo, xhi), bx = _margin(cfg), cfg.bounds[0], scene.box_centre[0]
    r = np.array([[xlo + m, bx - SIDE_GAP_M], [bx + SIDE_GAP_M, xhi - m]])
    if np.any(r[:, 1] <= r[:, 0]):
        raise ValueError(f"no room for sweeps along x: bounds {cfg.bounds[0]} around the box at x = {bx}")
    return r


def _low_sweeps(cfg: OperatorCfg, scene: TeleopSceneCfg, u: np.ndarray, durations: np.ndarray,
                left_to_right: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Starts, ends (n, 3) and crossing fractions s* (n,) of low sweeps (module docstring) from
    candidate draws ``u`` (n, K, 6) in [0, 1), one sweep per row of ``durations`` (s); the first
    fitting candidate of each row is kept."""
    centre, half, top = _box(scene)
    sides = _side_ranges(cfg, scene)
    if not left_to_right:
        sides = sides[::-1]
    xs = sides[0, 0] + u[..., 0] * (sides[0, 1] - sides[0, 0])
    xe = sides[1, 0] + u[..., 1] * (sides[1, 1] - sides[1, 0])
    s_star = (centre[0] - xs) / (xe - xs)
    cy = centre[1] + (2.0 * u[..., 2] - 1.0) * (half[1] - BOX_SHRINK_M)
    cz_lo, cz_hi = cfg.bounds[2][0] + _margin(cfg), top - BOX_SHRINK_M
    cz = cz_lo + u[..., 3] * (cz_hi - cz_lo)
    dy, dz = (2.0 * u[..., 4] - 1.0) * SLOPE_Y_M, (2.0 * u[..., 5] - 1.0) * SLOPE_Z_M
    c = np.stack([np.full_like(xs, centre[0]), cy, cz], axis=-1)
    d = np.stack([xe - xs, dy, dz], axis=-1)
    start, end = c - s_star[..., None] * d, c + (1.0 - s_star[..., None]) * d
    # Blend error at the grid sample nearest to the crossing, plus the tremor's peak (module doc).
    ds = BLEND_PEAK / (2.0 * cfg.rate_hz * durations)[:, None]
    tp = tremor_peak(cfg)
    ok = ((s_star >= CROSS_FRACTION[0]) & (s_star <= CROSS_FRACTION[1])
          & _feasible(start, cfg) & _feasible(end, cfg)
          & (ds * np.abs(d[..., 0]) + tp < half[0] - BOX_SHRINK_M)
          & (np.abs(cy - centre[1]) + ds * np.abs(dy) + tp < half[1] - BOX_SHRINK_M)
          & (cz + ds * np.abs(dz) + tp < top - BOX_SHRINK_M))
    if not ok.any(axis=1).all():
        raise ValueError(f"no low sweep through the box fits the bounds {cfg.bounds} and the reach "
                         f"{REACH_M} m in {u.shape[1]} candidates: check the scene and OperatorCfg")
    pick = ok.argmax(axis=1)
    rows = np.arange(len(pick))
    return start[rows, pick], end[rows, pick], s_star[rows, pick]


def _free_points(cfg: OperatorCfg, u: np.ndarray) -> np.ndarray:
    """Free via points (n, 3), uniform in the bounds-and-reach set: the first fitting of the
    candidates ``u`` (n, K, 3) in [0, 1) in the bounds shrunk by the margin."""
    m, b = _margin(cfg), np.asarray(cfg.bounds, dtype=float)
    v = b[:, 0] + m + u * (b[:, 1] - b[:, 0] - 2.0 * m)
    ok = _feasible(v, cfg)
    if not ok.any(axis=1).all():
        raise ValueError(f"no free via point within the bounds {cfg.bounds} and the reach {REACH_M} m")
    return v[np.arange(len(v)), ok.argmax(axis=1)]


def _plan(lows: tuple[np.ndarray, np.ndarray, np.ndarray], free: np.ndarray, durations: np.ndarray,
          dwells: np.ndarray, budget_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Via points (M+1, 3) and the moves' durations and dwells (M,) of a trajectory: per cycle j a
    low sweep start_j -> end_j, then a return to start_{j+1}, through free_j when the crossing-free
    time it makes (the rest of the low sweep, the return, the approach to the next crossing and
    the dwells) fits ``budget_s``; ``durations`` and ``dwells`` (n, 3) are those of the low sweep
    and the return's one or two moves."""
    starts, ends, s_star = lows
    tau = _inverse_min_jerk(s_star)
    n = len(starts)
    gap = ((1.0 - tau[:-1]) * durations[:-1, 0] + dwells[:-1].sum(axis=1) + durations[:-1, 1:].sum(axis=1)
           + tau[1:] * durations[1:, 0])
    two = np.append(gap <= budget_s, False)
    last = np.arange(n) == n - 1
    via_blocks = np.stack([ends, free, np.roll(starts, -1, axis=0)], axis=1)
    via_keep = np.stack([np.ones(n, bool), two & ~last, ~last], axis=1)
    move_keep = np.stack([np.ones(n, bool), ~last, two & ~last], axis=1)
    vias = np.concatenate([starts[:1], via_blocks[via_keep]])
    return vias, durations[move_keep], dwells[move_keep]


def _inverse_min_jerk(s: np.ndarray) -> np.ndarray:
    """tau with min_jerk(tau) = s (to 1e-5), s in [0, 1]."""
    return np.interp(s, _BLEND_TABLE, _TAU_TABLE)


_TAU_TABLE = np.linspace(0.0, 1.0, 100_001)
_BLEND_TABLE = min_jerk(_TAU_TABLE)


def _timeline(vias: np.ndarray, durations: np.ndarray, dwells: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Positions at times ``t`` of straight minimum-jerk moves vias[i] -> vias[i+1], each lasting
    durations[i] and followed by dwells[i] at vias[i+1]."""
    starts = np.concatenate([[0.0], np.cumsum(durations + dwells)[:-1]])
    i = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(durations) - 1)
    s = min_jerk((t - starts[i]) / durations[i])
    return vias[i] + s[:, None] * (vias[i + 1] - vias[i])


def _tremor(t: np.ndarray, freqs: np.ndarray, phases: np.ndarray, amplitude: float) -> np.ndarray:
    """Sum of sinusoids: freqs (Hz) and phases (rad), each (3, N) -> (len(t), 3)."""
    arg = 2.0 * np.pi * t[:, None, None] * freqs[None] + phases[None]
    return amplitude * np.sin(arg).sum(axis=-1)


def generate_trajectory(cfg: OperatorCfg, scene: TeleopSceneCfg, n_points: int, rng: np.random.Generator,
                        speed: float = 1.0) -> np.ndarray:
    """One operator trajectory (n_points, 3), m, one row per 1/rate_hz s (Sec 12.3): the idle at
    its first point, then cycles of a low sweep and a return (module docstring). ``speed`` > 1
    divides every move's duration, dwell and the return budget by that factor: the same kind of
    motion, faster (Set 2's reference, Sec 12.5.2; ours). The draws from ``rng``, in this order:
    direction, durations, dwells, low-sweep candidates, free via points, tremor frequencies and
    phases (their count grows with ``n_points`` and ``speed``)."""
    n_idle = idle_steps(cfg)
    n_points = int(n_points)
    if n_points <= n_idle:
        raise ValueError(f"n_points = {n_points} leaves no motion after the {n_idle}-point idle")
    if not speed > 0:
        raise ValueError(f"speed must be positive, got {speed}")
    n_motion = n_points - n_idle
    cycle_min = 2.0 * (cfg.sweep_s[0] + DWELL_S[0]) / speed
    n = int(math.ceil(n_motion / cfg.rate_hz / cycle_min)) + 1
    left_to_right = bool(rng.random() < 0.5)
    durations = (cfg.sweep_s[0] + rng.random((n, 3)) * (cfg.sweep_s[1] - cfg.sweep_s[0])) / speed
    dwells = (DWELL_S[0] + rng.random((n, 3)) * (DWELL_S[1] - DWELL_S[0])) / speed
    u_low, u_free = rng.random((n, CANDIDATES, 6)), rng.random((n, CANDIDATES, 3))
    lo, hi = tremor_band(cfg)
    freqs = lo + rng.random((3, N_TREMOR)) * (hi - lo)
    phases = 2.0 * np.pi * rng.random((3, N_TREMOR))

    lows = _low_sweeps(cfg, scene, u_low, durations[:, 0], left_to_right)
    vias, move_t, move_w = _plan(lows, _free_points(cfg, u_free), durations, dwells, RETURN_BUDGET_S / speed)
    t = np.arange(n_motion) / cfg.rate_hz
    p = _timeline(vias, move_t, move_w, t)
    p += _tremor(t, freqs, phases, cfg.tremor_m * math.sqrt(2.0 / N_TREMOR))
    b = np.asarray(cfg.bounds, dtype=float)
    p = np.clip(p, b[:, 0], b[:, 1])
    return np.concatenate([np.repeat(p[:1], n_idle, axis=0), p])


def set_rng(cfg: OperatorCfg, set_index: int, k: int) -> np.random.Generator:
    """The stream of trajectory ``k`` of set ``set_index``: SeedSequence([seed, set_index, k])."""
    return np.random.default_rng(np.random.SeedSequence([cfg.seed, int(set_index), int(k)]))


def train_lengths(cfg: OperatorCfg) -> np.ndarray:
    """Lengths of the ``train_recordings`` recordings, summing exactly to ``train_points`` (ours:
    uniform within +-TRAIN_LENGTH_SPREAD of the mean, largest remainders rounded up)."""
    n, total = cfg.train_recordings, cfg.train_points
    w = 1.0 + TRAIN_LENGTH_SPREAD * (2.0 * set_rng(cfg, LENGTHS_STREAM, 0).random(n) - 1.0)
    raw = w / w.sum() * total
    lengths = np.floor(raw).astype(np.int64)
    lengths[np.argsort(-(raw - lengths), kind="stable")[: total - int(lengths.sum())]] += 1
    if lengths.min() <= idle_steps(cfg):
        raise ValueError(f"{total} training points in {n} recordings leave a recording of "
                         f"{lengths.min()} points, not longer than the {idle_steps(cfg)}-point idle")
    return lengths


def generate_sets(cfg: OperatorCfg, scene: TeleopSceneCfg) -> dict[str, list[np.ndarray]]:
    """The operator data sets of Chapter 12: ``train`` (``train_recordings`` recordings, in all
    ``train_points`` points, Sec 12.3), ``test`` (``n_test`` x ``test_steps``, Sec 12.3.1),
    ``experiments`` (``n_experiments`` x ``test_steps``, Sec 12.5) and ``fast`` (``n_fast`` x
    ``test_steps`` at ``fast_factor`` times the speed: Set 2, Sec 12.5.2)."""
    def many(name: str, lengths, speed: float = 1.0) -> list[np.ndarray]:
        idx = SET_INDEX[name]
        return [generate_trajectory(cfg, scene, int(n), set_rng(cfg, idx, k), speed) for k, n in enumerate(lengths)]

    return {"train": many("train", train_lengths(cfg)),
            "test": many("test", [cfg.test_steps] * cfg.n_test),
            "experiments": many("experiments", [cfg.test_steps] * cfg.n_experiments),
            "fast": many("fast", [cfg.test_steps] * cfg.n_fast, cfg.fast_factor)}


# ----------------------------------------------------------------------------------------------
# Training episodes (Sec 12.3)


def training_reference(recordings: Sequence[np.ndarray], rng: np.random.Generator, n_steps: int,
                       idle_steps: int) -> np.ndarray:
    """The reference of one training episode (n_steps, 3) (Sec 12.3: sampled from the training set
    at the start of each episode, idling 5 s first "to allow the robot to reach the selected
    starting point of the randomly chosen trajectory segment"): a recording drawn uniformly among
    those of at least m = n_steps - idle_steps points, a start index s uniformly in [0, len - m],
    then ``idle_steps`` copies of rec[s] followed by rec[s : s + m]."""
    n_steps, n_idle = int(n_steps), int(idle_steps)
    if not 0 <= n_idle < n_steps:
        raise ValueError(f"idle_steps = {n_idle} must be in [0, n_steps = {n_steps})")
    m = n_steps - n_idle
    usable = [r for r in recordings if len(r) >= m]
    if not usable:
        longest = max((len(r) for r in recordings), default=0)
        raise ValueError(f"no training recording has the {m} points an episode's motion needs "
                         f"({len(recordings)} recordings, the longest has {longest})")
    rec = np.asarray(usable[int(rng.integers(len(usable)))], dtype=np.float64)
    s = int(rng.integers(len(rec) - m + 1))
    return np.concatenate([np.repeat(rec[s:s + 1], n_idle, axis=0), rec[s:s + m]])
