"""DVC stage `report`: metrics + claims + thesis values -> ``thesis_tables.md``.

Usage: ``python pipeline/report.py [--params params.yaml]``
Writes ``report.output`` of params.yaml; reads ``report.claims``, ``report.reference``,
``report.deviations`` and ``metrics_dir``.
"""

from __future__ import annotations

import argparse

from selfconf import thesis_tables
from selfconf.config import load_params
from selfconf.errors import run_main


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--params", default="params.yaml", help="parameters file (default: params.yaml)")
    args = parser.parse_args(argv)
    params = load_params(args.params)
    out = thesis_tables.write(params.report, params.metrics_dir, params.report.deviations)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    run_main(main)
