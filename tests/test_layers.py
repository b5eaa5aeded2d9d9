"""The layers of docs/architecture.md hold: imports run down only, with no circle.

``selfconf.thesis_tables`` and ``selfconf.cli`` sit on top, the chapter packages
(``selfconf.chapters.chNN``) under them, the core library at the bottom. Every import counts,
at module level or inside a function (read from the source, as pipeline/stage_deps.py does).
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "selfconf"
TOP = {"selfconf.thesis_tables", "selfconf.cli", "selfconf.__main__"}


def _name(path: Path) -> str:
    rel = path.relative_to(ROOT).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


MODULES = {_name(p): p for p in sorted(PKG.rglob("*.py"))}


def _imports(path: Path) -> list[tuple[str, list[str]]]:
    """(imported module, names taken from it) for every selfconf import of ``path``."""
    out = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out += [(a.name, []) for a in node.names if a.name.startswith("selfconf")]
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("selfconf"):
            assert node.level == 0, f"{path}: relative import"
            for a in node.names:  # ``from pkg import module`` imports the module
                sub = f"{node.module}.{a.name}"
                out.append((sub, []) if sub in MODULES else (node.module, [a.name]))
    return out


def _chapter(module: str) -> str | None:
    parts = module.split(".")
    return parts[2] if len(parts) > 2 and parts[1] == "chapters" else None


def _layer(module: str) -> int:
    if module in TOP:
        return 2
    return 1 if module.startswith("selfconf.chapters") else 0


def test_the_module_map_sees_the_whole_package():
    assert {"selfconf.rl.naf", "selfconf.chapters.ch09.specs", "selfconf.thesis_tables"} <= set(MODULES)
    assert {_chapter(m) for m in MODULES} - {None} == {"ch02", "ch05", "ch06", "ch09", "ch10", "ch11", "ch12", "ch13"}


def test_imports_run_down_only():
    up = []
    for mod, path in MODULES.items():
        for target, _ in _imports(path):
            if _layer(target) > _layer(mod):
                up.append(f"{mod} imports {target}")
    assert not up, "imports that run up a layer:\n" + "\n".join(up)


def test_a_chapter_reaches_into_no_other_chapters_private_names():
    bad = []
    for mod, path in MODULES.items():
        own = _chapter(mod)
        if own is None:
            continue
        tree = ast.parse(path.read_text())
        aliases = {}  # local name -> another chapter's module
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module:
                for a in node.names:
                    sub = f"{node.module}.{a.name}"
                    other = _chapter(sub if sub in MODULES else node.module)
                    if other is None or other == own:
                        continue
                    if sub in MODULES:
                        aliases[a.asname or a.name] = sub
                    elif a.name.startswith("_"):
                        bad.append(f"{mod}: from {node.module} import {a.name}")
        for node in ast.walk(tree):
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                    and node.value.id in aliases and node.attr.startswith("_")):
                bad.append(f"{mod}: {aliases[node.value.id]}.{node.attr}")
    assert not bad, "\n".join(bad)


def test_no_import_circle():
    graph = {m: {t for t, _ in _imports(p) if t in MODULES and t != m} for m, p in MODULES.items()}
    # a package's __init__ that re-exports its modules is the package itself: the modules' imports
    # of their siblings through the package are not a circle
    for m in graph:
        graph[m] = {t for t in graph[m] if not (MODULES[t].name == "__init__" and m.startswith(t + "."))}
    index, low, stack, on, circles, n = {}, {}, [], set(), [], [0]

    def visit(v):  # Tarjan's strongly connected components
        index[v] = low[v] = n[0]
        n[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                circles.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    assert not circles, f"import circles: {circles}"


def test_the_checks_catch_what_they_look_for(tmp_path):
    # an upward import and a private name are found by the same readers the tests use
    path = tmp_path / "m.py"
    path.write_text("from selfconf.chapters.ch09 import specs\nfrom selfconf.chapters.ch11.protocol import _place_target\n")
    found = _imports(path)
    assert ("selfconf.chapters.ch09.specs", []) in found
    assert ("selfconf.chapters.ch11.protocol", ["_place_target"]) in found
    assert _layer("selfconf.chapters.ch09.specs") > _layer("selfconf.rl.runs")
    assert _chapter("selfconf.chapters.ch11.protocol") == "ch11"
