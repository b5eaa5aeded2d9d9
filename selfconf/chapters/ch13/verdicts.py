"""Chapter 13 claim verdicts, computed from ``metrics/ch13.json`` (written by
``pipeline/ch13_summary.py``): ``train`` (reward windows of the VT6's training), ``weld`` (the
hybrid welding run on the virtual VT6), ``replay`` (delay and tracking error of the real side).

Readings (ours): "converges within 550 episodes" = the mean reward of the last ``WINDOW`` episodes
within ``STABLE`` of the window before and above the first window's; "faithfully" = an RMS error
after aligning for the delay of at most ``FAITHFUL_M``; the delay is judged against 0.5 s with the
claim's relative tolerance.
"""

from __future__ import annotations

from selfconf.report.claims import ClaimResult, Metrics, checks_result, claim, fmt, rel_diff

STABLE = 0.1
FAITHFUL_M = 0.02


def _ch13(metrics: Metrics) -> dict:
    return metrics.get("ch13")


@claim("C13.train")
def c13_train(metrics: Metrics, spec: dict) -> ClaimResult:
    t = _ch13(metrics)["train"]
    change = rel_diff(t["last_reward"], t["previous_reward"])
    checks = [(f"last {t['window']} episodes within {100 * STABLE:.0f}% of the {t['window']} before ({100 * change:+.1f}%)",
               abs(change) <= STABLE),
              (f"above the first {t['window']} ({fmt(t['first_reward'])})", t["last_reward"] > t["first_reward"])]
    shown = (f"mean reward {fmt(t['last_reward'])} over the last {t['window']} of {t['episodes']} episodes "
             f"(before: {fmt(t['previous_reward'])}, first: {fmt(t['first_reward'])}); RMS(d_t) "
             f"{fmt(t['last_rms_dt'])} m, {t['last_collisions']:.1f} collision steps per episode")
    return checks_result(checks, shown)


@claim("C13.weld")
def c13_weld(metrics: Metrics, spec: dict) -> ClaimResult:
    w = _ch13(metrics)["weld"]
    checks = [(f"{w['welds']} of {w['n_points']} weld points reached", w["welds"] == w["n_points"]),
              (f"{w['collision_steps']} collision steps", w["collision_steps"] == 0)]
    shown = (f"{w['welds']} / {w['n_points']} points in {w['steps']} steps, {w['collision_steps']} collision steps "
             f"(min d_O {fmt(w['min_d_obstacle'])} m); DRL drove {100 * w['drl_share']:.0f}% of the steps, "
             f"{w['plans']} plans")
    return checks_result(checks, shown)


@claim("C13.replay")
def c13_replay(metrics: Metrics, spec: dict) -> ClaimResult:
    r = _ch13(metrics)["replay"]
    d, thesis, tol = r["delay_s"], spec["thesis"]["delay_s"], spec.get("tol", 0.5)
    checks = [(f"delay {d:.3f} s within {100 * tol:.0f}% of {thesis} s", abs(rel_diff(d, thesis)) <= tol),
              (f"aligned RMS error {1e3 * r['aligned']['rms']:.1f} mm <= {1e3 * FAITHFUL_M:.0f} mm",
               r["aligned"]["rms"] <= FAITHFUL_M)]
    shown = (f"delay {d:.3f} s; end-effector error RMS {1e3 * r['aligned']['rms']:.1f} mm (max "
             f"{1e3 * r['aligned']['max']:.1f}) after alignment, {1e3 * r['raw']['rms']:.1f} mm raw; real side: "
             f"{r['real_source']} ({r['clock']} clock), {r['real_samples']} samples")
    return checks_result(checks, shown)
