"""The NAF training loop every chapter shares (Algorithm 2, Sec 9.4), for one agent or a
population of K, and the artifacts of a training; it knows nothing of chapters (a chapter describes
its trainings as :class:`selfconf.rl.runs.RunSpec`).

One training: ``episodes`` episodes of ``n_steps`` control steps with one gradient step per
environment step. What it leaves behind (:func:`train_population`, per member):

- ``weights.npz``: the Q network's state (online, target, input normaliser), written
  deterministically, so downstream stages depend on an artifact whose bytes repeat;
- ``episodes.json``: one row per training episode (total reward, mean loss, noise scale and the
  task family's :class:`EpisodeStats`: for reaching, RMS(d_t), collision count, minimum
  robot-obstacle distance);
- ``checkpoints/epNNNN.npz`` every ``checkpoint_every`` episodes, when asked (Figure 9.8);
- ``model.zip`` and ``replay_buffer.pkl`` (SB3's own formats, for ``NAF.load`` and
  ``load_replay_buffer``; the zip is made byte-stable by :func:`save_model`, but downstream stages
  still depend on ``weights.npz`` only).

Determinism and resuming: episode k of run ``seed`` is seeded by :func:`episode_seed` (seed, k),
so an episode's scene never depends on the history. Every ``resume_every`` episodes the whole
learner state (weights, optimiser, noise, replay buffer, every RNG) is written to a work folder;
an interrupted training called again with the same configuration continues from there and ends
with the same bytes as an uninterrupted one (a test checks it).
"""

from __future__ import annotations

import pickle
import random
import re
import shutil
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.vec_env import DummyVecEnv
from tqdm import tqdm

from selfconf.artifacts import ArtifactError, reading
from selfconf.config import NAFCfg
from selfconf.io import load_npz, normalize_zip, save_npz, write_json
from selfconf.rl.naf import NAF
from selfconf.rl.noise import DecayingOUNoise
from selfconf.rl.streams import seed_sequence

#: Files of a finished training, relative to its output folder.
WEIGHTS, EPISODES, CHECKPOINTS = "weights.npz", "episodes.json", "checkpoints"
MODEL, BUFFER = "model.zip", "replay_buffer.pkl"
_STATE = "state.pkl"


@dataclass(frozen=True)
class RunPaths:
    """Where one (case, seed) run's artifacts live under ``data_dir`` (one home for the layout;
    dvc.yaml spells the same paths)."""

    data_dir: Path
    case: str
    seed: int
    #: The chapter folder under ``data_dir`` (Chapter 6 runs are named after their cost).
    chapter: str = "ch9"

    @property
    def name(self) -> str:
        return f"{self.case}_s{self.seed}"

    def _at(self, kind: str) -> Path:
        return Path(self.data_dir) / self.chapter / kind / self.name

    @property
    def train(self) -> Path:  # deterministic artifacts (DVC-cached)
        return self._at("train")

    @property
    def models(self) -> Path:  # SB3 model.zip and replay buffer (DVC-cached)
        return self._at("models")

    @property
    def work(self) -> Path:  # resume state, not a DVC output
        return self._at(".resume")

    @property
    def timings(self) -> Path:  # wall time, outside every hashed output
        return self._at("timings").with_suffix(".json")

    @property
    def eval(self) -> Path:
        return self._at("eval").with_suffix(".json")

    @property
    def trace(self) -> Path:
        return self._at("eval").with_suffix(".npz")


def episode_seed(seed: int, episode: int) -> int:
    """The seed of episode ``episode`` of run ``seed`` (independent streams, no overlap)."""
    return int(np.random.SeedSequence([int(seed), int(episode)]).generate_state(1)[0])


class EpisodeSeeding(gym.Wrapper):
    """Seeds every reset from (run seed, episode index) and ignores seeds passed by callers.

    SB3 seeds the first reset with the run seed and never again; here episode k is always the
    same scene, whatever came before, which is what makes a resumed training exact.
    """

    def __init__(self, env: gym.Env, seed: int, episode: int = 0):
        super().__init__(env)
        self.base_seed = int(seed)
        self.episode = int(episode)

    def reset(self, *, seed=None, options=None):
        s = episode_seed(self.base_seed, self.episode)
        self.episode += 1
        return self.env.reset(seed=s, options=options)


class MemberVecEnv(DummyVecEnv):
    """SB3's ``DummyVecEnv`` (environment k steps member k, one after the other, an environment
    that ends is reset at once), except that ``step`` hands back each environment's own info dict
    rather than a deep copy of all of them (about 30 us per environment and step; a training reads
    an info only in the step that made it). The observations, rewards and dones are SB3's."""

    def step_wait(self):
        for i, env in enumerate(self.envs):
            obs, self.buf_rews[i], terminated, truncated, info = env.step(self.actions[i])
            self.buf_dones[i] = terminated or truncated
            info["TimeLimit.truncated"] = truncated and not terminated
            if self.buf_dones[i]:
                info["terminal_observation"] = obs
                obs, self.reset_infos[i] = env.reset()
            self.buf_infos[i] = info
            self._save_obs(i, obs)
        return self._obs_from_buf(), np.copy(self.buf_rews), np.copy(self.buf_dones), list(self.buf_infos)


class LinearLR:
    """SB3 learning-rate schedule: ``start`` at the beginning of training (progress remaining 1)
    to ``end`` at its end (0), linearly. A class (not a lambda) so that saved models pickle it by
    reference and byte-stably."""

    def __init__(self, start: float, end: float) -> None:
        self.start, self.end = float(start), float(end)

    def __call__(self, progress_remaining: float) -> float:
        return self.end + (self.start - self.end) * progress_remaining

    def __repr__(self) -> str:
        return f"LinearLR({self.start!r}, {self.end!r})"


def learning_rate(n: NAFCfg):
    """Table 9.1's constant eta, or :class:`LinearLR` to ``learning_rate_final``."""
    return n.learning_rate if n.learning_rate_final is None else LinearLR(n.learning_rate, n.learning_rate_final)


def make_naf(n: NAFCfg, env, seed: int, member_seeds: list[int] | None = None, *,
             member_streams: bool = False) -> NAF:
    """NAF with hyperparameters ``n`` and the decaying OU noise of Table 9.1 on ``env``; with
    ``member_seeds`` a population of ``len(member_seeds)`` members on a VecEnv of as many
    environments, member k's noise stream seeded as a single agent of ``member_seeds[k]``, and
    with ``member_streams`` also its initial weights, minibatches and warm-up actions
    (``NAF(member_seeds=...)``: a member independent of its companions; the recorded trainings
    were made without)."""
    if member_streams and member_seeds is None:
        raise ValueError("member_streams needs member_seeds (a population)")
    action_dim = int(np.prod(env.action_space.shape))

    def ou(s: int) -> DecayingOUNoise:
        return DecayingOUNoise.for_action_dim(
            action_dim, sigma=n.noise_sigma, theta=n.noise_theta, scale=n.noise_scale,
            decay=n.noise_decay, seed=seed_sequence(s, "noise"),
        )

    k = 1 if member_seeds is None else len(member_seeds)
    noise = ou(seed) if member_seeds is None else DecayingOUNoise.stack([ou(s) for s in member_seeds])
    return NAF(
        "MlpPolicy", env, learning_rate=learning_rate(n), buffer_size=n.buffer_size,
        learning_starts=n.learning_starts, batch_size=n.batch_size, tau=n.tau, gamma=n.gamma,
        train_freq=1, gradient_steps=n.gradient_steps, action_noise=noise,
        reward_scale=n.reward_scale, normalize_input=n.normalize_input, max_grad_norm=n.max_grad_norm,
        loss=n.loss, n_members=k, member_seeds=list(member_seeds) if member_streams else None, policy_kwargs={"net_arch": list(n.net_arch), "shared_trunk": n.shared_trunk}, seed=int(seed), device="cpu", verbose=0,
    )


def policy_state(model: NAF, member: int | None = None) -> dict[str, np.ndarray]:
    """The policy's tensors (online and target Q networks, normaliser) as numpy arrays; of a
    population, ``member``'s in the layout of a single agent."""
    if member is None:
        state = model.policy.state_dict()
    else:
        state = {**{f"q_net.{k}": v for k, v in model.q_net.member_state(member).items()},
                 **{f"q_net_target.{k}": v for k, v in model.q_net_target.member_state(member).items()}}
    return {k: v.detach().cpu().numpy().copy() for k, v in state.items()}


def save_weights(model: NAF, path, member: int | None = None) -> Path:
    """Write :func:`policy_state` deterministically (same weights -> same bytes)."""
    return save_npz(path, **policy_state(model, member))


def load_weights(model: NAF, path, member: int | None = None) -> NAF:
    """Load a ``weights.npz`` into ``model``'s policy, naming the file if it does not fit; into a
    population, a single agent's file goes to ``member`` (the others keep theirs)."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such weights file (run the training stage first)")
    with reading(path, "weights file (.npz)"):  # a damaged archive, or arrays that are no tensors
        state = {k: torch.as_tensor(v) for k, v in load_npz(path, "weights file (.npz)").items()}
    if member is not None:
        stray = sorted(k for k in state if not k.startswith(("q_net.", "q_net_target.")))
        if stray:
            raise ArtifactError(path, f"weights do not fit member {member} (unexpected: {', '.join(stray[:4])})")
        for prefix, net in (("q_net.", model.q_net), ("q_net_target.", model.q_net_target)):
            part = {k[len(prefix):]: v for k, v in state.items() if k.startswith(prefix)}
            try:
                net.load_member_state(member, part)
            except (KeyError, ValueError) as exc:
                raise ArtifactError(path, f"weights do not fit member {member} ({prefix.rstrip('.')}: {exc})") from None
        return model
    own = model.policy.state_dict()
    missing, extra = sorted(set(own) - set(state)), sorted(set(state) - set(own))
    bad = [k for k in own if k in state and tuple(state[k].shape) != tuple(own[k].shape)]
    if missing or extra or bad:
        detail = "; ".join(
            f"{label}: {', '.join(keys[:4])}{' ...' if len(keys) > 4 else ''}"
            for label, keys in (("missing", missing), ("unexpected", extra),
                                ("shape differs", [f"{k} {tuple(state[k].shape)} vs {tuple(own[k].shape)}" for k in bad]))
            if keys)
        raise ArtifactError(path, f"weights do not fit this network ({detail})")
    model.policy.load_state_dict(state)
    return model


def _strip_addresses(name: str, data: bytes) -> bytes:
    # SB3 writes human-readable reprs ("<function ... at 0x7f...>") beside the serialized values;
    # only the reprs carry addresses, and loading reads the serialized values.
    return re.sub(rb" at 0x[0-9a-f]+", b" at 0x0", data) if name == "data" else data


def save_model(model: NAF, path) -> Path:
    """SB3's ``model.save`` made byte-stable: no wall-clock start time, no memory addresses in the
    descriptive text, fixed zip timestamps."""
    model.save(path, exclude=["start_time"])
    return normalize_zip(path, _strip_addresses)


class EpisodeStats:
    """What a training logs per episode besides reward, mean loss and noise scale (one subclass
    per task family): :meth:`add` sees each step's ``info``, :meth:`row` closes the episode."""

    def reset(self) -> None:
        raise NotImplementedError

    def add(self, info: dict) -> None:
        raise NotImplementedError

    def row(self) -> dict:
        raise NotImplementedError


class ReachingStats(EpisodeStats):
    """Chapter 9: RMS(d_t), collision count, minimum robot-obstacle distance."""

    def reset(self) -> None:
        self._d2, self._n, self._coll, self._min_do = 0.0, 0, 0, np.inf

    def add(self, info: dict) -> None:
        self._d2 += float(info["d_target"]) ** 2
        self._n += 1
        self._coll += int(bool(info["collision"]))
        self._min_do = min(self._min_do, float(info["d_obstacle"]))

    def row(self) -> dict:
        return {"rms_dt": float(np.sqrt(self._d2 / self._n)), "collisions": self._coll,
                "min_d_obstacle": self._min_do}


class EpisodeLog(BaseCallback):
    """Per-episode statistics, checkpoints and the resume state of one training, or of the K
    members of a population training (``NAF(n_members=K)``, member k on environment k).

    At every episode end it appends a row per member (episode, reward, mean loss, the ``stats``
    fields, noise scale, and the learner's diagnostics when it logs them). Every
    ``checkpoint_every`` episodes (checkpoint weights, for the members whose ``save_checkpoints``
    is set) and every ``resume_every`` episodes (the full resume state) it writes at the start of
    the next step, after that step's gradient update. ``stop_after`` ends learning after that
    many episodes (what an interruption does; used by tests). The members' episodes have one
    length, so they end together.
    """

    def __init__(self, out_dirs: list[Path], work_dir: Path, key: str, seeders: list[EpisodeSeeding], episodes: int,
                 checkpoint_every: int, resume_every: int, save_checkpoints: list[bool], rows: list[list] | None = None,
                 stop_after: int | None = None, progress: bool = True, desc: str = "",
                 stats: list[EpisodeStats] | None = None):
        super().__init__(verbose=0)
        self.k = len(seeders)
        self.out_dirs, self.work_dir, self.key, self.seeders = out_dirs, work_dir, key, seeders
        self.episodes, self.every, self.save_ckpt = episodes, checkpoint_every, list(save_checkpoints)
        self.resume_every = resume_every
        self.rows = [list(r) for r in rows] if rows else [[] for _ in range(self.k)]
        self.stop_after, self.progress, self.desc = stop_after, progress, desc
        self.stats = [ReachingStats() for _ in range(self.k)] if stats is None else stats
        self._pending = self._stopped = False
        self._reset_episode()

    @property
    def done_episodes(self) -> int:
        return len(self.rows[0])

    def _reset_episode(self):
        self._ret, self._n = np.zeros(self.k), 0
        self._loss_sum, self._loss_n, self._scale = np.zeros(self.k), 0, [float("nan")] * self.k
        for st in self.stats:
            st.reset()

    def _noises(self) -> list:
        noise = self.model.action_noise
        return list(noise.noises) if self.k > 1 else [noise]

    def _on_training_start(self) -> None:
        # SB3's learn() resets the noise once at start; the decay follows episodes, not learn() calls.
        for noise in self._noises():
            noise.episode = self.done_episodes
        self.bar = tqdm(total=self.episodes, initial=self.done_episodes, desc=self.desc, unit="ep",
                        disable=not self.progress, mininterval=2.0, leave=False)

    def _on_rollout_start(self) -> None:
        if self._pending:
            self._pending = False
            self._checkpoint()

    def _losses(self) -> np.ndarray:
        if self.k > 1:
            return np.asarray(self.model.last_train_losses, dtype=float)
        return np.array([getattr(self.model, "last_train_loss", float("nan"))])

    def _on_step(self) -> bool:
        infos, rewards, dones = self.locals["infos"], self.locals["rewards"], self.locals["dones"]
        if self._n == 0:  # the scale this episode's noise was drawn with
            self._scale = [float(n.scale) for n in self._noises()]
        for m in range(self.k):
            self._ret[m] += float(rewards[m])
            self.stats[m].add(infos[m])
        self._n += 1
        losses = self._losses()
        if self.model.num_timesteps > self.model.learning_starts and np.all(np.isfinite(losses)):
            self._loss_sum += losses
            self._loss_n += 1
        if not dones[0]:
            return True
        if not np.all(dones):
            raise RuntimeError("population members' episodes must end together (equal episode lengths)")
        diag = self.model.pop_diagnostics() if getattr(self.model, "log_diagnostics", False) else {}
        for m in range(self.k):
            self.rows[m].append({
                "episode": len(self.rows[m]) + 1, "reward": float(self._ret[m]),
                "loss": float(self._loss_sum[m] / self._loss_n) if self._loss_n else float("nan"),
                **self.stats[m].row(), "noise_scale": self._scale[m],
                **({key: float(v[m]) for key, v in diag.items()} if self.k > 1 else diag),
            })
        self.bar.update(1)
        self.bar.set_postfix(reward=f"{float(np.mean(self._ret)):.4g}", refresh=False)
        ep = self.done_episodes
        if (any(self.save_ckpt) and ep % self.every == 0) or ep % self.resume_every == 0:
            self._pending = True
        self._reset_episode()
        self._stopped = self.stop_after is not None and ep >= self.stop_after
        return not self._stopped

    def _on_training_end(self) -> None:
        self.bar.close()
        # The last episode's checkpoint (its final update is done by now). An interruption
        # (stop_after) leaves its last step unstored: the previous checkpoint stands.
        if self._pending and not self._stopped:
            self._pending = False
            self._checkpoint()

    def _checkpoint(self) -> None:
        ep = self.done_episodes
        if ep % self.every == 0:
            for m, (out_dir, save) in enumerate(zip(self.out_dirs, self.save_ckpt)):
                if save:
                    save_weights(self.model, out_dir / CHECKPOINTS / f"ep{ep:04d}.npz", member=None if self.k == 1 else m)
        if ep >= self.episodes or ep % self.resume_every:
            return  # finished (train() writes the final artifacts), or not a resume point
        tmp = self.work_dir.with_name(self.work_dir.name + ".tmp")
        shutil.rmtree(tmp, ignore_errors=True)
        tmp.mkdir(parents=True)
        self.model.save(tmp / MODEL)
        self.model.save_replay_buffer(tmp / BUFFER)
        episodes = [s.episode for s in self.seeders]
        state = {
            "key": self.key, "rows": self.rows[0] if self.k == 1 else self.rows,
            "env_episode": episodes[0] if self.k == 1 else episodes,
            "np": np.random.get_state(), "torch": torch.get_rng_state(), "py": random.getstate(),
            "action_space": self.model.action_space.np_random.bit_generator.state,
        }
        with open(tmp / _STATE, "wb") as fh:
            pickle.dump(state, fh)
        shutil.rmtree(self.work_dir, ignore_errors=True)
        tmp.replace(self.work_dir)


def _resume(work_dir: Path, key: str, vec, seeders: list[EpisodeSeeding]) -> tuple[NAF, list[list]] | None:
    """The learner saved at the last checkpoint and its rows per member, or None (no state, or
    state of another config)."""
    path = work_dir / _STATE
    if not path.exists():
        return None
    try:
        with open(path, "rb") as fh:
            state = pickle.load(fh)
    except Exception as exc:
        print(f"{path}: unreadable resume state ({exc}); starting afresh")
        return None
    if state.get("key") != key:
        print(f"{work_dir}: resume state is for another configuration; starting afresh")
        return None
    model = NAF.load(work_dir / MODEL, env=vec, device="cpu", force_reset=False)
    model.load_replay_buffer(work_dir / BUFFER)
    np.random.set_state(state["np"])
    torch.set_rng_state(state["torch"])
    random.setstate(state["py"])
    model.action_space.np_random.bit_generator.state = state["action_space"]
    single = len(seeders) == 1
    episodes = [state["env_episode"]] if single else state["env_episode"]
    for seeder, ep in zip(seeders, episodes, strict=True):
        seeder.episode = ep - 1
    obs = vec.reset()  # the scene the saved learner was about to act in
    if not np.array_equal(obs, model._last_obs):
        raise RuntimeError(f"{work_dir}: resumed environment does not match the saved observation")
    rows = [state["rows"]] if single else state["rows"]
    print(f"resuming {work_dir} after episode {len(rows[0])}")
    return model, rows


@dataclass(frozen=True)
class Member:
    """One agent of a population training: its environment (not yet seeded), episode seed,
    artifact folders, ``meta`` for its episodes.json, per-episode statistics and checkpointing."""

    env: gym.Env
    seed: int
    out_dir: Path
    model_dir: Path
    meta: dict
    stats: EpisodeStats
    save_checkpoints: bool = False
    timings_path: Path | None = None


def train_population(members: list[Member], make_model: Callable[[Any], NAF], key: str, *, episodes: int,
                     n_steps: int, work_dir, checkpoint_every: int, resume_every: int, progress: bool = True,
                     stop_after: int | None = None, desc: str = "", diagnostics: bool = False) -> list[list[dict]]:
    """The training loop every chapter shares, for K members at once (one agent: K = 1,
    :func:`selfconf.rl.runs.train`): ``episodes`` episodes of ``n_steps`` steps of each member's
    environment (each reset seeded by :func:`episode_seed` from the member's ``seed``), the learner
    ``make_model(vec_env)`` (``NAF(n_members=K)`` on a VecEnv of the members' environments, member k
    on environment k), exact resume from ``work_dir`` when its state carries the same ``key``;
    ``diagnostics`` logs the learner's diagnostics per episode. The population resumes whole from
    ``work_dir``; at the end each member is exported (``NAF.export_member``) and written to its own
    folders exactly as a single training's artifacts (``weights.npz``, ``episodes.json`` with
    ``meta``, checkpoints; ``model.zip``, ``replay_buffer.pkl``; the wall time to ``timings_path``).
    Returns the rows per member (fewer than ``episodes`` when ``stop_after`` interrupted it; the
    resume state is then in ``work_dir``).
    """
    torch.set_num_threads(1)
    work_dir = Path(work_dir)
    seeders = [EpisodeSeeding(m.env, m.seed) for m in members]
    vec = MemberVecEnv([(lambda s=s: s) for s in seeders])
    resumed = _resume(work_dir, key, vec, seeders)
    if resumed is None:
        for m in members:
            shutil.rmtree(m.out_dir / CHECKPOINTS, ignore_errors=True)
        model, rows = make_model(vec), None
    else:
        model, rows = resumed
    if model.n_members != len(members):
        raise ValueError(f"make_model built {model.n_members} member(s) for {len(members)} environment(s)")
    model.log_diagnostics = diagnostics
    model.set_logger(Logger(folder=None, output_formats=[]))
    total = episodes * n_steps * len(members)  # SB3 counts the transitions of every environment
    log = EpisodeLog([m.out_dir for m in members], work_dir, key, seeders, episodes, checkpoint_every,
                     resume_every, [m.save_checkpoints for m in members], rows, stop_after, progress, desc=desc,
                     stats=[m.stats for m in members])
    t0 = time.perf_counter()
    model.learn(total - model.num_timesteps, callback=log, reset_num_timesteps=resumed is None,
                log_interval=None)
    elapsed = time.perf_counter() - t0
    if log.done_episodes < episodes:
        return log.rows  # interrupted (stop_after): the resume state is in work_dir
    for k, m in enumerate(members):
        agent = model if len(members) == 1 else model.export_member(k)
        m.out_dir.mkdir(parents=True, exist_ok=True)
        m.model_dir.mkdir(parents=True, exist_ok=True)
        save_weights(agent, m.out_dir / WEIGHTS)
        write_json(m.out_dir / EPISODES, {**m.meta, "episodes": log.rows[k]})
        agent._num_timesteps_at_start = 0  # SB3's fps bookkeeping: a resumed run saves as an uninterrupted one
        save_model(agent, m.model_dir / MODEL)
        agent.save_replay_buffer(m.model_dir / BUFFER)
        if m.timings_path is not None:  # outside every hashed output (architecture.md, Determinism)
            extra = {} if len(members) == 1 else {"population": len(members)}
            write_json(m.timings_path, {**m.meta, "seconds": elapsed, "steps": episodes * n_steps,
                                        "resumed": resumed is not None, **extra})
    shutil.rmtree(work_dir, ignore_errors=True)
    return log.rows


def read_episodes(path) -> list[dict[str, Any]]:
    """The rows of an ``episodes.json``."""
    from selfconf.io import read_json

    return read_json(path)["episodes"]
