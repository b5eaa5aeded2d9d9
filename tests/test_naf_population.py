"""Population NAF (``NAF(n_members=K)``): K independent agents trained in lockstep by one batched
update; member k exports as an ordinary single-agent NAF."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import torch as th
from stable_baselines3.common.env_util import make_vec_env
from torch.nn import functional as F

from selfconf.rl import NAF, NAFNetwork
from selfconf.rl.naf import naf_td_target

TINY = {"net_arch": [16, 16]}


def _population(k=3, seed=0, **kw):
    env = make_vec_env("Pendulum-v1", n_envs=k, seed=seed)
    kw.setdefault("learning_starts", 40)
    kw.setdefault("batch_size", 16)
    return NAF("MlpPolicy", env, seed=seed, n_members=k, policy_kwargs=TINY, buffer_size=2000, **kw)


def _single_nets(model):
    """Each member's network as a K = 1 NAFNetwork (online, target)."""
    out = []
    for k in range(model.n_members):
        kw = {**model.policy.net_kwargs, "n_members": 1}
        net, tgt = NAFNetwork(**kw), NAFNetwork(**kw)
        net.load_state_dict(model.q_net.member_state(k))
        tgt.load_state_dict(model.q_net_target.member_state(k))
        out.append((net, tgt))
    return out


def test_population_loss_is_the_sum_of_member_losses():
    model = _population().learn(120)
    obs, actions, next_obs, dones, rewards = model.sample_members(16)
    with th.no_grad():
        target = naf_td_target(rewards, dones, model.q_net_target.value(next_obs), model.gamma, model.reward_scale)
        q = model.q_net.q_value(obs, actions)
        pop = F.mse_loss(q, target, reduction="none").mean(dim=(1, 2)).sum()
        singles = []
        for k, (net, tgt) in enumerate(_single_nets(model)):
            y = naf_td_target(rewards[k], dones[k], tgt.value(next_obs[k]), model.gamma, model.reward_scale)
            singles.append(F.mse_loss(net.q_value(obs[k], actions[k]), y))
    assert float(pop) == pytest.approx(float(sum(singles)), rel=1e-5)


def test_member_minibatch_is_drawn_from_its_own_column():
    # sample_members' rows are rb.<array>[idx, k] for member k, idx the one uniform draw
    model = _population(k=3).learn(120)
    rb = model.replay_buffer
    state = np.random.get_state()
    obs, actions, next_obs, dones, rewards = model.sample_members(16)
    np.random.set_state(state)
    idx, col = np.random.randint(0, rb.pos, size=(3, 16)), np.arange(3)[:, None]
    assert np.array_equal(obs.numpy(), rb.observations[idx, col])
    assert np.array_equal(actions.numpy(), rb.actions[idx, col])
    assert np.array_equal(next_obs.numpy(), rb.next_observations[idx, col])
    assert np.array_equal(rewards.numpy()[..., 0], rb.rewards[idx, col])
    assert np.array_equal(dones.numpy()[..., 0], rb.dones[idx, col] * (1 - rb.timeouts[idx, col]))


def test_member_gradients_ignore_the_other_members_data():
    model = _population(k=3).learn(80)
    obs, actions, next_obs, dones, rewards = model.sample_members(16)

    def grads(o):
        model.policy.optimizer.zero_grad(set_to_none=True)
        q = model.q_net.q_value(o, actions)
        F.mse_loss(q, th.zeros_like(q), reduction="none").mean(dim=(1, 2)).sum().backward()
        return [p.grad[0].clone() for p in model.q_net.parameters()]  # member 0's slices

    before = grads(obs)
    other = obs.clone()
    other[1:] = th.randn_like(other[1:]) * 10  # members 1 and 2 see other data
    after = grads(other)
    for a, b in zip(before, after):
        assert th.equal(a, b)


def test_per_member_gradient_clip():
    model = _population(k=2, max_grad_norm=0.5).learn(60)
    obs, actions, *_ = model.sample_members(16)
    model.policy.optimizer.zero_grad(set_to_none=True)
    q = model.q_net.q_value(obs, actions)
    scale = th.tensor([1.0, 1e4]).reshape(2, 1, 1)  # member 1's loss is huge, member 0's small
    (F.mse_loss(q, th.zeros_like(q), reduction="none") * scale).mean(dim=(1, 2)).sum().backward()
    raw = [p.grad.clone() for p in model.q_net.parameters()]
    norms = model._clip_member_grads()
    clipped = [p.grad for p in model.q_net.parameters()]
    member_norm = lambda gs, k: float(th.sqrt(sum(g[k].square().sum() for g in gs)))  # noqa: E731
    assert member_norm(raw, 0) == pytest.approx(float(norms[0]), rel=1e-5)
    assert member_norm(clipped, 1) == pytest.approx(0.5, rel=1e-4)  # clipped to the bound
    if member_norm(raw, 0) < 0.5:
        assert all(th.equal(r[0], c[0]) for r, c in zip(raw, clipped))  # member 0 untouched


def test_export_member_acts_loads_and_keeps_its_column(tmp_path):
    model = _population(k=3, log_diagnostics=True).learn(150)
    diag = model.pop_diagnostics()
    assert diag["v_mean"].shape == (3,)
    obs = np.stack([model.observation_space.sample() for _ in range(3)])
    pop_actions, _ = model.predict(obs, deterministic=True)
    for k in range(3):
        single = model.export_member(k)
        assert single.n_members == 1 and single.buffer_size == 2000 and single.num_timesteps == 50
        got, _ = single.predict(obs[k : k + 1], deterministic=True)
        np.testing.assert_allclose(got[0], pop_actions[k], atol=1e-6)
        np.testing.assert_array_equal(single.replay_buffer.observations[:50, 0], model.replay_buffer.observations[:50, k])
        single.save(tmp_path / f"m{k}.zip")
        single.save_replay_buffer(tmp_path / f"b{k}.pkl")
        loaded = NAF.load(tmp_path / f"m{k}.zip")
        loaded.load_replay_buffer(tmp_path / f"b{k}.pkl")
        again, _ = loaded.predict(obs[k : k + 1], deterministic=True)
        np.testing.assert_array_equal(again, got)
        assert loaded.replay_buffer.pos == model.replay_buffer.pos
    # member k's Adam state continues where the population's left it
    st = model.policy.optimizer.state[next(iter(model.q_net.parameters()))]
    st1 = single.policy.optimizer.state[next(iter(single.q_net.parameters()))]
    assert float(st["step"]) == float(st1["step"])


def test_a_single_agents_weights_load_into_one_member(tmp_path):
    """The inverse of the export: a single agent's weights.npz put into member k (online and
    target networks, normaliser) makes member k act as that agent; the others keep their weights;
    a file of another network is an error naming it."""
    from selfconf.artifacts import ArtifactError
    from selfconf.rl.training import load_weights, save_weights

    pop = _population(k=3, seed=1).learn(120)
    donor = _population(k=3, seed=2).learn(120).export_member(0)
    before = [pop.q_net.member_state(j) for j in range(3)]
    load_weights(pop, save_weights(donor, tmp_path / "w.npz"), member=1)
    for net, src in ((pop.q_net, donor.q_net), (pop.q_net_target, donor.q_net_target)):
        got = net.member_state(1)
        assert all(th.equal(got[n], t) for n, t in src.state_dict().items())
    for j in (0, 2):
        assert all(th.equal(pop.q_net.member_state(j)[n], t) for n, t in before[j].items())
    obs = np.stack([pop.observation_space.sample() for _ in range(3)])
    np.testing.assert_allclose(pop.predict(obs, deterministic=True)[0][1],
                               donor.predict(obs[1:2], deterministic=True)[0][0], atol=1e-6)
    wide = NAF("MlpPolicy", "Pendulum-v1", seed=0, policy_kwargs={"net_arch": [8, 8]})
    with pytest.raises(ArtifactError, match=r"wide.npz.*do not fit member 2.*q_net.*do not fit member 2"):
        load_weights(pop, save_weights(wide, tmp_path / "wide.npz"), member=2)
    with pytest.raises(IndexError, match="member 3 of a population of 3"):
        load_weights(pop, tmp_path / "w.npz", member=3)


def test_population_is_deterministic_and_members_differ():
    a, b = _population(seed=5).learn(100), _population(seed=5).learn(100)
    for (ka, va), (kb, vb) in zip(a.policy.state_dict().items(), b.policy.state_dict().items()):
        assert ka == kb and th.equal(va, vb), ka
    w = a.q_net.trunk[0].weight
    assert not th.equal(w[0], w[1])  # independent initialisations
    acts = a.replay_buffer.actions[:100]
    assert not np.array_equal(acts[:, 0], acts[:, 1])  # independent exploration


def test_population_needs_one_env_per_member():
    with pytest.raises(ValueError, match="population of 3 members needs a VecEnv of 3"):
        NAF("MlpPolicy", make_vec_env("Pendulum-v1", n_envs=2, seed=0), n_members=3, policy_kwargs=TINY)


@pytest.mark.parametrize("member_streams", [False, True])
def test_members_learn_the_lqr_gain_as_single_agents_do(member_streams):
    """Equal in distribution (not bit-equal: the batched matmul sums in another order): over four
    seeds, the members' gain errors on the scalar LQR of test_naf match four single agents', with
    the global generators shared by the members or (``member_streams``) each member's own
    streams of :mod:`selfconf.rl.streams` and its own noise."""
    from stable_baselines3.common.vec_env import DummyVecEnv

    from selfconf.rl import DecayingOUNoise
    from test_naf import Lqr

    gamma, s = 0.5, 1.0
    for _ in range(200):
        s = 1 + gamma * s - (gamma * s) ** 2 / (1 + gamma * s)
    gain = gamma * s / (1 + gamma * s)
    x = np.linspace(-1.5, 1.5, 7, dtype=np.float32)[:, None]
    kw = dict(gamma=gamma, tau=0.05, learning_rate=3e-3, learning_starts=200, reward_scale=0.1, batch_size=64,
              policy_kwargs={"net_arch": [32, 32]})

    def err(u):
        return float(np.abs(u.ravel() + gain * x.ravel()).max())

    singles = []
    for seed in range(4):
        env = DummyVecEnv([Lqr])
        env.seed(seed)
        m = NAF("MlpPolicy", env, seed=seed, action_noise=DecayingOUNoise(np.zeros(1), sigma=0.3, decay=0.0, seed=seed), **kw)
        singles.append(err(m.learn(2500).predict(x, deterministic=True)[0]))
    env = DummyVecEnv([Lqr] * 4)
    env.seed(0)
    if member_streams:
        streams = dict(member_seeds=list(range(4)), action_noise=DecayingOUNoise.stack(
            [DecayingOUNoise(np.zeros(1), sigma=0.3, decay=0.0, seed=seed) for seed in range(4)]))
    else:
        streams = dict(action_noise=DecayingOUNoise(np.zeros(1), sigma=0.3, decay=0.0, seed=0))
    pop = NAF("MlpPolicy", env, seed=0, n_members=4, **streams, **kw).learn(4 * 2500)
    members = [err(pop.export_member(k).predict(x, deterministic=True)[0]) for k in range(4)]
    assert max(singles) < 0.15 and max(members) < 0.15, (singles, members)
    assert abs(np.mean(members) - np.mean(singles)) < 0.05, (singles, members)


def _own_streams(seeds, nominal_seed, **kw):
    """A population whose member k is built from ``seeds[k]`` alone: its environment, its noise and
    (``member_seeds``) its initial weights, minibatches and warm-up actions; ``nominal_seed`` is
    NAF's own ``seed`` (the global generators), which then must not matter."""
    import gymnasium as gym
    from stable_baselines3.common.vec_env import DummyVecEnv

    from selfconf.rl.noise import DecayingOUNoise
    from selfconf.rl.streams import seed_sequence

    class OwnSeed(gym.Wrapper):  # SB3 seeds a VecEnv's env i with seed + i: keep the member's own stream
        def reset(self, *, seed=None, options=None):
            return self.env.reset(options=options)

    def env(s):
        def make():
            e = gym.make("Pendulum-v1")
            e.reset(seed=s)  # later resets continue this member's stream
            return OwnSeed(e)
        return make

    noise = DecayingOUNoise.stack([DecayingOUNoise.for_action_dim(1, sigma=0.2, theta=0.15, scale=1.0, decay=0.01,
                                                                  seed=seed_sequence(s, "noise")) for s in seeds])
    return NAF("MlpPolicy", DummyVecEnv([env(s) for s in seeds]), seed=nominal_seed, n_members=len(seeds),
               member_seeds=list(seeds), action_noise=noise, policy_kwargs=TINY, buffer_size=2000,
               learning_starts=40, batch_size=16, **kw)


def test_member_streams_update_as_the_shared_generators_path_does():
    """With ``member_seeds`` Adam and the target lerp run on each member's slices (so that a
    member's bytes do not depend on its companions): from the same weights, replay buffer and
    minibatches, a few updates (Adam's step count and bias correction, clip, lerp, normaliser)
    give the whole-tensor path's weights, moments and targets to float rounding."""
    own = _own_streams([7, 8, 9], nominal_seed=0)
    shared = _population(k=3, seed=0)
    own.learn(3 * 60)  # past learning_starts (40): the buffer holds 60 steps, Adam has state
    shared.learn(3 * 41)
    shared.policy.load_state_dict(own.policy.state_dict())
    shared.policy.optimizer.load_state_dict(copy.deepcopy(own.policy.optimizer.state_dict()))  # else shares own's moments
    shared.replay_buffer = own.replay_buffer
    batches = [own.sample_members(16) for _ in range(4)]
    for model in (own, shared):
        queue = list(batches)
        model.sample_members = lambda batch_size, queue=queue: queue.pop(0)
        model.train(gradient_steps=4, batch_size=16)
    for a, b in ((own.q_net, shared.q_net), (own.q_net_target, shared.q_net_target)):
        for (name, x), y in zip(a.state_dict().items(), b.state_dict().values()):
            th.testing.assert_close(x, y, rtol=1e-5, atol=1e-6, msg=name)
    moments = [(own.policy.optimizer.state[p], shared.policy.optimizer.state[q])
               for p, q in zip(own.q_net.parameters(), shared.q_net.parameters())]
    for sa, sb in moments:
        assert float(sa["step"]) == float(sb["step"])
        th.testing.assert_close(sa["exp_avg"], sb["exp_avg"], rtol=1e-5, atol=1e-7)
        th.testing.assert_close(sa["exp_avg_sq"], sb["exp_avg_sq"], rtol=1e-5, atol=1e-9)


def test_member_seeds_make_a_member_independent_of_its_companions():
    """With ``member_seeds`` a member trains to the same bytes whatever population it is in and
    wherever it stands in it (the batched kernels are exact per member on these CPUs: every member's
    slice of a batched matmul is the matmul of its slice); without them its initial weights and
    minibatches come from generators shared with its companions."""
    a = _own_streams([7, 8], nominal_seed=0).learn(2 * 120)
    b = _own_streams([9, 8, 7], nominal_seed=3).learn(3 * 120)
    for ka, kb in ((0, 2), (1, 1)):
        sa, sb = a.q_net.member_state(ka), b.q_net.member_state(kb)
        assert all(th.equal(sa[n], sb[n]) for n in sa), (ka, kb)
        ta, tb = a.q_net_target.member_state(ka), b.q_net_target.member_state(kb)
        assert all(th.equal(ta[n], tb[n]) for n in ta)
        np.testing.assert_array_equal(a.replay_buffer.actions[:120, ka], b.replay_buffer.actions[:120, kb])
    shared = _population(k=2, seed=7).learn(2 * 120), _population(k=3, seed=7).learn(3 * 120)
    w0 = [m.q_net.trunk[0].weight[1] for m in shared]
    assert not th.equal(w0[0], w0[1])  # member 1 of 2 and of 3 differ from the first draw on


@pytest.mark.parametrize("order", [[9, 10, 11, 7, 8], [11, 7, 9, 8, 10]])
def test_member_seeds_clip_each_member_as_wherever_it_stands(order):
    """The gradient-norm clip (here active at every update) sums a member's squared gradients
    tensor by tensor in a fixed order: a reduction over the stacked (tensors, K) sums rounded by a
    member's position for some K (5 here), so a member's bytes depended on it once its
    gradients were clipped (Chapter 9's Case 4 seed 4 as member 4 of 5 and as member 0 of 5
    ended 550 episodes at -40,766 and -77,176)."""
    a = _own_streams([7, 8, 9, 10, 11], nominal_seed=0, max_grad_norm=1e-3).learn(5 * 120)
    b = _own_streams(order, nominal_seed=0, max_grad_norm=1e-3).learn(5 * 120)
    for ka, seed in enumerate([7, 8, 9, 10, 11]):
        kb = order.index(seed)
        sa, sb = a.q_net.member_state(ka), b.q_net.member_state(kb)
        assert all(th.equal(sa[n], sb[n]) for n in sa), (seed, ka, kb)


def test_member_streams_are_saved_and_exported_without_them(tmp_path):
    """A saved population keeps its members' generators (a resume draws what the uninterrupted run
    would); an exported member is an ordinary agent; bad ``member_seeds`` are errors naming them."""
    model = _own_streams([4, 5], nominal_seed=4).learn(2 * 80)
    model.save(tmp_path / "pop.zip")
    model.save_replay_buffer(tmp_path / "pop.pkl")
    loaded = NAF.load(tmp_path / "pop.zip", env=model.get_env())
    loaded.load_replay_buffer(tmp_path / "pop.pkl")
    assert loaded.member_seeds == [4, 5] and loaded.policy.net_kwargs["member_seeds"] == [4, 5]
    for x, y in zip(model.sample_members(16), loaded.sample_members(16)):  # the same next draws
        assert th.equal(x, y)
    single = model.export_member(1)
    assert single.member_seeds is None and "member_seeds" not in single.policy_kwargs
    single.save(tmp_path / "one.zip")
    assert NAF.load(tmp_path / "one.zip").n_members == 1
    with pytest.raises(ValueError, match="member_seeds is for a population"):
        NAF("MlpPolicy", "Pendulum-v1", member_seeds=[1], policy_kwargs=TINY)
    with pytest.raises(ValueError, match=r"member_seeds needs 3 ints.*\[1, 2\]"):
        _population(k=3, member_seeds=[1, 2])
    foreach = NAF("MlpPolicy", make_vec_env("Pendulum-v1", n_envs=2, seed=0), n_members=2, member_seeds=[1, 2],
                  learning_starts=10, batch_size=8, policy_kwargs={**TINY, "optimizer_kwargs": {"foreach": True}})
    with pytest.raises(ValueError, match="member_seeds needs torch's fused Adam"):
        foreach.learn(2 * 12)


def test_make_naf_member_streams_passes_the_member_seeds():
    from conftest import ROOT
    from selfconf.config import load_params
    from selfconf.rl.training import make_naf

    n = load_params(ROOT / "params.yaml").ch9.naf
    vec = make_vec_env("Pendulum-v1", n_envs=2, seed=0)
    assert make_naf(n, vec, 0, member_seeds=[3, 5], member_streams=True).member_seeds == [3, 5]
    assert make_naf(n, vec, 0, member_seeds=[3, 5]).member_seeds is None  # the recorded trainings' default
    with pytest.raises(ValueError, match="member_streams needs member_seeds"):
        make_naf(n, make_vec_env("Pendulum-v1", n_envs=1, seed=0), 0, member_streams=True)
