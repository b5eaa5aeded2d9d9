"""Claim evaluators for the trajectory (C2.traj) and sliding-mode example (C5.smc) claims.

They read ``metrics/ch2_trajectories.json`` (stage ``pipeline/ch2_trajectories.py``) and
``metrics/ch5_smc.json`` (stage ``pipeline/ch5_smc.py``); verdicts follow from the numbers.
"""

from __future__ import annotations

import math

from selfconf.report.claims import ClaimResult, Metrics, claim, rel_diff

#: Largest accepted boundary-condition residual (deg, deg/s, deg/s^2) of the sampled profiles.
RESIDUAL_TOL = 1e-9
#: Largest accepted relative difference between the sampled TVP timing and (2.28)/(2.29).
TIMING_RTOL = 1e-6


def _rel(a: float, b: float) -> float:
    return abs(a - b) / abs(b) if b else abs(a - b)


@claim("C2.traj")
def c2_traj(metrics: Metrics, spec: dict) -> ClaimResult:
    """Property: all boundary residuals below RESIDUAL_TOL, TVP timing equal to (2.28)/(2.29)
    within TIMING_RTOL, and the cruise velocity inside (2.27)."""
    m = metrics.get("ch2_trajectories")
    checks: dict[str, bool] = {}
    worst = 0.0
    for traj in ("cubic", "quintic", "tvp"):
        res = {k: v for k, v in m[traj].items() if k.startswith("residual_")}
        r = max((abs(v) if v is not None else math.inf) for v in res.values())
        worst = max(worst, r)
        checks[f"{traj} boundary conditions"] = r <= RESIDUAL_TOL
    tv = m["tvp"]
    e_tc = _rel(tv["t_c_sampled_s"], tv["t_c_formula_s"])
    e_acc = _rel(tv["qdd_c_sampled_deg_s2"], tv["qdd_c_formula_deg_s2"])
    checks["TVP t_c = (2.28)"] = e_tc <= TIMING_RTOL
    checks["TVP qdd_c = (2.29)"] = e_acc <= TIMING_RTOL
    checks["TVP cruise velocity within (2.27)"] = bool(tv["bound_2_27_holds"])
    lo, hi = tv["bound_2_27_interval_deg_s"]
    reproduced = (f"max BC residual {worst:.1e}; TVP t_c {tv['t_c_sampled_s']:.5f} s (2.28: {tv['t_c_formula_s']:.5f}), "
                  f"qdd_c {tv['qdd_c_sampled_deg_s2']:.2f} deg/s^2 (2.29: {tv['qdd_c_formula_deg_s2']:.2f}); "
                  f"qd_c {tv['qd_c_deg_s']:g} in ({lo:g}, {hi:g}]")
    failed = [name for name, ok in checks.items() if not ok]
    n_ok = len(checks) - len(failed)
    verdict = "reproduced" if not failed else ("partly reproduced" if n_ok else "not reproduced")
    why = (f"checked on {m['n_samples']} samples: residuals <= {RESIDUAL_TOL:g}, sampled TVP timing "
           f"(from position samples) within {TIMING_RTOL:g} relative of (2.28)/(2.29), bound (2.27)")
    if failed:
        why += "; failed: " + ", ".join(failed)
    return ClaimResult(reproduced=reproduced, verdict=verdict, why=why)


@claim("C5.smc")
def c5_smc(metrics: Metrics, spec: dict) -> ClaimResult:
    """Numeric: fitted decay rate of x1 in sliding mode vs the thesis' c1 (5.5), relative tol."""
    m = metrics.get("ch5_smc")
    tol = float(spec.get("tol", 0.05))
    parts, ok, why = [], [], []
    for key, thesis in spec["thesis"].items():
        run = m.get(key.removeprefix("decay_rate_"))
        if run is None or run.get("rate") is None:
            parts.append(f"{key}: -")
            ok.append(False)
            why.append(f"{key}: no persistent sliding phase to fit")
            continue
        d = rel_diff(run["rate"], thesis)
        ok.append(abs(d) <= tol)
        parts.append(f"c1={run['c1']:g}: rate {run['rate']:.4f} ({d:+.2%}), t_r {run['t_reach']:.3f} s")
        note = f"c1={run['c1']:g} fit over {run['t_fit_end'] - run['t_fit_start']:.3f} s " \
               f"({run['fit_time_constants']:.2f} time constants)"
        if run["fit_time_constants"] < 1.0:
            note += (f" -- short: with K={m['K']:g} sliding only exists for |c1^2 x1| <= K, reached at "
                     f"t_r={run['t_reach']:.3f} s of t_end={m['t_end']:g} s")
        why.append(note)
    n_ok = sum(ok)
    verdict = "reproduced" if n_ok == len(ok) else ("partly reproduced" if n_ok else "not reproduced")
    text = (f"relative tol {tol:g}; semi-implicit Euler, dt={m['dt']:g} s, K={m['K']:g} "
            f"(the discrete rate -ln(1-c1 dt)/dt exceeds c1 by a fraction ~c1 dt/2); " + "; ".join(why))
    return ClaimResult(reproduced="; ".join(parts), verdict=verdict, why=text)
