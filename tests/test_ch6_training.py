"""Chapter 6 training, resuming, validation and the fixed-structure baselines (smoke budgets)."""

from __future__ import annotations

import filecmp

import numpy as np
import pytest

from conftest import merge, smoke_params_dict
from selfconf.chapters.ch06 import specs as S
from selfconf.config import parse_params
from selfconf.rl import runs
from selfconf.rl.training import EPISODES, WEIGHTS, read_episodes


def _params(tmp_path, **ch6):
    return parse_params(merge(smoke_params_dict(), {"data_dir": str(tmp_path), "ch6": ch6}))


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    p = _params(tmp_path_factory.mktemp("ch6"))
    rows = runs.train(S.run_spec(p, "50", 0), progress=False)
    return p, rows


def test_training_writes_its_artifacts(trained):
    p, rows = trained
    paths = S.run_paths(p.data_dir, "50", 0)
    assert paths.train.parent.parent.name == "ch6" and paths.name == "cost50_s0"
    assert [r["episode"] for r in rows] == [1, 2, 3]
    saved = read_episodes(paths.train / EPISODES)
    assert [sorted(r) for r in saved] == [sorted(r) for r in rows]
    assert [r["reward"] for r in saved] == pytest.approx([r["reward"] for r in rows], rel=1e-9)
    assert (paths.models / "model.zip").exists() and (paths.models / "replay_buffer.pkl").exists()
    assert paths.timings.exists() and not paths.work.exists()
    for r in rows:
        assert 0.0 <= r["fraction_centralized"] <= 1.0 and 0 <= r["switches"] <= 99
        assert r["reward"] < 0 and all(r[k] > 0 for k in ("r_tau", "r_e", "r_ed", "r_edd"))
    assert [r["noise_scale"] for r in rows] == pytest.approx([1.0, 0.99, 0.99 ** 2])


def test_replay_buffer_holds_every_decision(trained):
    p, _ = trained
    from selfconf.cli import inspect

    text = "\n".join(inspect(S.run_paths(p.data_dir, "50", 0).models / "replay_buffer.pkl"))
    assert f"transitions: {3 * 99} of capacity" in text


def test_interrupted_training_resumes_to_identical_bytes(trained, tmp_path):
    p_full, _ = trained
    p = _params(tmp_path)
    runs.train(S.run_spec(p, "50", 0), progress=False, stop_after=2, timings=False)
    paths = S.run_paths(p.data_dir, "50", 0)
    assert paths.work.exists() and not (paths.train / WEIGHTS).exists()
    runs.train(S.run_spec(p, "50", 0), progress=False, timings=False)
    full = S.run_paths(p_full.data_dir, "50", 0)
    for rel in (WEIGHTS, EPISODES):
        assert filecmp.cmp(full.train / rel, paths.train / rel, shallow=False), rel
    assert filecmp.cmp(full.models / "model.zip", paths.models / "model.zip", shallow=False)


def test_validation_and_fixed_structures(trained):
    p, _ = trained
    model = S.run_spec(p, "50", 0).load()
    summary, arrays = S.validate(p, 50.0, runs.greedy(model))
    names = list(summary["trajectories"])
    assert names == [p.ch6.validation.figure_trajectory, "random_00", "random_01"]
    assert arrays["decision_sigma"].shape == (99,) and set(np.unique(arrays["decision_sigma"])) <= {1, 2}
    assert arrays["trace_t"].shape == (100_000 // p.ch6.validation.trace_every,)
    again, _ = S.validate(p, 50.0, runs.greedy(model))
    assert again == summary  # deterministic
    cen, _ = S.fixed_structure(p, 50.0, "centralized")
    dec, _ = S.fixed_structure(p, 50.0, "decentralized")
    assert cen["mean"]["fraction_centralized"] == 1.0 and cen["mean"]["policy_switches"] == 0
    assert cen["trajectories"]["fig_6_3"]["switches"] == 1  # its sigma0 = 1: the first decision switches
    for t in summary["trajectories"].values():
        assert t["policy_switches"] <= t["switches"] <= t["policy_switches"] + 1
    assert dec["mean"]["fraction_centralized"] == 0.0 and dec["mean"]["policy_switches"] == 0
    assert dec["trajectories"]["fig_6_3"]["switches"] == 0
    # the cost term: 50 per centralized decision, 99 decisions
    cen0, _ = S.fixed_structure(p, 0.0, "centralized")
    assert cen0["mean"]["reward"] - cen["mean"]["reward"] == pytest.approx(50.0 * 99)
    # the validation set is the same for every run
    a, b = S.validation_set(p)["random_01"], S.validation_set(p)["random_01"]
    assert np.array_equal(a.q_tm, b.q_tm) and a.t_m == b.t_m and a.sigma0 == b.sigma0


def test_costs_on_the_command_line_are_checked(trained):
    p, _ = trained
    assert S.parse_cost(p, "0") == 0.0
    with pytest.raises(ValueError, match="not one of ch6.costs"):
        S.parse_cost(p, "75")
    with pytest.raises(ValueError, match="not one of ch6.costs"):
        S.parse_cost(p, "50.0")  # dvc.yaml spells the run cost50


def test_a_costs_seeds_train_as_one_population(trained, tmp_path):
    """ch6_train's runs: a cost's seeds are one population, trained by whichever member runs first
    and copied out by the others (the same bytes in either order); a population of one is the
    single run of runs.train."""
    from selfconf.chapters.ch06.population import train_ch6_member
    from selfconf.rl.population import COMPLETE

    p2 = [_params(tmp_path / d, episodes=2, seeds=[0, 1]) for d in ("a", "b")]
    first = train_ch6_member(p2[0], "50", 1, progress=False)
    marker = tmp_path / "a" / "ch6" / ".population" / "cost50" / COMPLETE
    stamp = marker.stat().st_mtime_ns
    a0 = train_ch6_member(p2[0], "50", 0, progress=False)
    assert marker.stat().st_mtime_ns == stamp  # copied, not trained again
    b0 = train_ch6_member(p2[1], "50", 0, progress=False)
    assert a0 == S.run_paths(p2[0].data_dir, "50", 0)
    for rel in (WEIGHTS, EPISODES):
        assert filecmp.cmp(a0.train / rel, b0.train / rel, shallow=False), rel
    assert not filecmp.cmp(first.train / WEIGHTS, a0.train / WEIGHTS, shallow=False)  # two agents
    assert [r["episode"] for r in read_episodes(first.train / EPISODES)] == [1, 2]
    p_full, _ = trained  # seeds [0], 3 episodes
    one = train_ch6_member(_params(tmp_path / "c"), "50", 0, progress=False)
    for rel in (WEIGHTS, EPISODES):
        assert filecmp.cmp(one.train / rel, S.run_paths(p_full.data_dir, "50", 0).train / rel, shallow=False), rel
    with pytest.raises(KeyError, match="seed 5 is not one of ch6.seeds"):
        train_ch6_member(p2[0], "50", 5, progress=False)
