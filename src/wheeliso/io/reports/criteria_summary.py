"""The summary's design criteria and verdict: every criterion on every model evaluated
(formats :class:`~wheeliso.design.criteria.DesignVerdict`; computes nothing)."""

from __future__ import annotations

from dataclasses import dataclass

from wheeliso.design.criteria import Criterion, DesignVerdict
from wheeliso.io.reports.modes_summary import num
from wheeliso.io.reports.record import Record
from wheeliso.user_text import md_text

__all__ = ["CriterionRow", "Failure", "ModelCriteriaRow", "Verdict", "fmt", "verdict_lines"]


def fmt(x: float | tuple[float | None, ...] | list[float | None] | None,
        spec: str = ".4g") -> str:
    """A number (``-`` when absent) or a list of them, in ``spec``."""
    if x is None:
        return "-"
    if isinstance(x, tuple | list):
        return "[" + ", ".join(fmt(v, spec) for v in x) + "]"
    return format(x, spec)


@dataclass(frozen=True)
class CriterionRow(Record):
    """One criterion: its threshold, value and margin in ``unit``, and the verdict."""

    key: str
    description: str
    threshold: tuple[float | None, ...] | float | None
    value: float | None
    margin: float | None
    unit: str
    verdict: str
    note: str

    @classmethod
    def of(cls, c: Criterion) -> CriterionRow:
        thr = c.threshold
        return cls(c.key, c.description,
                   tuple(num(t) for t in thr) if isinstance(thr, tuple) else num(thr),
                   num(c.value), num(c.margin), c.unit, c.verdict, c.note)


@dataclass(frozen=True)
class ModelCriteriaRow(Record):
    """The criteria on one model, and whether the verdict counts them."""

    model: str
    platform_model: str
    wheel_model: str
    source: str
    counted: bool
    criteria: tuple[CriterionRow, ...]


@dataclass(frozen=True)
class Failure(Record):
    """A failed criterion of a counted model, with its shortfall in words."""

    model: str
    key: str
    description: str
    shortfall: str


@dataclass(frozen=True)
class Verdict(Record):
    """``verdict``: every model the criteria were evaluated on, whether it counts
    (``criteria.apply_to``), and every failed criterion of those that count."""

    passes: bool
    apply_to: tuple[str, ...]
    models: tuple[ModelCriteriaRow, ...]
    failures: tuple[Failure, ...]

    @classmethod
    def of(cls, v: DesignVerdict) -> Verdict:
        return cls(v.passes, tuple(v.apply_to), tuple(
            ModelCriteriaRow(m.model, m.platform_model, m.wheel_model, m.source, counted,
                             tuple(map(CriterionRow.of, m.criteria)))
            for m, counted in zip(v.models, v.counted, strict=True)), tuple(
            Failure(f.model, f.criterion.key, f.criterion.description, f.criterion.shortfall)
            for f in v.failures))

    def markdown(self) -> list[str]:
        """The ``## Design criteria`` section: the table, then the verdict in words."""
        lines = ["## Design criteria (Zhou & Li 2012, section 3.1)", "",
                 "Every criterion on every model the run evaluated them on; the verdict "
                 "counts " + ("the models `criteria.apply_to` selects" if self.apply_to
                              else "them all") + ":", "",
                 "| model | criterion | threshold | value | margin | verdict |",
                 "|---|---|---|---|---|---|"]
        for m in self.models:
            model = md_text(m.model) + ("" if m.counted else " (not counted: criteria.apply_to)")
            for c in m.criteria:
                u = c.unit
                note = f" ({md_text(c.note)})" if c.note else ""
                lines.append(f"| {model} | {md_text(c.description)}{note} | "
                             f"{fmt(c.threshold)} {u} | {fmt(c.value)} {u} | "
                             f"{fmt(c.margin)} {u} | "
                             f"**{c.verdict}** |")
        return lines + [x for line in verdict_lines(self) for x in ("", line)]


def verdict_lines(verdict: Verdict) -> list[str]:
    """The verdict in words: ``"verdict: pass ..."``, or one line per failed criterion
    naming its model and the numbers."""
    if verdict.passes:
        n, k = len(verdict.models), sum(1 for m in verdict.models if m.counted)
        if k < n:
            return [f"verdict: pass (every criterion on the models criteria.apply_to "
                    f"selects: {k} of the {n} evaluated)"]
        return ["verdict: pass (every criterion on "
                + ("the model evaluated)" if n == 1 else f"each of the {n} models evaluated)")]
    return [f"verdict: fail: {f.key} on the {md_text(f.model)}: {md_text(f.shortfall)}"
            for f in verdict.failures]
