"""DVC stage: ISM vs ESO-based ADRC on Example 1 (Sec 5.6, Table 5.6).

    python pipeline/ch5_adrc.py [--params params.yaml]

Writes ``<metrics_dir>/ch5_adrc.json`` ({"ex1": {"sw", "dec", "cen"}}) with the ADRC runs.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from selfconf.chapters.ch05.experiments import comau_table
from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.io import write_json


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    p = load_params(ap.parse_args(argv).params)
    cfg = p.ch5.comau
    _, runs = comau_table(cfg, "ex1", method="adrc", log_every=cfg.sim.log_every)
    write_json(Path(p.metrics_dir) / "ch5_adrc.json", {"ex1": {m: r.summary for m, r in runs.items()}})


if __name__ == "__main__":
    run_main(main)
