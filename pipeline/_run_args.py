"""Command line shared by the per-run stages: ``--params``, the run key (``--case`` for Chapter 9,
``--cost`` for Chapter 6) and ``--seed``."""

from __future__ import annotations

import argparse

from selfconf.config import Params, load_params


def parse_run(doc: str, argv=None, key: str = "case") -> tuple[Params, str, int]:
    """(validated params, the ``--<key>`` value as written, seed) from a per-run stage's command line."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    ap.add_argument(f"--{key}", required=True)
    ap.add_argument("--seed", type=int, required=True)
    args = ap.parse_args(argv)
    return load_params(args.params), getattr(args, key), args.seed
