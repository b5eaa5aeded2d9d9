"""Figures of Chapter 6: the example trajectory (6.3), training rewards with their trends (6.4),
the policies on the validation trajectory (6.5) and the torques under the cost-200 policy (6.6)."""

from __future__ import annotations

import numpy as np

from selfconf.chapters.ch06.summary import trend
from selfconf.io import save_figure
from selfconf.report.plotting import MEAS_COLOR, REF_COLOR, subplots

JOINTS = ("joint 1", "joint 2", "joint 3")
COST_COLORS = ("tab:green", "tab:orange", "tab:purple", "tab:brown", "tab:gray")


def fig_trajectory(trace: dict, path, title: str):
    """Figure 6.3: reference q* (red) and joint positions q (blue) of each joint, deg."""
    fig, axes = subplots(3, 1, width=6.5, height=5.5, sharex=True)
    t = trace["trace_t"]
    for j, ax in enumerate(axes):
        ax.plot(t, np.rad2deg(trace["trace_qr"][:, j]), color=REF_COLOR, label="q*")
        ax.plot(t, np.rad2deg(trace["trace_q"][:, j]), color=MEAS_COLOR, ls="--", label="q")
        ax.set_ylabel(f"{JOINTS[j]} (deg)")
    axes[0].legend(loc="best")
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(title)
    fig.tight_layout()
    save_figure(fig, path)


def fig_rewards(runs: dict[str, list[dict]], path, degree: int):
    """Figure 6.4: cumulative reward per training episode (mean over seeds, dots) and the
    polynomial trend of each seed (lines), one colour per cost."""
    fig, ax = subplots(1, 1, width=7.0, height=4.2)
    for i, (cost, seed_runs) in enumerate(runs.items()):
        color = COST_COLORS[i % len(COST_COLORS)]
        Y = np.array([[r["reward"] for r in run["episodes"]] for run in seed_runs], float)
        x = np.arange(1, Y.shape[1] + 1)
        ax.scatter(x, Y.mean(axis=0), s=3, color=color, alpha=0.25, linewidths=0)
        for k, y in enumerate(Y):
            ax.plot(x, trend(y, degree), color=color, lw=1.2, alpha=0.9,
                    label=f"cost {cost} ({len(Y)} seeds)" if k == 0 else None)
    ax.set_xlabel("episode")
    ax.set_ylabel("cumulative reward")
    ax.set_title(f"Fig 6.4: training reward per episode (dots: mean over seeds) and degree-{degree} trends per seed")
    ax.legend(loc="lower right")
    fig.tight_layout()
    save_figure(fig, path)


def fig_policies(traces: dict[str, list[dict]], metrics: dict, path, decision_dt: float):
    """Figure 6.5: the structure sigma chosen on the validation trajectory for each cost (rows),
    one line per seed, with the random first interval shaded."""
    fig, axes = subplots(len(traces), 1, width=6.5, height=1.7 * len(traces) + 0.6, sharex=True, squeeze=False)
    for ax, (cost, seed_traces) in zip(axes[:, 0], traces.items()):
        for k, tr in enumerate(seed_traces):
            sig = np.asarray(tr["decision_sigma"], float)
            t = decision_dt * np.arange(1, sig.size + 1)
            ax.step(np.r_[0.0, t], np.r_[tr["trace_sigma"][0], sig] + 0.04 * k, where="post", lw=1.0,
                    label=f"seed {k}")
        fig_m = metrics["costs"][cost]["figure_trajectory"]
        ax.axvspan(0.0, decision_dt, color="0.85", lw=0)
        ax.set_yticks([1, 2], ["dec.", "cen."])
        ax.set_ylim(0.8, 2.3)
        ax.set_title(f"cost {cost}: centralized {np.mean(fig_m['fraction_centralized']):.0%} of decisions, "
                     f"{np.mean(fig_m['policy_switches']):.1f} switches after the first decision (mean over seeds)")
    axes[0, 0].legend(loc="center right", ncol=3)
    axes[-1, 0].set_xlabel("t (s)")
    fig.suptitle("Fig 6.5: policy on the validation trajectory (shaded: random first interval)", fontsize=9)
    fig.tight_layout()
    save_figure(fig, path)


def fig_torques(trace: dict, path, title: str):
    """Figure 6.6: joint torques on the validation trajectory, switches marked."""
    fig, axes = subplots(3, 1, width=6.5, height=5.5, sharex=True)
    t, sig = trace["trace_t"], trace["trace_sigma"]
    switches = t[1:][np.diff(sig) != 0]
    for j, ax in enumerate(axes):
        ax.plot(t, trace["trace_tau"][:, j], color=MEAS_COLOR)
        for ts in switches:
            ax.axvline(ts, color="0.6", lw=0.6, ls=":")
        ax.set_ylabel(f"tau {j + 1} (N m)")
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(title)
    fig.tight_layout()
    save_figure(fig, path)


def fig_cost_sweep(metrics: dict, path):
    """Not a thesis figure: fraction of centralized decisions and switches per validation episode
    against the cost (every cost trained; mean and 95% interval over seeds and trajectories), with
    the break-even cost of the two fixed structures."""
    costs = sorted(metrics["costs"].values(), key=lambda m: m["cost"])
    x = np.array([m["cost"] for m in costs])
    fig, axes = subplots(1, 2, width=8.0, height=3.2)
    for ax, key, label in ((axes[0], "fraction_centralized", "centralized decisions"),
                           (axes[1], "policy_switches", "switches per episode")):
        v = [m["validation"][key] for m in costs]
        mean = np.array([s["mean"] for s in v])
        lo, hi = np.array([s["ci95"][0] for s in v]), np.array([s["ci95"][1] for s in v])
        ax.errorbar(x, mean, yerr=[mean - lo, hi - mean], marker="o", color=MEAS_COLOR, capsize=3)
        ax.axvline(metrics["break_even_cost"], color=REF_COLOR, ls="--", lw=0.9, label="break-even cost")
        ax.set_xscale("symlog", linthresh=10.0)
        ax.set_xlabel("cost of the centralized structure")
        ax.set_ylabel(label)
    axes[0].set_ylim(-0.05, 1.05)
    axes[0].legend(loc="upper right")
    fig.suptitle("Chapter 6 cost sweep (ours): the validated policy against the cost", fontsize=9)
    fig.tight_layout()
    save_figure(fig, path)
