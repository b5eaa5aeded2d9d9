"""Chapter 10: Eqs (10.1)-(10.2), the window means, the C10.1 verdict and Table 10.1."""

from __future__ import annotations

import json

import pytest
import yaml

from conftest import ROOT
from selfconf.chapters.ch10 import verdicts as verdicts_ch10
from selfconf.io import write_json
from selfconf.report.claims import Metrics, evaluate
from selfconf import thesis_tables  # noqa: F401  (importing it registers every chapter's evaluators)
from selfconf.chapters.ch10.summary import delta_pct, table_10_1_metrics, window_means

SPECS = {c["id"]: c for c in yaml.safe_load((ROOT / "data/reference/claims.yaml").read_text())["part_III_collision_avoidance"]}
THESIS = yaml.safe_load((ROOT / "data/reference/thesis_values.yaml").read_text())["table_10_1"]


def test_delta_is_positive_for_an_improvement():
    # Table 10.1: experience transfer -8627 vs ex novo -13870 -> +37.8%; RMS 0.143 vs 0.1659 -> +13.8%
    assert delta_pct(-1.387e4, -8.627e3) == pytest.approx(37.80, abs=0.01)
    assert delta_pct(0.1659, 0.143) == pytest.approx(13.80, abs=0.01)
    assert delta_pct(-1.387e4, -5.22e4) == pytest.approx(-276.35, abs=0.01)


def _rows(rewards, rms):
    return [{"reward": r, "rms_dt": d, "collisions": 0} for r, d in zip(rewards, rms)]


def test_window_is_one_based_and_inclusive():
    rows = _rows([1.0, 2.0, 3.0, 4.0], [0.1, 0.2, 0.3, 0.4])
    assert window_means(rows, (2, 3)) == pytest.approx({"reward": 2.5, "rms_dt": 0.25, "collisions": 0.0})
    with pytest.raises(ValueError, match="no training episode in window"):
        window_means(rows, (5, 6))


def _metrics(ex, modes):
    runs = {"ex_novo": [_rows([ex] * 4, [0.2] * 4)] * 2}
    for mode, (r, d) in modes.items():
        runs[mode] = [_rows([r] * 4, [d] * 4)] * 2
    return {"table_10_1": {"source": "case3", "target": "case4", "window": [1, 4], "seeds": [0, 1],
                           "modes": table_10_1_metrics(runs, (1, 4))}}


def _judge(tmp_path, m):
    write_json(tmp_path / "ch10.json", m)
    return evaluate(SPECS["C10.1"], Metrics(tmp_path))


def test_c10_1_every_way(tmp_path):
    thesis_like = {"model": (-5e4, 0.4), "experience": (-8e3, 0.15), "both": (-1.6e4, 0.25)}
    assert _judge(tmp_path, _metrics(-1.4e4, thesis_like)).verdict == "reproduced"
    half = {"model": (-5e4, 0.4), "experience": (-2e4, 0.25), "both": (-1.6e4, 0.25)}
    r = _judge(tmp_path, _metrics(-1.4e4, half))
    assert r.verdict == "partly reproduced" and "failed: experience dR" in r.why
    opposite = {"model": (-8e3, 0.15), "experience": (-5e4, 0.4), "both": (-8e3, 0.15)}
    assert _judge(tmp_path, _metrics(-1.4e4, opposite)).verdict == "not reproduced"
    assert evaluate(SPECS["C10.1"], Metrics(tmp_path / "none")).verdict == "not yet run"


def test_table_10_1_shows_thesis_beside_ours():
    m = _metrics(-1.4e4, {"model": (-5e4, 0.4), "experience": (-8e3, 0.15), "both": (-1.6e4, 0.25)})
    lines = verdicts_ch10.table_10_1(THESIS, m)
    assert lines[2].startswith("| ex-novo | -13870 / -1.4e+04")
    assert "+37.81% / +42.9%" in lines[4]
    assert "episodes 1-4" in lines[-1]


def test_c10_time_reads_the_benchmark(tmp_path):
    metrics_root = tmp_path / "metrics"
    metrics_root.mkdir()
    assert evaluate(SPECS["C10.time"], Metrics(metrics_root)).verdict == "not yet run"
    res = tmp_path / verdicts_ch10.TIME_RESULTS
    res.parent.mkdir(parents=True)
    run = {"buffer_size": 400000, "transferred": 198000}
    for ratio, verdict in ((2.1, "reproduced"), (1.05, "not reproduced")):
        res.write_text(json.dumps({"case": "case4", "episodes_per_run": 10, "seeds": [0, 1],
                                   "ratio_experience_to_ex_novo": ratio, "runs": {"experience": [run]}}))
        r = evaluate(SPECS["C10.time"], Metrics(metrics_root))
        assert r.verdict == verdict and f"time ratio {ratio:.2f}" in r.reproduced


def _t2(cases):
    out = {}
    for case, rewards in cases.items():
        runs = {mode: [_rows([r] * 4, [0.2] * 4)] * 2 for mode, r in rewards.items()}
        out[case] = {"source": "case2", "modes": table_10_1_metrics(runs, (1, 4))}
    return out


def _judge2(tmp_path, cases, not_run=()):
    m = {"table_10_2": {"window": [1, 4], "seeds": [0, 1], "cases": _t2(cases), "not_run": list(not_run)}}
    write_json(tmp_path / "ch10.json", m)
    return evaluate(SPECS["C10.2"], Metrics(tmp_path)), m


def test_c10_2_orderings(tmp_path):
    thesis = {"case5": {"ex_novo": -1.2e4, "model": -2.8e4, "experience": -8.8e3},
              "case6": {"ex_novo": -2.5e4, "model": -1.6e4, "experience": -9e3},
              "case7": {"ex_novo": -3.9e4, "model": -5e4, "experience": -1.2e4}}
    r, m = _judge2(tmp_path, thesis)
    assert r.verdict == "reproduced", r.why
    lines = verdicts_ch10.table_10_2(yaml.safe_load((ROOT / "data/reference/thesis_values.yaml").read_text())["table_10_2"], m)
    assert lines[2].startswith("| case5 (from case2) | -12400 / -1.2e+04")
    swapped = dict(thesis, case6={"ex_novo": -1.6e4, "model": -2.5e4, "experience": -9e3})
    r, _ = _judge2(tmp_path, swapped)
    assert r.verdict == "partly reproduced" and "failed: case6 model > ex_novo" in r.why
    r, _ = _judge2(tmp_path, {"case5": thesis["case5"]}, not_run=["case6", "case7"])
    assert r.verdict == "partly reproduced" and "not yet run: case6, case7" in r.why
    r, _ = _judge2(tmp_path, {}, not_run=["case5", "case6", "case7"])
    assert r.verdict == "not yet run"


def test_c10_2_names_the_cases_where_seed_spread_covers_the_effect(tmp_path):
    # experience helps by +10% with one seed and hurts by -5% with the other: the paired interval holds 0
    runs = {"ex_novo": [_rows([-2.0e4] * 4, [0.2] * 4), _rows([-2.0e4] * 4, [0.2] * 4)],
            "model": [_rows([-4.0e4] * 4, [0.2] * 4), _rows([-4.2e4] * 4, [0.2] * 4)],
            "experience": [_rows([-1.8e4] * 4, [0.2] * 4), _rows([-2.1e4] * 4, [0.2] * 4)]}
    m = {"table_10_2": {"window": [1, 4], "seeds": [0, 1], "not_run": [],
                        "cases": {"case5": {"source": "case3", "modes": table_10_1_metrics(runs, (1, 4))}}}}
    write_json(tmp_path / "ch10.json", m)
    r = evaluate(SPECS["C10.2"], Metrics(tmp_path))
    assert "seed spread as large as the effect): case5 experience dR" in r.why
    assert "case5 model" not in r.why.split("effect):")[1]
