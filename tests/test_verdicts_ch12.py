"""Chapter 12: the summary's statistics, the verdicts of C12.train/test/2/3/time and Tables 12.2-12.3."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from conftest import ROOT
from selfconf.chapters.ch12 import verdicts as verdicts_ch12
from selfconf.io import write_json
from selfconf.report.claims import Metrics, evaluate
from selfconf import thesis_tables  # noqa: F401  (importing it registers every chapter's evaluators)
from selfconf.chapters.ch12.summary import mean_std, set_metrics, train_metrics

SPECS = {c["id"]: c for part in yaml.safe_load((ROOT / "data/reference/claims.yaml").read_text()).values()
         if isinstance(part, list) for c in part}
THESIS = yaml.safe_load((ROOT / "data/reference/thesis_values.yaml").read_text())


def _result(live, drl, mpc, collisions=(0, 0)):
    """An experiment set's stage output: per controller R_n / R̂_n per run."""
    ctrl = {}
    for c, (rn, rh), col in zip(("drl", "mpc"), (drl, mpc), collisions):
        ctrl[c] = {"R_n": list(rn), "Rhat_n": list(rh), "collisions": [col] + [0] * (len(rn) - 1),
                   "min_d_obstacle": [0.05] * len(rn), "rms_dt": [0.1] * len(rn)}
    return {"live": live, "runs": len(drl[0]), "mpc_qp_failures": 0, "controllers": ctrl}


def _metrics(tmp_path, set1, set2, train=-1.1e4, test=(-1.7e4, -8.0e3), test_collisions=0):
    rows = [[{"reward": train, "collisions": 0}] * 60]
    s1, s2 = set_metrics(set1), set_metrics(set2)
    m = {"train": train_metrics(rows),
         "test": {"n": 500, "steps": 800, "first_steps": 360, "collision_steps": test_collisions,
                  "R_n": {"mean": test[0]}, "R_n_first": {"mean": test[1]}, "rms_dt": {"mean": 0.2},
                  "per_seed": {"0": {"R_n": {"std": 2.5e3}}}},
         "table_12_2": s1, "table_12_3": {"set1": s1, "set2": s2}}
    write_json(tmp_path / "ch12.json", m)
    return Metrics(tmp_path), m


def test_mean_std_uses_the_sample_std():
    got = mean_std([1.0, 2.0, 3.0, 4.0])
    assert got == {"mean": 2.5, "std": pytest.approx(np.std([1, 2, 3, 4], ddof=1)), "n": 4}
    assert mean_std([5.0])["std"] == 0.0


def test_train_metrics_average_the_last_50_episodes():
    rows = [[{"reward": float(i), "collisions": 0} for i in range(100)]]
    assert train_metrics(rows)["final_reward"]["mean"] == pytest.approx(np.mean(range(50, 100)))


def _holding_sets(scale=1.0):
    """Experiment sets in the thesis' order; at scale 1 every printed value (means and stds of
    Table 12.2, means of Table 12.3) lies within a factor 2 of the thesis'."""
    def k(v):
        return [scale * x for x in v]
    set1 = _result("drl", (k([-1.5e4, -1.9e4]), k([-2.0e4, -2.5e4])), (k([-1.7e4, -2.1e4]), k([-2.3e4, -2.8e4])))
    set2 = _result("mpc", (k([-3.5e4, -3.6e4]), k([-4.5e4, -4.6e4])), (k([-3.9e4, -4.0e4]), k([-5.0e4, -5.1e4])))
    return set1, set2


def test_verdicts_when_the_thesis_holds(tmp_path):
    metrics, _ = _metrics(tmp_path, *_holding_sets())
    for cid in ("C12.train", "C12.test", "C12.2", "C12.3"):
        r = evaluate(SPECS[cid], metrics)
        assert r.verdict == "reproduced", (cid, r)


def test_the_right_order_at_ten_times_the_cost_is_only_partly_reproduced(tmp_path):
    metrics, _ = _metrics(tmp_path, *_holding_sets(scale=10.0))
    for cid in ("C12.2", "C12.3"):
        r = evaluate(SPECS[cid], metrics)
        assert r.verdict == "partly reproduced", (cid, r)
        assert "failed:" not in r.why and "scale: 0 of" in r.why, r.why


def test_verdicts_when_it_does_not(tmp_path):
    # MPC better in Set 1, a DRL collision, Set 2 barely costlier, training stuck at -5e4
    set1 = _result("drl", ([-2.0e4], [-2.6e4]), ([-1.8e4], [-2.4e4]), collisions=(3, 0))
    set2 = _result("mpc", ([-2.1e4], [-2.7e4]), ([-1.9e4], [-2.5e4]))
    metrics, _ = _metrics(tmp_path, set1, set2, train=-5e4, test=(-4e4, -8.0e3), test_collisions=2)
    assert evaluate(SPECS["C12.train"], metrics).verdict == "not reproduced"
    r = evaluate(SPECS["C12.test"], metrics)
    assert r.verdict == "partly reproduced" and "first 18 s" in r.why.split("failed")[0]
    r = evaluate(SPECS["C12.2"], metrics)
    assert r.verdict == "partly reproduced" and "DRL 3 collision steps" in r.why
    assert evaluate(SPECS["C12.3"], metrics).verdict == "not reproduced"


def test_time_claim_reads_the_benchmark(tmp_path):
    metrics_root = tmp_path / "metrics"
    metrics_root.mkdir()
    assert evaluate(SPECS["C12.time"], Metrics(metrics_root)).verdict == "not yet run"
    res = tmp_path / verdicts_ch12.TIME_RESULTS
    res.parent.mkdir(parents=True)
    for ratio, verdict in ((120.0, "reproduced"), (3.0, "not reproduced")):
        res.write_text(json.dumps({"mpc_qpoases_s": ratio * 1e-4, "mpc_osqp_s": 1e-3, "drl_forward_s": 1e-4,
                                   "ratio_qpoases": ratio, "ratio_osqp": 10.0, "steps": 200}))
        assert evaluate(SPECS["C12.time"], Metrics(metrics_root)).verdict == verdict


def test_tables_show_thesis_beside_reproduced(tmp_path):
    set1 = _result("drl", ([-1.7e4, -1.8e4], [-2.2e4, -2.3e4]), ([-1.9e4, -2.0e4], [-2.5e4, -2.6e4]))
    set2 = _result("mpc", ([-3.5e4], [-4.5e4]), ([-3.9e4], [-5.0e4]))
    _, m = _metrics(tmp_path, set1, set2)
    t2 = "\n".join(verdicts_ch12.table_12_2(THESIS["table_12_2"], m))
    assert "-17000 / -1.75e+04" in t2 and "| DRL |" in t2 and "| MPC |" in t2
    t3 = "\n".join(verdicts_ch12.table_12_3(THESIS["table_12_3"], m))
    assert "DRL real-time" in t3 and "MPC recorded" in t3 and "MPC real-time" in t3 and "DRL recorded" in t3
    assert "-39100 / -3.5e+04" in t3
