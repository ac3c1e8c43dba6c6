"""Modal checks of the active-control study: the critical speed it runs at, the Rayleigh
damping it assumes and the damping table before/after control (Zhou & Li 2012 Table 4)."""

from __future__ import annotations

import weakref
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import linear_sum_assignment

from wheeliso.analysis.campbell import mac_matrix
from wheeliso.analysis.critical import CriticalSpeed
from wheeliso.analysis.critical_lowest import lowest_critical_speed
from wheeliso.analysis.modal import ModalResult, damping_ratio, energy_factor, modal, mode_type
from wheeliso.control.laws.law import ClosedLoop
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.control.study.basis import control_basis
from wheeliso.control.study.pencil_modes import pencil_modes
from wheeliso.control.study.refine import refine_eigenvalues
from wheeliso.control.study.results import DampingRow
from wheeliso.control.study.settings import ActiveControlSettings
from wheeliso.errors import InputError
from wheeliso.models.modal_basis import modal_reduction, oscillatory, undamped_modes
from wheeliso.models.system import SecondOrderSystem
from wheeliso.units import to_rpm

__all__ = ["forward_critical_speed", "critical_and_basis", "check_rayleigh", "damping_table",
           "mode_labels"]


def forward_critical_speed(system: SecondOrderSystem, settings: ActiveControlSettings,
                           what: str, *, reduced: SecondOrderSystem | None = None
                           ) -> CriticalSpeed:
    """Lowest forward-whirl, imbalance-excited critical speed (order 1) of ``system``, on
    its ``modal_reduction`` to ``settings.n_modes`` (``reduced``: that reduction, made):
    the first such crossing that ``critical_speeds`` finds on the Campbell grid of
    ``settings.campbell_points`` speeds from rest to ``settings.critical_search_max``,
    found by :func:`~wheeliso.analysis.critical_lowest.lowest_critical_speed` (the grid
    scanned by eigenvalues, the diagram made only where a branch meets the line; where
    modes turn overdamped along the grid it may find a crossing the whole diagram drops,
    as its module docstring says)."""
    red = modal_reduction(system, min(settings.n_modes, system.n_dofs)) if (
        reduced is None) else reduced
    grid = np.linspace(0.0, settings.critical_search_max, settings.campbell_points)
    found = lowest_critical_speed(
        red, grid, lambda c: c.excited_by_imbalance and c.mode_type == "forward"
        and c.speed > 0)
    if found is None:
        raise InputError(
            f"no forward-whirl critical speed of the {what} below critical_search_max = "
            f"{to_rpm(settings.critical_search_max):.0f} rpm; raise it or give speed"
        )
    return found


def critical_and_basis(system: SecondOrderSystem, loops: FeedbackLoops,
                       settings: ActiveControlSettings, what: str
                       ) -> tuple[CriticalSpeed, SecondOrderSystem, FeedbackLoops]:
    """:func:`forward_critical_speed` of ``system`` and its control Ritz basis
    (:func:`~wheeliso.control.study.basis.control_basis`), the ``settings.n_modes``
    undamped modes solved once for both (``modal_reduction``'s are those of
    ``undamped_modes``, bit for bit)."""
    modes = modal_reduction(system, min(settings.n_modes, system.n_dofs))
    assert modes.basis is not None
    crit = forward_critical_speed(system, settings, what, reduced=modes)
    red, red_loops = control_basis(system, loops, settings.n_modes,
                                   modes=modes.basis.vectors[:, :settings.n_modes])
    return crit, red, red_loops


def check_rayleigh(system: SecondOrderSystem, rayleigh: tuple[float, float]) -> None:
    """``C = aa M + bb K`` checked on the six lowest modes, where the modal damping is
    ``aa + bb w^2`` (a check on the matrix entries would not see ``aa``: ``bb K``
    dominates them)."""
    aa, bb = (float(v) for v in rayleigh)
    w2, phi = undamped_modes(system, min(6, system.n_dofs))
    got = np.sum(phi * (system.C @ phi), axis=0)
    want = aa + bb * w2
    if np.any(np.abs(got - want) > 1e-6 * np.abs(want) + 1e-300):
        raise InputError(
            f"rayleigh = {tuple(rayleigh)} does not match the FE system's damping C "
            f"(modal damping {got[0]:.6g} vs aa + bb w^2 = {want[0]:.6g} 1/s in mode 1); "
            "pass the (aa, bb) the system was built with (wheel_on_platform(rayleigh=...))"
        )


def _six_modes(result: ModalResult) -> NDArray[np.intp]:
    """Indices of the six lowest modes (``modal`` keeps oscillatory modes only)."""
    if result.eigenvalues.size < 6:
        raise InputError(f"only {result.eigenvalues.size} oscillatory modes; the damping "
                         "table needs 6")
    return np.arange(6)


#: The modes before control of each reduced system still alive, by speed: the six modes'
#: indices and refined eigenvalues with the modal result. A Table 4 fit asks for the table
#: of one Ritz system at one speed with many gains, and the modes before control do not
#: depend on the gain (a system is frozen: its matrices are never changed in place).
#: Speeds kept per system (a study asks for a few; a sweep of many speeds starts over).
KEEP_SPEEDS = 16
_BEFORE: weakref.WeakKeyDictionary[
    SecondOrderSystem, dict[float, tuple[ModalResult, NDArray[np.intp], NDArray[np.complex128]]]]
_BEFORE = weakref.WeakKeyDictionary()


def _modes(system: SecondOrderSystem, speed: float) -> ModalResult:
    """``modal(system, speed)``; on a sparse system without internal coordinates (the FE
    platform) its eigenvalues by ``eigvals`` and the oscillatory shapes on the pencil
    (:func:`~wheeliso.control.study.pencil_modes.pencil_modes`: the same modes, typed
    alike, for 0.6x the CPU)."""
    if not system.is_sparse or system.internal_dofs:
        return modal(system, speed)
    lam = np.asarray(np.linalg.eigvals(system.state_matrices(speed)[0]), dtype=complex)
    got = pencil_modes(system, speed, lam)
    return modal(system, speed) if got is None else got  # None: a degenerate pair


def _before(system: SecondOrderSystem, speed: float
            ) -> tuple[ModalResult, NDArray[np.intp], NDArray[np.complex128]]:
    """``modal(system, speed)``, its six lowest modes and their refined eigenvalues; kept
    for a dense (reduced) system, solved each time for a sparse (full FE) one."""
    known = None if system.is_sparse else _BEFORE.setdefault(system, {})
    if known is not None and speed in known:
        return known[speed]
    if known is not None and len(known) >= KEEP_SPEEDS:
        known.clear()  # a system asked at many speeds: kept again from here
    before = _modes(system, speed)
    i0 = _six_modes(before)
    lam0 = refine_eigenvalues(system, speed, before.eigenvalues[i0], before.shapes[:, i0])
    if known is not None:
        known[speed] = (before, i0, lam0)
    return before, i0, lam0


def damping_table(system: SecondOrderSystem, closed: ClosedLoop, *,
                  labels: Sequence[str], after: ModalResult | None = None
                  ) -> tuple[DampingRow, ...]:
    """Table 4: the first six modes of ``system`` before control and their continuation
    in ``closed`` (at its speed), matched by kinetic-energy MAC on the plant's ``q``
    (control reorders close modes, e.g. w3/w5); ``labels`` name the six modes in the
    order of :func:`mode_labels`. ``after``: ``closed.modes()`` if already computed.

    The twelve eigenvalues are refined on the second-order pencils (before: ``system``'s;
    after: the closed loop's, for a static law) by
    :func:`~wheeliso.control.study.refine.refine_eigenvalues`, so they keep the digits the
    data have rather than the ``eps ||A||`` of a dense first-order solution; a law with
    states of its own keeps the dense eigenvalues after control."""
    before, i0, lam0 = _before(system, float(closed.speed))
    after = closed.modes() if after is None else after
    cand = np.flatnonzero(oscillatory(after.eigenvalues))
    U = energy_factor(system)  # closed loop changes C only: same M
    mac = mac_matrix(U, before.shapes[:, i0], after.shapes[:, cand])
    _, cols = linear_sum_assignment(-mac)
    i1 = cand[cols]
    names = mode_labels([before.types[i] for i in i0], labels)
    lam1 = (after.eigenvalues[i1] if closed.system is None else refine_eigenvalues(
        closed.system, closed.speed, after.eigenvalues[i1], after.shapes[:, i1]))
    z0, z1 = damping_ratio(lam0), damping_ratio(lam1)
    rows = [DampingRow(label=names[k], mode_type=before.types[a],
                       eigenvalue_before_hz=complex(lam0[k] / (2 * np.pi)),
                       eigenvalue_after_hz=complex(lam1[k] / (2 * np.pi)),
                       damping_before=float(z0[k]), damping_after=float(z1[k]))
            for k, a in enumerate(i0)]
    return tuple(sorted(rows, key=lambda r: r.label))


def mode_labels(types: Sequence[str], labels: Sequence[str]) -> list[str]:
    """Names for modes of ``types`` in frequency order: ``labels`` given first to the
    whirl (and other) modes in frequency order, then to the axial translation, then the
    axial rotation (Zhou & Li 2012 Table 4: w1-w4 whirl, w5 axial translation, w6 axial
    rotation; the old type names ``axial``, ``torsional`` read too). Modes beyond
    ``labels`` are numbered ``w<rank>``."""
    kinds = [mode_type(t) for t in types]
    axial = ("axial_translation", "axial_rotation")
    order: list[int] = [i for i, t in enumerate(kinds) if t not in axial]
    order += [i for i, t in enumerate(kinds) if t == "axial_translation"]
    order += [i for i, t in enumerate(kinds) if t == "axial_rotation"]
    out = [""] * len(types)
    for rank, i in enumerate(order):
        out[i] = labels[rank] if rank < len(labels) else f"w{rank + 1}"
    return out
