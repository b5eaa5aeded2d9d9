"""DVC stage: Case study 2, Comau Smart3-S2 Examples 1 and 2 (Sec 5.5.2, Table 5.4).

    python pipeline/ch5_comau.py [--params params.yaml]

For each example of ``ch5.comau.examples``, runs switched / decentralized-only / centralized-only
ISM. Writes ``<data_dir>/ch5/comau_<ex>_sw.npz``, ``<metrics_dir>/ch5_comau.json``
({ex: {"t_inversion", "T_dw", "sw", "dec", "cen"}}) and Figures 5.7-5.13.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from selfconf.chapters.ch05 import figures as F
from selfconf.chapters.ch05.experiments import comau_table
from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.io import save_npz, write_json
from selfconf.report.plotting import figure_path

#: Thesis figure numbers of each example: references, Sigma, panel, and (ex1 only) vel/acc.
FIGURES = {"ex1": {"refs": "5.7", "sigma": "5.8", "panel": "5.9", "vel": "5.10"},
           "ex2": {"refs": "5.11", "sigma": "5.13", "panel": "5.12"}}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    p = load_params(ap.parse_args(argv).params)
    cfg = p.ch5.comau
    sw_cfg = cfg.control.switching
    metrics = {}
    for name, ex in cfg.examples.items():
        setup, runs = comau_table(cfg, name, log_every=cfg.sim.log_every)
        metrics[name] = {"t_inversion": ex.t_inversion, "T_dw": sw_cfg.T_dw,
                         **{mode: r.summary for mode, r in runs.items()}}
        log = runs["sw"].arrays()
        save_npz(Path(p.data_dir) / "ch5" / f"comau_{name}_sw.npz", **log)
        figs = FIGURES.get(name)
        if figs is None:
            continue
        fd = p.figures_dir
        tag = f"Example {name[2:]}"
        F.fig_references(log, figure_path(fd, figs["refs"]), f"Fig {figs['refs']}: joint references, {tag}")
        F.fig_sliding(log, figure_path(fd, figs["sigma"]), f"Fig {figs['sigma']}: Sigma_j, {tag}")
        F.fig_comau_panel(log, figure_path(fd, figs["panel"]), setup.robot.fk(log["q"]),
                          setup.robot.fk(log["qr"]), sw_cfg.P_up, sw_cfg.P_down,
                          f"Fig {figs['panel']}: {tag} (switched structure)")
        if "vel" in figs:
            F.fig_tracking(log, figure_path(fd, figs["vel"]), f"Fig {figs['vel']}: velocity and acceleration, {tag}",
                           derivative="qd")
    write_json(Path(p.metrics_dir) / "ch5_comau.json", metrics)


if __name__ == "__main__":
    run_main(main)
