"""Chapter 6 claim verdicts (the DRL switching block), computed from ``metrics/ch6.json``.

``ch6.json`` (written by ``pipeline/ch6_summary.py``): ``thesis_costs`` (the claim's costs, the
others are our sweep) and ``costs.<cost>`` with ``validation``
(``fraction_centralized``, ``switches``, ``reward``: each ``{mean, ci95, per_seed, seed_std}`` over
seeds x validation trajectories), ``fixed_reward`` / ``best_fixed`` / ``reward_minus_best_fixed``
(the fixed-structure baselines) and ``learn`` (trend start/end, first/last-episode means and
Spearman rho per seed); ``break_even_cost`` (per-decision reward advantage of always-centralized
over always-decentralized, cost excluded).
"""

from __future__ import annotations

from selfconf.report.claims import ClaimResult, Metrics, checks_result, claim, fmt
from selfconf.report.markdown import table

#: C6.cost: "tends to always-centralized" when at least this fraction of decisions is centralized.
ALWAYS = 0.9


def _costs(metrics: Metrics, thesis_only: bool = True) -> dict:
    """The cost entries by increasing cost: the thesis' costs only (``thesis_costs``), or all."""
    ch6 = metrics.get("ch6")
    keep = set(ch6.get("thesis_costs", ch6["costs"])) if thesis_only else set(ch6["costs"])
    return dict(sorted(((k, v) for k, v in ch6["costs"].items() if k in keep), key=lambda kv: kv[1]["cost"]))


def _sweep(metrics: Metrics) -> str:
    """The centralized fraction and switches at every cost trained, thesis' or not."""
    return ", ".join(f"{c}: {m['validation']['fraction_centralized']['mean']:.0%} / {fmt(m['validation']['policy_switches']['mean'])}"
                     for c, m in _costs(metrics, thesis_only=False).items())


def _overlap(a: dict, b: dict) -> bool:
    return a["ci95"][0] <= b["ci95"][1] and b["ci95"][0] <= a["ci95"][1]


@claim("C6.cost")
def c6_cost(metrics: Metrics, spec: dict) -> ClaimResult:
    """With the lowest cost (0) the policy is centralized in at least ``ALWAYS`` of the decisions;
    the centralized fraction falls and the number of switches between the agent's decisions
    rises from each cost to the next (means over seeds and validation trajectories; the first
    decision, which may undo the random initial structure, is not counted). Overlapping 95%
    intervals are named."""
    costs = _costs(metrics)
    names = list(costs)
    frac = {c: costs[c]["validation"]["fraction_centralized"] for c in names}
    sw = {c: costs[c]["validation"]["policy_switches"] for c in names}
    sw_all = {c: costs[c]["validation"]["switches"]["mean"] for c in names}
    low = names[0]
    checks = [(f"cost {low}: centralized {frac[low]['mean']:.0%} >= {ALWAYS:.0%}", frac[low]["mean"] >= ALWAYS)]
    spread = []
    for a, b in zip(names, names[1:]):
        checks.append((f"centralized fraction cost {a} > {b}", frac[a]["mean"] > frac[b]["mean"]))
        checks.append((f"switches cost {a} < {b}", sw[a]["mean"] < sw[b]["mean"]))
        for label, m in (("centralized fraction", frac), ("switches", sw)):
            if _overlap(m[a], m[b]):
                spread.append(f"{label} {a} vs {b}")
    shown = "; ".join(f"cost {c}: centralized {frac[c]['mean']:.0%} [{frac[c]['ci95'][0]:.0%}, {frac[c]['ci95'][1]:.0%}], "
                      f"{fmt(sw[c]['mean'])} [{fmt(sw[c]['ci95'][0])}, {fmt(sw[c]['ci95'][1])}] switches" for c in names)
    res = checks_result(checks, shown)
    why = res.why + "; switches counting the first decision against the random initial structure: " + \
        ", ".join(f"cost {c} {fmt(sw_all[c])}" for c in names)
    ch6 = metrics.get("ch6")
    why += f"; break-even cost (always-cen. vs always-dec., per decision) {fmt(ch6['break_even_cost'])}"
    sens = [x for per in ch6.get("scale_sensitivity", {}).values() for x in per.values()]
    if sens:
        why += f" (from {fmt(min(sens))} to {fmt(max(sens))} when one normalisation scale of (6.17) changes 3x)"
    if spread:
        why += "; 95% intervals overlap (seed spread as large as the effect): " + ", ".join(spread)
    if len(_costs(metrics, thesis_only=False)) > len(costs):
        why += f"; every cost trained (centralized / switches): {_sweep(metrics)}"
    return ClaimResult(res.reproduced, res.verdict, why)


@claim("C6.learn")
def c6_learn(metrics: Metrics, spec: dict) -> ClaimResult:
    """For each cost and every seed: the polynomial trend of the episode reward ends above its start
    and the last episodes' mean reward is above the first ones'."""
    costs = _costs(metrics)
    checks, shown = [], []
    for c, m in costs.items():
        L = m["learn"]
        trend_up = all(e > s for s, e in zip(L["trend_start"], L["trend_end"]))
        mean_up = all(b > a for a, b in zip(L["reward_first"], L["reward_last"]))
        checks += [(f"cost {c} trend rises (all seeds)", trend_up), (f"cost {c} last > first (all seeds)", mean_up)]
        first = sum(L["reward_first"]) / len(L["reward_first"])
        last = sum(L["reward_last"]) / len(L["reward_last"])
        shown.append(f"cost {c}: {fmt(first)} -> {fmt(last)}")
    edge = next(iter(costs.values()))["learn"]["edge_episodes"]
    return checks_result(checks, "; ".join(shown) + f" (mean of first/last {edge} episodes)")


def ch6_table(ch6: dict) -> list[str]:
    """Chapter 6 has no table; Figs 6.4-6.5 as numbers: per cost, the validation policy (fraction
    centralized, switches, reward) beside the fixed structures, and the training reward's ends."""

    def ci(s: dict, f=fmt) -> str:
        return f"{f(s['mean'])} [{f(s['ci95'][0])}, {f(s['ci95'][1])}]"

    pct0 = lambda x: f"{x:.0%}"  # noqa: E731
    rows = []
    for c, m in sorted(ch6["costs"].items(), key=lambda kv: kv[1]["cost"]):
        v, L = m["validation"], m["learn"]
        rows.append([c, ci(v["fraction_centralized"], pct0), ci(v["policy_switches"]), fmt(v["switches"]["mean"]), ci(v["reward"]),
                     fmt(m["fixed_reward"]["decentralized"]), fmt(m["fixed_reward"]["centralized"]),
                     fmt(m["reward_minus_best_fixed"]["mean"]),
                     f"{fmt(sum(L['reward_first']) / len(L['reward_first']))} -> {fmt(sum(L['reward_last']) / len(L['reward_last']))}"])
    header = ["cost", "centralized decisions", "switches per episode", "with the first decision", "validation reward",
              "always dec.", "always cen.", "policy - best fixed", "training reward first -> last episodes"]
    out = table(header, rows) + [
        "", f"Validation: the figure trajectory and the random ones of `ch6.validation`, "
            f"{ch6['decisions_per_episode']} decisions each; mean [95% CI] over seeds and trajectories. "
            f"Break-even cost of always-centralized against always-decentralized: {fmt(ch6['break_even_cost'])} per decision."]
    sens = ch6.get("scale_sensitivity")
    if sens:
        mults = list(next(iter(sens.values())))
        out += ["", "The break-even cost depends on the normalisation of (6.17), whose scales are ours (D6.3): "
                "here with one scale at a time multiplied as shown (costs 50 and 200 are only 'high' "
                "relative to it).", "",
                *table(["scale", *(f"x {m}" for m in mults)], [[k, *(fmt(v[m]) for m in mults)] for k, v in sens.items()])]
    return out
