"""The single-episode studies of Chapter 11, in Case C's two-obstacle scene, from the home pose:

* :func:`example_traces`: one episode under both strategies (Figure 11.5: d_t, d_o1, d_o2, epsilon
  and the mode);
* :func:`weld_runs`: the spot-welding task (Figures 11.6-11.7, claim C11.weld): the target advances
  along ``WeldCfg.n_points`` points of a circle once reached; the box moves back and forth, the
  sphere at random ("different shape and behaviour");
* :func:`apf_runs`: Khatib's APF against the DRL policy in the same episodes (Sec 11.4.3,
  Figure 11.8, claim C11.apf).
"""

from __future__ import annotations

import numpy as np

from selfconf.chapters.ch11 import protocol as P
from selfconf.chapters.ch11 import scenarios as S
from selfconf.config import Params
from selfconf.envs import multi_obstacle as mo
from selfconf.planning import apf as apf_mod
from selfconf.robots import comau_smart3 as robot


def two_obstacle_scenario(p: Params) -> str:
    """The scenario with the two-obstacle state (Case C)."""
    names = [n for n, sc in p.ch11.scenarios.items() if sc.two_obstacles]
    if not names:
        raise ValueError("ch11.scenarios has no two-obstacle scenario (Case C)")
    return names[0]


def example_traces(p: Params, predict) -> dict[str, np.ndarray]:
    """Figure 11.5: the protocol's first episode at the grid's middle target, both strategies."""
    name = two_obstacle_scenario(p)
    pts = P.targets(p)
    k = len(pts) // 2
    seed = P.episode_seed(p.ch11.protocol.seed_offset, 0, k)
    out = {}
    for strategy in P.STRATEGIES:
        r = P.run_episodes(p, name, strategy, predict, [seed], pts[k:k + 1],
                           random_init=p.ch11.protocol.random_init, trace=True)
        for key in ("d_target", "d_obstacle1", "d_obstacle2", "mode"):
            out[f"{strategy}_{key}"] = r[key][0]
    return out


def weld_runs(p: Params, predict) -> dict[str, np.ndarray]:
    """C11.weld: ``weld.n_runs`` welding runs per strategy (welds reached, collision steps), and the
    paths of the first run (end effector, both obstacles: Figure 11.7)."""
    w = p.ch11.weld
    name = two_obstacle_scenario(p)
    seeds = [w.seed_offset + i for i in range(w.n_runs)]
    out = {"weld_points": mo.weld_points(p.ch9.scene, w)}
    for strategy in P.STRATEGIES:
        r = P.run_episodes(p, name, strategy, predict, seeds, random_init=False, weld=True,
                           n_steps=w.n_steps, trace=True)
        out[f"{strategy}_welds"] = r["welds"]
        out[f"{strategy}_collision_steps"] = np.sum(r["d_obstacle"] <= 0.0, axis=1).astype(float)
        out[f"{strategy}_min_d_obstacle"] = r["min_d_obstacle"]
        for key in ("p_e", "p_obstacle", "p_obstacle2", "d_target", "mode"):
            out[f"{strategy}_{key}"] = r[key][0]
    return out


def apf_runs(p: Params, predict) -> dict[str, np.ndarray]:
    """C11.apf: ``apf.n_runs`` Case C episodes from home, APF and DRL (end-to-end) in the same
    scenes: per run i_f (11.1), i_t (11.2), min d_O; the traces of the first run (Figure 11.8)."""
    c = p.ch11.apf
    name = two_obstacle_scenario(p)
    seeds = [c.seed_offset + i for i in range(c.n_runs)]
    n_sub = int(round(p.ch9.env.control_dt / p.ch9.env.physics_dt))
    steps = p.ch9.env.n_steps
    rows = {"d_target": [], "d_obstacle1": [], "d_obstacle2": [], "d_obstacle": []}
    for s in seeds:
        env = S.make_env(p, name, s, random_init=False)
        env.reset(seed=s)
        law = apf_mod.APF(env.dm_env.physics.model.ptr, c, (robot.OBSTACLE_GEOM, mo.OBSTACLE2_GEOM))
        run = {k: np.zeros(steps) for k in rows}
        for k in range(steps):
            info = apf_mod.step_env(env, law, n_sub)
            for key in rows:
                run[key][k] = info[key]
        for key in rows:
            rows[key].append(run[key])
        env.close()
    apf = {k: np.stack(v) for k, v in rows.items()}
    drl = P.run_episodes(p, name, "e2e", predict, seeds, random_init=False, trace=True)
    out = {}
    for label, r in (("apf", apf), ("drl", drl)):
        out[f"{label}_i_f"] = 100.0 * np.sum(r["d_obstacle"] <= 0.0, axis=1) / steps
        out[f"{label}_i_t"] = np.sqrt(np.mean(r["d_target"] ** 2, axis=1))
        out[f"{label}_min_d_obstacle"] = r["d_obstacle"].min(axis=1)
        for key in ("d_target", "d_obstacle1", "d_obstacle2"):
            out[f"{label}_{key}"] = r[key][0]
    return out
