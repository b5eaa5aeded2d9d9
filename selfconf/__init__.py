"""selfconf: a reproducible replication of the self-configuring robotic systems thesis.

The library is importable and usable without DVC: ``pipeline/`` holds thin stage scripts that read
``params.yaml`` (through :mod:`selfconf.config`) and call into it.
"""

__version__ = "0.1.0"
