"""Stage scripts pipeline/ch2_trajectories.py and pipeline/ch5_smc.py on a temporary params copy."""

import importlib.util
import json
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]

CH2_KEYS = {
    "cubic": {"residual_position_deg", "residual_velocity_deg_s", "acceleration_at_ends_deg_s2",
              "max_abs_acceleration_deg_s2"},
    "quintic": {"residual_position_deg", "residual_velocity_deg_s", "residual_acceleration_deg_s2",
                "acceleration_at_ends_deg_s2", "max_abs_acceleration_deg_s2"},
    "tvp": {"residual_position_deg", "residual_velocity_deg_s", "t_c_formula_s", "t_c_sampled_s",
            "qdd_c_formula_deg_s2", "qdd_c_sampled_deg_s2", "qd_c_deg_s", "qd_c_sampled_deg_s",
            "bound_2_27_interval_deg_s", "bound_2_27_holds", "max_abs_acceleration_deg_s2"},
}
SMC_RUN_KEYS = {"c1", "t_reach", "rate", "rate_rel_error", "x1_reach", "t_first_cross", "t_fit_start",
                "t_fit_end", "n_fit", "fit_time_constants", "boundary_layer"}


def _load(name):
    spec = importlib.util.spec_from_file_location(f"stage_{name}", ROOT / "pipeline" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)  # importing must have no side effects
    return mod


@pytest.fixture(scope="module")
def stage_outputs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("stage")
    params = yaml.safe_load((ROOT / "params.yaml").read_text())
    params["figures_dir"] = str(tmp / "figs")
    params["metrics_dir"] = str(tmp / "metrics")
    pfile = tmp / "params.yaml"
    pfile.write_text(yaml.safe_dump(params))
    mods = [_load("ch2_trajectories"), _load("ch5_smc")]
    assert not (tmp / "figs").exists() and not (tmp / "metrics").exists()
    runs = []
    for _ in range(2):
        for mod in mods:
            mod.main(["--params", str(pfile)])
        runs.append({p.relative_to(tmp): p.read_bytes() for p in sorted(tmp.rglob("*")) if p.suffix in (".png", ".json")})
    return tmp, runs


def test_outputs_exist(stage_outputs):
    tmp, runs = stage_outputs
    names = {str(p) for p in runs[0]}
    assert names == {"figs/fig_2_9.png", "figs/fig_2_10.png", "figs/fig_2_11.png", "figs/fig_5_1.png",
                     "metrics/ch2_trajectories.json", "metrics/ch5_smc.json"}
    for p, data in runs[0].items():
        if p.suffix == ".png":
            assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_metrics_keys(stage_outputs):
    tmp, _ = stage_outputs
    ch2 = json.loads((tmp / "metrics/ch2_trajectories.json").read_text())
    assert set(ch2) == {"n_samples", *CH2_KEYS}
    for traj, keys in CH2_KEYS.items():
        assert set(ch2[traj]) == keys
    assert ch2["tvp"]["bound_2_27_holds"] is True
    smc = json.loads((tmp / "metrics/ch5_smc.json").read_text())
    assert {"c1_1", "c1_10", "K", "dt", "t_end", "x0", "eta_amplitude", "eta_frequency_hz"} == set(smc)
    for key in ("c1_1", "c1_10"):
        assert set(smc[key]) == SMC_RUN_KEYS


def test_byte_identical_reruns(stage_outputs):
    _, (first, second) = stage_outputs
    assert first.keys() == second.keys()
    for p in first:
        assert first[p] == second[p], f"{p} differs between two runs"


def test_verdicts_from_stage_metrics(stage_outputs):
    from selfconf.chapters.ch02 import verdicts as verdicts_ch2  # noqa: F401  (registers the evaluators)
    from selfconf.report.claims import Metrics, evaluate

    tmp, _ = stage_outputs
    claims = yaml.safe_load((ROOT / "data/reference/claims.yaml").read_text())["part_II_motion_control"]
    specs = {c["id"]: c for c in claims}
    m = Metrics(tmp / "metrics")
    assert evaluate(specs["C2.traj"], m).verdict == "reproduced"
    assert evaluate(specs["C5.smc"], m).verdict == "reproduced"
    # the verdict follows the numbers: a thesis value far from the fit is not reproduced
    bad = dict(specs["C5.smc"], thesis={"decay_rate_c1_1": 2.0, "decay_rate_c1_10": 10.0})
    assert evaluate(bad, m).verdict == "partly reproduced"
    bad = dict(specs["C5.smc"], thesis={"decay_rate_c1_1": 2.0, "decay_rate_c1_10": 20.0})
    assert evaluate(bad, m).verdict == "not reproduced"


def test_c2_verdict_follows_numbers(stage_outputs, tmp_path):
    from selfconf.chapters.ch02 import verdicts as verdicts_ch2  # noqa: F401
    from selfconf.io import write_json
    from selfconf.report.claims import Metrics, evaluate

    tmp, _ = stage_outputs
    ch2 = json.loads((tmp / "metrics/ch2_trajectories.json").read_text())
    ch2["cubic"]["residual_velocity_deg_s"] = 1e-3
    write_json(tmp_path / "ch2_trajectories.json", ch2)
    res = evaluate({"id": "C2.traj"}, Metrics(tmp_path))
    assert res.verdict == "partly reproduced" and "cubic boundary conditions" in res.why
