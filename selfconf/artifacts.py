"""Damaged or foreign artifacts: one error type of the project's, naming the file and the fault.

Readers wrap their loading in :func:`reading`; whatever the underlying library raises on a
truncated zip, a garbage pickle, a foreign ``.npz`` or a JSON that is not one (``BadZipFile``,
``UnpicklingError``, ``EOFError``, torch's weights-only refusal, SB3's assertions, ...) becomes an
:class:`ArtifactError` whose message starts with the path, so a user sees one line, not a
traceback.

A pickle (a replay buffer) has no checksum of its own; where the file is an output that DVC has
recorded, :func:`verify_recorded` compares it with the md5 of ``dvc.lock`` (a file output) or of
DVC's ``.dir`` manifest in the local cache (a folder output), so bytes changed on disk after the
run are refused too. Files DVC has not recorded (a resume point, a file outside a DVC project)
are not checked.
"""

from __future__ import annotations

import hashlib
import json
from contextlib import contextmanager
from pathlib import Path

import yaml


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


def _md5(path: Path) -> str:
    h = hashlib.md5()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def recorded_md5(path) -> str | None:
    """The md5 DVC recorded for ``path`` (an output, or a file inside a folder output, of the
    nearest ``dvc.lock`` above it), or None when DVC recorded none that can be read here."""
    path = Path(path).resolve()
    root = next((d for d in path.parents if (d / "dvc.lock").is_file()), None)
    if root is None:
        return None
    rel = path.relative_to(root).as_posix()
    try:
        loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # the lock runs to ~1 MB: libyaml's parser
        stages = (yaml.load((root / "dvc.lock").read_text(), Loader=loader) or {}).get("stages") or {}
    except yaml.YAMLError:
        return None
    for entry in stages.values():
        for out in entry.get("outs") or []:
            where, md5 = str(out.get("path", "")).rstrip("/"), str(out.get("md5") or "")
            if rel == where and not md5.endswith(".dir"):
                return md5 or None
            if rel.startswith(where + "/") and md5.endswith(".dir"):
                manifest = root / ".dvc" / "cache" / "files" / "md5" / md5[:2] / md5[2:]
                if not manifest.is_file():
                    return None
                inner = rel[len(where) + 1:]
                return next((f["md5"] for f in json.loads(manifest.read_text()) if f.get("relpath") == inner), None)
    return None


def verify_recorded(path, kind: str) -> None:
    """Raise :class:`ArtifactError` when ``path`` differs from what DVC recorded for it."""
    want = recorded_md5(path)
    if want is not None and _md5(Path(path)) != want:
        raise ArtifactError(path, f"{kind} differs from the md5 that dvc.lock records ({want[:10]}...): damaged, or "
                                  "rewritten outside DVC (`dvc checkout` restores it; `dvc commit` records a deliberate change)")


def read_replay_buffer(path):
    """An SB3 ``ReplayBuffer`` from a pickle, checked against DVC's record of it; a missing,
    damaged or foreign file raises ``FileNotFoundError`` / :class:`ArtifactError` naming it."""
    import pickle

    from stable_baselines3.common.buffers import ReplayBuffer

    kind = "replay buffer (SB3 pickle)"
    with reading(path, kind):
        verify_recorded(path, kind)
        with open(path, "rb") as fh:
            buf = pickle.load(fh)
    if not isinstance(buf, ReplayBuffer):
        raise ArtifactError(path, f"holds a {type(buf).__name__}, not a stable-baselines3 ReplayBuffer")
    return buf
