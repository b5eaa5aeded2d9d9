"""The experiments of Sec 12.5: DRL and MPC on the same operator references, one of them live.

In the thesis one controller ran on the real UR5 with the operator's hand as reference (live), and
the reference it received was recorded and later given to the other controller. Here the robot is
the simulation and the operator the generated signal, streamed one sample per control step; the
live run's received reference is written as a ROS 2 bag and the other controller runs on what
:func:`selfconf.chapters.ch12.bags.read_set` reads back from it. (A simulated operator does not react to
the robot, so in a simulation the live and the recorded reference are the same signal: ours.)
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from selfconf.chapters.ch12.bags import read_set, write_set
from selfconf.chapters.ch12.specs import P_TARGET, Q, TRACE_KEYS, operator_dir, run_references
from selfconf.config import Params
from selfconf.rl.runs import greedy
from selfconf.robots import ur5

CONTROLLERS = ("drl", "mpc")


def experiments_dir(data_dir) -> Path:
    return Path(data_dir) / "ch12" / "experiments"


def make_mpc(p: Params):
    """The MPC of Sec 12.4 with ``ch12.mpc``, Table 12.1's c1 and c2 and the 50 ms sampling time."""
    from selfconf.mpc.teleop_mpc import TeleopMPC

    c = p.ch12
    return TeleopMPC(c.mpc, c.reward, c.scene, c.env.control_dt, bound=c.env.action_bound)


def mpc_runs(mpc, references: Sequence[np.ndarray], p: Params, trace: bool = True) -> tuple[dict, float, int]:
    """The MPC on each reference in turn (its warm start and speed estimate reset at every run's
    start). Returns (per-run indices and traces stacked as :func:`run_references` does, mean solve
    time per step in s, QP failures)."""
    runs, seconds, failures = [], [], 0

    def act(obs: np.ndarray) -> np.ndarray:
        nonlocal failures
        u = mpc.act(np.asarray(obs[0, Q], dtype=np.float64), np.asarray(obs[0, P_TARGET], dtype=np.float64))
        failures += int(bool(mpc.last_stats.get("failed", False)))
        return u[None]

    for ref in references:
        mpc.reset(ur5.home_qpos())
        res, s = run_references(act, [ref], p.ch12, trace=trace)
        runs.append(res)
        seconds.append(s)
    stacked = {k: np.concatenate([r[k] for r in runs]) for k in runs[0]}
    return stacked, float(np.mean(seconds)), failures


def _run(controller: str, act_drl: Callable, mpc, refs, p: Params):
    if controller == "drl":
        res, s = run_references(act_drl, refs, p.ch12, trace=True)
        return res, s, 0
    return mpc_runs(mpc, refs, p)


def experiment_set(p: Params, policy, name: str, live: str, source: str) -> tuple[dict, dict, dict]:
    """One set of Sec 12.5: ``live`` ("drl" or "mpc") on the references of operator set ``source``,
    the other controller on the recorded bags. Returns (per-run indices per controller, the traces
    of run 0 per controller, the mean compute time per step per controller)."""
    c = p.ch12
    refs = read_set(operator_dir(p.data_dir, source), c.operator)
    mpc = make_mpc(p)
    act_drl = greedy(policy)
    replay = "mpc" if live == "drl" else "drl"
    res_live, s_live, fail_live = _run(live, act_drl, mpc, refs, p)
    rec_dir = experiments_dir(p.data_dir) / f"{name}_recorded"
    shutil.rmtree(rec_dir, ignore_errors=True)
    write_set(rec_dir, list(res_live["p_target"]), c.operator, prefix=name)
    recorded = read_set(rec_dir, c.operator)
    res_rep, s_rep, fail_rep = _run(replay, act_drl, mpc, recorded, p)
    results = {live: res_live, replay: res_rep}
    out = {"set": name, "live": live, "source": source, "runs": len(refs),
           "mpc_qp_failures": fail_live if live == "mpc" else fail_rep,
           "controllers": {k: {m: np.asarray(v).tolist() for m, v in results[k].items() if m not in TRACE_KEYS}
                           for k in CONTROLLERS}}
    traces = {f"{k}_{m}": results[k][m][0] for k in CONTROLLERS for m in TRACE_KEYS}
    return out, traces, {live: s_live, replay: s_rep}
