"""Chapter 12 claim verdicts and Tables 12.2-12.3, computed from ``metrics/ch12.json``.

``ch12.json`` (written by ``pipeline/ch12_summary.py``): ``train.final_reward`` (mean reward of the
last training episodes, over seeds), ``test`` (R_n, R_n_first, R̂_n over the 500 test trajectories;
collision steps), ``table_12_3.set1`` / ``set2`` (per controller ``R_n`` / ``Rhat_n`` as
``{mean, std, n}``, collision steps) with ``table_12_2`` = Set 1. C12.time reads the benchmark
``benchmarks/results/mpc_time.json`` (timings are never hashed).
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

from selfconf.report.claims import ClaimResult, Metrics, MissingMetrics, checks_result, claim, fmt, rel_diff
from selfconf.report.markdown import compare, table

TIME_RESULTS = Path("benchmarks/results/mpc_time.json")
#: C12.train and C12.test: "about" a thesis value read as within this relative difference of it (ours).
TOL = 0.5
#: C12.3: "about twice" read as a Set 2 / Set 1 ratio in this range.
TWICE = (1.5, 2.5)
#: C12.time: "drastically faster" read as at least this ratio MPC / DRL per step.
DRASTIC = 10.0


def _ch12(metrics: Metrics) -> dict:
    return metrics.get("ch12")


@claim("C12.train")
def c12_train(metrics: Metrics, spec: dict) -> ClaimResult:
    """Mean reward of the last training episodes within 50% of -1e4."""
    t = _ch12(metrics)["train"]
    r = t["final_reward"]["mean"]
    d = rel_diff(r, -1e4)
    ok = abs(d) <= TOL
    shown = (f"{fmt(r)} (mean of the last {t['final_episodes']} of {t['episodes']} episodes; "
             f"{fmt(t['final_collisions']['mean'])} collision steps per episode)")
    return ClaimResult(shown, "reproduced" if ok else "not reproduced",
                       f"{100 * d:+.0f}% from -1e4: {'within' if ok else 'outside'} {100 * TOL:.0f}%")


@claim("C12.test")
def c12_test(metrics: Metrics, spec: dict) -> ClaimResult:
    """R_n over 800 steps and over the first 18 s within 50% of the thesis' means; no collision."""
    t = _ch12(metrics)["test"]
    rn, rf = t["R_n"]["mean"], t["R_n_first"]["mean"]
    stds = [v["R_n"]["std"] for v in t["per_seed"].values()]
    checks = [(f"R_n {fmt(rn)} vs -1.69e4 ({100 * rel_diff(rn, -1.69e4):+.0f}%)", abs(rel_diff(rn, -1.69e4)) <= TOL),
              (f"first 18 s {fmt(rf)} vs -8.26e3 ({100 * rel_diff(rf, -8.26e3):+.0f}%)", abs(rel_diff(rf, -8.26e3)) <= TOL),
              (f"{t['collision_steps']} collision steps", t["collision_steps"] == 0)]
    shown = (f"R_n {fmt(rn)} (std {', '.join(fmt(s) for s in stds)}); first {t['first_steps']} steps {fmt(rf)}; "
             f"{t['n']} trajectories, {t['collision_steps']} collision steps; RMS(d_t) {fmt(t['rms_dt']['mean'])} m")
    return checks_result(checks, shown)


def _set(metrics: Metrics, name: str) -> dict:
    return _ch12(metrics)["table_12_3"][name]


def _drl_beats_mpc(s: dict, label: str) -> list[tuple[str, bool]]:
    return [(f"{label} DRL {k} {fmt(s['drl'][k]['mean'])} > MPC {fmt(s['mpc'][k]['mean'])}",
             s["drl"][k]["mean"] > s["mpc"][k]["mean"]) for k in ("R_n", "Rhat_n")]


@claim("C12.2")
def c12_2(metrics: Metrics, spec: dict) -> ClaimResult:
    """DRL above MPC on R_n and R̂_n over the 25 experiments; no collision for either."""
    s = _ch12(metrics)["table_12_2"]
    checks = _drl_beats_mpc(s, "") + [(f"{c.upper()} {s[c]['collision_steps']} collision steps", s[c]["collision_steps"] == 0)
                                      for c in ("drl", "mpc")]
    gain = {k: 100 * rel_diff(s["drl"][k]["mean"], s["mpc"][k]["mean"]) for k in ("R_n", "Rhat_n")}
    shown = (f"DRL R_n {fmt(s['drl']['R_n']['mean'])}, MPC {fmt(s['mpc']['R_n']['mean'])} ({gain['R_n']:+.1f}%); "
             f"DRL R̂_n {fmt(s['drl']['Rhat_n']['mean'])}, MPC {fmt(s['mpc']['Rhat_n']['mean'])} ({gain['Rhat_n']:+.1f}%); "
             f"{s['runs']} runs; RMS(d_t) DRL {fmt(s['drl']['rms_dt']['mean'])} m, MPC {fmt(s['mpc']['rms_dt']['mean'])} m")
    values = {c: {k: s[c][k.removesuffix("_std")]["std" if k.endswith("_std") else "mean"]
                  for k in ("R_n", "R_n_std", "Rhat_n", "Rhat_n_std")} for c in ("drl", "mpc")}
    return replace(checks_result([(n.strip(), ok) for n, ok in checks], shown), values=values)


@claim("C12.3")
def c12_3(metrics: Metrics, spec: dict) -> ClaimResult:
    """Set 2 / Set 1 cost ratio in [1.5, 2.5] per controller and index; DRL above MPC in both sets."""
    s1, s2 = _set(metrics, "set1"), _set(metrics, "set2")
    lo, hi = TWICE
    checks, shown = [], []
    for c in ("drl", "mpc"):
        for k in ("R_n", "Rhat_n"):
            ratio = s2[c][k]["mean"] / s1[c][k]["mean"]
            checks.append((f"{c.upper()} {k} Set 2 / Set 1 = {ratio:.2f}", lo <= ratio <= hi))
    checks += _drl_beats_mpc(s1, "Set 1") + _drl_beats_mpc(s2, "Set 2")
    for name, s in (("Set 1", s1), ("Set 2", s2)):
        shown.append(f"{name}: DRL {fmt(s['drl']['R_n']['mean'])} / {fmt(s['drl']['Rhat_n']['mean'])}, "
                     f"MPC {fmt(s['mpc']['R_n']['mean'])} / {fmt(s['mpc']['Rhat_n']['mean'])} (R_n / R̂_n)")
    values = {name: {c: {k: s[c][k]["mean"] for k in ("R_n", "Rhat_n")} for c in ("drl", "mpc")}
              for name, s in (("set1", s1), ("set2", s2))}
    return replace(checks_result(checks, "; ".join(shown)), values=values)


@claim("C12.time")
def c12_time(metrics: Metrics, spec: dict) -> ClaimResult:
    """From the benchmark (``bench_mpc.py``): the MPC's solve per step over one policy forward pass."""
    path = metrics.root.parent / TIME_RESULTS
    if not path.exists():
        raise MissingMetrics(str(TIME_RESULTS.with_suffix("")))
    res = json.loads(path.read_text())
    ratio = float(res["ratio_qpoases"])
    shown = (f"MPC {1e3 * res['mpc_qpoases_s']:.2f} ms (qpOASES), {1e3 * res['mpc_osqp_s']:.2f} ms (OSQP) per step; "
             f"DRL {1e3 * res['drl_forward_s']:.3f} ms; ratio {ratio:.0f}")
    ok = ratio >= DRASTIC
    return ClaimResult(shown, "reproduced" if ok else "not reproduced",
                       f"ratio {'>=' if ok else '<'} {DRASTIC:g} (median over {res['steps']} steps, one core)")


def _cell(thesis: float, got: dict) -> str:

    return compare(thesis, got["mean"])


def table_12_2(thesis: dict, ch12: dict) -> list[str]:
    """Table 12.2: mean and std of R_n and R̂_n over the 25 experiments, per controller."""

    s = ch12["table_12_2"]
    rows = []
    for c in ("drl", "mpc"):
        t, g = thesis[c], s[c]
        rows.append([c.upper(), _cell(t["R_n"], g["R_n"]), compare(t["R_n_std"], g["R_n"]["std"]),
                     _cell(t["Rhat_n"], g["Rhat_n"]), compare(t["Rhat_n_std"], g["Rhat_n"]["std"]),
                     str(g["collision_steps"])])
    header = ["controller", "R_n mean", "R_n std", "R̂_n mean", "R̂_n std", "collision steps"]
    return table(header, rows) + ["", f"{s['runs']} runs of 40 s in simulation (Set 1: DRL live, MPC on the "
                                      f"recorded reference); {s['mpc_qp_failures']} MPC QP failures."]


def table_12_3(thesis: dict, ch12: dict) -> list[str]:
    """Table 12.3: mean R_n and R̂_n per set and controller."""

    rows = []
    for name, label in (("set1", "Set 1"), ("set2", "Set 2")):
        s = ch12["table_12_3"][name]
        for c in ("drl", "mpc"):
            mode = "real-time" if s["live"] == c else "recorded"
            rows.append([label, f"{c.upper()} {mode}", _cell(thesis[name][c]["R_n"], s[c]["R_n"]),
                         _cell(thesis[name][c]["Rhat_n"], s[c]["Rhat_n"])])
    return table(["set", "controller", "R_n", "R̂_n"], rows) + [
        "", "Means over the runs of each set (Set 2: the faster reference, `ch12.operator.fast_factor`)."]
