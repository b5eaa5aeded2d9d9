"""DVC stage: the reward surfaces of Sec 9.2.3 (Figures 9.1 and 9.2), straight from Eqs (9.6)-(9.10).

    python pipeline/ch9_reward_surfaces.py [--params params.yaml]
"""

from __future__ import annotations

import argparse

from selfconf.chapters.ch09 import figures as F
from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.report.plotting import figure_path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    p = load_params(ap.parse_args(argv).params)
    F.fig_reward_section(p.ch9.reward, figure_path(p.figures_dir, "9.1"), obstacle_radius=p.ch9.scene.obstacle_radius)
    F.fig_reward_components(p.ch9.reward, figure_path(p.figures_dir, "9.2"))


if __name__ == "__main__":
    run_main(main)
