"""The NAF network (Eqs 3.18-3.22) and its stable-baselines3 policy.

Q(x, u) = A(x, u) + V(x)                                   (3.18)
A(x, u) = -1/2 (u - mu(x))^T P(x) (u - mu(x))              (3.19)
        = -1/2 || L(x)^T (u - mu(x)) ||^2   (always <= 0)
P(x)    = L(x) L(x)^T, L lower triangular, diagonal > 0    (3.20)  (a matrix product)
argmax_u Q(x, u) = mu(x)                                   (3.21)-(3.22)

Actions live in SB3's scaled action space [-1, 1] (mu = tanh(.)): the replay buffer stores scaled
actions and ``BasePolicy.predict`` maps mu back to the environment's bounds (``squash_output=True``).
"""

from __future__ import annotations

import math
import numbers
from typing import Any

import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import PyTorchObs, Schedule
from torch import nn

from selfconf.rl.streams import torch_generator


class EnsembleLinear(nn.Module):
    """K independent linear layers evaluated as one batched matmul: input (K, B, in), output
    (K, B, out). ``weight`` is (K, in, out), ``bias`` (K, 1, out); each member is initialised as
    ``nn.Linear`` is (uniform in +-1/sqrt(in)): all K from torch's global generator, or with
    ``generators`` member k's weight then bias from ``generators[k]`` (what member k draws then
    depends on its own generator only), and :meth:`columns` computes every output and keeps
    ``cols``: a batched matmul on a column slice of the weights rounds by where the slice starts in
    memory when the batch has one row (acting), so member k's actions would depend on k."""

    def __init__(self, n_members: int, in_features: int, out_features: int,
                 generators: list[th.Generator] | None = None) -> None:
        super().__init__()
        self.n_members, self.in_features, self.out_features = int(n_members), int(in_features), int(out_features)
        self.weight = nn.Parameter(th.empty(self.n_members, self.in_features, self.out_features))
        self.bias = nn.Parameter(th.empty(self.n_members, 1, self.out_features))
        bound = 1.0 / math.sqrt(self.in_features)
        self.independent_members = generators is not None
        if generators is None:
            nn.init.uniform_(self.weight, -bound, bound)
            nn.init.uniform_(self.bias, -bound, bound)
            return
        if len(generators) != self.n_members:
            raise ValueError(f"{len(generators)} generators for {self.n_members} members")
        with th.no_grad():
            for k, gen in enumerate(generators):
                self.weight[k].uniform_(-bound, bound, generator=gen)
                self.bias[k].uniform_(-bound, bound, generator=gen)

    def forward(self, x: th.Tensor) -> th.Tensor:
        return th.baddbmm(self.bias, x, self.weight)

    def columns(self, x: th.Tensor, cols: slice) -> th.Tensor:
        """The outputs ``cols`` only."""
        if self.independent_members:
            return th.baddbmm(self.bias, x, self.weight)[..., cols]
        return th.baddbmm(self.bias[..., cols], x, self.weight[..., cols])

    def member(self, k: int) -> tuple[th.Tensor, th.Tensor]:
        """Member ``k`` as ``nn.Linear`` holds it: (weight (out, in), bias (out,))."""
        return self.weight[k].T, self.bias[k, 0]


def check_member_seeds(member_seeds, n_members: int) -> None:
    """``member_seeds`` is None or one int per member of a population (n_members > 1)."""
    if member_seeds is None:
        return
    if n_members == 1:
        raise ValueError("member_seeds is for a population (n_members > 1); a single agent's seed is seed")
    if len(member_seeds) != n_members or not all(isinstance(s, numbers.Integral) and not isinstance(s, bool)
                                                   for s in member_seeds):
        raise ValueError(f"member_seeds needs {n_members} ints, one per member (got {member_seeds!r})")


def _through(layers: nn.Sequential, x: th.Tensor) -> th.Tensor:
    """``layers(x)``, each layer's ``forward`` called directly: the same kernels, so the same bits,
    without ``Module.__call__``'s hook dispatch (about 1.5 us a layer, 17 layers a training step).
    Forward hooks on these layers are not run (as for the head's rows, :func:`_columns`)."""
    for layer in layers:
        x = layer.forward(x)
    return x


def _columns(layer: nn.Module, x: th.Tensor, cols: slice) -> th.Tensor:
    if isinstance(layer, EnsembleLinear):
        return layer.columns(x, cols)
    return nn.functional.linear(x, layer.weight[cols], layer.bias[cols])


class NAFNetwork(nn.Module):
    """MLP on the (optionally normalised) observation, with heads V, mu and L.

    With ``shared_trunk`` (default) one trunk feeds one linear layer that produces, in this order,
    V (1 value), the pre-tanh mu (n values) and the n(n+1)/2 entries of L's lower triangle
    (row-major, ``torch.tril_indices``). Without it V, mu and L each have a trunk of their own
    (``net_arch`` each) and a head (theta^V, theta^mu, theta^P of Algorithm 2: the "dedicated
    neural network" of Eq 3.20); the outputs are the same.
    Diagonal entries of L are ``exp(clamp(z, log l_diag_min, log l_diag_max))`` (positive and
    bounded, so P is positive definite and no exp overflows); off-diagonal entries are
    ``clamp(z, -l_offdiag_max, l_offdiag_max)``.

    Input normalisation (Algorithm 2, "normalize the mini batch"): the running mean and variance of
    the observations are buffers (``obs_mean``, ``obs_var``, ``obs_count``; float64) of this module,
    so they are saved with the ``state_dict`` and used identically at inference. They start at 0 / 1
    and change only through :meth:`update_normalizer` (NAF.train calls it with every sampled
    minibatch). The normalised input ``(x - mean) / sqrt(var + eps)`` is clamped to
    ``[-obs_clip, obs_clip]``. With ``normalize_input=False`` the observation enters unchanged.

    :param obs_dim: flat observation size
    :param action_dim: action size n
    :param net_arch: hidden layer widths of the trunk
    :param activation_fn: activation of the trunk
    :param normalize_input: normalise the observation with the running statistics
    :param obs_clip: bound of the normalised observation
    :param l_diag_min: lower bound of L's diagonal (P's eigenvalues are >= about its square)
    :param l_diag_max: upper bound of L's diagonal
    :param l_offdiag_max: bound of |L_ij|, i > j
    :param norm_eps: added to the variance before the square root
    :param shared_trunk: one trunk for V, mu and L (True) or one each (False)
    :param n_members: K > 1 holds K independent networks (a population) in :class:`EnsembleLinear`
        layers: inputs and outputs then carry a leading member axis, (K, B, ...), and each member
        has its own normaliser statistics. K = 1 is the single network (``nn.Linear`` layers).
    :param member_seeds: a population only: member k's initial weights drawn from the ``"init"``
        stream of ``member_seeds[k]`` (:mod:`selfconf.rl.streams`), independent of the other
        members; None draws all K from torch's global generator.
    """

    def __init__(
        self,
        obs_dim: int,
        action_dim: int,
        net_arch: list[int] | tuple[int, ...] = (256, 256),
        activation_fn: type[nn.Module] = nn.ReLU,
        normalize_input: bool = True,
        obs_clip: float = 5.0,
        l_diag_min: float = 1e-3,
        l_diag_max: float = 1e2,
        l_offdiag_max: float = 1e2,
        norm_eps: float = 1e-8,
        shared_trunk: bool = True,
        n_members: int = 1,
        member_seeds: list[int] | None = None,
    ) -> None:
        super().__init__()
        if int(n_members) < 1:
            raise ValueError(f"n_members must be >= 1 (got {n_members})")
        self.n_members = k_members = int(n_members)
        check_member_seeds(member_seeds, k_members)
        gens = None if member_seeds is None else [torch_generator(s, "init") for s in member_seeds]
        if not 0 < l_diag_min < l_diag_max:
            raise ValueError(f"need 0 < l_diag_min < l_diag_max (got {l_diag_min}, {l_diag_max})")
        self.obs_dim = int(obs_dim)
        self.action_dim = n = int(action_dim)
        self.normalize_input = bool(normalize_input)
        self.obs_clip = float(obs_clip)
        self.log_l_diag_min = math.log(l_diag_min)
        self.log_l_diag_max = math.log(l_diag_max)
        self.l_offdiag_max = float(l_offdiag_max)
        self.norm_eps = float(norm_eps)

        self.shared_trunk = bool(shared_trunk)

        def linear(i: int, o: int) -> nn.Module:
            return nn.Linear(i, o) if k_members == 1 else EnsembleLinear(k_members, i, o, gens)

        def mlp() -> tuple[nn.Sequential, int]:
            layers: list[nn.Module] = []
            last = self.obs_dim
            for width in net_arch:
                layers += [linear(last, int(width)), activation_fn()]
                last = int(width)
            return nn.Sequential(*layers), last

        self.n_tril = n * (n + 1) // 2
        if self.shared_trunk:
            self.trunk, last = mlp()
            self.head = linear(last, 1 + n + self.n_tril)
        else:  # V, mu, L in this order
            parts = [mlp() for _ in range(3)]
            self.trunks = nn.ModuleList(t for t, _ in parts)
            self.heads = nn.ModuleList(linear(w, k) for (_, w), k in zip(parts, (1, n, self.n_tril)))

        rows, cols = th.tril_indices(n, n)
        self.register_buffer("tril_is_diag", rows == cols, persistent=False)
        # L's n*n entries, row-major, as indices into the n(n+1)/2 entries followed by one zero
        gather = th.full((n * n,), self.n_tril, dtype=th.long)
        gather[rows * n + cols] = th.arange(self.n_tril)
        self.register_buffer("tril_gather", gather, persistent=False)
        members = () if k_members == 1 else (k_members,)
        self.register_buffer("obs_mean", th.zeros(*members, self.obs_dim, dtype=th.float64))
        self.register_buffer("obs_var", th.ones(*members, self.obs_dim, dtype=th.float64))
        self.register_buffer("obs_count", th.zeros(members, dtype=th.float64))

    def train(self, mode: bool = True) -> "NAFNetwork":
        """``nn.Module.train``: the ``training`` flag of this module and every submodule, set
        directly (the network has no layer whose computation depends on it; SB3 flips it twice a
        step, and ``Module.__setattr__`` on each submodule cost about 0.1 ms a step)."""
        if not isinstance(mode, bool):
            raise ValueError("training mode is expected to be boolean")
        for m in self.modules():
            m.__dict__["training"] = mode
        return self

    # ---------------------------------------------------------------- normalisation
    def _mean_std(self, dtype: th.dtype) -> tuple[th.Tensor, th.Tensor]:
        """The statistics in ``dtype``, shaped to broadcast over a batch. Kept until ``obs_mean`` or
        ``obs_var`` changes: any in-place write (an update, a copy, ``load_state_dict``) bumps a
        tensor's version counter, which is the cache's key."""
        key = (dtype, id(self.obs_mean), self.obs_mean._version, id(self.obs_var), self.obs_var._version)
        inference = th.is_inference_mode_enabled()  # an inference tensor cannot enter autograd later: never kept
        cached = self.__dict__.get("_stats_cache")
        if inference or cached is None or cached[0] != key:
            mean = self.obs_mean.to(dtype)
            std = th.sqrt(self.obs_var + self.norm_eps).to(dtype)
            if self.n_members > 1:  # (K, dim) statistics over (K, B, dim) observations
                mean, std = mean.unsqueeze(-2), std.unsqueeze(-2)
            cached = (key, mean, std)
            if not inference:
                self.__dict__["_stats_cache"] = cached
        return cached[1], cached[2]

    def normalize(self, obs: th.Tensor) -> th.Tensor:
        """The network's input: the clamped normalised observation (or ``obs`` when disabled)."""
        if not self.normalize_input:
            return obs
        mean, std = self._mean_std(obs.dtype)
        return ((obs - mean) / std).clamp(-self.obs_clip, self.obs_clip)

    @th.no_grad()
    def update_normalizer(self, obs: th.Tensor) -> None:
        """Merge a batch of observations into the running mean / variance (Chan et al. parallel
        update); with K members ``obs`` is (K, B, dim) and member k merges its own rows."""
        if self.n_members > 1:
            batch = obs.reshape(self.n_members, -1, self.obs_dim).to(th.float64)
            b = batch.shape[1]
            if b == 0:
                return
            b_mean, b_var = batch.mean(1), batch.var(1, unbiased=False)
            count = self.obs_count.unsqueeze(-1)
        else:
            batch = obs.reshape(-1, self.obs_dim).to(th.float64)
            b = batch.shape[0]
            if b == 0:
                return
            b_mean = batch.mean(0)
            b_var = batch.var(0, unbiased=False)
            count = self.obs_count
        total = count + b
        delta = b_mean - self.obs_mean
        self.obs_mean.add_(delta * (b / total))
        m2 = self.obs_var * count + b_var * b + delta.square() * (count * b / total)
        self.obs_var.copy_(m2 / total)
        self.obs_count.copy_(total.reshape(self.obs_count.shape))

    def member_tensor(self, name: str, t: th.Tensor, k: int) -> th.Tensor:
        """Member ``k``'s slice of a tensor shaped like parameter or buffer ``name`` (e.g. an Adam
        moment), in the single network's layout."""
        module_name, _, attr = name.rpartition(".")
        if module_name and isinstance(self.get_submodule(module_name), EnsembleLinear):
            return (t[k].T if attr == "weight" else t[k, 0]).contiguous().clone()
        return t[k].clone()

    @th.no_grad()
    def member_state(self, k: int) -> dict[str, th.Tensor]:
        """Member ``k`` of a population as the ``state_dict`` of a single network (K = 1) built with
        the same arguments: weights transposed to ``nn.Linear``'s layout, its own normaliser."""
        if self.n_members == 1:
            raise ValueError("member_state needs a population (n_members > 1)")
        if not 0 <= k < self.n_members:
            raise IndexError(f"member {k} of a population of {self.n_members}")
        return {name: self.member_tensor(name, t, k) for name, t in self.state_dict().items()}

    @th.no_grad()
    def load_member_state(self, k: int, state: dict[str, th.Tensor]) -> None:
        """Put a single network's ``state_dict`` (K = 1, same arguments) into member ``k``: the
        inverse of :meth:`member_state`; the other members are left as they are. Raises
        ``KeyError`` / ``ValueError`` naming the tensors that do not fit."""
        if self.n_members == 1:
            raise ValueError("load_member_state needs a population (n_members > 1)")
        if not 0 <= k < self.n_members:
            raise IndexError(f"member {k} of a population of {self.n_members}")
        own = self.state_dict()
        missing, extra = sorted(set(own) - set(state)), sorted(set(state) - set(own))
        if missing or extra:
            raise KeyError(f"a single network's state must have this network's tensors (missing {missing}, unexpected {extra})")
        bad = [f"{n} {tuple(state[n].shape)} vs {tuple(self.member_tensor(n, t, k).shape)}"
               for n, t in own.items() if tuple(state[n].shape) != tuple(self.member_tensor(n, t, k).shape)]
        if bad:
            raise ValueError(f"tensors that do not fit member {k}: {', '.join(bad)}")
        for name, t in own.items():
            module_name, _, attr = name.rpartition(".")
            src = state[name].to(t.dtype)
            if module_name and isinstance(self.get_submodule(module_name), EnsembleLinear):
                (t[k] if attr == "weight" else t[k, 0]).copy_(src.T if attr == "weight" else src)
            else:
                t[k].copy_(src)

    @th.no_grad()
    def copy_normalizer_from(self, other: "NAFNetwork") -> None:
        self.obs_mean.copy_(other.obs_mean)
        self.obs_var.copy_(other.obs_var)
        self.obs_count.copy_(other.obs_count)

    # ---------------------------------------------------------------- heads
    def _head(self, obs: th.Tensor) -> th.Tensor:
        x = self.normalize(obs)
        if self.shared_trunk:
            return self.head.forward(_through(self.trunk, x))
        return th.cat([h.forward(_through(t, x)) for t, h in zip(self.trunks, self.heads)], dim=-1)

    def _part(self, obs: th.Tensor, i: int) -> th.Tensor:
        """Head ``i`` alone (0: V, 1: pre-tanh mu), evaluating only what it needs."""
        x = self.normalize(obs)
        if not self.shared_trunk:
            return self.heads[i].forward(_through(self.trunks[i], x))
        rows = slice(0, 1) if i == 0 else slice(1, 1 + self.action_dim)
        return _columns(self.head, _through(self.trunk, x), rows)

    def l_from_entries(self, z: th.Tensor) -> th.Tensor:
        """Lower-triangular L (B, n, n) from the n(n+1)/2 raw head outputs ``z`` (B, n(n+1)/2)."""
        entries = th.where(
            self.tril_is_diag,
            th.exp(z.clamp(self.log_l_diag_min, self.log_l_diag_max)),
            z.clamp(-self.l_offdiag_max, self.l_offdiag_max),
        )
        n = self.action_dim
        # a gather from the entries and one zero (cheaper than writing into a zero matrix, in both
        # passes, and the same bits: each entry of L is one entry of z or an exact zero)
        padded = th.cat([entries, entries.new_zeros(*entries.shape[:-1], 1)], dim=-1)
        return padded.index_select(-1, self.tril_gather).reshape(*z.shape[:-1], n, n)

    def forward(self, obs: th.Tensor) -> tuple[th.Tensor, th.Tensor, th.Tensor]:
        """(V (B, 1), mu (B, n) in [-1, 1], L (B, n, n)) for flat float observations (B, obs_dim);
        with K members every shape has a leading K."""
        out = self._head(obs)
        n = self.action_dim
        v = out[..., :1]
        mu = th.tanh(out[..., 1 : 1 + n])
        return v, mu, self.l_from_entries(out[..., 1 + n :])

    def value(self, obs: th.Tensor) -> th.Tensor:
        """V(x) (B, 1): the maximum of Q over u (only the V head's row of the last layer is evaluated)."""
        return self._part(obs, 0)

    def greedy_action(self, obs: th.Tensor) -> th.Tensor:
        """mu(x) (B, n), the maximiser of Q (Eq 3.22), in the scaled action space."""
        return th.tanh(self._part(obs, 1))

    def l_matrix(self, obs: th.Tensor) -> th.Tensor:
        return self(obs)[2]

    def p_matrix(self, obs: th.Tensor) -> th.Tensor:
        """P(x) = L L^T (B, n, n), Eq 3.20."""
        l_mat = self.l_matrix(obs)
        return l_mat @ l_mat.transpose(-1, -2)

    @staticmethod
    def advantage_from(mu: th.Tensor, l_mat: th.Tensor, actions: th.Tensor) -> th.Tensor:
        """A = -1/2 ||L^T (u - mu)||^2 (B, 1), Eq 3.19 written with P = L L^T."""
        d = actions - mu
        lt_d = (d.unsqueeze(-2) @ l_mat).squeeze(-2)  # row i: d_i^T L_i = (L_i^T d_i)^T
        return -0.5 * lt_d.square().sum(-1, keepdim=True)

    def advantage(self, obs: th.Tensor, actions: th.Tensor) -> th.Tensor:
        _, mu, l_mat = self(obs)
        return self.advantage_from(mu, l_mat, actions)

    def q_value(self, obs: th.Tensor, actions: th.Tensor) -> th.Tensor:
        """Q(x, u) = A(x, u) + V(x) (B, 1), Eq 3.18."""
        v, mu, l_mat = self(obs)
        return v + self.advantage_from(mu, l_mat, actions)


# NAFPolicy's docstring is part of every saved model.zip (SB3 writes the policy class's attributes
# into its data): editing it changes every recorded zip's bytes.
class NAFPolicy(BasePolicy):
    """SB3 policy holding the online network ``q_net`` and its target ``q_net_target``.

    The action is mu(x) (Eq 3.22); exploration noise is added by the algorithm, so ``deterministic``
    changes nothing here. Box observation and action spaces only (observations are flattened).

    :param observation_space: observation space (Box)
    :param action_space: action space (Box)
    :param lr_schedule: learning-rate schedule; the optimiser starts at ``lr_schedule(1)``
    :param net_arch: hidden widths of the trunk (default [256, 256])
    :param activation_fn: trunk activation (default ReLU)
    :param normalize_input: running input normalisation inside the network (see ``NAFNetwork``)
    :param obs_clip: bound of the normalised input
    :param l_diag_min: lower bound of L's diagonal
    :param l_diag_max: upper bound of L's diagonal
    :param l_offdiag_max: bound of L's off-diagonal entries
    :param shared_trunk: one trunk for V, mu and L, or one each (see ``NAFNetwork``)
    :param n_members: a population of K independent networks (see ``NAFNetwork``); observation k
        of a batch of K goes to member k
    :param optimizer_class: optimiser (Adam; Algorithm 2 leaves the gradient method open)
    :param optimizer_kwargs: extra optimiser arguments besides the learning rate (Adam gets
        ``fused=True`` unless ``fused`` or ``foreach`` is given)
    :param normalize_images: unused (kept for SB3's constructor protocol)
    """

    q_net: NAFNetwork
    q_net_target: NAFNetwork

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Space,
        lr_schedule: Schedule,
        net_arch: list[int] | None = None,
        activation_fn: type[nn.Module] = nn.ReLU,
        normalize_input: bool = True,
        obs_clip: float = 5.0,
        l_diag_min: float = 1e-3,
        l_diag_max: float = 1e2,
        l_offdiag_max: float = 1e2,
        shared_trunk: bool = True,
        n_members: int = 1,
        member_seeds: list[int] | None = None,  # a population's initial weights member by member (NAFNetwork)
        optimizer_class: type[th.optim.Optimizer] = th.optim.Adam,
        optimizer_kwargs: dict[str, Any] | None = None,
        normalize_images: bool = True,
    ) -> None:
        if not isinstance(observation_space, spaces.Box) or not isinstance(action_space, spaces.Box):
            raise TypeError("NAFPolicy needs Box observation and action spaces")
        super().__init__(
            observation_space,
            action_space,
            optimizer_class=optimizer_class,
            optimizer_kwargs=optimizer_kwargs,
            normalize_images=normalize_images,
            squash_output=True,
        )
        self.net_arch = list(net_arch) if net_arch is not None else [256, 256]
        self.activation_fn = activation_fn
        self.net_kwargs = dict(
            obs_dim=int(math.prod(observation_space.shape)),
            action_dim=int(math.prod(action_space.shape)),
            net_arch=self.net_arch,
            activation_fn=activation_fn,
            normalize_input=normalize_input,
            obs_clip=obs_clip,
            l_diag_min=l_diag_min,
            l_diag_max=l_diag_max,
            l_offdiag_max=l_offdiag_max,
            shared_trunk=shared_trunk,
            n_members=n_members,
            member_seeds=None if member_seeds is None else [int(s) for s in member_seeds],
        )
        self._build(lr_schedule)

    def _build(self, lr_schedule: Schedule) -> None:
        self.q_net = NAFNetwork(**self.net_kwargs)
        self.q_net_target = NAFNetwork(**self.net_kwargs)
        self.q_net_target.load_state_dict(self.q_net.state_dict())
        self.q_net_target.train(False)
        for p in self.q_net_target.parameters():
            p.requires_grad_(False)
        kwargs = dict(self.optimizer_kwargs)
        if self.optimizer_class is th.optim.Adam and not {"fused", "foreach"} & kwargs.keys():
            kwargs["fused"] = True  # one kernel instead of a python loop over the tensors (measured faster on CPU)
        self.optimizer = self.optimizer_class(self.q_net.parameters(), lr=lr_schedule(1), **kwargs)

    def flat_obs(self, obs: PyTorchObs) -> th.Tensor:
        """Observations (B, *obs_shape) of any dtype -> float32 (B, obs_dim)."""
        assert isinstance(obs, th.Tensor)
        return obs.reshape(obs.shape[0], -1).float()

    def forward(self, obs: PyTorchObs, deterministic: bool = True) -> th.Tensor:
        return self._predict(obs, deterministic=deterministic)

    def _predict(self, observation: PyTorchObs, deterministic: bool = True) -> th.Tensor:
        obs = self.flat_obs(observation)
        k = self.q_net.n_members
        if k == 1:
            return self.q_net.greedy_action(obs)
        if obs.shape[0] != k:
            raise ValueError(f"a population of {k} members acts on {k} observations (one each), got {obs.shape[0]}")
        return self.q_net.greedy_action(obs.unsqueeze(1)).squeeze(1)

    def set_training_mode(self, mode: bool) -> None:
        """Train/eval mode of the online network; the target network stays in eval mode. SB3 calls
        this two or three times a step; a call that changes nothing returns at once (walking the
        modules cost about 0.2 ms a step)."""
        if self.training == mode and self.q_net.training == mode:
            return
        self.q_net.train(mode)
        self.training = mode

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        kw = self.net_kwargs
        data.update(
            dict(
                lr_schedule=self._dummy_schedule,
                net_arch=self.net_arch,
                activation_fn=self.activation_fn,
                normalize_input=kw["normalize_input"],
                obs_clip=kw["obs_clip"],
                l_diag_min=kw["l_diag_min"],
                l_diag_max=kw["l_diag_max"],
                l_offdiag_max=kw["l_offdiag_max"],
                shared_trunk=kw["shared_trunk"],
                n_members=kw["n_members"],
                member_seeds=kw["member_seeds"],
                optimizer_class=self.optimizer_class,
                optimizer_kwargs=self.optimizer_kwargs,
            )
        )
        return data


MlpPolicy = NAFPolicy
