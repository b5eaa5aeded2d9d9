"""DVC stage: Chapter 2 joint-space trajectories (Figs 2.9-2.11, Eqs 2.22-2.30).

    python pipeline/ch2_trajectories.py [--params params.yaml]

Writes ``<figures_dir>/fig_2_9.png`` (cubic), ``fig_2_10.png`` (quintic), ``fig_2_11.png`` (TVP)
and ``<metrics_dir>/ch2_trajectories.json``. All quantities are in degrees (deg, deg/s, deg/s^2),
as in the thesis figures. Metrics keys:

* ``cubic``/``quintic``: ``residual_position_deg``, ``residual_velocity_deg_s`` (and, quintic only,
  ``residual_acceleration_deg_s2``) -- the largest |sampled - imposed| boundary value at t=0 and
  t=t_f (2.23)/(2.25); ``acceleration_at_ends_deg_s2`` and ``max_abs_acceleration_deg_s2``.
* ``tvp``: ``residual_position_deg``, ``residual_velocity_deg_s``; ``t_c_sampled_s`` vs
  ``t_c_formula_s`` (2.28); ``qdd_c_sampled_deg_s2`` vs ``qdd_c_formula_deg_s2`` (2.29);
  ``qd_c_sampled_deg_s`` vs ``qd_c_deg_s``; ``bound_2_27_interval_deg_s`` and ``bound_2_27_holds``.
* ``n_samples``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from selfconf.config import load_params
from selfconf.control.trajectories import cubic, quintic, tvp, tvp_timing, tvp_timing_from_samples
from selfconf.errors import run_main
from selfconf.io import save_figure, write_json
from selfconf.report.plotting import REF_COLOR, figure_path, subplots


def _residuals(prof, bc, names):
    """Largest boundary residual per derivative order: bc[name] = (value at 0, value at t_f)."""
    return {name: max(abs(p[0] - bc[name][0]), abs(p[-1] - bc[name][1]))
            for name, p in zip(names, prof) if name in bc}


def _plot(t, prof, title, path):
    fig, axes = subplots(3, 1, width=5.5, height=6.0, sharex=True)
    labels = ("position [deg]", "velocity [deg/s]", "acceleration [deg/s$^2$]")
    for ax, y, lab in zip(axes, prof, labels):
        ax.plot(t, y, color=REF_COLOR)
        ax.set_ylabel(lab)
    axes[0].set_title(title)
    axes[-1].set_xlabel("time [s]")
    save_figure(fig, path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    p = load_params(ap.parse_args(argv).params)
    c, n = p.ch2, p.ch2.n_samples
    names = ("residual_position_deg", "residual_velocity_deg_s", "residual_acceleration_deg_s2")
    metrics = {"n_samples": n}

    cu, qu, tv = c.cubic, c.quintic, c.tvp
    t = np.linspace(0.0, cu.t_f, n)
    prof = cubic(cu.q_i_deg, cu.q_f_deg, cu.t_f, t, cu.qd_i_deg, cu.qd_f_deg)
    bc = {names[0]: (cu.q_i_deg, cu.q_f_deg), names[1]: (cu.qd_i_deg, cu.qd_f_deg)}
    metrics["cubic"] = {**_residuals(prof, bc, names), "acceleration_at_ends_deg_s2": [prof[2][0], prof[2][-1]],
                        "max_abs_acceleration_deg_s2": np.abs(prof[2]).max()}
    _plot(t, prof, f"Cubic: {cu.q_i_deg:g} -> {cu.q_f_deg:g} deg in {cu.t_f:g} s", figure_path(p.figures_dir, "2.9"))

    t = np.linspace(0.0, qu.t_f, n)
    prof = quintic(qu.q_i_deg, qu.q_f_deg, qu.t_f, t, qu.qd_i_deg, qu.qd_f_deg, qu.qdd_i_deg, qu.qdd_f_deg)
    bc = {names[0]: (qu.q_i_deg, qu.q_f_deg), names[1]: (qu.qd_i_deg, qu.qd_f_deg), names[2]: (qu.qdd_i_deg, qu.qdd_f_deg)}
    metrics["quintic"] = {**_residuals(prof, bc, names), "acceleration_at_ends_deg_s2": [prof[2][0], prof[2][-1]],
                          "max_abs_acceleration_deg_s2": np.abs(prof[2]).max()}
    _plot(t, prof, f"Quintic: {qu.q_i_deg:g} -> {qu.q_f_deg:g} deg in {qu.t_f:g} s", figure_path(p.figures_dir, "2.10"))

    t = np.linspace(0.0, tv.t_f, n)
    prof = tvp(tv.q_i_deg, tv.q_f_deg, tv.t_f, t, qd_c=tv.qd_c_deg)
    t_c, qdd_c = tvp_timing(tv.q_i_deg, tv.q_f_deg, tv.t_f, tv.qd_c_deg)
    t_c_s, qd_c_s, qdd_c_s = tvp_timing_from_samples(t, prof[0])
    span = abs(tv.q_f_deg - tv.q_i_deg)
    lo, hi = span / tv.t_f, 2.0 * span / tv.t_f
    metrics["tvp"] = {**_residuals(prof, {names[0]: (tv.q_i_deg, tv.q_f_deg), names[1]: (0.0, 0.0)}, names),
                      "t_c_formula_s": t_c, "t_c_sampled_s": t_c_s, "qdd_c_formula_deg_s2": qdd_c,
                      "qdd_c_sampled_deg_s2": qdd_c_s, "qd_c_deg_s": tv.qd_c_deg, "qd_c_sampled_deg_s": qd_c_s,
                      "bound_2_27_interval_deg_s": [lo, hi], "bound_2_27_holds": bool(lo < tv.qd_c_deg <= hi),
                      "max_abs_acceleration_deg_s2": np.abs(prof[2]).max()}
    _plot(t, prof, f"TVP: {tv.q_i_deg:g} -> {tv.q_f_deg:g} deg, cruise {tv.qd_c_deg:g} deg/s, {tv.t_f:g} s",
          figure_path(p.figures_dir, "2.11"))
    write_json(Path(p.metrics_dir) / "ch2_trajectories.json", metrics)


if __name__ == "__main__":
    run_main(main)
