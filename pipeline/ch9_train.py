"""DVC stage: train NAF on one Chapter 9 case with one seed (Sec 9.4, Algorithm 2).

    python pipeline/ch9_train.py --case case4 --seed 0 [--params params.yaml]

Writes ``<data_dir>/ch9/train/<case>_s<seed>/`` (weights.npz, episodes.json, and checkpoints/
for ``ch9.checkpoint_case``) and ``<data_dir>/ch9/models/<case>_s<seed>/`` (model.zip,
replay_buffer.pkl). An interrupted run resumes from ``<data_dir>/ch9/.resume/``; the wall time goes
to ``<data_dir>/ch9/timings/`` (never hashed).
"""

from __future__ import annotations

import argparse

from selfconf.config import load_params
from selfconf.rl.training import RunPaths, train


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    ap.add_argument("--case", required=True)
    ap.add_argument("--seed", type=int, required=True)
    args = ap.parse_args(argv)
    cfg = load_params(args.params)
    paths = RunPaths(cfg.data_dir, args.case, args.seed)
    train(cfg.ch9, args.case, args.seed, paths.train, paths.models, paths.work,
          save_checkpoints=args.case == cfg.ch9.checkpoint_case, timings_path=paths.timings)


if __name__ == "__main__":
    main()
