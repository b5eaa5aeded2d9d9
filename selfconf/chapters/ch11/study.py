"""The planning-time study of Figure 11.1 (Sec 11.2): SBL with and without the obstacle in the model.

``planning_problems`` random problems: a static obstacle (the scene's sphere) uniform in Case 6's
area at the path height, a target uniform on the production line, a random initial configuration
(uniform over the joint ranges); start and IK goal must both be clear of the obstacle (problems
that are not are redrawn). Each problem is planned twice with the same seed: with the obstacle in
the validity checker (MuJoCo distances per state), and without it (the hybrid's planning model).
"""

from __future__ import annotations

import numpy as np

from selfconf.config import Params
from selfconf.planning import sbl
from selfconf.planning.kinematics import KinematicModel
from selfconf.robots import comau_smart3 as robot


def problems(p: Params, n: int, seed: int) -> list[dict]:
    """``n`` problems: obstacle position, target, start and goal configurations."""
    c = p.ch11.planner
    xml = robot.build_mjcf(p.ch9.scene, p.ch9.env)
    model = KinematicModel(xml, [robot.OBSTACLE_GEOM])
    s, task = p.ch9.scene, p.ch10.cases[p.ch11.scenarios[next(iter(p.ch11.scenarios))].case]
    rng = np.random.default_rng(seed)
    (ax, ay), x0 = task.obstacle_area, task.obstacle_area_x
    out = []
    while len(out) < n:
        obstacle = np.array([x0 + ax * (rng.random() - 0.5), ay * (rng.random() - 0.5), s.path_z])
        target = np.array([s.line_x + s.line_depth * (rng.random() - 0.5), s.line_width * (rng.random() - 0.5),
                           s.line_height])
        q0 = rng.uniform(model.q_lo, model.q_hi)
        model.place(robot.OBSTACLE_BODY, obstacle)
        goal, err = model.ik(target, q0, c.ik_tolerance, c.ik_iterations, c.ik_damping)
        if err <= c.ik_tolerance and model.valid(q0) and model.valid(goal):
            out.append({"obstacle": obstacle, "target": target, "start": q0, "goal": goal,
                        "seed": int(rng.integers(1, 2**31 - 1))})
    return out


def run(p: Params, n: int | None = None) -> dict[str, np.ndarray]:
    """Plan every problem with and without the obstacle: per problem ``seconds``, validity
    ``checks`` and ``solved`` for each, and whether the path planned without the obstacle crosses it."""
    n = p.ch11.planning_problems if n is None else n
    xml = robot.build_mjcf(p.ch9.scene, p.ch9.env)
    with_obs, without = KinematicModel(xml, [robot.OBSTACLE_GEOM]), KinematicModel(xml)
    rows = {k: [] for k in ("with_s", "without_s", "with_checks", "with_solved", "without_solved",
                            "without_collides")}
    for prob in problems(p, n, p.ch11.planning_seed):
        with_obs.place(robot.OBSTACLE_BODY, prob["obstacle"])
        a = sbl.plan(with_obs, prob["start"], prob["goal"], p.ch11.planner, prob["seed"])
        b = sbl.plan(without, prob["start"], prob["goal"], p.ch11.planner, prob["seed"])
        rows["with_s"].append(a.seconds)
        rows["without_s"].append(b.seconds)
        rows["with_checks"].append(a.checks)
        rows["with_solved"].append(a.solved)
        rows["without_solved"].append(b.solved)
        rows["without_collides"].append(bool(b.solved) and not path_clear(with_obs, b.path))
    return {k: np.asarray(v) for k, v in rows.items()}


def path_clear(model: KinematicModel, path: np.ndarray, step: float = 0.01) -> bool:
    """Whether every configuration along ``path`` (linear interpolation, at most ``step`` rad per
    joint between checks) is valid in ``model``."""
    for a, b in zip(path[:-1], path[1:]):
        k = max(1, int(np.ceil(np.max(np.abs(b - a)) / step)))
        for t in np.linspace(0.0, 1.0, k + 1):
            if not model.valid(a + t * (b - a)):
                return False
    return True
