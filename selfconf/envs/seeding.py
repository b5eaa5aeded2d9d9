"""One source of randomness per task: a ``numpy.random.Generator`` the Gymnasium adapter reseeds."""

from __future__ import annotations

import numpy as np
from dm_control.suite import base


class SeededTask(base.Task):
    """A dm_control ``base.Task`` whose randomness comes only from :attr:`random`, a
    ``numpy.random.Generator`` (dm_control's own ``RandomState`` is never used);
    :func:`selfconf.envs.gym_adapter.DmControlGym.reset` calls :meth:`reseed`."""

    def __init__(self, random: int | np.random.Generator | None = None):
        super().__init__(random=0)  # dm_control's RandomState is replaced by a Generator below
        self.reseed(random)

    @property
    def random(self) -> np.random.Generator:
        """The task's only source of randomness."""
        return self._random

    def reseed(self, seed: int | np.random.Generator | None) -> None:
        """Replace the generator (``numpy.random.default_rng(seed)``, or the Generator given)."""
        self._random = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
