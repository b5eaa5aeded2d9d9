"""DVC stage: the DRL-against-MPC experiments of Sec 12.5 (Tables 12.2-12.3, Figures 12.4-12.7).

    python pipeline/ch12_experiments.py [--params params.yaml]

Set 1: the agent (training seed ``ch12.eval.experiment_seed``) runs live on each reference of
``<data_dir>/ch12/operator/experiments/`` (the operator signal streamed at 20 Hz: the controller
sees one new sample per step); the reference it received is recorded as a bag and the MPC then
runs on the recording. Set 2: the MPC runs live on the faster references of ``.../fast/``, the
agent on the recording. Table 12.2 is Set 1 (both controllers on the same 25 references).

Writes ``<data_dir>/ch12/experiments/``: ``set1.json`` / ``set2.json`` (per run and controller:
R_n, R̂_n, collisions, ...), ``set1_traces.npz`` / ``set2_traces.npz`` (run 0 of each set, both
controllers: Figures 12.4-12.7) and the recorded bags ``set1_recorded/`` / ``set2_recorded/``.
The per-step compute time of each controller goes to ``<data_dir>/ch12/timings/experiments.json``
(never hashed).
"""

from __future__ import annotations

from pathlib import Path

from _ch12 import parse

from selfconf.chapters.ch12.experiments import experiment_set, experiments_dir
from selfconf.chapters.ch12.specs import load_policy, run_paths
from selfconf.errors import run_main
from selfconf.io import save_npz, write_json
from selfconf.rl.training import WEIGHTS


def main(argv=None):
    p, _ = parse(__doc__, argv, seed=False)
    c = p.ch12
    seed = c.eval.experiment_seed
    policy = load_policy(c, run_paths(p.data_dir, seed).train / WEIGHTS, seed)
    out = experiments_dir(p.data_dir)
    timings = {}
    for name, live, source in (("set1", "drl", "experiments"), ("set2", "mpc", "fast")):
        result, traces, seconds = experiment_set(p, policy, name, live, source)
        write_json(out / f"{name}.json", result)
        save_npz(out / f"{name}_traces.npz", **traces)
        timings[name] = seconds
    write_json(Path(p.data_dir) / "ch12" / "timings" / "experiments.json", timings)


if __name__ == "__main__":
    run_main(main)
