"""DVC stage: train the NAF switching block for one cost with one seed (Secs 6.3-6.4).

    python pipeline/ch6_train.py --cost 50 --seed 0 [--params params.yaml]

Writes ``<data_dir>/ch6/train/cost<cost>_s<seed>/`` (weights.npz, episodes.json) and
``<data_dir>/ch6/models/cost<cost>_s<seed>/`` (model.zip, replay_buffer.pkl). An interrupted run
resumes from ``<data_dir>/ch6/.resume/``; the wall time goes to ``<data_dir>/ch6/timings/``.
"""

from __future__ import annotations

from _run_args import parse_run

from selfconf.chapters.ch06.specs import run_spec
from selfconf.errors import run_main
from selfconf.rl import runs


def main(argv=None):
    p, cost, seed = parse_run(__doc__, argv, key="cost")
    runs.train(run_spec(p, cost, seed))


if __name__ == "__main__":
    run_main(main)
