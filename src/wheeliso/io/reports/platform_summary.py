"""The summary's FE platform: the isolator's own rows, the modal basis and its checks,
``K_A``, the equivalent support, FE against reduced model (formats
:class:`~wheeliso.pipeline.results.PlatformAnalysis`; computes nothing)."""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

from wheeliso.analysis.critical import CriticalSpeed, imbalance_critical_rpm
from wheeliso.io.reports.criteria_summary import fmt
from wheeliso.io.reports.modes_summary import num, rpm
from wheeliso.io.reports.peaks_summary import is_roundoff
from wheeliso.io.reports.record import JsonValue, Record, key
from wheeliso.pipeline import DesignAnalysis

__all__ = ["PlatformSummary", "isolator_rows", "isolator_words"]

_DOFS = ("x", "y", "z", "alpha", "beta", "gamma")
Numbers = tuple[float | None, ...]


# -- the isolator's own rows: what it is and how it is meshed -------------------------

def isolator_rows(geo: Any) -> dict[str, JsonValue]:
    """The first keys of ``summary.json["platform"]``: the isolator's own rows, from its
    row of the registry (:func:`wheeliso.io.designfile.isolators.isolator_summary`)."""
    from wheeliso.io.designfile.isolators import isolator_summary

    return dict(isolator_summary(geo))


def isolator_words(rows: dict[str, JsonValue]) -> str:
    """Those rows as the opening words of the platform's paragraph (the isolator's row
    of the registry: :func:`wheeliso.io.designfile.isolators.isolator_words`)."""
    from wheeliso.io.designfile.isolators import isolator_words as words

    return words(rows)


# -- the FE model's results -----------------------------------------------------------

@dataclass(frozen=True)
class ResponseCheckRow(Record):
    """The basis's responses at O against the full model's direct solves, and, where a
    size missed the tolerance against them, against the full model solved accurately
    (:meth:`wheeliso.analysis.basis_check.FullSolves.accurate`; ``None`` where none was
    made)."""

    candidates: tuple[int, ...]
    max_relative_error_of_outputs_at_O: Numbers
    checked_at_speed_rpm: Numbers
    direct_solves: int
    max_relative_error_against_accurate_solves: Numbers = ()
    #: The chosen size passed against the accurate solves, not the direct ones.
    passed_against_accurate_solves: bool = False


@dataclass(frozen=True)
class ModalBasisRow(Record):
    """The modal basis the sweeps ran on and the checks that chose it."""

    n_modes: int
    tolerance: float | None
    checked_at_speed_rpm: Numbers
    candidates: tuple[int, ...]
    max_relative_error_of_7_lowest_frequencies: Numbers
    residual_vectors: int
    response_check: ResponseCheckRow | None
    #: The chosen size passed only once the full model's own solver error was allowed for
    #: (:meth:`wheeliso.models.damped.ModalConvergence.at_floor`, docs/fe.md).
    at_solver_floor: bool = False

    def words(self) -> str:
        """The basis in words, its static correction and response check included."""
        within = (f"within {self.tolerance:g} (relative) of the full model once the full "
                  "model's own solver error is allowed for (converged to the solver's "
                  "accuracy, docs/fe.md)" if self.at_solver_floor else
                  f"within {self.tolerance:g} (relative) of the full model")
        text = (f"Sweeps on a modal basis of {self.n_modes} modes: the smallest of "
                f"{list(self.candidates)} whose seven lowest damped frequencies are "
                f"{within} at {fmt(self.checked_at_speed_rpm, '.0f')} rpm (errors "
                f"{fmt(self.max_relative_error_of_7_lowest_frequencies, '.2g')})")
        rc = self.response_check
        if rc is None:
            return text
        against = ("full model solved accurately (iterative refinement with an "
                   "extended-precision residual: its direct solves missed the tolerance, "
                   "docs/fe.md)" if rc.passed_against_accurate_solves else
                   "full model's direct solves")
        accurate = ("" if not rc.passed_against_accurate_solves else
                    f"; against the accurate solves "
                    f"{fmt(rc.max_relative_error_against_accurate_solves, '.2g')}")
        return text + (
            f", each mode set with its {self.residual_vectors} residual vectors (the static "
            f"correction); its responses at O within {self.tolerance:g} of the {against} "
            f"at {len(rc.checked_at_speed_rpm)} speeds (every peak and a few "
            f"others; errors {'against the direct solves ' if accurate else ''}"
            f"{fmt(rc.max_relative_error_of_outputs_at_O, '.2g')}{accurate} with "
            f"{fmt(rc.candidates, 'd')} modes)")


def _at_floor(conv: Any, n_modes: int, tol: float | None) -> bool:
    """Whether the chosen size ``n_modes`` passed the frequency check only at its floor."""
    sizes = list(conv.n_modes)
    if tol is None or n_modes not in sizes:
        return False
    return bool(conv.at_floor(float(tol))[sizes.index(n_modes)])


@dataclass(frozen=True)
class StiffnessAtA(Record):
    """``K_A``: the 6x6 effective stiffness at A, its dofs and units."""

    matrix: tuple[Numbers, ...]
    dofs: tuple[str, ...]
    units: str


@dataclass(frozen=True)
class SupportStiffness(Record):
    """``Ks``: the equivalent decoupled support at S."""

    kx_N_per_m: float | None
    ky_N_per_m: float | None
    kz_N_per_m: float | None
    ka_N_m_per_rad: float | None
    kb_N_m_per_rad: float | None
    kg_N_m_per_rad: float | None


@dataclass(frozen=True)
class PlatformCriticalSpeeds(Record):
    """The imbalance-excited critical speeds [rpm] of the FE and the reduced model."""

    fe: Numbers
    reduced: Numbers
    fe_without_gyroscopic: Numbers
    reduced_without_gyroscopic: Numbers


@dataclass(frozen=True)
class BarePlatformRow(Record):
    """With piezo layers: the platform without them, for comparison."""

    forward_critical_speed_rpm: float | None
    natural_frequencies_undamped_hz: Numbers


def _excited(crit: list[CriticalSpeed]) -> Numbers:
    return tuple(num(v) for v in imbalance_critical_rpm(crit))


def _forward_rpm(crit: list[CriticalSpeed]) -> float | None:
    """The forward-whirl critical speed the imbalance excites, the first of them."""
    c = next((c for c in crit if c.mode_type == "forward" and c.excited_by_imbalance), None)
    return None if c is None else rpm(c.speed)


_BARE_WORDS = (
    "**As specified: the platform with its piezo layers.** The FE model analysed above "
    "(modes, Campbell diagram, critical speeds, responses, criteria) carries the "
    "layers' stiffness and mass, open loop; Ks, h_AS and the reduced model are the "
    "platform's without layers (the paper's section 3.3). For comparison, the bare "
    "platform without layers:")


@dataclass(frozen=True)
class PlatformSummary(Record):
    """``summary.json["platform"]``: the isolator's rows (:func:`isolator_rows`), then
    the FE model's results."""

    isolator: dict[str, JsonValue] = key(flatten=True)
    beam_mass_kg: float | None = key()
    full_model_dofs: int = key()
    modal_basis: ModalBasisRow = key()
    K_A: StiffnessAtA = key()
    Ks: SupportStiffness = key()
    h_AS_m: float | None = key()
    diagonal_fit_residual: float | None = key()
    fe_natural_frequencies_undamped_hz: Numbers = key()
    reduced_natural_frequencies_hz: Numbers = key()
    critical_speeds_rpm: PlatformCriticalSpeeds = key()
    piezo_layers: bool = key()
    forward_critical_speed_rpm: float | None = key()
    bare_platform: BarePlatformRow | None = key()

    @classmethod
    def of(cls, analysis: DesignAnalysis) -> PlatformSummary:
        pa, pd = analysis.platform, analysis.design.platform
        assert pa is not None and pd is not None
        conv, red, eff, rc = pa.convergence, pa.reduced.analysis, pa.effective, pa.response_check
        basis = ModalBasisRow(
            pa.n_modes, num(pd.modal_tolerance), tuple(rpm(w) for w in conv.speeds),
            tuple(conv.n_modes), tuple(num(e) for e in conv.max_error()),
            0 if analysis.system.basis is None else analysis.system.basis.n_residual,
            None if rc is None else ResponseCheckRow(
                tuple(rc.n_modes), tuple(num(e) for e in rc.errors),
                tuple(num(v) for v in rc.speeds_rpm), rc.n_solves,
                tuple(num(e) for e in rc.accurate_errors), rc.accurate),
            _at_floor(conv, pa.n_modes, pd.modal_tolerance))
        k_a = StiffnessAtA(tuple(tuple(num(v) for v in row) for row in eff.K_A), _DOFS,
                           "N/m (translation-translation), N/rad and N m/m (coupling), "
                           "N m/rad (rotation-rotation)")
        return cls(
            isolator_rows(pd.platform), num(pa.beam_mass), pa.n_dofs_full, basis, k_a,
            SupportStiffness(*(num(v) for v in eff.Ks)), num(eff.h_AS), num(eff.residual),
            tuple(num(f) for f in pa.modes.frequencies_hz),
            tuple(num(f) for f in red.at_rest.frequencies_hz),
            PlatformCriticalSpeeds(_excited(analysis.critical), _excited(red.critical),
                                   _excited(analysis.critical_no_gyro),
                                   _excited(red.critical_no_gyro)),
            pa.bare is not None,
            _forward_rpm(analysis.critical),
            None if pa.bare is None else BarePlatformRow(
                num(pa.bare.critical_rpm), tuple(num(f) for f in pa.bare.modes.frequencies_hz)))

    def markdown(self) -> list[str]:
        lines = ["## Platform: finite element model", "",
                 isolator_words(self.isolator) + f", beam mass {self.beam_mass_kg:.4g} kg, "
                 f"{self.full_model_dofs} dofs. " + self.modal_basis.words() + ".", ""]
        return lines + self._stiffness() + self._frequencies() + self._bare()

    def _stiffness(self) -> list[str]:
        lines = ["**Effective stiffness at A** (unit loads on the rigid plate, base clamped; "
                 "Eq. 6)", "", "| K_A | " + " | ".join(_DOFS) + " |", "|---" * 7 + "|"]
        K = self.K_A.matrix
        diag = [abs(K[i][i] or 0.0) for i in range(6)]
        rounded = False
        for i, (name, row) in enumerate(zip(_DOFS, K, strict=True)):
            cells = []
            for j, v in enumerate(row):  # K_ij against sqrt(K_ii K_jj): units cancel
                if v and is_roundoff(v, (diag[i] * diag[j]) ** 0.5):
                    cells.append("0\\*")
                    rounded = True
                else:
                    cells.append(f"{v:.6g}")
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
        ks = [f.name for f in fields(self.Ks)]
        return lines + [
            "", f"Units: {self.K_A.units}."
            + (" 0\\*: below 1e-9 of sqrt(K_ii K_jj): round-off of a coupling that is "
               "zero by the platform's symmetry (summary.json keeps the computed value)."
               if rounded else ""), "",
            "**Equivalent decoupled support at S**", "",
            "| " + " | ".join(k.split("_")[0] for k in ks) + " | h_AS [m] | residual |",
            "|---" * (len(ks) + 2) + "|",
            "| " + " | ".join(f"{getattr(self.Ks, k):.6g}" for k in ks)
            + f" | {self.h_AS_m:.5g} | {self.diagonal_fit_residual:.2g} |", "",
            "Units: kx, ky, kz in N/m; ka, kb, kg in N m/rad. Residual: the part of K_A a "
            "diagonal support at S cannot represent (relative, scaled norm).", ""]

    def _frequencies(self) -> list[str]:
        lines = ["**Natural frequencies at rest [Hz]: FE model vs reduced model from Ks**", "",
                 "| mode | FE (undamped) | reduced (damped) |", "|---|---|---|"]
        fe, rd = self.fe_natural_frequencies_undamped_hz, self.reduced_natural_frequencies_hz
        for i in range(max(len(fe), len(rd))):
            a = f"{fe[i]:.3f}" if i < len(fe) else "-"
            b = f"{rd[i]:.3f}" if i < len(rd) else "-"
            lines.append(f"| {i + 1} | {a} | {b} |")
        c = self.critical_speeds_rpm
        return lines + [
            "", "**Imbalance-excited critical speeds [rpm]**", "",
            "| | with gyroscopic | without |", "|---|---|---|",
            f"| FE model | {fmt(c.fe, '.1f')} | {fmt(c.fe_without_gyroscopic, '.1f')} |",
            f"| reduced model | {fmt(c.reduced, '.1f')} | "
            f"{fmt(c.reduced_without_gyroscopic, '.1f')} |", ""]

    def _bare(self) -> list[str]:
        bare = self.bare_platform
        if bare is None:
            return []
        return [_BARE_WORDS, "",
                "| | forward-whirl critical speed [rpm] | undamped modes at rest [Hz] |",
                "|---|---|---|",
                f"| with piezo layers (analysed) | {fmt(self.forward_critical_speed_rpm, '.1f')}"
                f" | {fmt(self.fe_natural_frequencies_undamped_hz, '.3f')} |",
                f"| bare platform | {fmt(bare.forward_critical_speed_rpm, '.1f')} | "
                f"{fmt(bare.natural_frequencies_undamped_hz, '.3f')} |", ""]
