"""Damaged or foreign artifacts: one error type of the project's, naming the file and the fault.

Readers wrap their loading in :func:`reading`; whatever the underlying library raises on a
truncated zip, a garbage pickle, a foreign ``.npz`` or a JSON that is not one (``BadZipFile``,
``UnpicklingError``, ``EOFError``, torch's weights-only refusal, SB3's assertions, ...) becomes an
:class:`ArtifactError` whose message starts with the path, so a user sees one line, not a
traceback.
"""

from __future__ import annotations

from contextlib import contextmanager
from pathlib import Path


class ArtifactError(ValueError):
    """An artifact that cannot be read as what it claims to be; the message names the file."""

    def __init__(self, path, what: str) -> None:
        self.path, self.what = Path(path), what
        super().__init__(f"{self.path}: {what}")


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0][:200]}" if text and text[0] else type(exc).__name__


@contextmanager
def reading(path, kind: str):
    """Turn any failure while reading ``path`` as a ``kind`` into an :class:`ArtifactError`
    (a missing file stays a ``FileNotFoundError`` naming the path)."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such file")
    try:
        yield
    except (ArtifactError, FileNotFoundError, KeyboardInterrupt):
        raise
    except Exception as exc:  # noqa: BLE001 - every library's own failure becomes one line
        raise ArtifactError(path, f"not a readable {kind} ({_first_line(exc)})") from exc
