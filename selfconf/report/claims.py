"""Claim verdicts: one evaluator per claim id of ``claims.yaml``, computed from the pipeline's metrics.

An evaluator is registered with :func:`claim` and receives the :class:`Metrics` store (the JSON
files under ``metrics/``) and the claim's entry of ``claims.yaml`` (id, claim, kind, thesis, tol).
It returns a :class:`ClaimResult`. Claims without an evaluator, or whose metrics are missing,
are reported as ``not yet run``: a verdict is never typed by hand.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from selfconf.io import read_json

VERDICTS = ("reproduced", "partly reproduced", "not reproduced", "not yet run")


@dataclass(frozen=True)
class ClaimResult:
    """What the report prints for one claim."""

    reproduced: str
    verdict: str
    why: str

    def __post_init__(self) -> None:
        if self.verdict not in VERDICTS:
            raise ValueError(f"verdict {self.verdict!r} is not one of {VERDICTS}")


NOT_YET_RUN = ClaimResult("-", "not yet run", "the chapter's stages are not built yet")


class MissingMetrics(LookupError):
    """Raised by :meth:`Metrics.get` when a metrics file is absent; the claim is 'not yet run'."""


class Metrics:
    """Read-only access to ``metrics/<name>.json`` files."""

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)

    def get(self, name: str) -> dict:
        path = self.root / f"{name}.json"
        if not path.exists():
            raise MissingMetrics(name)
        return read_json(path)


Evaluator = Callable[[Metrics, dict], ClaimResult]
REGISTRY: dict[str, Evaluator] = {}


def claim(claim_id: str) -> Callable[[Evaluator], Evaluator]:
    """Register ``fn`` as the evaluator of ``claim_id`` (one evaluator per id)."""

    def deco(fn: Evaluator) -> Evaluator:
        if claim_id in REGISTRY:
            raise ValueError(f"claim {claim_id} already has an evaluator ({REGISTRY[claim_id].__name__})")
        REGISTRY[claim_id] = fn
        return fn

    return deco


def evaluate(spec: dict, metrics: Metrics) -> ClaimResult:
    """Run the evaluator of one claim; missing metrics or evaluator -> ``not yet run``."""
    fn = REGISTRY.get(spec["id"])
    if fn is None:
        return NOT_YET_RUN
    try:
        return fn(metrics, spec)
    except MissingMetrics as exc:
        return ClaimResult("-", "not yet run", f"metrics file `{exc.args[0]}.json` not produced yet")


def rel_diff(reproduced: float, thesis: float) -> float:
    """Relative difference (reproduced - thesis) / |thesis|."""
    return (reproduced - thesis) / abs(thesis) if thesis != 0 else float("inf")


def load_evaluators() -> None:
    """Import every chapter's evaluator module so that they register themselves."""
    import importlib
    import pkgutil

    import selfconf.report as pkg

    for mod in pkgutil.iter_modules(pkg.__path__):
        if mod.name.startswith("verdicts_"):
            importlib.import_module(f"selfconf.report.{mod.name}")


def fmt(x: float | None) -> str:
    """Reproduced values: 4 significant digits; ``None`` -> '–'."""
    return "–" if x is None else f"{x:.4g}"


def pct(r: float) -> str:
    """A relative difference as a signed percentage with 1 decimal."""
    return f"{100.0 * r:+.1f}%"


def grade(held: int, total: int) -> str:
    """all -> reproduced, some -> partly reproduced, none -> not reproduced."""
    if held == total:
        return "reproduced"
    return "partly reproduced" if held > 0 else "not reproduced"


def checks_result(checks: list[tuple[str, bool]], shown: str) -> ClaimResult:
    held = [name for name, ok in checks if ok]
    failed = [name for name, ok in checks if not ok]
    why = "held: " + (", ".join(held) or "none")
    if failed:
        why += "; failed: " + ", ".join(failed)
    return ClaimResult(shown, grade(len(held), len(checks)), why)
