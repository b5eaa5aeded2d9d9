"""Chapter 3/9 verdicts and Tables 9.1-9.2 on synthetic metrics: each verdict can go every way."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from selfconf.chapters.ch09 import verdicts as verdicts_ch9
from selfconf.io import write_json
from selfconf.report.claims import Metrics, evaluate
from selfconf import thesis_tables  # noqa: F401  (importing it registers every chapter's evaluators)

ROOT = Path(__file__).resolve().parents[1]
SPECS = {c["id"]: c for c in yaml.safe_load((ROOT / "data/reference/claims.yaml").read_text())["part_III_collision_avoidance"]}
THESIS = yaml.safe_load((ROOT / "data/reference/thesis_values.yaml").read_text())


def _s(mean, spread=0.1):
    return {"mean": mean, "ci95": [mean - abs(mean) * spread, mean + abs(mean) * spread], "per_seed": [mean], "seed_std": 0.0}


def _case(R, rms, coll=0, first=-1e6, last=None, loss_peak=1.0, loss_last=0.1, late_std=100.0):
    last = R if last is None else last
    return {"reward_converged": _s(R), "rms_dt_m": _s(rms), "test_reward": _s(R), "test_collisions": coll,
            "test_sims_with_collision": int(coll > 0), "test_sims": 30, "train_collisions_late": 0.0,
            "learn": {"edge_episodes": 50, "reward_first": [first], "reward_last": [last],
                      "loss_peak": [loss_peak], "loss_last": [loss_last], "late_reward_std": [late_std]}}


def _metrics(**over):
    cases = {"case1": _case(-6e3, 0.12), "case2": _case(-9e3, 0.15), "case3": _case(-1.2e4, 0.17),
             "case4": _case(-1.4e4, 0.19), "case2_random_init": _case(-1.2e4, 0.2),
             "case4_random_init": _case(-1.45e4, 0.2, late_std=300.0)}
    m = {"seeds": [0], "n_sims": 30, "episodes": 550, "cases": cases,
         "checkpoints": {"episode": [10, 20, 30, 40, 50, 60], "rms_dt_m": [0.5, 0.4, 0.35, 0.3, 0.25, 0.2],
                         "collisions": [20, 15, 10, 8, 5, 2], "rms_dt_m_per_seed": [[0.5] * 6], "collisions_per_seed": [[0] * 6],
                         "spearman_rms_dt": -1.0, "spearman_collisions": -1.0,
                         "first_third": {"rms_dt_m": 0.45, "collisions": 17.5}, "last_third": {"rms_dt_m": 0.22, "collisions": 3.5}},
         "naf_properties": {"networks": 6, "observations": 1080, "min_eig_P": 0.1, "max_A": -1e-6,
                            "max_grad_at_mu": 0.0, "max_q_minus_v_at_mu": 1e-7},
         "hyperparameters": {"env": {"n_steps": 360, "control_dt": 0.05},
                             "reward": {"c1": 1000.0, "c2": 200.0, "c3": 60.0, "delta": 0.1, "p": 8.0, "d_ref": 0.2, "k_r": 2.0},
                             "naf": {"gamma": 0.99, "tau": 0.001, "learning_rate": 0.001, "noise_decay": 0.01, "noise_scale": 1.0}}}
    for path, value in over.items():
        node = m
        *keys, last = path.split("/")
        for k in keys:
            node = node[k]
        node[last] = value
    return m


def _judge(tmp_path, claim_id, metrics):
    root = tmp_path / "metrics"
    write_json(root / "ch9.json", metrics)
    return evaluate(SPECS[claim_id], Metrics(root))


def test_c9_2_order_and_collisions(tmp_path):
    assert _judge(tmp_path, "C9.2", _metrics()).verdict == "reproduced"
    res = _judge(tmp_path, "C9.2", _metrics(**{"cases/case1/reward_converged": _s(-2e4)}))
    assert res.verdict == "partly reproduced" and "failed: R case1 > case2" in res.why
    res = _judge(tmp_path, "C9.2", _metrics(**{"cases/case3/test_collisions": 4, "cases/case3/test_sims_with_collision": 2}))
    assert res.verdict == "partly reproduced" and "2/120 test sims collide" in res.why
    bad = _metrics()  # every order reversed and collisions everywhere
    for i, c in enumerate(("case1", "case2", "case3", "case4")):
        bad["cases"][c] = _case(-1e3 / (i + 1), 0.5 / (i + 1), coll=5)
    assert _judge(tmp_path, "C9.2", bad).verdict == "not reproduced"


def test_c9_learn(tmp_path):
    assert _judge(tmp_path, "C9.learn", _metrics()).verdict == "reproduced"
    res = _judge(tmp_path, "C9.learn", _metrics(**{"cases/case2/learn/reward_last": [-2e6]}))
    assert res.verdict == "partly reproduced" and "case2 reward rises" in res.why.split("failed:")[1]
    res = _judge(tmp_path, "C9.learn", _metrics(**{"cases/case4/learn/loss_last": [0.9]}))
    assert "case4 loss falls" in res.why.split("failed:")[1]


def test_c9_8_needs_a_fall(tmp_path):
    assert _judge(tmp_path, "C9.8", _metrics()).verdict == "reproduced"
    flat = _metrics(**{"checkpoints/spearman_rms_dt": 0.3, "checkpoints/spearman_collisions": 0.2,
                       "checkpoints/last_third": {"rms_dt_m": 0.5, "collisions": 20.0}})
    assert _judge(tmp_path, "C9.8", flat).verdict == "not reproduced"
    never = _metrics(**{"checkpoints/spearman_collisions": None})  # no collision at any checkpoint
    res = _judge(tmp_path, "C9.8", never)
    assert res.verdict == "partly reproduced" and "n/a (constant)" in res.why


def test_c9_9(tmp_path):
    assert _judge(tmp_path, "C9.9", _metrics()).verdict == "reproduced"
    res = _judge(tmp_path, "C9.9", _metrics(**{"cases/case2_random_init/reward_converged": _s(-1e3)}))
    assert res.verdict == "partly reproduced"


def test_c3_naf_properties(tmp_path):
    assert _judge(tmp_path, "C3.naf", _metrics()).verdict == "reproduced"
    res = _judge(tmp_path, "C3.naf", _metrics(**{"naf_properties/max_A": 0.5}))
    assert res.verdict == "partly reproduced" and "max A" in res.why.split("failed:")[1]


def test_c3_vs_ddpg_reads_the_benchmark_results(tmp_path):
    res = _judge(tmp_path, "C3.vs_ddpg", _metrics())
    assert res.verdict == "not yet run"
    bench = tmp_path / verdicts_ch9.PEERS_RESULTS
    bench.parent.mkdir(parents=True)
    row = lambda r, s: {"final_reward": r, "seconds": s, "per_seed": [r], "steps_per_s": 100.0}
    write_json(bench, {"case4": {"steps": 7200, "seeds": 2, "NAF": row(-5e4, 10.0), "DDPG": row(-8e4, 12.0)}})
    assert _judge(tmp_path, "C3.vs_ddpg", _metrics()).verdict == "reproduced"
    write_json(bench, {"case4": {"steps": 7200, "seeds": 2, "NAF": row(-9e4, 10.0), "DDPG": row(-8e4, 12.0)}})
    assert _judge(tmp_path, "C3.vs_ddpg", _metrics()).verdict == "partly reproduced"


def test_tables_9_1_and_9_2_render_thesis_beside_reproduced():
    m = _metrics()
    t91 = "\n".join(verdicts_ch9.table_9_1(THESIS["table_9_1"], m))
    assert "| c_1 | 1000 | 1000.0 | same |" in t91 and "differs" not in t91
    m2 = copy.deepcopy(m)
    m2["hyperparameters"]["naf"]["tau"] = 0.005
    assert "| update_tau | 0.001 | 0.005 | differs |" in "\n".join(verdicts_ch9.table_9_1(THESIS["table_9_1"], m2))
    t92 = "\n".join(verdicts_ch9.table_9_2(THESIS["table_9_2"], m))
    for case in ("case1", "case2", "case3", "case4"):
        assert f"| {case} |" in t92
    assert "| case1 | -6056.6 / -6000 (+0.9%) | [-6600, -5400] | 0.1217 / 0.12 (-1.4%) |" in t92
