"""Chapters 11 and 13: the summaries' statistics and the verdicts of the C11.* and C13.* claims."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from conftest import ROOT
from selfconf.chapters.ch11.protocol import RESULT_KEYS
from selfconf.io import write_json
from selfconf.report.claims import Metrics, evaluate
from selfconf import thesis_tables  # noqa: F401  (importing it registers every chapter's evaluators)
from selfconf.chapters.ch11.summary import apf_metrics, scenario_metrics, weld_metrics
from selfconf.chapters.ch13.summary import train_metrics

SPECS = {c["id"]: c for part in yaml.safe_load((ROOT / "data/reference/claims.yaml").read_text()).values()
         if isinstance(part, list) for c in part}


def _runs(e2e: dict, hybrid: dict, reps=3, targets=8, seed=0):
    rng = np.random.default_rng(seed)
    out = {}
    for name, means in (("e2e", e2e), ("hybrid", hybrid)):
        r = {k: np.full((reps, targets), 0.0) for k in RESULT_KEYS}
        for k, v in means.items():
            r[k] = v + 0.01 * v * rng.standard_normal((reps, targets))
        out[name] = r
    return out


def _ch11(tmp_path, scen, weld=None, apf=None, bench=None):
    w = weld or {"weld_points": np.zeros((8, 3)), "hybrid_welds": np.full(3, 8.0), "e2e_welds": np.zeros(3),
                 "hybrid_collision_steps": np.zeros(3), "e2e_collision_steps": np.ones(3),
                 "hybrid_min_d_obstacle": np.full(3, 0.1), "e2e_min_d_obstacle": np.full(3, -0.1)}
    a = apf or {"apf_i_f": np.zeros(4), "apf_i_t": np.full(4, 0.2), "apf_min_d_obstacle": np.full(4, 0.05),
                "drl_i_f": np.zeros(4), "drl_i_t": np.full(4, 0.3), "drl_min_d_obstacle": np.full(4, 0.02)}
    m = {"protocol": {"targets": 8, "n_reps": 3, "steps": 360, "epsilon": 0.16, "hold_steps": 2, "random_init": True},
         "scenarios": {k: {"policy": "x", **scenario_metrics(v)} for k, v in scen.items()},
         "weld": weld_metrics(w), "apf": apf_metrics(a)}
    root = tmp_path / "metrics"
    write_json(root / "ch11.json", m)
    b = bench or {"with_s": [0.4] * 3, "without_s": [0.01] * 3, "with_solved": [True] * 3, "without_solved": [True] * 3,
                  "without_collides": [True, False, True], "with_mean_s": 0.4, "without_mean_s": 0.01, "ratio_plan": 40.0,
                  "apf": {"apf_step_s": 1e-3, "drl_step_s": 3e-5, "drl_predict_s": 2e-4, "ratio_apf_drl": 33.0}}
    write_json(tmp_path / "benchmarks" / "results" / "ch11_time.json", b)
    return Metrics(root)


GOOD = {"i_f": 0.3, "i_t": 0.16, "jitter": 0.02}
BETTER = {"i_f": 0.2, "i_t": 0.09, "jitter": 0.002}


def test_scenario_metrics_pair_per_target():
    runs = _runs(GOOD, BETTER)
    m = scenario_metrics(runs)
    assert m["e2e"]["i_t"] == pytest.approx(0.16, rel=0.01) and m["e2e"]["episodes"] == 24
    d = m["diff"]["i_t"]
    assert d["mean"] == pytest.approx(np.mean(runs["hybrid"]["i_t"] - runs["e2e"]["i_t"]))
    assert d["ci95"][0] <= d["mean"] <= d["ci95"][1] < 0


def test_c11_cases_reproduced_and_not(tmp_path):
    m = _ch11(tmp_path, {"A": _runs(GOOD, BETTER), "B": _runs(GOOD, {**BETTER, "i_f": 0.4}),
                         "C": _runs(GOOD, {**BETTER, "i_t": 0.3, "i_f": 2.0})})
    assert evaluate(SPECS["C11.A"], m).verdict == "reproduced"
    assert evaluate(SPECS["C11.B"], m).verdict == "reproduced"  # 0.4% within 1.5 x 0.3 + 0.1
    c = evaluate(SPECS["C11.C"], m)
    assert c.verdict == "not reproduced" and "failed" in c.why
    assert evaluate(SPECS["C11.jitter"], m).verdict == "reproduced"
    assert evaluate(SPECS["C11.weld"], m).verdict == "reproduced"
    assert evaluate(SPECS["C11.apf"], m).verdict == "reproduced"
    assert evaluate(SPECS["C11.plan"], m).verdict == "reproduced"


def test_c11_order_at_thesis_scale_only_is_reproduced(tmp_path):
    # Case B as measured before the collision-avoidance work: the order holds (i_t lower, i_f
    # comparable) but i_f is ~40x and i_t ~7x the thesis' values -> only partly reproduced.
    far = {"B": _runs({"i_f": 9.2, "i_t": 1.15, "jitter": 0.02}, {"i_f": 13.4, "i_t": 0.60, "jitter": 0.01})}
    r = evaluate(SPECS["C11.B"], _ch11(tmp_path, far))
    assert r.verdict == "partly reproduced" and "failed" not in r.why
    assert "scale: 0 of 4 printed values within a factor 2" in r.why
    # the same order with the end-to-end i_f 0.9 pp from the thesis' 0.28%: a small percentage
    # within 1 point counts as within, so only i_t decides
    near = {"B": _runs({"i_f": 1.18, "i_t": 0.16, "jitter": 0.02}, {"i_f": 1.2, "i_t": 0.09, "jitter": 0.01})}
    assert evaluate(SPECS["C11.B"], _ch11(tmp_path, near)).verdict == "reproduced"


def test_c11_weld_apf_plan_failures(tmp_path):
    weld = {"weld_points": np.zeros((8, 3)), "hybrid_welds": np.array([8.0, 5.0]), "e2e_welds": np.zeros(2),
            "hybrid_collision_steps": np.array([0.0, 3.0]), "e2e_collision_steps": np.zeros(2),
            "hybrid_min_d_obstacle": np.zeros(2), "e2e_min_d_obstacle": np.zeros(2)}
    apf = {"apf_i_f": np.array([0.0, 1.0]), "apf_i_t": np.ones(2), "apf_min_d_obstacle": np.zeros(2),
           "drl_i_f": np.zeros(2), "drl_i_t": np.ones(2), "drl_min_d_obstacle": np.zeros(2)}
    bench = {"with_s": [0.02], "without_s": [0.01], "with_solved": [True], "without_solved": [True],
             "without_collides": [False], "with_mean_s": 0.02, "without_mean_s": 0.01, "ratio_plan": 2.0,
             "apf": {"apf_step_s": 1e-3, "drl_step_s": 5e-4, "drl_predict_s": 6e-4, "ratio_apf_drl": 2.0}}
    m = _ch11(tmp_path, {"A": _runs(GOOD, GOOD)}, weld, apf, bench)
    assert evaluate(SPECS["C11.weld"], m).verdict == "not reproduced"
    r = evaluate(SPECS["C11.apf"], m)
    assert r.verdict == "partly reproduced" and "APF collision-free" in r.why.split("failed:")[1]
    assert evaluate(SPECS["C11.plan"], m).verdict == "not reproduced"
    assert evaluate(SPECS["C11.A"], m).verdict == "not reproduced"  # no difference at all


def _ch13(tmp_path, rewards, weld=(8, 0), delay=0.5, aligned=0.005):
    rows = [{"reward": r, "rms_dt": 0.1, "collisions": 0} for r in rewards]
    m = {"train": train_metrics(rows),
         "weld": {"welds": weld[0], "n_points": 8, "collision_steps": weld[1], "min_d_obstacle": 0.02, "plans": 3,
                  "switches": 4, "drl_share": 0.3, "steps": 900},
         "replay": {"delay_s": delay, "raw": {"rms": 0.05, "max": 0.1}, "aligned": {"rms": aligned, "max": 0.01},
                    "real_source": "controller emulator", "clock": "external", "real_samples": 900}}
    write_json(tmp_path / "ch13.json", m)
    return Metrics(tmp_path)


def test_c13_verdicts(tmp_path):
    converged = list(np.linspace(-5e4, -1e4, 300)) + [-1e4] * 250
    m = _ch13(tmp_path, converged)
    for cid in ("C13.train", "C13.weld", "C13.replay"):
        assert evaluate(SPECS[cid], m).verdict == "reproduced", cid
    m = _ch13(tmp_path, list(np.linspace(-5e4, -1e4, 550)), weld=(3, 12), delay=0.06, aligned=0.03)
    assert evaluate(SPECS["C13.train"], m).verdict == "partly reproduced"  # still rising
    assert evaluate(SPECS["C13.weld"], m).verdict == "not reproduced"
    r = evaluate(SPECS["C13.replay"], m)
    assert r.verdict == "not reproduced" and "delay 0.060 s" in r.why
