"""DVC stage: one scenario's end-to-end policy from the home pose against the protocol's random
initial configuration (ours, D11.4), on the same scenes.

    python pipeline/ch11_start_probe.py --scenario A [--params params.yaml]

Every ``ch11.start_probe.target_every``-th target of the protocol grid, repetition 0's scenes; the
policies deployed in Sec 11.4 were trained from the home pose only (Chapter 10's Cases 6-7, Case C).
Writes ``<data_dir>/ch11/start_probe/<scenario>.npz``.
"""

from __future__ import annotations

import argparse

import numpy as np

from selfconf.chapters.ch11.protocol import STARTS, start_probe, start_probe_path
from selfconf.chapters.ch11.scenarios import scenario
from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.io import save_npz


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    ap.add_argument("--scenario", required=True)
    args = ap.parse_args(argv)
    p = load_params(args.params)
    scenario(p, args.scenario)  # a clear error for an unknown scenario
    res = start_probe(p, args.scenario)
    save_npz(start_probe_path(p, args.scenario), **res)
    print(f"{args.scenario} ({len(res['targets'])} targets):",
          "; ".join(f"{s} i_f {np.mean(res[f'{s}_i_f']):.2f}%, i_t {np.mean(res[f'{s}_i_t']):.3f} m" for s in STARTS))


if __name__ == "__main__":
    run_main(main)
