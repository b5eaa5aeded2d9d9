"""DVC stage: validate one trained switching policy (Sec 6.4, Figures 6.5-6.6).

    python pipeline/ch6_eval.py --cost 50 --seed 0 [--params params.yaml]

Runs the greedy policy on the validation trajectories of ``ch6.validation`` and writes
``<data_dir>/ch6/eval/cost<cost>_s<seed>.json`` (per trajectory: reward, fraction centralized,
switches, reward terms) and ``.npz`` (the figure trajectory's decisions and simulation trace).
"""

from __future__ import annotations

from _run_args import parse_run
from tqdm import tqdm

from selfconf.chapters.ch06.specs import parse_cost, run_spec, validate, validation_set
from selfconf.errors import run_main
from selfconf.io import save_npz, write_json
from selfconf.rl.runs import greedy


def main(argv=None):
    p, cost_text, seed = parse_run(__doc__, argv, key="cost")
    cost = parse_cost(p, cost_text)
    spec = run_spec(p, cost_text, seed)
    paths, model = spec.paths, spec.load()
    with tqdm(total=len(validation_set(p)), desc=f"validate cost {cost_text} seed {seed}", leave=False) as bar:
        summary, arrays = validate(p, cost, greedy(model), progress=bar)
    write_json(paths.eval, {"cost": cost, "seed": seed, **summary})
    save_npz(paths.trace, **arrays)


if __name__ == "__main__":
    run_main(main)
