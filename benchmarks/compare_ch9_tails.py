"""Pool the per-seed training tails of several ``bench_ch9_matrix.py`` results and compare the
two ways a population draws its random numbers, seed by seed:

* ``shared``: the pipeline's populations (``train_together``: members share torch's and numpy's
  global generators), the ``case`` grouping and the committed runs;
* ``member streams``: the ``balanced`` grouping (``NAF(member_seeds=...)``: each member's own
  streams, its bytes independent of its companions).

For one case, prints each group's seeds with their last-episodes mean return and collisions,
the group's mean, median and worst seed, and a two-sided Mann-Whitney U test of the two groups'
returns and of their collisions (scipy; exact for these sizes): a small p says the groupings
train that case differently, a large one only that these seeds cannot tell them apart. A seed
measured twice in one group (committed and re-run) is counted once, the committed run kept.
``--since shared:15 streams:23`` keeps only each group's seeds from that one on: a test on seeds
trained after a question arose, which the earlier seeds that raised it cannot bias.

    python benchmarks/compare_ch9_tails.py RESULT.json [RESULT.json ...] [--case case4]
        [--since GROUP:SEED ...] [--out FILE]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from statistics import mean, median

from scipy.stats import mannwhitneyu

#: Which group each grouping label of a results file belongs to.
GROUP = {"case": "shared", "committed": "shared", "balanced": "member streams"}
#: The groups' short names on the command line (``--since``).
SHORT = {"shared": "shared", "streams": "member streams"}


def pool(docs: list[dict], case: str) -> dict[str, dict[int, tuple[float, float]]]:
    """Per group, seed -> (tail return, tail collisions); the tails must be of one length."""
    tails = {d["tail"] for d in docs if case in d["tail_per_seed"]}
    if len(tails) > 1:
        raise ValueError(f"the files' tails differ ({sorted(tails)} episodes): compare like with like")
    out: dict[str, dict[int, tuple[float, float]]] = {g: {} for g in dict.fromkeys(GROUP.values())}
    for d in docs:
        for label, per_seed in sorted(d["tail_per_seed"].get(case, {}).items(), key=lambda kv: kv[0] != "committed"):
            group = out[GROUP[label]]
            for seed, (ret, coll) in zip(d["seeds"], per_seed):
                group.setdefault(int(seed), (float(ret), float(coll)))
    return out


def since(groups: dict[str, dict[int, tuple[float, float]]], first: dict[str, int]) -> dict[str, dict[int, tuple[float, float]]]:
    """Each group's seeds from ``first[group]`` on (a group not named keeps all)."""
    return {g: {s: v for s, v in seeds.items() if s >= first.get(g, s)} for g, seeds in groups.items()}


def parse_since(items: list[str]) -> dict[str, int]:
    """``["shared:15", "streams:23"]`` -> {"shared": 15, "member streams": 23}; a clear error otherwise."""
    out = {}
    for item in items:
        name, _, seed = item.partition(":")
        if name not in SHORT or not seed.lstrip("-").isdigit():
            raise ValueError(f"--since {item!r}: expected GROUP:SEED with GROUP one of {sorted(SHORT)} (e.g. shared:15)")
        out[SHORT[name]] = int(seed)
    return out


def compare(groups: dict[str, dict[int, tuple[float, float]]]) -> dict:
    """Summary per group and the rank tests between the two groups (None when one is empty)."""
    summary = {}
    for g, seeds in groups.items():
        rets = [r for r, _ in seeds.values()]
        colls = [c for _, c in seeds.values()]
        summary[g] = {"n": len(seeds), "per_seed": {str(s): list(v) for s, v in sorted(seeds.items())},
                      **({"mean": [mean(rets), mean(colls)], "median": [median(rets), median(colls)],
                          "worst": [min(rets), max(colls)]} if seeds else {})}
    a, b = (list(groups[g].values()) for g in groups)
    tests = None
    if a and b:
        tests = {what: float(mannwhitneyu([x[i] for x in a], [x[i] for x in b], alternative="two-sided").pvalue)
                 for i, what in enumerate(("return", "collisions"))}
    return {"groups": summary, "mann_whitney_p": tests}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", nargs="+", help="bench_ch9_matrix.py result files")
    ap.add_argument("--case", default="case4")
    ap.add_argument("--since", nargs="+", default=[], metavar="GROUP:SEED",
                    help="keep a group's seeds from SEED on (groups: shared, streams)")
    ap.add_argument("--out", default=None, help="also write the comparison here (JSON)")
    args = ap.parse_args(argv)
    try:
        first = parse_since(args.since)
    except ValueError as e:
        ap.error(str(e))
    docs = [json.loads(Path(p).read_text()) for p in args.results]
    if not any(args.case in d["tail_per_seed"] for d in docs):
        ap.error(f"no file has per-seed tails of {args.case!r} (files before bench_ch9_matrix kept them lack them)")
    result = compare(since(pool(docs, args.case), first))
    tail = next(d["tail"] for d in docs if args.case in d["tail_per_seed"])
    print(f"{args.case}: last {tail} training episodes per seed, mean return / collisions per episode"
          + "".join(f"; {g} seeds from {n} on" for g, n in first.items()))
    for g, s in result["groups"].items():
        print(f"  {g:<15} n = {s['n']:2d}: " + ", ".join(f"s{k} {v[0]:.0f} / {v[1]:.1f}" for k, v in s["per_seed"].items()))
        if s["n"]:
            print(f"  {'':<15} mean {s['mean'][0]:.0f} / {s['mean'][1]:.1f}, median {s['median'][0]:.0f} / "
                  f"{s['median'][1]:.1f}, worst seed {s['worst'][0]:.0f} / {s['worst'][1]:.1f}")
    if result["mann_whitney_p"] is not None:
        p = result["mann_whitney_p"]
        print(f"  Mann-Whitney U, two-sided: return p = {p['return']:.3f}, collisions p = {p['collisions']:.3f}")
    if args.out:
        Path(args.out).write_text(json.dumps({"case": args.case, "tail": tail, "files": args.results, "since": first, **result},
                                             indent=2, sort_keys=True) + "\n")


if __name__ == "__main__":
    main()
