"""``params.yaml`` validation (selfconf.config): every bad key is reported, by its full path, in one
:class:`ConfigError`; files that are missing or not YAML are reported with their path."""

from __future__ import annotations

import copy
import re
from pathlib import Path

import pytest
import yaml

from selfconf.config import ConfigError, Params, load_params, parse_params

ROOT = Path(__file__).resolve().parents[1]
PARAMS = ROOT / "params.yaml"


@pytest.fixture(scope="module")
def base() -> dict:
    return yaml.safe_load(PARAMS.read_text())


def _error(data: dict) -> str:
    with pytest.raises(ConfigError) as exc:
        parse_params(data)
    return str(exc.value)


def _items(msg: str) -> dict[str, str]:
    """'  - path: text' lines of a ConfigError message, as {path: text}."""
    out = {}
    for line in msg.splitlines():
        m = re.match(r"\s+- ([^:]+): (.*)$", line)
        if m:
            out[m.group(1)] = m.group(2)
    return out


def _set(data: dict, path: str, value):
    d = copy.deepcopy(data)
    node = d
    keys = path.split(".")
    for k in keys[:-1]:
        node = node[int(k)] if isinstance(node, list) else node[k]
    last = keys[-1]
    if isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value
    return d


# ---------------------------------------------------------------------------------------------
def test_load_params_on_the_repository_file(base):
    p = load_params(PARAMS)
    assert isinstance(p, Params)
    assert p == parse_params(base)
    c = p.ch5.comau.control
    # "2.5e4" is a string to YAML 1.1 (no exponent sign): it must still arrive as a float
    assert c.dec.K_P == [2.5e4, 2.5e4, 2.5e4] and all(type(x) is float for x in c.dec.K_P)
    assert p.ch5.vga.control.switching.T_dw == 2.0
    assert p.ch5.comau.sim.dt == 5e-5
    with pytest.raises(Exception):  # frozen
        p.ch5.comau.control.mu = 1.0
    assert issubclass(ConfigError, ValueError)


def test_unknown_top_level_key(base):
    d = copy.deepcopy(base)
    d["figures_directory"] = "figs"
    items = _items(_error(d))
    assert "unknown" in items["figures_directory"]


def test_unknown_deep_key_names_full_path(base):
    d = copy.deepcopy(base)
    dec = d["ch5"]["comau"]["control"]["dec"]
    dec["KP"] = dec.pop("K_P")
    msg = _error(d)
    items = _items(msg)
    assert "unknown" in items["ch5.comau.control.dec.KP"]
    assert "required" in items["ch5.comau.control.dec.K_P"].lower()  # and the real key is missing


def test_negative_gain_names_list_index(base):
    items = _items(_error(_set(base, "ch5.comau.control.dec.K_P.1", -1.0)))
    assert list(items) == ["ch5.comau.control.dec.K_P.1"]
    assert "greater than 0" in items["ch5.comau.control.dec.K_P.1"]
    assert "-1.0" in items["ch5.comau.control.dec.K_P.1"]


@pytest.mark.parametrize("path,value", [
    ("ch5.vga.control.switching.T_dw", 0.0),
    ("ch5.vga.sim.dt", 0.0),
    ("ch5.comau.sim.dt", -5e-5),
    ("ch5.comau.control.mu", 0.0),
    ("ch5.vga.control.mu", -0.05),
])
def test_non_positive_values_name_their_path(base, path, value):
    items = _items(_error(_set(base, path, value)))
    assert list(items) == [path]
    assert "greater than 0" in items[path]


@pytest.mark.parametrize("qd_c", [50.0, 60.0, 121.0])
def test_tvp_cruise_velocity_outside_bound_2_27(base, qd_c):
    """Fig 2.11's TVP: 60 deg in 1 s, so (2.27) asks 60 < |qd_c| <= 120 deg/s."""
    items = _items(_error(_set(base, "ch2.tvp.qd_c_deg", qd_c)))
    text = items["ch2.tvp"]
    assert "(2.27)" in text and "60 < |qd_c| <= 120" in text and f"qd_c_deg={qd_c}" in text
    parse_params(_set(base, "ch2.tvp.qd_c_deg", 120.0))  # the closed end of the interval is fine


def test_wrong_type_string_for_float(base):
    items = _items(_error(_set(base, "ch5.comau.control.mu", "fast")))
    assert "valid number" in items["ch5.comau.control.mu"] and "'fast'" in items["ch5.comau.control.mu"]


def test_all_errors_reported_together(base):
    d = base
    bad = {
        "ch5.comau.control.dec.K_P.1": -1.0,
        "ch5.vga.control.switching.T_dw": 0.0,
        "ch5.vga.sim.dt": -1.0,
        "ch5.comau.control.mu": "fast",
        "ch5.comau.cruise_factor": 2.5,
    }
    for path, value in bad.items():
        d = _set(d, path, value)
    d = copy.deepcopy(d)
    d["ch5"]["comau"]["robot"]["gamma_13"] = 1.0
    msg = _error(d)
    items = _items(msg)
    assert set(items) == set(bad) | {"ch5.comau.robot.gamma_13"}
    assert msg.splitlines()[0] == "params.yaml: invalid parameters"


def test_non_mapping_and_empty_documents(base):
    with pytest.raises(ConfigError, match="mapping"):
        parse_params([1, 2, 3])
    assert "ch5" in _items(_error({}))  # the required section is named


def test_missing_file_names_path(tmp_path):
    missing = tmp_path / "nope" / "params.yaml"
    with pytest.raises(ConfigError) as exc:
        load_params(missing)
    assert str(missing) in str(exc.value) and "not found" in str(exc.value)


def test_invalid_yaml_names_path(tmp_path):
    bad = tmp_path / "params.yaml"
    bad.write_text("ch5:\n  vga: [1, 2\n  comau: {\n")
    with pytest.raises(ConfigError) as exc:
        load_params(bad)
    assert str(bad) in str(exc.value) and "not valid YAML" in str(exc.value)


def test_file_errors_carry_the_file_name(tmp_path, base):
    f = tmp_path / "my_params.yaml"
    f.write_text(yaml.safe_dump(_set(base, "ch5.vga.sim.dt", 0.0)))
    with pytest.raises(ConfigError) as exc:
        load_params(f)
    assert str(exc.value).startswith(f"{f}: invalid parameters")
    assert "ch5.vga.sim.dt" in _items(str(exc.value))


def test_ch12_reference_rate_must_match_the_control_step(base):
    bad = copy.deepcopy(base)
    bad["ch12"]["operator"]["rate_hz"] = 10.0
    with pytest.raises(ConfigError, match="rate_hz=10.0 must be 1 / env.control_dt"):
        parse_params(bad)
    bad = copy.deepcopy(base)
    bad["ch12"]["env"]["n_steps"] = 100
    with pytest.raises(ConfigError, match="leaves no motion"):
        parse_params(bad)
