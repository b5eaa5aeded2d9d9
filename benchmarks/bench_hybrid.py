"""Chapter 11 timings: SBL with and without the obstacle (Figure 11.1, C11.plan), APF against the
DRL policy per control step (Sec 11.4.3, C11.apf), and the evaluation protocol's speed.

Usage (from the repository root)::

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_hybrid.py [--params params.yaml] [--problems 100]

What it measures, in one run on one core:

* the planning study of :mod:`selfconf.chapters.ch11.study` (``ch11.planning_problems`` problems): wall
  time of each SBL query with the obstacle in the validity checker and without it;
* per control step in Case C's scene: the APF torque law over the 10 physics steps of a control step
  (:func:`selfconf.planning.apf.APF.torque` only) against the Case C policy's action mu(x) on the
  same states: its network's forward pass (batch 1, ``torch.no_grad``), and SB3's ``predict``
  (with its input conversion overhead);
* evaluation throughput: control steps per second of one episode run alone against
  ``ch11.protocol.batch`` episodes side by side (:func:`selfconf.chapters.ch11.protocol.run_episodes`),
  end-to-end and hybrid, and the full protocol's time at that rate on the cores of this machine.

Writes ``benchmarks/results/ch11_time.json`` (read by ``ch11_summary`` for Figure 11.1 and by the
C11.plan / C11.apf verdicts). Times depend on the machine and its load: ratios travel. ~2 min.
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

RESULTS = ROOT / "benchmarks" / "results" / "ch11_time.json"


def apf_vs_drl(p, steps: int = 120) -> dict:
    import mujoco
    import torch

    from selfconf.chapters.ch11 import cases
    from selfconf.chapters.ch11 import scenarios
    from selfconf.envs import multi_obstacle as mo
    from selfconf.planning import apf
    from selfconf.rl.training import WEIGHTS, load_weights, make_naf
    from selfconf.robots import comau_smart3 as robot

    torch.set_num_threads(1)
    name = cases.two_obstacle_scenario(p)
    env = scenarios.make_env(p, name, p.ch11.apf.seed_offset, random_init=False)
    model = load_weights(make_naf(p.ch9.naf, env, p.ch11.policy_seed), scenarios.run_paths(p, name).train / WEIGHTS)
    net = model.policy.q_net
    obs, _ = env.reset(seed=p.ch11.apf.seed_offset)
    law = apf.APF(env.dm_env.physics.model.ptr, p.ch11.apf, (robot.OBSTACLE_GEOM, mo.OBSTACLE2_GEOM))
    m, d = env.dm_env.physics.model.ptr, env.dm_env.physics.data.ptr
    n_sub = int(round(p.ch9.env.control_dt / p.ch9.env.physics_dt))
    t_apf, t_net, t_predict = [], [], []
    for _ in range(steps):
        target = env.dm_env.physics.target_position().copy()
        mujoco.mj_step1(m, d)
        t0 = time.perf_counter()
        for _ in range(n_sub):
            law.torque(d, target)
        t_apf.append(time.perf_counter() - t0)
        x = torch.as_tensor(obs[None], dtype=torch.float32)
        t0 = time.perf_counter()
        with torch.no_grad():
            net.greedy_action(x)
        t_net.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        action = model.predict(obs[None], deterministic=True)[0][0]
        t_predict.append(time.perf_counter() - t0)
        obs, *_ = env.step(action)
    a, b, c = (float(np.median(t)) for t in (t_apf, t_net, t_predict))
    return {"apf_step_s": a, "drl_step_s": b, "drl_predict_s": c, "ratio_apf_drl": a / b,
            "ratio_apf_predict": a / c, "apf_steps": steps}


def throughput(p) -> dict:
    from selfconf.chapters.ch11 import protocol as P
    from selfconf.chapters.ch11 import scenarios

    name = next(iter(p.ch11.scenarios))
    predict = scenarios.load_policy(p, name)
    pts = P.targets(p)
    batch = p.ch11.protocol.batch
    out = {"scenario": name, "batch": batch}
    for strategy in P.STRATEGIES:
        seeds = [P.episode_seed(99, 0, k) for k in range(batch)]
        t0 = time.perf_counter()
        P.run_episodes(p, name, strategy, predict, seeds[:1], pts[:1])
        single = p.ch9.env.n_steps / (time.perf_counter() - t0)
        t0 = time.perf_counter()
        P.run_episodes(p, name, strategy, predict, seeds, pts[:batch])
        batched = batch * p.ch9.env.n_steps / (time.perf_counter() - t0)
        out[strategy] = {"single_steps_per_s": single, "batched_steps_per_s": batched, "ratio": batched / single}
    steps = len(p.ch11.scenarios) * len(pts) * p.ch11.protocol.n_reps * p.ch9.env.n_steps
    per_core = np.mean([out[s]["batched_steps_per_s"] for s in P.STRATEGIES])
    out["protocol_steps"] = steps
    out["protocol_hours_all_cores"] = 2 * steps / per_core / os.cpu_count() / 3600
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default=str(ROOT / "params.yaml"))
    ap.add_argument("--problems", type=int, default=None)
    args = ap.parse_args(argv)
    p = load_params(args.params)
    from selfconf.chapters.ch11 import study

    res = {k: v.tolist() for k, v in study.run(p, args.problems).items()}
    w, wo = np.mean(res["with_s"]), np.mean(res["without_s"])
    print(f"SBL, {len(res['with_s'])} problems: with the obstacle {w:.4f} s (mean), without {wo:.4f} s; "
          f"ratio {w / wo:.1f}; solved {sum(res['with_solved'])} / {sum(res['without_solved'])}; "
          f"paths planned without it that cross it: {sum(res['without_collides'])}")
    res.update({"with_mean_s": float(w), "without_mean_s": float(wo), "ratio_plan": float(w / wo)})
    res["apf"] = apf_vs_drl(p)
    a = res["apf"]
    print(f"APF {1e3 * a['apf_step_s']:.3f} ms per control step vs the DRL policy's forward pass "
          f"{1e3 * a['drl_step_s']:.3f} ms (ratio {a['ratio_apf_drl']:.1f}); through SB3's predict "
          f"{1e3 * a['drl_predict_s']:.3f} ms (ratio {a['ratio_apf_predict']:.1f})")
    res["throughput"] = tp = throughput(p)
    for s in ("e2e", "hybrid"):
        print(f"evaluation {s}: single {tp[s]['single_steps_per_s']:.0f} steps/s, batch of {tp['batch']} "
              f"{tp[s]['batched_steps_per_s']:.0f} steps/s (ratio {tp[s]['ratio']:.2f})")
    print(f"full protocol ({tp['protocol_steps']:,} steps per strategy, two strategies): "
          f"{tp['protocol_hours_all_cores']:.2f} h on {os.cpu_count()} cores at these rates")
    write_json(RESULTS, res)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
