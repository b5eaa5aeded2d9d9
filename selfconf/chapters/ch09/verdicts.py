"""Chapter 3 (NAF) and Chapter 9 claim verdicts, computed from ``metrics/ch9.json``.

``ch9.json`` (written by ``pipeline/ch9_summary.py``): ``cases.<case>`` with
``reward_converged`` / ``rms_dt_m`` / ``test_reward`` (each ``{mean, ci95, per_seed, seed_std}``),
``test_collisions``, ``test_sims_with_collision``, ``test_sims`` and ``learn``
(``reward_first``, ``reward_last``, ``loss_peak``, ``loss_last``, ``late_reward_std`` per seed);
``checkpoints`` (Figure 9.8); ``naf_properties`` (checks of Eqs 3.18-3.22 on the trained networks).
The NAF-vs-DDPG comparison (C3.vs_ddpg) comes from the benchmark's results file
``benchmarks/results/naf_peers.json`` when it has been run.
"""

from __future__ import annotations

import json
from pathlib import Path

from selfconf.report.claims import ClaimResult, Metrics, MissingMetrics, checks_result, claim, fmt, pct, rel_diff
from selfconf.report.markdown import compare, table

CASES = ("case1", "case2", "case3", "case4")
#: C9.learn: the loss "steers towards zero" when its last-episodes mean is below this fraction of
#: its peak (10-episode mean).
LOSS_DROP = 0.5
#: C9.9: "about level" means converged rewards within this relative difference.
LEVEL_TOL = 0.15
#: Where the peer benchmark writes its results (outside DVC: timings are never hashed).
PEERS_RESULTS = Path("benchmarks/results/naf_peers.json")


def _ci(s: dict) -> str:
    lo, hi = s["ci95"]
    return f"{fmt(s['mean'])} [{fmt(lo)}, {fmt(hi)}]"


def _cases(metrics: Metrics) -> dict:
    return metrics.get("ch9")["cases"]


@claim("C3.naf")
def c3_naf(metrics: Metrics, spec: dict) -> ClaimResult:
    """P = L L^T positive definite, A <= 0 and argmax_u Q = mu, checked on every trained network
    over its test observations (``naf_properties``)."""
    props = metrics.get("ch9")["naf_properties"]
    checks = [
        (f"min eig(P) = {props['min_eig_P']:.3g} > 0", props["min_eig_P"] > 0),
        (f"max A = {props['max_A']:.3g} <= 0", props["max_A"] <= 0),
        (f"max |dQ/du| at mu = {props['max_grad_at_mu']:.2g} ~ 0", props["max_grad_at_mu"] < 1e-4),
        (f"max |Q(x,mu) - V(x)| = {props['max_q_minus_v_at_mu']:.2g} ~ 0", props["max_q_minus_v_at_mu"] < 1e-4),
    ]
    return checks_result(checks, f"{props['networks']} networks x {props['observations']} observations")


@claim("C3.vs_ddpg")
def c3_vs_ddpg(metrics: Metrics, spec: dict) -> ClaimResult:
    """From the peer benchmark: NAF's final reward on Case 4 against DDPG's, and its wall time."""
    path = metrics.root.parent / PEERS_RESULTS
    if not path.exists():
        raise MissingMetrics(str(PEERS_RESULTS.with_suffix("")))
    res = json.loads(path.read_text())
    task = res.get("case4") or {}
    if "NAF" not in task or "DDPG" not in task:
        return ClaimResult("-", "not yet run", f"{PEERS_RESULTS} has no Case 4 NAF/DDPG rows")
    naf, ddpg = task["NAF"], task["DDPG"]
    checks = [
        (f"reward NAF {fmt(naf['final_reward'])} vs DDPG {fmt(ddpg['final_reward'])}", naf["final_reward"] >= ddpg["final_reward"]),
        (f"wall time NAF {fmt(naf['seconds'])} s vs DDPG {fmt(ddpg['seconds'])} s", naf["seconds"] <= ddpg["seconds"]),
    ]
    shown = f"Case 4, {task.get('steps', '?')} steps x {task.get('seeds', '?')} seeds"
    return checks_result(checks, shown)


@claim("C9.learn")
def c9_learn(metrics: Metrics, spec: dict) -> ClaimResult:
    """Every case and seed: mean reward of the last episodes above that of the first ones, and the
    loss's last-episodes mean below ``LOSS_DROP`` of its peak."""
    cases = _cases(metrics)
    checks, shown = [], []
    for case in CASES:
        if case not in cases:
            continue
        L = cases[case]["learn"]
        rises = all(b > a for a, b in zip(L["reward_first"], L["reward_last"]))
        drops = all(lo is not None and hi is not None and lo < LOSS_DROP * hi  # None: no update logged
                    for lo, hi in zip(L["loss_last"], L["loss_peak"]))
        checks += [(f"{case} reward rises", rises), (f"{case} loss falls below {LOSS_DROP:g} x peak", drops)]
        first = sum(L["reward_first"]) / len(L["reward_first"])
        last = sum(L["reward_last"]) / len(L["reward_last"])
        shown.append(f"{case}: {fmt(first)} -> {fmt(last)}")
    return checks_result(checks, "; ".join(shown) + f" (first/last {L['edge_episodes']} episodes)")


@claim("C9.2")
def c9_2(metrics: Metrics, spec: dict) -> ClaimResult:
    """Ordering Case 1 > 2 > 3 > 4 for R and the reverse for RMS(d_t), and no test collisions; the
    values are shown beside the thesis' with their 95% intervals."""
    cases = _cases(metrics)
    thesis = spec["thesis"]
    R = {c: cases[c]["reward_converged"]["mean"] for c in CASES}
    D = {c: cases[c]["rms_dt_m"]["mean"] for c in CASES}
    checks = []
    for a, b in zip(CASES, CASES[1:]):
        checks.append((f"R {a} > {b}", R[a] > R[b]))
    for a, b in zip(CASES, CASES[1:]):
        checks.append((f"RMS {a} < {b}", D[a] < D[b]))
    coll = sum(cases[c]["test_collisions"] for c in CASES)
    sims = sum(cases[c]["test_sims"] for c in CASES)
    hit = sum(cases[c]["test_sims_with_collision"] for c in CASES)
    checks.append((f"no collisions ({hit}/{sims} test sims collide, {coll} steps)", coll == 0))
    diffs = ", ".join(
        f"{c} R {pct(rel_diff(R[c], float(thesis['reward'][c])))} RMS {pct(rel_diff(D[c], float(thesis['rms_dt_m'][c])))}"
        for c in CASES)
    res = checks_result(checks, "; ".join(f"{c}: R {fmt(R[c])}, RMS {fmt(D[c])} m" for c in CASES))
    return ClaimResult(res.reproduced, res.verdict, res.why + f"; vs thesis: {diffs}",
                       {"reward": R, "rms_dt_m": D, "collisions": coll})


@claim("C9.8")
def c9_8(metrics: Metrics, spec: dict) -> ClaimResult:
    """Fall over the checkpoints: negative rank correlation with the episode and a lower last third
    than first third, for RMS(d_t) and for the collision count."""
    ck = metrics.get("ch9")["checkpoints"]
    if not ck or "spearman_rms_dt" not in ck:
        return ClaimResult("-", "not yet run", "fewer than three checkpoints")
    f, l = ck["first_third"], ck["last_third"]

    def falls(key: str, label: str) -> tuple[str, bool]:
        rho = ck[key]  # None: a constant series (e.g. never a collision), so no trend
        return (f"{label} rank corr {'n/a (constant)' if rho is None else f'{rho:+.2f}'} < 0",
                rho is not None and rho < 0)

    checks = [
        falls("spearman_rms_dt", "RMS(d_t)"),
        (f"RMS(d_t) {fmt(f['rms_dt_m'])} -> {fmt(l['rms_dt_m'])} m", l["rms_dt_m"] < f["rms_dt_m"]),
        falls("spearman_collisions", "collisions"),
        (f"collisions {fmt(f['collisions'])} -> {fmt(l['collisions'])}", l["collisions"] < f["collisions"]),
    ]
    return checks_result(checks, f"{len(ck['episode'])} checkpoints, first -> last third")


@claim("C9.9")
def c9_9(metrics: Metrics, spec: dict) -> ClaimResult:
    """Random initial configuration: Case 2 converges lower than with the home pose; Case 4 about
    level (within ``LEVEL_TOL``) but less stable (larger late-episode reward spread)."""
    cases = _cases(metrics)
    need = ("case2", "case2_random_init", "case4", "case4_random_init")
    if any(c not in cases for c in need):
        return ClaimResult("-", "not yet run", "random-initial-configuration runs missing")
    R = {c: cases[c]["reward_converged"]["mean"] for c in need}
    spread = {c: sum(cases[c]["learn"]["late_reward_std"]) / len(cases[c]["learn"]["late_reward_std"]) for c in need}
    checks = [
        (f"case2 random {fmt(R['case2_random_init'])} < home {fmt(R['case2'])}", R["case2_random_init"] < R["case2"]),
        (f"case4 random within {LEVEL_TOL:.0%} of home ({pct(rel_diff(R['case4_random_init'], R['case4']))})",
         abs(rel_diff(R["case4_random_init"], R["case4"])) <= LEVEL_TOL),
        (f"case4 random less stable (late std {fmt(spread['case4_random_init'])} vs {fmt(spread['case4'])})",
         spread["case4_random_init"] > spread["case4"]),
    ]
    shown = ", ".join(f"{c}: {fmt(R[c])}" for c in need)
    return checks_result(checks, shown)


# ---- Tables 9.1 and 9.2 ---------------------------------------------------------------------
_T91 = {  # thesis_values key -> where the value used lives in ch9.json's hyperparameters
    "n_time_steps": ("env", "n_steps"), "c_1": ("reward", "c1"), "c_2": ("reward", "c2"),
    "c_3": ("reward", "c3"), "delta": ("reward", "delta"), "p": ("reward", "p"),
    "d_ref": ("reward", "d_ref"), "k_r": ("reward", "k_r"), "discount_gamma": ("naf", "gamma"),
    "update_tau": ("naf", "tau"), "learning_rate_eta": ("naf", "learning_rate"),
    "noise_decay_factor": ("naf", "noise_decay"), "noise_scale": ("naf", "noise_scale"),
}


def table_9_1(thesis: dict, ch9: dict) -> list[str]:
    """Table 9.1: the thesis' hyperparameter beside the one the run used."""

    hp = ch9["hyperparameters"]
    rows = [[k, thesis[k], hp[sec][key], "same" if float(thesis[k]) == float(hp[sec][key]) else "differs"]
            for k, (sec, key) in _T91.items()]
    rows.append(["time_step_ms", thesis["time_step_ms"], 1000 * hp["env"]["control_dt"],
                 "same" if abs(thesis["time_step_ms"] - 1000 * hp["env"]["control_dt"]) < 1e-9 else "differs"])
    rows.append(["noise_type", thesis["noise_type"], "Ornstein-Uhlenbeck (decaying)", "same"])
    return table(["parameter", "thesis", "used", ""], rows)


def table_9_2(thesis: dict, ch9: dict) -> list[str]:
    """Table 9.2: R (mean after episode 300) and RMS(d_t) (30 tests), mean [95% CI] over seeds."""

    rows = []
    for case in CASES:
        got = ch9["cases"].get(case)
        if got is None:
            continue
        r, d = got["reward_converged"], got["rms_dt_m"]
        t = got.get("test_reward_terms")
        split = "–" if t is None else " / ".join(fmt(-t[k]) for k in ("tracking_c1_RT", "action_c2_RA", "obstacle_c3_RO"))
        rows.append([case, compare(thesis["reward"][case], r["mean"]), f"[{fmt(r['ci95'][0])}, {fmt(r['ci95'][1])}]",
                     compare(thesis["rms_dt_m"][case], d["mean"]), f"[{fmt(d['ci95'][0])}, {fmt(d['ci95'][1])}]",
                     f"{got['test_sims_with_collision']}/{got['test_sims']}", fmt(got["test_reward"]["mean"]), split])
    header = ["case", "R", "R 95% CI", "RMS(d_t) (m)", "RMS 95% CI", "test sims with a collision",
              "test reward", "test reward: c1 R_T / c2 R_A / c3 R_O"]
    return table(header, rows) + ["", f"Seeds: {ch9['seeds']}; {ch9['n_sims']} test simulations per seed."]
