"""DVC stage: ten velocity profiles (Table 5.5, Fig 5.14).

    python pipeline/ch5_profiles.py [--params params.yaml]

Writes ``<metrics_dir>/ch5_profiles.json`` ({"rows": [...], "mean_d_eta1_pct", "mean_d_eta2_pct"})
and Figure 5.14.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from tqdm import tqdm

from selfconf.chapters.ch05 import figures as F
from selfconf.chapters.ch05.experiments import profile_rows
from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.io import write_json
from selfconf.report.plotting import figure_path


def _mean(rows, key):
    vals = [r[key] for r in rows if r[key] is not None]
    return float(np.mean(vals)) if vals else None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    p = load_params(ap.parse_args(argv).params)
    cfg = p.ch5.comau
    with tqdm(total=len(cfg.profiles.qdd_max), desc="Table 5.5 profiles") as bar:
        rows = profile_rows(cfg, progress=bar)
    write_json(Path(p.metrics_dir) / "ch5_profiles.json",
               {"rows": rows, "mean_d_eta1_pct": _mean(rows, "d_eta1_pct"),
                "mean_d_eta2_pct": _mean(rows, "d_eta2_pct")})
    F.fig_profiles(rows, figure_path(p.figures_dir, "5.14"))


if __name__ == "__main__":
    run_main(main)
