"""Wall time of Chapter 9's whole training matrix (``ch9.cases`` x ``ch9.seeds``) on ``--jobs``
cores, its runs grouped into populations two ways:

* ``case``: one population per case over its seeds, through the pipeline's own path
  (:func:`selfconf.rl.runs.train_together`, as ``ch9_train`` trains them: no member streams);
* ``balanced``: all runs in ``--jobs`` populations of near-equal size (in (case, seed) order),
  every member a ``NAF(member_seeds=...)`` member with its own streams, so that its bytes do not
  depend on its companions (``tests/test_naf_population.py``): the grouping issue 19 asks the
  pipeline to size to the cores.

Every population trains in its own process on one core (torch at one thread), ``--jobs`` at a
time, in a temporary folder that is removed afterwards: nothing under ``data/`` is read for
training or written. Prints, per grouping, the wall time of the matrix and of each population, the
aggregate env-steps/s, and the ratio of the groupings' wall times in the same run; and, per case,
the mean return and collision count of its members' last ``--tail`` training episodes beside the
committed runs' (``data/ch9/train/<run>/episodes.json``, trained under the repository's
``params.yaml``: with another ``--params`` that column compares unlike trainings), then each seed's, a check that the
grouping trains alike in distribution (the seeds spread widely: one avoids the obstacle, the next
collides in every episode). Writes ``benchmarks/results/ch9_matrix.json`` (timings: never hashed by DVC).

    python benchmarks/bench_ch9_matrix.py [--grouping balanced case] [--episodes 550] [--jobs 2]
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import shutil
import sys
import tempfile
import time
from pathlib import Path
from statistics import mean

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from tqdm import tqdm  # noqa: E402

from selfconf.chapters.ch09.specs import run_spec  # noqa: E402
from selfconf.config import load_params  # noqa: E402
from selfconf.rl.runs import population_key, train_together  # noqa: E402
from selfconf.rl.training import RunPaths, make_naf, train_population  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_population import cpu_name  # noqa: E402


def groups(cases: list[str], seeds: list[int], grouping: str, jobs: int) -> list[list[tuple[str, int]]]:
    """The populations of a grouping, each a list of (case, seed)."""
    runs = [(c, s) for c in cases for s in seeds]
    if grouping == "case":
        return [[(c, s) for s in seeds] for c in cases]
    n = min(jobs, len(runs))
    size, extra = divmod(len(runs), n)
    out, at = [], 0
    for i in range(n):
        take = size + (i < extra)
        out.append(runs[at:at + take])
        at += take
    return out


def _train(args: tuple) -> dict:
    """One population, in a worker process: its wall time and its members' episode rows."""
    params, episodes, grouping, members, work = args
    cfg = load_params(params).ch9
    cfg = cfg.model_copy(update={"episodes": episodes})
    specs = [run_spec(cfg, RunPaths(Path(work), c, s)) for c, s in members]
    (case, seed), size = members[0], len(members)
    folder = Path(work) / "population" / f"{case}_s{seed}+{size - 1}"
    t0 = time.perf_counter()
    if grouping == "case":
        rows = train_together(specs, folder / ".resume", progress=False)
    else:  # train_together's population with member streams on: it has no switch for them yet (adding
        # one changes a file every training stage depends on, which belongs with the trainings' re-run)
        seeds = [s.seed for s in specs]
        rows = train_population(
            [s.member(timings=False) for s in specs],
            lambda vec: make_naf(cfg.naf, vec, seeds[0], member_seeds=seeds, member_streams=True),
            population_key(specs), episodes=episodes, n_steps=cfg.env.n_steps, work_dir=folder / ".resume",
            checkpoint_every=cfg.eval.checkpoint_every, resume_every=cfg.resume_every, progress=False)
    seconds = time.perf_counter() - t0
    return {"members": [f"{c}_s{s}" for c, s in members], "seconds": seconds, "rows": rows}


def _tail(rows: list[dict], tail: int) -> tuple[float, float]:
    last = rows[-tail:]
    return mean(r["reward"] for r in last), mean(r["collisions"] for r in last)


def run_grouping(params: str, cases: list[str], seeds: list[int], grouping: str, episodes: int, jobs: int,
                 work: Path) -> dict:
    cfg = load_params(params).ch9
    pops = groups(cases, seeds, grouping, jobs)
    pops.sort(key=len, reverse=True)  # longest first
    tasks = [(params, episodes, grouping, members, str(work / grouping)) for members in pops]
    t0 = time.perf_counter()
    done = []
    with mp.get_context("spawn").Pool(jobs) as pool:
        for r in tqdm(pool.imap_unordered(_train, tasks), total=len(tasks), desc=f"{grouping}: populations"):
            done.append(r)
    wall = time.perf_counter() - t0
    runs = sum(len(p) for p in pops)
    steps = runs * episodes * cfg.env.n_steps
    return {"wall_s": wall, "populations": [{"members": r["members"], "seconds": r["seconds"]} for r in done],
            "runs": runs, "steps": steps, "steps_per_s": steps / wall,
            "rows": {name: rows for r in done for name, rows in zip(r["members"], r["rows"])}}


def committed_tail(name: str, episodes: int, tail: int) -> tuple[float, float] | None:
    """The committed run's last ``tail`` of its first ``episodes`` episodes (None when absent)."""
    path = ROOT / "data" / "ch9" / "train" / name / "episodes.json"
    if not path.exists():
        return None
    rows = json.loads(path.read_text())["episodes"][:episodes]
    return _tail(rows, tail)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default=str(ROOT / "params.yaml"))
    ap.add_argument("--grouping", nargs="+", choices=("case", "balanced"), default=["balanced", "case"])
    ap.add_argument("--episodes", type=int, default=None, help="per run (default: ch9.episodes)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--cases", nargs="+", default=None, help="some of ch9.cases (default: all)")
    ap.add_argument("--seeds", nargs="+", type=int, default=None,
                    help="training seeds per case (default: ch9.seeds; others have no committed column)")
    ap.add_argument("--tail", type=int, default=50, help="training episodes per run in the distribution check")
    ap.add_argument("--rows", action="store_true",
                    help="also write each run's per-episode return and collisions (its training curve)")
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "ch9_matrix.json"))
    args = ap.parse_args(argv)

    cfg = load_params(args.params).ch9
    cases = list(cfg.cases) if args.cases is None else args.cases
    unknown = sorted(set(cases) - set(cfg.cases))
    if unknown:
        ap.error(f"--cases {unknown}: ch9.cases has {sorted(cfg.cases)}")
    seeds = list(cfg.seeds) if args.seeds is None else args.seeds
    if len(set(seeds)) != len(seeds):
        ap.error(f"--seeds {seeds}: each seed once")
    episodes = cfg.episodes if args.episodes is None else args.episodes
    if episodes < 1 or args.jobs < 1:
        ap.error("--episodes and --jobs must be >= 1")
    tail = min(args.tail, episodes)
    work = Path(tempfile.mkdtemp(prefix="bench_ch9_matrix_"))
    results: dict[str, dict] = {}
    try:
        for g in args.grouping:  # the file is written after each grouping: a long run keeps what it measured
            results[g] = run_grouping(args.params, cases, seeds, g, episodes, args.jobs, work)
            report(results, cases, seeds, episodes, cfg.env.n_steps, tail, args.jobs, Path(args.out), args.rows)
    finally:
        shutil.rmtree(work, ignore_errors=True)


def report(results: dict[str, dict], cases: list[str], seeds: list[int], episodes: int, n_steps: int, tail: int,
           jobs: int, out: Path, rows: bool = False) -> None:
    """Print the groupings measured so far and write them to ``out`` (with ``rows`` also each run's
    per-episode return and collisions, per grouping)."""
    print(f"Chapter 9 matrix: {len(cases)} cases x {len(seeds)} seeds x {episodes} episodes of "
          f"{n_steps} steps, {jobs} jobs ({cpu_name()})")
    for g, r in results.items():
        sizes = sorted({len(p["members"]) for p in r["populations"]})
        print(f"{g:<9}: {len(r['populations'])} populations of {'/'.join(map(str, sizes))}, wall "
              f"{r['wall_s']:8.1f} s ({r['wall_s'] / 60:.1f} min), {r['steps_per_s']:7.0f} env-steps/s; "
              "populations (s) "
              + ", ".join(f"{p['seconds']:.0f}" for p in sorted(r["populations"], key=lambda p: p["members"])))
    if "case" in results and "balanced" in results:
        print(f"ratio wall case / balanced: {results['case']['wall_s'] / results['balanced']['wall_s']:.2f}")
    print(f"last {tail} training episodes per case, mean over its seeds (return, collisions), then per seed:")
    check, per_seed = {}, {}
    for case in cases:
        line, seeds_of = {}, {}
        for g, r in results.items():
            seeds_of[g] = [list(_tail(r["rows"][f"{case}_s{s}"], tail)) for s in seeds]
        ref = [committed_tail(f"{case}_s{s}", episodes, tail) for s in seeds]
        if all(t is not None for t in ref):
            seeds_of["committed"] = [list(t) for t in ref]
        for g, tails in seeds_of.items():
            line[g] = [mean(t[0] for t in tails), mean(t[1] for t in tails)]
        check[case], per_seed[case] = line, seeds_of
        print(f"  {case:<18} " + "  ".join(f"{g} {v[0]:10.0f} {v[1]:6.1f}" for g, v in line.items()))
        for g, tails in seeds_of.items():  # the seeds' spread: one seed can avoid the obstacle and the next not
            print(f"    {g:<10} per seed: " + ", ".join(f"{t[0]:.0f} / {t[1]:.1f}" for t in tails))
    doc = {"cpu": cpu_name(), "jobs": jobs, "episodes": episodes, "n_steps": n_steps, "cases": cases,
           "seeds": seeds, "tail": tail, "tail_check": check, "tail_per_seed": per_seed,
           "groupings": {g: {k: v for k, v in r.items() if k != "rows"} for g, r in results.items()}}
    if rows:
        doc["curves"] = {g: {name: {"reward": [e["reward"] for e in runs], "collisions": [e["collisions"] for e in runs]}
                             for name, runs in r["rows"].items()} for g, r in results.items()}
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(doc, indent=2, sort_keys=True) + "\n")


if __name__ == "__main__":
    main()
