"""Chapter 9 training, resuming, test simulations, artifacts and their inspection (smoke budgets)."""

from __future__ import annotations

import filecmp

import numpy as np
import pytest

from conftest import merge, smoke_params_dict
from selfconf.chapters.ch09.evaluation import naf_properties, rollouts, scene_seeds, smallest_eigenvalue_of_p
from selfconf.chapters.ch09.specs import make_gym, run_spec
from selfconf.cli import inspect, main as cli_main
from selfconf.config import parse_params
from selfconf.envs.reward import reward
from selfconf.report.stats import stratified_bootstrap_ci, summarise
from selfconf.rl import runs
from selfconf.rl.training import (CHECKPOINTS, EPISODES, WEIGHTS, EpisodeSeeding, MemberVecEnv, RunPaths, episode_seed,
                                  load_weights, make_naf, read_episodes, save_weights)


def _same_rows(a, b) -> bool:
    """Row lists equal at the precision of the metrics files, NaN (no update yet) equal to NaN."""
    import json

    from selfconf.io import _clean

    return json.dumps(_clean(a), sort_keys=True) == json.dumps(_clean(b), sort_keys=True)


def _cfg(**ch9):
    return parse_params(merge(smoke_params_dict(), {"ch9": ch9})).ch9


def train(cfg, paths, **kw):
    """Chapter 9's run ``paths`` (case, seed) through the one runner."""
    return runs.train(run_spec(cfg, paths), **kw)


def load_agent(cfg, paths):
    spec = run_spec(cfg, paths)
    return spec.load(), spec.make_env


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """One uninterrupted 3-episode training of Case 4 with checkpoints."""
    cfg = _cfg(episodes=3)
    paths = RunPaths(tmp_path_factory.mktemp("run"), "case4", 0)
    rows = train(cfg, paths, save_checkpoints=True, progress=False)
    return cfg, paths, rows


def test_training_writes_its_artifacts(trained):
    cfg, paths, rows = trained
    assert [r["episode"] for r in rows] == [1, 2, 3]
    assert _same_rows(read_episodes(paths.train / EPISODES), rows)
    assert sorted(p.name for p in (paths.train / CHECKPOINTS).iterdir()) == ["ep0001.npz", "ep0002.npz", "ep0003.npz"]
    assert filecmp.cmp(paths.train / WEIGHTS, paths.train / CHECKPOINTS / "ep0003.npz", shallow=False)
    assert (paths.models / "model.zip").exists() and (paths.models / "replay_buffer.pkl").exists()
    assert not paths.work.exists()  # resume state removed once finished
    # the noise decays once per episode: 1, 0.99, 0.9801 (Table 9.1 decay 0.01)
    assert [r["noise_scale"] for r in rows] == pytest.approx([1.0, 0.99, 0.99**2])


def test_episode_log_matches_the_environment(trained):
    cfg, paths, rows = trained
    for r in rows:
        assert r["reward"] < 0 and r["rms_dt"] > 0 and 0 <= r["collisions"] <= cfg.env.n_steps


def test_interrupted_training_resumes_to_identical_bytes(trained, tmp_path):
    cfg, ref, rows = trained
    paths = RunPaths(tmp_path, "case4", 0)
    part = train(cfg, paths, save_checkpoints=True,
                 progress=False, stop_after=2)
    assert len(part) == 2 and (paths.work / "state.pkl").exists()
    again = train(cfg, paths, save_checkpoints=True, progress=False)
    assert _same_rows(again, rows)
    for rel in (WEIGHTS, EPISODES, f"{CHECKPOINTS}/ep0002.npz"):
        assert filecmp.cmp(ref.train / rel, paths.train / rel, shallow=False), rel
    for rel in ("replay_buffer.pkl", "model.zip"):
        assert filecmp.cmp(ref.models / rel, paths.models / rel, shallow=False), rel


def test_resume_state_of_another_configuration_is_ignored(tmp_path, capsys):
    cfg = _cfg(episodes=3)
    paths = RunPaths(tmp_path, "case1", 0)
    train(cfg, paths, progress=False, stop_after=2)
    assert (paths.work / "state.pkl").exists()
    other = _cfg(episodes=3, reward={"c2": 100.0})
    rows = train(other, paths, progress=False)
    assert len(rows) == 3
    assert "another configuration" in capsys.readouterr().out


def test_unknown_case_is_a_clear_error(tmp_path):
    with pytest.raises(KeyError, match="unknown case 'case9'"):
        run_spec(_cfg(), RunPaths(tmp_path, "case9", 0))


def test_episode_seeding_makes_episodes_history_free():
    cfg = _cfg()
    a = EpisodeSeeding(make_gym(cfg, cfg.cases["case4"], 0), seed=3)
    b = EpisodeSeeding(make_gym(cfg, cfg.cases["case4"], 0), seed=3, episode=2)
    first = [a.reset(seed=123)[0] for _ in range(3)]  # a passed seed is ignored
    assert np.array_equal(first[2], b.reset()[0])
    assert not np.array_equal(first[0], first[1])
    assert episode_seed(3, 2) != episode_seed(2, 3)


def test_member_vec_env_steps_as_sb3s_dummy_vec_env():
    # the trainings' VecEnv hands back the environments' own info dicts instead of deep copies;
    # everything it returns equals SB3's DummyVecEnv's, across the reset that ends each episode
    from stable_baselines3.common.vec_env import DummyVecEnv

    cfg = _cfg()

    def envs():
        return [lambda s=s: EpisodeSeeding(make_gym(cfg, cfg.cases["case4"], s), seed=s) for s in (0, 1)]

    ours, sb3 = MemberVecEnv(envs()), DummyVecEnv(envs())
    assert np.array_equal(ours.reset(), sb3.reset())
    actions = np.random.default_rng(0).uniform(-0.5, 0.5, size=(cfg.env.n_steps + 5, 2, 6)).astype(np.float32)
    ends = 0
    for a in actions:
        got, want = ours.step(a), sb3.step(a)
        for x, y in zip(got[:3], want[:3]):
            assert np.array_equal(x, y)
        for gi, wi in zip(got[3], want[3], strict=True):
            assert gi.keys() == wi.keys()
            assert all(np.array_equal(gi[k], wi[k]) for k in gi)
        ends += int(got[2].any())
    assert ends == 1  # both episodes ended once, at n_steps


def test_weights_round_trip_and_clear_errors(trained, tmp_path):
    cfg, paths, _ = trained
    model, make_env = load_agent(cfg, paths)
    obs = make_env(5).reset(seed=5)[0]
    out = save_weights(model, tmp_path / "w.npz")
    assert filecmp.cmp(out, paths.train / WEIGHTS, shallow=False)
    fresh = make_naf(cfg.naf, make_env(0), seed=1)
    assert not np.allclose(fresh.predict(obs, deterministic=True)[0], model.predict(obs, deterministic=True)[0])
    load_weights(fresh, out)
    assert np.array_equal(fresh.predict(obs, deterministic=True)[0], model.predict(obs, deterministic=True)[0])
    with pytest.raises(FileNotFoundError, match="no such weights file"):
        load_weights(fresh, tmp_path / "missing.npz")
    (tmp_path / "bad.npz").write_bytes(b"not a zip")
    with pytest.raises(ValueError, match="bad.npz: not a readable weights file"):
        load_weights(fresh, tmp_path / "bad.npz")
    wide = make_naf(_cfg(naf={"net_arch": [16, 16]}).naf, make_env(0), seed=0)
    with pytest.raises(ValueError, match="do not fit this network.*shape differs"):
        load_weights(wide, out)


def test_rollouts_agree_with_a_hand_written_loop(trained):
    cfg, paths, _ = trained
    model, make_env = load_agent(cfg, paths)
    seeds = scene_seeds(2, cfg.eval.seed_offset)
    res = rollouts(lambda o: model.predict(o, deterministic=True)[0], make_env, seeds, trace=True)
    for i, s in enumerate(seeds):
        env = make_env(s)
        obs, _ = env.reset(seed=s)
        total, d2, coll, done = 0.0, [], 0, False
        while not done:
            a = model.predict(obs, deterministic=True)[0]
            obs, r, term, trunc, info = env.step(a)
            assert r == pytest.approx(float(reward(info["d_target"], a, info["d_obstacle"], cfg.reward)), rel=1e-5)
            total += r
            d2.append(info["d_target"] ** 2)
            coll += info["d_obstacle"] <= 0
            done = term or trunc
        assert res["reward"][i] == pytest.approx(total)
        assert res["rms_dt"][i] == pytest.approx(np.sqrt(np.mean(d2)))
        assert res["collisions"][i] == coll
    assert res["observations"].shape == (2, cfg.env.n_steps, 22)


def test_naf_properties_hold_on_a_trained_network(trained):
    cfg, paths, _ = trained
    model, make_env = load_agent(cfg, paths)
    obs = np.stack([make_env(s).reset(seed=s)[0] for s in range(20)])
    props = naf_properties(model.policy.q_net, obs)
    assert props["min_eig_P"] > 0 and props["max_A"] <= 0
    assert props["max_grad_at_mu"] < 1e-5 and props["max_q_minus_v_at_mu"] < 1e-5


def test_smallest_eigenvalue_of_p_is_exact_for_an_ill_conditioned_l():
    """P = L L^T for L = [[a, 0], [b, c]] has det a^2 c^2 and trace a^2 + b^2 + c^2, so its smallest
    eigenvalue is 2 det / (T + sqrt(T^2 - 4 det)) (no cancellation). With L's diagonal at its lower
    bound (1e-3) and an off-diagonal at its bound (1e2) that is ~1e-16: P formed in float32 cannot
    hold it (round-off ~1e-7 ||L||^2 ~ 1e-3), the squared singular values of L in float64 can."""
    import torch

    l_mat = torch.tensor([[[1e-3, 0.0], [1e2, 1e-3]], [[0.5, 0.0], [0.3, 2.0]]], dtype=torch.float32)
    a, b, c = (float(l_mat[0, i, j]) for i, j in ((0, 0), (1, 0), (1, 1)))  # the float32 entries, exactly
    det, trace = (a * c) ** 2, a * a + b * b + c * c
    exact = 2 * det / (trace + np.sqrt(trace * trace - 4 * det))
    assert 0.9e-16 < exact < 1.1e-16
    assert smallest_eigenvalue_of_p(l_mat) == pytest.approx(exact, rel=1e-6)
    float32_p = torch.linalg.eigvalsh((l_mat @ l_mat.transpose(-1, -2)).double()).min()
    assert abs(float(float32_p) - exact) > 10 * exact  # what the check read before: noise, not P's eigenvalue
    # a well-conditioned batch: the same as the eigenvalues of P formed in float64
    well = torch.tril(torch.rand((16, 6, 6), generator=torch.Generator().manual_seed(0))) + torch.eye(6)
    p64 = well.double() @ well.double().transpose(-1, -2)
    assert smallest_eigenvalue_of_p(well) == pytest.approx(float(torch.linalg.eigvalsh(p64).min()), rel=1e-10)


def test_inspect_reads_every_artifact(trained, tmp_path, capsys):
    cfg, paths, _ = trained
    n = 3 * cfg.env.n_steps
    assert f"transitions: {n} of capacity {cfg.naf.buffer_size}" in "\n".join(inspect(paths.models / "replay_buffer.pkl"))
    assert f"trained steps: {n}" in "\n".join(inspect(paths.models / "model.zip"))
    assert "3 episodes" in inspect(paths.train / EPISODES)[0]
    assert "q_net.head.weight" in "\n".join(inspect(paths.train / WEIGHTS))
    assert cli_main(["inspect", str(tmp_path / "nothing.zip")]) == 2
    assert "no such file" in capsys.readouterr().err
    (tmp_path / "x.txt").write_text("x")
    assert cli_main(["inspect", str(tmp_path / "x.txt")]) == 2
    assert "unknown artifact type" in capsys.readouterr().err


def test_bootstrap_interval():
    rng = np.random.default_rng(1)
    groups = [rng.normal(m, 1.0, 30) for m in (0.0, 0.5, 1.0)]
    mean, lo, hi = stratified_bootstrap_ci(groups, seed=0)
    assert lo < mean < hi
    assert (mean, lo, hi) == stratified_bootstrap_ci(groups, seed=0)
    # seed-to-seed spread widens the interval against one pooled run
    _, plo, phi = stratified_bootstrap_ci([np.concatenate(groups)], seed=0)
    assert hi - lo > phi - plo
    s = summarise(groups)
    assert s["per_seed"] == pytest.approx([g.mean() for g in groups])
    assert s["seed_std"] == pytest.approx(np.std([g.mean() for g in groups], ddof=1))


def test_runs_train_as_their_case_population_once(tmp_path):
    """Two seeds of a case: the first stage trains both, the second copies its run; the same bytes
    whichever runs first; a population of one is runs.train()'s single run."""
    from selfconf.chapters.ch09.population import train_ch9_member
    from selfconf.rl.population import COMPLETE

    cfg = _cfg(episodes=2, seeds=[0, 1])
    a = train_ch9_member(cfg, "case1", 1, tmp_path / "a", progress=False)
    marker = tmp_path / "a" / "ch9" / ".population" / "case1" / COMPLETE
    stamp = marker.stat().st_mtime_ns
    a0 = train_ch9_member(cfg, "case1", 0, tmp_path / "a", progress=False)
    assert marker.stat().st_mtime_ns == stamp  # copied, not trained again
    b0 = train_ch9_member(cfg, "case1", 0, tmp_path / "b", progress=False)  # the other order
    for x, y in ((a0, b0),):
        for rel in (WEIGHTS, EPISODES):
            assert filecmp.cmp(x.train / rel, y.train / rel, shallow=False), rel
    assert not filecmp.cmp(a.train / WEIGHTS, a0.train / WEIGHTS, shallow=False)  # two members, two agents
    # a population of one is the single agent
    one = _cfg(episodes=2, seeds=[0])
    p = train_ch9_member(one, "case1", 0, tmp_path / "c", progress=False)
    ref = RunPaths(tmp_path / "d", "case1", 0)
    train(one, ref, progress=False)
    for rel in (WEIGHTS, EPISODES):
        assert filecmp.cmp(p.train / rel, ref.train / rel, shallow=False), rel
    with pytest.raises(KeyError, match="seed 5 is not one of ch9.seeds"):
        train_ch9_member(one, "case1", 5, tmp_path / "c", progress=False)


def test_a_run_specs_key_follows_what_shapes_its_training(tmp_path):
    """The resume guard changes with every configuration the environment or the agent reads, and
    not with the test settings; a run of another seed or budget has another key."""
    paths = RunPaths(tmp_path, "case1", 0)
    key = run_spec(_cfg(), paths).key
    assert run_spec(_cfg(), paths).key == key
    for change in ({"scene": {"path_z": 0.9}}, {"reward": {"c2": 100.0}}, {"naf": {"gamma": 0.9}},
                   {"env": {"n_steps": 30}}, {"episodes": 4}, {"cases": {"case1": {"random_init": True}}}):
        assert run_spec(_cfg(**change), paths).key != key, change
    assert run_spec(_cfg(eval={"n_sims": 7}), paths).key == key
    assert run_spec(_cfg(), RunPaths(tmp_path, "case1", 1)).key != key


def test_every_chapters_run_spec_trains_through_the_one_runner(tmp_path):
    """The specs of Chapters 6, 11 and 13 (Chapter 9's above, 10's and 12's in their own tests):
    one short training each through runs.train, resumable, its weights loadable by spec.load
    with the greedy policy acting on the spec's own environment."""
    from selfconf.chapters.ch06 import specs as switching
    from selfconf.chapters.ch11.scenarios import case_c_spec
    from selfconf.chapters.ch13 import specs as vt6

    p = parse_params(merge(smoke_params_dict(), {"data_dir": str(tmp_path), "ch6": {"episodes": 1},
                                                 "ch9": {"episodes": 1}, "ch13": {"episodes": 1}}))
    for spec in (switching.run_spec(p, "50", 0), case_c_spec(p, 0), vt6.run_spec(p)):
        rows = runs.train(spec, progress=False)
        assert len(rows) == 1 and (spec.paths.train / WEIGHTS).exists() and not spec.paths.work.exists()
        env = spec.make_env(3)
        obs, _ = env.reset(seed=3)
        act = runs.greedy(spec.load())(obs)
        assert env.action_space.shape == np.shape(act), spec.stage
    missing = vt6.run_spec(parse_params(merge(smoke_params_dict(), {"data_dir": str(tmp_path / "none")})))
    with pytest.raises(FileNotFoundError, match="made by the ch13_train stage"):
        missing.load()
