"""DVC stage: one Chapter 10 transfer training (Sec 10.1, Table 10.1).

    python pipeline/ch10_transfer.py --mode experience --seed 0 [--params params.yaml]

Trains ``ch10.table_10_1.target`` (Case 4) with ``ch9``'s settings, starting from run
``<source>_s<seed>`` of Chapter 9 (Case 3) by model, experience or both. The run is trained in its
mode's population (every seed of ``ch10.seeds`` in one process, member k starting from
``<source>_s<k's seed>``, ``selfconf.chapters.ch10.population``): the first of the mode's stages to
run trains them all into ``<data_dir>/ch10/.population/<target>_from_<source>_<mode>/`` and each
stage copies its own run out. Writes
``<data_dir>/ch10/train/<target>_from_<source>_<mode>_s<seed>/`` (weights.npz, episodes.json) and
``models/`` (model.zip, replay_buffer.pkl); the wall time goes to ``<data_dir>/ch10/timings/``.
"""

from __future__ import annotations

from _run_args import parse_run

from selfconf.chapters.ch10.population import train_run
from selfconf.errors import run_main


def main(argv=None):
    p, mode, seed = parse_run(__doc__, argv, key="mode")
    t = p.ch10.table_10_1
    if mode not in t.modes:
        raise SystemExit(f"--mode {mode!r} is not one of ch10.table_10_1.modes {list(t.modes)}")
    train_run(p, t.target, t.source, mode, seed)


if __name__ == "__main__":
    run_main(main)
