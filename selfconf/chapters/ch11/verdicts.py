"""Chapter 11 claim verdicts and the indices table, computed from ``metrics/ch11.json``.

``ch11.json`` (written by ``pipeline/ch11_summary.py``): ``scenarios.<A|B|C>.<e2e|hybrid>`` (means of
i_f in %, i_t in m, jitter in m, ...) and ``.diff`` (hybrid - e2e per target: mean and 95% CI);
``weld`` and ``apf`` (the single-episode studies). C11.plan and C11.apf's timing read the benchmark
``benchmarks/results/ch11_time.json`` (timings are never hashed).

Readings (ours): "improves" = the paired interval of the difference excludes 0 in the improving
direction; "comparable" i_f = the hybrid's within ``COMPARABLE`` x the end-to-end's + ``SLACK_PP``;
"far longer" / "far cheaper" = a ratio of at least ``FAR``.
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

from selfconf.report.claims import ClaimResult, Metrics, MissingMetrics, checks_result, claim, fmt
from selfconf.report.markdown import compare, table

TIME_RESULTS = Path("benchmarks/results/ch11_time.json")
COMPARABLE = 1.5
SLACK_PP = 0.1
FAR = 10.0
#: The claims' thesis-improving order on i_f: Case A lower, B and C comparable (Sec 11.4.2).
IF_ORDER = {"A": "lower", "B": "comparable", "C": "comparable"}


def _ch11(metrics: Metrics) -> dict:
    return metrics.get("ch11")


def _bench(metrics: Metrics) -> dict:
    path = metrics.root.parent / TIME_RESULTS
    if not path.exists():
        raise MissingMetrics(str(TIME_RESULTS.with_suffix("")))
    return json.loads(path.read_text())


def _ci(d: dict, unit: str, digits: int = 3) -> str:
    lo, hi = d["ci95"]
    return f"{d['mean']:+.{digits}f} [{lo:+.{digits}f}, {hi:+.{digits}f}] {unit}"


def scenario_checks(sc: dict, name: str) -> tuple[list[tuple[str, bool]], str]:
    e, h, diff = sc["e2e"], sc["hybrid"], sc["diff"]
    checks = [(f"i_t hybrid < e2e (diff {_ci(diff['i_t'], 'm')})", diff["i_t"]["ci95"][1] < 0)]
    if IF_ORDER[name] == "lower":
        checks.append((f"i_f hybrid < e2e (diff {_ci(diff['i_f'], 'pp', 2)})", diff["i_f"]["ci95"][1] < 0))
    else:
        bound = COMPARABLE * e["i_f"] + SLACK_PP
        checks.append((f"i_f hybrid {h['i_f']:.2f}% within {COMPARABLE:g} x e2e + {SLACK_PP:g} pp ({bound:.2f}%)",
                       h["i_f"] <= bound))
    shown = (f"e2e i_f {e['i_f']:.2f}%, i_t {fmt(e['i_t'])} m; hybrid i_f {h['i_f']:.2f}%, i_t {fmt(h['i_t'])} m "
             f"({e['episodes']} episodes each; DRL drives {100 * h['drl_share']:.0f}% of the hybrid's steps, "
             f"{h['switches']:.1f} switches and {h['plans']:.1f} plans per episode)")
    return checks, shown


def _scenario_claim(name: str):
    def evaluate(metrics: Metrics, spec: dict) -> ClaimResult:
        sc = _ch11(metrics)["scenarios"][name]
        checks, shown = scenario_checks(sc, name)
        values = {s: {"i_f_pct": sc[s]["i_f"], "i_t_m": sc[s]["i_t"]} for s in ("e2e", "hybrid")}
        return replace(checks_result(checks, shown), values=values)

    evaluate.__name__ = f"c11_{name.lower()}"
    evaluate.__doc__ = f"Case {name}: the hybrid's i_t below end-to-end; i_f {IF_ORDER[name]}."
    return claim(f"C11.{name}")(evaluate)


for _name in IF_ORDER:
    _scenario_claim(_name)


@claim("C11.jitter")
def c11_jitter(metrics: Metrics, spec: dict) -> ClaimResult:
    """End-effector spread over the last 2 s of the episodes: hybrid below end-to-end in every case."""
    scs = _ch11(metrics)["scenarios"]
    checks = [(f"Case {n}: spread hybrid - e2e {_ci(s['diff']['jitter'], 'm')}", s["diff"]["jitter"]["ci95"][1] < 0)
              for n, s in scs.items()]
    shown = "; ".join(f"Case {n}: e2e {1e3 * s['e2e']['jitter']:.1f} mm, hybrid {1e3 * s['hybrid']['jitter']:.1f} mm"
                      for n, s in scs.items())
    return checks_result(checks, shown + " (RMS distance of p_e from its mean over the last 2 s)")


@claim("C11.weld")
def c11_weld(metrics: Metrics, spec: dict) -> ClaimResult:
    """Every hybrid welding run reaches every point, with no collision step."""
    w = _ch11(metrics)["weld"]
    h, e = w["hybrid"], w["e2e"]
    checks = [(f"all {w['n_points']} points in {h['all_reached_runs']} / {w['n_runs']} runs",
               h["all_reached_runs"] == w["n_runs"]),
              (f"runs with a collision {h['collision_runs']} / {w['n_runs']}", h["collision_runs"] == 0)]
    shown = (f"hybrid: {h['welds_mean']:.1f} of {w['n_points']} points on average, all reached in "
             f"{h['all_reached_runs']} / {w['n_runs']} runs, {h['collision_steps']} collision steps; end-to-end: "
             f"{e['welds_mean']:.1f} points, {e['collision_steps']} collision steps")
    return checks_result(checks, shown)


@claim("C11.apf")
def c11_apf(metrics: Metrics, spec: dict) -> ClaimResult:
    """APF and DRL both collision-free in the same Case C episodes; APF's compute per step far above DRL's."""
    a = _ch11(metrics)["apf"]
    t = _bench(metrics)["apf"]
    checks = [(f"APF collision-free ({a['apf']['collision_runs']} / {a['n_runs']} runs collide)",
               a["apf"]["collision_runs"] == 0),
              (f"DRL collision-free ({a['drl']['collision_runs']} / {a['n_runs']} runs collide)",
               a["drl"]["collision_runs"] == 0),
              (f"compute ratio APF / DRL {t['ratio_apf_drl']:.1f} >= {FAR:g}", t["ratio_apf_drl"] >= FAR)]
    shown = (f"APF i_f {a['apf']['i_f']:.2f}%, i_t {fmt(a['apf']['i_t'])} m; DRL i_f {a['drl']['i_f']:.2f}%, "
             f"i_t {fmt(a['drl']['i_t'])} m ({a['n_runs']} runs); per control step APF {1e3 * t['apf_step_s']:.3f} ms, "
             f"DRL {1e3 * t['drl_step_s']:.3f} ms (forward pass; {1e3 * t['drl_predict_s']:.3f} ms through SB3's predict)")
    return checks_result(checks, shown)


@claim("C11.plan")
def c11_plan(metrics: Metrics, spec: dict) -> ClaimResult:
    """From the benchmark: mean SBL time with the obstacle over the mean without, at least FAR."""
    b = _bench(metrics)
    ratio = b["ratio_plan"]
    shown = (f"with the obstacle {b['with_mean_s']:.4f} s, without {b['without_mean_s']:.4f} s (mean of "
             f"{len(b['with_s'])}); ratio {ratio:.1f}; solved {sum(b['with_solved'])} / {sum(b['without_solved'])}; "
             f"{sum(b['without_collides'])} paths planned without the obstacle cross it")
    ok = ratio >= FAR
    return ClaimResult(shown, "reproduced" if ok else "not reproduced",
                       f"ratio {'>=' if ok else '<'} {FAR:g} (thesis 0.424 / 0.008 s = 53)")


def ch11_table(ch11: dict, claims: dict) -> list[str]:
    """Per case and strategy: i_f and i_t, thesis / ours, and the hybrid's share of DRL steps."""

    rows = []
    for name, sc in ch11["scenarios"].items():
        thesis = claims.get(f"C11.{name}", {}).get("thesis", {})
        for s in ("e2e", "hybrid"):
            t = thesis.get(s, {})
            g = sc[s]
            rows.append([name, s, compare(t.get("i_f_pct"), g["i_f"], points=True), compare(t.get("i_t_m"), g["i_t"]),
                         f"{1e3 * g['jitter']:.1f}", f"{100 * g['drl_share']:.0f}%", f"{g['plans']:.1f}"])
    p = ch11["protocol"]
    return table(["case", "strategy", "i_f (%)", "i_t (m)", "spread, last 2 s (mm)", "DRL steps", "plans"], rows) + [
        "", f"{p['targets']} targets x {p['n_reps']} repetitions of {p['steps']} steps per case and strategy; "
            f"epsilon {p['epsilon']} m, hold-off {p['hold_steps']} steps; random initial configuration: "
            f"{p['random_init']}.", "", *start_table(ch11.get("start_probe", {}))]


def start_table(probe: dict) -> list[str]:
    """The end-to-end policy from the home pose against the protocol's random start (D11.4)."""
    if not probe:
        return []
    rows = [[name, f"{r['random']['i_f']:.2f}", f"{r['home']['i_f']:.2f}", _ci(r["diff"]["i_f"], "pp", 2),
             fmt(r["random"]["i_t"]), fmt(r["home"]["i_t"]), _ci(r["diff"]["i_t"], "m")] for name, r in probe.items()]
    n = next(iter(probe.values()))["targets"]
    return ["The deployed policies were trained from the home pose; the protocol starts from random "
            f"configurations (D11.4). The end-to-end policy from either start, on {n} of the targets "
            "(repetition 0's scenes; home - random paired per target, 95% interval):", "",
            *table(["case", "i_f random start (%)", "i_f from home (%)", "home - random", "i_t random start (m)",
                    "i_t from home (m)", "home - random"], rows)]
