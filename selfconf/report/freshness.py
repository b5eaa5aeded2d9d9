"""Which committed results the current params and code no longer produce: ``dvc.lock`` against the
workspace, so that ``thesis_tables.md`` says per chapter which of its numbers predate a change.

``dvc.lock`` records, for every stage, the params values and the hash of every file it depended on
when it last ran. A stage whose recorded params differ from ``params.yaml`` now, or one of whose
Python files changed since, would give other results if rerun: its chapter's committed numbers
are from an earlier setup. (The lock is read, not declared as a dependency of the report: it
records the report stage itself. Stages not yet in the lock are left out, so the text does not
depend on the order in which a run records stages.)
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import yaml

#: The stage that writes the report: its own lock entry is always behind while it runs.
SELF = "report"


def _leaf_diffs(old, new, key: str) -> list[str]:
    """Dotted keys below ``key`` where ``old`` and ``new`` differ (``key`` itself for leaves)."""
    if isinstance(old, dict) and isinstance(new, dict):
        out = []
        for k in sorted(set(old) | set(new), key=str):
            out += _leaf_diffs(old.get(k), new.get(k), f"{key}.{k}")
        return out
    return [] if _same(old, new) else [key]


def _same(a, b) -> bool:
    """Equal as params: PyYAML (YAML 1.1) reads ``2.5e4`` as a string where DVC's YAML 1.2 reads a
    float, so numbers are compared by value."""
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if a == b:
        return True
    if isinstance(a, (str, int, float)) and isinstance(b, (str, int, float)) and not isinstance(a, bool) and not isinstance(b, bool):
        try:
            return float(a) == float(b)
        except ValueError:
            return False
    return False


def _lookup(tree, dotted: str):
    for part in dotted.split("."):
        if not isinstance(tree, dict) or part not in tree:
            return None
        tree = tree[part]
    return tree


def _md5(path: Path) -> str:
    return hashlib.md5(path.read_bytes()).hexdigest()


def stale_stages(lock_path: str | Path = "dvc.lock", params_path: str | Path = "params.yaml") -> dict[str, dict]:
    """{stage: {"params": [dotted keys that differ], "code": [changed .py deps]}} for every stage
    of the lock (but :data:`SELF`) that the current params or code would change; {} when the lock is
    absent."""
    lock_path, params_path = Path(lock_path), Path(params_path)
    if not lock_path.is_file():
        return {}
    root = lock_path.parent
    stages = (yaml.safe_load(lock_path.read_text()) or {}).get("stages", {})
    current = {params_path.name: yaml.safe_load(params_path.read_text()) or {}}
    out = {}
    for name, entry in sorted(stages.items()):
        if name == SELF:
            continue
        keys = []
        for pfile, values in (entry.get("params") or {}).items():
            if pfile not in current:
                current[pfile] = yaml.safe_load((root / pfile).read_text()) if (root / pfile).is_file() else {}
            for key, value in values.items():
                keys += _leaf_diffs(value, _lookup(current[pfile], key), key)
        code = []
        for dep in entry.get("deps") or []:
            path = root / dep["path"]
            if dep["path"].endswith(".py") and (not path.is_file() or _md5(path) != dep.get("md5")):
                code.append(dep["path"])
        if keys or code:
            out[name] = {"params": sorted(set(keys)), "code": sorted(set(code))}
    return out


def _chapter(stage: str) -> str:
    head = stage.split("@")[0].split("_")[0]
    return head if head.startswith("ch") else stage


def _ellipsis(items: list[str], n: int) -> str:
    shown = ", ".join(f"`{x}`" for x in items[:n])
    return shown + (f" and {len(items) - n} more" if len(items) > n else "") if items else "-"


def section(lock_path: str | Path = "dvc.lock", params_path: str | Path = "params.yaml") -> list[str]:
    """The report's "Freshness" section: per chapter, the stages whose recorded inputs differ."""
    stale = stale_stages(lock_path, params_path)
    out = ["## Freshness of the committed results", ""]
    if not Path(lock_path).is_file():
        return out + ["No `dvc.lock` yet: nothing has been recorded.", ""]
    if not stale:
        return out + ["Every stage recorded in `dvc.lock` ran with the current `params.yaml` and code.", ""]
    out += ["These chapters' committed numbers were made with other params or code than the current ones "
            "(`dvc.lock` against the workspace); `make repro` reruns them.", ""]
    by_chapter: dict[str, list[str]] = {}
    for stage in stale:
        by_chapter.setdefault(_chapter(stage), []).append(stage)
    rows = []
    for chapter in sorted(by_chapter, key=lambda c: (len(c), c)):
        names = by_chapter[chapter]
        keys = sorted({k for s in names for k in stale[s]["params"]})
        code = sorted({c for s in names for c in stale[s]["code"]})
        rows.append(f"| {chapter} | {len(names)} | {_ellipsis(keys, 6)} | {_ellipsis(code, 3)} |")
    return out + ["| chapter | stages behind | params that differ | code that changed |", "|---|---|---|---|",
                  *rows, ""]
