"""Chapter 5 claim verdicts (C5.vga, C5.switch, C5.4, C5.5, C5.6), computed from the metrics files.

Metrics read (written by the ``ism_*`` stages; ``RUN`` as in the report's schema: ``e_rms``,
``tau_rms``, ``eta1_rms`` / ``eta2_rms`` (null when that structure never ran), ``sigma0``,
``switch_times``, ``switch_to``, ``max_abs_Sigma``, ``final_abs_error``):

- ``ch5_comau.json``: ``{"ex1"|"ex2": {"t_inversion", "T_dw", "sw"|"dec"|"cen": RUN}}``
- ``ch5_adrc.json``: ``{"ex1": {"sw"|"dec"|"cen": RUN}}``
- ``ch5_profiles.json``: ``{"rows": [...10], "mean_d_eta1_pct", "mean_d_eta2_pct"}``
- ``ch5_vga.json``: ``{"T_dw", "run": RUN + "sliding_tolerance", "max_abs_Sigma_after_transient"}``

Every evaluator returns one of the verdicts of :data:`selfconf.report.claims.VERDICTS`; a missing
file raises :class:`~selfconf.report.claims.MissingMetrics` (-> ``not yet run``).
"""

from __future__ import annotations

from selfconf.report.claims import ClaimResult, Metrics, checks_result, claim, fmt, grade, pct, rel_diff

STRUCTURES = ("sw", "dec", "cen")
QUANTITIES = ("e_rms", "tau_rms", "eta1_rms", "eta2_rms")

#: C5.vga: the first switch (2 -> 1) must happen at t = T_dw within this many seconds.
FIRST_SWITCH_TOL_S = 0.05
#: C5.vga: final position error (rad) below which a joint "holds the reference".
FINAL_ERROR_TOL_RAD = 1e-2
#: Slack (s) on dwell-time comparisons, for switch instants stored on a sampled time grid.
DWELL_SLACK_S = 1e-6
#: C5.6: "comparable" tracking means joint-1 e_RMS within this factor of each other.
COMPARABLE_FACTOR = 3.0
#: C5.6: the thesis' joint-1 switched e_RMS, ISM (Table 5.4) and ADRC (Table 5.6).
THESIS_E1_ISM, THESIS_E1_ADRC = 0.0177, 0.0182


def _n_switches(times: list) -> str:
    return f"{len(times)} switch" + ("" if len(times) == 1 else "es")


# --------------------------------------------------------------------------------------------
@claim("C5.4")
def c5_4(metrics: Metrics, spec: dict) -> ClaimResult:
    """Joint-1 e_RMS of sw/dec/cen within ``tol`` (relative) of Table 5.4; the other cells are
    compared too and the largest relative differences named in ``why``."""
    ex1 = metrics.get("ch5_comau")["ex1"]
    thesis, tol = spec["thesis"], float(spec["tol"])
    e1 = {s: ex1[s]["e_rms"][0] for s in STRUCTURES}
    within = [s for s in STRUCTURES if abs(rel_diff(e1[s], thesis["e_rms"][s][0])) <= tol]
    outside = [f"{s} {pct(rel_diff(e1[s], thesis['e_rms'][s][0]))}" for s in STRUCTURES if s not in within]

    others = []
    for q, per_struct in thesis.items():
        for s, values in per_struct.items():
            got = ex1[s].get(q)
            for j, t in enumerate(values):
                if (q, j) == ("e_rms", 0) or t is None or got is None or got[j] is None:
                    continue
                others.append((abs(rel_diff(got[j], t)), f"{q} {s} joint {j + 1} {pct(rel_diff(got[j], t))}"))
    others.sort(key=lambda item: (-item[0], item[1]))

    shown = "e_RMS joint 1: " + ", ".join(f"{s} {fmt(e1[s])}" for s in STRUCTURES)
    why = f"joint-1 e_RMS within {100 * tol:.0f}%: {', '.join(within) or 'none'}"
    if outside:
        why += f"; outside: {', '.join(outside)}"
    if others:
        why += "; largest differences elsewhere: " + ", ".join(text for _, text in others[:3])
    return ClaimResult(shown, grade(len(within), len(STRUCTURES)), why)


@claim("C5.5")
def c5_5(metrics: Metrics, spec: dict) -> ClaimResult:
    """Switching lowers both perturbation RMS in every profile row (reproduced); only on average
    (partly); otherwise not reproduced. Means are reported beside the thesis means."""
    prof = metrics.get("ch5_profiles")
    rows = prof["rows"]
    m1, m2 = float(prof["mean_d_eta1_pct"]), float(prof["mean_d_eta2_pct"])
    t1 = spec["thesis"]["mean_improvement_vs_dec_pct"]
    t2 = spec["thesis"]["mean_improvement_vs_cen_pct"]
    shown = f"mean improvement vs dec {m1:.1f}% (thesis {t1}%), vs cen {m2:.1f}% (thesis {t2}%)"
    bad = [r for r in rows if not (r["d_eta1_pct"] > 0 and r["d_eta2_pct"] > 0)]
    if not rows:
        return ClaimResult(shown, "not reproduced", "the profiles metrics hold no rows")
    if not bad:
        verdict, why = "reproduced", f"switching lowers both estimates in all {len(rows)} rows"
    else:
        verdict = "partly reproduced" if m1 > 0 and m2 > 0 else "not reproduced"
        qdd = ", ".join(f"{r['qdd_max']:g}" for r in bad)
        why = f"no improvement on both metrics in {len(bad)} of {len(rows)} rows (qdd_max = {qdd})"
        if verdict == "not reproduced":
            why += "; a mean improvement is not positive"
        n1 = sum(r["d_eta1_pct"] > 0 for r in rows)
        n2 = sum(r["d_eta2_pct"] > 0 for r in rows)
        frac = sum(r.get("fraction_centralized", 0.0) for r in rows) / len(rows)
        why += (f". eta_1 improves in {n1}/{len(rows)} rows, eta_2 in {n2}/{len(rows)}: the switched scheme is "
                f"centralized only on the fast return stroke ({100 * frac:.0f}% of a run on average), where this "
                "model's centralized perturbation (friction-replica error D5.8 plus inertial coupling) is largest, "
                "so its eta_2 RMS exceeds the centralized-only average. A lower switched eta_2, as in the thesis, "
                "needs a model error largest at low speed; the thesis does not say what its n_hat omits")
    return ClaimResult(shown, verdict, why,
                       {"mean_improvement_vs_dec_pct": m1, "mean_improvement_vs_cen_pct": m2})


@claim("C5.6")
def c5_6(metrics: Metrics, spec: dict) -> ClaimResult:
    """ISM switched joint-1 e_RMS below ADRC's (more precise) and within a factor
    :data:`COMPARABLE_FACTOR` of it (comparable): both -> reproduced, one -> partly."""
    ism = metrics.get("ch5_comau")["ex1"]["sw"]["e_rms"][0]
    adrc = metrics.get("ch5_adrc")["ex1"]["sw"]["e_rms"][0]
    lo, hi = sorted((ism, adrc))
    comparable = hi <= COMPARABLE_FACTOR * lo if lo > 0 else hi == lo
    checks = [("ISM more precise (lower joint-1 e_RMS)", ism < adrc),
              (f"comparable (within a factor {COMPARABLE_FACTOR:g})", comparable)]
    shown = (f"switched joint-1 e_RMS: ISM {fmt(ism)}, ADRC {fmt(adrc)} "
             f"(thesis {THESIS_E1_ISM:g}, {THESIS_E1_ADRC:g})")
    return checks_result(checks, shown)


@claim("C5.vga")
def c5_vga(metrics: Metrics, spec: dict) -> ClaimResult:
    """Case study 1: sigma starts at 2; first switch to 1 at T_dw; dwell time respected; sliding
    mode held after the transient; both joints at the reference at the end."""
    vga = metrics.get("ch5_vga")
    run, t_dw = vga["run"], float(vga["T_dw"])
    times, to = run["switch_times"], run["switch_to"]
    gaps = [b - a for a, b in zip(times, times[1:])]
    checks = [
        ("sigma starts at 2", run["sigma0"] == 2),
        (f"first switch to 1 at T_dw={t_dw:g} s",
         bool(times) and to[0] == 1 and abs(times[0] - t_dw) <= FIRST_SWITCH_TOL_S),
        ("dwell time between switches", all(g >= t_dw - DWELL_SLACK_S for g in gaps)),
        ("sliding mode after the transient",
         all(m < tol for m, tol in zip(run["max_abs_Sigma_after_transient"], run["sliding_tolerance"]))),
        (f"final error below {FINAL_ERROR_TOL_RAD:g} rad",
         all(e < FINAL_ERROR_TOL_RAD for e in run["final_abs_error"])),
    ]
    first = f"{times[0]:.4g} s" if times else "none"
    shown = (f"sigma0 {run['sigma0']}, {_n_switches(times)} (first at {first}), "
             f"final |e| {', '.join(fmt(e) for e in run['final_abs_error'])} rad")
    return checks_result(checks, shown)


@claim("C5.switch")
def c5_switch(metrics: Metrics, spec: dict) -> ClaimResult:
    """Example 1 starts decentralized and first switches (to 2) after ``t_inversion``; Example 2
    never switches and stays decentralized."""
    comau = metrics.get("ch5_comau")
    ex1, ex2 = comau["ex1"], comau["ex2"]
    r1, r2 = ex1["sw"], ex2["sw"]
    ok1 = (r1["sigma0"] == 1 and bool(r1["switch_times"]) and r1["switch_to"][0] == 2
           and r1["switch_times"][0] >= ex1["t_inversion"])
    ok2 = r2["sigma0"] == 1 and not r2["switch_times"]
    checks = [(f"Example 1 switches to centralized after t={ex1['t_inversion']:g} s", ok1),
              ("Example 2 stays decentralized", ok2)]
    first = f"first at {r1['switch_times'][0]:.4g} s" if r1["switch_times"] else "none"
    shown = (f"ex1: sigma0 {r1['sigma0']}, {_n_switches(r1['switch_times'])} ({first}); "
             f"ex2: sigma0 {r2['sigma0']}, {_n_switches(r2['switch_times'])}")
    res = checks_result(checks, shown)
    if r2["switch_times"]:
        t2, tinv = r2["switch_times"][0], ex2["t_inversion"]
        side = "after" if t2 >= tinv else "before"
        res = ClaimResult(res.reproduced, res.verdict, res.why + (
            f". Example 2 leaves the decentralized structure at {t2:.3g} s, {side} its inversion at {tinv:g} s: "
            "there joint 1 moves against gravity while its Coulomb friction (gamma_7 = 190 N m) adds to it, and "
            "J_1 crosses P_tau. The thesis' angle and gravity conventions cannot be recovered from the text "
            "(Deviations D5.3-D5.4; the sensitivity table shows that the other gravity conventions already make Example 1 switch early)"))
    return res
