"""Command line shared by the per-run Chapter 9 stages: ``--params``, ``--case``, ``--seed``."""

from __future__ import annotations

import argparse

from selfconf.config import Params, load_params


def parse_run(doc: str, argv=None) -> tuple[Params, str, int]:
    """(validated params, case, seed) from the command line of a per-run stage."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    ap.add_argument("--case", required=True)
    ap.add_argument("--seed", type=int, required=True)
    args = ap.parse_args(argv)
    return load_params(args.params), args.case, args.seed
