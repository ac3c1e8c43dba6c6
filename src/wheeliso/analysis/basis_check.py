"""The modal basis checked by its responses: the reduced model against the full FE model.

The basis of an FE design is chosen by its frequencies first (the lowest damped ones
within ``platform.modal_basis_tolerance`` of the full model's); the frequencies say
nothing of how well the basis carries the forces transmitted to O, which is what the
sweeps report. :func:`response_error` compares them directly: for each disturbance and
each of its harmonics, the reduced model's steady response over the sweep gives the speed
of the peak of every output at O (over the sweep and over the working range); at those
speeds, at the ends of the working range and at the top of the sweep the full FE model is
solved directly (one sparse complex LU of ``K(f) + i w (C + W G1) - w^2 M`` per speed
and order, for all six inputs at once; ``K(f)`` the complex stiffness of a viscoelastic
model at ``f = w / 2 pi``, as the reduced model's sweep uses it), and the reduced
model's output phasors are compared with the full model's. The error of an output is
relative to the largest output of its panel (forces, or moments) at the speeds compared,
so an output that is zero by symmetry (``Fz`` under a radial imbalance) does not count as
a relative error of round-off.

Cost: the reduced model is swept once per harmonic order for every disturbance at once
(one batched factorisation per speed, a right-hand side per disturbance; the sweep is
kept, :attr:`FullSolves.swept`, for later stages on that model), and each full solve is
kept per (order, speed) for every candidate basis of the check.

The accurate solves. Where a size's error against the direct solves exceeds the
tolerance, the full model is solved again at the same speeds and orders to working
accuracy (:meth:`FullSolves.accurate`: iterative refinement with the factor of the direct
solve, the residual in extended precision; made only then, and kept for every size after
it), and the size is accepted if its outputs are within the tolerance of those, the
accurate solve's own estimate (its last step's outputs, relative as the error is) added
to the error. On coarse meshes the direct solves are accurate already and nothing
changes; on fine ones (past about 32 elements per segment on the paper's platform) the
direct solves' error, which grows with the condition of ``Z``, can exceed the tolerance
while the basis is right, and the accurate solves tell the two apart. They do not make a
fine mesh pass: there the modes, from a factor of ``K`` with its round-off, carry an
error of their own, which no larger basis removes (docs/fe.md, "What a pass at the floor
means"), and the check refuses, naming the mesh's size and the error reached. (Before
issue 28 a size within 10 times one refinement step's correction, "the floor", was
accepted as converged to the solver's accuracy; the floor bounds the direct solves'
error, not the basis's, and is no longer made.)
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from wheeliso.analysis.basis_sweep import SweptResponses, sweep
from wheeliso.analysis.response_solve import (
    dynamic_stiffness,
    modulus_ratios,
    output_map,
)
from wheeliso.disturbance import Disturbance
from wheeliso.errors import InputError
from wheeliso.models.outputs import OUTPUT_NAMES, output_channel
from wheeliso.models.pencil import Pencil
from wheeliso.models.system import SecondOrderSystem
from wheeliso.units import to_rpm
from wheeliso.wheel import Wheel

__all__ = ["FullSolves", "ResponseCheck", "accurate_error", "response_error",
           "select_by_response"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

#: Speeds spread evenly over the sweep that are compared besides the peaks.
SPREAD = 6

#: Most refinement steps of :meth:`FullSolves.accurate` (three to four reach working
#: accuracy at 10^5 dofs near the sharpest resonance, docs/fe.md).
REFINE_STEPS = 8


@dataclass
class FullSolves:
    """Direct solves of the full FE model, kept per (order, speed) for every candidate
    basis of one check: the output phasors for a unit phasor of each input, (p, m), and,
    when asked for (:meth:`accurate`: only a size whose error against the direct solves
    exceeds the tolerance needs them), the full model's outputs solved to working accuracy
    with the last refinement step's outputs (``exact``); ``swept``: the reduced model's
    sweep of the last candidate compared with them (for a later stage on that model:
    :class:`~wheeliso.analysis.basis_sweep.SweptResponses`).

    The factor of each solve is kept for its refinement while all the factors kept take
    at most :data:`KEEP_FACTOR_BYTES`; an accurate solve beyond that factorises that ``Z``
    again (the same numbers)."""

    system: SecondOrderSystem
    transfer: dict[tuple[float, float], ComplexArray] = field(default_factory=dict)
    exact: dict[tuple[float, float], tuple[ComplexArray, ComplexArray]] = field(
        default_factory=dict)
    swept: SweptResponses | None = None
    _pencil: Pencil | None = field(default=None, repr=False)
    _kept: dict[tuple[float, float], tuple[Any, Any, ComplexArray, ComplexArray]] = field(
        default_factory=dict, repr=False)
    _kept_bytes: int = field(default=0, repr=False)

    def outputs(self, order: float, speed: float) -> ComplexArray:
        """``(Cd(f) + i w Cv - w^2 Ca) Z(f)^-1 B`` at spin ``speed`` [rad/s],
        ``w = order * speed``, ``Z(f) = K(f) + i w (C + W G1) - w^2 M`` (``K(f)``, ``Cd(f)``
        with the system's moduli, :func:`~wheeliso.analysis.response_solve.dynamic_stiffness`)."""
        key = (float(order), float(speed))
        if key not in self.transfer:
            solve, Z, X, Y, size = self._solved(order, speed)
            self.transfer[key] = np.asarray(Y @ X)
            if self._kept_bytes + size <= KEEP_FACTOR_BYTES:
                self._kept[key] = (solve, Z, X, Y)
                self._kept_bytes += size
        return self.transfer[key]

    def _solved(self, order: float, speed: float) -> tuple[Any, Any, ComplexArray, Any, int]:
        """The factor's solve, ``Z``, ``X = Z^-1 B``, the output map and their bytes."""
        s = self.system
        w = float(order) * float(speed)
        B = np.asarray(s.B, dtype=complex)
        if s.is_sparse:  # K(f) of the moduli at f = w / 2 pi
            if self._pencil is None:
                self._pencil = Pencil.of(s)
            z = self._pencil.values(float(speed), w, modulus_ratios(s, [w])[:, 0])
            lu = spla.splu(self._pencil.csc(z))
            solve, size = lu.solve, 24 * (lu.L.nnz + lu.U.nnz) + z.nbytes
            Z: Any = (self._pencil, z)  # its entries, for the refinement's residual
        else:
            Z = dynamic_stiffness(s, float(speed), w)
            dense = sla.lu_factor(np.asarray(Z, dtype=complex))
            solve = lambda b: sla.lu_solve(dense, b)  # noqa: E731
            size = dense[0].nbytes
        X = solve(B)
        return solve, Z, X, output_map(s, w), size + 2 * X.nbytes

    def accurate(self, order: float, speed: float, *, steps: int = REFINE_STEPS
                 ) -> tuple[ComplexArray, float]:
        """The outputs (p, m) of the full model at (``order``, ``speed``) solved to working
        accuracy, and how far the last step moved them (relative to the largest): the
        direct solve followed by iterative refinement in mixed precision, the residual in
        extended precision (:meth:`~wheeliso.models.pencil.Pencil.residual`), the solution
        kept in it, until a step moves the outputs by less than 1e-12 of their largest or
        stops shrinking them (at most ``steps``). It converges where the factor's backward
        error times the condition of ``Z`` is below 1 (Higham, section 12.1; at 10^5 dofs
        near a resonance three to four steps, docs/fe.md), where the refinement with its
        residual in double stagnates at that residual's round-off. The outputs and the
        last step's outputs are kept (``exact``) for :data:`REFINE_STEPS` steps.
        A dense system is returned as solved (small: its round-off is far below)."""
        out, step = self._accurate(order, speed, steps)
        return out, float(np.abs(step).max() / max(float(np.abs(out).max()), 1e-300))

    def _accurate(self, order: float, speed: float, steps: int
                  ) -> tuple[ComplexArray, ComplexArray]:
        key = (float(order), float(speed))
        if steps == REFINE_STEPS and key in self.exact:
            return self.exact[key]
        self.outputs(order, speed)
        solve, Z, X, Y = (self._kept[key] if key in self._kept
                          else self._solved(order, speed)[:4])
        if not isinstance(Z, tuple):
            got = (self.transfer[key], np.zeros_like(self.transfer[key]))
        else:
            got = Z[0].refine(Z[1], solve, X, Y, self.system.B, steps)
        if steps == REFINE_STEPS:
            self.exact[key] = got
        return got


#: Most bytes of factors (and solutions) a :class:`FullSolves` keeps for the accurate
#: solves asked for later (a check's every solve to about 2,000 dofs; larger, a solve
#: beyond it is factorised again when its accurate solve is asked for).
KEEP_FACTOR_BYTES = 16 * 2**20


@dataclass(frozen=True)
class ResponseCheck:
    """How well the chosen basis carries the responses at O.

    Attributes
    ----------
    n_modes : tuple of int
        Basis sizes tried (modes; each with its residual vectors), in order.
    errors : tuple of float
        Largest relative error of an output at O against the full model's direct solves at
        the speeds compared, per size tried (relative to the largest output of its panel
        there).
    speeds_rpm : tuple of float
        Spin speeds the full model was solved at (for the last size tried) [rpm].
    n_solves : int
        Direct solves of the full model (a sparse complex LU each), over every size tried.
    accurate_errors : tuple of float
        Per size tried, its largest relative error against the full model solved to
        working accuracy (:meth:`FullSolves.accurate`) plus that solve's own estimate (its
        last refinement step's outputs), relative as ``errors`` are; NaN for a size within
        the tolerance of the direct solves (no accurate solve is made for it).
    accurate : bool
        Whether the size chosen passed against the accurate solves: its error against the
        direct solves exceeds the tolerance, its ``accurate_errors`` entry does not.
    """

    n_modes: tuple[int, ...]
    errors: tuple[float, ...]
    speeds_rpm: tuple[float, ...]
    n_solves: int
    accurate_errors: tuple[float, ...] = ()
    accurate: bool = False

    @property
    def error(self) -> float:
        """The error of the size chosen (the last tried; :attr:`accurate`: by them)."""
        return self.accurate_errors[-1] if self.accurate else self.errors[-1]


def _panels(names: Sequence[str]) -> list[NDArray[np.intp]]:
    """Output indices grouped by quantity (forces, moments; any other output alone)."""
    groups: dict[str, list[int]] = {}
    for i, name in enumerate(names):
        key = output_channel(name).quantity if name in OUTPUT_NAMES else name
        groups.setdefault(key, []).append(i)
    return [np.asarray(v, dtype=np.intp) for v in groups.values()]


def _check_indices(amp: FloatArray, speeds: FloatArray, speed_range: tuple[float, float],
                   panels: list[NDArray[np.intp]]) -> NDArray[np.intp]:
    """Grid indices compared: every resonance peak of every output (over the sweep and
    over the working range), the ends of the range, :data:`SPREAD` speeds spread over the
    sweep and its top (zero speed excluded). Outputs below 1e-6 of their panel's largest
    (zero by symmetry: round-off) add no peaks."""
    big = np.zeros(amp.shape[1], dtype=bool)
    for p in panels:
        top = amp[:, p].max(initial=0.0)
        big[p] = amp[:, p].max(axis=0) > 1e-6 * top if top > 0 else False
    amp = amp[:, big]
    a = np.abs(speeds)
    inside = np.flatnonzero((a >= speed_range[0] * (1 - 1e-12))
                            & (a <= speed_range[1] * (1 + 1e-12)))
    # every resonance peak of every output, and a few speeds spread over the sweep
    interior = (amp[1:-1] >= amp[:-2]) & (amp[1:-1] > amp[2:])
    picks = set((np.flatnonzero(interior.any(axis=1)) + 1).tolist()) | {speeds.size - 1}
    if amp.shape[1]:
        picks |= set(np.argmax(amp, axis=0).tolist())
    picks |= set(np.linspace(0, speeds.size - 1, SPREAD + 1).round().astype(int)[1:].tolist())
    if inside.size and amp.shape[1]:
        picks |= set(inside[np.argmax(amp[inside], axis=0)].tolist())
        picks |= {int(inside[0]), int(inside[-1])}
    return np.asarray(sorted(i for i in picks if speeds[i] != 0.0), dtype=np.intp)


def _reduced_harmonics(reduced: SecondOrderSystem, wheel: Wheel,
                       disturbances: Sequence[Disturbance], speeds: FloatArray
                       ) -> list[tuple[float, ComplexArray, ComplexArray]]:
    """(order, input phasors (N, m), output phasors (N, p)) of every harmonic of every
    disturbance on ``reduced``, as :func:`~wheeliso.analysis.response.disturbance_response`
    gives them (:func:`~wheeliso.analysis.basis_sweep.sweep`)."""
    return [(k, F, Y) for _, k, F, Y in sweep(reduced, wheel, disturbances, speeds).items]


def _relative(red: ComplexArray, full: ComplexArray, panels: list[NDArray[np.intp]],
              allow: ComplexArray | None = None) -> float:
    """Largest ``|red - full|`` (plus ``|allow|``) of an output, relative to the largest
    ``|full|`` of its panel at each speed (rows: speeds)."""
    worst = 0.0
    for p in panels:
        scale = np.abs(full[:, p]).max(axis=1)
        ok = scale > 0
        if np.any(ok):
            dev = np.abs(red[:, p] - full[:, p])
            if allow is not None:
                dev = dev + np.abs(allow[:, p])
            worst = max(worst, float(np.max(dev.max(axis=1)[ok] / scale[ok])))
    return worst


Compared = list[tuple[float, ComplexArray, NDArray[np.intp], ComplexArray]]


def _compared(reduced: SecondOrderSystem, solves: FullSolves, wheel: Wheel,
              disturbances: Sequence[Disturbance], speeds: FloatArray,
              speed_range: tuple[float, float]
              ) -> tuple[float, Compared, tuple[float, ...]]:
    """:func:`response_error` and, per harmonic compared, (order, its input phasors, the
    grid indices compared, the reduced outputs there)."""
    if reduced.outputs != solves.system.outputs or reduced.inputs != solves.system.inputs:
        raise InputError("the reduced model must have the full model's inputs and outputs")
    panels = _panels(reduced.outputs)
    worst = 0.0
    compared: set[float] = set()
    solves.swept = sweep(reduced, wheel, disturbances, speeds)
    rows: Compared = []
    for _, order, F, Y in solves.swept.items:
        idx = _check_indices(np.abs(Y), speeds, speed_range, panels)
        if idx.size == 0 or not np.any(F[idx]):
            continue
        full = np.array([solves.outputs(order, speeds[i]) @ F[i] for i in idx])
        compared |= {float(speeds[i]) for i in idx}
        rows.append((order, F, idx, Y[idx]))
        worst = max(worst, _relative(Y[idx], full, panels))
    return worst, rows, tuple(sorted(compared))


def response_error(
    reduced: SecondOrderSystem,
    solves: FullSolves,
    wheel: Wheel,
    disturbances: Sequence[Disturbance],
    speeds: FloatArray,
    speed_range: tuple[float, float],
) -> tuple[float, tuple[float, ...]]:
    """Largest relative error of ``reduced``'s outputs at O against the full model's direct
    solves (``solves``) at the peak speeds of each harmonic of each disturbance, and the
    speeds compared [rad/s] (against the accurate solves: :func:`accurate_error`)."""
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    err, _, compared = _compared(reduced, solves, wheel, disturbances, speeds, speed_range)
    return err, compared


def _accurate_error(solves: FullSolves, rows: Compared, speeds: FloatArray,
                    panels: list[NDArray[np.intp]]) -> float:
    """The error of the reduced outputs ``rows`` against the accurate solves, plus their
    own estimate (the last refinement step's outputs; module docstring)."""
    worst = 0.0
    for order, F, idx, red in rows:
        got = [solves._accurate(order, speeds[i], REFINE_STEPS) for i in idx]
        full = np.array([g[0] @ F[i] for g, i in zip(got, idx, strict=True)])
        step = np.array([g[1] @ F[i] for g, i in zip(got, idx, strict=True)])
        worst = max(worst, _relative(red, full, panels, allow=step))
    return worst


def accurate_error(
    reduced: SecondOrderSystem,
    solves: FullSolves,
    wheel: Wheel,
    disturbances: Sequence[Disturbance],
    speeds: FloatArray,
    speed_range: tuple[float, float],
) -> tuple[float, float, tuple[float, ...]]:
    """:func:`response_error` and the error against the full model solved to working
    accuracy (:meth:`FullSolves.accurate`) at the same speeds, its own estimate added."""
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    err, rows, compared = _compared(reduced, solves, wheel, disturbances, speeds,
                                    speed_range)
    return err, _accurate_error(solves, rows, speeds, _panels(reduced.outputs)), compared


def select_by_response(
    reductions: Iterable[tuple[int, SecondOrderSystem]],
    full: SecondOrderSystem,
    wheel: Wheel,
    disturbances: Sequence[Disturbance],
    speeds: FloatArray,
    speed_range: tuple[float, float],
    tol: float,
    solves: FullSolves | None = None,
) -> tuple[int, ResponseCheck]:
    """The first of ``reductions`` (size, reduced model; smallest first) whose responses at
    O are within ``tol`` of the full model's direct solves (:func:`response_error`), or,
    where they are not, within ``tol`` of the full model solved to working accuracy, its
    own estimate allowed for (:func:`accurate_error`), with the check. Raises
    :class:`InputError` when none is. ``solves``: the full model's solves already made
    (the same ``full``), kept and added to; its ``swept`` is then the chosen size's
    reduced sweep."""
    if solves is None or solves.system is not full:
        solves = FullSolves(full)
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    panels = _panels(full.outputs)
    sizes: list[int] = []
    errors: list[float] = []
    accurate: list[float] = []
    compared: tuple[float, ...] = ()
    for n, red in reductions:
        err, rows, compared = _compared(red, solves, wheel, disturbances, speeds,
                                        speed_range)
        acc = math.nan if err <= tol else _accurate_error(solves, rows, speeds, panels)
        sizes.append(n)
        errors.append(err)
        accurate.append(acc)
        if err <= tol or acc <= tol:
            break
    else:
        raise InputError(_refusal(tol, sizes[-1], errors[-1], accurate[-1], full.n_dofs))
    rpm = tuple(float(to_rpm(v)) for v in compared)
    return sizes[-1], ResponseCheck(tuple(sizes), tuple(errors), rpm, len(solves.transfer),
                                    tuple(accurate), accurate=errors[-1] > tol)


def _refusal(tol: float, n: int, err: float, acc: float, n_dofs: int) -> str:
    """The one-line refusal of :func:`select_by_response`."""
    head = (f"tol = {tol:g} not reached by the responses at O with up to {n} modes and "
            "their residual vectors")
    if math.isnan(acc):  # a size within tol of the direct solves ends the check
        return f"{head} (error {err:.3g}); raise the tolerance"
    return (f"{head} (error {acc:.3g} against the full model of {n_dofs} dofs solved "
            f"accurately, {err:.3g} against its direct solves); raise the tolerance, "
            "lower the highest harmonic order, or mesh coarser: past about 32 elements "
            "per segment the modes carry the round-off of K (docs/fe.md, \"Where the mesh "
            "limits come from\")")
