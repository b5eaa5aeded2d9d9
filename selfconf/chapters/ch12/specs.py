"""Chapter 12: training of the UR5 teleoperation agent with NAF (Sec 12.2-12.3, Table 12.1) and the
closed-loop runs of a controller on operator references (Secs 12.3.1, 12.5).

Training: ``ch12.episodes`` episodes of ``ch12.env.n_steps`` steps; each episode plays a segment of
the training recordings chosen at random (:func:`selfconf.chapters.ch12.operator.training_reference`: 5 s
idle at its first point, then the motion; :func:`run_spec`), trained by :func:`selfconf.rl.runs.train`
(same artifacts, seeding and exact resume as Chapter 9), under ``<data_dir>/ch12/``.

Runs (:func:`run_references`): any controller (a batch of observations -> a batch of qdot*) on a
list of references, side by side, one call per control step; per run the indices R_n (12.2) over
the whole run and over its first ``first_steps``, R̂_n (12.6), collisions, minimum robot-obstacle
distance and RMS tracking error, and, when asked, the traces behind Figures 12.4-12.7.
"""

from __future__ import annotations

import hashlib
import time
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from selfconf.chapters.ch12.operator import training_reference
from selfconf.config import Ch12Cfg
from selfconf.envs import teleoperation as tel
from selfconf.rl.naf import NAF
from selfconf.rl.runs import RunSpec, load_agent
from selfconf.rl.training import RunPaths

CHAPTER = "ch12"
RUN = "drl"


def run_paths(data_dir, seed: int) -> RunPaths:
    """Where training ``seed`` lives: ``<data_dir>/ch12/<kind>/drl_s<seed>``."""
    return RunPaths(Path(data_dir), RUN, int(seed), chapter=CHAPTER)


def operator_dir(data_dir, name: str) -> Path:
    """``<data_dir>/ch12/operator/<name>``: one operator set's bags (``train``, ``test``,
    ``experiments``, ``fast``), as dvc.yaml spells it."""
    return Path(data_dir) / CHAPTER / "operator" / name


def idle_steps(cfg: Ch12Cfg) -> int:
    """Control steps of the 5 s idle at the start of every reference (Sec 12.3)."""
    return int(round(cfg.operator.idle_s / cfg.env.control_dt))


def data_digest(recordings: Sequence[np.ndarray]) -> str:
    """A hash of the training recordings' values (so a resume state never mixes data sets)."""
    h = hashlib.sha256()
    for r in recordings:
        h.update(np.ascontiguousarray(r, dtype=np.float64).tobytes())
    return h.hexdigest()[:16]


def make_training_env(cfg: Ch12Cfg, recordings: Sequence[np.ndarray], seed: int):
    """The Gymnasium training environment: random segments of ``recordings`` per episode."""
    n, idle = cfg.env.n_steps, idle_steps(cfg)
    recs = [np.asarray(r, dtype=np.float64) for r in recordings]
    return tel.make_gym_env(lambda rng: training_reference(recs, rng, n, idle), n, cfg.scene, cfg.env,
                            cfg.reward, seed)


def run_spec(cfg: Ch12Cfg, recordings: Sequence[np.ndarray], seed: int, paths: RunPaths) -> RunSpec:
    """The training of the teleoperation agent on ``recordings`` with ``seed`` (Sec 12.3), its
    artifacts at ``paths``."""
    return RunSpec(
        paths=paths, seed=seed, make_env=lambda s: make_training_env(cfg, recordings, s), naf=cfg.naf,
        episodes=cfg.episodes, n_steps=cfg.env.n_steps,
        shaping={"reward": cfg.reward, "env": cfg.env, "scene": cfg.scene, "idle_s": cfg.operator.idle_s,
                 "data": data_digest(recordings)},
        meta={"run": RUN, "seed": seed}, stage="ch12_train", checkpoint_every=cfg.episodes,
        resume_every=cfg.resume_every, desc=f"ch12 seed {seed}")


def load_policy(cfg: Ch12Cfg, weights, seed: int = 0) -> NAF:
    """A NAF teleoperation agent holding ``weights`` (a training's ``weights.npz``), on an
    environment that needs no recordings."""
    ref = np.zeros((cfg.env.n_steps, 3))
    env = tel.make_gym_env(tel.fixed_reference(ref), cfg.env.n_steps, cfg.scene, cfg.env, cfg.reward, seed)
    return load_agent(cfg.naf, env, seed, weights, made_by="ch12_train")


#: Slices of the flattened observation (12.1).
Q, P_E, P_TARGET = slice(0, 6), slice(6, 9), slice(9, 12)
#: Per-step traces kept by :func:`run_references` when asked.
TRACE_KEYS = ("action", "p_target", "p_e", "d_obstacle")


def run_references(act: Callable[[np.ndarray], np.ndarray], references: Sequence[np.ndarray], cfg: Ch12Cfg,
                   trace: bool = False) -> tuple[dict[str, np.ndarray], float]:
    """Run ``act`` closed loop on each reference (one episode each, side by side).

    Returns (per-run indices, mean wall time of one ``act`` call per run and step, s). Indices:
    ``R_n`` and ``R_n_first`` (12.2, whole run and first ``cfg.eval.first_steps``), ``Rhat_n``
    (12.6), ``collisions`` (steps with d_O <= 0), ``min_d_obstacle`` (m), ``rms_dt`` (m), ``reward``
    (9.6); with ``trace``, arrays (runs, steps, ...) of :data:`TRACE_KEYS`. The wall time is for
    reports only: it never enters a hashed output.
    """
    refs = [np.asarray(r, dtype=np.float64) for r in references]
    n_steps = len(refs[0])
    if any(r.shape != (n_steps, 3) for r in refs):
        raise ValueError(f"references must all have shape ({n_steps}, 3)")
    envs = [tel.make_gym_env(tel.fixed_reference(r), n_steps, cfg.scene, cfg.env, cfg.reward, seed=i)
            for i, r in enumerate(refs)]
    obs = np.stack([env.reset(seed=i)[0] for i, env in enumerate(envs)])
    n = len(envs)
    keys = ("r_n", "r_hat", "reward", "d_target", "d_obstacle")
    per_step = {k: np.zeros((n, n_steps)) for k in keys}
    traces = {k: np.zeros((n, n_steps, 6 if k == "action" else 3 if k != "d_obstacle" else 1)) for k in TRACE_KEYS}
    spent = 0.0
    for k in range(n_steps):
        t0 = time.perf_counter()
        actions = np.asarray(act(obs), dtype=np.float64).reshape(n, 6)
        spent += time.perf_counter() - t0
        for i, env in enumerate(envs):
            o, _, term, trunc, info = env.step(actions[i])
            for key in keys:
                per_step[key][i, k] = info[key]
            if trace:
                traces["action"][i, k] = actions[i]
                physics = env.dm_env.physics  # float64, not the float32 observation
                traces["p_target"][i, k] = physics.target_position()
                traces["p_e"][i, k] = physics.ee_position()
                traces["d_obstacle"][i, k, 0] = info["d_obstacle"]
            obs[i] = o
            if (term or trunc) != (k == n_steps - 1):
                raise RuntimeError(f"run {i} ended at step {k + 1} of {n_steps}")
    first = min(cfg.eval.first_steps, n_steps)
    out = {"R_n": per_step["r_n"].sum(1), "R_n_first": per_step["r_n"][:, :first].sum(1),
           "Rhat_n": per_step["r_hat"].sum(1), "reward": per_step["reward"].sum(1),
           "collisions": np.sum(per_step["d_obstacle"] <= 0.0, axis=1).astype(float),
           "min_d_obstacle": per_step["d_obstacle"].min(1),
           "rms_dt": np.sqrt(np.mean(per_step["d_target"] ** 2, axis=1))}
    if trace:
        out.update({k: v[..., 0] if k == "d_obstacle" else v for k, v in traces.items()})
    for env in envs:
        env.close()
    return out, spent / (n * n_steps)


def test_policy(act: Callable[[np.ndarray], np.ndarray], references: Sequence[np.ndarray], cfg: Ch12Cfg,
                progress: bool = True, desc: str = "") -> dict:
    """The test of Sec 12.3.1: ``act`` on every reference, ``cfg.eval.batch`` at a time; per-run indices
    of :func:`run_references` (lists, in reference order)."""
    from tqdm import tqdm

    b = cfg.eval.batch
    rows: dict[str, list] = {}
    for start in tqdm(range(0, len(references), b), desc=desc, disable=not progress, leave=False):
        res, _ = run_references(act, references[start:start + b], cfg)
        for k, v in res.items():
            rows.setdefault(k, []).extend(np.asarray(v).tolist())
    return {"n": len(references), "steps": int(len(references[0])), "first_steps": cfg.eval.first_steps,
            "runs": rows}
