"""dvc.yaml's deps are complete: every project file a stage's script runs is a dep of the stage
(pipeline/stage_deps.py), so a code change always reruns what it can change."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "pipeline"))
import stage_deps  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def test_every_stage_of_the_repository_lists_the_code_it_runs():
    assert stage_deps.missing_deps(ROOT / "dvc.yaml") == {}
    # and the closure is real: Chapter 9's training runs the NAF, its config and the reward
    code = stage_deps.code_of("pipeline/ch9_train.py")
    for f in ("selfconf/rl/naf.py", "selfconf/config.py", "selfconf/envs/reward.py", "selfconf/io.py",
              "selfconf/__init__.py", "pipeline/_run_args.py"):
        assert f in code, f
    assert all(f in stage_deps.code_of("pipeline/report.py") for f in
               (str(p.relative_to(ROOT)) for p in (ROOT / "selfconf/chapters").glob("ch*/verdicts.py")))


def _project(tmp_path: Path) -> Path:
    files = {
        "selfconf/__init__.py": "",
        "selfconf/pkg/__init__.py": "from .top import f\n",
        "selfconf/pkg/top.py": "def f():\n    from selfconf.pkg import lazy  # imported only when f runs\n    return lazy.X\n",
        "selfconf/pkg/lazy.py": "from selfconf import leaf\nX = leaf.Y\n",
        "selfconf/leaf.py": "Y = 1\n",
        "selfconf/unused.py": "Z = 2\n",
        "pipeline/_helper.py": "H = 3\n",
        "pipeline/s.py": "from _helper import H\nfrom selfconf.pkg.top import f\nprint(f() + H)\n",
    }
    for rel, text in files.items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(text)
    (tmp_path / "dvc.yaml").write_text(  # dvc.yaml's own layout
        "# a comment that --fix keeps\nstages:\n"
        "  s:\n    cmd: python pipeline/s.py\n    deps:\n      - pipeline/s.py\n      - selfconf/pkg/top.py\n"
        "    outs:\n      - out\n\n"
        "  folder:\n    cmd: python pipeline/s.py\n    deps:\n      - pipeline\n      - selfconf\n")
    return tmp_path


def test_gaps_are_found_through_lazy_imports_and_package_inits_and_fixed(tmp_path):
    root = _project(tmp_path)
    gaps = stage_deps.missing_deps(root / "dvc.yaml")
    assert gaps == {"s": ["pipeline/_helper.py", "selfconf/__init__.py", "selfconf/leaf.py",
                          "selfconf/pkg/__init__.py", "selfconf/pkg/lazy.py"]}  # a folder dep covers all
    proc = subprocess.run([sys.executable, str(ROOT / "pipeline/stage_deps.py"), "--dvc-yaml", str(root / "dvc.yaml")],
                          capture_output=True, text=True)
    assert proc.returncode == 1 and "s: 5 missing: pipeline/_helper.py" in proc.stdout
    stage_deps.fix(root / "dvc.yaml", gaps)
    assert stage_deps.missing_deps(root / "dvc.yaml") == {}
    text = (root / "dvc.yaml").read_text()
    assert text.startswith("# a comment that --fix keeps") and "selfconf/unused.py" not in text
    assert yaml.safe_load(text)["stages"]["s"]["outs"] == ["out"]
