"""The paper's printed values beside an analysis's: only reads results, solves nothing.

The paper is not self-consistent (see ``docs/zhou_li_2012.md``): its Table 3
"mathematical model" radial frequencies (8.74 / 14.49 Hz) do not follow from its own
Ks, hAS and hAF, while its no-gyroscope critical speeds (449 / 969 rpm) do. wheeliso
reproduces from the stated inputs and shows each paper value beside its own.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from wheeliso.analysis.critical import imbalance_critical_rpm
from wheeliso.analysis.modal import mode_type_name
from wheeliso.design.criteria import Criterion
from wheeliso.papers.types import PaperComparison, PaperRow, StudyTable
from wheeliso.papers.zhou_li_2012 import printed as p
from wheeliso.papers.zhou_li_2012.designs import (
    REFERENCE,
)
from wheeliso.papers.zhou_li_2012.differences import design_differences, differences_note
from wheeliso.papers.zhou_li_2012.studies import ZhouLi2012Studies
from wheeliso.papers.zhou_li_2012.table2 import (
    _table2_rows,
    _table2_table,
    table2_criteria,
    table2_sentence,
)
from wheeliso.units import to_rpm

if TYPE_CHECKING:  # the pipeline calls this module; papers sit below it
    from wheeliso.control.study.run import ActiveControlResult
    from wheeliso.papers.zhou_li_2012.control_fit import ZhouLi2012Control
    from wheeliso.pipeline import DesignAnalysis, SystemAnalysis

__all__ = ["TITLE", "compare", "comparison", "platform_comparison",
           "control_comparison", "design_differences", "differences_note", "table2_criteria",
           "table2_sentence"]

TITLE = "Zhou & Li (2012)"
NOTE = ("Reproduced from the paper's stated inputs; nothing is tuned to a printed number. "
        "The paper's Table 3 radial values do not follow from its own Ks, hAS and hAF (see "
        "docs/zhou_li_2012.md).")
_RADIAL = (0, 1, 4, 5)


def _nearest(values: list[float], target: float) -> float | None:
    return min(values, key=lambda v: abs(v - target)) if values else None


def _by_type(frequencies: list[float], types: list[str], paper_types: tuple[str, ...]
             ) -> list[float | None]:
    """For each paper mode, wheeliso's mode of the same type, the k-th of its type for the
    paper's k-th of that type (by frequency); None where wheeliso has none (e.g. an
    overdamped axial mode), so no paper mode is set beside a mode of another type."""
    ours: dict[str, list[float]] = {}
    for f, t in sorted(zip(frequencies, types, strict=True)):
        ours.setdefault(t, []).append(float(f))
    seen: dict[str, int] = {}
    out: list[float | None] = []
    for t in paper_types:
        k = seen.get(t, 0)
        seen[t] = k + 1
        of_type = ours.get(t, [])
        out.append(of_type[k] if k < len(of_type) else None)
    return out


def comparison(analysis: DesignAnalysis | SystemAnalysis,
               studies: ZhouLi2012Studies | None = None) -> list[PaperRow]:
    """The paper's passive-analysis values (section 3.3) beside ``analysis``'s."""
    rows: list[PaperRow] = []
    ours = _by_type(list(analysis.at_rest.frequencies_hz), list(analysis.at_rest.types),
                    p.TABLE3_MODE_TYPES[:len(p.TABLE3_MATH_MODEL_HZ)])
    for i, (v, f) in enumerate(zip(p.TABLE3_MATH_MODEL_HZ, ours, strict=True)):
        note = ("radial: paper value inconsistent with its Ks, hAS, hAF (docs/zhou_li_2012.md)"
                if i in _RADIAL else "")
        if f is None:
            name = mode_type_name(p.TABLE3_MODE_TYPES[i])
            note = _join(note, f"wheeliso has no vibrating {name} mode (overdamped)")
        rows.append(PaperRow(f"Table 3 mode {i + 1} (mathematical model)", "Hz", v, f, note))
    pairs = list(zip(analysis.at_rest.frequencies_hz, analysis.at_rest.types, strict=True))
    axial = [float(x) for x, t in pairs if t == "axial_translation"]
    tors = [float(x) for x, t in pairs if t == "axial_rotation"]
    rows.append(PaperRow("axial translation w5", "Hz", p.AXIAL_TRANSLATION_HZ,
                         axial[0] if axial else None))
    rows.append(PaperRow("axial rotation w6", "Hz", p.AXIAL_ROTATION_HZ,
                         tors[0] if tors else None, "Table 3 prints 9.37"))
    gyro = imbalance_critical_rpm(analysis.critical)
    rows.append(PaperRow("critical speed, forward whirl w2", "rpm", p.CRITICAL_GYRO_RPM,
                         _nearest(gyro, p.CRITICAL_GYRO_RPM), "paper read it off Fig. 6"))
    plain = imbalance_critical_rpm(analysis.critical_no_gyro)
    for v in p.CRITICAL_NO_GYRO_RPM:
        rows.append(PaperRow("critical speed without gyroscopic term", "rpm", v,
                             _nearest(plain, v)))
    diag = analysis.campbell
    fwd = [b for b, lab in enumerate(diag.labels) if lab == "forward"]
    if fwd:
        b = fwd[int(diag.frequencies_hz[-1, fwd].argmax())]
        slope = float(np.gradient(diag.eigenvalues[:, b].imag, diag.speeds)[-1])
        rows.append(PaperRow("slope of the second forward branch d(omega)/d(Omega)", "-",
                             p.ASYMPTOTE_RATIO, slope,
                             f"at {to_rpm(diag.speeds[-1]):.0f} rpm; tends to Ifz/(Ifx+Ibx) "
                             "from below"))
    if studies is not None:
        rows += _ratio_098_rows(studies)
        if studies.table2 is not None:
            rows += _table2_rows(studies.table2)
    return rows


def _join(a: str, b: str) -> str:
    return f"{a}; {b}" if a else b


def _ratio_098_rows(studies: ZhouLi2012Studies) -> list[PaperRow]:
    """Section 3.3.3's second critical speed, both readings of the 0.98 wheel."""
    rows = []
    readings = (("(a) Ifz lowered", studies.ratio_098_critical_rpm,
                 "Ifz = 0.98 (Ifx + Ibx), transverse inertia kept"),
                ("(b) Ifx = Ify raised", studies.ratio_098_transverse_critical_rpm,
                 "Ifx = Ify = Ifz/0.98 - Ibx, Ifz kept (the paper's 1.143 case keeps Ifz); "
                 "W2 ~ 1/sqrt(It - Ip)"))
    for label, speeds, note in readings:
        high = [s for s in speeds if s > 2000.0]
        rows.append(PaperRow(f"second critical speed, Ifz/(Ifx+Ibx) = {p.RATIO_098:g}, "
                             f"{label}", "rpm", p.RATIO_098_CRITICAL_RPM,
                             high[0] if high else None, note))
    return rows


def platform_comparison(analysis: DesignAnalysis) -> list[PaperRow]:
    """The paper's FE-platform values (Ks, hAS, Table 3 FEM column) beside ours.

    Empty for a design without a platform geometry.
    """
    pa = analysis.platform
    if pa is None:
        return []
    units = ("N/m", "N/m", "N/m", "N m/rad", "N m/rad", "N m/rad")
    rows = [PaperRow(f"Ks {label} (effective stiffness at S)", unit, v, float(ours))
            for label, unit, v, ours in zip(("kx", "ky", "kz", "ka", "kb", "kg"), units,
                                            p.KS_PAPER, pa.effective.Ks, strict=True)]
    rows.append(PaperRow("h_AS", "m", p.H_AS_PAPER_M, float(pa.effective.h_AS)))
    mesh = pa.modes.mesh
    r = np.hypot(mesh.nodes[list(mesh.clamp_nodes), 0], mesh.nodes[list(mesh.clamp_nodes), 1])
    rows.append(PaperRow("moment arm of the base nodes, Eq. (8): lh1 + lh2 + lh3", "m",
                         p.MOMENT_ARM_LH_SUM_M, float(r.max()),
                         "wheeliso: the clamp radius of the layout, r x F at the nodes "
                         "(docs/fe.md)"))
    f = pa.modes.frequencies_hz if pa.bare is None else pa.bare.modes.frequencies_hz
    for i, v in enumerate(p.TABLE3_FEM_HZ):
        note = "undamped, at rest"
        if i in _RADIAL:
            note += "; radial: paper behaves as if h_AF ~ 0 (docs/fe.md)"
        if pa.bare is not None:
            note += "; platform without the piezo layers (the paper's section 3.3)"
        rows.append(PaperRow(f"Table 3 mode {i + 1} (FEM)", "Hz", v,
                             float(f[i]) if i < f.size else None, note))
    gyro = imbalance_critical_rpm(analysis.critical)
    if pa.bare is None:
        rows.append(PaperRow("critical speed, forward whirl (FE model)", "rpm",
                             p.CRITICAL_GYRO_RPM, _nearest(gyro, p.CRITICAL_GYRO_RPM),
                             "paper read it off Fig. 6"))
        return rows
    rows += [
        PaperRow("critical speed, forward whirl (FE model as analysed, with piezo layers)",
                 "rpm", p.CRITICAL_WITH_PIEZO_RPM, _nearest(gyro, p.CRITICAL_WITH_PIEZO_RPM),
                 "headline Campbell diagram, open loop"),
        PaperRow("critical speed, forward whirl (bare platform, for comparison)", "rpm",
                 p.CRITICAL_GYRO_RPM, pa.bare.critical_rpm,
                 "without the piezo layers; paper read it off Fig. 6"),
    ]
    return rows


def control_comparison(result: ActiveControlResult,
                       studies: ZhouLi2012Control | None = None) -> list[PaperRow]:
    """Section 4.3 (Table 4, 650 -> 681 rpm, rank 10 of 12, Figs. 11 and 16) beside ours;
    with ``studies`` also the paper's off-resonance condition and the Table 4 fit."""
    at = f"at {to_rpm(result.speed):.1f} rpm (paper {p.CRITICAL_WITH_PIEZO_RPM:g} rpm)"
    rows = [
        PaperRow("critical speed without piezo layers (FE model)", "rpm",
                 p.CRITICAL_GYRO_RPM, float(to_rpm(result.critical_passive.speed))),
        PaperRow("critical speed with piezo layers", "rpm", p.CRITICAL_WITH_PIEZO_RPM,
                 float(to_rpm(result.critical_piezo.speed))),
    ]
    rep = result.controllability
    bad = ", ".join(rep.uncontrollable_modes) or "none"
    rows.append(PaperRow(f"controllability rank of the first six modes (of "
                         f"{p.CONTROLLABILITY_SIZE})", "-", p.CONTROLLABILITY_RANK,
                         float(rep.rank), f"of {rep.n_states}; uncontrollable: {bad} "
                         f"(paper: {p.UNCONTROLLABLE_MODE})"))
    after = _after_control_note(result)
    assumed = None if studies is None else studies.assumed
    for row in result.damping:
        printed = p.TABLE4.get(row.label)
        if printed is None:
            continue
        kind, _, imag, z0, z1 = printed
        rows += [
            PaperRow(f"Table 4 {row.label} ({kind}) damped frequency before control", "Hz",
                     imag, float(row.eigenvalue_before_hz.imag), at),
            PaperRow(f"Table 4 {row.label} damping ratio before control", "-", z0,
                     float(row.damping_before), at),
            PaperRow(f"Table 4 {row.label} damping ratio after control", "-", z1,
                     float(row.damping_after), after),
        ]
        if assumed is not None and row.label in assumed.damping_after:
            rows.append(PaperRow(
                f"Table 4 {row.label} damping ratio after control, assumed Rf = "
                f"{assumed.Rf:.3g} Ohm", "-", z1, float(assumed.damping_after[row.label]),
                f"Gc = {assumed.gain:g}, Gc Rf d31^2 = {assumed.product:.3g} Ohm m^2/V^2: "
                "the assumed amplifier, trend only"))
    if "static" in result.steady:
        rows.append(PaperRow("steady Fx_out controlled / uncontrolled, static imbalance",
                             "-", p.STEADY_RATIO_BELOW,
                             float(result.steady["static"].ratio("Fx_out")),
                             "paper (Fig. 11): below one third"))
    gs = result.gain_study
    if len(gs.gains):
        rows += [
            PaperRow(f"gain study Fx_out at Gc = {gs.gains[0]:g}", "N",
                     p.GAIN_STUDY_FX_OUT_N[0], float(gs.Fx_out[0]), "read off Fig. 16"),
            PaperRow(f"gain study Fx_out at Gc = {gs.gains[-1]:g}", "N",
                     p.GAIN_STUDY_FX_OUT_N[1], float(gs.Fx_out[-1]),
                     f"read off Fig. 16: flat above Gc ~ {p.GAIN_STUDY_KNEE:g}"),
            PaperRow("gain study largest actuator voltage", "V", p.GAIN_STUDY_VA_MAX_V,
                     float(gs.max_actuator_voltage.max()), "read off Fig. 16: up to about"),
        ]
    if studies is not None:
        rows += _detuned_rows(result, studies) + _fit_rows(studies)
    return rows


def _after_control_note(result: ActiveControlResult) -> str:
    """What the "after control" rows of the study are: the fitted preset or not."""
    from wheeliso.papers.zhou_li_2012.control_fit import (  # the control path only
        FITTED_GAIN,
        FITTED_RF_OHM,
        fitted_product,
        is_fitted_preset,
    )

    s, g = result.settings, float(result.law.gain)
    if is_fitted_preset(s, g):
        return (f"the paper preset: fitted Gc Rf d31^2 = {fitted_product():.3g} Ohm m^2/V^2 "
                f"(Gc = {FITTED_GAIN:g}, Rf = {FITTED_RF_OHM:.4g} Ohm with PZT-5A's d31), a "
                "fit to w1-w5, not a paper value; the paper gives neither d31 nor Rf")
    return (f"Gc = {g:g}, Rf = {s.Rf:.4g} Ohm, Gc Rf d31^2 = "
            f"{g * s.Rf * s.piezo_material.d31**2:.3g} Ohm m^2/V^2, not the fitted preset "
            f"({fitted_product():.3g}): trend only")


def _detuned_rows(result: ActiveControlResult, studies: ZhouLi2012Control) -> list[PaperRow]:
    """Figs. 11 and 16 at exact resonance (the worst case) and at the paper's offset."""
    d = studies.detuned
    cond = (f"paper's condition: {d.offset_hz:.4f} Hz above w2 = {d.w2_hz:.3f} Hz "
            f"({d.half_bandwidths:.1f} half-bandwidths), {to_rpm(d.speed):.1f} rpm")
    rows = [
        PaperRow("steady Fx_out uncontrolled, static imbalance, at exact resonance", "N",
                 p.FIG11_FX_OUT_UNCONTROLLED_N, float(result.steady["static"].open_loop[
                     "Fx_out"]) if "static" in result.steady else None,
                 "worst case: excitation on w2 (the paper's is off it)"),
        PaperRow("steady Fx_out uncontrolled, static imbalance, detuned", "N",
                 p.FIG11_FX_OUT_UNCONTROLLED_N, float(d.steady.open_loop["Fx_out"]), cond),
        PaperRow(f"steady Fx_out controlled / uncontrolled, detuned, Gc = {result.law.gain:g}",
                 "-", p.STEADY_RATIO_BELOW, float(d.steady.ratio("Fx_out")),
                 "paper (Fig. 11): below one third"),
    ]
    gs = d.gain_study
    if len(gs.gains):
        knee = int(np.argmin(np.abs(gs.gains - p.GAIN_STUDY_KNEE)))
        rows += [
            PaperRow(f"gain study Fx_out at Gc = {gs.gains[-1]:g}, detuned", "N",
                     p.GAIN_STUDY_FX_OUT_N[1], float(gs.Fx_out[-1]), "read off Fig. 16"),
            PaperRow(f"gain study Fx_out(Gc = {gs.gains[-1]:g}) / Fx_out(Gc = "
                     f"{gs.gains[knee]:g}), detuned", "-", 1.0,
                     float(gs.Fx_out[-1] / gs.Fx_out[knee]),
                     f"paper: flat above Gc ~ {p.GAIN_STUDY_KNEE:g} (Fig. 16)"),
        ]
    return rows


def _fit_rows(studies: ZhouLi2012Control) -> list[PaperRow]:
    """Table 4 after control with the least-squares ``Gc Rf d31^2``."""
    f = studies.fit
    head = (f"fit: Gc Rf d31^2 = {f.product:.4g} Ohm m^2/V^2 (+-{100 * f.relative_std:.1f}%)"
            f", i.e. Rf = {f.rf_at_default_gain:.4g} Ohm at Gc = 200 with PZT-5A's d31; "
            "the paper gives neither d31 nor Rf")
    return [PaperRow(f"Table 4 {k} damping ratio after control, fitted Gc Rf d31^2", "-", q,
                     z, head if i == 0 else f"residual {z - q:+.5f}")
            for i, (k, q, z) in enumerate(zip(f.labels, f.paper, f.fitted, strict=True))]


def _tables(studies: ZhouLi2012Studies, rigid: Sequence[Criterion] | None
            ) -> tuple[StudyTable, ...]:
    extra = () if studies.table2 is None else (_table2_table(studies.table2, rigid),)
    if not studies.layouts and not studies.mesh:
        return extra
    layouts = StudyTable(
        key="layouts", title="Fold layouts beside the paper's Ks and h_AS",
        note=("Each reading of the paper's partly open fold layout (docs/fe.md), computed "
              "from the same stated inputs. Paper: Ks = "
              + ", ".join(f"{k:g}" for k in p.KS_PAPER) + f", h_AS = {p.H_AS_PAPER_M:g} m."),
        columns=(("layout", "layout"), ("Ks", "Ks [N/m, N m/rad]"), ("h_AS_m", "h_AS [m]"),
                 ("residual", "residual"),
                 ("relative_difference", "(ours - paper) / paper, Ks and h_AS")),
        records=tuple({"layout": r.layout, "Ks": r.Ks, "h_AS_m": r.h_AS,
                       "residual": r.residual, "relative_difference": r.relative_difference}
                      for r in studies.layouts),
    )
    mesh = StudyTable(
        key="mesh_and_beam_mass", title="Table 3 (FEM column) vs mesh density and beam mass",
        note=("Undamped natural frequencies at rest [Hz]; paper: "
              + ", ".join(f"{f:.2f}" for f in p.TABLE3_FEM_HZ) + "."),
        columns=(("elements_per_segment", "elements per segment"),
                 ("beam_mass", "beam mass"), ("frequencies_hz", "modes 1-7 [Hz]")),
        records=tuple({"elements_per_segment": r.elements_per_segment,
                       "beam_mass": r.beam_mass, "frequencies_hz": r.frequencies_hz}
                      for r in studies.mesh),
    )
    return (layouts, mesh, *extra)


def compare(analysis: DesignAnalysis, studies: ZhouLi2012Studies) -> PaperComparison:
    """Every printed value of the paper that ``analysis`` can be set beside.

    For a platform design: the FE values, then the passive rows of the reduced model
    beside it (the paper's section 3.3 model), then section 4.3 if it has ``[control]``.
    """
    if analysis.platform is None:
        rows = comparison(analysis, studies)
    else:
        rows = platform_comparison(analysis) + comparison(analysis.platform.reduced.analysis,
                                                        studies)
    if analysis.control is not None:  # studies.control: computed by the pipeline
        rows += control_comparison(analysis.control, studies.control)
    differences = design_differences(analysis.design)
    note = differences_note(differences) if differences else NOTE
    if analysis.design.wheel.bearing is not None:
        note += (" This design's wheel is a two-body wheel (its flywheel on a bearing, "
                 "docs/wheel.md) where the paper's is rigid: the passive rows (branch slope, "
                 "the 0.98 what-if, Table 3's seventh mode) differ by the wheel's own modes.")
    rigid = None
    if analysis.design.wheel.bearing is None:  # the rigid wheel on the same reduced model
        rigid = (analysis.platform.reduced.analysis if analysis.platform is not None
                 else analysis).criteria
    return PaperComparison(reference=REFERENCE, title=TITLE, note=note, rows=tuple(rows),
                           tables=_tables(studies, rigid), studies=studies,
                           criteria=table2_criteria(analysis.design, studies))


