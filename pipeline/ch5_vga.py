"""DVC stage: Case study 1, the 2-DoF arm with Variable Gear Actuators (Sec 5.5.1).

    python pipeline/ch5_vga.py [--params params.yaml]

Writes ``<data_dir>/ch5/vga.npz`` (logged signals), ``<metrics_dir>/ch5_vga.json``
({"T_dw", "run": summary + "sliding_tolerance"}) and Figures 5.4, 5.5, 5.6.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from selfconf.chapters.ch05 import figures as F
from selfconf.chapters.ch05.experiments import run_case, sliding_band
from selfconf.config import load_params
from selfconf.control.cases import vga_case
from selfconf.errors import run_main
from selfconf.io import save_npz, write_json
from selfconf.report.plotting import figure_path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    p = load_params(ap.parse_args(argv).params)
    cfg = p.ch5.vga
    setup = vga_case(cfg)
    res = run_case(setup, cfg.control, "sw", log_every=cfg.sim.log_every)
    run = dict(res.summary, sliding_tolerance=sliding_band(setup, cfg.control).tolist())
    write_json(Path(p.metrics_dir) / "ch5_vga.json", {"T_dw": cfg.control.switching.T_dw, "run": run})
    save_npz(Path(p.data_dir) / "ch5" / "vga.npz", **res.arrays())
    log = res.arrays()
    fd = p.figures_dir
    F.fig_tracking(log, figure_path(fd, "5.4"), "Fig 5.4: positions and velocities with references")
    F.fig_vga_switching(log, figure_path(fd, "5.5"), cfg.control.switching.P_up, cfg.control.switching.P_down)
    F.fig_sliding(log, figure_path(fd, "5.6"), "Fig 5.6: Sigma, s and phi", parts=True)


if __name__ == "__main__":
    run_main(main)
