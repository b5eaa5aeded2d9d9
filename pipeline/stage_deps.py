"""Are the deps of every stage in ``dvc.yaml`` complete? The code a stage runs, found from its script.

    python pipeline/stage_deps.py          # list each stage's missing deps; exit 1 if any
    python pipeline/stage_deps.py --fix    # append the missing ones to dvc.yaml's deps lists

A stage runs ``python pipeline/<script>.py``; the code it depends on is the script and every
``selfconf`` module and ``pipeline/_*.py`` helper it imports, transitively, at module level or
inside a function (read from the source, so a lazy import counts as well), with the ``__init__.py``
of each package on the way (no module imports another by name at run time). A dep is covered by
itself or by a folder dep above it. Without this, a change in an unlisted module would not rerun
the stage, and ``dvc.lock`` could claim results that the code no longer produces.
"""

from __future__ import annotations

import argparse
import ast
import re
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = re.compile(r"python (pipeline/[\w/]+\.py)")


def _module_file(root: Path, dotted: str) -> Path | None:
    base = root / Path(*dotted.split("."))
    for cand in (base.with_suffix(".py"), base / "__init__.py"):
        if cand.is_file():
            return cand
    return None


def _imported(root: Path, path: Path) -> set[Path]:
    """Files of the project that ``path`` imports directly (selfconf modules, pipeline helpers)."""
    rel = path.relative_to(root)
    names = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative: from the package of ``path``
                pkg = rel.parent.parts[: len(rel.parent.parts) - node.level + 1]
                mod = ".".join([*pkg, node.module] if node.module else pkg)
            else:
                mod = node.module or ""
            names.add(mod)
            names |= {f"{mod}.{a.name}" for a in node.names}  # ``from pkg import module``
    out = set()
    for name in names:
        if name.startswith("selfconf"):
            parts = name.split(".")
            for i in range(1, len(parts) + 1):  # each package's __init__ on the way, then the module
                f = _module_file(root, ".".join(parts[:i]))
                if f is not None:
                    out.add(f)
        elif name.startswith("_") and (root / "pipeline" / f"{name}.py").is_file():
            out.add(root / "pipeline" / f"{name}.py")
    return out


def code_of(script: str | Path, root: Path = ROOT) -> list[str]:
    """Every project file that ``script`` runs (itself included), relative to ``root``, sorted."""
    seen: set[Path] = set()
    todo = [root / script]
    while todo:
        f = todo.pop()
        if f not in seen:
            seen.add(f)
            todo += sorted(_imported(root, f) - seen)
    return sorted(str(f.relative_to(root)) for f in seen)


def missing_deps(dvc_yaml: str | Path = ROOT / "dvc.yaml") -> dict[str, list[str]]:
    """{stage: [files its script runs that its deps do not cover]} for every stage with a gap."""
    dvc_yaml = Path(dvc_yaml)
    root = dvc_yaml.parent
    out = {}
    for name, stage in (yaml.safe_load(dvc_yaml.read_text()).get("stages") or {}).items():
        m = SCRIPT.search(str(stage.get("cmd", "")))
        if not m:
            continue
        deps = [str(d if isinstance(d, str) else next(iter(d))) for d in stage.get("deps") or []]
        gaps = [f for f in code_of(m.group(1), root)
                if not any(f == d or f.startswith(d.rstrip("/") + "/") for d in deps)]
        if gaps:
            out[name] = gaps
    return out


def fix(dvc_yaml: str | Path, gaps: dict[str, list[str]]) -> None:
    """Append each stage's missing deps at the end of its ``deps:`` list (comments and layout kept)."""
    dvc_yaml = Path(dvc_yaml)
    lines = dvc_yaml.read_text().splitlines(keepends=True)
    stage = None
    for i, line in enumerate(lines):
        m = re.match(r"^  (\w+):\s*$", line)
        if m:
            stage = m.group(1)
        if stage in gaps and line.rstrip() == "    deps:":
            j = i + 1
            while j < len(lines) and lines[j].startswith("      - "):
                j += 1
            lines[j:j] = [f"      - {f}\n" for f in gaps[stage]]
            gaps = {k: v for k, v in gaps.items() if k != stage}
    if gaps:
        raise SystemExit(f"no deps: list found for {sorted(gaps)} in {dvc_yaml}")
    tmp = dvc_yaml.with_suffix(".yaml.tmp")
    tmp.write_text("".join(lines))
    tmp.replace(dvc_yaml)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fix", action="store_true", help="append the missing deps to dvc.yaml")
    ap.add_argument("--dvc-yaml", default=str(ROOT / "dvc.yaml"))
    args = ap.parse_args(argv)
    gaps = missing_deps(args.dvc_yaml)
    for name, files in gaps.items():
        print(f"{name}: {len(files)} missing: {', '.join(files)}")
    if gaps and args.fix:
        fix(args.dvc_yaml, gaps)
        print(f"added to {args.dvc_yaml}")
        return 0
    return 1 if gaps else 0


if __name__ == "__main__":
    sys.exit(main())
