"""Chapter 13 results: the VT6's training (Figure 13.7), the hybrid welding run on the virtual VT6,
and the replay's fidelity (Figures 13.8-13.9, Sec 13.2.2).

The real side is the controller emulator's recording (``<data_dir>/ch13/replay/real``) or, when
``ch13.replay.real_bag`` names one, a user's recording of the real robot (ROS 1 or ROS 2,
sensor_msgs/JointState on ``ch13.replay.real_topic``). Both sides' end-effector positions come from
their joint states through the same kinematics (``epson_vt6.ee_position``); each side's time starts
at its first message (a recording of the real robot starts with the streaming). The delay is the
cross-correlation lag of the two paths (:func:`selfconf.chapters.ch13.analysis.fidelity`); the tracking
error is given raw and after aligning for the delay. On the real side the distances to the target
and to the (virtual) obstacle are those of the recorded configuration at the virtual scene's
state of the same instant.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from selfconf.chapters.ch13 import analysis
from selfconf.chapters.ch13 import specs as vt6
from selfconf.chapters.ch13.bridge import VIRTUAL_TOPICS
from selfconf.config import Params
from selfconf.io import read_json
from selfconf.replay import bags
from selfconf.rl.training import EPISODES

#: Episodes per window of the convergence check (C13.train).
WINDOW = 100


def replay_dir(p: Params) -> Path:
    return Path(p.data_dir) / "ch13" / "replay"


def train_metrics(rows: list[dict]) -> dict:
    r = np.array([row["reward"] for row in rows])
    w = min(WINDOW, len(r) // 2) or 1
    return {"episodes": len(r), "first_reward": float(r[:w].mean()), "last_reward": float(r[-w:].mean()),
            "previous_reward": float(r[-2 * w:-w].mean()) if len(r) >= 2 * w else float(r[:w].mean()),
            "window": w, "last_rms_dt": float(np.mean([row["rms_dt"] for row in rows[-w:]])),
            "last_collisions": float(np.mean([row["collisions"] for row in rows[-w:]]))}


def _at(t_query, t, x):
    """x at the last sample of t at or before each t_query (the scene's state at that instant)."""
    idx = np.clip(np.searchsorted(t, t_query, side="right") - 1, 0, len(t) - 1)
    return x[idx]


def load_sides(p: Params) -> dict[str, np.ndarray]:
    """Both sides' times, joint states and end-effector paths, and the virtual scene."""
    from selfconf.robots import epson_vt6

    r, root = p.ch13.replay, replay_dir(p)
    t_v, q_v = bags.read_joint_states(root / "virtual", r.virtual_topic, epson_vt6.JOINT_NAMES)
    _, target = bags.read_points(root / "virtual", VIRTUAL_TOPICS["target"])
    _, obstacle = bags.read_points(root / "virtual", VIRTUAL_TOPICS["obstacle"])
    real = Path(r.real_bag) if r.real_bag else root / "real"
    t_r, q_r = bags.read_joint_states(real, r.real_topic, r.real_joint_names or epson_vt6.JOINT_NAMES)
    t_v, t_r = t_v - t_v[0], t_r - t_r[0]  # each side's clock from its first message: the streaming's start
    p_v = np.array([epson_vt6.ee_position(q) for q in q_v])
    p_r = np.array([epson_vt6.ee_position(q) for q in q_r])
    return {"t_v": t_v, "q_v": q_v, "p_v": p_v, "target": target, "obstacle": obstacle,
            "t_r": t_r, "q_r": q_r, "p_r": p_r}


def distances(p: Params, s: dict, side: str) -> dict[str, np.ndarray]:
    """d_t and d_O of one side's recorded configurations (``side`` "v" or "r") against the
    virtual scene (target, obstacle) of the same instant."""
    from selfconf.planning.kinematics import KinematicModel
    from selfconf.robots import epson_vt6

    model = KinematicModel(epson_vt6.build_mjcf(vt6.scene(p), p.ch9.env), [epson_vt6.OBSTACLE_GEOM],
                           joint_limits=epson_vt6.joint_limits())
    t = s[f"t_{side}"]
    target, obstacle = _at(t, s["t_v"], s["target"]), _at(t, s["t_v"], s["obstacle"])
    d_o = []
    for q, o in zip(s[f"q_{side}"], obstacle):
        model.place(epson_vt6.OBSTACLE_BODY, o)
        d_o.append(model.clearance(q))
    return {"d_target": np.linalg.norm(s[f"p_{side}"] - target, axis=1), "d_obstacle": np.asarray(d_o)}


def summary(p: Params) -> tuple[dict, list[dict], dict]:
    """(metrics for ``ch13.json``, the training rows, the traces of Figures 13.8-13.9)."""
    rows = read_json(vt6.run_paths(p).train / EPISODES)["episodes"]
    run = read_json(replay_dir(p) / "run.json")
    s = load_sides(p)
    fid = analysis.fidelity(s["t_v"], s["p_v"], s["t_r"], s["p_r"], p.ch13.replay.rate_hz, p.ch13.replay.max_lag_s)
    virt, real = distances(p, s, "v"), distances(p, s, "r")
    metrics = {
        "train": train_metrics(rows),
        "weld": {k: run[k] for k in ("welds", "n_points", "collision_steps", "min_d_obstacle", "plans",
                                     "switches", "drl_share", "steps")},
        "replay": {**fid, "real_source": p.ch13.replay.real_bag or "controller emulator",
                   "clock": p.ch13.bridge.clock, "real_samples": int(len(s["t_r"])),
                   "real_min_d_obstacle": float(real["d_obstacle"].min()),
                   "real_collision_samples": int(np.sum(real["d_obstacle"] <= 0.0))},
    }
    traces = {**s, "d_target_v": virt["d_target"], "d_obstacle_v": virt["d_obstacle"],
              "d_target_r": real["d_target"], "d_obstacle_r": real["d_obstacle"]}
    return metrics, rows, traces
