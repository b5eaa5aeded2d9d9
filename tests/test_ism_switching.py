"""The Chapter 6 switching environment: substeps, flag mapping (6.16), reward (6.17), observation
(6.15), and its equivalence with the Chapter 5 closed loop it steps."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from conftest import ROOT, merge, smoke_params_dict
from selfconf.config import ConfigError, load_params, parse_params
from selfconf.control.switched import simulate
from selfconf.envs import ism_switching as sw
from selfconf.robots.planar import comau_planar


@pytest.fixture(scope="module")
def p():
    return parse_params(smoke_params_dict())


def _fixed_spec(p, sigma0=1):
    traj = p.ch6.validation.trajectories[p.ch6.validation.figure_trajectory]
    return dataclasses.replace(sw.EpisodeSpec.from_cfg(traj), sigma0=sigma0)


def _run(env, actions):
    obs, _ = env.reset(seed=0)
    out = []
    for a in actions:
        obs, r, term, trunc, info = env.step(np.array([a], np.float32))
        out.append((obs, r, term, trunc, info))
        if term or trunc:
            break
    return out


def test_one_step_is_one_decision_of_1000_simulation_steps(p):
    env = sw.make_gym_env(p.ch5.comau, p.ch6, 0.0, seed=0)
    env.reset(seed=0)
    physics = env.dm_env.physics
    n_sub = round(p.ch6.episode.decision_dt / p.ch5.comau.sim.dt)
    assert n_sub == 1000
    assert physics.time() == pytest.approx(p.ch6.episode.decision_dt)  # the random first interval ran
    env.step(np.array([1.0], np.float32))
    assert physics._k == 2 * n_sub
    steps = 1
    while True:
        *_, term, trunc, _ = env.step(np.array([2.0], np.float32))
        steps += 1
        if term or trunc:
            break
    # 100 intervals of 0.05 s: the first chosen at random, 99 by the agent; a time limit, not a termination
    assert steps == p.ch6.episode.n_decisions - 1 == 99
    assert trunc and not term
    assert physics.time() == pytest.approx(p.ch6.episode.t_final)
    assert physics._k == physics.n_steps


@pytest.mark.parametrize("a, sigma", [(1.0, 1), (1.2, 1), (1.4999, 1), (1.5, 2), (1.8, 2), (2.0, 2)])
def test_flag_is_the_rounded_action(a, sigma):
    assert sw.structure_from_action([a]) == sigma


@pytest.mark.parametrize("bad", [0.99, 2.01, math.nan, math.inf])
def test_out_of_range_action_is_an_error_never_clipped(p, bad):
    with pytest.raises(ValueError, match=r"outside \[1, 2\]"):
        sw.structure_from_action([bad])
    env = sw.make_gym_env(p.ch5.comau, p.ch6, 0.0, seed=0)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"outside \[1, 2\]"):
        env.step(np.array([bad]))
    with pytest.raises(ValueError, match="one value"):
        sw.structure_from_action([1.0, 2.0])


def test_reward_terms_are_norms_of_normalised_rms(p):
    cfg = p.ch6.reward
    rms = {"tau": np.array([1424.1, 0.0, 0.0]), "e": np.array([0.0, 1.5708, 1.5708]),
           "ed": np.array([0.0, 0.0, 0.0]), "edd": np.array([30.0, 40.0, 0.0])}
    t = sw.reward_terms(rms, cfg)
    assert t == pytest.approx({"r_tau": 1.0, "r_e": math.sqrt(2.0), "r_ed": 0.0, "r_edd": 5.0})
    # (6.17): the weights of the thesis, the cost only for the centralized structure
    assert (cfg.c1, cfg.c2, cfg.c3, cfg.c4) == (50.0, 500.0, 1000.0, 100.0)
    base = -(50.0 * 1.0 + 500.0 * math.sqrt(2.0) + 100.0 * 5.0)
    assert sw.switching_reward(t, cfg, 200.0, sigma=1) == pytest.approx(base)
    assert sw.switching_reward(t, cfg, 200.0, sigma=2) == pytest.approx(base - 200.0)


def test_cost_only_charges_centralized_intervals(p):
    policy = [1.0, 2.0, 2.0, 1.0, 1.0, 2.0] * 3
    runs = {c: _run(sw.make_gym_env(p.ch5.comau, p.ch6, c, seed=0, trajectory=_fixed_spec(p)), policy)
            for c in (0.0, 50.0)}
    for (o0, r0, *_, i0), (o1, r1, *_, i1) in zip(runs[0.0], runs[50.0]):
        np.testing.assert_array_equal(o0, o1)  # the cost never changes the dynamics
        assert r1 == pytest.approx(r0 - (50.0 if i0["sigma"] == 2 else 0.0), abs=1e-9)
        assert i1["cost"] == (50.0 if i0["sigma"] == 2 else 0.0)
        terms = {k: i1[k] for k in ("r_tau", "r_e", "r_ed", "r_edd")}
        assert r1 == pytest.approx(sw.switching_reward(terms, p.ch6.reward, 50.0, i1["sigma"]))


def test_switches_are_counted_against_the_previous_interval(p):
    env = sw.make_gym_env(p.ch5.comau, p.ch6, 0.0, seed=0, trajectory=_fixed_spec(p, sigma0=1))
    out = _run(env, [1.0, 2.0, 2.0, 1.0])
    assert [i["switched"] for *_, i in out] == [False, True, False, True]
    assert [i["sigma"] for *_, i in out] == [1, 2, 2, 1]
    assert env.dm_env.physics.n_switches == 2


@pytest.mark.parametrize("mode, action", [("dec", 1.0), ("cen", 2.0)])
def test_a_constant_structure_is_the_chapter_5_closed_loop(p, mode, action):
    """Stepping the compiled loop in 0.05 s segments gives exactly the one-call Chapter 5 run."""
    spec = _fixed_spec(p, sigma0=int(action))
    env = sw.make_gym_env(p.ch5.comau, p.ch6, 0.0, seed=0, trajectory=spec, trace_every=50)
    _run(env, [action] * 200)
    trace = env.dm_env.physics.trace()
    c = p.ch5.comau
    ref = sw.episode_reference(spec, p.ch6.episode.t_final, c.sim.dt, c.cruise_factor)
    n = ref.q.shape[0] - 1
    ref = type(ref)(ref.q[:n], ref.qd[:n], ref.qdd[:n])
    one = simulate(comau_planar(c.robot), c.control, ref, c.sim.dt, spec.q0, k_r_nominal=np.array(c.robot.k_r),
                   mode=mode, log_every=50)
    for key in ("q", "qd", "tau", "eta"):
        np.testing.assert_array_equal(trace[key], one.logs[key], err_msg=key)
    np.testing.assert_array_equal(trace["t"], one.t)


def test_interval_rms_covers_every_simulation_step(p):
    spec = _fixed_spec(p)
    env = sw.make_gym_env(p.ch5.comau, p.ch6, 0.0, seed=0, trajectory=spec, trace_every=1)
    env.reset(seed=0)
    physics = env.dm_env.physics
    env.step(np.array([2.0], np.float32))
    tr = physics.trace()
    seg = slice(1000, 2000)  # the interval the agent's first action ran
    e = tr["qr"][seg] - tr["q"][seg]
    np.testing.assert_allclose(physics.interval_rms["e"], np.sqrt((e ** 2).mean(axis=0)), rtol=1e-12)
    np.testing.assert_allclose(physics.interval_rms["tau"], np.sqrt((tr["tau"][seg] ** 2).mean(axis=0)), rtol=1e-12)
    edd = tr["qddr"][seg] - tr["qdd"][seg]
    np.testing.assert_allclose(physics.interval_rms["edd"], np.sqrt((edd ** 2).mean(axis=0)), rtol=1e-12)


def test_observation_is_6_15_at_the_decision_instant(p):
    spec = _fixed_spec(p, sigma0=2)
    env = sw.make_gym_env(p.ch5.comau, p.ch6, 0.0, seed=0, trajectory=spec, trace_every=1)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (15,)
    physics = env.dm_env.physics
    env.step(np.array([2.0], np.float32))  # logs step k = 1000, the state the first observation saw
    tr = physics.trace()
    r = p.ch6.reward
    k = 1000
    np.testing.assert_allclose(obs[0:3], ((tr["qr"][k] - tr["q"][k]) / r.e_scale).astype(np.float32), rtol=1e-6)
    np.testing.assert_allclose(obs[3:6], ((tr["qdr"][k] - tr["qd"][k]) / r.ed_scale).astype(np.float32), rtol=1e-6)
    # e_ddot: backward difference of e_dot over the last simulation step
    ed_now, ed_prev = tr["qdr"][k] - tr["qd"][k], tr["qdr"][k - 1] - tr["qd"][k - 1]
    np.testing.assert_allclose(obs[6:9], ((ed_now - ed_prev) / p.ch5.comau.sim.dt / r.edd_scale).astype(np.float32),
                               rtol=1e-4, atol=1e-6)
    np.testing.assert_allclose(obs[12:15], (tr["tau"][k - 1] / np.array(r.tau_scale)).astype(np.float32), rtol=1e-6)


def test_centralized_estimate_is_reported_as_a_torque(p):
    env = sw.make_gym_env(p.ch5.comau, p.ch6, 0.0, seed=0, trajectory=_fixed_spec(p, sigma0=2))
    env.reset(seed=0)
    physics = env.dm_env.physics
    v = physics._field("v")
    B_hat = physics.robot.B(physics._field("q"), physics.k_r_nominal)
    np.testing.assert_allclose(physics.estimate_torque(), B_hat @ v)
    physics.set_structure(1)
    np.testing.assert_array_equal(physics.estimate_torque(), v)  # torque-domain decentralized ISM


def _torque_jump(p, bumpless: bool) -> float:
    cfg = p.ch6.model_copy(update={"episode": p.ch6.episode.model_copy(update={"bumpless_transfer": bumpless})})
    env = sw.make_gym_env(p.ch5.comau, cfg, 0.0, seed=0, trajectory=_fixed_spec(p, sigma0=2), trace_every=1)
    _run(env, [2.0] * 10 + [1.0])  # centralized for 0.55 s, then switch to decentralized
    tau = env.dm_env.physics.trace()["tau"]
    k = 11 * 1000
    return float(np.abs(tau[k] - tau[k - 1]).max())


def test_without_bumpless_transfer_a_switch_makes_a_torque_peak(p):
    assert p.ch6.episode.bumpless_transfer is False  # Fig 6.6
    jump, smooth = _torque_jump(p, False), _torque_jump(p, True)
    assert smooth < 1.0          # N m: the estimate is chosen to keep tau continuous
    assert jump > 50.0 * smooth  # the decentralized ISM restarts from a zero estimate: gravity is lost


def test_random_episodes_follow_the_sampling_ranges(p):
    ep = p.ch6.episode
    lo, hi = np.deg2rad(np.array(ep.q_range_deg)).T
    rng = np.random.default_rng(3)
    specs = [sw.sample_episode(rng, p.ch6) for _ in range(200)]
    for s in specs:
        assert np.all((s.q0_ref >= lo) & (s.q0_ref <= hi)) and np.all((s.q_tm >= lo) & (s.q_tm <= hi))
        assert ep.t_m_range[0] <= s.t_m <= ep.t_m_range[1]
        np.testing.assert_allclose(s.q0 - s.q0_ref, np.deg2rad(ep.initial_offset_deg))
    assert {s.sigma0 for s in specs} == {1, 2}
    ref = sw.episode_reference(specs[0], ep.t_final, p.ch5.comau.sim.dt, p.ch5.comau.cruise_factor)
    k_m = int(round(specs[0].t_m / p.ch5.comau.sim.dt))
    np.testing.assert_allclose(ref.q[0], specs[0].q0_ref)
    np.testing.assert_allclose(ref.q[k_m], specs[0].q_tm, atol=1e-9)
    np.testing.assert_allclose(ref.q[-1], specs[0].q0_ref, atol=1e-9)


def test_same_seed_same_episode(p):
    runs = []
    for _ in range(2):
        env = sw.make_gym_env(p.ch5.comau, p.ch6, 50.0, seed=0)
        obs, _ = env.reset(seed=7)
        seq = [obs]
        for a in (1.0, 2.0, 1.7):
            seq.append(env.step(np.array([a], np.float32))[0])
        runs.append(np.concatenate(seq))
    np.testing.assert_array_equal(runs[0], runs[1])
    other = sw.make_gym_env(p.ch5.comau, p.ch6, 50.0, seed=0)
    assert not np.array_equal(other.reset(seed=8)[0], runs[0][:15])


def test_gymnasium_and_sb3_accept_the_environment(p):
    from stable_baselines3.common.env_checker import check_env

    env = sw.make_gym_env(p.ch5.comau, p.ch6, 50.0, seed=0)
    check_env(env, warn=False)
    assert env.action_space.low[0] >= 1.0 and env.action_space.high[0] <= 2.0


def test_bad_configuration_names_the_key(p):
    raw = smoke_params_dict()
    with pytest.raises(ConfigError, match="ch6.episode"):
        parse_params(merge(raw, {"ch6": {"episode": {"t_m_range": [0.5, 6.0]}}}))
    with pytest.raises(ConfigError, match="ch6.reward"):
        parse_params(merge(raw, {"ch6": {"reward": {"tau_scale": [1.0, 2.0]}}}))
    with pytest.raises(ConfigError, match="ch6"):
        parse_params(merge(raw, {"ch6": {"costs": [0, 0]}}))
    with pytest.raises(ConfigError, match="thesis_costs"):
        parse_params(merge(raw, {"ch6": {"costs": [0, 50], "thesis_costs": [0, 200]}}))
    with pytest.raises(ValueError, match="cost"):
        sw.make_env(p.ch5.comau, p.ch6, -1.0)
    bad = p.ch6.model_copy(update={"episode": p.ch6.episode.model_copy(update={"decision_dt": 0.05001})})
    with pytest.raises(ValueError, match="decision_dt"):
        sw.make_env(p.ch5.comau, bad, 0.0)


def test_params_yaml_holds_the_thesis_setup():
    p = load_params(ROOT / "params.yaml")
    assert p.ch6.episodes == 500 and list(p.ch6.thesis_costs) == [0, 50, 200]
    assert set(p.ch6.thesis_costs) <= set(p.ch6.costs)
    assert p.ch6.episode.t_final == 5.0 and p.ch6.episode.decision_dt == 0.05
    assert p.ch5.comau.sim.dt == 5e-5
