"""The evaluation protocol of Sec 11.4 and the episodes it is made of.

* 500 target positions spanning the workspace: a ``ProtocolCfg.grid`` of cell centres over the
  production line's surface (where Chapter 9's targets live; ours: a grid, so Figures 11.2-11.4
  show the indices per target as a map);
* each target is run ``n_reps`` (30) times, with a random initial configuration and a random
  initial obstacle position (the scenario's own draws); episode (rep, target) is seeded by
  :func:`episode_seed`, the same for both strategies (paired comparison);
* per episode: the failure rate i_f = 100 * (steps with d_O = 0) / T (11.1) and the reaching
  performance i_t = RMS(d_t) (11.2); also the end-effector spread over the last
  ``JITTER_STEPS`` steps (the "jitter" of Sec 11.4.2), the share of steps under DRL, switches and
  plans.

:func:`run_episodes` runs a batch side by side: one batched policy call per control step for all
episodes (the hybrid uses u_t only where DRL drives), then each arm's step.
"""

from __future__ import annotations

import hashlib
import shutil
from pathlib import Path
from typing import Callable, Sequence

import numpy as np
from tqdm import tqdm

from selfconf.chapters.ch11 import scenarios as S
from selfconf.config import Params
from selfconf.envs.actions import action_bound
from selfconf.io import save_npz
from selfconf.planning.hybrid import DRL, HybridController, SwitchLogic
from selfconf.planning.kinematics import KinematicModel
from selfconf.robots import comau_smart3 as robot

STRATEGIES = ("e2e", "hybrid")
#: Slices of the state (9.4) (and its two-obstacle extension).
Q, QDOT, P_E, P_TARGET = slice(0, 6), slice(6, 12), slice(12, 15), slice(15, 18)
#: Steps at the end of an episode over which the end-effector's spread is measured (2 s).
JITTER_STEPS = 40
#: Per-step traces kept when asked.
TRACE_KEYS = ("d_target", "d_obstacle", "d_obstacle1", "d_obstacle2", "mode", "p_e", "p_target",
              "p_obstacle", "p_obstacle2")


def targets(p: Params) -> np.ndarray:
    """The protocol's target positions (n_x * n_y, 3), m: cell centres of a grid over the line."""
    s, (nx, ny) = p.ch9.scene, p.ch11.protocol.grid
    x = s.line_x + s.line_depth * ((np.arange(nx) + 0.5) / nx - 0.5)
    y = s.line_width * ((np.arange(ny) + 0.5) / ny - 0.5)
    xx, yy = np.meshgrid(x, y, indexing="ij")
    return np.stack([xx.ravel(), yy.ravel(), np.full(xx.size, s.line_height)], axis=1)


def episode_seed(offset: int, rep: int, target: int) -> int:
    """The scene of repetition ``rep`` at target ``target`` (independent streams)."""
    return int(np.random.SeedSequence([int(offset), int(rep), int(target)]).generate_state(1)[0])


def planning_model(p: Params) -> KinematicModel:
    """The hybrid's planning model: the arm without obstacles (Sec 11.2)."""
    return KinematicModel(robot.build_mjcf(p.ch9.scene, p.ch9.env))


def _place_target(env, obs: np.ndarray, target) -> None:
    """Move the episode's target to ``target`` (the draw of the reset is discarded)."""
    env.dm_env.task.place_target(env.dm_env.physics, target)
    obs[P_TARGET] = target


def run_episodes(p: Params, scenario: str, strategy: str, predict: Callable[[np.ndarray], np.ndarray],
                 seeds: Sequence[int], target_points: np.ndarray | None = None, *, random_init: bool = True,
                 weld: bool = False, n_steps: int | None = None, trace: bool = False) -> dict[str, np.ndarray]:
    """One episode per seed of ``scenario`` under ``strategy`` (``e2e``: the policy alone; ``hybrid``:
    Algorithm 3). ``target_points`` (one per seed) replace the scenes' own targets."""
    if strategy not in STRATEGIES:
        raise ValueError(f"strategy must be one of {STRATEGIES}, got {strategy!r}")
    envs = [S.make_env(p, scenario, int(s), random_init=random_init, weld=weld, n_steps=n_steps) for s in seeds]
    n = len(envs)
    obs = np.stack([env.reset(seed=int(s))[0] for env, s in zip(envs, seeds)]).astype(np.float64)
    if target_points is not None:
        for i, env in enumerate(envs):
            _place_target(env, obs[i], target_points[i])
    metric = np.array([env.dm_env.physics.obstacle_distance() for env in envs])
    v_max = robot.velocity_limits()
    v_bound = action_bound(v_max, p.ch9.env.action_bound, "ch9.env.action_bound")
    ctrls = []
    if strategy == "hybrid":
        model = planning_model(p)
        for s in seeds:
            c = HybridController(model, p.ch11.planner, v_max, v_bound, p.ch9.env.control_dt,
                                 SwitchLogic(p.ch11.epsilon, p.ch11.hold_steps))
            c.reset(int(s))
            ctrls.append(c)
    steps = p.ch9.env.n_steps if n_steps is None else n_steps
    d_t, d_o, mode = (np.zeros((n, steps)) for _ in range(3))
    tail = np.zeros((n, min(JITTER_STEPS, steps), 3))  # p_e over the last steps
    tail0 = steps - tail.shape[1]
    keep = {k: [] for k in TRACE_KEYS} if trace else None
    welds = np.zeros(n)
    for k in range(steps):
        u = np.asarray(predict(obs.astype(np.float32)), dtype=np.float64)
        rows = {key: [] for key in TRACE_KEYS} if trace else None
        for i, env in enumerate(envs):
            if ctrls:
                a, mode[i, k] = ctrls[i].act(obs[i, Q], obs[i, QDOT], metric[i], obs[i, P_TARGET], u[i])
            else:
                a, mode[i, k] = u[i], DRL
            o, _, _, _, info = env.step(a)
            obs[i] = o
            metric[i] = info["d_obstacle"]
            d_t[i, k], d_o[i, k] = info["d_target"], info["d_obstacle"]
            if k >= tail0:
                tail[i, k - tail0] = o[P_E]
            welds[i] = info.get("welds", 0)
            if trace:
                ph = env.dm_env.physics
                rows["d_target"].append(info["d_target"])
                rows["d_obstacle"].append(info["d_obstacle"])
                rows["d_obstacle1"].append(info.get("d_obstacle1", info["d_obstacle"]))
                rows["d_obstacle2"].append(info.get("d_obstacle2", np.nan))
                rows["mode"].append(mode[i, k])
                rows["p_e"].append(o[P_E])
                rows["p_target"].append(o[P_TARGET])
                rows["p_obstacle"].append(ph.obstacle_position().copy())
                rows["p_obstacle2"].append(ph.obstacle2_position().copy() if hasattr(ph, "obstacle2_position")
                                           else np.full(3, np.nan))
        if trace:
            for key in TRACE_KEYS:
                keep[key].append(np.array(rows[key]))
    out = {
        "i_f": 100.0 * np.sum(d_o <= 0.0, axis=1) / steps,
        "i_t": np.sqrt(np.mean(d_t**2, axis=1)),
        "final_d_t": d_t[:, -1],
        "min_d_obstacle": d_o.min(axis=1),
        "drl_share": mode.mean(axis=1),
        "switches": np.array([c.logic.switches for c in ctrls], float) if ctrls else np.zeros(n),
        "plans": np.array([c.plans for c in ctrls], float) if ctrls else np.zeros(n),
        "plan_failures": np.array([c.plan_failures for c in ctrls], float) if ctrls else np.zeros(n),
        "ik_failures": np.array([c.ik_failures for c in ctrls], float) if ctrls else np.zeros(n),
        "welds": welds,
        "jitter": np.sqrt(np.mean(np.sum((tail - tail.mean(axis=1, keepdims=True)) ** 2, axis=2), axis=1)),
    }
    if trace:
        out.update({key: np.stack(v, axis=1) for key, v in keep.items()})
    for env in envs:
        env.close()
    return out


#: Per-episode results kept by :func:`evaluate`, arrays (n_reps, n_targets).
RESULT_KEYS = ("i_f", "i_t", "final_d_t", "min_d_obstacle", "drl_share", "switches", "plans",
               "plan_failures", "ik_failures", "jitter")


def shard_reps(p: Params, shard: int) -> range:
    """The repetitions run by ``shard`` (``ch11.protocol.shards``): contiguous blocks of the
    ``n_reps``, so each shard runs whole repetitions in the same batches as one unsharded run, and
    the stacked shards are its results byte for byte, whichever worker ran which shard."""
    cfg = p.ch11.protocol
    n = len(cfg.shards)
    if shard not in cfg.shards:
        raise ValueError(f"shard {shard} is not one of ch11.protocol.shards {list(cfg.shards)}")
    return range(shard * cfg.n_reps // n, (shard + 1) * cfg.n_reps // n)


def eval_dir(p: Params, scenario: str, strategy: str) -> Path:
    """Where the protocol's shards of a scenario and strategy go (``ch11_eval``'s outputs)."""
    return Path(p.data_dir) / "ch11" / "eval" / f"{scenario}_{strategy}"


def shard_path(out_dir, shard: int) -> Path:
    return Path(out_dir) / f"shard{shard}.npz"


def _repetition(p: Params, scenario: str, strategy: str, predict, rep: int, target_idx: np.ndarray,
                random_init: bool, bar) -> dict[str, np.ndarray]:
    """Repetition ``rep``'s episodes at the targets ``target_idx`` of :func:`targets`, in batches of
    ``protocol.batch``: RESULT_KEYS as (n,) arrays."""
    cfg = p.ch11.protocol
    pts = targets(p)
    rows = {k: [] for k in RESULT_KEYS}
    for lo in range(0, len(target_idx), cfg.batch):
        sel = target_idx[lo:lo + cfg.batch]
        seeds = [episode_seed(cfg.seed_offset, rep, int(k)) for k in sel]
        r = run_episodes(p, scenario, strategy, predict, seeds, pts[sel], random_init=random_init)
        for k in RESULT_KEYS:
            rows[k].append(r[k])
        bar.update(len(sel))
    return {k: np.concatenate(v) for k, v in rows.items()}


def evaluate(p: Params, scenario: str, strategy: str, shard: int, *, progress: bool = True) -> dict:
    """One shard of the protocol of a scenario and strategy: the repetitions of
    :func:`shard_reps` x the target grid, in batches of ``protocol.batch`` episodes; each finished
    repetition is kept in ``<data_dir>/ch11/.resume/<scenario>_<strategy>/shard<k>``, so an
    interrupted run resumes there with the same result. Writes ``shard<k>.npz`` in
    :func:`eval_dir` (RESULT_KEYS, arrays (repetitions, n_targets), the repetitions and the
    targets; :func:`load_results` stacks the shards) and returns the shard's per-key means."""
    cfg = p.ch11.protocol
    out_dir = eval_dir(p, scenario, strategy)
    work_dir = Path(p.data_dir) / "ch11" / ".resume" / out_dir.name / f"shard{shard}"
    rep_ids = shard_reps(p, shard)
    predict = S.load_policy(p, scenario)
    pts = targets(p)
    n = len(pts)
    key = f"{scenario}|{strategy}|{p.ch11.model_dump_json()}|{p.ch9.model_dump_json()}"
    tag = hashlib.sha256(key.encode()).hexdigest()[:12]
    work_dir.mkdir(parents=True, exist_ok=True)
    reps = []
    bar = tqdm(total=len(rep_ids) * n, desc=f"ch11 {scenario} {strategy} shard {shard}", disable=not progress, unit="ep")
    for rep in rep_ids:
        path = work_dir / f"rep{rep:03d}_{tag}.npz"
        if path.exists():
            with np.load(path) as z:
                reps.append({k: z[k] for k in RESULT_KEYS})
            bar.update(n)
            continue
        rep_res = _repetition(p, scenario, strategy, predict, rep, np.arange(n), cfg.random_init, bar)
        save_npz(path, **rep_res)
        reps.append(rep_res)
    bar.close()
    res = {k: np.stack([r[k] for r in reps]) for k in RESULT_KEYS}
    out_dir.mkdir(parents=True, exist_ok=True)
    save_npz(shard_path(out_dir, shard), reps=np.asarray(rep_ids, dtype=np.int64), targets=pts, **res)
    shutil.rmtree(work_dir, ignore_errors=True)
    return {k: float(np.mean(v)) for k, v in res.items()}


#: The two starts :func:`start_probe` compares: name -> ``random_init``.
STARTS = {"random": True, "home": False}


def start_probe(p: Params, scenario: str, *, progress: bool = True) -> dict[str, np.ndarray]:
    """The end-to-end policy of ``scenario`` from the protocol's random initial configuration and
    from the home pose (the pose its training started from), on the same scenes (ours, D11.4):
    every ``ch11.start_probe.target_every``-th target of :func:`targets`, repetition 0's scene
    seeds, in batches of ``protocol.batch``. Returns ``<start>_<key>`` (n,) for :data:`STARTS` and
    RESULT_KEYS, and ``targets``, the indices of the targets."""
    idx = np.arange(0, len(targets(p)), p.ch11.start_probe.target_every)
    predict = S.load_policy(p, scenario)
    out = {"targets": idx}
    bar = tqdm(total=len(STARTS) * len(idx), desc=f"{scenario} start probe", disable=not progress, leave=False)
    for name, random_init in STARTS.items():
        res = _repetition(p, scenario, "e2e", predict, 0, idx, random_init, bar)
        out.update({f"{name}_{k}": v for k, v in res.items()})
    bar.close()
    return out


def start_probe_path(p: Params, scenario: str) -> Path:
    """``ch11_start_probe``'s output for ``scenario``."""
    return Path(p.data_dir) / "ch11" / "start_probe" / f"{scenario}.npz"


def load_results(p: Params, scenario: str, strategy: str) -> dict[str, np.ndarray]:
    """Every shard of :func:`eval_dir` stacked in repetition order: RESULT_KEYS as arrays (n_reps,
    n_targets) and the targets, what one unsharded run of the whole protocol gives."""
    out_dir = eval_dir(p, scenario, strategy)
    parts = []
    for shard in p.ch11.protocol.shards:
        path = shard_path(out_dir, shard)
        member = f"ch11_eval@{scenario}-{strategy}-{shard}"
        if not path.exists():
            raise FileNotFoundError(f"{path} not found (made by {member})")
        with np.load(path) as z:
            missing = [k for k in (*RESULT_KEYS, "reps", "targets") if k not in z.files]
            if missing:
                raise ValueError(f"{path}: corrupt or stale, missing {missing} (rerun {member})")
            part = {k: z[k] for k in z.files}
        if list(part["reps"]) != list(shard_reps(p, shard)):
            raise ValueError(f"{path}: holds repetitions {list(part['reps'])}, ch11.protocol asks for "
                             f"{list(shard_reps(p, shard))} (stale; rerun {member})")
        parts.append(part)
    pts = parts[0]["targets"]
    if any(not np.array_equal(q["targets"], pts) for q in parts[1:]):
        raise ValueError(f"{out_dir}: the shards were run on different target grids (stale; rerun ch11_eval)")
    out = {k: np.concatenate([q[k] for q in parts]) for k in RESULT_KEYS}
    out["targets"] = pts
    return out
