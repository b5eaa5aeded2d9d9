"""DVC stage: relay sliding-mode control of the double integrator (Fig 5.1, Eqs 5.2-5.6).

    python pipeline/ch5_smc.py [--params params.yaml]

Writes ``<figures_dir>/fig_5_1.png`` (per c1: x1, x2 versus time, and the phase portrait with the
sliding line s = c1 x1 + x2 = 0) and ``<metrics_dir>/ch5_smc.json`` with one entry per c1, keyed
``"c1_%g"`` (``c1_1``, ``c1_10``): ``c1``, ``t_reach`` (s), ``rate`` (fitted decay rate of x1 in
sliding, 1/s, to compare with c1 by 5.5), ``rate_rel_error`` ((rate - c1)/c1), ``x1_reach``,
``t_first_cross``, ``t_fit_start``, ``t_fit_end``, ``n_fit``, ``fit_time_constants``,
``boundary_layer``; plus ``K``, ``dt``, ``t_end``, ``x0``, ``eta_amplitude``, ``eta_frequency_hz``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from selfconf.chapters.ch05.smc_example import decay_rate, simulate_relay_smc
from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.io import save_figure, write_json
from selfconf.report.plotting import MEAS_COLOR, REF_COLOR, figure_path, subplots


def _plot(runs, K, path, max_points=20000):
    fig, axes = subplots(len(runs), 2, width=8.0, height=3.0 * len(runs), squeeze=False)
    for row, (c1, r, d) in enumerate(runs):
        ax, ph = axes[row]
        sl = slice(None, None, max(1, r["t"].size // max_points))  # decimated for drawing only
        t, x1, x2 = r["t"][sl], r["x1"][sl], r["x2"][sl]
        tag = f"({chr(97 + row)}) $c_1$ = {c1:g}"
        ax.plot(t, x1, color=MEAS_COLOR, label="$x_1$")
        ax.plot(t, x2, color=REF_COLOR, label="$x_2$")
        if np.isfinite(d["t_reach"]):
            ax.axvline(d["t_reach"], color="0.4", ls=":", lw=0.8, label=f"$t_r$ = {d['t_reach']:.3f} s")
        ax.set(xlabel="time [s]", ylabel="state", title=f"{tag}: states")
        ax.legend(loc="upper right")
        ph.plot(x1, x2, color=MEAS_COLOR, zorder=3, label="trajectory")
        (x_lo, x_hi), (y_lo, y_hi) = (x1.min(), x1.max()), (x2.min(), x2.max())
        mx, my = 0.08 * (x_hi - x_lo), 0.08 * (y_hi - y_lo)
        xs = np.array([x_lo - mx, x_hi + mx])
        ph.plot(xs, -c1 * xs, color="0.5", ls="--", lw=0.8, label="$s = c_1 x_1 + x_2 = 0$")
        xe = np.array([-1.0, 1.0]) * K / c1**2  # sliding exists where |c1^2 x1| <= K
        ph.plot(xe, -c1 * xe, color="0.75", lw=4, zorder=1, solid_capstyle="butt", label="sliding segment $|c_1^2 x_1| \\leq K$")
        ph.set(xlim=(x_lo - mx, x_hi + mx), ylim=(y_lo - my, y_hi + my), xlabel="$x_1$", ylabel="$x_2$",
               title=f"{tag}: phase portrait")
        ph.legend(loc="upper right")
    fig.tight_layout()
    save_figure(fig, path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    p = load_params(ap.parse_args(argv).params)
    c = p.ch5.smc
    metrics = {"K": c.K, "dt": c.dt, "t_end": c.t_end, "x0": list(c.x0),
               "eta_amplitude": c.eta_amplitude, "eta_frequency_hz": c.eta_frequency_hz}
    runs = []
    for c1 in c.c1_values:
        r = simulate_relay_smc(c1, c.K, c.x0, c.dt, c.t_end, c.eta_amplitude, c.eta_frequency_hz)
        d = decay_rate(r)
        metrics["c1_%g" % c1] = {"c1": c1, **d, "rate_rel_error": (d["rate"] - c1) / c1}
        runs.append((c1, r, d))
    _plot(runs, c.K, figure_path(p.figures_dir, "5.1"))
    write_json(Path(p.metrics_dir) / "ch5_smc.json", metrics)


if __name__ == "__main__":
    run_main(main)
