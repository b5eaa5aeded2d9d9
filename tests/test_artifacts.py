"""Damaged and foreign artifacts through ``selfconf inspect``: one line naming the file, exit 2,
no traceback (the CLI in a subprocess, as a user runs it)."""

from __future__ import annotations

import pickle
import subprocess
import sys
import zipfile

import numpy as np
import pytest

from selfconf.artifacts import ArtifactError, reading


def _inspect(path):
    return subprocess.run([sys.executable, "-m", "selfconf", "inspect", str(path)], capture_output=True, text=True)


def _damaged(tmp_path):
    """(name, file) pairs: each a damaged or foreign artifact of the kinds the CLI reads."""
    out = []
    z = tmp_path / "truncated.zip"
    with zipfile.ZipFile(z, "w") as zf:
        zf.writestr("data", "{" * 200)
        zf.writestr("policy.pth", b"\0" * 500)
    z.write_bytes(z.read_bytes()[:150])
    out.append(("truncated model", z))
    np.savez(tmp_path / "w.npz", a=np.zeros(3))
    (tmp_path / "w.npz").rename(tmp_path / "weights_renamed.zip")
    out.append(("an npz renamed .zip", tmp_path / "weights_renamed.zip"))
    garbage = tmp_path / "garbage_policy.zip"
    with zipfile.ZipFile(garbage, "w") as zf:
        zf.writestr("data", '{"policy_class": 1}')
        zf.writestr("policy.pth", b"not a torch file")
    out.append(("a zip with a garbage policy", garbage))
    for name, data in (("truncated.pkl", pickle.dumps(list(range(1000)))[:50]), ("invalid_key.pkl", b"\xff\xfe garbage"),
                       ("empty.pkl", b""), ("a_dict.pkl", pickle.dumps({"not": "a buffer"}))):
        (tmp_path / name).write_bytes(data)
        out.append((name, tmp_path / name))
    bad_npz = tmp_path / "bad.npz"
    bad_npz.write_bytes(b"PK\x03\x04 not really")
    out.append(("a corrupt npz", bad_npz))
    bad_json = tmp_path / "episodes.json"
    bad_json.write_text('{"episodes": [')
    out.append(("a truncated json", bad_json))
    return out


def test_every_damaged_artifact_is_one_line_naming_the_file(tmp_path):
    for name, path in _damaged(tmp_path):
        proc = _inspect(path)
        assert proc.returncode == 2, (name, proc.stderr)
        assert "Traceback" not in proc.stderr, (name, proc.stderr)
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and str(path) in lines[0], (name, proc.stderr)


def test_reading_keeps_missing_files_and_wraps_the_rest(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such file"):
        with reading(tmp_path / "absent.pkl", "replay buffer"):
            pass
    (tmp_path / "x.pkl").write_bytes(b"")
    with pytest.raises(ArtifactError, match=r"x.pkl: not a readable replay buffer \(EOFError"):
        with reading(tmp_path / "x.pkl", "replay buffer"):
            pickle.loads(b"")
