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


# ---------------------------------------------------------------------------------------------
# Non-finite values and step counts (issue 17): every number is finite, a duration over a step
# stays within MAX_STEPS, and each offending key is named, all together.
NON_FINITE = {
    "ch2.cubic.q_f_deg": float("nan"),
    "ch5.smc.x0.0": float("nan"),
    "ch5.vga.reference_rad": float("nan"),
    "ch5.comau.examples.ex1.q_goal_deg.1": float("nan"),
    "ch5.comau.robot.gamma.3": float("nan"),  # its g <= 0 check alone lets NaN through
    "ch12.scene.table_centre.0": float("nan"),
    "ch5.comau.sim.t_end": float("inf"),
    "ch9.env.control_dt": float("inf"),  # was a bare OverflowError (int of inf)
    "ch6.episode.t_final": float("inf"),
    "ch9.naf.learning_rate": float("-inf"),
}


def test_non_finite_values_are_refused_all_together_by_key(base):
    data = base
    for path, value in NON_FINITE.items():
        data = _set(data, path, value)
    items = _items(_error(data))
    for path in NON_FINITE:
        assert path in items, (path, items)
        assert "finite number" in items[path]


def test_non_finite_values_in_yaml_spelling(tmp_path, base):
    text = PARAMS.read_text().replace("control_dt: 0.05", "control_dt: .inf", 1)
    assert text != PARAMS.read_text()
    (tmp_path / "params.yaml").write_text(text)
    with pytest.raises(ConfigError, match=r"ch\d+\.env\.control_dt: Input should be a finite number \(got inf\)"):
        load_params(tmp_path / "params.yaml")


@pytest.mark.parametrize("path, value, names", [
    ("ch5.smc.t_end", 1e9, "ch5.smc: .*t_end / dt"),
    ("ch5.comau.sim.t_end", 1e4, "ch5.comau.sim: .*t_end / dt"),
    ("ch9.env.physics_dt", 1e-9, "ch9.env: .*n_steps \\* control_dt / physics_dt"),
    ("ch6.episode.decision_dt", 1e-7, "ch6.episode: .*t_final / decision_dt"),
])
def test_step_counts_beyond_the_cap_name_their_keys(base, path, value, names):
    msg = _error(_set(base, path, value))
    assert re.search(names + r".*more than the 10,000,000", msg), msg


def test_the_repository_params_parse_unchanged_by_the_finite_rule(base):
    from selfconf.config import MAX_STEPS, step_count

    p = parse_params(base)
    assert step_count(p.ch5.smc.t_end, p.ch5.smc.dt, "t_end", "dt") == round(p.ch5.smc.t_end / p.ch5.smc.dt)
    assert step_count(MAX_STEPS * 1.0, 1.0, "a", "b") == MAX_STEPS
    with pytest.raises(ValueError, match="a / b"):
        step_count(MAX_STEPS + 1.0, 1.0, "a", "b")


@pytest.mark.parametrize("names", [["a", "b"], ["a", "b", "c", "d", "e", "a"], ["a", "b", "c", "d", "e", " "]])
def test_real_joint_names_are_six_distinct_names(base, names):
    items = _items(_error(_set(base, "ch13.replay.real_joint_names", names)))
    assert "6 distinct names" in items["ch13.replay"], items


# ---------------------------------------------------------------------------------------------
# One source for every value: params.yaml holds them all, the schema none (issue "one home").
#: The only fields that may be left out: keys that apply to some task motions only (None elsewhere).
OPTIONAL_NONE = {"TaskCfg.target_speed", "TaskCfg.obstacle_area", "TaskCfg.obstacle_area_x", "TaskCfg.obstacle_height"}


def _models():
    import inspect

    import selfconf.config as config

    return [c for _, c in inspect.getmembers(config, inspect.isclass)
            if issubclass(c, config.Strict) and c is not config.Strict and c.__module__ == config.__name__]


def test_the_schema_holds_no_values():
    """No field of a config model has a code default (a value lives in params.yaml only)."""
    held = {f"{m.__name__}.{name}": f.default for m in _models() for name, f in m.model_fields.items()
            if not f.is_required() and f"{m.__name__}.{name}" not in OPTIONAL_NONE}
    assert not held, f"fields with a code default: {held}"
    for name in OPTIONAL_NONE:
        model, field = name.split(".")
        assert next(m for m in _models() if m.__name__ == model).model_fields[field].default is None


def test_every_key_is_written_in_params_yaml(base):
    """Leaving any key out of params.yaml is an error that names it (every leaf of every section;
    the ablation's variants are free mappings of ch9 keys)."""
    leaves = []

    def walk(node, path):
        for k, v in node.items():
            key = f"{path}.{k}" if path else k
            if isinstance(v, dict) and v and key != "ch9_ablation.variants":
                walk(v, key)
            else:
                leaves.append(key)

    walk(base, "")
    assert len(leaves) > 350
    for leaf in leaves:
        data = copy.deepcopy(base)
        node, keys = data, leaf.split(".")
        for k in keys[:-1]:
            node = node[k]
        del node[keys[-1]]
        items = _items(_error(data))
        in_a_case = len(keys) >= 3 and keys[-3] == "cases"
        if in_a_case and f"TaskCfg.{keys[-1]}" in OPTIONAL_NONE:  # needed by this case's motion: the case says so
            assert f"{keys[-1]} is needed by" in items.get(".".join(keys[:-1]), ""), (leaf, items)
        else:
            assert items.get(leaf) == "Field required", (leaf, items)


def test_task_keys_apply_to_their_motions_only(base):
    items = _items(_error(_set(base, "ch9.cases.case1.target_speed", 0.15)))
    assert "applies only to conveyor" in items["ch9.cases.case1"], items
    case7 = {k: v for k, v in base["ch10"]["cases"]["case7"].items() if k != "obstacle_height"}
    items = _items(_error(_set(base, "ch10.cases.case7", case7)))
    assert "obstacle_height is needed by" in items["ch10.cases.case7"], items


def test_ch12_naf_is_ch9_naf_with_its_own_buffer(base):
    p = parse_params(base)
    assert p.ch12.naf == p.ch9.naf.model_copy(update={"buffer_size": p.ch12.naf.buffer_size})
    assert p.ch12.naf.buffer_size != p.ch9.naf.buffer_size


def test_ch13_naf_and_scene_are_written_in_params_yaml(base):
    """Chapter 13 trains with Chapter 9's NAF (an alias in params.yaml) in Chapter 9's scene with the
    VT6's lengths; the scaled obstacle area replaces only the keys its case's motion uses."""
    from selfconf.robots import epson_vt6

    p = parse_params(base)
    assert p.ch13.naf == p.ch9.naf
    scene = epson_vt6.scaled_scene(p.ch9.scene, p.ch13.scene)
    assert scene.obstacle_motion == p.ch9.scene.obstacle_motion and scene.path_z == p.ch13.scene.path_z
    epson_vt6.check_scene(scene)  # within the VT6's reach, target where Sec 9.4 puts it
    task = epson_vt6.scaled_task(p.ch10.cases[p.ch13.case], p.ch13.area)
    assert task.obstacle_area == p.ch13.area.obstacle_area and task.obstacle_height is None


def test_a_two_obstacle_scenario_needs_a_case_with_an_obstacle_area(base):
    """Checked when params.yaml is read, before any stage builds the scene (Case 5: conveyor target,
    obstacle on its Chapter 9 path, no area for the box)."""
    msg = _error(_set(base, "ch11.scenarios.C.case", "case5"))
    assert "ch11.scenarios.C: a two-obstacle scene needs a case whose obstacle moves in an obstacle_area" in msg, msg
    assert "ch10.cases.case5 has obstacle 'random', target 'conveyor'" in msg, msg
