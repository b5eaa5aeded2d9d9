"""DVC stage: train the NAF switching block for one cost with one seed (Secs 6.3-6.4).

    python pipeline/ch6_train.py --cost 50 --seed 0 [--params params.yaml]

The run is trained in its cost's population (every seed of ``ch6.seeds`` in one process,
``selfconf.chapters.ch06.population``): the first of the cost's stages to run trains them all into
``<data_dir>/ch6/.population/cost<cost>/`` and each stage copies its own run out. Writes
``<data_dir>/ch6/train/cost<cost>_s<seed>/`` (weights.npz, episodes.json) and
``<data_dir>/ch6/models/cost<cost>_s<seed>/`` (model.zip, replay_buffer.pkl). An interrupted
population resumes from its cache; the wall time goes to ``<data_dir>/ch6/timings/``.
"""

from __future__ import annotations

from _run_args import parse_run

from selfconf.chapters.ch06.population import train_ch6_member
from selfconf.errors import run_main


def main(argv=None):
    p, cost, seed = parse_run(__doc__, argv, key="cost")
    train_ch6_member(p, cost, seed)


if __name__ == "__main__":
    run_main(main)
