"""DVC stage: train NAF on one Chapter 9 case with one seed (Sec 9.4, Algorithm 2).

    python pipeline/ch9_train.py --case case4 --seed 0 [--params params.yaml]

The run is trained in its case's population (every seed of ``ch9.seeds`` in one process,
``selfconf.chapters.ch09.population``): the first of the case's stages to run trains them all into
``<data_dir>/ch9/.population/<case>/`` and each stage copies its own run out. Writes
``<data_dir>/ch9/train/<case>_s<seed>/`` (weights.npz, episodes.json, and checkpoints/ for
``ch9.checkpoint_case``) and ``<data_dir>/ch9/models/<case>_s<seed>/`` (model.zip,
replay_buffer.pkl). An interrupted population resumes from its cache; the wall time goes to
``<data_dir>/ch9/timings/`` (never hashed).
"""

from __future__ import annotations

from _run_args import parse_run

from selfconf.chapters.ch09.population import train_ch9_member
from selfconf.errors import run_main


def main(argv=None):
    p, case, seed = parse_run(__doc__, argv)
    train_ch9_member(p.ch9, case, seed, p.data_dir, save_checkpoints=case == p.ch9.checkpoint_case)


if __name__ == "__main__":
    run_main(main)
