"""Chapter 11: SBL planning (OMPL), its time law, Algorithm 3's switching and the protocol's episodes."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from conftest import repo_params, with_
from selfconf.chapters.ch11 import protocol
from selfconf.chapters.ch11 import study
from selfconf.config import load_params
from selfconf.planning import hybrid, sbl
from selfconf.planning.kinematics import KinematicModel
from selfconf.robots import comau_smart3 as robot

P = repo_params()

P = load_params()
XML = robot.build_mjcf(P.ch9.scene, P.ch9.env)
CFG = P.ch11.planner
VMAX = robot.velocity_limits()


@pytest.fixture(scope="module")
def obstacle_model():
    m = KinematicModel(XML, [robot.OBSTACLE_GEOM])
    m.place(robot.OBSTACLE_BODY, [0.75, 0.0, 1.05])
    return m


def test_ik_reaches_line_points_within_limits():
    m = KinematicModel(XML)
    rng = np.random.default_rng(3)
    for target in protocol.targets(P)[::37]:
        q0 = rng.uniform(m.q_lo, m.q_hi)
        q, err = m.ik(target, q0, CFG.ik_tolerance, CFG.ik_iterations, CFG.ik_damping)
        assert err <= CFG.ik_tolerance
        assert np.all(q >= m.q_lo) and np.all(q <= m.q_hi)
        np.testing.assert_allclose(m.fk(q), target, atol=CFG.ik_tolerance)


def test_sbl_path_is_collision_free_in_its_planning_model(obstacle_model):
    """A path through the obstacle's region: SBL with the obstacle in the model goes around it."""
    m = obstacle_model
    start = np.array([-1.2, 0.6, -0.9, 0.0, 0.3, 0.0])
    goal = np.array([1.2, 0.6, -0.9, 0.0, 0.3, 0.0])
    assert m.valid(start) and m.valid(goal)
    assert not study.path_clear(m, np.stack([start, goal]))  # the straight line crosses the sphere
    res = sbl.plan(m, start, goal, CFG, seed=11)
    assert res.solved and res.checks > 0
    np.testing.assert_allclose(res.path[0], start)
    np.testing.assert_allclose(res.path[-1], goal)
    assert study.path_clear(m, res.path, step=0.005)


def test_sbl_without_obstacles_and_seeded_repeatability(obstacle_model):
    free = KinematicModel(XML)
    start, goal = np.zeros(6), np.array([0.5, 0.3, -0.4, 0.2, 0.1, 0.0])
    a = sbl.plan(free, start, goal, CFG, seed=5)
    assert a.solved and a.checks == 0  # no obstacle: nothing to check inside the joint box
    b1 = sbl.plan(obstacle_model, [-1.2, 0.6, -0.9, 0, 0.3, 0], [1.2, 0.6, -0.9, 0, 0.3, 0], CFG, seed=7)
    sbl.plan(obstacle_model, [-1.0, 0.6, -0.9, 0, 0.3, 0], [1.1, 0.6, -0.9, 0, 0.3, 0], CFG, seed=8)
    b2 = sbl.plan(obstacle_model, [-1.2, 0.6, -0.9, 0, 0.3, 0], [1.2, 0.6, -0.9, 0, 0.3, 0], CFG, seed=7)
    np.testing.assert_array_equal(b1.path, b2.path)  # a query depends on its seed only


def test_sbl_rejects_bad_configurations():
    with pytest.raises(ValueError, match="start configuration"):
        sbl.plan(KinematicModel(XML), np.full(6, np.nan), np.zeros(6), CFG, seed=1)


def test_planning_interpreter_exits_cleanly():
    """ompl 1.7.0 crashes at exit when its stray libompl.so copies are loaded (architecture.md)."""
    assert sbl.stray_libraries() == [], "run `make venv`: it removes ompl's stray libompl.so* copies"
    code = ("import mujoco, torch, numpy as np\n"
            "from selfconf.config import load_params\n"
            "from selfconf.planning import sbl\nfrom selfconf.planning.kinematics import KinematicModel\n"
            "from selfconf.robots import comau_smart3 as r\np = load_params()\n"
            "m = KinematicModel(r.build_mjcf(p.ch9.scene, p.ch9.env))\n"
            "assert sbl.plan(m, np.zeros(6), np.full(6, 0.3), p.ch11.planner, 3).solved\nprint('planned')\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    assert "planned" in out.stdout


def test_time_law_respects_limits_and_ends_at_the_goal():
    path = np.array([np.zeros(6), [0.8, -0.4, 0.6, 1.0, -0.5, 0.2], [0.2, 0.1, -0.3, 0.0, 0.4, -0.2]])
    traj = sbl.joint_trajectory(path, VMAX, CFG, v0=0.3 * VMAX)
    v_lim = CFG.speed_scale * VMAX
    ts = np.linspace(0.0, traj.duration, 2001)
    qs = np.array([traj.at(t)[0] for t in ts])
    vs = np.array([traj.at(t)[1] for t in ts])
    assert np.all(np.abs(vs) <= v_lim * (1 + 1e-9) + 1e-12)
    acc = np.diff(vs, axis=0) / np.diff(ts)[:, None]
    assert np.all(np.abs(acc) <= CFG.accel_per_s * v_lim * 1.01 + 1e-6)
    np.testing.assert_allclose(qs[0], path[0], atol=1e-12)
    np.testing.assert_allclose(traj.at(traj.duration + 1.0)[0], path[-1])
    np.testing.assert_allclose(vs[0], np.minimum(0.3 * VMAX, v_lim), atol=1e-9)  # starts at the arm's speed
    # it stops at the intermediate waypoint (point to point, as Reflexxes Type II)
    k = int(np.argmin(np.linalg.norm(qs - path[1], axis=1)))
    assert np.linalg.norm(qs[k] - path[1]) < 1e-2 and np.max(np.abs(vs[k])) < 0.05


def test_switch_logic_follows_the_metric_with_hold_off():
    logic = hybrid.SwitchLogic(epsilon=0.16, hold_steps=3)
    metric = [0.5, 0.1, 0.1, 0.5, 0.5, 0.5, 0.5, 0.1, 0.5, 0.5, 0.5, 0.5]
    modes = [logic.update(m)[0] for m in metric]
    # the first step takes the metric's mode; a switch needs hold_steps steps in the current mode:
    # the dip at steps 1-2 comes too early, the one at step 7 switches, and the return waits to step 10
    want = [hybrid.PLAN] * 7 + [hybrid.DRL] * 3 + [hybrid.PLAN] * 2
    assert modes == want
    assert logic.switches == 2
    # with no hold-off the mode is the metric's
    free = hybrid.SwitchLogic(epsilon=0.16, hold_steps=1)
    assert [free.update(m)[0] for m in metric] == [hybrid.DRL if m < 0.16 else hybrid.PLAN for m in metric]


def test_switches_never_closer_than_hold_steps():
    rng = np.random.default_rng(0)
    for hold in (1, 2, 5):
        logic = hybrid.SwitchLogic(0.16, hold)
        modes = np.array([logic.update(m)[0] for m in rng.uniform(0.0, 0.3, 400)])
        change = np.flatnonzero(np.diff(modes)) + 1
        assert np.all(np.diff(change) >= hold)


def test_hybrid_controller_plans_on_entering_and_holds_the_goal():
    model = KinematicModel(XML)
    ctrl = hybrid.HybridController(model, CFG, VMAX, VMAX, 0.05, hybrid.SwitchLogic(0.16, 2))
    ctrl.reset(1)
    target = protocol.targets(P)[250]
    q, drl = np.zeros(6), np.full(6, 0.123)
    for k in range(200):  # ideal joint tracking: q follows the commanded velocity
        a, mode = ctrl.act(q, np.zeros(6), 1.0, target, drl)
        assert mode == hybrid.PLAN and np.all(np.abs(a) <= VMAX)
        q = q + 0.05 * a
    assert ctrl.plans == 1
    assert np.linalg.norm(model.fk(q) - target) < 2 * CFG.ik_tolerance
    a, mode = ctrl.act(q, np.zeros(6), 0.05, target, drl)  # obstacle close: DRL drives, u_t passes through
    a, mode = ctrl.act(q, np.zeros(6), 0.05, target, drl)
    assert mode == hybrid.DRL and np.array_equal(a, drl)
    for _ in range(3):
        ctrl.act(q, np.zeros(6), 1.0, target, drl)
    assert ctrl.plans == 2  # replanned on returning to the planner


def test_hybrid_controller_keeps_to_the_action_bound():
    model = KinematicModel(XML)
    bound = np.full(6, 0.3)  # below 25% of every speed limit but j2's
    ctrl = hybrid.HybridController(model, CFG, VMAX, bound, 0.05, hybrid.SwitchLogic(0.16, 2))
    ctrl.reset(1)
    target = protocol.targets(P)[250]
    q, peak = np.zeros(6), np.zeros(6)
    for _ in range(400):
        a, _ = ctrl.act(q, np.zeros(6), 1.0, target, np.zeros(6))
        assert np.all(np.abs(a) <= bound)
        peak = np.maximum(peak, np.abs(a))
        q = q + 0.05 * a
    assert np.linalg.norm(model.fk(q) - target) < 2 * CFG.ik_tolerance  # slower, still there
    assert peak.max() > 0.2  # the bound is what the time law ran at, not a clip of a faster one


def test_protocol_targets_span_the_line():
    pts = protocol.targets(P)
    nx, ny = P.ch11.protocol.grid
    s = P.ch9.scene
    assert pts.shape == (nx * ny, 3) == (500, 3)
    assert np.all(np.abs(pts[:, 0] - s.line_x) < s.line_depth / 2)
    assert np.all(np.abs(pts[:, 1]) < s.line_width / 2)
    assert np.allclose(pts[:, 2], s.line_height)
    assert len({protocol.episode_seed(1, r, k) for r in range(30) for k in range(500)}) == 15000


def test_run_episodes_indices_and_determinism():
    pts = protocol.targets(P)[:3]
    seeds = [protocol.episode_seed(7, 0, k) for k in range(3)]
    zero = lambda obs: np.zeros((len(obs), 6))  # noqa: E731
    short = P.model_copy(update={"ch9": P.ch9.model_copy(update={"env": P.ch9.env.model_copy(update={"n_steps": 60})})})
    a = protocol.run_episodes(short, "A", "hybrid", zero, seeds, pts, n_steps=60, trace=True)
    b = protocol.run_episodes(short, "A", "hybrid", zero, seeds, pts, n_steps=60)
    for k in protocol.RESULT_KEYS:
        np.testing.assert_array_equal(a[k], b[k])
    # (11.1) and (11.2) from the traces
    np.testing.assert_allclose(a["i_f"], 100 * np.mean(a["d_obstacle"] <= 0, axis=1))
    np.testing.assert_allclose(a["i_t"], np.sqrt(np.mean(a["d_target"] ** 2, axis=1)))
    np.testing.assert_allclose(a["p_target"][:, 0], pts)  # the grid targets replace the scenes' own
    np.testing.assert_allclose(a["drl_share"], np.mean(a["mode"] == hybrid.DRL, axis=1))
    assert np.all(a["plans"] >= 1)
    e = protocol.run_episodes(short, "A", "e2e", zero, seeds, pts, n_steps=60)
    assert np.all(e["drl_share"] == 1.0) and np.all(e["plans"] == 0)
    with pytest.raises(ValueError, match="strategy"):
        protocol.run_episodes(short, "A", "mpc", zero, seeds, pts)


def test_planner_config_rejects_bad_values():
    with pytest.raises(ValueError):
        with_(P.ch11.planner, speed_scale=1.5)


def _protocol_params(tmp_path, n_reps: int, shards) -> object:
    """P on a 1 x 2 grid of 30-step episodes, data_dir in tmp_path with the shipped scenario-A policy."""
    import shutil

    from selfconf.chapters.ch11.scenarios import run_paths
    from selfconf.rl.training import WEIGHTS

    short = P.model_copy(update={
        "data_dir": str(tmp_path),
        "ch9": P.ch9.model_copy(update={"env": P.ch9.env.model_copy(update={"n_steps": 30})}),
        "ch11": P.ch11.model_copy(update={"protocol": P.ch11.protocol.model_copy(
            update={"grid": (1, 2), "n_reps": n_reps, "batch": 2, "shards": tuple(shards)})})})
    src, dst = run_paths(P, "A").train / WEIGHTS, run_paths(short, "A").train / WEIGHTS
    if not dst.exists():
        dst.parent.mkdir(parents=True)
        shutil.copy(src, dst)
    return short


def test_protocol_shards_stack_to_the_unsharded_results(tmp_path):
    whole = _protocol_params(tmp_path / "whole", 3, [0])
    protocol.evaluate(whole, "A", "hybrid", 0, progress=False)
    ref = protocol.load_results(whole, "A", "hybrid")
    split = _protocol_params(tmp_path / "split", 3, [0, 1])
    assert [list(protocol.shard_reps(split, k)) for k in (0, 1)] == [[0], [1, 2]]
    for shard in (1, 0):  # any order, any worker
        protocol.evaluate(split, "A", "hybrid", shard, progress=False)
    got = protocol.load_results(split, "A", "hybrid")
    assert ref.keys() == got.keys() and ref["i_t"].shape == (3, 2)
    for k in ref:
        np.testing.assert_array_equal(got[k], ref[k], err_msg=k)
    assert not any((tmp_path / "split" / "ch11" / ".resume" / "A_hybrid").iterdir())  # resume files gone


def test_protocol_shards_cover_every_repetition_once_and_errors_name_the_member(tmp_path):
    p = _protocol_params(tmp_path, 30, range(4))
    blocks = [list(protocol.shard_reps(p, k)) for k in range(4)]
    assert sum(blocks, []) == list(range(30)) and [len(b) for b in blocks] == [7, 8, 7, 8]
    with pytest.raises(ValueError, match="not one of ch11.protocol.shards"):
        protocol.shard_reps(p, 4)
    with pytest.raises(FileNotFoundError, match=r"ch11_eval@A-e2e-0"):
        protocol.load_results(p, "A", "e2e")
    with pytest.raises(ValueError, match="0, 1, ..., S-1"):
        P.ch11.protocol.model_validate({**P.ch11.protocol.model_dump(), "shards": [1, 2]})
    with pytest.raises(ValueError, match="at most one shard per repetition"):
        P.ch11.protocol.model_validate({**P.ch11.protocol.model_dump(), "n_reps": 2, "shards": [0, 1, 2]})


def test_start_probe_pairs_both_starts_on_the_protocols_scenes(tmp_path):
    """The start probe (D11.4): every target_every-th grid target, repetition 0's scenes, the
    random start exactly the protocol's own episodes, the home start the same scenes from home."""
    from selfconf.chapters.ch11.summary import start_metrics

    p = _protocol_params(tmp_path, 1, [0])
    p = p.model_copy(update={"ch11": p.ch11.model_copy(update={"start_probe": with_(p.ch11.start_probe, target_every=1)})})
    res = protocol.start_probe(p, "A", progress=False)
    protocol.evaluate(p, "A", "e2e", 0, progress=False)
    ref = protocol.load_results(p, "A", "e2e")
    assert list(res["targets"]) == [0, 1]
    for k in protocol.RESULT_KEYS:  # the random start is the protocol's repetition 0, same batches
        np.testing.assert_array_equal(res[f"random_{k}"], ref[k][0], err_msg=k)
    assert not np.array_equal(res["home_i_t"], res["random_i_t"])
    m = start_metrics(res)
    assert m["targets"] == 2 and m["diff"]["i_t"]["mean"] == pytest.approx(np.mean(res["home_i_t"] - res["random_i_t"]))
