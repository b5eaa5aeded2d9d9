"""One NAF training of any chapter (:class:`RunSpec`) and the one runner that trains, resumes and
loads it.

A chapter describes each of its trainings as a :class:`RunSpec`: the environment factory, the NAF
settings, the budget, where the artifacts live, and ``shaping``: every configuration the
environment reads. The resume key is the hash of ``shaping`` together with the NAF settings, the
seed and the budget, so a resume state is only ever continued under the configuration it was
saved with. Chapters 6, 9, 10, 11, 12 and 13 build their specs (``run_spec`` in
:mod:`selfconf.rl.training`, :mod:`selfconf.chapters.ch06.specs`, :mod:`selfconf.chapters.ch10.transfer`,
:mod:`selfconf.chapters.ch11.scenarios`, :mod:`selfconf.chapters.ch12.specs`, :mod:`selfconf.chapters.ch13.specs`) and
hand them here:

- :func:`train` runs one spec through :func:`selfconf.rl.training.train_population` (one agent);
  :meth:`RunSpec.member` makes it a member of a population training;
- :meth:`RunSpec.load` builds the spec's NAF on its environment and loads its ``weights.npz`` (or any
  weights file), naming the stage that makes it when it is missing (:func:`load_agent`, for a policy
  deployed in another scene than its training's);
- :func:`greedy` is the trained agent's deterministic policy mu(x) (Eq. 3.22), batch in, batch out.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any, Callable

import gymnasium as gym
import numpy as np

from selfconf.artifacts import _md5
from selfconf.config import NAFCfg
from selfconf.rl.naf import NAF
from selfconf.rl.training import (WEIGHTS, EpisodeStats, Member, ReachingStats, RunPaths, load_weights, make_naf,
                                  train_population)


def shaping_key(parts: dict[str, Any]) -> str:
    """A short hash of ``parts`` (pydantic models as their dumps): a resume guard."""
    plain = {k: v.model_dump() if hasattr(v, "model_dump") else v for k, v in parts.items()}
    return hashlib.sha256(json.dumps(plain, sort_keys=True, default=list).encode()).hexdigest()[:16]


@dataclass(frozen=True)
class RunSpec:
    """One training: ``episodes`` episodes of ``n_steps`` steps of ``make_env(seed)`` with an agent
    of ``naf``, its artifacts at ``paths``, made by DVC stage ``stage``."""

    paths: RunPaths
    seed: int
    #: env seed -> the Gymnasium environment the agent trains in (and that loading builds it on).
    make_env: Callable[[int], gym.Env]
    naf: NAFCfg
    episodes: int
    n_steps: int
    #: Every configuration ``make_env`` reads (pydantic models or plain values), by name.
    shaping: dict[str, Any]
    #: What the run's episodes.json and timings record beside the rows.
    meta: dict[str, Any]
    stage: str
    checkpoint_every: int
    resume_every: int
    desc: str
    stats: Callable[[], EpisodeStats] = ReachingStats
    #: vec env -> the agent to train, when it is not a fresh ``make_naf(naf, vec, seed)``.
    make_model: Callable[[Any], NAF] | None = field(default=None, compare=False)
    #: The training's starting point (a transfer, Chapter 10): ``start(agent, member)`` prepares the
    #: new agent (``member`` None) or member ``member`` of a population before it learns.
    start: Callable[[NAF, int | None], None] | None = field(default=None, compare=False)
    #: The files ``start`` reads (a transfer's source weights and replay buffer): their bytes enter
    #: :attr:`key`, so a population cache or resume state made from another source is not reused.
    inputs: tuple[Path, ...] = ()

    @cached_property
    def key(self) -> str:
        """The resume guard: a hash of everything that shapes this training (with ``inputs``,
        their md5s: a missing input is an error naming it; computed once per spec, as a population
        reads it for its cache and again for its resume state)."""
        parts = {**self.shaping, "naf": self.naf, "seed": self.seed, "episodes": self.episodes, "n_steps": self.n_steps}
        if self.inputs:
            missing = [str(f) for f in self.inputs if not Path(f).is_file()]
            if missing:
                raise FileNotFoundError(f"{self.paths.name}: its start needs {', '.join(missing)} (train the source run first)")
            parts["inputs"] = {str(f): _md5(Path(f)) for f in self.inputs}
        return shaping_key(parts)

    def new_agent(self, vec) -> NAF:
        model = make_naf(self.naf, vec, self.seed) if self.make_model is None else self.make_model(vec)
        if self.start is not None:
            self.start(model, None)
        return model

    def load(self, weights=None) -> NAF:
        """This run's agent holding ``weights`` (default: the run's own ``weights.npz``)."""
        return load_agent(self.naf, self.make_env(self.seed), self.seed,
                          self.paths.train / WEIGHTS if weights is None else weights, made_by=self.stage)

    def member(self, out_dir: Path | None = None, model_dir: Path | None = None, *, save_checkpoints: bool = False,
               timings: bool = True) -> Member:
        """This run as a member of a population training (its artifacts at ``paths`` unless given)."""
        return Member(self.make_env(self.seed), self.seed, Path(out_dir or self.paths.train),
                      Path(model_dir or self.paths.models), self.meta, self.stats(), save_checkpoints,
                      self.paths.timings if timings else None)


def train(spec: RunSpec, *, save_checkpoints: bool = False, progress: bool = True, stop_after: int | None = None,
          timings: bool = True, diagnostics: bool = False) -> list[dict]:
    """Train ``spec`` (resuming from ``spec.paths.work`` when its state carries ``spec.key``);
    returns the per-episode rows (fewer than ``spec.episodes`` when ``stop_after`` interrupted it)."""
    return train_population([spec.member(save_checkpoints=save_checkpoints, timings=timings)], spec.new_agent,
                            spec.key, episodes=spec.episodes, n_steps=spec.n_steps, work_dir=spec.paths.work,
                            checkpoint_every=spec.checkpoint_every, resume_every=spec.resume_every,
                            progress=progress, stop_after=stop_after, desc=spec.desc, diagnostics=diagnostics)[0]


def load_agent(naf: NAFCfg, env: gym.Env, seed: int, weights, *, made_by: str) -> NAF:
    """A NAF of ``naf`` on ``env`` holding ``weights`` (a ``weights.npz``); a missing file is an
    error naming it and ``made_by``, the stage that makes it."""
    import torch

    torch.set_num_threads(1)
    path = Path(weights)
    if not path.exists():
        raise FileNotFoundError(f"policy weights {path} not found (made by the {made_by} stage)")
    return load_weights(make_naf(naf, env, seed), path)


def greedy(model: NAF) -> Callable[[np.ndarray], np.ndarray]:
    """The deterministic policy mu(x) (Eq. 3.22) of a trained agent, batch in, batch out."""
    return lambda obs: model.predict(obs, deterministic=True)[0]


def population_key(specs: list[RunSpec]) -> str:
    """The resume guard of a population: a hash of its members' keys, in population order."""
    return hashlib.sha256("|".join(s.key for s in specs).encode()).hexdigest()[:16]


def train_together(specs: list[RunSpec], work_dir, members: list[Member] | None = None, *, progress: bool = True,
                   stop_after: int | None = None, desc: str = "", diagnostics: bool = False) -> list[list[dict]]:
    """Train ``specs`` (one NAF setting and budget) as one population ``NAF(n_members=K)``, member k
    seeded and written as the single run ``specs[k]`` (``members``: the same members written
    elsewhere); resumes whole from ``work_dir``. Returns the rows per member."""
    first = specs[0]
    if any((s.naf, s.episodes, s.n_steps) != (first.naf, first.episodes, first.n_steps) for s in specs):
        raise ValueError("a population's members must share their NAF settings and budget")
    if any(s.make_model is not None for s in specs):
        raise ValueError(f"a population builds its members' agents itself: {[s.paths.name for s in specs if s.make_model]} "
                         "bring their own agent (make_model), which train() trains alone")
    seeds = [s.seed for s in specs]

    def population(vec) -> NAF:
        model = make_naf(first.naf, vec, seeds[0], member_seeds=seeds if len(seeds) > 1 else None)
        for k, s in enumerate(specs):  # each member's own start (a transfer into its network and column)
            if s.start is not None:
                s.start(model, k if len(specs) > 1 else None)
        return model

    return train_population(
        members or [s.member() for s in specs], population,
        population_key(specs), episodes=first.episodes, n_steps=first.n_steps, work_dir=work_dir,
        checkpoint_every=first.checkpoint_every, resume_every=first.resume_every, progress=progress,
        stop_after=stop_after, desc=desc, diagnostics=diagnostics)
