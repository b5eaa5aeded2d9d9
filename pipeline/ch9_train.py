"""DVC stage: train NAF on one Chapter 9 case with one seed (Sec 9.4, Algorithm 2).

    python pipeline/ch9_train.py --case case4 --seed 0 [--params params.yaml]

Writes ``<data_dir>/ch9/train/<case>_s<seed>/`` (weights.npz, episodes.json, and checkpoints/
for ``ch9.checkpoint_case``) and ``<data_dir>/ch9/models/<case>_s<seed>/`` (model.zip,
replay_buffer.pkl). An interrupted run resumes from ``<data_dir>/ch9/.resume/``; the wall time goes
to ``<data_dir>/ch9/timings/`` (never hashed).
"""

from __future__ import annotations

from _run_args import parse_run

from selfconf.rl.training import RunPaths, train


def main(argv=None):
    p, case, seed = parse_run(__doc__, argv)
    paths = RunPaths(p.data_dir, case, seed)
    train(p.ch9, case, seed, paths.train, paths.models, paths.work,
          save_checkpoints=case == p.ch9.checkpoint_case, timings_path=paths.timings)


if __name__ == "__main__":
    main()
