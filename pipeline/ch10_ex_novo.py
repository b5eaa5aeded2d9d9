"""DVC stage: one Table 10.2 training from scratch (Sec 10.2), a new case ex novo.

    python pipeline/ch10_ex_novo.py --case case5 --seed 0 [--params params.yaml]

The run is trained in its case's population (every seed of ``ch10.table_10_2_seeds`` in one
process, ``selfconf.chapters.ch10.population``): the first of the case's stages to run trains them
all into ``<data_dir>/ch10/.population/<case>_ex_novo/`` and each stage copies its own run out.
Writes ``<data_dir>/ch10/train/<case>_ex_novo_s<seed>/`` and ``models/<case>_ex_novo_s<seed>/`` as
a Chapter 9 training.
"""

from __future__ import annotations

from _run_args import parse_run

from selfconf.chapters.ch10.population import train_ex_novo_member
from selfconf.chapters.ch10.transfer import source_of
from selfconf.errors import run_main


def main(argv=None):
    p, case, seed = parse_run(__doc__, argv)
    source_of(p, case)  # a case of ch10.table_10_2, or an error naming them
    train_ex_novo_member(p, case, seed)


if __name__ == "__main__":
    run_main(main)
