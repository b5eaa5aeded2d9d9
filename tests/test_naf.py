"""NAF (selfconf.rl): the equations of Sec 3.3.1, the SB3 contract, the noise, and a learning check."""

from __future__ import annotations

import copy
import pickle

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from gymnasium import spaces
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.noise import VectorizedActionNoise
from stable_baselines3.common.vec_env import DummyVecEnv

from selfconf.rl import NAF, DecayingOUNoise, MlpPolicy, NAFNetwork, NAFPolicy, naf_td_target

th.set_num_threads(1)

TINY = dict(net_arch=[32, 32])


class Bandit(gym.Env):
    """One-step continuous bandit: x ~ U(-1, 1), reward -4 (u - x/2)^2, so Q*(x, u) = r, mu* = x/2, P* = 8."""

    observation_space = spaces.Box(-1.0, 1.0, (1,), np.float32)
    action_space = spaces.Box(-1.0, 1.0, (1,), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.x = self.np_random.uniform(-1, 1, size=1).astype(np.float32)
        return self.x, {}

    def step(self, action):
        r = -4.0 * float((action[0] - 0.5 * self.x[0]) ** 2)
        return self.x, r, True, False, {}


class Lqr(gym.Env):
    """Scalar LQR x' = x + u, reward -(x^2 + u^2), 20-step episodes truncated (not terminated).

    Truncation keeps the discounted infinite-horizon problem, whose optimum is the Riccati gain.
    """

    observation_space = spaces.Box(-5.0, 5.0, (1,), np.float32)
    action_space = spaces.Box(-2.0, 2.0, (1,), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.x = self.np_random.uniform(-2, 2, size=1).astype(np.float32)
        self.t = 0
        return self.x.copy(), {}

    def step(self, action):
        u = float(np.clip(action[0], -2, 2))
        r = -(float(self.x[0]) ** 2 + u**2)
        self.x = np.clip(self.x + u, -5, 5).astype(np.float32)
        self.t += 1
        return self.x.copy(), r, False, self.t >= 20, {}


def _net(obs_dim=4, n=3, **kw) -> NAFNetwork:
    th.manual_seed(0)
    return NAFNetwork(obs_dim, n, net_arch=(16, 16), **kw)


def _pendulum(seed=0, **kw) -> NAF:
    kw.setdefault("policy_kwargs", TINY)
    kw.setdefault("learning_starts", 50)
    kw.setdefault("batch_size", 32)
    return NAF("MlpPolicy", "Pendulum-v1", seed=seed, **kw)


def _state(model: NAF) -> dict[str, th.Tensor]:
    return {k: v.clone() for k, v in model.policy.state_dict().items()}


def _assert_same_state(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for k in a:
        assert th.equal(a[k], b[k]), k


# ------------------------------------------------------------------ equations 3.18-3.22
def test_p_is_l_lt_symmetric_positive_definite():
    net = _net()
    x = th.randn(64, 4) * 3
    l_mat = net.l_matrix(x)
    assert th.equal(l_mat, th.tril(l_mat))
    assert (th.diagonal(l_mat, dim1=-2, dim2=-1) > 0).all()
    p = net.p_matrix(x)
    explicit = th.einsum("bik,bjk->bij", l_mat, l_mat)  # (L L^T)_ij = sum_k L_ik L_jk
    assert th.allclose(p, explicit, atol=1e-6)
    assert th.allclose(p, p.transpose(-1, -2))
    assert (th.linalg.eigvalsh(p.double()) > 0).all()


def test_advantage_is_the_quadratic_form_and_nonpositive():
    net = _net()
    x, u = th.randn(64, 4), th.rand(64, 3) * 2 - 1
    a = net.advantage(x, u)
    v, mu, _ = net(x)
    d = (u - mu).unsqueeze(-1)
    quad = -0.5 * (d.transpose(-1, -2) @ net.p_matrix(x) @ d).squeeze(-1)  # Eq 3.19
    assert a.shape == (64, 1)
    assert th.allclose(a, quad, atol=1e-5)
    assert (a <= 0).all()
    assert th.allclose(net.q_value(x, u), v + a)  # Eq 3.18
    assert ((mu >= -1) & (mu <= 1)).all()


def test_q_is_maximal_at_mu_with_hessian_minus_p():
    net = _net()
    x = th.randn(5, 4)
    v, mu, _ = net(x)
    assert th.allclose(net.q_value(x, mu), v)
    assert th.allclose(net.greedy_action(x), mu, atol=1e-6)
    assert th.allclose(net.value(x), v)
    u = mu.detach().clone().requires_grad_(True)
    (grad,) = th.autograd.grad(net.q_value(x, u).sum(), u)
    assert th.allclose(grad, th.zeros_like(grad), atol=1e-6)  # Eq 3.21-3.22
    p = net.p_matrix(x)
    for i in range(5):
        hess = th.autograd.functional.hessian(lambda w: net.q_value(x[i : i + 1], w[None]).sum(), th.randn(3))
        assert th.allclose(hess, -p[i], atol=1e-5)
    # and Q(x, mu + d) = V - 1/2 d^T P d < V for any d != 0
    d = th.randn(5, 3) * 0.1
    assert (net.q_value(x, mu + d) < v).all()


def test_td_target():
    r = th.tensor([[1.0], [2.0]])
    done = th.tensor([[1.0], [0.0]])
    v_next = th.tensor([[10.0], [10.0]])
    y = naf_td_target(r, done, v_next, gamma=0.9, reward_scale=0.5)
    assert th.allclose(y, th.tensor([[0.5], [1.0 + 9.0]]))  # done: scale*r; else scale*r + gamma V'
    y1 = naf_td_target(r, done, v_next, gamma=0.9)
    assert th.allclose(y1, th.tensor([[1.0], [11.0]]))


def test_no_nan_for_extreme_preactivations():
    net = _net()
    with th.no_grad():
        for p in net.parameters():
            p.mul_(1e3)
        net.head.weight[4:].zero_()
        net.head.bias[4:].fill_(1e6)  # every L entry (diagonal and off-diagonal) far beyond its bound
    net.update_normalizer(th.randn(32, 4))
    x = th.cat([th.full((4, 4), 1e30), th.full((4, 4), -1e30), th.randn(4, 4)])
    u = th.rand(12, 3) * 2 - 1
    for out in (*net(x), net.p_matrix(x), net.q_value(x, u)):
        assert th.isfinite(out).all()
    diag = th.diagonal(net.l_matrix(x), dim1=-2, dim2=-1)
    assert th.allclose(diag, th.full_like(diag, 1e2))
    with th.no_grad():
        net.head.bias[4:].fill_(-1e6)
    diag = th.diagonal(net.l_matrix(x), dim1=-2, dim2=-1)
    assert (diag > 0).all() and th.isfinite(th.linalg.eigvalsh(net.p_matrix(x).double())).all()
    loss = net.q_value(x, u).square().mean()
    loss.backward()
    assert all(th.isfinite(p.grad).all() for p in net.parameters())


def test_normalizer_matches_batch_statistics():
    net = _net()
    data = th.randn(300, 4, dtype=th.float64) * th.tensor([1.0, 10.0, 0.1, 3.0], dtype=th.float64) + 5
    for chunk in data.split(64):
        net.update_normalizer(chunk.float())
    assert float(net.obs_count) == 300
    assert th.allclose(net.obs_mean, data.float().double().mean(0), atol=1e-5)
    assert th.allclose(net.obs_var, data.float().double().var(0, unbiased=False), rtol=1e-5)
    z = net.normalize(data.float())
    assert th.allclose(z.mean(0), th.zeros(4), atol=1e-4) and (z.abs() <= net.obs_clip).all()
    assert "obs_mean" in net.state_dict() and "tril_gather" not in net.state_dict()
    off = _net(normalize_input=False)
    assert th.equal(off.normalize(data.float()), data.float())


def test_l_from_entries_places_each_entry_once():
    # the gather that builds L puts entry j of z's n(n+1)/2 at torch.tril_indices' (row, col) j, and
    # every upper entry is an exact zero; each entry's gradient is the matrix entry's own
    net = _net(n=4)
    z = th.randn(5, net.n_tril, requires_grad=True)
    l_mat = net.l_from_entries(z)
    rows, cols = th.tril_indices(4, 4)
    entries = th.where(rows == cols, th.exp(z.clamp(net.log_l_diag_min, net.log_l_diag_max)),
                       z.clamp(-net.l_offdiag_max, net.l_offdiag_max))
    assert th.equal(l_mat[:, rows, cols], entries)
    assert th.equal(th.triu(l_mat, 1), th.zeros_like(l_mat))
    g = th.randn_like(l_mat)
    l_mat.backward(g)
    expect = th.where(rows == cols, g[:, rows, cols] * entries, g[:, rows, cols])
    assert th.equal(z.grad, expect.detach())


def test_normalize_follows_every_change_of_the_statistics():
    # normalize keeps the cast statistics between changes: an update, a copy from another network
    # and load_state_dict must each show in the next call
    net, other = _net(), _net()
    x = th.randn(32, 4) * 4 + 2

    def fresh(n):
        return ((x - n.obs_mean.float()) / th.sqrt(n.obs_var + n.norm_eps).float()).clamp(-n.obs_clip, n.obs_clip)

    assert th.equal(net.normalize(x), fresh(net))
    net.update_normalizer(x)
    assert th.equal(net.normalize(x), fresh(net))
    other.update_normalizer(x * 3)
    net.copy_normalizer_from(other)
    assert th.equal(net.normalize(x), fresh(other))
    net.load_state_dict(_net().state_dict())
    assert th.equal(net.normalize(x), x.clamp(-net.obs_clip, net.obs_clip))
    assert net.normalize(x.double()).dtype == th.float64


def test_train_mode_reaches_every_submodule():
    model = _pendulum()
    model.policy.set_training_mode(True)
    assert all(m.training for m in model.q_net.modules())
    assert not any(m.training for m in model.q_net_target.modules())
    model.policy.set_training_mode(False)
    assert not any(m.training for m in model.q_net.modules()) and not model.policy.training
    model.q_net.train()
    assert all(m.training for m in model.q_net.modules())
    with pytest.raises(ValueError, match="boolean"):
        model.q_net.train("yes")


# ------------------------------------------------------------------ SB3 contract
def test_policy_alias_defaults_and_train_bookkeeping():
    model = _pendulum(learning_starts=50)
    assert isinstance(model.policy, NAFPolicy) and NAF.policy_aliases["MlpPolicy"] is MlpPolicy
    assert isinstance(model.action_noise, DecayingOUNoise)
    assert NAF("MlpPolicy", "Pendulum-v1", action_noise=None, policy_kwargs=TINY).action_noise is None
    assert np.isnan(model.last_train_loss)
    assert all(not p.requires_grad for p in model.q_net_target.parameters())
    model.learn(120)
    assert model._n_updates == 120 - 50
    assert np.isfinite(model.last_train_loss)
    assert model.logger.name_to_value["train/loss"] == pytest.approx(model.last_train_loss)
    assert float(model.q_net.obs_count) == 70 * 32  # one minibatch per gradient step
    assert th.equal(model.q_net_target.obs_mean, model.q_net.obs_mean)
    assert model.action_noise.episode == 0  # no Pendulum episode (200 steps) ended yet
    with pytest.raises(ValueError):
        NAF("MlpPolicy", "Pendulum-v1", normalize_input=False, policy_kwargs=dict(normalize_input=True))


def test_save_load_roundtrip(tmp_path):
    model = _pendulum().learn(300)
    obs = np.stack([model.observation_space.sample() for _ in range(16)])
    act, _ = model.predict(obs, deterministic=True)
    model.save(tmp_path / "m.zip")
    loaded = NAF.load(tmp_path / "m.zip", device="cpu")
    _assert_same_state(_state(model), _state(loaded))
    assert float(loaded.q_net.obs_count) > 0 and loaded.normalize_input
    assert np.array_equal(act, loaded.predict(obs, deterministic=True)[0])
    assert loaded.num_timesteps == 300 and loaded._n_updates == model._n_updates
    assert loaded.q_net is loaded.policy.q_net
    assert loaded.action_noise.episode == model.action_noise.episode
    # the optimiser state travels too: one identical update from both
    loaded.replay_buffer = copy.deepcopy(model.replay_buffer)
    loaded.set_logger(model.logger)
    for m in (model, loaded):
        m.set_random_seed(7)  # the minibatch indices come from numpy's global generator (SB3)
        m.train(1, 32)
    _assert_same_state(_state(model), _state(loaded))


def test_same_seed_same_run():
    def run():
        model = _pendulum(seed=3).learn(450)
        obs = np.stack([np.array([np.cos(a), np.sin(a), 0.5], np.float32) for a in np.linspace(0, 6, 7)])
        return model, model.predict(obs, deterministic=True)[0]

    (m1, a1), (m2, a2) = run(), run()
    _assert_same_state(_state(m1), _state(m2))
    assert np.array_equal(a1, a2)
    n = m1.replay_buffer.pos
    assert np.array_equal(m1.replay_buffer.rewards[:n], m2.replay_buffer.rewards[:n])
    assert np.array_equal(m1.replay_buffer.actions[:n], m2.replay_buffer.actions[:n])
    assert [e["r"] for e in m1.ep_info_buffer] == [e["r"] for e in m2.ep_info_buffer]
    m3 = _pendulum(seed=4).learn(450)
    assert not np.array_equal(m1.replay_buffer.actions[:n], m3.replay_buffer.actions[:n])


def test_one_agents_minibatch_is_sb3s_sample_bit_for_bit(monkeypatch):
    """One agent on SB3's plain buffer draws its minibatch through the population's sampler: the
    same draws as ReplayBuffer.sample, so training leaves the same bits; other buffers keep their
    own sample."""
    from stable_baselines3.common.buffers import ReplayBuffer

    def run(plain: bool):
        model = _pendulum(seed=5)
        assert model._plain_buffer()
        if not plain:
            monkeypatch.setattr(NAF, "_plain_buffer", lambda self: False)
        model.learn(400)
        monkeypatch.undo()
        return _state(model), np.random.random()  # the global RNG left where SB3's sample leaves it

    (a, ra), (b, rb) = run(True), run(False)
    _assert_same_state(a, b)
    assert ra == rb

    class NStep(ReplayBuffer):
        pass

    assert not _pendulum(replay_buffer_class=NStep)._plain_buffer()
    assert not _pendulum(optimize_memory_usage=True, replay_buffer_kwargs={"handle_timeout_termination": False})._plain_buffer()


def test_direct_fused_adam_step_is_torchs_step_bit_for_bit():
    """NAF calls fused Adam's kernels itself (NAF._step_optimizer): the run equals one through
    ``optimizer.step()`` (forced by a step hook, which the direct call honours by stepping aside),
    parameters and Adam's moments and step counts bit for bit, for one agent and a population."""

    def run(env, standard: bool, **kw):
        model = NAF("MlpPolicy", env, seed=6, learning_starts=50, batch_size=32, policy_kwargs=TINY, **kw)
        opt, calls, steps = model.policy.optimizer, [], []
        if standard:
            opt.register_step_post_hook(lambda *a: calls.append(1))
        torch_step = opt.step
        opt.step = lambda *a, **k: (steps.append(1), torch_step(*a, **k))[1]
        model.learn(600)
        assert len(calls) == (model._n_updates if standard else 0) and model._n_updates > 100
        assert len(steps) == (model._n_updates if standard else 1)  # direct: step() only creates the state
        moments = [th.cat([opt.state[p][k].reshape(-1) for p in model.q_net.parameters()])
                   for k in ("exp_avg", "exp_avg_sq", "step")]
        return _state(model), moments

    for env, kw in (("Pendulum-v1", {}), (lambda: make_vec_env("Pendulum-v1", n_envs=2, seed=0), {"n_members": 2})):
        (a, ma), (b, mb) = (run(env() if callable(env) else env, standard, **kw) for standard in (False, True))
        _assert_same_state(a, b)
        assert all(th.equal(x, y) for x, y in zip(ma, mb))


def test_layers_run_without_module_calls_give_the_modules_bits():
    """NAFNetwork runs its trunk and head through each layer's forward (no Module.__call__): the
    outputs and the gradients equal the nn.Sequential calls', for a shared trunk, three trunks and
    a population."""
    from selfconf.rl.policies import EnsembleLinear

    for kw, shape in (({}, (64, 4)), ({"shared_trunk": False}, (64, 4)), ({"n_members": 3}, (3, 64, 4))):
        net = _net(**kw)
        x = th.randn(*shape)
        fast = net._head(x)
        z = net.normalize(x)
        if net.shared_trunk:
            ref = net.head(net.trunk(z))
        else:
            ref = th.cat([h(t(z)) for t, h in zip(net.trunks, net.heads)], dim=-1)
        assert th.equal(fast, ref)
        g_fast = th.autograd.grad(fast.square().sum(), list(net.parameters()))
        g_ref = th.autograd.grad(ref.square().sum(), list(net.parameters()))
        assert all(th.equal(a, b) for a, b in zip(g_fast, g_ref))
        assert any(isinstance(m, EnsembleLinear) for m in net.modules()) == ("n_members" in kw)


def test_set_parameters_copies_online_and_target():
    src = _pendulum(seed=1).learn(250)
    assert not th.equal(src.q_net.head.weight, src.q_net_target.head.weight)  # the target lags
    dst = _pendulum(seed=2)
    dst.set_parameters(src.get_parameters())
    _assert_same_state(_state(src), _state(dst))
    assert th.equal(dst.q_net_target.head.weight, src.q_net_target.head.weight)
    assert th.equal(dst.q_net.obs_var, src.q_net.obs_var)


def test_replay_buffer_reload_and_continue(tmp_path):
    model = _pendulum(learning_starts=100).learn(300)
    model.save(tmp_path / "m.zip")
    model.save_replay_buffer(tmp_path / "rb.pkl")
    loaded = NAF.load(tmp_path / "m.zip", env=make_vec_env("Pendulum-v1", n_envs=1, seed=5))
    loaded.load_replay_buffer(tmp_path / "rb.pkl")
    for key in ("observations", "next_observations", "actions", "rewards", "dones", "timeouts"):
        assert np.array_equal(getattr(model.replay_buffer, key), getattr(loaded.replay_buffer, key)), key
    assert loaded.replay_buffer.pos == 300
    before = loaded._n_updates
    loaded.learn(1, reset_num_timesteps=False)  # num_timesteps continues past learning_starts
    assert loaded._n_updates == before + 1
    # a fresh model on a loaded buffer (a transfer): learning_starts=0 trains on the first step
    fresh = _pendulum(seed=9, learning_starts=0)
    fresh.load_replay_buffer(tmp_path / "rb.pkl")
    fresh.learn(1)
    assert fresh._n_updates == 1 and fresh.replay_buffer.pos == 301


def test_soft_update_moves_target_by_tau():
    model = _pendulum()
    with th.no_grad():
        for p, tp in zip(model.q_net.parameters(), model.q_net_target.parameters()):
            p.fill_(1.0)
            tp.fill_(0.0)
        model.q_net.obs_mean.fill_(3.0)
    model.soft_update(0.25)
    for tp in model.q_net_target.parameters():
        assert th.allclose(tp, th.full_like(tp, 0.25))
    model.soft_update(0.25)
    for tp in model.q_net_target.parameters():
        assert th.allclose(tp, th.full_like(tp, 0.25 + 0.75 * 0.25))
    assert th.equal(model.q_net_target.obs_mean, model.q_net.obs_mean)
    # and train() applies it once per gradient step with the model's tau
    model = _pendulum(tau=0.1).learn(60)
    online = [p.clone() for p in model.q_net.parameters()]
    target = [p.clone() for p in model.q_net_target.parameters()]
    model.train(1, 32)
    for p0, t0, p1, t1 in zip(online, target, model.q_net.parameters(), model.q_net_target.parameters()):
        assert th.allclose(t1, 0.9 * t0 + 0.1 * p1, atol=1e-6)


def test_vec_env_two_envs():
    env = DummyVecEnv([lambda: gym.make("Pendulum-v1")] * 2)
    model = NAF("MlpPolicy", env, seed=0, learning_starts=50, batch_size=32, policy_kwargs=TINY)
    model.learn(600)
    assert model.num_timesteps == 600 and model._n_updates > 0
    noise = model.action_noise
    assert isinstance(noise, VectorizedActionNoise)
    assert [n.episode for n in noise.noises] == [1, 1]  # one 200-step episode each after 50 warm-up + ...
    a, b = noise.noises
    assert not np.array_equal(a(), b())  # independent streams, not deep copies
    assert model.predict(env.reset())[0].shape == (2, 1)


# ------------------------------------------------------------------ noise
def test_noise_decay_per_reset():
    noise = DecayingOUNoise(np.zeros(2), scale=1.0, decay=0.01, seed=0)
    assert noise.scale == 1.0
    for e in range(1, 4):
        noise()
        noise.reset()
        assert noise.scale == pytest.approx(0.99**e)
    assert noise.episode == 3
    # the output is scale * OU state; the OU state restarts at 0 after reset
    ref = DecayingOUNoise(np.zeros(2), scale=1.0, decay=0.0, seed=1)
    dec = DecayingOUNoise(np.zeros(2), scale=1.0, decay=0.5, seed=1)
    dec.episode = ref.episode = 2
    assert np.allclose(dec(), 0.25 * ref())
    with pytest.raises(ValueError):
        DecayingOUNoise(np.zeros(1), decay=1.0)


def test_noise_ou_statistics():
    noise = DecayingOUNoise(np.zeros(1), sigma=0.2, theta=0.15, dt=1.0, decay=0.0, seed=0)
    xs = np.array([noise()[0] for _ in range(20000)])
    # AR(1) with coefficient 1 - theta dt: stationary std sigma sqrt(dt) / sqrt(1 - (1 - theta dt)^2)
    assert xs.std() == pytest.approx(0.2 / np.sqrt(1 - 0.85**2), rel=0.1)
    assert np.corrcoef(xs[:-1], xs[1:])[0, 1] == pytest.approx(0.85, abs=0.02)


def test_noise_copy_pickle_seed():
    noise = DecayingOUNoise(np.zeros(3), seed=42)
    for _ in range(5):
        noise()
    noise.reset()
    noise()
    twins = [copy.deepcopy(noise), pickle.loads(pickle.dumps(noise))]
    ref = [noise() for _ in range(10)]
    for twin in twins:
        assert twin.episode == noise.episode
        assert all(np.array_equal(r, twin()) for r in ref)
    np.random.seed(0)
    a = [DecayingOUNoise(np.zeros(3), seed=42)() for _ in range(2)]
    np.random.seed(1)
    b = DecayingOUNoise(np.zeros(3), seed=42)()
    assert np.array_equal(a[0], a[1]) and np.array_equal(a[0], b)  # no global np.random


def test_noise_vectorized():
    noise = DecayingOUNoise(np.zeros(2), seed=0)
    noise.reset()
    vec = noise.vectorized(3)
    assert [n.episode for n in vec.noises] == [1, 1, 1]
    out = vec()
    assert out.shape == (3, 2) and len({tuple(row) for row in out}) == 3
    again = DecayingOUNoise(np.zeros(2), seed=0)
    again.reset()
    assert np.array_equal(again.vectorized(3)(), out)
    vec.reset([1])
    assert [n.episode for n in vec.noises] == [1, 2, 1]


# ------------------------------------------------------------------ learning
def test_learns_the_bandit_optimum():
    env = DummyVecEnv([Bandit])
    env.seed(0)
    noise = DecayingOUNoise(np.zeros(1), sigma=0.5, decay=0.0, seed=0)
    model = NAF(MlpPolicy, env, seed=0, learning_rate=3e-3, learning_starts=100, batch_size=64, reward_scale=1.0,
                action_noise=noise, policy_kwargs=TINY)
    model.learn(700)
    x = th.linspace(-0.9, 0.9, 7).unsqueeze(1)
    with th.no_grad():
        mu = model.q_net.greedy_action(x)
        assert th.allclose(mu, 0.5 * x, atol=0.08), (mu.squeeze(), 0.5 * x.squeeze())
        grid = th.linspace(-1, 1, 401)
        q = th.stack([model.q_net.q_value(x, th.full_like(x, g)) for g in grid], dim=-1).squeeze(1)
        assert th.allclose(grid[q.argmax(-1)], mu.squeeze(1), atol=0.01)  # argmax_u Q = mu
        p = model.q_net.p_matrix(x).squeeze()
        assert ((p > 4) & (p < 16)).all(), p  # true curvature 8


def test_learns_scalar_lqr_gain():
    gamma = 0.5  # far enough from 1 that a target without gamma gives a visibly different gain
    # Riccati for x' = x + u, cost x^2 + u^2: S = 1 + gamma S - (gamma S)^2 / (1 + gamma S), u = -K x
    s = 1.0
    for _ in range(200):
        s = 1 + gamma * s - (gamma * s) ** 2 / (1 + gamma * s)
    k = gamma * s / (1 + gamma * s)
    env = DummyVecEnv([Lqr])
    env.seed(0)
    noise = DecayingOUNoise(np.zeros(1), sigma=0.3, decay=0.0, seed=0)
    model = NAF("MlpPolicy", env, seed=0, gamma=gamma, tau=0.05, learning_rate=3e-3, learning_starts=200, reward_scale=0.1,
                batch_size=64, action_noise=noise, policy_kwargs=TINY)
    # reward_scale 0.1 keeps Q of O(1); with Q of O(100) the shared trunk drives tanh(mu) into
    # saturation before V has caught up, P collapses and mu never recovers (seen with scale 1).
    model.learn(2500)
    x = np.linspace(-1.5, 1.5, 7, dtype=np.float32)[:, None]
    u, _ = model.predict(x, deterministic=True)
    assert np.allclose(u, -k * x, atol=0.12), (u.ravel(), (-k * x).ravel())


def test_callback_sees_per_episode_loss():
    from stable_baselines3.common.callbacks import BaseCallback

    class EpisodeLoss(BaseCallback):
        def __init__(self):
            super().__init__()
            self.losses: list[float] = []

        def _on_step(self) -> bool:
            if self.locals["dones"][0]:
                self.losses.append(self.model.last_train_loss)
            return True

    cb = EpisodeLoss()
    _pendulum().learn(400, callback=cb)
    assert len(cb.losses) == 2 and all(np.isfinite(cb.losses))


def test_separate_trunks_hold_the_equations_and_round_trip(tmp_path):
    net = _net(shared_trunk=False)
    assert not hasattr(net, "trunk") and len(net.trunks) == 3
    obs = th.randn(32, 4)
    v, mu, l_mat = net(obs)
    th.testing.assert_close(net.value(obs), v)
    th.testing.assert_close(net.greedy_action(obs), mu)
    p = net.p_matrix(obs)
    assert th.linalg.eigvalsh(p).min() > 0  # (3.20)
    u = th.randn(32, 3).clamp(-1, 1)
    assert (net.q_value(obs, u) <= net.q_value(obs, mu) + 1e-6).all()  # (3.22)
    # V's trunk alone moves V: mu and L do not depend on theta^V
    with th.no_grad():
        net.trunks[0][0].weight.add_(1.0)
    v2, mu2, l2 = net(obs)
    assert not th.allclose(v2, v) and th.equal(mu2, mu) and th.equal(l2, l_mat)
    model = _pendulum(policy_kwargs={**TINY, "shared_trunk": False}).learn(120)
    model.save(tmp_path / "m.zip")
    loaded = NAF.load(tmp_path / "m.zip")
    assert loaded.q_net.shared_trunk is False
    _assert_same_state(_state(model), _state(loaded))


def test_linear_learning_rate_schedule_reaches_its_end():
    from selfconf.rl.training import LinearLR

    model = _pendulum(learning_rate=LinearLR(1e-3, 1e-5)).learn(400)
    lr = model.policy.optimizer.param_groups[0]["lr"]
    assert lr == pytest.approx(1e-5, rel=0.02)  # progress remaining 0 at the last update
    assert model.lr_schedule(1.0) == pytest.approx(1e-3) and model.lr_schedule(0.5) == pytest.approx(5.05e-4)
