"""DVC stage: frames of a trained policy's test episode (Figure 9.10), rendered offscreen.

    python pipeline/ch9_render.py --case case4 --seed 0 [--params params.yaml]

Renders the first test simulation of the run's final policy from the scene's ``overview`` camera
with offscreen EGL (software rendering works on the CPU). Where EGL does not work here, the figure
says so instead of showing frames and the stage still succeeds: nothing downstream needs pixels.
"""

from __future__ import annotations

import os
import subprocess
import sys

_PROBE = "import mujoco; mujoco.Renderer(mujoco.MjModel.from_xml_string('<mujoco/>'), 8, 8).close()"


def _egl_works() -> str | None:
    """None if an EGL context can be made in a fresh interpreter, else the reason."""
    env = dict(os.environ, MUJOCO_GL="egl", PYOPENGL_PLATFORM="egl")
    proc = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True, text=True, timeout=120)
    return None if proc.returncode == 0 else (proc.stderr.strip().splitlines() or ["unknown error"])[-1]


_NO_GL = _egl_works()
os.environ["MUJOCO_GL"] = "disable" if _NO_GL else "egl"

from _run_args import parse_run  # noqa: E402

from selfconf.chapters.ch09 import figures as F  # noqa: E402
from selfconf.chapters.ch09.specs import run_spec  # noqa: E402
from selfconf.errors import run_main
from selfconf.report.plotting import figure_path  # noqa: E402
from selfconf.rl.training import RunPaths  # noqa: E402

#: Control steps at which a frame is taken (0.05 s each: 0, 3, 6, 9, 12, 15 s).
FRAME_STEPS = (0, 60, 120, 180, 240, 300)


def main(argv=None):
    p, case, seed = parse_run(__doc__, argv)
    cfg = p.ch9
    path = figure_path(p.figures_dir, "9.10")
    if _NO_GL:
        print(f"Figure 9.10 not rendered: offscreen EGL unavailable here ({_NO_GL})")
        F.fig_unavailable(path, "Fig 9.10 not rendered here: offscreen EGL unavailable")
        return
    spec = run_spec(cfg, RunPaths(p.data_dir, case, seed))
    model = spec.load()
    env = spec.make_env(cfg.eval.seed_offset)
    obs, _ = env.reset(seed=cfg.eval.seed_offset)
    steps = [s for s in FRAME_STEPS if s < cfg.env.n_steps]
    frames = []
    for t in range(max(steps) + 1):
        if t in steps:
            frames.append(env.dm_env.physics.render(height=240, width=320, camera_id="overview"))
        obs, *_ = env.step(model.predict(obs, deterministic=True)[0])
    F.fig_frames(frames, [s * cfg.env.control_dt for s in steps], path,
                 f"Fig 9.10: test episode of the {case} policy (seed {seed})")


if __name__ == "__main__":
    run_main(main)
