"""Throughput of the compiled switched ISM closed loop against the same code as plain Python.

Usage (from the repository root)::

    PYTHONPATH=. python benchmarks/bench_ism_core.py [--params params.yaml] [--repeat 3]
                                                      [--plain-steps 20000] [--method ism]

What it measures:

* compiled: ``simulate`` (numba) on Comau Example 1, the whole reference (15 s at dt = 5e-5 s,
  300,000 steps, switched mode, the stage's ``log_every``), after one warm-up call on a short
  slice so that JIT compilation / cache loading is excluded; best of ``--repeat`` runs;
* plain: the very same ``simulate`` call in a subprocess started with ``NUMBA_DISABLE_JIT=1``
  (every ``@njit`` kernel runs as ordinary Python/numpy), on the first ``--plain-steps`` steps of
  the same reference (the plain loop is a few hundred times slower); one run;
* the ratio compiled / plain of steps per second, both measured in this invocation, and a
  correctness check: the compiled run of the same short slice gives the same RMS error.

Steps per second depend on the machine; only the ratio is meant to travel. Takes well under
2 minutes.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from selfconf.chapters.ch05.experiments import run_case  # noqa: E402
from selfconf.config import load_params  # noqa: E402
from selfconf.control.cases import comau_example  # noqa: E402
from selfconf.control.switched import Reference  # noqa: E402


def _setup(params_path: str, n_steps: int | None = None):
    cfg = load_params(params_path).ch5.comau
    setup = comau_example(cfg, "ex1")
    if n_steps is not None:
        r = setup.reference
        ref = Reference(*(np.ascontiguousarray(a[:n_steps]) for a in (r.q, r.qd, r.qdd)))
        setup = dataclasses.replace(setup, reference=ref)
    return cfg, setup


def _timed_run(cfg, setup, method: str) -> tuple[float, dict]:
    t0 = time.perf_counter()
    res = run_case(setup, cfg.control, "sw", method, log_every=cfg.sim.log_every)
    return time.perf_counter() - t0, res.summary


def child(args) -> None:
    """Runs under NUMBA_DISABLE_JIT=1: print {"steps", "seconds", "e_rms"} as JSON."""
    import types

    from selfconf.control import switched
    from selfconf.robots import planar

    compiled = [f.__name__ for f in (switched.simulate_core, planar.link_terms, planar.solve_spd)
                if not isinstance(f, types.FunctionType)]
    cfg, setup = _setup(args.params, args.plain_steps)
    wall, summary = _timed_run(cfg, setup, args.method)
    print(json.dumps({"steps": setup.reference.q.shape[0], "seconds": wall, "e_rms": summary["e_rms"],
                      "jit_disabled": os.environ.get("NUMBA_DISABLE_JIT") == "1" and not compiled}))


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default=str(ROOT / "params.yaml"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--plain-steps", type=int, default=20_000)
    ap.add_argument("--method", choices=("ism", "adrc"), default="ism")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        child(args)
        return

    cfg, setup = _setup(args.params)
    n_full = setup.reference.q.shape[0]
    _, short = _setup(args.params, args.plain_steps)

    t0 = time.perf_counter()
    _timed_run(cfg, short, args.method)  # warm-up: JIT compile or cache load
    warm = time.perf_counter() - t0
    times = [_timed_run(cfg, setup, args.method)[0] for _ in range(args.repeat)]
    best = min(times)
    compiled_sps = n_full / best
    _, short_summary = _timed_run(cfg, short, args.method)

    env = {**os.environ, "NUMBA_DISABLE_JIT": "1", "PYTHONPATH": str(ROOT)}
    cmd = [sys.executable, str(Path(__file__).resolve()), "--child", "--params", args.params,
           "--plain-steps", str(args.plain_steps), "--method", args.method]
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True, cwd=ROOT)
    plain = json.loads(out.stdout.strip().splitlines()[-1])
    if not plain["jit_disabled"]:
        raise SystemExit("the plain-Python subprocess did not run with NUMBA_DISABLE_JIT=1")
    plain_sps = plain["steps"] / plain["seconds"]
    agree = float(np.max(np.abs(np.array(plain["e_rms"]) - np.array(short_summary["e_rms"]))
                         / np.abs(np.array(short_summary["e_rms"]))))

    print(f"Comau Example 1, mode sw, method {args.method}, dt = {setup.dt:g} s")
    print(f"warm-up (JIT compile or cache load, {args.plain_steps} steps): {warm:.3f} s")
    print(f"compiled : {n_full} steps, best of {args.repeat}: {best:.3f} s "
          f"(runs {', '.join(f'{t:.3f}' for t in times)} s) -> {compiled_sps:,.0f} steps/s")
    print(f"plain    : {plain['steps']} steps, NUMBA_DISABLE_JIT=1: {plain['seconds']:.3f} s "
          f"-> {plain_sps:,.0f} steps/s")
    print(f"ratio compiled / plain: {compiled_sps / plain_sps:,.0f}x")
    print(f"same result on the {plain['steps']}-step slice: max relative difference of e_rms {agree:.1e}")


if __name__ == "__main__":
    main()
