"""What a user's input can get wrong, and how a command shows it: one message naming the key or
the file, exit status 2, no traceback.

A bad ``params.yaml`` (:class:`~selfconf.config.ConfigError`, every bad key path at once), a
damaged or foreign artifact (:class:`~selfconf.artifacts.ArtifactError`, the path first) and a
missing input (``FileNotFoundError`` naming the path) are the user's to fix; anything else is a bug
of ours and keeps its traceback.
"""

from __future__ import annotations

import sys
from typing import Callable

from selfconf.artifacts import ArtifactError
from selfconf.config import ConfigError

USER_ERRORS = (ConfigError, ArtifactError, FileNotFoundError)


def run_main(main: Callable[[], int | None]) -> None:
    """Run a command's ``main()`` and exit with its status; a :data:`USER_ERRORS` error is printed
    as its message alone (stderr) and exits with status 2."""
    try:
        status = main()
    except USER_ERRORS as exc:
        print(f"error: {exc}", file=sys.stderr)
        raise SystemExit(2) from None
    raise SystemExit(status or 0)
