"""Render ``thesis_tables.md``: every claim and reproduced thesis table, thesis value beside ours.

Contents, in order: title and provenance note; the count of claims per verdict; the Claims table
(one row per claim of ``claims.yaml``, in file order, verdicts from
:func:`selfconf.report.claims.evaluate`); one section per reproduced thesis table (Tables 5.4-5.6;
cells ``thesis / reproduced (relative difference)``); the Deviations table read from
``deviations.yaml``.

The text is deterministic: no timestamps, no absolute paths, reproduced values with 4 significant
digits, differences as percentages with 1 decimal. Thesis values are printed as transcribed
(up to 6 significant digits) so that no transcribed digit is hidden.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import yaml

from selfconf.config import ReportCfg
from selfconf.report import freshness
from selfconf.report import verdicts_ch6, verdicts_ch9, verdicts_ch10, verdicts_ch11, verdicts_ch12
from selfconf.report.claims import VERDICTS, ClaimResult, Metrics, MissingMetrics, evaluate, load_evaluators, rel_diff

DEFAULT_DEVIATIONS = "data/reference/deviations.yaml"
DEVIATION_KEYS = ("id", "topic", "thesis", "choice", "params")
DASH = "–"


# --------------------------------------------------------------------------------------------
# Formatting
# --------------------------------------------------------------------------------------------
def fmt_value(x: float | None) -> str:
    """A reproduced value: 4 significant digits; ``None`` -> '–'."""
    return DASH if x is None else f"{x:.4g}"


def fmt_thesis(x, nested: bool = False) -> str:
    """A thesis value (number, list or mapping) written compactly, numbers as transcribed."""
    if isinstance(x, dict):
        body = ", ".join(f"{k}: {fmt_thesis(v, nested=True)}" for k, v in x.items())
        return f"{{{body}}}" if nested else body
    if isinstance(x, (list, tuple)):
        return "[" + ", ".join(fmt_thesis(v, nested=True) for v in x) + "]"
    if x is None:
        return DASH
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        return str(x)
    return str(x) if isinstance(x, int) else f"{x:.6g}"


def compare(thesis: float | None, reproduced: float | None, points: bool = False) -> str:
    """``thesis / reproduced (difference)``: relative difference in %, or, with ``points``, the
    difference in percentage points (for cells that are themselves percentages)."""
    if thesis is None and reproduced is None:
        return DASH
    text = f"{fmt_thesis(thesis)} / {fmt_value(reproduced)}"
    if thesis is None or reproduced is None:
        return text
    if points:
        return f"{text} ({reproduced - thesis:+.1f} pp)"
    if thesis == 0:
        return text
    return f"{text} ({100.0 * rel_diff(reproduced, thesis):+.1f}%)"


def cell(text: object) -> str:
    """A Markdown table cell: '|' escaped, line breaks folded."""
    return " ".join(str(text).split()).replace("|", "\\|")


def row(cells) -> str:
    return "| " + " | ".join(cell(c) for c in cells) + " |"


def table(header, rows) -> list[str]:
    return [row(header), "|" + "---|" * len(header), *(row(r) for r in rows)]


def display_path(path: str | Path) -> str:
    """A path as printed in the report: relative (to the working directory) or its bare name."""
    path = Path(path)
    if not path.is_absolute():
        return path.as_posix()
    try:
        return path.relative_to(Path.cwd()).as_posix()
    except ValueError:
        return path.name


# --------------------------------------------------------------------------------------------
# Inputs
# --------------------------------------------------------------------------------------------
def load_yaml(path: str | Path):
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{display_path(path)}: not found")
    return yaml.safe_load(path.read_text())


def load_claims(path: str | Path) -> list[dict]:
    """The claims of ``claims.yaml`` in file order (its top-level groups flattened)."""
    data = load_yaml(path) or {}
    return [spec for group in data.values() for spec in (group or [])]


def judge(claims: list[dict], metrics: Metrics) -> list[tuple[dict, ClaimResult]]:
    """Each claim with its evaluated result; an evaluator that fails (other than for missing
    metrics, which is 'not yet run') stops the report, naming the claim."""
    load_evaluators()
    out = []
    for spec in claims:
        try:
            out.append((spec, evaluate(spec, metrics)))
        except Exception as exc:  # noqa: BLE001 - re-raised with the claim id
            raise RuntimeError(f"evaluator of claim {spec['id']} failed: {exc!r}") from exc
    return out


def verdict_counts(results: list[tuple[dict, ClaimResult]]) -> dict[str, int]:
    """Number of claims per verdict, every verdict of :data:`VERDICTS` present (zeros included)."""
    counts = dict.fromkeys(VERDICTS, 0)
    for _, res in results:
        counts[res.verdict] += 1
    return counts


# --------------------------------------------------------------------------------------------
# Sections
# --------------------------------------------------------------------------------------------
def header_section(cfg: ReportCfg) -> list[str]:
    return [
        "# Thesis tables: thesis values beside reproduced values",
        "",
        "This file is generated by `dvc repro` (stage `report`, `pipeline/report.py`) from the "
        f"pipeline's metrics, the claims in `{display_path(cfg.claims)}` and the thesis values "
        f"transcribed in `{display_path(cfg.reference)}`; it is never edited by hand. Every verdict "
        "is computed by code (`selfconf/report/verdicts_*.py`).",
        "",
    ]


def counts_section(counts: dict[str, int]) -> list[str]:
    rows = [[v, counts[v]] for v in VERDICTS] + [["total", sum(counts.values())]]
    return ["## Claims per verdict", "", *table(["verdict", "claims"], rows), ""]


def claims_section(results: list[tuple[dict, ClaimResult]]) -> list[str]:
    rows = [[spec["id"], spec["claim"], fmt_thesis(spec["thesis"]) if "thesis" in spec else "see claim",
             res.reproduced, res.verdict, res.why] for spec, res in results]
    header = ["id", "claim", "thesis value", "reproduced value", "verdict", "why they differ"]
    return ["## Claims", "", *table(header, rows), ""]


def _at(values: list | None, j: int):
    return values[j] if values is not None and j < len(values) else None


def joint_table(thesis: dict, runs: dict) -> list[str]:
    """Table 5.4 / 5.6 layout: one row per structure and joint, one column per RMS quantity."""
    quantities = ("e_rms", "tau_rms", "eta1_rms", "eta2_rms")
    rows = []
    for s, cells in thesis["rows"].items():
        run = runs.get(s) or {}
        for j in range(len(cells["e_rms"])):
            got = [_at(run.get(q), j) for q in quantities]
            rows.append([s if j == 0 else "", j + 1, *(compare(cells[q][j], g) for q, g in zip(quantities, got))])
    return table(["structure", "joint", "e_RMS", "tau_RMS", "eta1_RMS", "eta2_RMS"], rows)


def profiles_table(thesis: dict, prof: dict) -> list[str]:
    """Table 5.5 layout: one row per profile (matched by position), plus the stated means."""
    cols = ("eta1_dec", "eta1_sw", "d_eta1_pct", "eta2_cen", "eta2_sw", "d_eta2_pct")
    got_rows = prof.get("rows", [])
    rows = []
    for i, t in enumerate(thesis["rows"]):
        got = got_rows[i] if i < len(got_rows) else {}
        qdd = fmt_thesis(t["qdd_max"])
        if got and abs(got["qdd_max"] - t["qdd_max"]) > 1e-9 * abs(t["qdd_max"]):
            qdd += f" (run: {fmt_value(got['qdd_max'])})"
        rows.append([qdd, *(compare(t[c], got.get(c), points=c.endswith("pct")) for c in cols)])
    rows.append(["mean", "", "", compare(thesis["mean_d_eta1_pct"], prof.get("mean_d_eta1_pct"), points=True),
                 "", "", compare(thesis["mean_d_eta2_pct"], prof.get("mean_d_eta2_pct"), points=True)])
    header = ["qdd_max", "eta1_RMS dec", "eta1_RMS sw", "d_eta1 %", "eta2_RMS cen", "eta2_RMS sw", "d_eta2 %"]
    return table(header, rows)


#: Reproduced thesis tables: (thesis_values key, metrics file, part of it used, renderer).
TableSection = tuple[str, str, Callable[[dict], dict], Callable[[dict, dict], list[str]]]
TABLE_SECTIONS: list[TableSection] = [
    ("table_5_4", "ch5_comau", lambda m: m["ex1"], joint_table),
    ("table_5_5", "ch5_profiles", lambda m: m, profiles_table),
    ("table_5_6", "ch5_adrc", lambda m: m["ex1"], joint_table),
    ("table_9_1", "ch9", lambda m: m, verdicts_ch9.table_9_1),
    ("table_9_2", "ch9", lambda m: m, verdicts_ch9.table_9_2),
    ("table_10_1", "ch10", lambda m: m, verdicts_ch10.table_10_1),
    ("table_10_2", "ch10", lambda m: m, verdicts_ch10.table_10_2),
    ("table_12_2", "ch12", lambda m: m, verdicts_ch12.table_12_2),
    ("table_12_3", "ch12", lambda m: m, verdicts_ch12.table_12_3),
]


def tables_section(thesis_values: dict, metrics: Metrics) -> list[str]:
    out = ["## Thesis tables", "",
           "Cells: thesis value / reproduced value (relative difference; `pp`: difference in "
           "percentage points). '–' where the thesis gives no value.", ""]
    for key, name, part, render_fn in TABLE_SECTIONS:
        ref = thesis_values[key]
        number = key.removeprefix("table_").replace("_", ".")
        out.append(f"### Table {number}: {ref['title']}")
        out.append("")
        try:
            data = part(metrics.get(name))
        except MissingMetrics:
            out += [f"not yet run (`{name}.json` not produced yet)", ""]
            continue
        out += [f"Source: {ref['source']}; reproduced from `{name}.json`.", "", *render_fn(ref, data), ""]
    rest = [k for k in thesis_values if k not in {s[0] for s in TABLE_SECTIONS}]
    out += ["Also transcribed (parameters, or results of stages not built yet): "
            + ", ".join(f"`{k}`" for k in rest) + ".", ""]
    return out


def chapter_9_ablation_section(thesis_values: dict, metrics: Metrics) -> list[str]:
    """The Chapter 9 ablation (no thesis table), from ``ch9_ablation.json``."""
    from selfconf.report.ablation_ch9 import ablation_section

    try:
        data = metrics.get("ch9_ablation")
    except MissingMetrics:
        return ["## Chapter 9 ablation: why the agent collides", "",
                "not yet run (`ch9_ablation.json` not produced yet)", ""]
    try:
        ch9 = metrics.get("ch9")
    except MissingMetrics:
        ch9 = None
    return ablation_section(data, thesis_values["table_9_2"], ch9)


def chapter_6_section(metrics: Metrics) -> list[str]:
    """Chapter 6 (no thesis table): the switching policies per cost, from ``ch6.json``."""
    out = ["## Chapter 6: the DRL switching block", ""]
    try:
        data = metrics.get("ch6")
    except MissingMetrics:
        return out + ["not yet run (`ch6.json` not produced yet)", ""]
    return out + verdicts_ch6.ch6_table(data) + [""]


def chapter_11_section(claims: list[dict], metrics: Metrics) -> list[str]:
    """Chapter 11 (no thesis table): the indices of Sec 11.4 per case and strategy, from ``ch11.json``."""
    out = ["## Chapter 11: the hybrid planner, indices of Sec 11.4", ""]
    try:
        data = metrics.get("ch11")
    except MissingMetrics:
        return out + ["not yet run (`ch11.json` not produced yet)", ""]
    return out + verdicts_ch11.ch11_table(data, {c["id"]: c for c in claims}) + [""]


def sensitivity_section(thesis_values: dict, metrics: Metrics) -> list[str]:
    """How Example 1's joint-1 numbers of Table 5.4 move with the open Comau choices
    (``ch5_sensitivity.json``), under a first row holding the thesis' own joint-1 values."""
    out = ["## Sensitivity of Table 5.4 to the open Comau choices", ""]
    try:
        data = metrics.get("ch5_sensitivity")
    except MissingMetrics:
        return out + ["not yet run (`ch5_sensitivity.json` not produced yet)", ""]
    t = thesis_values["table_5_4"]["rows"]
    out += [f"Example {data['example'][2:]}, joint 1. In the thesis, Example 1 switches once, at the "
            "inversion (Fig 5.9).", ""]
    header = ["variant", "e_RMS sw", "e_RMS dec", "e_RMS cen", "tau_RMS sw", "tau_RMS dec", "tau_RMS cen",
              "eta_1 RMS dec", "eta_2 RMS cen", "switch times sw [s]"]
    thesis_row = ["**thesis**", *(fmt_thesis(t[m][q][0]) for q in ("e_rms", "tau_rms") for m in ("sw", "dec", "cen")),
                  fmt_thesis(t["dec"]["eta1_rms"][0]), fmt_thesis(t["cen"]["eta2_rms"][0]), "at the inversion"]
    rows = [thesis_row] + [[r["variant"], *(fmt_value(r[f"{q}_{m}"]) for q in ("e_rms", "tau_rms") for m in ("sw", "dec", "cen")),
             fmt_value(r["eta1_rms_dec"]), fmt_value(r["eta2_rms_cen"]),
             ", ".join(f"{t:.2f}" for t in r["switch_times_sw"]) or "none"] for r in data["rows"]]
    return out + table(header, rows) + [""]


def deviations_section(path: str | Path) -> list[str]:
    """The modelling choices where the thesis is silent or ambiguous, from ``deviations.yaml``
    (a list of {id, topic, thesis, choice, params}). A missing file is reported, not an error."""
    out = ["## Deviations", ""]
    if not Path(path).exists():
        return out + [f"`{display_path(path)}` not found: deviations are not recorded yet.", ""]
    entries = load_yaml(path) or []
    if not isinstance(entries, list):
        raise ValueError(f"{display_path(path)}: expected a list of deviation entries")
    rows = []
    for i, entry in enumerate(entries):
        missing = [k for k in DEVIATION_KEYS if not isinstance(entry, dict) or k not in entry]
        if missing:
            raise ValueError(f"{display_path(path)}: entry {i} lacks {', '.join(missing)}")
        params = ", ".join(f"`{p}`" for p in (entry["params"] or []))
        rows.append([entry["id"], entry["topic"], entry["thesis"], entry["choice"], params])
    if not rows:
        return out + ["No deviations recorded.", ""]
    return out + table(["id", "topic", "thesis", "choice", "params"], rows) + [""]


# --------------------------------------------------------------------------------------------
def render(cfg: ReportCfg, metrics_root: str | Path, deviations_path: str | Path = DEFAULT_DEVIATIONS) -> str:
    """The full text of ``thesis_tables.md`` (ends with one newline)."""
    metrics = Metrics(metrics_root)
    claims = load_claims(cfg.claims)
    results = judge(claims, metrics)
    lines = [
        *header_section(cfg),
        *counts_section(verdict_counts(results)),
        *claims_section(results),
        *tables_section(load_yaml(cfg.reference), metrics),
        *sensitivity_section(load_yaml(cfg.reference), metrics),
        *chapter_9_ablation_section(load_yaml(cfg.reference), metrics),
        *chapter_6_section(metrics),
        *chapter_11_section(claims, metrics),
        *freshness.section(),
        *deviations_section(deviations_path),
    ]
    return "\n".join(lines).rstrip("\n") + "\n"


def write(cfg: ReportCfg, metrics_root: str | Path, deviations_path: str | Path = DEFAULT_DEVIATIONS) -> Path:
    """Render and write ``cfg.output``; returns its path."""
    out = Path(cfg.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(render(cfg, metrics_root, deviations_path))
    return out
