"""DVC stage: the replay of Sec 13.2 through the controller interface.

    python pipeline/ch13_replay.py [--params params.yaml]

Starts the controller emulator (a TCP server on ``ch13.bridge.host``, an ephemeral port unless
``ch13.bridge.port``), runs the hybrid spot-welding task on the virtual VT6 with the streaming bridge
(:mod:`selfconf.chapters.ch13.bridge`) and writes ``<data_dir>/ch13/replay/``: ``virtual/`` and ``real/``
(ROS 2 bags: sensor_msgs/JointState, geometry_msgs/PointStamped) and ``run.json``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from selfconf.chapters.ch13 import bridge
from selfconf.chapters.ch13 import specs as vt6
from selfconf.config import load_params
from selfconf.errors import run_main
from selfconf.replay.server import ServerThread
from selfconf.rl import runs


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="params.yaml")
    args = ap.parse_args(argv)
    p = load_params(args.params)
    predict = runs.greedy(vt6.run_spec(p).load())
    b = p.ch13.bridge
    with ServerThread(host=b.host, port=b.port, clock=b.clock) as srv:
        print(f"controller emulator on {srv.host}:{srv.port} ({b.clock} clock)")
        rec = bridge.replay(p, predict, srv.host, srv.port)
    s = bridge.save(rec, Path(p.data_dir) / "ch13" / "replay", p)
    print(f"ch13_replay: {s['welds']} of {s['n_points']} welds, {s['collision_steps']} collision steps, "
          f"{s['virtual_samples']} virtual / {s['real_samples']} real samples")


if __name__ == "__main__":
    run_main(main)
