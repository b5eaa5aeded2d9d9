"""DVC stage: how Table 5.4 (Example 1, joint 1) moves with the Comau choices the thesis leaves open.

    python pipeline/ch5_sensitivity.py [--params params.yaml]

Variants: rotor inertias J_m scaled by ``ch5.comau.sensitivity.J_m_scale`` (D5.5), g on the gamma_4
term of (A.5) (D5.3) and the other zero pose (D5.4). Writes ``<metrics_dir>/ch5_sensitivity.json``
({"example", "rows": [{variant, e_rms_*, tau_rms_*, eta1_rms_dec, eta2_rms_cen, switch_times_sw}]}).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from tqdm import tqdm

from selfconf.chapters.ch05.experiments import sensitivity_rows, sensitivity_variants
from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.io import write_json


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    p = load_params(ap.parse_args(argv).params)
    cfg = p.ch5.comau
    with tqdm(total=len(sensitivity_variants(cfg)), desc="Comau sensitivity") as bar:
        rows = sensitivity_rows(cfg, "ex1", progress=bar)
    write_json(Path(p.metrics_dir) / "ch5_sensitivity.json", {"example": "ex1", "rows": rows})


if __name__ == "__main__":
    run_main(main)
