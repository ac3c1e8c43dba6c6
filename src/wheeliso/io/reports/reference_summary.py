"""The summary's paper comparison and its study tables (formats the pipeline's
:class:`~wheeliso.papers.PaperComparison`; computes nothing)."""

from __future__ import annotations

from dataclasses import dataclass

from wheeliso.io.reports.criteria_summary import fmt
from wheeliso.io.reports.modes_summary import num
from wheeliso.io.reports.peaks_summary import is_roundoff
from wheeliso.io.reports.record import JsonValue, Record
from wheeliso.papers import PaperComparison

__all__ = ["DIFFERENCE_ROUNDOFF_NOTE", "ReferenceSummary"]

#: The paper table's note for a difference shown as ``0*``.
DIFFERENCE_ROUNDOFF_NOTE = (
    "0\\*: wheeliso's value equals the paper's to 1e-9 of it; the rest is round-off "
    "(summary.json keeps the computed difference).")


def _plain(v: object) -> JsonValue:
    if isinstance(v, list | tuple):
        return [_plain(x) for x in v]
    if isinstance(v, bool | str | int) or v is None:
        return v
    return num(float(v))  # type: ignore[arg-type]


def _cell(v: JsonValue) -> str:
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, list):
        return ", ".join(_cell(x) for x in v)
    return "-" if v is None else (format(v, ".6g") if isinstance(v, float) else str(v))


@dataclass(frozen=True)
class PaperRowSummary(Record):
    """One quantity beside the paper's value."""

    quantity: str
    unit: str
    paper: float | None
    wheeliso: float | None
    difference: float | None
    note: str

    def difference_text(self) -> str:
        """``wheeliso - paper`` to 3 digits, ``0`` when they are equal, or ``0\\*``
        (Markdown for ``0*``) when it is round-off: within
        :data:`~wheeliso.io.reports.peaks_summary.ROUNDOFF_RTOL` of the larger value
        (e.g. 1.4e-14 Hz beside 80 Hz)."""
        d = self.difference
        if d == 0:
            return "0"  # equal to the last digit, not "+0"
        if (d and self.paper is not None and self.wheeliso is not None
                and is_roundoff(d, max(abs(self.paper), abs(self.wheeliso)))):
            return "0\\*"
        return fmt(d, "+.3g")


@dataclass(frozen=True)
class StudySummary(Record):
    """A study table of the paper: its columns (key, heading) and records."""

    title: str
    note: str
    columns: tuple[tuple[str, ...], ...]
    records: tuple[dict[str, JsonValue], ...]

    def markdown(self) -> list[str]:
        keys = [c[0] for c in self.columns]
        return [f"## {self.title}", "", self.note, "",
                "| " + " | ".join(c[1] for c in self.columns) + " |",
                "|---" * len(keys) + "|",
                *("| " + " | ".join(_cell(rec[k]) for k in keys) + " |"
                  for rec in self.records), ""]


@dataclass(frozen=True)
class ReferenceSummary(Record):
    """``summary.json["reference"]``: the paper comparison and its study tables."""

    name: str
    title: str
    note: str
    rows: tuple[PaperRowSummary, ...]
    studies: dict[str, StudySummary]

    @classmethod
    def of(cls, ref: PaperComparison) -> ReferenceSummary:
        return cls(ref.reference, ref.title, ref.note, tuple(
            PaperRowSummary(r.quantity, r.unit, num(r.paper), num(r.wheeliso),
                            num(r.difference), r.note) for r in ref.rows), {
            t.key: StudySummary(t.title, t.note, tuple(tuple(c) for c in t.columns), tuple(
                {k: _plain(v) for k, v in rec.items()} for rec in t.records))
            for t in ref.tables})

    def markdown(self) -> list[str]:
        lines = [x for t in self.studies.values() for x in t.markdown()]
        lines += [f"## Beside the paper: {self.title}", "", self.note, "",
                  "| quantity | paper | wheeliso | difference | note |", "|---|---|---|---|---|"]
        differences = [r.difference_text() for r in self.rows]
        for r, difference in zip(self.rows, differences, strict=True):
            u = r.unit if r.unit != "-" else ""
            lines.append(f"| {r.quantity} | {fmt(r.paper)} {u} | {fmt(r.wheeliso)} {u} | "
                         f"{difference} {u} | {r.note} |")
        if "0\\*" in differences:
            lines += ["", DIFFERENCE_ROUNDOFF_NOTE]
        return lines + [""]
