"""Chapter 6 verdicts and results table on synthetic metrics: each verdict can go every way."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from conftest import ROOT, repo_params
from selfconf.chapters.ch06 import verdicts as verdicts_ch6
from selfconf.io import write_json
from selfconf.report.claims import Metrics, evaluate
from selfconf import thesis_tables  # noqa: F401  (importing it registers every chapter's evaluators)
from selfconf.chapters.ch06.summary import learn_metrics, trend

P = repo_params()

SPECS = {c["id"]: c for c in yaml.safe_load((ROOT / "data/reference/claims.yaml").read_text())["part_II_motion_control"]}


def _s(mean, half=0.05):
    return {"mean": mean, "ci95": [mean - half, mean + half], "per_seed": [mean], "seed_std": 0.0}


def _cost(c, frac, switches, first=-9e3, last=-5e3, half=0.05):
    return {"cost": float(c),
            "validation": {"fraction_centralized": _s(frac, half), "policy_switches": _s(switches, half),
                           "switches": _s(switches + 0.5, half), "reward": _s(-6e3, 100.0)},
            "figure_trajectory": {"fraction_centralized": [frac], "switches": [switches + 0.5],
                                  "policy_switches": [switches], "reward": [-6e3]},
            "fixed_reward": {"decentralized": -7e3, "centralized": -6.5e3}, "best_fixed": "centralized",
            "reward_minus_best_fixed": _s(500.0),
            "learn": {"trend_start": [first], "trend_end": [last], "reward_first": [first], "reward_last": [last],
                      "spearman": [0.5], "edge_episodes": 50, "fraction_centralized_last": [frac],
                      "switches_last": [switches]}}


def _judge(tmp_path, costs, claim, thesis_costs=None):
    write_json(tmp_path / "ch6.json", {"costs": costs, "break_even_cost": 29.0, "decisions_per_episode": 99,
                                       "thesis_costs": thesis_costs or list(costs)})
    return evaluate(SPECS[claim], Metrics(tmp_path))


def test_cost_claim_reproduced(tmp_path):
    costs = {"0": _cost(0, 0.97, 1.0), "50": _cost(50, 0.4, 6.0), "200": _cost(200, 0.1, 9.0)}
    r = _judge(tmp_path, costs, "C6.cost")
    assert r.verdict == "reproduced", r.why
    assert "cost 0: centralized 97%" in r.reproduced and "break-even" in r.why


def test_cost_claim_partly_when_switches_fall(tmp_path):
    costs = {"0": _cost(0, 0.97, 4.0), "50": _cost(50, 0.1, 1.0), "200": _cost(200, 0.0, 0.0)}
    r = _judge(tmp_path, costs, "C6.cost")
    assert r.verdict == "partly reproduced"
    assert "failed: switches cost 0 < 50, switches cost 50 < 200" in r.why


def test_cost_claim_not_reproduced_and_overlaps_named(tmp_path):
    costs = {"0": _cost(0, 0.2, 5.0, half=0.5), "50": _cost(50, 0.5, 5.0, half=0.5), "200": _cost(200, 0.6, 1.0, half=0.5)}
    r = _judge(tmp_path, costs, "C6.cost")
    assert r.verdict == "not reproduced"
    assert "intervals overlap" in r.why and "centralized fraction 0 vs 50" in r.why


def test_costs_are_ordered_by_value_not_by_name(tmp_path):
    costs = {"200": _cost(200, 0.1, 9.0), "0": _cost(0, 0.97, 1.0), "50": _cost(50, 0.4, 6.0)}
    assert _judge(tmp_path, costs, "C6.cost").verdict == "reproduced"


def test_sweep_costs_are_reported_but_not_judged(tmp_path):
    costs = {"0": _cost(0, 0.97, 1.0), "20": _cost(20, 0.99, 30.0), "50": _cost(50, 0.4, 6.0),
             "200": _cost(200, 0.1, 9.0)}
    r = _judge(tmp_path, costs, "C6.cost", thesis_costs=["0", "50", "200"])
    assert r.verdict == "reproduced", r.why  # cost 20 would break both orderings
    assert "every cost trained" in r.why and "20: 99% / 30" in r.why


def test_learn_claim(tmp_path):
    up = {"0": _cost(0, 1, 0), "50": _cost(50, 0.5, 3)}
    assert _judge(tmp_path, up, "C6.learn").verdict == "reproduced"
    mixed = {"0": _cost(0, 1, 0), "50": _cost(50, 0.5, 3, first=-5e3, last=-6e3)}
    r = _judge(tmp_path, mixed, "C6.learn")
    assert r.verdict == "partly reproduced" and "failed: cost 50 trend rises" in r.why
    down = {"0": _cost(0, 1, 0, first=-5e3, last=-6e3)}
    assert _judge(tmp_path, down, "C6.learn").verdict == "not reproduced"


def test_missing_metrics_is_not_yet_run(tmp_path):
    assert evaluate(SPECS["C6.cost"], Metrics(tmp_path)).verdict == "not yet run"


def test_results_table_lists_every_cost():
    lines = verdicts_ch6.ch6_table({"costs": {"50": _cost(50, 0.4, 6.0), "0": _cost(0, 0.97, 1.0)},
                                    "break_even_cost": 29.0, "decisions_per_episode": 99})
    assert lines[2].startswith("| 0 | 97%") and lines[3].startswith("| 50 | 40%")
    assert "Break-even cost" in lines[-1]


def test_break_even_cost_and_its_scale_sensitivity():
    from selfconf.chapters.ch06.summary import break_even_costs
    from selfconf.config import SwitchingRewardCfg

    terms = {"decentralized": {"r_tau": 0.35, "r_e": 0.004, "r_ed": 0.019, "r_edd": 0.32},
             "centralized": {"r_tau": 0.35, "r_e": 0.012, "r_ed": 0.019, "r_edd": 0.02}}
    be = break_even_costs(terms, P.ch6.reward)
    assert be["break_even_cost"] == pytest.approx(500 * -0.008 + 100 * 0.30)  # c2, c4 of (6.17)
    s = be["scale_sensitivity"]["edd_scale"]
    assert s["1"] == pytest.approx(be["break_even_cost"])
    assert s["0.333"] == pytest.approx(500 * -0.008 + 3 * 100 * 0.30)  # a smaller scale weighs e_ddot 3x
    lines = verdicts_ch6.ch6_table({"costs": {"0": _cost(0, 0.97, 1.0)}, "decisions_per_episode": 99, **be})
    assert any(l.startswith("| edd_scale |") for l in lines)


def test_trend_is_a_least_squares_polynomial():
    x = np.arange(1, 101, dtype=float)
    y = -1e4 + 30 * x - 0.1 * x ** 2
    np.testing.assert_allclose(trend(y, 3), y, rtol=1e-9)
    rows = [[{"reward": float(v), "fraction_centralized": 1.0, "switches": 0} for v in y]]
    L = learn_metrics(rows, 3)
    assert L["trend_end"][0] > L["trend_start"][0] and L["spearman"][0] > 0
    assert L["edge_episodes"] == 33  # a third of a short training
