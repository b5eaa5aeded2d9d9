"""selfconf: a reproducible replication of the self-configuring robotic systems thesis.

The library is importable and usable without DVC: ``pipeline/`` holds thin stage scripts that read
``params.yaml`` (through :mod:`selfconf.config`) and call into it.
"""

import os as _os

__version__ = "0.1.0"

# The library's CPU paths (NAF updates, MuJoCo rollouts) run one process per core: torch's default
# of one thread per core trains 4-6x slower here and makes floats depend on the machine's core
# count. No on-screen GL either (dm_control would try GLFW and print a DISPLAY error on a headless
# machine); the rendering stage asks for EGL itself. A user's own setting wins; both must be set
# before torch or MuJoCo is imported, so import selfconf first.
for _name, _value in (("OMP_NUM_THREADS", "1"), ("MKL_NUM_THREADS", "1"), ("MUJOCO_GL", "disable")):
    _os.environ.setdefault(_name, _value)
