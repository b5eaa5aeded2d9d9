"""DVC stage: the generated operator data set of Chapter 12 as ROS 2 bags (Sec 12.3).

    python pipeline/ch12_operator.py [--params params.yaml]

Writes ``<data_dir>/ch12/operator/<set>/<set>_NNNN/`` (one rosbag2 per trajectory,
geometry_msgs/PointStamped on ``ch12.operator.topic``) for the sets ``train``, ``test``,
``experiments`` and ``fast``, and ``<data_dir>/ch12/operator/summary.json`` (sizes, bounds, obstacle
crossings). Bags recorded from a real arm tracker in the same layout can replace them.
"""

from __future__ import annotations

import shutil

import numpy as np
from _ch12 import parse

from selfconf.chapters.ch12.bags import write_set
from selfconf.chapters.ch12.operator import crosses_obstacle, generate_sets
from selfconf.chapters.ch12.specs import operator_dir
from selfconf.errors import run_main
from selfconf.io import write_json


def main(argv=None):
    p, _ = parse(__doc__, argv, seed=False)
    c = p.ch12
    sets = generate_sets(c.operator, c.scene)
    summary = {}
    for name, trajectories in sets.items():
        shutil.rmtree(operator_dir(p.data_dir, name), ignore_errors=True)
        write_set(operator_dir(p.data_dir, name), trajectories, c.operator, prefix=name)
        pts = np.concatenate(trajectories)
        summary[name] = {"trajectories": len(trajectories), "points": int(len(pts)),
                         "min": pts.min(0), "max": pts.max(0),
                         "crossing": int(sum(crosses_obstacle(t, c.scene) for t in trajectories))}
        print(f"{name}: {len(trajectories)} bags, {len(pts)} points")
    write_json(operator_dir(p.data_dir, "summary.json"), summary)


if __name__ == "__main__":
    run_main(main)
