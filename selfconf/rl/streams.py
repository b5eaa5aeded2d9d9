"""A training's random streams derived from its seed, one per purpose, so that what a member of a
population draws depends only on its own seed (``NAF(member_seeds=...)``), never on its companions.

    seed_sequence(seed, "noise")      the decaying OU exploration noise (every NAF training)
    seed_sequence(seed, "init")       a population member's initial network weights
    seed_sequence(seed, "minibatch")  a population member's minibatch indices
    seed_sequence(seed, "warmup")     a population member's uniform warm-up actions

A stream is ``numpy.random.SeedSequence([seed, tag])``; the tags are arbitrary constants, fixed
here once: changing one changes every training that uses it.
"""

from __future__ import annotations

import numpy as np
import torch

#: The tag of each purpose's stream (the noise's is the one every recorded training used).
TAGS = {"noise": 0x0A0, "init": 0x1B1, "minibatch": 0x2C2, "warmup": 0x3D3}


def seed_sequence(seed: int, purpose: str) -> np.random.SeedSequence:
    """The stream of ``purpose`` (a key of :data:`TAGS`) of a training seeded ``seed``."""
    if purpose not in TAGS:
        raise KeyError(f"unknown random stream {purpose!r}; the streams are {sorted(TAGS)}")
    return np.random.SeedSequence([int(seed), TAGS[purpose]])


def numpy_generator(seed: int, purpose: str) -> np.random.Generator:
    """A numpy generator on the stream of ``purpose`` (PCG64)."""
    return np.random.default_rng(seed_sequence(seed, purpose))


def torch_generator(seed: int, purpose: str) -> torch.Generator:
    """A CPU torch generator seeded from the stream of ``purpose``."""
    state = int(seed_sequence(seed, purpose).generate_state(1, dtype=np.uint64)[0])
    return torch.Generator().manual_seed(state)
