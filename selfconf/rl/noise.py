"""Exploration noise of Algorithm 2: an Ornstein-Uhlenbeck process whose scale decays per episode.

Table 9.1 gives the noise type (Ornstein-Uhlenbeck), a noise scale of 1 and a noise decay factor of
0.01; Sec 3.3.2 says the decay factor "rules the speed at which the absolute noise value decays during
the training activity". The thesis does not write the law down. Our reading (an assumption, recorded
here and in the deviations): the scale decays geometrically per episode,

    scale_e = scale0 * (1 - decay) ** e,

with e the number of episodes ended so far (``reset()`` calls; SB3 calls ``reset`` at every episode
end). With the thesis' values the noise is 0.99 ** 100 = 37 % of its initial size after 100 episodes
and 0.4 % after the 550 episodes of Sec 9.4.

The OU parameters theta, sigma, dt are not in the thesis. Defaults are the DDPG paper's theta=0.15,
sigma=0.2 (Lillicrap et al. 2016) with dt=1, i.e. one OU step per environment step (SB3's own
``OrnsteinUhlenbeckActionNoise`` defaults to dt=1e-2, which makes the noise a slow random walk of
std ~0.03 per step). The noise lives in SB3's scaled action space [-1, 1].
"""

from __future__ import annotations

import copy

import numpy as np
from numpy.typing import ArrayLike, DTypeLike
from stable_baselines3.common.noise import ActionNoise, VectorizedActionNoise


class DecayingOUNoise(ActionNoise):
    """Ornstein-Uhlenbeck noise times a per-episode geometrically decaying scale.

    Each call advances the OU state
    ``x <- x + theta * (mean - x) * dt + sigma * sqrt(dt) * N(0, I)`` and returns ``scale_e * x``,
    where ``scale_e = scale * (1 - decay) ** episode`` (see the module docstring for why).
    ``reset()`` ends an episode: the OU state returns to ``initial_noise`` (zero by default) and
    ``episode`` grows by one.

    Randomness comes only from this object's own ``numpy.random.Generator``, seeded at construction
    (no global ``np.random``). A ``copy.deepcopy`` or a pickle round-trip copies the generator state,
    so the copy continues the very same sequence as the original would have.

    SB3 also calls ``reset()`` where no episode ends, and each call counts here: at the start of every
    ``learn()``, and once per copy when ``VectorizedActionNoise(noise, n)`` is built (which also
    deep-copies the noise, so every environment would get the *same* sequence). ``NAF`` undoes the
    learn-start count and vectorises with :meth:`vectorized` (independent streams, count kept); with
    other SB3 algorithms each ``learn()`` call costs one extra decay step.

    :param mean: OU mean (an array of the action shape)
    :param sigma: OU diffusion, scalar or per action (scaled action units per sqrt(time))
    :param theta: OU mean-reversion rate
    :param dt: OU time step
    :param scale: initial noise scale, Table 9.1 (1)
    :param decay: noise decay factor per episode, Table 9.1 (0.01); 0 keeps the scale constant
    :param initial_noise: OU state after a reset (zeros if None)
    :param seed: seed of the generator (an int, a ``SeedSequence``, or None for fresh entropy)
    :param dtype: dtype of the returned noise
    """

    def __init__(
        self,
        mean: ArrayLike,
        sigma: ArrayLike = 0.2,
        theta: float = 0.15,
        dt: float = 1.0,
        scale: float = 1.0,
        decay: float = 0.01,
        initial_noise: ArrayLike | None = None,
        seed: int | np.random.SeedSequence | None = None,
        dtype: DTypeLike = np.float32,
    ) -> None:
        super().__init__()
        self._mu = np.asarray(mean, dtype=np.float64)
        self._sigma = np.broadcast_to(np.asarray(sigma, dtype=np.float64), self._mu.shape).copy()
        if theta < 0 or dt <= 0 or scale < 0 or not 0 <= decay < 1:
            raise ValueError(f"need theta >= 0, dt > 0, scale >= 0, 0 <= decay < 1 (got {theta=}, {dt=}, {scale=}, {decay=})")
        self._theta = float(theta)
        self._dt = float(dt)
        self.scale0 = float(scale)
        self.decay = float(decay)
        self.initial_noise = None if initial_noise is None else np.broadcast_to(np.asarray(initial_noise, dtype=np.float64), self._mu.shape).copy()
        self._dtype = dtype
        self._seed_seq = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
        self._rng = np.random.default_rng(self._seed_seq)
        self.episode = 0
        self._state = self._initial_state()

    @classmethod
    def for_action_dim(cls, action_dim: int, **kwargs) -> "DecayingOUNoise":
        """A zero-mean noise for an ``action_dim``-dimensional action (other arguments as the constructor)."""
        return cls(np.zeros(action_dim), **kwargs)

    def _initial_state(self) -> np.ndarray:
        return np.zeros_like(self._mu) if self.initial_noise is None else self.initial_noise.copy()

    @property
    def scale(self) -> float:
        """The current scale, ``scale0 * (1 - decay) ** episode``."""
        return self.scale0 * (1.0 - self.decay) ** self.episode

    def __call__(self) -> np.ndarray:
        x = self._state
        x = x + self._theta * (self._mu - x) * self._dt + self._sigma * np.sqrt(self._dt) * self._rng.standard_normal(self._mu.shape)
        self._state = x
        return (self.scale * x).astype(self._dtype)

    def reset(self) -> None:
        """End of an episode: OU state back to its initial value, one more decay step."""
        self._state = self._initial_state()
        self.episode += 1

    def spawn(self, index: int) -> "DecayingOUNoise":
        """An independent copy (same parameters and episode count, its own stream ``index``), deterministic in the seed."""
        child = copy.deepcopy(self)
        seq = np.random.SeedSequence(self._seed_seq.entropy, spawn_key=(*self._seed_seq.spawn_key, index))
        child._seed_seq = seq
        child._rng = np.random.default_rng(seq)
        child._state = self._state.copy()
        return child

    def vectorized(self, n_envs: int) -> VectorizedActionNoise:
        """SB3's ``VectorizedActionNoise`` over ``n_envs`` independent streams, with this noise's episode count.

        Environment i gets ``spawn(i)``; the construction-time ``reset()`` SB3 performs is undone, so
        no decay step is lost.
        """
        vec = VectorizedActionNoise(self, n_envs)
        children = [self.spawn(i) for i in range(n_envs)]
        vec.noises = children  # the setter resets each one
        for child in children:
            child.episode = self.episode
        return vec

    @staticmethod
    def stack(noises: list["DecayingOUNoise"]) -> VectorizedActionNoise:
        """SB3's ``VectorizedActionNoise`` over the given streams (one per environment, e.g. one per
        population member, each seeded as that member's single agent), their episode counts kept."""
        episodes = [n.episode for n in noises]
        vec = VectorizedActionNoise(noises[0], len(noises))
        vec.noises = list(noises)  # the setter resets each one
        for noise, episode in zip(noises, episodes, strict=True):
            noise.episode = episode
        return vec

    def __repr__(self) -> str:
        return (
            f"DecayingOUNoise(mean={self._mu}, sigma={self._sigma}, theta={self._theta}, dt={self._dt}, "
            f"scale0={self.scale0}, decay={self.decay}, episode={self.episode})"
        )
