"""``summary.json`` and ``summary.md``: every reported number, units in keys or beside them."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from wheeliso._version import __version__
from wheeliso.analysis.critical import CriticalSpeed, imbalance_critical_rpm
from wheeliso.analysis.harmonic_peaks import HarmonicPeaks
from wheeliso.analysis.modal import ModalResult, mode_type_name
from wheeliso.design.criteria import Criterion, DesignVerdict
from wheeliso.io.designfile.fold import general_platform_markdown, general_platform_summary
from wheeliso.io.reports.spectra_summary import spectra_markdown, spectra_summary
from wheeliso.io.reports.wheel_modes_summary import wheel_modes_markdown, wheel_modes_summary
from wheeliso.models.outputs import TRANSMITTED_OUTPUTS
from wheeliso.papers import PaperComparison
from wheeliso.pipeline import DesignAnalysis
from wheeliso.units import to_g_cm, to_g_cm2, to_rpm

__all__ = ["SUMMARY_SCHEMA_VERSION", "summary_dict", "summary_markdown", "peak_table",
           "verdict_lines"]

_PEAK_OUTPUTS = tuple((c.name, c.key_unit) for c in TRANSMITTED_OUTPUTS)

#: Version of the layout of ``summary.json``. 2: critical speeds have fractional
#: ``order`` values and ``excited_by`` (the disturbances' names);
#: ``harmonic_peaks_in_speed_range`` added. 3: the axial mode types are named
#: ``axial_translation`` and ``axial_rotation`` (were ``axial``, ``torsional``).
SUMMARY_SCHEMA_VERSION = 3


def _num(x: float | None, digits: int = 10) -> float | None:
    if x is None or not math.isfinite(float(x)):
        return None
    return float(f"{float(x):.{digits}g}")


def _plain(v: Any) -> Any:
    if isinstance(v, list | tuple):
        return [_plain(x) for x in v]
    if isinstance(v, bool | str | int) or v is None:
        return v
    return _num(float(v))


def _modes(res: ModalResult) -> list[dict[str, Any]]:
    return [
        {"mode": i + 1, "frequency_hz": _num(f), "mode_type": t, "damping_ratio": _num(z)}
        for i, (f, t, z) in enumerate(zip(res.frequencies_hz, res.types, res.damping_ratios,
                                          strict=True))
    ]


def _modes_table(modes: list[dict[str, Any]]) -> list[str]:
    lines = ["| mode | frequency [Hz] | type | damping ratio |", "|---|---|---|---|"]
    for m in modes:
        lines.append(f"| {m['mode']} | {m['frequency_hz']:.3f} | "
                     f"{mode_type_name(m['mode_type'])} | "
                     f"{m['damping_ratio']:.5f} |")
    return lines


def _critical(c: CriticalSpeed) -> dict[str, Any]:
    return {
        "speed_rpm": _num(float(to_rpm(c.speed))),
        "frequency_hz": _num(c.frequency_hz),
        "mode_type": c.mode_type,
        "order": _num(c.order),
        "excited_by_imbalance": c.excited_by_imbalance,
        "excited_by": list(c.excitations),
        "refined_by_root_finding": c.refined,
    }


def peak_table(analysis: DesignAnalysis, *, in_range: bool) -> dict[str, dict[str, Any]]:
    """Peak output amplitudes per imbalance case, over the working range or the sweep."""
    out: dict[str, dict[str, Any]] = {}
    lo, hi = analysis.speed_range
    for case, resp in analysis.responses.items():
        w = np.abs(resp.speeds)
        mask = (w >= lo - 1e-9) & (w <= hi + 1e-9) if in_range else np.ones_like(w, bool)
        row: dict[str, Any] = {}
        if not np.any(mask):
            out[case] = row
            continue
        for name, unit in _PEAK_OUTPUTS:
            amp = resp.amplitude(name)[mask]
            i = int(np.argmax(amp))
            row[f"{name}_{unit}"] = {
                "amplitude": _num(amp[i]),
                "at_speed_rpm": _num(float(to_rpm(resp.speeds[mask][i]))),
            }
        for label, (xn, yn), unit in (("F_radial_out", ("Fx_out", "Fy_out"), "N"),
                                      ("M_radial_out", ("Mx_out", "My_out"), "N_m")):
            amp = resp.resultant(xn, yn)[mask]
            i = int(np.argmax(amp))
            row[f"{label}_{unit}"] = {
                "amplitude": _num(amp[i]),
                "at_speed_rpm": _num(float(to_rpm(resp.speeds[mask][i]))),
            }
        out[case] = row
    return out


def summary_dict(analysis: DesignAnalysis,
                 provenance: dict[str, Any] | None = None) -> dict[str, Any]:
    """All reported numbers as plain JSON types; ``provenance`` (versions, command,
    design-file hash, the design as resolved: :func:`wheeliso.io.designfile.provenance.provenance`)
    is stored as given under ``"provenance"``."""
    d = analysis.design
    w = d.wheel
    lo, hi = (float(to_rpm(v)) for v in analysis.speed_range)
    modes = _modes(analysis.at_rest)
    criteria = [_criterion(c) for c in analysis.criteria]
    out: dict[str, Any] = {
        "wheeliso_version": __version__,
        "summary_schema_version": SUMMARY_SCHEMA_VERSION,
        "design": d.name,
        "model": analysis.system.name,
        "wheel": {
            "kind": w.kind,
            "mass_kg": _num(w.mass),
            "inertia_kg_m2": [_num(v) for v in w.inertia],
            "spin_inertia_kg_m2": _num(w.spin_inertia),
            "inertia_ratio_Ifz_over_Ifx_plus_Ibx": _num(w.inertia_ratio),
            "static_imbalance_g_cm": _num(to_g_cm(w.static_imbalance)),
            "dynamic_imbalance_g_cm2": _num(to_g_cm2(w.dynamic_imbalance)),
            "speed_range_rpm": [_num(float(to_rpm(v))) for v in w.speed_range],
        },
        "abs_speed_range_rpm": [_num(lo), _num(hi)],
        "sweep_rpm": {
            "start": _num(float(to_rpm(analysis.campbell.speeds[0]))),
            "stop": _num(float(to_rpm(analysis.campbell.speeds[-1]))),
            "n_speeds": int(analysis.campbell.speeds.size),
        },
        "natural_frequencies_at_rest": modes,
        "campbell_branches": list(analysis.campbell.labels),
        "critical_speeds": {
            "with_gyroscopic": [_critical(c) for c in analysis.critical],
            "without_gyroscopic": [_critical(c) for c in analysis.critical_no_gyro],
        },
        "criteria": criteria,
        "criteria_model": analysis.verdict.models[0].model,
        "verdict": _verdict(analysis.verdict),
        "all_criteria_pass": analysis.verdict.passes,
        "peak_transmission_in_speed_range": peak_table(analysis, in_range=True),
        "peak_transmission_over_sweep": peak_table(analysis, in_range=False),
        "harmonic_peaks_in_speed_range": {
            name: _harmonic_peaks(p) for name, p in analysis.harmonic_peaks.items()},
    }
    if provenance is not None:
        out["provenance"] = provenance
    if analysis.at_speed is not None:
        m = analysis.at_speed
        out["modes_at_speed"] = {"speed_rpm": _num(float(to_rpm(m.speed))),
                                 "modes": _modes(m)}
    if analysis.wheel_modes is not None and w.bearing is not None:
        out["wheel_modes"] = wheel_modes_summary(analysis.wheel_modes, w.bearing,
                                                 analysis.criteria)
    if analysis.run_up is not None:
        from wheeliso.io.reports.run_up_summary import run_up_summary

        out["run_up"] = run_up_summary(analysis.run_up)
    if analysis.platform is not None:
        out["platform"] = _platform_dict(analysis)
    if analysis.control is not None:
        from wheeliso.io.reports.control_summary import control_summary

        out["active_control"] = control_summary(analysis.control)
    if analysis.control_laws is not None:
        from wheeliso.io.reports.control_laws_summary import laws_summary

        out["control_laws"] = laws_summary(analysis.control_laws)
    _limit_sections(analysis, out)
    if analysis.reference is not None:
        out["reference"] = _reference_dict(analysis.reference)
    if analysis.spectra is not None:
        out["spectra"] = spectra_summary(analysis.spectra)
    return out


def _criterion(c: Criterion) -> dict[str, Any]:
    thr: Any = list(c.threshold) if isinstance(c.threshold, tuple) else c.threshold
    return {
        "key": c.key, "description": c.description,
        "threshold": [_num(t) for t in thr] if isinstance(thr, list) else _num(thr),
        "value": _num(c.value), "margin": _num(c.margin), "unit": c.unit,
        "verdict": c.verdict, "note": c.note,
    }


def _verdict(v: DesignVerdict) -> dict[str, Any]:
    """``summary.json``'s ``verdict``: every model the criteria were evaluated on, whether
    it counts (``criteria.apply_to``), and every failed criterion of those that count."""
    return {
        "passes": v.passes,
        "apply_to": list(v.apply_to),
        "models": [{"model": m.model, "platform_model": m.platform_model,
                    "wheel_model": m.wheel_model, "source": m.source, "counted": counted,
                    "criteria": [_criterion(c) for c in m.criteria]}
                   for m, counted in zip(v.models, v.counted, strict=True)],
        "failures": [{"model": f.model, "key": f.criterion.key,
                      "description": f.criterion.description,
                      "shortfall": f.criterion.shortfall} for f in v.failures],
    }


def verdict_lines(verdict: dict[str, Any]) -> list[str]:
    """The verdict of ``summary.json``'s ``verdict`` in words: ``"verdict: pass ..."``, or
    one line per failed criterion naming its model and the numbers."""
    if verdict["passes"]:
        n, k = len(verdict["models"]), sum(1 for m in verdict["models"] if m["counted"])
        if k < n:
            return [f"verdict: pass (every criterion on the models criteria.apply_to "
                    f"selects: {k} of the {n} evaluated)"]
        return ["verdict: pass (every criterion on "
                + ("the model evaluated)" if n == 1 else f"each of the {n} models evaluated)")]
    return [f"verdict: fail: {f['key']} on the {f['model']}: {f['shortfall']}"
            for f in verdict["failures"]]


def _reference_dict(ref: PaperComparison) -> dict[str, Any]:
    """The paper comparison and its study tables, as computed by the pipeline."""
    return {
        "name": ref.reference, "title": ref.title, "note": ref.note,
        "rows": [{"quantity": r.quantity, "unit": r.unit, "paper": _num(r.paper),
                  "wheeliso": _num(r.wheeliso), "difference": _num(r.difference),
                  "note": r.note} for r in ref.rows],
        "studies": {t.key: {"title": t.title, "note": t.note,
                            "columns": [list(c) for c in t.columns],
                            "records": [{k: _plain(v) for k, v in rec.items()}
                                        for rec in t.records]}
                    for t in ref.tables},
    }


_KS_KEYS = ("kx_N_per_m", "ky_N_per_m", "kz_N_per_m", "ka_N_m_per_rad", "kb_N_m_per_rad",
            "kg_N_m_per_rad")


def _excited_rpm(crit: list[CriticalSpeed]) -> list[float | None]:
    return [_num(v) for v in imbalance_critical_rpm(crit)]


def _platform_dict(analysis: DesignAnalysis) -> dict[str, Any]:
    pa = analysis.platform
    assert pa is not None and analysis.design.platform is not None
    pd = analysis.design.platform
    geo = pd.platform
    eff = pa.effective
    conv = pa.convergence
    red = pa.reduced.analysis
    return {
        "layout": geo.layout,
        "n_beams": geo.n_beams,
        "elements_per_segment": getattr(geo, "elements_per_segment", None),  # None: a deck
        "bdf": getattr(geo, "source", None),  # [platform] bdf, as the design file gives it
        **general_platform_summary(geo),  # a general platform: beam angles, hub, materials
        "beam_mass_kg": _num(pa.beam_mass),
        "full_model_dofs": pa.n_dofs_full,
        "modal_basis": {
            "n_modes": pa.n_modes,
            "tolerance": _num(pd.modal_tolerance),
            "checked_at_speed_rpm": [_num(float(to_rpm(w))) for w in conv.speeds],
            "candidates": list(conv.n_modes),
            "max_relative_error_of_7_lowest_frequencies": [_num(e) for e in conv.max_error()],
            "residual_vectors": 0 if analysis.system.basis is None else (
                analysis.system.basis.n_residual),
            "response_check": None if pa.response_check is None else {
                "candidates": list(pa.response_check.n_modes),
                "max_relative_error_of_outputs_at_O": [
                    _num(e) for e in pa.response_check.errors],
                "checked_at_speed_rpm": [_num(v) for v in pa.response_check.speeds_rpm],
                "direct_solves": pa.response_check.n_solves,
            },
        },
        "K_A": {
            "matrix": [[_num(v) for v in row] for row in eff.K_A],
            "dofs": ["x", "y", "z", "alpha", "beta", "gamma"],
            "units": "N/m (translation-translation), N/rad and N m/m (coupling), "
                     "N m/rad (rotation-rotation)",
        },
        "Ks": {k: _num(v) for k, v in zip(_KS_KEYS, eff.Ks, strict=True)},
        "h_AS_m": _num(eff.h_AS),
        "diagonal_fit_residual": _num(eff.residual),
        "fe_natural_frequencies_undamped_hz": [_num(f) for f in pa.modes.frequencies_hz],
        "reduced_natural_frequencies_hz": [_num(f) for f in red.at_rest.frequencies_hz],
        "critical_speeds_rpm": {
            "fe": _excited_rpm(analysis.critical),
            "reduced": _excited_rpm(red.critical),
            "fe_without_gyroscopic": _excited_rpm(analysis.critical_no_gyro),
            "reduced_without_gyroscopic": _excited_rpm(red.critical_no_gyro),
        },
        "piezo_layers": pa.bare is not None,
        "forward_critical_speed_rpm": _num(next(
            (float(to_rpm(c.speed)) for c in analysis.critical
             if c.mode_type == "forward" and c.excited_by_imbalance), None)),
        "bare_platform": None if pa.bare is None else {
            "forward_critical_speed_rpm": _num(pa.bare.critical_rpm),
            "natural_frequencies_undamped_hz": [_num(f) for f in pa.bare.modes.frequencies_hz],
        },
    }


#: A value below this fraction of its scale (the largest value of the same quantity beside
#: it) is round-off of a quantity that is zero by symmetry: shown as 0 with a note.
ROUNDOFF_RTOL = 1e-9
ROUNDOFF_NOTE = ("0\\*: below 1e-9 of the largest force (moment) of its row: round-off of a "
                 "channel that is zero by symmetry (summary.json keeps the computed value).")
_KINDS = ("_N", "_N_m")


def _kind(name: str) -> str:
    return "_N_m" if name.endswith("_N_m") else "_N"


def _is_roundoff(value: float, scale: float) -> bool:
    """``value`` is round-off beside ``scale`` (both in the same unit)."""
    return abs(value) <= ROUNDOFF_RTOL * abs(scale)


def _fmt(x: Any, fmt: str = ".4g") -> str:
    if x is None:
        return "-"
    if isinstance(x, list):
        return "[" + ", ".join(_fmt(v, fmt) for v in x) + "]"
    return format(x, fmt)


def _provenance_lines(p: dict[str, Any] | None) -> list[str]:
    if p is None:
        return []
    pkgs = ", ".join(f"{k} {v}" for k, v in p["package_versions"].items())
    return [f"Provenance: wheeliso {p['wheeliso_version']}, Python {p['python_version']}, "
            f"{pkgs}. Command: `{p['command']}`. Design file: {p['design_file']} "
            f"(SHA-256 `{p['design_file_sha256'][:16]}...`); the design as resolved, every "
            "default filled in, is in `summary.json` under `provenance.design_resolved`.",
            ""]


def summary_markdown(summary: dict[str, Any]) -> str:
    """Human-readable report built from :func:`summary_dict`'s output."""
    s = summary
    w = s["wheel"]
    lines = [
        f"# wheeliso analysis: {s['design']}",
        "",
        f"Model: {s['model']}. Wheel: {w['kind']}, {w['mass_kg']:g} kg, "
        f"Ifz/(Ifx+Ibx) = {w['inertia_ratio_Ifz_over_Ifx_plus_Ibx']:.4g}, "
        f"Us = {w['static_imbalance_g_cm']:g} g cm, Ud = {w['dynamic_imbalance_g_cm2']:g} g cm^2. "
        f"Working speed range {_fmt(w['speed_range_rpm'], 'g')} rpm "
        f"(|Omega| in {_fmt(s['abs_speed_range_rpm'], 'g')} rpm). "
        f"Sweeps: {s['sweep_rpm']['n_speeds']} speeds from {s['sweep_rpm']['start']:g} "
        f"to {s['sweep_rpm']['stop']:g} rpm.",
        "",
        *(x for line in verdict_lines(s["verdict"])
          for x in (f"**{line[0].upper()}{line[1:]}**", "")),
        *_provenance_lines(s.get("provenance")),
        "## Natural frequencies at rest (damped)",
        "",
        *_modes_table(s["natural_frequencies_at_rest"]),
    ]
    if "modes_at_speed" in s:
        ms = s["modes_at_speed"]
        lines += ["", f"## Modes at {ms['speed_rpm']:g} rpm (passive model)", "",
                  *_modes_table(ms["modes"])]
    lines += ["", "## Critical speeds (crossings with omega = k Omega)", "",
              "k: the order of the line, whole or fractional (a harmonic h lies on "
              "k = abs(h)); excited by: the disturbances with a load at that order that "
              "drives the branch, or no.", ""]
    for key, title in (("with_gyroscopic", "With gyroscopic coupling"),
                       ("without_gyroscopic", "Without gyroscopic coupling (G = 0)")):
        lines += [f"**{title}**", "", "| speed [rpm] | frequency [Hz] | branch | k | "
                  "excited by |", "|---|---|---|---|---|"]
        for c in s["critical_speeds"][key]:
            lines.append(f"| {c['speed_rpm']:.1f} | {c['frequency_hz']:.3f} | "
                         f"{mode_type_name(c['mode_type'])} | {c['order']:g} | "
                         f"{', '.join(c['excited_by']) or 'no'} |")
        lines.append("")
    lines += ["## Design criteria (Zhou & Li 2012, section 3.1)", "",
              "Every criterion on every model the run evaluated them on; the verdict "
              "counts " + ("the models `criteria.apply_to` selects" if s["verdict"]["apply_to"]
                           else "them all") + ":", "",
              "| model | criterion | threshold | value | margin | verdict |",
              "|---|---|---|---|---|---|"]
    for m in s["verdict"]["models"]:
        model = m["model"] + ("" if m["counted"] else " (not counted: criteria.apply_to)")
        for c in m["criteria"]:
            u = c["unit"]
            note = f" ({c['note']})" if c["note"] else ""
            lines.append(f"| {model} | {c['description']}{note} | {_fmt(c['threshold'])} {u} | "
                         f"{_fmt(c['value'])} {u} | {_fmt(c['margin'])} {u} | "
                         f"**{c['verdict']}** |")
    lines += [x for line in verdict_lines(s["verdict"]) for x in ("", line)]
    lines += ["", "## Peak transmitted force and moment at O", ""]
    for key, title in (("peak_transmission_in_speed_range", "inside the working speed range"),
                       ("peak_transmission_over_sweep", "over the whole sweep")):
        names = [f"{n}_{u}" for n, u in _PEAK_OUTPUTS]
        lines += [f"**{title}** (amplitude @ speed)", "",
                  "| imbalance | " + " | ".join(n.replace("_N_m", " [N m]").replace("_N", " [N]")
                                               for n in names) + " |",
                  "|---" * (len(names) + 1) + "|"]
        rounded = False
        for case, row in s[key].items():
            amps = {n: row[n]["amplitude"] if n in row else 0.0 for n in names}
            scale = {u: max(a for n, a in amps.items() if n.endswith(u)) for u in _KINDS}
            cells = []
            for n in names:
                a = amps[n]
                if a and _is_roundoff(a, scale[_kind(n)]):
                    cells.append("0\\*")
                    rounded = True
                else:
                    cells.append(f"{_fmt(a)} @ {_fmt(row[n]['at_speed_rpm'], '.0f')} rpm"
                                 if a else "0")
            lines.append(f"| {case} | " + " | ".join(cells) + " |")
        lines.append("")
        if rounded:
            lines += [ROUNDOFF_NOTE, ""]
    for name, p in s["harmonic_peaks_in_speed_range"].items():
        lines += _harmonic_peaks_markdown(name, p)
    if "spectra" in s:
        lines += spectra_markdown(s["spectra"])
    if "wheel_modes" in s:
        lines += wheel_modes_markdown(s["wheel_modes"])
    if "run_up" in s:
        from wheeliso.io.reports.run_up_summary import run_up_markdown

        lines += run_up_markdown(s["run_up"])
    if "platform" in s:
        lines += _platform_markdown(s["platform"])
    if "active_control" in s:
        from wheeliso.io.reports.control_summary import control_markdown

        lines += [control_markdown(s["active_control"]).rstrip("\n"), ""]
    if "control_laws" in s:
        from wheeliso.io.reports.control_laws_summary import laws_markdown

        lines += [laws_markdown(s["control_laws"]).rstrip("\n"), ""]
    lines += _limit_markdown(s)
    if "reference" in s:
        lines += _reference_markdown(s["reference"])
    return "\n".join(lines) + "\n"


def _response_check_words(basis: dict[str, Any]) -> str:
    """The basis's static correction and response check, as a clause of the basis line."""
    rc = basis.get("response_check")
    if rc is None:
        return ""
    return (f", each mode set with its {basis['residual_vectors']} residual vectors (the "
            f"static correction); its responses at O within {basis['tolerance']:g} of the "
            f"full model's direct solves at {len(rc['checked_at_speed_rpm'])} speeds (every "
            f"peak and a few others; errors "
            f"{_fmt(rc['max_relative_error_of_outputs_at_O'], '.2g')} with "
            f"{_fmt(rc['candidates'], 'd')} modes)")


def _platform_markdown(p: dict[str, Any]) -> list[str]:
    names = ("x", "y", "z", "alpha", "beta", "gamma")
    basis = p["modal_basis"]
    lines = [
        "## Platform: finite element model", "",
        (f"Layout `{p['layout']}`, {p['n_beams']} folded beams, {p['elements_per_segment']} "
         "elements per segment" if p["elements_per_segment"] is not None else
         f"Read from the Nastran deck `{p.get('bdf')}`: {p['n_beams']} plate nodes")
        + general_platform_markdown(p) + f", beam mass {p['beam_mass_kg']:.4g} kg, "
        f"{p['full_model_dofs']} dofs. Sweeps on a modal basis of {basis['n_modes']} modes: "
        f"the smallest of {basis['candidates']} whose seven lowest damped frequencies are "
        f"within {basis['tolerance']:g} (relative) of the full model at "
        f"{_fmt(basis['checked_at_speed_rpm'], '.0f')} rpm (errors "
        f"{_fmt(basis['max_relative_error_of_7_lowest_frequencies'], '.2g')})"
        + _response_check_words(basis) + ".", "",
        "**Effective stiffness at A** (unit loads on the rigid plate, base clamped; Eq. 6)", "",
        "| K_A | " + " | ".join(names) + " |", "|---" * 7 + "|",
    ]
    K = p["K_A"]["matrix"]
    diag = [abs(K[i][i]) for i in range(6)]
    rounded = False
    for i, (name, row) in enumerate(zip(names, K, strict=True)):
        cells = []
        for j, v in enumerate(row):  # K_ij against sqrt(K_ii K_jj): units cancel
            if v and _is_roundoff(v, (diag[i] * diag[j]) ** 0.5):
                cells.append("0\\*")
                rounded = True
            else:
                cells.append(f"{v:.6g}")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    ks = p["Ks"]
    lines += ["", f"Units: {p['K_A']['units']}."
              + (" 0\\*: below 1e-9 of sqrt(K_ii K_jj): round-off of a coupling that is "
                 "zero by the platform's symmetry (summary.json keeps the computed value)."
                 if rounded else ""), "",
              "**Equivalent decoupled support at S**", "",
              "| " + " | ".join(k.split("_")[0] for k in ks) + " | h_AS [m] | residual |",
              "|---" * (len(ks) + 2) + "|",
              "| " + " | ".join(f"{v:.6g}" for v in ks.values())
              + f" | {p['h_AS_m']:.5g} | {p['diagonal_fit_residual']:.2g} |", "",
              "Units: kx, ky, kz in N/m; ka, kb, kg in N m/rad. Residual: the part of K_A a "
              "diagonal support at S cannot represent (relative, scaled norm).", "",
              "**Natural frequencies at rest [Hz]: FE model vs reduced model from Ks**", "",
              "| mode | FE (undamped) | reduced (damped) |", "|---|---|---|"]
    fe, rd = p["fe_natural_frequencies_undamped_hz"], p["reduced_natural_frequencies_hz"]
    for i in range(max(len(fe), len(rd))):
        a = f"{fe[i]:.3f}" if i < len(fe) else "-"
        b = f"{rd[i]:.3f}" if i < len(rd) else "-"
        lines.append(f"| {i + 1} | {a} | {b} |")
    c = p["critical_speeds_rpm"]
    lines += ["", "**Imbalance-excited critical speeds [rpm]**", "",
              "| | with gyroscopic | without |", "|---|---|---|",
              f"| FE model | {_fmt(c['fe'], '.1f')} | {_fmt(c['fe_without_gyroscopic'], '.1f')} |",
              f"| reduced model | {_fmt(c['reduced'], '.1f')} | "
              f"{_fmt(c['reduced_without_gyroscopic'], '.1f')} |", ""]
    return lines + _bare_markdown(p)


def _bare_markdown(p: dict[str, Any]) -> list[str]:
    bare = p.get("bare_platform")
    if bare is None:
        return []
    return ["**As specified: the platform with its piezo layers.** The FE model analysed above "
            "(modes, Campbell diagram, critical speeds, responses, criteria) carries the "
            "layers' stiffness and mass, open loop; Ks, h_AS and the reduced model are the "
            "platform's without layers (the paper's section 3.3). For comparison, the bare "
            "platform without layers:", "",
            "| | forward-whirl critical speed [rpm] | undamped modes at rest [Hz] |",
            "|---|---|---|",
            f"| with piezo layers (analysed) | {_fmt(p['forward_critical_speed_rpm'], '.1f')} | "
            f"{_fmt(p['fe_natural_frequencies_undamped_hz'], '.3f')} |",
            f"| bare platform | {_fmt(bare['forward_critical_speed_rpm'], '.1f')} | "
            f"{_fmt(bare['natural_frequencies_undamped_hz'], '.3f')} |", ""]


def _cell(v: Any) -> str:
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, list):
        return ", ".join(_cell(x) for x in v)
    return "-" if v is None else (format(v, ".6g") if isinstance(v, float) else str(v))


def _reference_markdown(ref: dict[str, Any]) -> list[str]:
    lines = []
    for t in ref["studies"].values():
        keys = [c[0] for c in t["columns"]]
        lines += [f"## {t['title']}", "", t["note"], "",
                  "| " + " | ".join(c[1] for c in t["columns"]) + " |",
                  "|---" * len(keys) + "|"]
        lines += ["| " + " | ".join(_cell(rec[k]) for k in keys) + " |" for rec in t["records"]]
        lines.append("")
    lines += [f"## Beside the paper: {ref['title']}", "", ref["note"], "",
              "| quantity | paper | wheeliso | difference | note |", "|---|---|---|---|---|"]
    differences = [_difference(r) for r in ref["rows"]]
    for r, difference in zip(ref["rows"], differences, strict=True):
        u = r["unit"] if r["unit"] != "-" else ""
        lines.append(f"| {r['quantity']} | {_fmt(r['paper'])} {u} | "
                     f"{_fmt(r['wheeliso'])} {u} | {difference} {u} | "
                     f"{r['note']} |")
    if "0\\*" in differences:
        lines += ["", DIFFERENCE_ROUNDOFF_NOTE]
    lines.append("")
    return lines


#: The paper table's note for a difference shown as ``0*``.
DIFFERENCE_ROUNDOFF_NOTE = (
    "0\\*: wheeliso's value equals the paper's to 1e-9 of it; the rest is round-off "
    "(summary.json keeps the computed difference).")


def _difference(row: dict[str, Any]) -> str:
    """A paper row's ``wheeliso - paper`` to 3 digits, ``0`` when they are equal, or
    ``0\\*`` (Markdown for ``0*``) when it is round-off: within :data:`ROUNDOFF_RTOL`
    of the larger value (e.g. 1.4e-14 Hz beside 80 Hz)."""
    d, values = row["difference"], (row["paper"], row["wheeliso"])
    if d == 0:
        return "0"  # equal to the last digit, not "+0"
    if d and None not in values and _is_roundoff(d, max(abs(v) for v in values)):
        return "0\\*"
    return _fmt(d, "+.3g")


def _harmonic_peaks(p: HarmonicPeaks) -> dict[str, Any]:
    """The peak of each output at O under one harmonic table, as computed by the pipeline."""
    out: dict[str, Any] = {}
    for pk in p.peaks:
        out[_output_key(pk.output)] = {
            "amplitude": _num(pk.amplitude),
            "at_speed_rpm": _rpm_or_none(pk.speed),
            "frequency_hz": _num(pk.frequency_hz),
            "harmonic": _num(pk.order),
            "bound_amplitude": _num(pk.bound),
            "bound_at_speed_rpm": _rpm_or_none(pk.bound_speed),
            "bound_largest_harmonic": _num(pk.bound_order),
        }
    return {"speed_range_rpm": [_num(float(to_rpm(v))) for v in p.speed_range],
            "outputs": out}


def _rpm_or_none(speed: float | None) -> float | None:
    return None if speed is None else _num(float(to_rpm(speed)))


def _output_key(name: str) -> str:
    return next(f"{n}_{u}" for n, u in _PEAK_OUTPUTS if n == name)


_HARMONIC_PEAK_ROWS = (
    ("amplitude", "largest single harmonic, max \\|Y_h\\|", ".4g"),
    ("at_speed_rpm", "at speed [rpm]", ".1f"),
    ("frequency_hz", "at frequency [Hz]", ".4g"),
    ("harmonic", "caused by harmonic \\|h\\|", "g"),
    ("bound_amplitude", "multi-sine bound, max sum_h \\|Y_h\\|", ".4g"),
    ("bound_at_speed_rpm", "bound at speed [rpm]", ".1f"),
    ("bound_largest_harmonic", "largest term there, \\|h\\|", "g"),
)


def _harmonic_peaks_markdown(name: str, p: dict[str, Any]) -> list[str]:
    lo, hi = p["speed_range_rpm"]
    lines = [f"## Peak per output at O: harmonic table `{name}`", "",
             f"Over the working speed range, abs(speed) {lo:g} to {hi:g} rpm: the largest "
             "single sinusoid of each output, where and which harmonic causes it, and the "
             "peak of the bound on the output's instantaneous value (the sum of the "
             "harmonics' amplitudes at one speed).", ""]
    cols = p["outputs"]
    if not cols:
        return lines + ["No speed of the sweep lies in the working range.", ""]
    names = list(cols)
    lines += ["| | " + " | ".join(k.replace("_N_m", " [N m]").replace("_N", " [N]")
                                  for k in names) + " |", "|---" * (len(names) + 1) + "|"]
    scale = {u: max((cols[n]["bound_amplitude"] or 0.0) for n in names if _kind(n) == u)
             for u in _KINDS if any(_kind(n) == u for n in names)}
    zero = {n for n in names if cols[n]["bound_amplitude"]
            and _is_roundoff(cols[n]["bound_amplitude"], scale[_kind(n)])}
    for key, title, fmt in _HARMONIC_PEAK_ROWS:
        lines.append(f"| {title} | " + " | ".join(
            ("0\\*" if key in ("amplitude", "bound_amplitude") else "-") if n in zero
            else _fmt(cols[n][key], fmt) for n in names) + " |")
    return lines + ([""] if not zero else ["", ROUNDOFF_NOTE, ""])


def _limit_sections(analysis: DesignAnalysis, out: dict[str, Any]) -> None:
    """``actuator_limits`` and ``placement`` (control.limits_summary) when computed."""
    if analysis.actuator_limits is None and analysis.placement is None:
        return
    from wheeliso.io.reports.limits_summary import limits_summary, placement_summary

    if analysis.actuator_limits is not None:
        out["actuator_limits"] = limits_summary(analysis.actuator_limits)
    if analysis.placement is not None:
        out["placement"] = placement_summary(analysis.placement)


def _limit_markdown(s: dict[str, Any]) -> list[str]:
    """Their sections of ``summary.md``."""
    if "actuator_limits" not in s and "placement" not in s:
        return []
    from wheeliso.io.reports.limits_summary import limits_markdown, placement_markdown

    lines: list[str] = []
    if "actuator_limits" in s:
        lines += limits_markdown(s["actuator_limits"])
    if "placement" in s:
        lines += placement_markdown(s["placement"])
    return lines
