"""Reinforcement learning: NAF as a stable-baselines3 algorithm and its exploration noise."""

from selfconf.rl.naf import NAF, naf_td_target
from selfconf.rl.noise import DecayingOUNoise
from selfconf.rl.policies import MlpPolicy, NAFNetwork, NAFPolicy

__all__ = ["NAF", "DecayingOUNoise", "MlpPolicy", "NAFNetwork", "NAFPolicy", "naf_td_target"]
