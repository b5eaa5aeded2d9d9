"""The open choices of Chapter 9 the ablation varies (action bound, path height, a respondable
obstacle), the learner's diagnostics, the variant configurations and the ablation's summary."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import torch as th
import yaml

from conftest import ROOT, repo_params, with_
from selfconf.chapters.ch09 import ablation_report as A
from selfconf.config import ConfigError, ch9_variant, load_params, parse_params
from selfconf.envs import collision_avoidance as ca
from selfconf.envs.actions import action_bound
from selfconf.rl import NAF
from selfconf.robots import comau_smart3 as robot

VMAX = robot.velocity_limits()


# ------------------------------------------------------------------ the action bound (D9.11)


def test_action_bound_forms_and_cap():
    np.testing.assert_array_equal(action_bound(VMAX, "speed_limits"), VMAX)
    np.testing.assert_array_equal(action_bound(VMAX, 1.0), np.ones(6))
    per_joint = (1.0, 2.0, 50.0, 0.5, 0.5, 0.5)
    np.testing.assert_array_equal(action_bound(VMAX, per_joint), np.minimum(per_joint, VMAX))
    assert action_bound(VMAX, 50.0).tolist() == VMAX.tolist()  # never above a joint's speed
    with pytest.raises(ValueError, match="ch9.env.action_bound: 2 values for an arm of 6 joints"):
        action_bound(VMAX, (1.0, 2.0), "ch9.env.action_bound")
    with pytest.raises(ValueError, match="finite and > 0"):
        action_bound(VMAX, float("nan"))
    with pytest.raises(ValueError, match="neither 'speed_limits'"):
        action_bound(VMAX, "fast")


def test_bounded_env_spec_and_rejection():
    P = repo_params()
    env = ca.make_env(P.ch9.cases["case1"], P.ch9.scene, with_(P.ch9.env, action_bound=1.0), P.ch9.reward, seed=0)
    spec = env.action_spec()
    np.testing.assert_array_equal(spec.maximum, np.ones(6))
    np.testing.assert_array_equal(spec.minimum, -np.ones(6))
    env.reset()
    env.step(np.full(6, 1.0))
    with pytest.raises(ValueError, match=r"action\[3\] = 1.5 rad/s for joint j4 is outside its action bound \[-1, 1\]"):
        env.step(np.array([0.0, 0.0, 0.0, 1.5, 0.0, 0.0]))


def test_config_names_a_bad_bound():
    data = yaml.safe_load((ROOT / "params.yaml").read_text())
    data["ch9"]["env"]["action_bound"] = -1.0
    with pytest.raises(ConfigError, match="ch9.env.action_bound"):
        parse_params(data)


# ------------------------------------------------------------------ a respondable obstacle (D9.13)


def _push(contacts: bool) -> tuple[np.ndarray, float]:
    """The arm at rest in the sphere's way; returns (joint displacement, min d_O) after the sphere
    has swept through the arm's place."""
    P = repo_params()
    scene = with_(P.ch9.scene, obstacle_contacts=contacts, path_z=1.05)  # the pose below leans into a 1.05 m path
    env = ca.make_env(P.ch9.cases["case1"], scene, with_(P.ch9.env, action_bound="speed_limits"), P.ch9.reward, seed=0)
    env.reset()
    ph = env.physics
    with ph.reset_context():  # leaning over the path, the forearm down through the sphere's height
        ph.data.qpos[:] = [0.0, 0.55, 0.35, 0.0, 0.0, 0.0]
    q0 = ph.data.qpos.copy()
    env.task._obs_pos[1] = -0.3  # noqa: SLF001 (0.3 m before the arm, moving towards +y)
    d_min = np.inf
    for _ in range(60):
        env.step(np.zeros(6))
        d_min = min(d_min, env.task.last_info["d_obstacle"])
    return ph.data.qpos - q0, d_min


def test_contacts_let_the_sphere_push_the_arm():
    moved_off, d_off = _push(False)
    moved_on, d_on = _push(True)
    assert d_off < -0.1  # without contacts the sphere passes through the arm
    assert np.abs(moved_off).max() < 0.02  # and the velocity loop holds the arm still
    assert np.abs(moved_on).max() > 0.05  # with contacts the sphere shoves it
    assert d_on > d_off + 0.05  # and penetrates far less


def test_contacts_off_keeps_the_model_as_before():
    P = repo_params()
    xml = robot.build_mjcf(with_(P.ch9.scene, obstacle_contacts=False), P.ch9.env)
    assert '<flag contact="disable"/>' in xml and "conaffinity=\"1\"" not in xml


# ------------------------------------------------------------------ the learner's diagnostics


def _bandit_naf(diag: bool, seed: int = 0) -> NAF:
    return NAF("MlpPolicy", "Pendulum-v1", seed=seed, learning_starts=50, batch_size=32,
               policy_kwargs={"net_arch": [16, 16]}, log_diagnostics=diag)


def test_diagnostics_change_no_result_and_are_sane():
    a, b = _bandit_naf(False).learn(300), _bandit_naf(True).learn(300)
    for k, v in a.policy.state_dict().items():
        assert th.equal(v, b.policy.state_dict()[k]), k
    d = b.pop_diagnostics()
    assert set(d) == {"v_mean", "target_mean", "mu_saturated", "l_diag_at_max", "l_diag_at_min", "p_trace", "grad_norm"}
    assert 0.0 <= d["mu_saturated"] <= 1.0 and 0.0 <= d["l_diag_at_max"] <= 1.0 and d["p_trace"] > 0
    assert b.pop_diagnostics() == {}  # means since the last call
    assert a.pop_diagnostics() == {}  # off: nothing accumulated


# ------------------------------------------------------------------ variants


def test_variant_overrides_merge_key_by_key_and_name_bad_paths():
    p = load_params(ROOT / "params.yaml")
    v = ch9_variant(p.ch9, {"env": {"action_bound": 1.0}, "scene": {"path_z": 0.875}})
    assert v.env.action_bound == 1.0 and v.scene.path_z == 0.875
    assert v.env.control_dt == p.ch9.env.control_dt and v.naf == p.ch9.naf
    with pytest.raises(ValueError, match=r"ch9_ablation.variants.x.scene.path_height: no such key"):
        ch9_variant(p.ch9, {"scene": {"path_height": 1.0}}, "ch9_ablation.variants.x")
    with pytest.raises(ValueError, match=r"ch9_ablation.variants.x: invalid parameters\n  - env.action_bound"):
        ch9_variant(p.ch9, {"env": {"action_bound": 0.0}}, "ch9_ablation.variants.x")


def test_params_check_every_variant_and_that_chosen_is_ch9():
    data = yaml.safe_load((ROOT / "params.yaml").read_text())
    bad = copy.deepcopy(data)
    bad["ch9_ablation"]["variants"]["bound"] = {"env": {"action_bund": 1.0}}
    with pytest.raises(ConfigError, match="ch9_ablation.variants.bound.env.action_bund: no such key"):
        parse_params(bad)
    bad = copy.deepcopy(data)
    bad["ch9_ablation"]["chosen"] = "bound"  # ch9 is not the bounded setup
    with pytest.raises(ConfigError, match="chosen = 'bound' is not params.yaml's ch9"):
        parse_params(bad)
    bad = copy.deepcopy(data)
    bad["ch9_ablation"]["cases"] = ["case9"]
    with pytest.raises(ConfigError, match=r"ch9_ablation.cases \['case9'\]"):
        parse_params(bad)


# ------------------------------------------------------------------ the summary


def test_late_minus_best_sees_a_collapse():
    rise = np.linspace(-3e4, -5e3, 300)
    flat = np.concatenate([rise, np.full(250, -5e3)])
    collapse = np.concatenate([rise, np.full(150, -5e3), np.linspace(-5e3, -6e4, 100)])
    lmb, best = A.late_minus_best(flat, 25)
    assert lmb == pytest.approx(0.0, abs=1e-6)
    lmb, best = A.late_minus_best(collapse, 25)
    assert lmb < -4e4 and 300 <= best <= 450


def _cell(collided: int, rms: float) -> dict:
    return {"test_sims_with_collision": collided, "rms_dt_m": {"mean": rms}}


def test_supported_variant_rule():
    cells = {"today": {"case1": _cell(30, 0.4), "case4": _cell(25, 0.6)},
             "bound": {"case1": _cell(2, 0.2), "case4": _cell(3, 0.3)},
             "bound_height": {"case1": _cell(3, 0.1), "case4": _cell(2, 0.2)},
             "partial": {"case1": _cell(0, 0.1)}}
    assert A.supported_variant(cells, ["case1", "case4"]) == "bound_height"  # tie on 5: lower RMS
    assert A.supported_variant({"partial": cells["partial"]}, ["case1", "case4"]) is None


def _episodes(rewards, diag=True):
    rows = []
    for i, r in enumerate(rewards):
        row = {"episode": i + 1, "reward": float(r), "loss": 1e-5, "collisions": 0, "rms_dt": 0.2}
        if diag and i >= 2:  # no learner diagnostics during the warm-up
            row.update(v_mean=-0.1, mu_saturated=0.5 if i > 40 else 0.0, l_diag_at_max=0.0, p_trace=0.3, grad_norm=0.01)
        rows.append(row)
    return rows


def test_cell_metrics_and_section_render(tmp_path):
    rewards = np.concatenate([np.linspace(-2e4, -5e3, 30), np.linspace(-5e3, -3e4, 30)])
    tests = {"collisions": [0, 3, 0, 0], "rms_dt": [0.1, 0.3, 0.2, 0.2]}
    runs = [A.run_metrics(_episodes(rewards), tests, converged_after=30, window=5) for _ in range(2)]
    cell = A.cell_metrics(runs)
    assert cell["test_sims"] == 8 and cell["test_sims_with_collision"] == 2
    assert cell["collided_share"]["mean"] == pytest.approx(0.25)
    assert cell["late_minus_best"]["mean"] < -2e4
    assert cell["diagnostics"]["mu_saturated"] == {"at_best": 0.0, "late": 0.5}
    setup = {"env": {"n_steps": 60, "action_bound": 1.0}, "naf": {"learning_rate": 1e-3}, "scene": {}}
    m = {"cases": ["case1"], "seeds": [0, 1], "window": 5, "chosen": "today", "episodes": 60, "n_sims": 4,
         "chosen_setup": setup,
         "variants": {"today": {"case1": cell}}, "overrides": {"today": {}}, "not_run": ["bound/case1"], "order": ["today", "bound"],
         "supported": "today"}
    thesis = yaml.safe_load((ROOT / "data/reference/thesis_values.yaml").read_text())["table_9_2"]
    text = "\n".join(A.ablation_section(m, thesis))
    assert "| today (ch9) | case1 | 2 / 8: 25 [" in text
    assert "Not yet run (a seed missing): bound/case1." in text
    assert "The ablation supports `today`" in text
    m["supported"] = "bound"
    assert "but `ch9` of params.yaml, which Chapters 9-13 train with, is `today`" in "\n".join(A.ablation_section(m, thesis))
    same = {"hyperparameters": {"env": setup["env"], "naf": setup["naf"]}}
    older = {"hyperparameters": {"env": {"n_steps": 60}, "naf": {"learning_rate": 1e-3}}}
    assert "trained before" not in "\n".join(A.ablation_section(m, thesis, same))
    text = "\n".join(A.ablation_section(m, thesis, older))
    assert "trained before this setup: their recorded settings differ in env.action_bound" in text


# ------------------------------------------------------------------ the variant's population


def _smoke_params(tmp_path):
    from conftest import merge, smoke_params_dict

    return parse_params(merge(smoke_params_dict(), {"data_dir": str(tmp_path), "ch9": {"episodes": 3},
                                                    "ch9_ablation": {"cases": ["case1", "case4"], "seeds": [0, 1]}}))


def test_a_variant_trains_as_one_population_and_resumes_to_identical_bytes(tmp_path):
    import filecmp

    from selfconf.chapters.ch09.ablation import run_paths, runs, train_variant
    from selfconf.chapters.ch09.specs import run_spec
    from selfconf.rl.training import BUFFER, EPISODES, MODEL, WEIGHTS

    ref, cut = _smoke_params(tmp_path / "ref"), _smoke_params(tmp_path / "cut")
    rows = train_variant(ref, "bound_height", progress=False)
    assert len(rows) == 4 and all(len(r) == 3 for r in rows)
    assert rows[0][0]["reward"] != rows[1][0]["reward"]  # members explore on their own
    part = train_variant(cut, "bound_height", progress=False, stop_after=2)
    assert all(len(r) == 2 for r in part)
    train_variant(cut, "bound_height", progress=False)
    for case, seed in runs(ref):
        a, b = run_paths(ref, "bound_height", case, seed), run_paths(cut, "bound_height", case, seed)
        for rel in (WEIGHTS, EPISODES):
            assert filecmp.cmp(a.train / rel, b.train / rel, shallow=False), (case, seed, rel)
        for rel in (MODEL, BUFFER):
            assert filecmp.cmp(a.models / rel, b.models / rel, shallow=False), (case, seed, rel)
    # each member's weights load as an ordinary Chapter 9 run of its case
    from selfconf.chapters.ch09.ablation import variant_cfg

    model = run_spec(variant_cfg(ref, "bound_height"), run_paths(ref, "bound_height", "case4", 1)).load()
    assert model.n_members == 1
