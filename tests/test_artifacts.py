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
    not_json = tmp_path / "data_not_json.zip"
    with zipfile.ZipFile(not_json, "w") as zf:
        zf.writestr("data", "this is { not JSON")
        zf.writestr("policy.pth", b"\0" * 64)
    out.append(("a model whose data entry is not JSON", not_json))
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


# ---------------------------------------------------------------------------------------------
# The same files through the library: NAF.load, NAF.load_replay_buffer, load_weights, load_npz
@pytest.fixture(scope="module")
def saved_naf(tmp_path_factory):
    """A tiny trained NAF saved as model.zip, replay_buffer.pkl and weights.npz."""
    from selfconf.rl import NAF
    from selfconf.rl.training import save_weights

    d = tmp_path_factory.mktemp("naf")
    model = NAF("MlpPolicy", "Pendulum-v1", seed=0, learning_starts=20, batch_size=8, buffer_size=200,
                policy_kwargs={"net_arch": [8]}, device="cpu")
    model.learn(40)
    model.save(d / "model.zip")
    model.save_replay_buffer(d / "replay_buffer.pkl")
    save_weights(model, d / "weights.npz")
    return model, d


def _flip(src, dst, where=0.5):
    data = bytearray(src.read_bytes())
    data[int(len(data) * where)] ^= 0xFF
    dst.write_bytes(bytes(data))
    return dst


def test_library_loaders_name_every_damaged_file(tmp_path, saved_naf):
    from selfconf.io import load_npz
    from selfconf.rl import NAF
    from selfconf.rl.training import load_weights

    model, _ = saved_naf
    loaders = {".zip": lambda p: NAF.load(p, device="cpu"), ".pkl": model.load_replay_buffer,
               ".npz": lambda p: load_weights(model, p), ".json": None}
    for name, path in _damaged(tmp_path):
        load = loaders[path.suffix]
        if load is None:
            continue
        with pytest.raises(ArtifactError) as exc:
            load(path)
        assert str(exc.value).startswith(str(path)) and "\n" not in str(exc.value), (name, exc.value)
    with pytest.raises(ArtifactError, match=r"a\.npz: not a readable array archive"):
        load_npz(_flip(saved_naf[1] / "weights.npz", tmp_path / "a.npz"))


def test_flipped_bytes_of_a_model_or_weights_are_refused_by_crc(tmp_path, saved_naf):
    """SB3's zip and our .npz keep a CRC-32 per entry, checked as each entry is read whole."""
    from selfconf.rl import NAF
    from selfconf.rl.training import load_weights

    model, d = saved_naf
    for where in (0.3, 0.6):
        bad = _flip(d / "model.zip", tmp_path / f"model_{where}.zip", where)
        with pytest.raises(ArtifactError, match=f"model_{where}.zip: not a readable NAF model"):
            NAF.load(bad, device="cpu")
        bad_w = _flip(d / "weights.npz", tmp_path / f"w_{where}.npz", where)
        with pytest.raises(ArtifactError, match=f"w_{where}.npz: not a readable weights file"):
            load_weights(model, bad_w)


def test_good_artifacts_load_and_missing_ones_name_the_path(tmp_path, saved_naf):
    from selfconf.rl import NAF

    model, d = saved_naf
    again = NAF.load(d / "model", device="cpu")  # SB3's convention: the suffix may be left out
    obs = np.zeros((1, 3), np.float32)
    np.testing.assert_array_equal(again.predict(obs, deterministic=True)[0], model.predict(obs, deterministic=True)[0])
    model.load_replay_buffer(d / "replay_buffer.pkl")
    for call in (lambda: NAF.load(tmp_path / "absent.zip"), lambda: model.load_replay_buffer(tmp_path / "absent.pkl")):
        with pytest.raises(FileNotFoundError, match=r"absent\.(zip|pkl): no such file"):
            call()


def test_a_recorded_buffer_with_changed_bytes_is_refused_against_dvc_lock(tmp_path, saved_naf):
    """A pickle has no checksum: a buffer that DVC recorded (a folder output here, so the md5 comes
    from DVC's .dir manifest) and whose bytes then change is refused by every reader, naming it."""
    import shutil

    from selfconf.artifacts import read_replay_buffer, recorded_md5
    from selfconf.chapters.ch10.transfer import read_buffer

    model, d = saved_naf
    proj = tmp_path / "proj"
    proj.mkdir()
    shutil.copy(d / "replay_buffer.pkl", proj / "source.pkl")
    dvc = [sys.executable, "-m", "dvc"]
    for args in (["init", "--no-scm", "-q"],
                 ["stage", "add", "-q", "-n", "buf", "-d", "source.pkl", "-o", "models",
                  "mkdir -p models && cp source.pkl models/replay_buffer.pkl"],
                 ["repro", "-q"]):
        subprocess.run(dvc + args, cwd=proj, check=True, capture_output=True)
    buf = proj / "models" / "replay_buffer.pkl"
    assert recorded_md5(buf) is not None and recorded_md5(proj / "source.pkl") is None
    read_replay_buffer(buf)  # as recorded: loads
    model.load_replay_buffer(buf)
    data = bytearray(buf.read_bytes())
    mid = len(data) // 2
    data[mid] ^= 0x01  # one bit inside the pickled arrays: pickle itself would load it
    buf.chmod(0o644)
    buf.write_bytes(bytes(data))
    for load in (read_replay_buffer, read_buffer, model.load_replay_buffer):
        with pytest.raises(ArtifactError, match=r"replay_buffer.pkl: .*differs from the md5 that dvc.lock records"):
            load(buf)
    proc = _inspect(buf)
    assert proc.returncode == 2 and "differs from the md5" in proc.stderr and "Traceback" not in proc.stderr
    # the same bytes outside any DVC project load (nothing recorded to compare with)
    (tmp_path / "loose.pkl").write_bytes(bytes(data))
    read_replay_buffer(tmp_path / "loose.pkl")
