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
    #: For an ``order`` claim that prints thesis values: the reproduced values, keyed as the claim's
    #: ``thesis`` entry (missing keys count as not measured). :func:`evaluate` applies the scale rule.
    values: dict | None = None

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
    """Run the evaluator of one claim; missing metrics or evaluator -> ``not yet run``.

    An ``order`` claim that prints thesis values goes through :func:`apply_scale_rule`: its evaluator
    must return the reproduced values (``ClaimResult.values``), or the claim cannot be judged.
    """
    fn = REGISTRY.get(spec["id"])
    if fn is None:
        return NOT_YET_RUN
    try:
        res = fn(metrics, spec)
    except MissingMetrics as exc:
        return ClaimResult("-", "not yet run", f"metrics file `{exc.args[0]}.json` not produced yet")
    if spec.get("kind") == "order" and "thesis" in spec and res.verdict != "not yet run":
        if res.values is None:
            raise ValueError(f"the evaluator of order claim {spec['id']} ({fn.__name__}) returns no reproduced values "
                             "for the thesis values it prints: the scale rule of claims.yaml cannot be applied")
        res = apply_scale_rule(spec, res)
    return res


#: The scale rule of ``claims.yaml`` (its header, kind ``order``): "reproduced" needs every printed
#: thesis value matched within a factor ``scale_tol`` (this default where the claim gives none) ...
SCALE_TOL_DEFAULT = 2.0
#: ... and a percentage whose thesis value is below this many percent also counts as within when it
#: is at most :data:`SMALL_PCT_SLACK_PP` percentage points away.
SMALL_PCT = 5.0
SMALL_PCT_SLACK_PP = 1.0


def flatten(tree: dict, prefix: str = "") -> dict[str, object]:
    """Nested dicts (and lists) -> ``{"a.b.0": leaf}``."""
    out: dict[str, object] = {}
    items = tree.items() if isinstance(tree, dict) else enumerate(tree)
    for k, v in items:
        key = f"{prefix}{k}"
        if isinstance(v, (dict, list, tuple)):
            out.update(flatten(v, key + "."))
        else:
            out[key] = v
    return out


def within_scale(key: str, thesis: float, got: float | None, factor: float) -> bool:
    """The claims.yaml scale test of one printed value: same sign and a ratio in [1/factor, factor];
    a thesis value of 0 needs exactly 0; a ``*_pct`` key whose thesis value is below
    :data:`SMALL_PCT` % also passes within :data:`SMALL_PCT_SLACK_PP` points."""
    if got is None or got != got:  # not measured, or NaN
        return False
    if key.rsplit(".", 1)[-1].endswith("_pct") and abs(thesis) < SMALL_PCT and abs(got - thesis) <= SMALL_PCT_SLACK_PP:
        return True
    if thesis == 0:
        return got == 0
    ratio = got / thesis
    return 1.0 / factor <= ratio <= factor


def apply_scale_rule(spec: dict, res: ClaimResult) -> ClaimResult:
    """An order claim with printed thesis values: the order alone is at most "partly reproduced";
    "reproduced" also needs every printed value within its scale (:func:`within_scale`). The check
    is written into ``why`` whatever the verdict."""
    factor = float(spec.get("scale_tol", SCALE_TOL_DEFAULT))
    thesis = {k: float(v) for k, v in flatten(spec["thesis"]).items()}
    got = flatten(res.values)
    unknown = sorted(set(got) - set(thesis))
    if unknown:
        raise ValueError(f"claim {spec['id']}: reproduced values {unknown} have no thesis value")
    off = []
    for key, t in thesis.items():
        g = got.get(key)
        if not within_scale(key, t, None if g is None else float(g), factor):
            off.append(f"{key} {'not measured' if g is None else f'{float(g):.4g}'} vs {t:.4g}"
                       + (f" (x{float(g) / t:.3g})" if g is not None and t != 0 else ""))
    n = len(thesis)
    if off:
        note = (f"scale: {n - len(off)} of {n} printed values within a factor {factor:g} of the thesis"
                f" (claims.yaml rule); off: {', '.join(off)}")
    else:
        note = f"scale: all {n} printed values within a factor {factor:g} of the thesis"
    verdict = res.verdict
    if off and verdict == "reproduced":
        verdict = "partly reproduced"
        note += "; so the order alone: partly reproduced"
    return ClaimResult(res.reproduced, verdict, f"{res.why}; {note}", res.values)


def rel_diff(reproduced: float, thesis: float) -> float:
    """Relative difference (reproduced - thesis) / |thesis|."""
    return (reproduced - thesis) / abs(thesis) if thesis != 0 else float("inf")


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
