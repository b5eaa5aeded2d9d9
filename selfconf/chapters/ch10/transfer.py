"""Transfer learning for NAF (Chapter 10): model transfer, experience transfer, or both.

* Model transfer (Algorithm 2, line 1): the Q network, online and target, and the input normaliser
  start from a source run's ``weights.npz`` (:func:`transfer_model`).
* Experience transfer (Algorithm 2, line 3): the replay buffer starts with the source run's
  transitions (its ``replay_buffer.pkl``), in a buffer with room for those and the new training's
  own (:func:`transfer_experience`); the new transitions are appended after them, and nothing is
  overwritten while the buffer holds both.

A source whose observation or action shape differs from the target task's stops with an error
naming both shapes; a missing or unreadable source file stops with an error naming the file.
Nothing here ever falls back to an ex-novo training.

``learn()`` restarts SB3's step counter, so ``learning_starts`` (the uniform-random warm-up) would
run again after a transfer: the caller chooses it deliberately (:func:`transfer_start`). Into a
population (``NAF(n_members=K)``), member k's transfer fills its own network and buffer column.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from stable_baselines3.common.buffers import ReplayBuffer

from selfconf.artifacts import read_replay_buffer
from selfconf.rl.naf import NAF
from selfconf.rl.training import load_weights

MODES = ("ex_novo", "model", "experience", "both")


def _check_mode(mode: str) -> None:
    if mode not in MODES:
        raise ValueError(f"transfer mode must be one of {MODES}, got {mode!r}")


def uses_model(mode: str) -> bool:
    _check_mode(mode)
    return mode in ("model", "both")


def uses_experience(mode: str) -> bool:
    _check_mode(mode)
    return mode in ("experience", "both")


def read_buffer(path) -> ReplayBuffer:
    """A source run's ``replay_buffer.pkl`` (:func:`selfconf.artifacts.read_replay_buffer`: an SB3
    replay buffer, checked against DVC's record)."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such replay buffer (train the source run first)")
    return read_replay_buffer(path)


def _shape(space) -> tuple[int, ...]:
    return tuple(int(s) for s in space.shape)


def check_spaces(source: ReplayBuffer, model: NAF, what) -> None:
    """Raise if the source's observation or action shape differs from ``model``'s."""
    for name, src, dst in (("observation", source.obs_shape, _shape(model.observation_space)),
                           ("action", (source.action_dim,), _shape(model.action_space))):
        if tuple(src) != tuple(dst):
            raise ValueError(f"{what}: source {name} shape {tuple(src)} does not match the target task's {tuple(dst)}")


def stored(buf: ReplayBuffer) -> int:
    """Transitions a (single-environment) buffer holds."""
    return buf.buffer_size if buf.full else buf.pos


def transfer_experience(model: NAF, buffer_path, member: int | None = None) -> int:
    """Prefill ``model``'s replay buffer with every transition of ``buffer_path``; returns how many.

    The target buffer must have room for the source's transitions plus the new training's (its
    ``buffer_size`` is the caller's choice); the copy keeps the source's order, and the new
    transitions follow. Into a population (``NAF(n_members=K)``) the source goes to ``member``'s
    column; every member's source must hold as many transitions, and all columns are filled before
    the training stores anything."""
    src = read_buffer(buffer_path)
    check_spaces(src, model, buffer_path)
    dst = model.replay_buffer
    if src.n_envs != 1:
        raise ValueError(f"{buffer_path}: experience transfer needs a single-environment source buffer "
                         f"(it has {src.n_envs})")
    if (member is None) != (model.n_members == 1) or dst.n_envs != model.n_members:
        raise ValueError(f"{buffer_path}: experience transfer into {model.n_members} member(s) needs "
                         f"{'a member' if member is None else 'no member'} to fill ({dst.n_envs} buffer columns)")
    if member is not None and not 0 <= member < model.n_members:
        raise IndexError(f"member {member} of a population of {model.n_members}")
    n = stored(src)
    held = stored(dst)
    if held != 0 and (member is None or held != n):
        raise ValueError(f"{buffer_path}: experience transfer must happen before the target training stores anything"
                         + ("" if member is None else f" (the buffer holds {held}; this source has {n}, and every "
                                                       "member's source must hold as many)"))
    if n >= dst.buffer_size:
        raise ValueError(f"{buffer_path}: {n} source transitions leave no room in a buffer of {dst.buffer_size}")
    order = np.arange(n) if not src.full else (np.arange(n) + src.pos) % n  # oldest first
    col = 0 if member is None else member
    for name in ("observations", "next_observations", "actions", "rewards", "dones", "timeouts"):
        getattr(dst, name)[:n, col] = getattr(src, name)[order, 0]
    dst.pos, dst.full = n, False
    return n


def transfer_model(model: NAF, weights_path, member: int | None = None) -> NAF:
    """Start ``model``'s Q network (online and target) and normaliser from ``weights_path``
    (:func:`selfconf.rl.training.load_weights` names the file and any tensor that does not fit);
    into a population, ``member``'s."""
    return load_weights(model, weights_path, member=member)


def transfer_start(mode: str, weights_path=None, buffer_path=None, learning_starts: int = 0):
    """``mode``'s transfer as a training's start (:attr:`selfconf.rl.runs.RunSpec.start`):
    ``start(model, member)`` transfers into the new agent (``member`` None) or member ``member``
    of a population, and ``learning_starts`` (per member) replaces the agent's warm-up (learn()
    restarts its counter). Returns ``(start, info)``; ``info`` receives how many transitions were
    transferred (None for ``ex_novo``: nothing to start from)."""
    _check_mode(mode)
    if mode == "ex_novo":
        return None, {"mode": mode, "transitions": 0}
    if uses_model(mode) and weights_path is None:
        raise ValueError(f"transfer mode {mode!r} needs the source's weights.npz")
    if uses_experience(mode) and buffer_path is None:
        raise ValueError(f"transfer mode {mode!r} needs the source's replay_buffer.pkl")
    info: dict = {"mode": mode, "transitions": 0}

    def start(model: NAF, member: int | None) -> None:
        if uses_model(mode):
            transfer_model(model, weights_path, member)
        if uses_experience(mode):
            info["transitions"] = transfer_experience(model, buffer_path, member)
        model.learning_starts = int(learning_starts) * model.n_members  # SB3 counts every member's steps

    return start, info


# ------------------------------------------------------------------------------------------------
# Chapter 10 trainings
# ------------------------------------------------------------------------------------------------
CHAPTER = "ch10"


def run_paths(data_dir, target: str, source: str | None, mode: str, seed: int):
    """Where a Chapter 10 run lives: ``<data_dir>/ch10/<kind>/<target>_from_<source>_<mode>_s<seed>``,
    or ``<target>_ex_novo_s<seed>`` for a new case trained from scratch."""
    from selfconf.rl.training import RunPaths

    _check_mode(mode)
    name = f"{target}_ex_novo" if mode == "ex_novo" else f"{target}_from_{source}_{mode}"
    return RunPaths(Path(data_dir), name, int(seed), chapter=CHAPTER)


def transfer_config(p, mode: str):
    """The Chapter 9 configuration a Chapter 10 run trains with: ``ch9`` with ``ch10.cases``
    added, and room in the replay buffer for the source's transitions when experience is
    transferred."""
    cfg = p.ch9.model_copy(update={"cases": {**p.ch9.cases, **p.ch10.cases}})
    if uses_experience(mode):
        cfg = cfg.model_copy(update={"naf": cfg.naf.model_copy(update={"buffer_size": p.ch10.experience_buffer_size})})
    return cfg


def source_of(p, target: str) -> str:
    """The Chapter 9 case a Table 10.2 case is transferred from (``ch10.table_10_2``)."""
    for run in p.ch10.table_10_2:
        if run.case == target:
            return run.source
    raise KeyError(f"{target!r} is not a case of ch10.table_10_2 ({[r.case for r in p.ch10.table_10_2]})")


def run_spec(p, target: str, source: str | None, mode: str, seed: int):
    """The training of case ``target`` (of ``ch9.cases`` or ``ch10.cases``) with ``seed`` and
    Chapter 9's settings, starting from source run ``<source>_s<seed>`` of Chapter 9 by ``mode``
    (Sec 10.1), or from scratch (``ex_novo``, the new cases of Sec 10.2 only: Chapter 9's own are
    its trainings). Artifacts as a Chapter 9 training, under ``<data_dir>/ch10/``."""
    from dataclasses import replace

    from selfconf.chapters.ch09.specs import run_spec as ch9_spec
    from selfconf.rl.training import RunPaths

    _check_mode(mode)
    cfg = transfer_config(p, mode)
    if target not in cfg.cases:
        raise KeyError(f"unknown case {target!r}; params.yaml has ch9.cases {sorted(p.ch9.cases)} and ch10.cases {sorted(p.ch10.cases)}")
    if mode == "ex_novo":
        if target in p.ch9.cases:
            raise ValueError(f"ex-novo {target} is Chapter 9's own training (data/ch9); nothing to train here")
        source = None
    elif source not in p.ch9.cases:
        raise KeyError(f"source {source!r} is not one of ch9.cases {sorted(p.ch9.cases)}")
    out = run_paths(p.data_dir, target, source, mode, seed)
    stage = "ch10_ex_novo" if source is None else "ch10_transfer" if target in p.ch9.cases else "ch10_scalability"
    base = ch9_spec(cfg, out, case=target, stage=stage)
    ls = p.ch10.learning_starts_after_transfer
    inputs: tuple[Path, ...] = ()
    if source is None:
        start, _ = transfer_start(mode)
    else:
        src = RunPaths(Path(p.data_dir), source, seed)
        weights, buffer = src.train / "weights.npz", src.models / "replay_buffer.pkl"
        start, _ = transfer_start(mode, weights, buffer, learning_starts=ls)
        inputs = (*((weights,) if uses_model(mode) else ()), *((buffer,) if uses_experience(mode) else ()))
    return replace(base, start=start, inputs=inputs,
                   shaping={**base.shaping, "source": source, "mode": mode, "learning_starts_after_transfer": ls},
                   meta={"case": target, "seed": seed, "source": source, "mode": mode},
                   desc=f"{target} {'ex novo' if source is None else f'from {source} ({mode})'} seed {seed}")

