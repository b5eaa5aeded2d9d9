"""Chapter 10 claim verdicts and Table 10.1, computed from ``metrics/ch10.json``.

``ch10.json`` (written by ``pipeline/ch10_summary.py``): ``table_10_1.modes.<mode>`` with
``reward`` / ``rms_dt_m`` (``{mean, ci95, per_seed, seed_std}`` over seeds, each the mean over the
window of Eqs 10.1-10.2) and, for the transfer modes, ``d_reward_pct`` / ``d_rms_dt_pct``
(``of_means`` plus the per-seed paired values with their interval).
"""

from __future__ import annotations

import json
from pathlib import Path

from selfconf.report.claims import ClaimResult, Metrics, MissingMetrics, checks_result, claim, fmt
from selfconf.report.markdown import compare, table

#: Where the training-time benchmark writes its results (outside DVC: timings are never hashed).
TIME_RESULTS = Path("benchmarks/results/transfer_time.json")
#: C10.time: "about doubles" means a time ratio experience / ex novo in this range.
DOUBLES = (1.5, 2.5)
#: The sign of Delta% the thesis reports for each mode (Table 10.1): +1 helps, -1 hurts.
THESIS_SIGNS = {"model": -1, "experience": +1, "both": -1}


def _modes(metrics: Metrics) -> dict:
    return metrics.get("ch10")["table_10_1"]["modes"]


@claim("C10.1")
def c10_1(metrics: Metrics, spec: dict) -> ClaimResult:
    """Each mode's Delta R% and Delta d_t% (of the seed means) has the thesis' sign; a paired
    interval over seeds that contains 0 is named (seed spread as large as the effect)."""
    modes = _modes(metrics)
    checks, spread, shown = [], [], []
    for mode, sign in THESIS_SIGNS.items():
        if mode not in modes:
            continue
        m = modes[mode]
        for key, label in (("d_reward_pct", "dR"), ("d_rms_dt_pct", "dd")):
            d = m[key]
            word = "helps" if sign > 0 else "hurts"
            checks.append((f"{mode} {label} {d['of_means']:+.1f}% ({word})", d["of_means"] * sign > 0))
            lo, hi = d["ci95"]
            if lo <= 0 <= hi:
                spread.append(f"{mode} {label} [{lo:+.1f}, {hi:+.1f}]%")
        shown.append(f"{mode}: dR {m['d_reward_pct']['of_means']:+.1f}%, dd {m['d_rms_dt_pct']['of_means']:+.1f}%")
    res = checks_result(checks, "; ".join(shown))
    why = res.why
    if spread:
        why += "; paired 95% intervals over seeds contain 0 (seed spread as large as the effect): " + ", ".join(spread)
    values = {key: {mode: m[key]["mean"] for mode, m in modes.items()} for key in ("reward", "rms_dt_m")}
    return ClaimResult(res.reproduced, res.verdict, why, values)


@claim("C10.time")
def c10_time(metrics: Metrics, spec: dict) -> ClaimResult:
    """From the benchmark (``bench_transfer_time.py``): wall time of a Case 4 training with
    experience transfer over the same training ex novo, measured in one run."""
    path = metrics.root.parent / TIME_RESULTS
    if not path.exists():
        raise MissingMetrics(str(TIME_RESULTS.with_suffix("")))
    res = json.loads(path.read_text())
    ratio = float(res["ratio_experience_to_ex_novo"])
    lo, hi = DOUBLES
    shown = (f"time ratio {ratio:.2f} ({res['case']}, {res['episodes_per_run']} episodes x {len(res['seeds'])} seeds, "
             f"buffer {res['runs']['experience'][0]['buffer_size']} with {res['runs']['experience'][0]['transferred']} transferred)")
    if lo <= ratio <= hi:
        return ClaimResult(shown, "reproduced", f"ratio within [{lo}, {hi}]")
    return ClaimResult(shown, "not reproduced",
                       f"ratio outside [{lo}, {hi}]: SB3's replay buffer samples uniform indices, so its cost does "
                       "not grow with the number of stored transitions; only memory does")


#: C10.2: the thesis' ordering of the converged rewards per case, best first (Table 10.2).
THESIS_ORDER = {"case5": ("experience", "ex_novo", "model"), "case6": ("experience", "model", "ex_novo"),
                "case7": ("experience", "ex_novo", "model")}


@claim("C10.2")
def c10_2(metrics: Metrics, spec: dict) -> ClaimResult:
    """Per new case, each consecutive pair of the thesis' ordering of R (window means over seeds)."""
    t2 = metrics.get("ch10")["table_10_2"]
    if not t2["cases"]:
        return ClaimResult("-", "not yet run", f"no Table 10.2 case has all its runs yet ({', '.join(t2['not_run'])})")
    checks, shown, values = [], [], {}
    for case, order in THESIS_ORDER.items():
        got = t2["cases"].get(case)
        if got is None:
            continue
        R = {m: got["modes"][m]["reward"]["mean"] for m in order if m in got["modes"]}
        values[case] = R
        for a, b in zip(order, order[1:]):
            if a in R and b in R:
                checks.append((f"{case} {a} > {b}", R[a] > R[b]))
        shown.append(f"{case}: " + ", ".join(f"{m} {fmt(R[m])}" for m in order if m in R))
    res = checks_result(checks, "; ".join(shown))
    spread = [f"{case} {mode} dR [{d['ci95'][0]:+.1f}, {d['ci95'][1]:+.1f}]%"
              for case, got in t2["cases"].items() for mode, m in got["modes"].items()
              if (d := m.get("d_reward_pct")) is not None and d["ci95"][0] <= 0 <= d["ci95"][1]]
    why = res.why + (f"; not yet run: {', '.join(t2['not_run'])}" if t2["not_run"] else "")
    if spread:
        why += "; paired 95% intervals over seeds contain 0 (seed spread as large as the effect): " + ", ".join(spread)
    verdict = res.verdict if not t2["not_run"] or res.verdict != "reproduced" else "partly reproduced"
    return ClaimResult(res.reproduced, verdict, why, values)


def table_10_2(thesis: dict, ch10: dict) -> list[str]:
    """Table 10.2: R per new case and mode (window means, mean [95% CI] over seeds) and Delta R%."""

    t2 = ch10["table_10_2"]
    rows = []
    for case in thesis["reward"]:
        got = t2["cases"].get(case)
        if got is None:
            rows.append([case, "not yet run", "", "", "", ""])
            continue
        m = got["modes"]
        cells = [f"{case} (from {got['source']})"]
        for mode in ("ex_novo", "model", "experience"):
            r = m[mode]["reward"]
            cells.append(f"{compare(thesis['reward'][case][mode], r['mean'])} [{fmt(r['ci95'][0])}, {fmt(r['ci95'][1])}]")
        for mode in ("model", "experience"):
            d = m[mode]["d_reward_pct"]
            cells.append(f"{thesis['d_reward_pct'][case][mode]:+.2f}% / {d['of_means']:+.1f}% [{d['ci95'][0]:+.1f}, {d['ci95'][1]:+.1f}]")
        rows.append(cells)
    header = ["scenario", "ex novo R [95% CI]", "model R [95% CI]", "experience R [95% CI]",
              "model dR% thesis / ours [paired CI]", "experience dR% thesis / ours [paired CI]"]
    w = t2["window"]
    return table(header, rows) + ["", f"Seeds {t2['seeds']}; means over training episodes {w[0]}-{w[1]}."]


def table_10_1(thesis: dict, ch10: dict) -> list[str]:
    """Table 10.1: R and RMS(d_t) (window means, mean [95% CI] over seeds), Delta% (10.1)-(10.2)."""

    t = ch10["table_10_1"]
    rows = []
    for mode in ("ex_novo", "model", "experience", "both"):
        m = t["modes"].get(mode)
        if m is None:
            continue
        r, d = m["reward"], m["rms_dt_m"]
        cells = [mode.replace("_", "-"), compare(thesis["reward"][mode], r["mean"]),
                 f"[{fmt(r['ci95'][0])}, {fmt(r['ci95'][1])}]", compare(thesis["rms_dt_m"][mode], d["mean"]),
                 f"[{fmt(d['ci95'][0])}, {fmt(d['ci95'][1])}]"]
        if mode == "ex_novo":
            cells += ["–", "–"]
        else:
            dr, dd = m["d_reward_pct"], m["d_rms_dt_pct"]
            cells += [f"{thesis['d_reward_pct'][mode]:+.2f}% / {dr['of_means']:+.1f}% [{dr['ci95'][0]:+.1f}, {dr['ci95'][1]:+.1f}]",
                      f"{thesis['d_rms_dt_pct'][mode]:+.2f}% / {dd['of_means']:+.1f}% [{dd['ci95'][0]:+.1f}, {dd['ci95'][1]:+.1f}]"]
        rows.append(cells)
    header = ["training", "R", "R 95% CI", "RMS(d_t) (m)", "RMS 95% CI",
              "dR% thesis / ours [paired 95% CI]", "dd_t% thesis / ours [paired 95% CI]"]
    w = t["window"]
    return table(header, rows) + ["", f"{t['target']} trained from {t['source']} (same seed); seeds {t['seeds']}; "
                                      f"means over training episodes {w[0]}-{w[1]}; ex-novo = Chapter 9's {t['target']} runs."]
