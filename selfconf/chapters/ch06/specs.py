"""Chapter 6: training and validation of the NAF switching block (Secs 6.3-6.4).

One training = one (cost, seed): ``ch6.episodes`` episodes of 99 decisions on random TVPs
(:func:`run_spec`: the same artifacts, seeding and exact resume as Chapter 9) under
``<data_dir>/ch6/``; a cost's seeds train as one population
(:mod:`selfconf.chapters.ch06.population`), as Chapter 9's case's seeds do. Validation
(:func:`validate`) runs the greedy policy on the predefined trajectories of ``ch6.validation`` and
on ``n_random`` random ones (the same for every cost and seed: paired comparisons), and :func:`fixed_structure` runs the always-decentralized
and always-centralized baselines on the same set.

Run names are ``cost<cost as written in params.yaml>`` (``cost0``, ``cost50``, ``cost200``), the
way dvc.yaml spells them.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import numpy as np

from selfconf.config import Params
from selfconf.envs import ism_switching as sw
from selfconf.rl.runs import RunSpec
from selfconf.rl.training import EpisodeStats, RunPaths

CHAPTER = "ch6"
#: Signals of the figure trajectory's simulation trace kept by :func:`validate`.
TRACE_SIGNALS = ("t", "sigma", "q", "qd", "qdd", "qr", "qdr", "qddr", "tau", "eta")
#: Fixed-structure baselines: name -> action.
FIXED = {"decentralized": 1.0, "centralized": 2.0}


def parse_cost(p: Params, text: str) -> float:
    """The cost named on a command line (as dvc.yaml writes it), checked against ``ch6.costs``."""
    for c in p.ch6.costs:
        if cost_text(c) == text:
            return float(c)
    raise ValueError(f"--cost {text!r} is not one of ch6.costs {[cost_text(c) for c in p.ch6.costs]}")


def cost_text(cost) -> str:
    """A cost of ``ch6.costs`` as run names and dvc.yaml spell it (``str`` of the params value)."""
    return str(cost)


def run_paths(data_dir, cost_text: str, seed: int) -> RunPaths:
    """Where run (cost, seed) lives: ``<data_dir>/ch6/<kind>/cost<cost>_s<seed>``."""
    return RunPaths(Path(data_dir), f"cost{cost_text}", int(seed), chapter=CHAPTER)


def make_gym(p: Params, cost: float, seed: int, **kw):
    """The Gymnasium view of the switching task for ``cost`` (one home for configs -> env)."""
    return sw.make_gym_env(p.ch5.comau, p.ch6, cost, seed, **kw)


class SwitchingStats(EpisodeStats):
    """Per episode: fraction of decisions that chose the centralized structure, number of switches
    and the mean of each reward term of (6.17)."""

    TERMS = ("r_tau", "r_e", "r_ed", "r_edd")

    def reset(self) -> None:
        self._n, self._cen, self._sw = 0, 0, 0
        self._terms = dict.fromkeys(self.TERMS, 0.0)

    def add(self, info: dict) -> None:
        self._n += 1
        self._cen += int(info["sigma"] == sw.CENTRALIZED)
        self._sw += int(bool(info["switched"]))
        for k in self.TERMS:
            self._terms[k] += float(info[k])

    def row(self) -> dict:
        return {"fraction_centralized": self._cen / self._n, "switches": self._sw,
                **{k: v / self._n for k, v in self._terms.items()}}


def run_spec(p: Params, cost_text: str, seed: int) -> RunSpec:
    """The training of the switching policy for cost ``cost_text`` (as dvc.yaml spells it) with ``seed``."""
    cost = parse_cost(p, cost_text)
    cfg, c = p.ch6, p.ch5.comau
    return RunSpec(
        paths=run_paths(p.data_dir, cost_text, seed), seed=seed, make_env=lambda s: make_gym(p, cost, s), naf=cfg.naf,
        episodes=cfg.episodes, n_steps=cfg.episode.n_decisions - 1,
        shaping={"cost": cost, "reward": cfg.reward, "episode": cfg.episode, "robot": c.robot, "control": c.control,
                 "sim": c.sim, "cruise_factor": c.cruise_factor},
        meta={"cost": cost, "seed": seed}, stage="ch6_train", checkpoint_every=cfg.resume_every,
        resume_every=cfg.resume_every, desc=f"cost {cost_text} seed {seed}", stats=SwitchingStats)


# ------------------------------------------------------------------------------------------------
# Validation
# ------------------------------------------------------------------------------------------------
def validation_set(p: Params) -> dict[str, sw.EpisodeSpec]:
    """The predefined trajectories of ``ch6.validation`` then ``random_<i>``, drawn like training
    episodes from seeds ``seed_offset + i`` (independent of the run: the same set for all runs)."""
    v = p.ch6.validation
    out = {name: sw.EpisodeSpec.from_cfg(t) for name, t in v.trajectories.items()}
    for i in range(v.n_random):
        out[f"random_{i:02d}"] = sw.sample_episode(np.random.default_rng(v.seed_offset + i), p.ch6)
    return out


def rollout(p: Params, cost: float, trajectory, act: Callable[[np.ndarray], np.ndarray],
            trace_every: int = 0) -> dict:
    """One validation episode on ``trajectory`` with actions ``act(obs)``: total reward, fraction
    centralized, switches (``switches`` counts the first decision against the random initial
    structure, ``policy_switches`` only changes between the agent's decisions), mean reward terms, per-decision sigma and reward, and (with
    ``trace_every``) the simulation trace."""
    env = make_gym(p, cost, 0, trajectory=trajectory, trace_every=trace_every)
    obs, _ = env.reset(seed=0)
    physics = env.dm_env.physics
    spec = env.dm_env.task.spec
    sigmas, rewards, infos = [], [], []
    done = False
    while not done:
        obs, r, term, trunc, info = env.step(act(obs))
        sigmas.append(info["sigma"])
        rewards.append(r)
        infos.append(info)
        done = term or trunc
    sig = np.array(sigmas)
    res = {
        "reward": float(np.sum(rewards)), "fraction_centralized": float(np.mean(sig == sw.CENTRALIZED)),
        "switches": int(sum(i["switched"] for i in infos)), "sigma0": int(spec.sigma0),
        # between the agent's own decisions: without the first one, which may undo the random sigma0
        "policy_switches": int(np.count_nonzero(np.diff(sig))),
        **{k: float(np.mean([i[k] for i in infos])) for k in SwitchingStats.TERMS},
        "decision_sigma": sig, "decision_reward": np.array(rewards),
    }
    if trace_every:
        res["trace"] = physics.trace()
    return res


def _summaries(runs: dict[str, dict]) -> dict:
    scal = ("reward", "fraction_centralized", "switches", "policy_switches", "sigma0", *SwitchingStats.TERMS)
    per = {name: {k: r[k] for k in scal} for name, r in runs.items()}
    mean = {k: float(np.mean([r[k] for r in per.values()])) for k in scal if k != "sigma0"}
    return {"trajectories": per, "mean": mean}


def validate(p: Params, cost: float, act: Callable[[np.ndarray], np.ndarray], progress=None,
             trajectories: dict[str, sw.EpisodeSpec] | None = None) -> tuple[dict, dict]:
    """Validation of one policy on ``trajectories`` (default :func:`validation_set`): (JSON-able
    summary, arrays of the figure trajectory: per-decision sigma and reward, and its simulation
    trace every ``trace_every`` steps)."""
    v = p.ch6.validation
    runs, arrays = {}, {}
    for name, traj in (validation_set(p) if trajectories is None else trajectories).items():
        figure = name == v.figure_trajectory
        res = rollout(p, cost, traj, act, trace_every=v.trace_every if figure else 0)
        if figure:
            arrays = {"decision_sigma": res["decision_sigma"], "decision_reward": res["decision_reward"],
                      **{f"trace_{k}": a for k, a in res["trace"].items() if k in TRACE_SIGNALS}}
        runs[name] = res
        if progress is not None:
            progress.update(1)
    return _summaries(runs), arrays


def fixed_structure(p: Params, cost: float, structure: str) -> tuple[dict, dict]:
    """:func:`validate` for the policy that always chooses ``structure`` (``decentralized`` or
    ``centralized``) on the same episodes as the agents: after the same random first interval, so
    that its reward compares with theirs."""
    a = np.array([FIXED[structure]], dtype=np.float32)
    return validate(p, cost, lambda obs: a)
