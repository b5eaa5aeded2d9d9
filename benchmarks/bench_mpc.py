"""Per-step solve time of the MPC of Sec 12.4 against one forward pass of the DRL policy (Sec 12.5).

Usage (from the repository root)::

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_mpc.py [--params params.yaml] [--steps 200]

What it measures, in one run on one core:

* the MPC (:class:`selfconf.mpc.teleop_mpc.TeleopMPC` with ``ch12.mpc``, Table 12.1's c1 and c2,
  t_s = 50 ms) in a kinematic closed loop q_{t+1} = q_t + t_s u_t ((12.5c) itself) from the home
  configuration, the reference sweeping left-right across the box at varying height (ours: a
  stand-in for the operator of Sec 12.3, so that the box constraints of (12.5d) become active);
  the wall time of each ``act`` (``last_stats['solve_s']``), with qpOASES and with OSQP;
* one forward pass (batch 1, ``torch.no_grad``) of a 15-input MLP with two hidden layers of 128
  ReLU units and 6 outputs: the size of the DRL policy's action head for the state (12.1)
  (q 6, p_e 3, p* 3, p_o 3), in torch with one thread;
* the ratios MPC median / DRL forward median (the thesis' claim of Sec 12.5: DRL computes faster).

Writes ``benchmarks/results/mpc_time.json``: ``mpc_qpoases_s`` and ``mpc_osqp_s`` (medians),
``drl_forward_s`` (median), ``ratio_qpoases``, ``ratio_osqp``, ``steps`` (plus means, p99 and failure
counts). Times depend on the machine and its load: only the ratios are meant to travel. ~10 s.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from selfconf.config import load_params  # noqa: E402
from selfconf.io import write_json  # noqa: E402
from selfconf.mpc.teleop_mpc import TeleopMPC  # noqa: E402
from selfconf.robots import ur5  # noqa: E402

RESULTS = ROOT / "benchmarks" / "results" / "mpc_time.json"


def sweep_reference(t: float) -> np.ndarray:
    """Left-right sweep across the box, height varying (ours), m."""
    return np.array([0.45 * np.sin(2 * np.pi * t / 7.0),
                     0.42 + 0.05 * np.sin(2 * np.pi * t / 5.0),
                     0.05 + 0.15 * np.sin(2 * np.pi * t / 11.0)])


def mpc_times(c12, qpsol: str, steps: int) -> dict:
    mpc = TeleopMPC(c12.mpc.model_copy(update={"qpsol": qpsol}), c12.reward, c12.scene,
                    c12.env.control_dt, bound=c12.env.action_bound)
    dt = c12.env.control_dt
    q = ur5.home_qpos()
    mpc.reset(q)
    mpc.act(q, sweep_reference(0.0))          # first call: solver set-up (qpOASES cold start)
    mpc.reset(q)
    times, failures, fallbacks, viol = [], 0, 0, 0.0
    for k in range(steps):
        u = mpc.act(q, sweep_reference(k * dt))
        st = mpc.last_stats
        times.append(st["solve_s"])
        failures += int(st["qp_failed"])
        fallbacks += int(st["fallback"])
        viol = max(viol, st["violation"])
        q = q + dt * u
    t = np.array(times)
    return {"median_s": float(np.median(t)), "mean_s": float(t.mean()),
            "p99_s": float(np.percentile(t, 99)), "max_s": float(t.max()),
            "qp_failures": failures, "fallbacks": fallbacks, "max_violation": viol}


def drl_forward_s(n: int = 5000) -> float:
    import torch
    from torch import nn

    torch.set_num_threads(1)
    torch.manual_seed(0)
    net = nn.Sequential(nn.Linear(15, 128), nn.ReLU(), nn.Linear(128, 128), nn.ReLU(),
                        nn.Linear(128, 6)).eval()
    x = torch.zeros(1, 15)
    t = np.empty(n)
    with torch.no_grad():
        for _ in range(200):
            net(x)
        for i in range(n):
            t0 = time.perf_counter()
            net(x)
            t[i] = time.perf_counter() - t0
    return float(np.median(t))


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default=str(ROOT / "params.yaml"))
    ap.add_argument("--steps", type=int, default=200)
    args = ap.parse_args(argv)
    c12 = load_params(args.params).ch12

    drl = drl_forward_s()
    res = {qpsol: mpc_times(c12, qpsol, args.steps) for qpsol in ("qpoases", "osqp")}
    out = {
        "mpc_qpoases_s": res["qpoases"]["median_s"],
        "mpc_osqp_s": res["osqp"]["median_s"],
        "drl_forward_s": drl,
        "ratio_qpoases": res["qpoases"]["median_s"] / drl,
        "ratio_osqp": res["osqp"]["median_s"] / drl,
        "steps": args.steps,
        "detail": res,
    }
    for qpsol, r in res.items():
        print(f"MPC {qpsol:8s} per step: median {1e3 * r['median_s']:.2f} ms, mean {1e3 * r['mean_s']:.2f} ms, "
              f"p99 {1e3 * r['p99_s']:.2f} ms, max {1e3 * r['max_s']:.2f} ms "
              f"(QP failures {r['qp_failures']}, fallbacks {r['fallbacks']}, "
              f"max plan violation {r['max_violation']:.1e})")
    print(f"DRL forward (15-128-128-6 MLP, batch 1): median {1e6 * drl:.1f} us")
    print(f"ratio MPC / DRL: qpOASES {out['ratio_qpoases']:.0f}x, OSQP {out['ratio_osqp']:.0f}x")
    write_json(RESULTS, out)
    print(f"wrote {RESULTS.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
