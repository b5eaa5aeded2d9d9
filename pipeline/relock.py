"""Record in dvc.lock the stages whose code or params changed without changing what they make: a
batched ``dvc commit`` that also works where a stage's DVC-cached outputs are absent here.

    python pipeline/relock.py --check   # what would be recorded, and what is refused (exit 1 if any)
    python pipeline/relock.py           # record them: one rewrite of dvc.lock, in dvc.yaml's order
    python pipeline/relock.py 'ch10_ex_novo'   # only these stages (names, members or shell patterns)

A refactor that keeps every output's bytes still makes each stage that lists the moved code stale.
First prove the outputs unchanged (docs/architecture.md: the stages at smoke budgets, old code and
new, byte for byte); then this records the new code hashes and params values, as ``dvc commit``
would, stage by stage. It refuses, and records nothing, when any stale stage

- was never recorded, or its command changed (the stage must run);
- has a present output that differs from dvc.lock (what it made changed);
- has a changed dep that is not code (``selfconf/``, ``pipeline/``) or a params value: a data input
  changed, so its outputs may too.

Absent outputs and absent data inputs (the DVC-cached model zips and replay buffers of a clone
without the cache) are left as dvc.lock records them, as ``dvc repro --allow-missing`` does.
"""

from __future__ import annotations

import argparse
import fnmatch
import sys
from pathlib import Path

#: Folders whose files are code: a change there is what this tool records.
CODE = ("selfconf/", "pipeline/")


def _rel(path: str, root: Path) -> str:
    try:
        return Path(path).resolve().relative_to(root.resolve()).as_posix()
    except ValueError:
        return str(path)


def _refusal(stage, root: Path) -> str | None:
    """Why ``stage`` (stale) may not be recorded without running, or None."""
    from dvc.dependency.param import ParamsDependency

    if stage.changed_stage():
        return "its command or definition changed: run it"
    if stage.changed_outs(allow_missing=True):
        return "a present output differs from dvc.lock: run it"
    for dep in stage.deps:
        if isinstance(dep, ParamsDependency):
            continue
        status = dep.status()
        if not status or status[str(dep)] == "deleted":
            continue
        rel = _rel(dep.fs_path, root)
        if not rel.startswith(CODE):
            return f"its input {rel} is {status[str(dep)]}, not code: run it"
    return None


def _named(address: str, targets) -> bool:
    """Whether stage ``address`` (``name`` or ``name@member``) is one of ``targets`` (all when empty)."""
    return not targets or any(fnmatch.fnmatchcase(address, t) or fnmatch.fnmatchcase(address.split("@")[0], t)
                              for t in targets)


def plan(repo, root: Path, targets=()) -> tuple[list, dict[str, str]]:
    """(stale stages that may be recorded, {address: why not} for those that may not), among
    ``targets`` (every stage when empty)."""
    import yaml

    lock = Path(root) / "dvc.lock"
    recorded = set((yaml.safe_load(lock.read_text()) or {}).get("stages", {})) if lock.is_file() else set()
    ok, refused = [], {}
    for stage in repo.index.stages:
        if not stage.cmd or not _named(stage.addressing, targets):
            continue
        if stage.addressing not in recorded:
            refused[stage.addressing] = "never recorded in dvc.lock: run it"
            continue
        if not stage.changed(allow_missing=True):
            continue
        why = _refusal(stage, root)
        if why:
            refused[stage.addressing] = why
        else:
            ok.append(stage)
    return ok, refused


def relock(root: Path = Path("."), check: bool = False, targets=()) -> int:
    from dvc.repo import Repo

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from repro import canonical_lock

    root = Path(root)
    repo = Repo(str(root))
    with repo.lock:
        ok, refused = plan(repo, root, targets)
        for address, why in refused.items():
            print(f"refused {address}: {why}")
        if refused:
            print(f"{len(refused)} stage(s) refused: nothing recorded")
            return 1
        for stage in ok:
            print(f"{'would record' if check else 'record'} {stage.addressing}")
        if check or not ok:
            print(f"{len(ok)} stage(s) to record" if ok else "every stage matches dvc.lock: nothing to record")
            return 0
        for stage in ok:
            stage.save(allow_missing=True, run_cache=False)
        ok[0].dvcfile.dump_stages(ok, update_pipeline=False)  # one rewrite of dvc.lock for all
    order = [s.addressing for s in Repo(str(root)).index.stages]
    canonical_lock(order, root / "dvc.lock")
    print(f"recorded {len(ok)} stage(s) in dvc.lock")
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="list what would be recorded; change nothing")
    ap.add_argument("targets", nargs="*", help="only these stages (names, members or shell patterns); default all")
    args = ap.parse_args(argv)
    return relock(Path("."), check=args.check, targets=args.targets)


if __name__ == "__main__":
    sys.exit(main())
