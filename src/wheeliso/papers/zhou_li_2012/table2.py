"""Table 2 of the paper (the critical speeds and first modes of its design variants) beside
the analysis's, its one-sentence verdict and the criteria it implies
(:mod:`wheeliso.papers.zhou_li_2012.comparison` re-exports these)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from wheeliso.analysis.modal import mode_type_name
from wheeliso.analysis.wheel_modes import ModeList
from wheeliso.design.criteria import Criterion, ModelCriteria, speeds_in_range
from wheeliso.papers.types import Cell, PaperRow, StudyTable
from wheeliso.papers.zhou_li_2012 import printed as p
from wheeliso.papers.zhou_li_2012.studies import Table2Study, ZhouLi2012Studies, verdict_wheels
from wheeliso.units import to_rpm

if TYPE_CHECKING:  # the pipeline calls this module; papers sit below it
    from wheeliso.spec import Design

__all__ = ["table2_sentence", "table2_criteria"]


def _table2_rows(t: Table2Study) -> list[PaperRow]:
    """Table 2's rigid-mount frequencies beside the two-body wheel's rigid-mount model."""
    note = "rigid mount (base fixed), undamped, at rest; the bearing is fitted to it"
    return [PaperRow(f"Table 2 {name} on a rigid mount (two-body wheel)", "Hz", v, f, note)
            for name, v, f in zip(("radial translation", "axial translation", "rocking"),
                                  (p.TABLE2_RADIAL_HZ, p.TABLE2_AXIAL_HZ, p.TABLE2_ROCKING_HZ),
                                  t.rigid_mount_undamped_hz, strict=True)]


def _modes_cell(modes: ModeList) -> str:
    """The mode names of ``modes`` in order, "; " apart (a name may hold a comma)."""
    return "; ".join(mode_type_name(m) for m in modes.types)


def _verdict_words(criteria: Sequence[Criterion], model: str) -> str:
    """``"passes with <model>"``, or ``"fails with <model>: <shortfall>; ..."`` naming
    each failed criterion."""
    failed = [c.shortfall for c in criteria if c.verdict == "fail"]
    return f"passes with {model}" if not failed else f"fails with {model}: " + "; ".join(failed)


def table2_sentence(t: Table2Study, rigid: Sequence[Criterion] | None) -> str:
    """The Table 2 study's verdict beside the rigid wheel's on the same reduced model
    (``rigid``; None when the design's own wheel has a bearing): "The design passes with a
    rigid wheel; fails with the wheel's own modes: critical speed 4956 rpm in 3600-6000
    rpm." """
    own = _verdict_words(t.criteria, "the wheel's own modes")
    if rigid is None:
        return f"With the Table 2 bearing, the design {own}."
    return f"The design {_verdict_words(rigid, 'a rigid wheel')}; {own}."


def _table2_table(t: Table2Study, rigid: Sequence[Criterion] | None) -> StudyTable:
    """The Table 2 study: the wheel's own modes and the criteria of the two-body MWA."""
    wm = t.wheel_modes
    top = f"{to_rpm(wm.top_speed):.0f} rpm"
    seventh, crit = t.criterion("seventh_above_max_speed"), t.criterion(
        "no_critical_speed_in_range")
    band = crit.threshold  # the criterion's speed range [rpm]
    assert isinstance(band, tuple), band
    inside = ", ".join(f"{mode_type_name(c.mode_type)} at {to_rpm(abs(c.speed)):.1f} rpm "
                       f"({c.frequency_hz:.2f} Hz)" for c in wm.critical_in_range) or "none"
    records: tuple[dict[str, Cell], ...] = (
        {"case": "rigid mount, at rest (Table 2)", "modes": "radial, axial, rocking",
         "frequencies_hz": t.rigid_mount_undamped_hz,
         "note": f"undamped; paper {p.TABLE2_RADIAL_HZ:g}, {p.TABLE2_AXIAL_HZ:g}, "
                 f"{p.TABLE2_ROCKING_HZ:g} Hz"},
        {"case": "on the support, at rest", "modes": _modes_cell(wm.coupled_at_rest),
         "frequencies_hz": wm.coupled_at_rest.frequencies_hz,
         "note": "damped; the base moves: higher than on a rigid mount"},
        {"case": f"rigid mount, {top}", "modes": _modes_cell(wm.rigid_mount_at_top),
         "frequencies_hz": wm.rigid_mount_at_top.frequencies_hz,
         "note": "rocking splits: w^2 -/+ (Ifz/Ifx) W w - k_theta/Ifx = 0"},
        {"case": f"on the support, {top}", "modes": _modes_cell(wm.coupled_at_top),
         "frequencies_hz": wm.coupled_at_top.frequencies_hz, "note": "damped"},
        {"case": "criterion: seventh frequency above R2/60",
         "modes": "lowest mode above the six system modes",
         "frequencies_hz": () if seventh.value is None else (seventh.value,),
         "note": f"{seventh.verdict}: threshold {_num_text(seventh.threshold)} Hz; "
                 f"{seventh.note}"},
        {"case": "criterion: no imbalance-excited critical speed in the working range",
         "modes": inside,
         "frequencies_hz": tuple(c.frequency_hz for c in wm.critical_in_range),
         "note": f"{crit.verdict}: in the working range {_range_text(crit.threshold)}: "
                 + (", ".join(f"{v:.1f}" for v in speeds_in_range(t.critical_rpm, band))
                    or "none")
                 + " rpm (every imbalance-excited critical speed: "
                 + (", ".join(f"{v:.1f}" for v in t.critical_rpm) or "none") + " rpm)"},
    )
    return StudyTable(
        key="table2_wheel_modes",
        title="Zhou & Li (2012) MWA with its Table 2 wheel modes (two-body wheel)",
        note=("The paper's models treat the wheel as rigid; its Table 2 gives the wheel's own "
              "modes on a rigid mount. Here the flywheel sits on a bearing fitted to them "
              "(docs/wheel.md; damping ratio 2 %, assumed), in the reduced model on this "
              f"design's support. {table2_sentence(t, rigid)} The design's verdict counts "
              "every model its criteria were evaluated on, this one too, unless "
              "criteria.apply_to selects some (the rows below)."),
        columns=(("case", "case"), ("modes", "modes"), ("frequencies_hz", "frequencies [Hz]"),
                 ("note", "note")),
        records=records,
    )


def _range_text(x: float | tuple[float, float]) -> str:
    """A speed range [rpm] as ``3600-6000 rpm`` (a single value as ``3600 rpm``)."""
    return f"{x:g} rpm" if isinstance(x, float | int) else f"{x[0]:g}-{x[1]:g} rpm"


def _num_text(x: float | tuple[float, float]) -> str:
    return f"{x:g}" if isinstance(x, float | int) else ", ".join(f"{v:g}" for v in x)


def table2_criteria(design: Design, studies: ZhouLi2012Studies) -> tuple[ModelCriteria, ...]:
    """The Table 2 study's criteria (the reduced model, the wheel with its own modes) for
    the design's verdict, when :func:`~wheeliso.papers.zhou_li_2012.studies.
    verdict_wheels` counts it (the design's wheel is rigid)."""
    if studies.table2 is None or not verdict_wheels(design):
        return ()
    ((source, _),) = verdict_wheels(design)
    return (ModelCriteria("reduced_model", "wheel_own_modes", studies.table2.criteria,
                          source=source),)
