"""The files of a study: the table (CSV and Parquet), the kind's tables, ``study.md``, the
figure and the best (or nominal) design as a design file. Formats and writes only: every
number was computed by the kind's run.

The table is a pandas DataFrame, one row per design (sorted by ``point``), one column
per parameter (its design-file key, unit in the name) and metric (unit in the name),
and ``error``; Parquet (pyarrow) keeps the doubles and the column types exactly, CSV is
for spreadsheets.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from wheeliso.study.seam import PASSES_ALL, POINT_COLUMN, Parameter, StudyOutcome
from wheeliso.user_text import md_code, md_text

__all__ = ["StudyContext", "fixed_files", "write_study_files"]

TABLE_CSV = "table.csv"
TABLE_PARQUET = "table.parquet"
STUDY_MD = "study.md"
FIGURE = "study.png"


@dataclass(frozen=True)
class StudyContext:
    """What ``study.md`` says about the run besides the outcome."""

    study_path: str
    study_sha256: str
    design_path: str
    design_name: str
    kind: str
    seed: int
    seed_given: bool
    executor: str
    evaluated: int
    served: int
    elapsed_s: float


def design_file_name(label: str) -> str:
    """``best`` -> ``best_design.toml``."""
    return f"{label}_design.toml"


def fixed_files(figures: bool = True) -> list[str]:
    """The files every study writes (checked before the run; the kind adds its tables'
    CSVs and its design file)."""
    return [TABLE_CSV, TABLE_PARQUET, STUDY_MD, *([FIGURE] if figures else [])]


def write_study_files(outcome: StudyOutcome, parameters: Sequence[Parameter],
                      context: StudyContext, design_text: str | None, folder: Path,
                      *, figures: bool = True) -> list[str]:
    """Write every file into ``folder`` (the staging folder); returns their names."""
    table = outcome.table.sort_values(POINT_COLUMN, kind="mergesort").reset_index(drop=True)
    table.to_csv(folder / TABLE_CSV, index=False)
    table.to_parquet(folder / TABLE_PARQUET, index=False, engine="pyarrow")
    names = [TABLE_CSV, TABLE_PARQUET]
    for name, t in outcome.tables.items():
        t.to_csv(folder / f"study_{name}.csv", index=False)
        names.append(f"study_{name}.csv")
    if design_text is not None:
        (folder / design_file_name(outcome.best_label)).write_text(design_text, "utf-8")
        names.append(design_file_name(outcome.best_label))
    if figures:
        fig = outcome.plot(parameters)
        fig.savefig(folder / FIGURE, dpi=120)
        names.append(FIGURE)
    names.append(STUDY_MD)
    (folder / STUDY_MD).write_text(study_markdown(outcome, parameters, context, names),
                                   "utf-8")
    return names


def study_markdown(outcome: StudyOutcome, parameters: Sequence[Parameter],
                   context: StudyContext, files: Sequence[str]) -> str:
    """The text of ``study.md``."""
    seed = (f"{context.seed}" if context.seed_given else
            f"{context.seed} (drawn: add `seed = {context.seed}` to [study] to repeat it)")
    if context.kind == "grid":
        seed += "; a grid draws nothing"
    lines = [f"# Study ({context.kind}): {md_text(context.design_name)}", "",
             f"- study file: {md_code(context.study_path)} (SHA-256 with its base design "
             f"{context.study_sha256[:16]}...)",
             f"- base design: {md_code(context.design_path)}", f"- seed: {seed}",
             f"- executor: {context.executor}",
             f"- designs: {context.evaluated} evaluated in this run, {context.served} "
             f"served from the results file; {context.elapsed_s:.1f} s", "",
             "## Parameters", "", _markdown_table(_parameter_rows(parameters)), "",
             "## Results", ""]
    lines += ["| quantity | value |", "|---|---|"]
    lines += [f"| {k} | {_fmt(v)} |" for k, v in outcome.numbers.items()]
    lines += ["", *[f"- {n}" for n in outcome.notes], ""]
    if outcome.best is not None:
        lines += [f"The {outcome.best_label} design is written as "
                  f"`{design_file_name(outcome.best_label)}` (run it with `wheeliso analyze "
                  f"{design_file_name(outcome.best_label)}`):", "",
                  _markdown_table([{"parameter": k, "value": v}
                                   for k, v in outcome.best.items()]), "",
                  *_best_metrics(outcome)]
    for name, t in outcome.tables.items():
        lines += [f"## {name.replace('_', ' ').capitalize()}", "",
                  _markdown_table(t.to_dict("records")), ""]
    lines += ["## Files", "", *[f"- `{f}`" for f in files], ""]
    return "\n".join(lines)


def _best_metrics(outcome: StudyOutcome) -> list[str]:
    """The best design's row: the kind's metric and every criterion margin."""
    assert outcome.best is not None
    t = outcome.table
    mask = np.ones(len(t), dtype=bool)
    for k, v in outcome.best.items():
        mask &= t[k].to_numpy(dtype=float) == v
    if not mask.any():
        return []
    row = t[mask].iloc[0]
    metric = outcome.plot_settings.get("metric")
    cols = [c for c in t.columns if c == metric or str(c).startswith("margin_")
            or c == PASSES_ALL]
    if not cols:
        return []
    return ["Its metrics (margins are relative, >= 0 passes):", "",
            _markdown_table([{"metric": c, "value": float(row[c])} for c in cols]), ""]


def _parameter_rows(parameters: Sequence[Parameter]) -> list[dict[str, Any]]:
    rows = []
    for p in parameters:
        rows.append({"key": p.key, "unit": p.unit, "nominal": p.nominal,
                     "lower": _opt(p.lower), "upper": _opt(p.upper),
                     "grid": "" if p.values is None and p.n is None else
                     (len(p.values) if p.values is not None else p.n),
                     "tolerance": _opt(p.tolerance),
                     "distribution": "" if p.tolerance is None else
                     (f"normal, tolerance = {p.sigmas:g} sigma" if p.distribution == "normal"
                      else "uniform")})
    return rows


def _opt(x: float | None) -> Any:
    return "" if x is None else x


def _fmt(v: Any) -> str:
    if isinstance(v, bool) or not isinstance(v, int | float):
        return str(v)
    if isinstance(v, float) and math.isnan(v):
        return "-"
    if float(v).is_integer() and abs(v) < 1e9:
        return str(int(v))
    return f"{v:.6g}"


def _markdown_table(rows: Sequence[Mapping[str, Any]]) -> str:
    if not rows:
        return "(none)"
    cols = list(rows[0])
    out = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    out += ["| " + " | ".join(_fmt(r.get(c, "")) for c in cols) + " |" for r in rows]
    return "\n".join(out)

