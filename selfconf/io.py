"""Deterministic output writers: every file DVC hashes goes through here.

Rules (architecture.md, "Determinism"): JSON with sorted keys and fixed float formatting, no
timestamps, durations or absolute paths; PNG without the ``Software`` metadata entry; ``.npz``
written without zip timestamps so the same arrays give the same bytes.
"""

from __future__ import annotations

import io
import json
import math
import os
import zipfile
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from selfconf.artifacts import ArtifactError, reading

#: Significant digits kept for floats in metrics files: enough to compare with the thesis, and
#: stable against last-bit differences that would otherwise make ``dvc metrics diff`` noisy.
FLOAT_DIGITS = 10

os.environ.setdefault("SOURCE_DATE_EPOCH", "0")


def _clean(obj: Any) -> Any:
    """Recursively turn numpy scalars/arrays into JSON types with rounded floats."""
    if isinstance(obj, Mapping):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _clean(obj.tolist())
    if isinstance(obj, (np.bool_, bool)):
        return bool(obj)
    if isinstance(obj, (np.integer, int)):
        return int(obj)
    if isinstance(obj, (np.floating, float)):
        x = float(obj)
        if math.isnan(x) or math.isinf(x):
            return None
        return float(f"{x:.{FLOAT_DIGITS}g}")
    if obj is None or isinstance(obj, str):
        return obj
    raise TypeError(f"cannot write {type(obj).__name__} to a metrics file")


def write_json(path: str | Path, data: Mapping[str, Any]) -> Path:
    """Write ``data`` as JSON with sorted keys, rounded floats and a trailing newline."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(_clean(data), sort_keys=True, indent=2) + "\n"
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(text)
    tmp.replace(path)
    return path


def read_json(path: str | Path) -> dict:
    """Read a metrics/JSON file, naming the file when it is missing or corrupt."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path}: missing (run the stage that writes it: `dvc repro`)")
    try:
        return json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ArtifactError(path, f"corrupt JSON ({exc})") from exc


def save_npz(path: str | Path, **arrays: np.ndarray) -> Path:
    """Save arrays as an uncompressed ``.npz`` whose bytes depend only on the arrays."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_STORED) as zf:
        for name in sorted(arrays):
            buf = io.BytesIO()
            np.save(buf, np.asarray(arrays[name], order="C"), allow_pickle=False)
            info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.external_attr = 0o644 << 16
            zf.writestr(info, buf.getvalue())
    tmp.replace(path)
    return path


def load_npz(path: str | Path, kind: str = "array archive (.npz)") -> dict[str, np.ndarray]:
    """Load an ``.npz`` written by :func:`save_npz`; a damaged or foreign file raises
    :class:`~selfconf.artifacts.ArtifactError` naming it (as a ``kind``)."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path}: missing (run the stage that writes it: `dvc repro`)")
    with reading(path, kind):
        f = np.load(path, allow_pickle=False)
        if not isinstance(f, np.lib.npyio.NpzFile):
            raise ValueError("a single .npy array, not an .npz archive")
        with f:  # every entry is read whole, so zip's CRC-32 of each is checked: a flipped byte is refused
            return {k: f[k] for k in f.files}


def normalize_zip(path: str | Path, rewrite=None) -> Path:
    """Rewrite a zip archive (e.g. an SB3 model) with fixed entry timestamps, same entries and
    compression, so that the same content gives the same bytes. ``rewrite(name, data) -> data``
    may edit entries on the way (e.g. drop memory addresses from descriptive text)."""
    path = Path(path)
    tmp = path.with_suffix(path.suffix + ".tmp")
    with zipfile.ZipFile(path) as src, zipfile.ZipFile(tmp, "w") as dst:
        for info in src.infolist():
            fixed = zipfile.ZipInfo(info.filename, date_time=(1980, 1, 1, 0, 0, 0))
            fixed.compress_type = info.compress_type
            fixed.external_attr = info.external_attr
            data = src.read(info)
            dst.writestr(fixed, rewrite(info.filename, data) if rewrite else data)
    tmp.replace(path)
    return path


def save_figure(fig, path: str | Path, dpi: int = 110) -> Path:
    """Save a matplotlib figure as PNG with no software/time metadata, then close it."""
    import matplotlib.pyplot as plt

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi, metadata={"Software": None}, bbox_inches="tight")
    plt.close(fig)
    return path
