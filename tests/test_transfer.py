"""Transfer learning (Chapter 10): weights really copied, buffer really prefilled, shapes and
files checked, the warm-up chosen deliberately."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import torch

from conftest import merge, smoke_params_dict
from selfconf.chapters.ch09.specs import make_gym, run_spec
from selfconf.chapters.ch10 import transfer as T
from selfconf.config import parse_params
from selfconf.rl import runs
from selfconf.rl.training import BUFFER, WEIGHTS, RunPaths, make_naf, policy_state


@pytest.fixture(scope="module")
def source(tmp_path_factory):
    """A 3-episode Case 3 training: the source of every transfer here."""
    cfg = parse_params(smoke_params_dict()).ch9
    paths = RunPaths(tmp_path_factory.mktemp("src"), "case3", 0)
    runs.train(run_spec(cfg, paths), progress=False)
    return cfg, paths


def _target(cfg, buffer_size=None):
    c = cfg if buffer_size is None else cfg.model_copy(update={"naf": cfg.naf.model_copy(update={"buffer_size": buffer_size})})
    env = make_gym(c, c.cases["case4"], 1)
    return c, env, make_naf(c.naf, env, seed=1)


def test_model_transfer_copies_online_and_target_networks(source):
    cfg, paths = source
    _, _, model = _target(cfg)
    before = policy_state(model)
    T.transfer_model(model, paths.train / WEIGHTS)
    after = policy_state(model)
    with np.load(paths.train / WEIGHTS) as z:
        for k in after:
            np.testing.assert_array_equal(after[k], z[k], err_msg=k)
    assert any(not np.array_equal(before[k], after[k]) for k in after if k.startswith("q_net_target"))
    assert any(not np.array_equal(before[k], after[k]) for k in after if k.startswith("q_net."))


def test_experience_transfer_prefills_the_buffer_and_keeps_room(source):
    cfg, paths = source
    src = T.read_buffer(paths.models / BUFFER)
    n = T.stored(src)
    assert n == cfg.episodes * cfg.env.n_steps
    _, env, model = _target(cfg, buffer_size=2 * cfg.naf.buffer_size)
    assert T.transfer_experience(model, paths.models / BUFFER) == n
    dst = model.replay_buffer
    assert dst.pos == n and not dst.full
    for name in ("observations", "next_observations", "actions", "rewards", "dones", "timeouts"):
        np.testing.assert_array_equal(getattr(dst, name)[:n], getattr(src, name)[:n], err_msg=name)
    # new transitions go after the source's, which stay as they were
    model.learning_starts = 0
    model.learn(5, log_interval=None)
    assert dst.pos == n + 5
    np.testing.assert_array_equal(dst.observations[:n], src.observations[:n])


def test_transfer_training_through_the_shared_loop(source, tmp_path):
    cfg, paths = source
    c, _, _ = _target(cfg, buffer_size=2 * cfg.naf.buffer_size)
    c = c.model_copy(update={"episodes": 2})
    out = RunPaths(tmp_path, "case4_both", 1, chapter="ch10")
    spec = run_spec(c, out, case="case4")
    start, info = T.transfer_start("both", paths.train / WEIGHTS, paths.models / BUFFER, learning_starts=0)
    rows = runs.train(replace(spec, start=start), progress=False)
    assert len(rows) == 2 and info["transitions"] == cfg.episodes * cfg.env.n_steps
    buf = T.read_buffer(out.models / BUFFER)
    assert T.stored(buf) == info["transitions"] + 2 * c.env.n_steps
    # learning starts at once (no uniform warm-up after a transfer): the loss is logged from episode 1
    assert np.isfinite(rows[0]["loss"])


def test_shape_mismatch_names_both_shapes(source, tmp_path):
    cfg, paths = source
    p = parse_params(merge(smoke_params_dict(), {"data_dir": str(tmp_path)}))
    from selfconf.chapters.ch06 import specs as S

    sw_model = make_naf(p.ch6.naf, S.make_gym(p, 0.0, 0), 0)
    with pytest.raises(ValueError, match=r"observation shape \(22,\) does not match the target task's \(15,\)"):
        T.transfer_experience(sw_model, paths.models / BUFFER)
    with pytest.raises(ValueError, match="weights do not fit"):
        T.transfer_model(sw_model, paths.train / WEIGHTS)


def test_missing_or_corrupt_sources_are_errors(source, tmp_path):
    cfg, paths = source
    _, _, model = _target(cfg, buffer_size=2 * cfg.naf.buffer_size)
    with pytest.raises(FileNotFoundError, match="no such replay buffer"):
        T.transfer_experience(model, tmp_path / "none.pkl")
    bad = tmp_path / "bad.pkl"
    bad.write_bytes(b"not a pickle")
    with pytest.raises(ValueError, match="not a readable replay buffer"):
        T.transfer_experience(model, bad)
    with pytest.raises(FileNotFoundError, match="no such weights file"):
        T.transfer_model(model, tmp_path / "none.npz")
    torch.save({"x": 1}, tmp_path / "w.npz")
    with pytest.raises(ValueError, match="not a readable weights file"):
        T.transfer_model(model, tmp_path / "w.npz")


def test_the_buffer_must_hold_both_trainings(source):
    cfg, paths = source
    _, _, small = _target(cfg, buffer_size=cfg.episodes * cfg.env.n_steps)
    with pytest.raises(ValueError, match="leave no room"):
        T.transfer_experience(small, paths.models / BUFFER)


def test_modes_and_their_inputs(source):
    cfg, paths = source
    c, env, model = _target(cfg)
    start, _ = T.transfer_start("ex_novo")
    assert start is None and model.learning_starts == c.naf.learning_starts  # ex novo: nothing to start from
    start, _ = T.transfer_start("model", weights_path=paths.train / WEIGHTS, learning_starts=0)
    start(model, None)
    assert model.learning_starts == 0
    with pytest.raises(ValueError, match="needs the source's replay_buffer.pkl"):
        T.transfer_start("experience")
    with pytest.raises(ValueError, match="transfer mode must be one of"):
        T.transfer_start("weights")


def test_new_cases_ex_novo_train_as_their_case_population(tmp_path):
    """Table 10.2's ex-novo runs: a case's seeds train once as one population, each stage copies
    its run out (the same bytes whichever runs first)."""
    from selfconf.chapters.ch10.population import train_ex_novo_member
    from selfconf.rl.population import COMPLETE

    def params(data_dir):
        return parse_params(merge(smoke_params_dict(), {"data_dir": str(data_dir), "ch9": {"episodes": 2, "seeds": [0, 1]},
                                                        "ch10": {"seeds": [0, 1], "table_10_2_seeds": [0, 1]}}))

    a1 = train_ex_novo_member(params(tmp_path / "a"), "case6", 1, progress=False)
    marker = tmp_path / "a" / "ch10" / ".population" / "case6_ex_novo" / COMPLETE
    stamp = marker.stat().st_mtime_ns
    a0 = train_ex_novo_member(params(tmp_path / "a"), "case6", 0, progress=False)
    assert marker.stat().st_mtime_ns == stamp  # copied, not trained again
    b0 = train_ex_novo_member(params(tmp_path / "b"), "case6", 0, progress=False)
    assert a0.train == tmp_path / "a" / "ch10" / "train" / "case6_ex_novo_s0"
    for rel in (WEIGHTS, "episodes.json"):
        assert (a0.train / rel).read_bytes() == (b0.train / rel).read_bytes(), rel
    assert (a0.train / WEIGHTS).read_bytes() != (a1.train / WEIGHTS).read_bytes()  # two members, two agents
    assert T.stored(T.read_buffer(a1.models / BUFFER)) == 2 * params(tmp_path).ch9.env.n_steps
    with pytest.raises(KeyError, match="seed 4 is not one of ch10.table_10_2_seeds"):
        train_ex_novo_member(params(tmp_path / "a"), "case6", 4, progress=False)


def test_transfers_start_each_member_of_a_population_from_its_own_source(tmp_path):
    """A population of transfers (the seeds of one mode): member k's network starts as source
    run k's, its buffer column holds source k's transitions, the warm-up is the transfer's; the
    population then trains through the shared loop, member k's buffer keeping its source first."""
    p = parse_params(merge(smoke_params_dict(), {"data_dir": str(tmp_path), "ch9": {"episodes": 2, "seeds": [0, 1]},
                                                 "ch10": {"seeds": [0, 1]}}))
    sources = [RunPaths(tmp_path, "case2", s) for s in (0, 1)]
    for src in sources:
        runs.train(run_spec(p.ch9, src), progress=False)
    specs = [T.run_spec(p, "case6", "case2", "both", s) for s in (0, 1)]
    from selfconf.rl.training import MemberVecEnv, load_weights

    pop = make_naf(specs[0].naf, MemberVecEnv([lambda s=s: s.make_env(s.seed) for s in specs]), 0, member_seeds=[0, 1])
    for k, s in enumerate(specs):
        s.start(pop, k)
    assert pop.learning_starts == 2 * p.ch10.learning_starts_after_transfer
    n = p.ch9.episodes * p.ch9.env.n_steps
    for k, src in enumerate(sources):
        single = load_weights(make_naf(p.ch9.naf, make_gym(p.ch9, p.ch9.cases["case2"], k), k), src.train / WEIGHTS)
        assert all(torch.equal(pop.q_net.member_state(k)[name], t) for name, t in single.q_net.state_dict().items())
        buf = T.read_buffer(src.models / BUFFER)
        np.testing.assert_array_equal(pop.replay_buffer.observations[:n, k], buf.observations[:n, 0])
    assert pop.replay_buffer.pos == n
    with pytest.raises(ValueError, match="into 2 member.*needs a member to fill"):
        T.transfer_experience(pop, sources[0].models / BUFFER)
    work = tmp_path / "pop"
    members = [s.member(work / s.paths.name / "train", work / s.paths.name / "models") for s in specs]
    rows = runs.train_together(specs, work / ".resume", members, progress=False)
    assert [len(r) for r in rows] == [2, 2]
    for k, s in enumerate(specs):
        buf = T.read_buffer(work / s.paths.name / "models" / BUFFER)
        assert T.stored(buf) == n + 2 * p.ch9.env.n_steps
        np.testing.assert_array_equal(buf.observations[:n, 0], T.read_buffer(sources[k].models / BUFFER).observations[:n, 0])


def test_transfer_stages_train_a_population_keyed_by_their_sources(tmp_path):
    """Through the stages' code path (population.train_run): a (case, mode)'s seeds train once as
    one population and each stage copies its run out; a source whose bytes change trains the
    population again, and member 0's artifacts do not change when only member 1's source did
    (the members never mix: why each stage depends on its own source only)."""
    import shutil

    from selfconf.chapters.ch10.population import train_run
    from selfconf.rl.population import COMPLETE

    p = parse_params(merge(smoke_params_dict(), {"data_dir": str(tmp_path), "ch9": {"episodes": 2, "seeds": [0, 1]},
                                                 "ch10": {"seeds": [0, 1], "table_10_2_seeds": [0, 1]}}))
    sources = [RunPaths(tmp_path, "case2", s) for s in (0, 1)]
    with pytest.raises(FileNotFoundError, match="case2_s0/weights.npz.*train the source run first"):
        train_run(p, "case6", "case2", "both", 0, progress=False)
    for src in sources:
        runs.train(run_spec(p.ch9, src), progress=False)
    marker = tmp_path / "ch10" / ".population" / "case6_from_case2_both" / COMPLETE
    r1 = train_run(p, "case6", "case2", "both", 1, progress=False)
    stamp = marker.stat().st_mtime_ns
    r0 = train_run(p, "case6", "case2", "both", 0, progress=False)
    assert marker.stat().st_mtime_ns == stamp  # copied out, not trained again
    before = {r: (r.train / WEIGHTS).read_bytes() for r in (r0, r1)}
    assert before[r0] != before[r1]
    n = p.ch9.episodes * p.ch9.env.n_steps
    for k, r in enumerate((r0, r1)):  # each member's buffer starts with its own source's transitions
        np.testing.assert_array_equal(T.read_buffer(r.models / BUFFER).observations[:n, 0],
                                      T.read_buffer(sources[k].models / BUFFER).observations[:n, 0])
    # source 1 replaced by a copy of source 0: the population is trained again, member 0 is unchanged
    for sub in ("train", "models"):
        shutil.rmtree(getattr(sources[1], sub))
        shutil.copytree(getattr(sources[0], sub), getattr(sources[1], sub))
    train_run(p, "case6", "case2", "both", 1, progress=False)
    assert marker.stat().st_mtime_ns != stamp
    assert (r1.train / WEIGHTS).read_bytes() != before[r1]
    train_run(p, "case6", "case2", "both", 0, progress=False)
    assert (r0.train / WEIGHTS).read_bytes() == before[r0]


def test_each_table_10_1_stage_runs_after_every_source_its_population_reads():
    """A stage of ``ch10_transfer`` trains its mode's whole population (every seed of ``ch10.seeds``,
    member k from Chapter 9's ``<source>_s<k>``), so in DVC's graph each of its members comes after
    the Chapter 9 training of every one of those sources, not only its own; and a change of
    ``ch10.seeds`` (the population) reruns it."""
    import networkx as nx
    import yaml
    from dvc.repo import Repo

    from conftest import ROOT

    params = yaml.safe_load((ROOT / "params.yaml").read_text())
    t, seeds = params["ch10"]["table_10_1"], params["ch10"]["seeds"]
    with Repo(str(ROOT)) as repo:
        graph = repo.index.graph
        by_name = {s.addressing: s for s in graph.nodes}
        for mode in t["modes"]:
            for seed in seeds:
                stage = by_name[f"ch10_transfer@{mode}-{seed}"]
                upstream = {s.addressing for s in nx.descendants(graph, stage)}  # DVC's edges point to deps
                assert {f"ch9_train@{t['source']}-{s}" for s in seeds} <= upstream, (mode, seed)
                assert any("ch10.seeds" in p.params for p in stage.params), (mode, seed)
