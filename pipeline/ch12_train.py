"""DVC stage: train the NAF teleoperation agent of Chapter 12 with one seed (Sec 12.3, Table 12.1).

    python pipeline/ch12_train.py --seed 0 [--params params.yaml]

Reads the training bags ``<data_dir>/ch12/operator/train/``; writes ``<data_dir>/ch12/train/drl_s<seed>/``
(weights.npz, episodes.json) and ``<data_dir>/ch12/models/drl_s<seed>/`` (model.zip,
replay_buffer.pkl). The seeds of ``ch12.seeds`` train as one population
(``selfconf.chapters.ch12.population``): the first seed's stage trains them all into
``<data_dir>/ch12/.population/drl/`` and each stage copies its own run out; an interrupted
population resumes from there.
"""

from __future__ import annotations

from _ch12 import parse

from selfconf.chapters.ch12.bags import read_set
from selfconf.chapters.ch12.population import train_ch12_member
from selfconf.chapters.ch12.specs import operator_dir
from selfconf.errors import run_main


def main(argv=None):
    p, seed = parse(__doc__, argv)
    recordings = read_set(operator_dir(p.data_dir, "train"), p.ch12.operator)
    train_ch12_member(p, recordings, seed)


if __name__ == "__main__":
    run_main(main)
