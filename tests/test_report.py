"""The report: claim rows, verdict counts, Ch5 evaluators, thesis transcriptions, determinism."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from conftest import repo_params, with_
from selfconf import thesis_tables
from selfconf.chapters.ch05 import verdicts as verdicts_ch5
from selfconf.config import ReportCfg, load_params
from selfconf.io import write_json
from selfconf.report.claims import VERDICTS, Metrics, evaluate

P = repo_params()

ROOT = Path(__file__).resolve().parents[1]
CLAIMS = ROOT / "data/reference/claims.yaml"
THESIS_VALUES = ROOT / "data/reference/thesis_values.yaml"
SHARED_CLAIMS = Path(__file__).resolve().parents[2] / "shared/replication/claims.yaml"


@pytest.fixture(scope="module")
def cfg() -> ReportCfg:
    return with_(P.report, reference=str(THESIS_VALUES), claims=str(CLAIMS), output="thesis_tables.md")


@pytest.fixture(scope="module")
def claims() -> list[dict]:
    return thesis_tables.load_claims(CLAIMS)


@pytest.fixture(scope="module")
def specs(claims) -> dict[str, dict]:
    return {c["id"]: c for c in claims}


@pytest.fixture(scope="module")
def tv() -> dict:
    return yaml.safe_load(THESIS_VALUES.read_text())


def num(x):
    """claims.yaml writes some numbers as '-6.0566e3', which YAML 1.1 reads as strings."""
    return float(x)


# --------------------------------------------------------------------------------------------
# Synthetic metrics
# --------------------------------------------------------------------------------------------
def run(e1=0.0177, n=3, sigma0=1, switch_times=(), switch_to=(), eta1=True, eta2=True, **extra) -> dict:
    r = {"e_rms": [e1] + [1e-3] * (n - 1), "tau_rms": [100.0] * n,
         "eta1_rms": [10.0] * n if eta1 else None, "eta2_rms": [0.2] * n if eta2 else None,
         "sigma0": sigma0, "switch_times": list(switch_times), "switch_to": list(switch_to),
         "max_abs_Sigma": [1e-3] * n, "final_abs_error": [1e-4] * n}
    r.update(extra)
    return r


def comau(e1=(0.0177, 0.0176, 0.0270), ex1_switch=(13.2,), ex2_switch=()) -> dict:
    def example(t_inv, switches, e):
        return {"t_inversion": t_inv, "T_dw": 2.0,
                "sw": run(e[0], switch_times=switches, switch_to=[2, 1][: len(switches)]),
                "dec": run(e[1], eta2=False), "cen": run(e[2], sigma0=2, eta1=False)}
    return {"ex1": example(13.125, ex1_switch, e1), "ex2": example(7.5, ex2_switch, e1)}


def adrc(e1_sw=0.0182) -> dict:
    return {"ex1": {"sw": run(e1_sw), "dec": run(0.018, eta2=False), "cen": run(0.027, eta1=False)}}


def profiles(d1=(10.0,) * 10, d2=(40.0,) * 10) -> dict:
    rows = [{"qdd_max": q, "eta1_dec": 100.0, "eta1_sw": 100.0 - a, "d_eta1_pct": a,
             "eta2_cen": 0.5, "eta2_sw": 0.5 * (1 - b / 100), "d_eta2_pct": b}
            for q, a, b in zip([0.0475, 0.0845, 0.19, 0.601, 0.76, 1.35, 3.04, 5.41, 12.2, 48.7], d1, d2)]
    return {"rows": rows, "mean_d_eta1_pct": sum(d1) / len(d1), "mean_d_eta2_pct": sum(d2) / len(d2)}


def vga(sigma0=2, switch_times=(2.0, 5.0, 9.5), sigma_after=(0.01, 0.01), final=(1e-4, 1e-4)) -> dict:
    r = run(n=2, sigma0=sigma0, switch_times=switch_times,
            switch_to=[1, 2, 1, 2, 1][: len(switch_times)], final_abs_error=list(final))
    r.update(sliding_tolerance=[0.05, 0.05], max_abs_Sigma_after_transient=list(sigma_after))
    return {"T_dw": 2.0, "run": r}


def full_metrics() -> dict[str, dict]:
    return {"ch5_comau": comau(), "ch5_adrc": adrc(), "ch5_profiles": profiles(), "ch5_vga": vga()}


def metrics_dir(tmp_path: Path, **files: dict) -> Metrics:
    root = tmp_path / "metrics"
    root.mkdir(exist_ok=True)
    for name, data in files.items():
        write_json(root / f"{name}.json", data)
    return Metrics(root)


def verdict(claim_id: str, specs, tmp_path, **files) -> str:
    return evaluate(specs[claim_id], metrics_dir(tmp_path, **files)).verdict


# --------------------------------------------------------------------------------------------
# The rendered file
# --------------------------------------------------------------------------------------------
def claim_rows(text: str) -> dict[str, list[str]]:
    section = text.split("## Claims\n", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("| ") and not line.startswith("| id |")]
    out: dict[str, list[str]] = {}
    for line in rows:
        cells = [c.strip() for c in line.strip("|").split(" | ")]
        out.setdefault(cells[0], []).append(line)
    return out


def test_every_claim_appears_exactly_once(cfg, claims, tmp_path):
    text = thesis_tables.render(cfg, tmp_path / "metrics", tmp_path / "none.yaml")
    rows = claim_rows(text)
    ids = [c["id"] for c in claims]
    assert len(ids) == len(set(ids))
    assert sorted(rows) == sorted(ids)
    assert all(len(rows[i]) == 1 for i in ids)
    assert list(rows) == ids  # file order


def test_verdict_counts_add_up(cfg, claims, tmp_path):
    m = metrics_dir(tmp_path, **full_metrics())
    text = thesis_tables.render(cfg, m.root, tmp_path / "none.yaml")
    counts_part = text.split("## Claims per verdict", 1)[1].split("## Claims\n", 1)[0]
    counts = {}
    for line in counts_part.splitlines():
        if line.startswith("| ") and not line.startswith("| verdict"):
            name, n = [c.strip() for c in line.strip("|").split("|")]
            counts[name] = int(n)
    assert set(VERDICTS) <= set(counts)
    assert sum(counts[v] for v in VERDICTS) == counts["total"] == len(claims)
    rows = claim_rows(text)
    for v in VERDICTS:
        assert counts[v] == sum(f"| {v} |" in r[0] for r in rows.values())
    assert text.index("## Claims per verdict") < text.index("## Claims\n")


def test_no_evaluator_or_missing_metrics_is_not_yet_run(cfg, specs, tmp_path):
    empty = metrics_dir(tmp_path)
    assert evaluate({"id": "X.none", "claim": "no evaluator"}, empty).verdict == "not yet run"
    assert evaluate(specs["C5.4"], empty).verdict == "not yet run"
    rows = claim_rows(thesis_tables.render(cfg, empty.root, tmp_path / "none.yaml"))
    assert "| not yet run |" in rows["C2.traj"][0]
    assert "| not yet run |" in rows["C5.4"][0]
    assert "ch5_comau.json" in rows["C5.4"][0]


def test_rendering_is_deterministic_and_has_no_absolute_paths(cfg, tmp_path):
    m = metrics_dir(tmp_path, **full_metrics())
    a = thesis_tables.render(cfg, m.root, tmp_path / "none.yaml")
    b = thesis_tables.render(cfg, m.root, tmp_path / "none.yaml")
    assert a == b
    assert str(tmp_path) not in a and str(ROOT) not in a
    assert a.endswith("\n") and not a.endswith("\n\n")


def test_table_sections(cfg, tmp_path):
    m = metrics_dir(tmp_path, ch5_comau=comau(e1=(0.0171, 0.0176, 0.0270)))
    text = thesis_tables.render(cfg, m.root, tmp_path / "none.yaml")
    t54 = text.split("### Table 5.4", 1)[1].split("###", 1)[0]
    assert "0.0177 / 0.0171 (-3.4%)" in t54
    assert "| dec | 1 |" in t54 and "| – |" in t54  # eta2 of the decentralized-only run
    assert "not yet run" in text.split("### Table 5.5", 1)[1].split("###", 1)[0]
    assert "not yet run" in text.split("### Table 5.6", 1)[1].split("##", 1)[0]


def test_profiles_section_uses_percentage_points(cfg, tmp_path):
    m = metrics_dir(tmp_path, ch5_profiles=profiles())
    t55 = thesis_tables.render(cfg, m.root, tmp_path / "none.yaml").split("### Table 5.5", 1)[1]
    assert "| 0.0475 | 206 / 100 (-51.5%) | 190 / 90 (-52.6%) | 7.86 / 10 (+2.1 pp) |" in t55
    assert "| mean |  |  | 14.873 / 10 (-4.9 pp) |  |  | 40.612 / 40 (-0.6 pp) |" in t55


def test_missing_deviations_file_does_not_crash(cfg, tmp_path):
    text = thesis_tables.render(cfg, tmp_path / "metrics", tmp_path / "deviations.yaml")
    dev = text.split("## Deviations", 1)[1]
    assert "`deviations.yaml` not found" in dev


def test_deviations_render_as_a_table(cfg, tmp_path):
    path = tmp_path / "deviations.yaml"
    path.write_text(yaml.safe_dump([
        {"id": "D1", "topic": "rotor inertia", "thesis": "not given", "choice": "J_m = 1e-3 | ours",
         "params": ["ch5.comau.robot.J_m", "ch5.comau.robot.k_r"]}]))
    dev = thesis_tables.render(cfg, tmp_path / "metrics", path).split("## Deviations", 1)[1]
    assert "| id | topic | thesis | choice | params |" in dev
    assert "| D1 | rotor inertia | not given | J_m = 1e-3 \\| ours | `ch5.comau.robot.J_m`, `ch5.comau.robot.k_r` |" in dev
    path.write_text(yaml.safe_dump([{"id": "D2"}]))
    with pytest.raises(ValueError, match="entry 0 lacks"):
        thesis_tables.render(cfg, tmp_path / "metrics", path)


def test_a_failing_evaluator_names_its_claim(cfg, tmp_path):
    m = metrics_dir(tmp_path, ch5_comau={"ex2": {}})
    with pytest.raises(RuntimeError, match="evaluator of claim C5"):
        thesis_tables.render(cfg, m.root, tmp_path / "none.yaml")


def test_cells_escape_pipes():
    assert thesis_tables.row(["a|b", "c\nd"]) == "| a\\|b | c d |"


def test_pipeline_main_writes_the_report(tmp_path, monkeypatch):
    from pipeline.report import main

    params = yaml.safe_load((ROOT / "params.yaml").read_text())
    params["metrics_dir"] = str(tmp_path / "metrics")
    params["report"] = {"reference": str(THESIS_VALUES), "claims": str(CLAIMS),
                        "deviations": "missing.yaml", "output": "out/thesis_tables.md"}
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(params))
    monkeypatch.chdir(tmp_path)
    assert main(["--params", "params.yaml"]) == 0
    text = (tmp_path / "out/thesis_tables.md").read_text()
    assert text.startswith("# Thesis tables")


# --------------------------------------------------------------------------------------------
# Chapter 5 evaluators: each verdict on synthetic metrics
# --------------------------------------------------------------------------------------------
def test_c5_4_verdicts(specs, tmp_path):
    assert verdict("C5.4", specs, tmp_path, ch5_comau=comau(e1=(0.0170, 0.0180, 0.0260))) == "reproduced"
    assert verdict("C5.4", specs, tmp_path, ch5_comau=comau(e1=(0.0170, 0.0300, 0.0260))) == "partly reproduced"
    assert verdict("C5.4", specs, tmp_path, ch5_comau=comau(e1=(0.05, 0.05, 0.05))) == "not reproduced"
    res = evaluate(specs["C5.4"], metrics_dir(tmp_path, ch5_comau=comau(e1=(0.0170, 0.0300, 0.0260))))
    assert res.reproduced == "e_RMS joint 1: sw 0.017, dec 0.03, cen 0.026"
    assert "outside: dec +70.5%" in res.why
    # synthetic e_rms of joints 2-3 is 1e-3 against the thesis' 3e-05 for dec joint 3: the largest
    assert "largest differences elsewhere: e_rms dec joint 3 +3233.3%" in res.why


def test_c5_5_verdicts(specs, tmp_path):
    assert verdict("C5.5", specs, tmp_path, ch5_profiles=profiles()) == "reproduced"
    mixed = profiles(d1=(10.0,) * 9 + (-1.0,))
    assert verdict("C5.5", specs, tmp_path, ch5_profiles=mixed) == "partly reproduced"
    worse = profiles(d2=(-5.0,) * 10)
    assert verdict("C5.5", specs, tmp_path, ch5_profiles=worse) == "not reproduced"
    res = evaluate(specs["C5.5"], metrics_dir(tmp_path, ch5_profiles=mixed))
    assert "thesis 14.873%" in res.reproduced and "thesis 40.612%" in res.reproduced
    assert "qdd_max = 48.7" in res.why


def test_c5_6_verdicts(specs, tmp_path):
    assert verdict("C5.6", specs, tmp_path, ch5_comau=comau(), ch5_adrc=adrc(0.0182)) == "reproduced"
    assert verdict("C5.6", specs, tmp_path, ch5_comau=comau(), ch5_adrc=adrc(0.0170)) == "partly reproduced"
    assert verdict("C5.6", specs, tmp_path, ch5_comau=comau(), ch5_adrc=adrc(0.10)) == "partly reproduced"
    assert verdict("C5.6", specs, tmp_path, ch5_comau=comau(), ch5_adrc=adrc(0.001)) == "not reproduced"


def test_c5_vga_verdicts(specs, tmp_path):
    assert verdict("C5.vga", specs, tmp_path, ch5_vga=vga()) == "reproduced"
    short_dwell = vga(switch_times=(2.0, 3.0))
    assert verdict("C5.vga", specs, tmp_path, ch5_vga=short_dwell) == "partly reproduced"
    res = evaluate(specs["C5.vga"], metrics_dir(tmp_path, ch5_vga=short_dwell))
    assert "failed: dwell time between switches" in res.why
    bad = vga(sigma0=1, switch_times=(0.5, 1.0), sigma_after=(1.0, 1.0), final=(1.0, 1.0))
    assert verdict("C5.vga", specs, tmp_path, ch5_vga=bad) == "not reproduced"


def test_c5_switch_verdicts(specs, tmp_path):
    assert verdict("C5.switch", specs, tmp_path, ch5_comau=comau()) == "reproduced"
    assert verdict("C5.switch", specs, tmp_path, ch5_comau=comau(ex1_switch=(5.0,))) == "partly reproduced"
    assert verdict("C5.switch", specs, tmp_path, ch5_comau=comau(ex2_switch=(8.0,))) == "partly reproduced"
    assert verdict("C5.switch", specs, tmp_path,
                   ch5_comau=comau(ex1_switch=(), ex2_switch=(8.0,))) == "not reproduced"


# --------------------------------------------------------------------------------------------
# Transcriptions: thesis_values.yaml against claims.yaml, config defaults and each other
# --------------------------------------------------------------------------------------------
def test_every_table_has_source_and_title(tv):
    for key, table in tv.items():
        number = key.removeprefix("table_").replace("_", ".")
        assert table["source"].startswith(f"Table {number},"), key
        assert table["title"], key


def test_table_5_4_matches_claim(tv, specs):
    thesis = specs["C5.4"]["thesis"]
    rows = tv["table_5_4"]["rows"]
    assert list(rows) == ["sw", "dec", "cen"]
    for q in ("e_rms", "tau_rms", "eta1_rms", "eta2_rms"):
        for s in rows:
            expected = thesis[q].get(s, [None, None, None])
            assert rows[s][q] == expected, (q, s)


def test_table_5_5_matches_claim(tv, specs):
    t55, thesis = tv["table_5_5"], specs["C5.5"]["thesis"]
    assert t55["mean_d_eta1_pct"] == thesis["mean_improvement_vs_dec_pct"]
    assert t55["mean_d_eta2_pct"] == thesis["mean_improvement_vs_cen_pct"]
    assert len(t55["rows"]) == 10
    # the printed rows average to within rounding of the means stated in the text
    assert sum(r["d_eta1_pct"] for r in t55["rows"]) / 10 == pytest.approx(t55["mean_d_eta1_pct"], abs=0.02)
    assert sum(r["d_eta2_pct"] for r in t55["rows"]) / 10 == pytest.approx(t55["mean_d_eta2_pct"], abs=0.02)
    assert [r["qdd_max"] for r in t55["rows"]] == load_params(ROOT / "params.yaml").ch5.comau.profiles.qdd_max


def test_table_5_6_shape_and_c5_6_constants(tv):
    t54, t56 = tv["table_5_4"]["rows"], tv["table_5_6"]["rows"]
    for s in ("sw", "dec", "cen"):
        for q in ("e_rms", "tau_rms", "eta1_rms", "eta2_rms"):
            assert len(t56[s][q]) == 3
            assert [v is None for v in t56[s][q]] == [v is None for v in t54[s][q]]
    assert verdicts_ch5.THESIS_E1_ISM == t54["sw"]["e_rms"][0]
    assert verdicts_ch5.THESIS_E1_ADRC == t56["sw"]["e_rms"][0]


def test_later_tables_match_claims(tv, specs):
    def numeric(d):
        return {k: numeric(v) if isinstance(v, dict) else num(v) for k, v in d.items()}

    c92 = numeric(specs["C9.2"]["thesis"])
    assert tv["table_9_2"]["reward"] == c92["reward"]
    assert tv["table_9_2"]["rms_dt_m"] == c92["rms_dt_m"]
    c101 = numeric(specs["C10.1"]["thesis"])
    assert {k: tv["table_10_1"][k] for k in ("reward", "rms_dt_m")} == c101
    assert tv["table_10_2"]["reward"] == numeric(specs["C10.2"]["thesis"])
    assert {k: tv["table_12_2"][k] for k in ("drl", "mpc")} == numeric(specs["C12.2"]["thesis"])
    assert {k: tv["table_12_3"][k] for k in ("set1", "set2")} == numeric(specs["C12.3"]["thesis"])


def test_table_10_percentages_follow_eqs_10_1_10_2(tv):
    """Delta% = (X - X_ex-novo) / |X_ex-novo| for R, the reverse sign for RMS(d_t): the printed
    percentages agree with the printed values within one unit of their last printed digit
    (experience's RMS is printed 0.143 but its 13.32% implies 0.1438)."""
    t = tv["table_10_1"]
    r0, d0 = t["reward"]["ex_novo"], t["rms_dt_m"]["ex_novo"]
    for k in ("model", "experience", "both"):
        assert 100 * (t["reward"][k] - r0) / abs(r0) == pytest.approx(t["d_reward_pct"][k], abs=0.2)
        assert 100 * (d0 - t["rms_dt_m"][k]) / d0 == pytest.approx(t["d_rms_dt_pct"][k], abs=100 * 1e-3 / d0)


def test_parameter_tables_match_config(tv):
    assert tv["table_A_1"]["gamma"] == P.ch5.comau.robot.gamma
    assert tv["table_A_1"]["link_lengths_m"] == P.ch5.comau.robot.l
    p = load_params(ROOT / "params.yaml").ch5
    for table, case in (("table_5_2", p.vga), ("table_5_3", p.comau)):
        for s in ("dec", "cen"):
            gains = getattr(case.control, s)
            assert tv[table][s] == {"K": gains.K, "K_P": gains.K_P, "K_D": gains.K_D}, (table, s)


def test_all_cells_are_numbers_or_null(tv):
    text_keys = {"source", "title", "expression", "noise_type"}

    def walk(x, path):
        if isinstance(x, dict):
            for k, v in x.items():
                if k not in text_keys:
                    walk(v, f"{path}.{k}")
        elif isinstance(x, list):
            for i, v in enumerate(x):
                walk(v, f"{path}[{i}]")
        else:
            assert x is None or (isinstance(x, (int, float)) and not isinstance(x, bool)), path

    walk(copy.deepcopy(tv), "")


def test_claims_yaml_is_the_shared_copy():
    if not SHARED_CLAIMS.exists():
        pytest.skip(f"{SHARED_CLAIMS} is absent: nothing to compare data/reference/claims.yaml with")
    assert CLAIMS.read_bytes() == SHARED_CLAIMS.read_bytes()


# The scale rule of claims.yaml for order claims that print thesis values (its header)


def test_within_scale_factor_sign_zero_and_small_percentages():
    from selfconf.report.claims import within_scale

    assert within_scale("reward", -1e4, -1.9e4, 2.0) and within_scale("reward", -1e4, -0.51e4, 2.0)
    assert not within_scale("reward", -1e4, -2.1e4, 2.0) and not within_scale("reward", -1e4, 1e4, 2.0)
    assert not within_scale("reward", -1e4, None, 2.0) and not within_scale("reward", -1e4, float("nan"), 2.0)
    assert within_scale("collisions", 0.0, 0.0, 2.0) and not within_scale("collisions", 0.0, 1.0, 2.0)
    # a percentage below 5 %: within 1 percentage point passes even at a ratio of 4
    assert within_scale("e2e.i_f_pct", 0.28, 1.2, 2.0) and not within_scale("e2e.i_f_pct", 0.28, 1.4, 2.0)
    # ... but not a quantity that is not a percentage, nor a percentage of 5 or more
    assert not within_scale("e2e.i_t_m", 0.28, 1.2, 2.0) and not within_scale("d_pct", 14.0, 5.0, 2.0)
    assert within_scale("reward", -1e4, -2.9e4, 3.0)  # a claim's own scale_tol


def test_order_claims_with_thesis_values_must_return_them(tmp_path):
    from selfconf.report.claims import REGISTRY, ClaimResult

    spec = {"id": "X.order", "kind": "order", "thesis": {"a": 1.0, "b": {"c": 2.0}}}
    REGISTRY["X.order"] = lambda m, s: ClaimResult("shown", "reproduced", "order held")
    try:
        with pytest.raises(ValueError, match="X.order .*returns no reproduced values"):
            evaluate(spec, Metrics(tmp_path))
        REGISTRY["X.order"] = lambda m, s: ClaimResult("shown", "reproduced", "order held", {"a": 1.5, "b": {"c": 3.9}})
        assert evaluate(spec, Metrics(tmp_path)).verdict == "reproduced"
        REGISTRY["X.order"] = lambda m, s: ClaimResult("shown", "reproduced", "order held", {"a": 1.5})
        r = evaluate(spec, Metrics(tmp_path))
        assert r.verdict == "partly reproduced" and "b.c not measured" in r.why
        REGISTRY["X.order"] = lambda m, s: ClaimResult("shown", "not reproduced", "order failed", {"a": 1.0, "b": {"c": 2.0}})
        assert evaluate(spec, Metrics(tmp_path)).verdict == "not reproduced"  # the rule never raises a verdict
    finally:
        del REGISTRY["X.order"]


def test_every_order_claim_printing_thesis_values_passes_the_scale_rule():
    """The registered evaluators of such claims all return their values (else evaluate() raises):
    judged on the committed metrics, as the report does."""
    specs = {c["id"]: c for part in yaml.safe_load(CLAIMS.read_text()).values() if isinstance(part, list) for c in part}
    metrics = Metrics(ROOT / "metrics")
    for cid, spec in specs.items():
        if spec["kind"] == "order" and "thesis" in spec:
            r = evaluate(spec, metrics)
            assert r.verdict == "not yet run" or "scale: " in r.why, cid


def test_freshness_names_the_params_and_code_a_stage_ran_with(tmp_path):
    """dvc.lock against the workspace: a changed leaf param (numbers compared by value, as DVC's
    YAML 1.2 reads 2.5e4), a changed Python dependency, and the report stage itself left out."""
    import hashlib

    from selfconf.report import freshness

    code = tmp_path / "train.py"
    code.write_text("print(1)\n")
    md5 = hashlib.md5(code.read_bytes()).hexdigest()
    (tmp_path / "params.yaml").write_text("ch9:\n  env: {action_bound: 1.0, dt: 2.5e4}\n  seeds: [0, 1]\nch5: {k: 3}\n")
    lock = {"schema": "2.0", "stages": {
        "ch9_train@case1-0": {"cmd": "x", "deps": [{"path": "train.py", "md5": md5}],
                              "params": {"params.yaml": {"ch9.env": {"action_bound": "speed_limits", "dt": 25000.0},
                                                         "ch9.seeds": [0, 1]}}},
        "ch5_smc": {"cmd": "y", "params": {"params.yaml": {"ch5.k": 3}}},
        "report": {"cmd": "z", "params": {"params.yaml": {"ch5.k": 4}}}}}
    (tmp_path / "dvc.lock").write_text(yaml.safe_dump(lock))
    stale = freshness.stale_stages(tmp_path / "dvc.lock", tmp_path / "params.yaml")
    assert stale == {"ch9_train@case1-0": {"params": ["ch9.env.action_bound"], "code": []}}
    code.write_text("print(2)\n")
    stale = freshness.stale_stages(tmp_path / "dvc.lock", tmp_path / "params.yaml")
    assert stale["ch9_train@case1-0"]["code"] == ["train.py"]
    text = "\n".join(freshness.section(tmp_path / "dvc.lock", tmp_path / "params.yaml"))
    assert "| ch9 | 1 | `ch9.env.action_bound` | `train.py` |" in text and "ch5" not in text.split("|---|")[1]
    (tmp_path / "params.yaml").write_text("ch9:\n  env: {action_bound: speed_limits, dt: 2.5e4}\n  seeds: [0, 1]\nch5: {k: 3}\n")
    code.write_text("print(1)\n")
    assert "ran with the current `params.yaml` and code" in "\n".join(
        freshness.section(tmp_path / "dvc.lock", tmp_path / "params.yaml"))
