"""Normalized Advantage Functions (NAF, Gu et al. 2016) as a stable-baselines3 algorithm (Sec 3.3.1, Algorithm 2).

Used like SB3's built-ins::

    model = NAF("MlpPolicy", "Pendulum-v1", seed=0).learn(20_000)
    model.save("naf.zip"); model = NAF.load("naf.zip")

The update is :meth:`NAF.train`; the networks are in :mod:`selfconf.rl.policies`.
"""

from __future__ import annotations

import copy
import math
import random
from pathlib import Path
from typing import Any, ClassVar, TypeVar

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.noise import ActionNoise, VectorizedActionNoise
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv, MaybeCallback, Schedule
from torch.nn import functional as F
from torch.optim import optimizer as torch_optimizer
from torch.optim.optimizer import _get_scalar_dtype

from selfconf.artifacts import reading, verify_recorded
from selfconf.rl.noise import DecayingOUNoise
from selfconf.rl.policies import MlpPolicy, NAFNetwork, NAFPolicy, check_member_seeds
from selfconf.rl.streams import numpy_generator

SelfNAF = TypeVar("SelfNAF", bound="NAF")

#: ``action_noise`` value that builds the default exploration noise (see ``NAF``).
DEFAULT_NOISE = "default"


def naf_td_target(
    rewards: th.Tensor,
    dones: th.Tensor,
    next_values: th.Tensor,
    gamma: float | th.Tensor,
    reward_scale: float = 1.0,
) -> th.Tensor:
    """Algorithm 2's target y = reward_scale * r + gamma * (1 - done) * V_target(x').

    ``done`` is a true termination (SB3 already separates time-limit truncations), so a terminal
    transition has y = reward_scale * r. ``gamma`` may be a per-sample tensor (n-step returns).
    """
    return reward_scale * rewards + gamma * (1.0 - dones) * next_values


class NAF(OffPolicyAlgorithm):
    """Normalized Advantage Functions: continuous Q-learning with Q = A + V, A quadratic in u.

    Paper: Gu, Lillicrap, Sutskever, Levine, "Continuous Deep Q-Learning with Model-based
    Acceleration", ICML 2016 (https://arxiv.org/abs/1603.00748); thesis Sec 3.3.1, Algorithm 2.

    One gradient step (Algorithm 2): sample a minibatch, update the input normaliser with it (if
    enabled), y = reward_scale * r + gamma * (1 - done) * V_target(x') under no_grad, minimise
    MSE(Q(x, u), y) (Eq 3.15) with Adam and gradient-norm clipping, then the soft target update
    theta_TAR <- tau * theta + (1 - tau) * theta_TAR after *every* gradient step (the thesis'
    "(1 + tau)" in Algorithm 2 is a typo), copying the normaliser statistics too.

    Defaults are chosen for a generic continuous-control task of a few 1e4 steps: on Pendulum-v1,
    15k steps, 3 seeds, ``NAF("MlpPolicy", "Pendulum-v1")`` evaluates at -161 against TD3's -144
    with the same network and batch (benchmarks/bench_naf_pendulum.py); the thesis' own values (Table 9.1:
    lr 1e-3, gamma 0.99, tau 1e-3, OU noise of scale 1 and decay 0.01) come from ``selfconf.config.NAFCfg``.

    Speed: one gradient step of a (256, 256) network, batch 128, 22-dim observation, 6-dim action
    costs about 3 ms on one (shared, loaded) CPU core, so 198k steps with one update each take
    ~10-15 min; ``torch.set_num_threads(1)`` is the caller's business (more threads do not help
    networks this small and make runs compete for cores).

    :param policy: the policy model to use ("MlpPolicy" or ``NAFPolicy``)
    :param env: the environment to learn from (if registered in Gym, can be str)
    :param learning_rate: Adam learning rate eta, or a schedule of the remaining progress (1e-3:
        Table 9.1, also SB3's TD3 default)
    :param buffer_size: replay buffer capacity (1e6, as SB3)
    :param learning_starts: uniformly random actions for this many steps before learning starts
        (100, SB3's TD3 default). SB3 compares it with ``num_timesteps``, which ``learn()`` resets
        unless ``reset_num_timesteps=False``: set it deliberately when continuing from a loaded buffer.
    :param batch_size: minibatch size (128; NAF paper's 64 learns slower here)
    :param tau: soft target update coefficient (0.005, SB3's TD3 default; the thesis' 1e-3 suits its
        2e5-step trainings, but makes a 1.5e4-step run lag)
    :param gamma: discount factor (0.99, Table 9.1)
    :param train_freq: update the model every ``train_freq`` steps, or a tuple like ``(2, "episode")``
        (1 step, as Algorithm 2)
    :param gradient_steps: gradient steps per rollout (1 per environment step, as Algorithm 2;
        -1: as many as environment steps in the rollout)
    :param action_noise: exploration noise added to mu in the scaled action space. ``"default"``
        builds ``DecayingOUNoise`` with Table 9.1's scale 1 and decay 0.01 and theta=0.15, sigma=0.2,
        dt=1 (DDPG's OU values), seeded from ``seed``; ``None`` means no noise (SB3 semantics); any
        ``ActionNoise`` is used as given. With several environments a ``DecayingOUNoise`` gets one
        independent stream per environment (``DecayingOUNoise.vectorized``).
    :param reward_scale: multiplies the reward in the target; Q and V are in scaled reward units.
        NAF needs it more than TD3: with |Q| of O(100) or more the V head's early error pushes mu
        (shared trunk) into tanh saturation, P collapses and mu stays stuck. 0.01 suits per-step
        rewards of O(1-10) (Pendulum: mean of the last 10 of 15k-step episodes, seed 0, -1453 with
        1.0, -305 with 0.1, -224 with 0.01); the thesis task's rewards are O(1e3) per step.
    :param normalize_input: running mean/variance normalisation of the observations inside the
        network, updated from every sampled minibatch (Algorithm 2's "normalize the mini batch")
    :param max_grad_norm: gradient-norm clipping bound (10, SB3's DQN default)
    :param loss: "mse" (Eq 3.15, default) or "smooth_l1" (Huber)
    :param n_members: K > 1 trains a population of K independent agents in lockstep on a VecEnv of
        K environments: member k acts on env k, with its own network, target network, input
        normaliser, replay-buffer column (``buffer_size`` transitions each), minibatch, gradient-norm
        clip and noise stream (``learning_starts`` counts each member's own steps). One batched
        update serves all members; the loss is the sum of the members' losses, so their gradients
        never mix (Adam is elementwise). :meth:`export_member` gives member k as an ordinary NAF.
        K = 1 (default) is the single agent.
    :param member_seeds: a population only: one seed per member, from which member k draws its
        initial weights, minibatch indices and uniform warm-up actions (the ``"init"``,
        ``"minibatch"`` and ``"warmup"`` streams of :mod:`selfconf.rl.streams`), so that what a
        member learns does not depend on its companions: the same member in another population, or
        at another position, trains to the same bytes where the batched kernels are exact per member
        (its environment and noise are its own already). None (default): those draws come, for all
        K at once, from torch's and numpy's global generators and the action space's (seeded by
        ``seed``), so a member's bytes depend on the whole population.
    :param log_diagnostics: accumulate, per gradient step, what shows a diverging NAF (the mean
        of V(x) and of the target y, the share of mu's components within 1% of the action bound,
        the share of L's diagonal at its clamps, the trace of P, the pre-clip gradient norm);
        :meth:`pop_diagnostics` returns their means since the last call. Changes no result.
    :param replay_buffer_class: replay buffer class (None: SB3's choice)
    :param replay_buffer_kwargs: keyword arguments of the replay buffer
    :param optimize_memory_usage: SB3's memory-efficient replay buffer variant
    :param n_steps: n-step returns (SB3's ``NStepReplayBuffer``); 1 is Algorithm 2
    :param policy_kwargs: arguments of ``NAFPolicy`` (net_arch, activation_fn, obs_clip, L bounds, ...)
    :param stats_window_size: episodes averaged in the rollout logs
    :param tensorboard_log: tensorboard log location (None: no tensorboard)
    :param verbose: 0 none, 1 info, 2 debug
    :param seed: seed of python, numpy, torch, the action space and the default noise
    :param device: torch device ("cpu": these networks are too small to profit from a GPU)
    :param _init_setup_model: build the networks at construction (SB3 protocol)
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": MlpPolicy}
    policy: NAFPolicy
    q_net: NAFNetwork
    q_net_target: NAFNetwork

    def __init__(
        self,
        policy: str | type[NAFPolicy],
        env: GymEnv | str,
        learning_rate: float | Schedule = 1e-3,
        buffer_size: int = 1_000_000,
        learning_starts: int = 100,
        batch_size: int = 128,
        tau: float = 0.005,
        gamma: float = 0.99,
        train_freq: int | tuple[int, str] = 1,
        gradient_steps: int = 1,
        action_noise: ActionNoise | str | None = DEFAULT_NOISE,
        reward_scale: float = 0.01,
        normalize_input: bool = True,
        max_grad_norm: float = 10.0,
        loss: str = "mse",
        n_members: int = 1,
        member_seeds: list[int] | None = None,
        log_diagnostics: bool = False,
        replay_buffer_class: type[ReplayBuffer] | None = None,
        replay_buffer_kwargs: dict[str, Any] | None = None,
        optimize_memory_usage: bool = False,
        n_steps: int = 1,
        policy_kwargs: dict[str, Any] | None = None,
        stats_window_size: int = 100,
        tensorboard_log: str | None = None,
        verbose: int = 0,
        seed: int | None = None,
        device: th.device | str = "cpu",
        _init_setup_model: bool = True,
    ) -> None:
        if isinstance(action_noise, str) and action_noise != DEFAULT_NOISE:
            raise ValueError(f"action_noise must be an ActionNoise, None or {DEFAULT_NOISE!r} (got {action_noise!r})")
        if loss not in ("mse", "smooth_l1"):
            raise ValueError(f"loss must be 'mse' or 'smooth_l1' (got {loss!r})")
        policy_kwargs = dict(policy_kwargs or {})
        if policy_kwargs.setdefault("normalize_input", normalize_input) != normalize_input:
            raise ValueError("normalize_input given twice with different values (argument and policy_kwargs)")
        n_members = int(n_members)
        if n_members < 1:
            raise ValueError(f"n_members must be >= 1 (got {n_members})")
        if policy_kwargs.setdefault("n_members", n_members) != n_members:
            raise ValueError("n_members given twice with different values (argument and policy_kwargs)")
        check_member_seeds(member_seeds, n_members)
        member_seeds = None if member_seeds is None else [int(s) for s in member_seeds]
        if policy_kwargs.setdefault("member_seeds", member_seeds) != member_seeds:
            raise ValueError("member_seeds given twice with different values (argument and policy_kwargs)")
        if member_seeds is None:
            del policy_kwargs["member_seeds"]  # the policy's default: the zip of a run without them is as before
        if n_members > 1 and n_steps != 1:
            raise ValueError("a population (n_members > 1) uses 1-step returns (n_steps=1)")
        # SB3 counts transitions over all environments: K members of buffer_size / learning_starts each.
        super().__init__(
            policy,
            env,
            learning_rate,
            buffer_size * n_members,
            learning_starts * n_members,
            batch_size,
            tau,
            gamma,
            train_freq,
            gradient_steps,
            action_noise=None,
            replay_buffer_class=replay_buffer_class,
            replay_buffer_kwargs=replay_buffer_kwargs,
            optimize_memory_usage=optimize_memory_usage,
            n_steps=n_steps,
            policy_kwargs=policy_kwargs,
            stats_window_size=stats_window_size,
            tensorboard_log=tensorboard_log,
            verbose=verbose,
            device=device,
            seed=seed,
            sde_support=False,
            supported_action_spaces=(spaces.Box,),
            support_multi_env=True,
        )
        # Resolved in _setup_model (the action space may be unknown yet when loading).
        self.action_noise = action_noise  # type: ignore[assignment]
        self.reward_scale = float(reward_scale)
        self.normalize_input = bool(normalize_input)
        self.max_grad_norm = float(max_grad_norm)
        self.loss = loss
        self.n_members = n_members
        self.member_seeds = member_seeds
        #: Each member's minibatch and warm-up generators (saved with the model: a resume continues them).
        self._minibatch_rngs = None if member_seeds is None else [numpy_generator(s, "minibatch") for s in member_seeds]
        self._warmup_rngs = None if member_seeds is None else [numpy_generator(s, "warmup") for s in member_seeds]
        self.log_diagnostics = bool(log_diagnostics)
        self._diag_sums: dict[str, float] = {}
        self._diag_n = 0
        #: Mean loss of the last ``train()`` call (nan before any), for per-episode loss callbacks.
        self.last_train_loss = float("nan")
        #: The same per member (K values; a population's ``last_train_loss`` is their mean).
        self.last_train_losses = np.full(n_members, np.nan)
        if _init_setup_model:
            self._setup_model()

    def _setup_model(self) -> None:
        super()._setup_model()
        if self.n_members > 1 and self.n_envs != self.n_members:
            raise ValueError(f"a population of {self.n_members} members needs a VecEnv of {self.n_members} "
                             f"environments (one each), got {self.n_envs}")
        self._create_aliases()
        if isinstance(self.action_noise, str):
            dim = int(np.prod(self.action_space.shape))
            self.action_noise = DecayingOUNoise.for_action_dim(
                dim, sigma=0.2, theta=0.15, dt=1.0, scale=1.0, decay=0.01, seed=self.seed
            )

    def _create_aliases(self) -> None:
        self.q_net = self.policy.q_net
        self.q_net_target = self.policy.q_net_target
        self._params = list(self.q_net.parameters())
        self._target_params = list(self.q_net_target.parameters())

    def _setup_learn(
        self,
        total_timesteps: int,
        callback: MaybeCallback = None,
        reset_num_timesteps: bool = True,
        tb_log_name: str = "run",
        progress_bar: bool = False,
    ):
        assert self.env is not None, "You must set the environment before calling learn()"
        if self.env.num_envs > 1 and isinstance(self.action_noise, DecayingOUNoise):
            self.action_noise = self.action_noise.vectorized(self.env.num_envs)
        # SB3 resets the noise at the start of every learn(): that is no episode end, keep the decay count.
        noises = self._decaying_noises()
        episodes = [noise.episode for noise in noises]
        out = super()._setup_learn(total_timesteps, callback, reset_num_timesteps, tb_log_name, progress_bar)
        for noise, episode in zip(noises, episodes, strict=True):
            noise.episode = episode
        return out

    def _decaying_noises(self) -> list[DecayingOUNoise]:
        noise = self.action_noise
        members = noise.noises if isinstance(noise, VectorizedActionNoise) else [noise]
        return [m for m in members if isinstance(m, DecayingOUNoise)]

    @th.no_grad()
    def soft_update(self, tau: float | None = None) -> None:
        """theta_TAR <- tau * theta + (1 - tau) * theta_TAR (Algorithm 2), normaliser statistics copied."""
        tau = self.tau if tau is None else tau
        if self.member_seeds is not None:  # member by member: a lerp rounds by where an element falls in its tensor
            th._foreach_lerp_(self._members(self._target_params), self._members(self._params), tau)
        else:
            th._foreach_lerp_(self._target_params, self._params, tau)  # one call: lerp_ per tensor, bit for bit
        self.q_net_target.copy_normalizer_from(self.q_net)

    def train(self, gradient_steps: int, batch_size: int = 128) -> None:
        """``gradient_steps`` NAF updates (Algorithm 2's inner loop), each followed by the soft target update."""
        if self.n_members > 1:
            return self._train_population(gradient_steps, batch_size)
        self.policy.set_training_mode(True)
        self._update_learning_rate(self.policy.optimizer)
        loss_fn = F.mse_loss if self.loss == "mse" else F.smooth_l1_loss
        flat = self.policy.flat_obs
        plain = self._plain_buffer()
        losses = []
        for _ in range(gradient_steps):
            if plain:  # SB3's sample, bit for bit (the same draws), without its fancy indexing
                obs, actions, next_obs, dones, rewards = (x[0] for x in self.sample_members(batch_size))
                gamma = self.gamma
            else:
                data = self.replay_buffer.sample(batch_size, env=self._vec_normalize_env)  # type: ignore[union-attr]
                obs, actions, next_obs, dones, rewards = (data.observations, data.actions, data.next_observations,
                                                          data.dones, data.rewards)
                gamma = data.discounts if data.discounts is not None else self.gamma
            obs, next_obs = flat(obs), flat(next_obs)
            if self.normalize_input:
                self.q_net.update_normalizer(obs)
                self.q_net_target.copy_normalizer_from(self.q_net)
            with th.no_grad():
                target = naf_td_target(rewards, dones, self.q_net_target.value(next_obs), gamma, self.reward_scale)
            v, mu, l_mat = self.q_net(obs)
            q = v + self.q_net.advantage_from(mu, l_mat, actions)  # Q (3.18), as NAFNetwork.q_value
            loss = loss_fn(q, target)
            self._zero_grads()
            loss.backward()
            grad_norm = self._clip_grads()
            self._step_optimizer()
            if self.log_diagnostics:
                self._add_diagnostics(v, mu, l_mat, target, grad_norm)
            self.soft_update()
            losses.append(loss.detach())

        self._n_updates += gradient_steps
        if losses:
            self.last_train_loss = float(th.stack(losses).mean())
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        self.logger.record("train/loss", self.last_train_loss)

    def _sample_action(self, learning_starts: int, action_noise: ActionNoise | None = None,
                       n_envs: int = 1) -> tuple[np.ndarray, np.ndarray]:
        """SB3's action choice; during the uniform warm-up of a population with ``member_seeds``,
        member k's action is drawn from its own generator (SB3 draws every env's from the one
        action space's). Returns the environment's actions and the buffer's (scaled) ones."""
        if self._warmup_rngs is None or self.num_timesteps >= learning_starts:
            return super()._sample_action(learning_starts, action_noise, n_envs)
        space = self.action_space
        if not space.is_bounded():
            raise ValueError("a uniform warm-up needs a bounded action space")
        unscaled = np.stack([rng.uniform(space.low, space.high).astype(space.dtype) for rng in self._warmup_rngs])
        scaled = self.policy.scale_action(unscaled)
        if action_noise is not None:
            scaled = np.clip(scaled + action_noise(), -1, 1)
        return self.policy.unscale_action(scaled), scaled

    def _plain_buffer(self) -> bool:
        """Whether :meth:`sample_members` draws exactly what SB3's ``ReplayBuffer.sample`` would for
        one agent: SB3's own buffer class on one environment, without its memory-saving layout or a
        VecNormalize (its second draw, the environment index, takes nothing from numpy's RNG when
        there is one environment). A subclass (n-step, HER...) keeps its own ``sample``."""
        rb = self.replay_buffer
        return (type(rb) is ReplayBuffer and rb.n_envs == 1 and not rb.optimize_memory_usage
                and self._vec_normalize_env is None)

    def sample_members(self, batch_size: int) -> tuple[th.Tensor, ...]:
        """Member k's minibatch from column k of the replay buffer, for every k: (obs, actions,
        next_obs, dones, rewards), each (K, B, ...); indices uniform over the stored steps."""
        rb = self.replay_buffer
        upper = rb.buffer_size if rb.full else rb.pos
        k = self.n_members
        if self._minibatch_rngs is None:
            idx = np.random.randint(0, upper, size=(k, batch_size))
        else:
            idx = np.stack([rng.integers(0, upper, size=batch_size) for rng in self._minibatch_rngs])
        rows = (idx * k + np.arange(k)[:, None]).ravel()  # (step, member) -> row of the (steps * K, ...) view

        def pick(a: np.ndarray) -> np.ndarray:  # a[idx, member]: one take on rows, several times faster
            return a.reshape(-1, *a.shape[2:]).take(rows, axis=0).reshape(k, batch_size, *a.shape[2:])

        def t(a: np.ndarray) -> th.Tensor:
            return th.as_tensor(a, device=self.device)

        dones = pick(rb.dones) * (1 - pick(rb.timeouts))
        return (t(pick(rb.observations)).float(), t(pick(rb.actions)).float(),
                t(pick(rb.next_observations)).float(), t(dones[..., None]).float(),
                t(pick(rb.rewards)[..., None]).float())

    def _step_optimizer(self) -> None:
        """``self.policy.optimizer.step()``. For torch's fused Adam (the policy's default) with
        nothing hooked on it, its two kernels (``_foreach_add_`` on the step counts, ``_fused_adam_``)
        are called directly with the arguments ``Adam.step`` passes them: the same bits, without
        the optimiser's per-call wrapping (about 30 us a step). The first step, which creates
        Adam's state, and any other optimiser go through ``step()``.

        With ``member_seeds`` the kernel gets each member's slice of every tensor as a tensor of its
        own (Adam's state created here as ``Adam`` creates it): its vectorised loop handles a
        tensor's last elements in a scalar loop that rounds otherwise, so on whole tensors a
        member's update would depend on where it stands; only fused Adam is supported then."""
        opt = self.policy.optimizer
        group = opt.param_groups[0]
        if (type(opt) is not th.optim.Adam or len(opt.param_groups) != 1 or not group["fused"]
                or any(group[k] for k in ("amsgrad", "maximize", "capturable", "differentiable", "decoupled_weight_decay"))
                or opt._optimizer_step_pre_hooks or opt._optimizer_step_post_hooks
                or torch_optimizer._global_optimizer_pre_hooks or torch_optimizer._global_optimizer_post_hooks):
            if self.member_seeds is not None:
                raise ValueError("member_seeds needs torch's fused Adam without hooks (the policy's default optimiser)")
            opt.step()
            return
        params = [p for p in group["params"] if p.grad is not None]
        if self.member_seeds is not None:
            for p in params:
                if not opt.state.get(p):
                    opt.state[p] = {"step": th.zeros((), dtype=_get_scalar_dtype(is_fused=True)),
                                    "exp_avg": th.zeros_like(p, memory_format=th.preserve_format),
                                    "exp_avg_sq": th.zeros_like(p, memory_format=th.preserve_format)}
        states = [opt.state.get(p) for p in params]
        if not params or not all(states):
            opt.step()
            return
        steps = [st["step"] for st in states]
        beta1, beta2 = group["betas"]
        grads, avgs, sqs = [p.grad for p in params], [st["exp_avg"] for st in states], [st["exp_avg_sq"] for st in states]
        with th.no_grad():
            th._foreach_add_(steps, 1)
            if self.member_seeds is not None:
                k = self.n_members
                params, avgs, sqs = (self._members(x) for x in (params, avgs, sqs))
                grads = self._members(grads, keep=False)
                steps = [st for st in steps for _ in range(k)]  # read only: one count per tensor
            th._fused_adam_(params, grads, avgs, sqs, [], steps, amsgrad=False, lr=group["lr"],
                            beta1=beta1, beta2=beta2, weight_decay=group["weight_decay"], eps=group["eps"],
                            maximize=False, grad_scale=None, found_inf=None)

    def _members(self, tensors: list[th.Tensor], keep: bool = True) -> list[th.Tensor]:
        """Every member's slice of each tensor (member axis first), tensor by tensor; with ``keep``
        the slices of a tensor are made once (parameters and Adam's moments live as long as the
        model: a slice holds its base, so the id keying them is never reused), else each call
        (a step's gradients)."""
        k = self.n_members
        if not keep:
            return [t[j] for t in tensors for j in range(k)]
        cache = self.__dict__.setdefault("_member_slices", {})
        out = []
        for t in tensors:
            views = cache.get(id(t))
            if views is None:
                views = cache[id(t)] = [t[j] for j in range(k)]
            out += views
        return out

    def _zero_grads(self) -> None:
        """``optimizer.zero_grad(set_to_none=True)`` on the one parameter list the optimiser holds,
        without its profiler scope (about 30 us a call)."""
        for p in self._params:
            p.grad = None

    def _clip_grads(self) -> th.Tensor:
        """torch's ``clip_grad_norm_(self._params, max_grad_norm)``: the same foreach kernels, so the
        same bits, without its per-call grouping by device and dtype (a NAF network has one of each).
        Returns the pre-clip norm."""
        grads = [p.grad for p in self._params if p.grad is not None]
        total = th.linalg.vector_norm(th.stack(th._foreach_norm(grads, 2.0)), 2.0)
        th._foreach_mul_(grads, th.clamp(self.max_grad_norm / (total + 1e-6), max=1.0))
        return total

    def _clip_member_grads(self) -> th.Tensor:
        """Each member's gradient-norm clip at ``max_grad_norm`` (torch's clip_grad_norm_ per member);
        returns the K pre-clip norms. With ``member_seeds`` a member's squared norm is summed tensor
        after tensor, so its clip does not depend on where it stands in the population."""
        grads = [p.grad for p in self._params if p.grad is not None]
        k = self.n_members
        squares = [g.reshape(k, -1).square().sum(1) for g in grads]
        if self.member_seeds is not None:  # tensor after tensor: a sum over the stacked (tensors, K)
            # rounds by where a member stands for some K (5: torch 2.13's CPU reduction kernels)
            total = squares[0]
            for s in squares[1:]:
                total = total + s
            norms = total.sqrt()
        else:
            norms = th.stack(squares).sum(0).sqrt()
        coef = (self.max_grad_norm / (norms + 1e-6)).clamp(max=1.0)
        for g in grads:
            g.mul_(coef.reshape(k, *([1] * (g.dim() - 1))))
        return norms

    def _train_population(self, gradient_steps: int, batch_size: int) -> None:
        """:meth:`train` for K members: one batched update, the sum of the members' losses."""
        self.policy.set_training_mode(True)
        self._update_learning_rate(self.policy.optimizer)
        elementwise = F.mse_loss if self.loss == "mse" else F.smooth_l1_loss
        losses = []
        for _ in range(gradient_steps):
            obs, actions, next_obs, dones, rewards = self.sample_members(batch_size)
            if self.normalize_input:
                self.q_net.update_normalizer(obs)
                self.q_net_target.copy_normalizer_from(self.q_net)
            with th.no_grad():
                target = naf_td_target(rewards, dones, self.q_net_target.value(next_obs), self.gamma, self.reward_scale)
            v, mu, l_mat = self.q_net(obs)
            q = v + self.q_net.advantage_from(mu, l_mat, actions)
            member_loss = elementwise(q, target, reduction="none").mean(dim=(1, 2))  # (K,)
            self._zero_grads()
            member_loss.sum().backward()
            grad_norm = self._clip_member_grads()
            self._step_optimizer()
            if self.log_diagnostics:
                self._add_diagnostics(v, mu, l_mat, target, grad_norm)
            self.soft_update()
            losses.append(member_loss.detach())
        self._n_updates += gradient_steps
        if losses:
            self.last_train_losses = th.stack(losses).mean(0).numpy()
            self.last_train_loss = float(self.last_train_losses.mean())
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        self.logger.record("train/loss", self.last_train_loss)

    def export_member(self, k: int) -> "NAF":
        """Member ``k`` of a population as an ordinary single-agent NAF: its network and target
        network, Adam state, replay-buffer column, noise stream and step counters. It saves and
        loads like any NAF; its greedy actions equal the population's member k (to float rounding:
        batched and single matmuls sum in different orders)."""
        K = self.n_members
        if K == 1:
            raise ValueError("export_member needs a population (n_members > 1)")
        if not 0 <= k < K:
            raise IndexError(f"member {k} of a population of {K}")
        noise = self.action_noise
        if isinstance(noise, VectorizedActionNoise):
            noise = noise.noises[k]
        single = NAF(
            self.policy_class, None, learning_rate=self.learning_rate, buffer_size=self.buffer_size // K,
            learning_starts=self.learning_starts // K, batch_size=self.batch_size, tau=self.tau, gamma=self.gamma,
            train_freq=self.train_freq, gradient_steps=self.gradient_steps, action_noise=copy.deepcopy(noise),
            reward_scale=self.reward_scale, normalize_input=self.normalize_input, max_grad_norm=self.max_grad_norm,
            loss=self.loss, n_members=1, log_diagnostics=self.log_diagnostics,
            policy_kwargs={**{key: v for key, v in self.policy_kwargs.items() if key != "member_seeds"}, "n_members": 1},
            seed=self.seed, device=self.device,
            _init_setup_model=False)
        # own copies of the spaces: SB3 re-seeds the action space's generator in _setup_model
        single.observation_space, single.action_space = copy.deepcopy(self.observation_space), copy.deepcopy(self.action_space)
        single.n_envs = 1
        rng = (random.getstate(), np.random.get_state(), th.get_rng_state())
        single._setup_model()  # SB3 re-seeds the global generators here: keep the caller's streams
        random.setstate(rng[0]), np.random.set_state(rng[1]), th.set_rng_state(rng[2])
        src, dst = self.policy, single.policy
        dst.q_net.load_state_dict(src.q_net.member_state(k))
        dst.q_net_target.load_state_dict(src.q_net_target.member_state(k))
        names = {id(p): n for n, p in src.q_net.named_parameters()}
        own = dict(dst.q_net.named_parameters())
        for group, dgroup in zip(src.optimizer.param_groups, dst.optimizer.param_groups, strict=True):
            dgroup["lr"] = group["lr"]
        for p in src.q_net.parameters():  # Adam's moments and step, member k's slices
            st = src.optimizer.state.get(p)
            if not st:
                continue
            name = names[id(p)]
            dst.optimizer.state[own[name]] = {
                key: (src.q_net.member_tensor(name, v, k) if v.dim() else v.clone()) for key, v in st.items()}
        srb = self.replay_buffer
        rb = copy.copy(srb)  # the population's buffer settings and spaces, column k of its arrays
        for attr in ("observations", "next_observations", "actions", "rewards", "dones", "timeouts"):
            setattr(rb, attr, getattr(srb, attr)[:, k : k + 1].copy())
        rb.n_envs = 1
        single.replay_buffer = rb
        single.num_timesteps = self.num_timesteps // K
        single._n_updates = self._n_updates
        single._episode_num = self._episode_num // K
        if self._last_obs is not None:
            single._last_obs = self._last_obs[k : k + 1].copy()
            single._last_episode_starts = self._last_episode_starts[k : k + 1].copy()
        return single

    @th.no_grad()
    def _add_diagnostics(self, v: th.Tensor, mu: th.Tensor, l_mat: th.Tensor, target: th.Tensor,
                         grad_norm: th.Tensor) -> None:
        net = self.q_net
        diag = th.diagonal(l_mat, dim1=-2, dim2=-1)
        if self.n_members > 1:  # per member: (K,) arrays
            k = self.n_members

            def per(x: th.Tensor) -> np.ndarray:
                return x.float().reshape(k, -1).mean(1).numpy()

            step = {
                "v_mean": per(v), "target_mean": per(target), "mu_saturated": per(mu.abs() > 0.99),
                "l_diag_at_max": per(diag >= math.exp(net.log_l_diag_max) * (1 - 1e-4)),
                "l_diag_at_min": per(diag <= math.exp(net.log_l_diag_min) * (1 + 1e-4)),
                "p_trace": per(l_mat.square().sum((-2, -1))), "grad_norm": grad_norm.float().numpy(),
            }
            for name, x in step.items():
                self._diag_sums[name] = self._diag_sums.get(name, 0.0) + x
            self._diag_n += 1
            return
        step = {
            "v_mean": float(v.mean()),
            "target_mean": float(target.mean()),
            "mu_saturated": float((mu.abs() > 0.99).float().mean()),
            "l_diag_at_max": float((diag >= math.exp(net.log_l_diag_max) * (1 - 1e-4)).float().mean()),
            "l_diag_at_min": float((diag <= math.exp(net.log_l_diag_min) * (1 + 1e-4)).float().mean()),
            "p_trace": float(l_mat.square().sum((-2, -1)).mean()),  # trace(L L^T) = ||L||_F^2
            "grad_norm": float(grad_norm),
        }
        for k, x in step.items():
            self._diag_sums[k] = self._diag_sums.get(k, 0.0) + x
        self._diag_n += 1

    def pop_diagnostics(self) -> dict[str, float]:
        """Means of the diagnostics (see ``log_diagnostics``) since the last call; {} if none. A
        population's are (K,) arrays, one value per member."""
        n, sums = self._diag_n, self._diag_sums
        self._diag_sums, self._diag_n = {}, 0
        return {k: x / n for k, x in sorted(sums.items())} if n else {}

    def learn(
        self: SelfNAF,
        total_timesteps: int,
        callback: MaybeCallback = None,
        log_interval: int = 4,
        tb_log_name: str = "NAF",
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
    ) -> SelfNAF:
        return super().learn(
            total_timesteps=total_timesteps,
            callback=callback,
            log_interval=log_interval,
            tb_log_name=tb_log_name,
            reset_num_timesteps=reset_num_timesteps,
            progress_bar=progress_bar,
        )

    @classmethod
    def load(cls: type[SelfNAF], path, env: GymEnv | None = None, device: th.device | str = "auto",
             custom_objects: dict[str, Any] | None = None, print_system_info: bool = False,
             force_reset: bool = True, **kwargs) -> SelfNAF:
        """SB3's ``load``; a missing, damaged or foreign file raises
        :class:`~selfconf.artifacts.ArtifactError` (``FileNotFoundError`` when missing) naming it.
        Every entry of the zip is read whole, so its CRC-32 is checked: a flipped byte is refused."""
        if not isinstance(path, (str, Path)):  # an open file: SB3 reports on it
            return super().load(path, env, device, custom_objects, print_system_info, force_reset, **kwargs)
        path = Path(path)
        if not path.exists() and not path.suffix and path.with_suffix(".zip").exists():
            path = path.with_suffix(".zip")  # SB3's own convention: "model" for "model.zip"
        with reading(path, "NAF model (SB3 zip)"):
            return super().load(path, env, device, custom_objects, print_system_info, force_reset, **kwargs)

    def load_replay_buffer(self, path, truncate_last_traj: bool = True) -> None:
        """SB3's ``load_replay_buffer``; a missing, damaged or foreign file raises
        :class:`~selfconf.artifacts.ArtifactError` (``FileNotFoundError`` when missing) naming it,
        and so does a recorded DVC output whose bytes differ from ``dvc.lock``'s md5."""
        if not isinstance(path, (str, Path)):
            return super().load_replay_buffer(path, truncate_last_traj)
        path = Path(path)
        if not path.exists() and not path.suffix and path.with_suffix(".pkl").exists():
            path = path.with_suffix(".pkl")
        with reading(path, "replay buffer (SB3 pickle)"):
            verify_recorded(path, "replay buffer (SB3 pickle)")  # a pickle has no checksum: DVC's record
            super().load_replay_buffer(path, truncate_last_traj)
        return None

    def _excluded_save_params(self) -> list[str]:
        # the diagnostics accumulated since the last episode end stay in: a resume point falls
        # after the first update of the next episode
        # without member_seeds their attributes stay out: such a zip is byte for byte what it was before them
        streams = [] if self.member_seeds is not None else ["member_seeds", "_minibatch_rngs", "_warmup_rngs"]
        return [*super()._excluded_save_params(), "q_net", "q_net_target", "_params", "_target_params",
                "_member_slices", *streams]

    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        return ["policy", "policy.optimizer"], []


__all__ = ["DEFAULT_NOISE", "NAF", "naf_td_target"]
