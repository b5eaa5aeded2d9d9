"""Command line shared by the Chapter 12 stages: ``--params`` and, for per-seed stages, ``--seed``."""

from __future__ import annotations

import argparse

from selfconf.config import Params, load_params


def parse(doc: str, argv=None, seed: bool = True) -> tuple[Params, int | None]:
    """(validated params, the ``--seed`` value or None) from a Chapter 12 stage's command line."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    if seed:
        ap.add_argument("--seed", type=int, required=True)
    args = ap.parse_args(argv)
    return load_params(args.params), (args.seed if seed else None)
