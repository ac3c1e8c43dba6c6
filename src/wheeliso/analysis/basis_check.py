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

The floor. Where a size's error exceeds the tolerance, each direct solve it was compared
with is followed by one step of iterative refinement with its own factor (kept for it; a
size within the tolerance needs no floor, and the study's per-design check none): the
correction ``d = Z^-1 (B - Z X)`` estimates the solve's forward error
(Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., section 12.1: in
working precision the correction is the size of the error of ``X``, which grows with the
condition of ``Z`` on fine meshes). Its outputs ``(Cd(f) + i w Cv - w^2 Ca) d``, relative
to the panel's largest output like the error itself, are the **floor**: the accuracy to
which the full model's outputs at O are known. A basis whose error exceeds the tolerance
but stays within :data:`FLOOR_FACTOR` times the floor has converged to the solver's
accuracy: its outputs differ from the full model's by no more than the full model's own
solve can resolve, and it is accepted as such (:attr:`ResponseCheck.at_floor`) rather
than refused. The floor bounds the direct solves' error, not the basis's:
:meth:`FullSolves.accurate` solves the full model to working accuracy (refinement with
an extended-precision residual), and against it the bases that pass at the floor on fine
meshes are off by more than the tolerance (docs/fe.md, "What a pass at the floor means");
the check does not use it yet.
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

__all__ = ["FLOOR_FACTOR", "FullSolves", "ResponseCheck", "response_error",
           "response_error_and_floor", "select_by_response"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

#: Speeds spread evenly over the sweep that are compared besides the peaks.
SPREAD = 6

#: A basis whose error at O is within this factor of the floor (the full solves' own
#: forward-error estimate, module docstring) has converged to the solver's accuracy: one
#: refinement step estimates the error to within a modest factor (Higham, section 12.1),
#: and a genuinely too-small basis is off by orders of magnitude more (1-6 % with 8 modes
#: alone on the paper's platform, against a floor of 2e-9 there).
FLOOR_FACTOR = 10.0

#: Most refinement steps of :meth:`FullSolves.accurate` (three to four reach working
#: accuracy at 10^5 dofs near the sharpest resonance, docs/fe.md).
REFINE_STEPS = 8


@dataclass
class FullSolves:
    """Direct solves of the full FE model, kept per (order, speed) for every candidate
    basis of one check: the output phasors for a unit phasor of each input, (p, m), and
    the outputs of one refinement step's correction (the floor, module docstring), made
    when asked for (:meth:`floor`: only a size whose error exceeds the tolerance needs
    it); ``swept``: the reduced model's sweep of the last candidate compared with them
    (for a later stage on that model:
    :class:`~wheeliso.analysis.basis_sweep.SweptResponses`).

    The factor of each solve is kept for its refinement step while all the factors kept
    take at most :data:`KEEP_FACTOR_BYTES`; a solve beyond that makes its refinement
    step at once with its factor (``eager_floor``, a check that may need its floor) or,
    with ``eager_floor`` False (a check that needs none: the study's per-design one),
    none, and a floor asked for later factorises that ``Z`` again (the same numbers)."""

    system: SecondOrderSystem
    transfer: dict[tuple[float, float], ComplexArray] = field(default_factory=dict)
    correction: dict[tuple[float, float], ComplexArray] = field(default_factory=dict)
    swept: SweptResponses | None = None
    eager_floor: bool = True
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
            elif self.eager_floor:
                self.correction[key] = self._refined(solve, Z, X, Y, self.system.B)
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
            Z: Any = (self._pencil, z)  # made CSR for a refinement step, if asked
        else:
            Z = dynamic_stiffness(s, float(speed), w)
            dense = sla.lu_factor(np.asarray(Z, dtype=complex))
            solve = lambda b: sla.lu_solve(dense, b)  # noqa: E731
            size = dense[0].nbytes
        X = solve(B)
        return solve, Z, X, output_map(s, w), size + 2 * X.nbytes

    def floor(self, order: float, speed: float) -> ComplexArray:
        """The outputs of the refinement's correction at (``order``, ``speed``), (p, m)."""
        key = (float(order), float(speed))
        self.outputs(order, speed)
        if key not in self.correction:
            solve, Z, X, Y = (self._kept[key] if key in self._kept
                              else self._solved(order, speed)[:4])
            self.correction[key] = self._refined(solve, Z, X, Y, self.system.B)
        return self.correction[key]

    def accurate(self, order: float, speed: float, *, steps: int = REFINE_STEPS
                 ) -> tuple[ComplexArray, float]:
        """The outputs (p, m) of the full model at (``order``, ``speed``) solved to working
        accuracy, and how far the last step moved them (relative to the largest): the
        direct solve followed by iterative refinement in mixed precision, the residual in
        extended precision (:meth:`~wheeliso.models.pencil.Pencil.residual`), the solution
        kept in it, until a step moves the outputs by less than 1e-12 of their largest or
        stops shrinking them (at most ``steps``). It converges where the factor's backward
        error times the condition of ``Z`` is below 1 (Higham, section 12.1; at 10^5 dofs
        near a resonance three to four steps, docs/fe.md), where the refinement of
        :meth:`floor`, its residual in double, stagnates at that residual's round-off.
        A dense system is returned as solved (small: its round-off is far below)."""
        solve, Z, X, Y, _ = self._solved(order, speed)
        if not isinstance(Z, tuple):
            return np.asarray(Y @ X), 0.0
        pencil, z = Z
        B = np.asarray(self.system.B, dtype=complex)
        Yx = np.asarray(Y).astype(np.clongdouble)
        x = np.asarray(X).astype(np.clongdouble)
        out = Yx @ x
        moved, last = math.inf, math.inf
        for _ in range(steps):
            d = solve(np.asarray(pencil.residual(z, x, B), dtype=complex))
            x = x + d.astype(np.clongdouble)
            step = np.asarray(Y @ d)
            out = Yx @ x
            moved = float(np.abs(step).max() / max(float(np.abs(out).max()), 1e-300))
            if moved <= 1e-12 or moved >= 0.5 * last:
                break
            last = moved
        return np.asarray(out, dtype=complex), moved

    @staticmethod
    def _refined(solve: Any, Z: Any, X: ComplexArray, Y: Any, B: Any) -> ComplexArray:
        """``Y d``, ``d = Z^-1 (B - Z X)``: one refinement step (module docstring)."""
        if isinstance(Z, tuple):  # a sparse Z kept as its pencil's entries
            Z = Z[0].csr(Z[1])
        return np.asarray(Y @ solve(np.asarray(B, dtype=complex) - Z @ X))


#: Most bytes of factors (and solutions) a :class:`FullSolves` keeps for the refinement
#: steps asked for later (a check's every solve to about 2,000 dofs; larger, it refines
#: as it solves, as memory allows).
KEEP_FACTOR_BYTES = 16 * 2**20


@dataclass(frozen=True)
class ResponseCheck:
    """How well the chosen basis carries the responses at O.

    Attributes
    ----------
    n_modes : tuple of int
        Basis sizes tried (modes; each with its residual vectors), in order.
    errors : tuple of float
        Largest relative error of an output at O at the speeds compared, per size tried
        (relative to the largest output of its panel there).
    speeds_rpm : tuple of float
        Spin speeds the full model was solved at (for the last size tried) [rpm].
    n_solves : int
        Sparse complex factorisations of the full model, over every size tried.
    floors : tuple of float
        The full solves' own accuracy at the speeds compared, per size tried, relative as
        ``errors`` are (module docstring); NaN for a size within the tolerance (its floor
        is not needed, and not found).
    at_floor : bool
        Whether the size chosen passed by the floor: its error is above the tolerance
        but within :data:`FLOOR_FACTOR` times the floor (converged to the solver's
        accuracy).
    """

    n_modes: tuple[int, ...]
    errors: tuple[float, ...]
    speeds_rpm: tuple[float, ...]
    n_solves: int
    floors: tuple[float, ...] = ()
    at_floor: bool = False

    @property
    def error(self) -> float:
        """The error of the size chosen (the last tried)."""
        return self.errors[-1]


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
    speeds compared [rad/s] (no floor: :func:`response_error_and_floor`)."""
    err, _, compared = response_error_and_floor(reduced, solves, wheel, disturbances,
                                                speeds, speed_range, tol=math.inf)
    return err, compared


def response_error_and_floor(
    reduced: SecondOrderSystem,
    solves: FullSolves,
    wheel: Wheel,
    disturbances: Sequence[Disturbance],
    speeds: FloatArray,
    speed_range: tuple[float, float],
    tol: float | None = None,
) -> tuple[float, float, tuple[float, ...]]:
    """:func:`response_error` and the floor at the speeds compared (the full solves' own
    accuracy, relative as the error is; module docstring). ``tol``: the floor is only
    found where the error exceeds it (NaN where it does not: a size within the tolerance
    needs no floor); None: always."""
    if reduced.outputs != solves.system.outputs or reduced.inputs != solves.system.inputs:
        raise InputError("the reduced model must have the full model's inputs and outputs")
    panels = _panels(reduced.outputs)
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    worst = 0.0
    compared: set[float] = set()
    solves.swept = sweep(reduced, wheel, disturbances, speeds)
    rows = []
    for _, order, F, Y in solves.swept.items:
        idx = _check_indices(np.abs(Y), speeds, speed_range, panels)
        if idx.size == 0 or not np.any(F[idx]):
            continue
        full = np.array([solves.outputs(order, speeds[i]) @ F[i] for i in idx])
        red = Y[idx]
        compared |= {float(speeds[i]) for i in idx}
        rows.append((order, F, idx, full))
        for p in panels:  # relative to the panel's largest output at each speed
            scale = np.abs(full[:, p]).max(axis=1)
            ok = scale > 0
            if np.any(ok):
                dev = np.abs(red[:, p] - full[:, p]).max(axis=1)
                worst = max(worst, float(np.max(dev[ok] / scale[ok])))
    if tol is not None and worst <= tol:
        return worst, math.nan, tuple(sorted(compared))
    floor = 0.0
    for order, F, idx, full in rows:
        dfull = np.array([solves.floor(order, speeds[i]) @ F[i] for i in idx])
        for p in panels:
            scale = np.abs(full[:, p]).max(axis=1)
            ok = scale > 0
            if np.any(ok):
                fl = np.abs(dfull[:, p]).max(axis=1)
                floor = max(floor, float(np.max(fl[ok] / scale[ok])))
    return worst, floor, tuple(sorted(compared))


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
    O are within ``tol`` of the full model's (:func:`response_error`), or within
    :data:`FLOOR_FACTOR` times the floor where that is above ``tol`` (converged to the
    solver's accuracy), with the check. Raises :class:`InputError` when none is.
    ``solves``: the full model's solves already made (the same ``full``), kept and added to;
    its ``swept`` is then the chosen size's reduced sweep."""
    if solves is None or solves.system is not full:
        solves = FullSolves(full)
    sizes: list[int] = []
    errors: list[float] = []
    floors: list[float] = []
    compared: tuple[float, ...] = ()
    for n, red in reductions:
        err, fl, compared = response_error_and_floor(red, solves, wheel, disturbances,
                                                     speeds, speed_range, tol)
        sizes.append(n)
        errors.append(err)
        floors.append(fl)
        if err <= tol or err <= FLOOR_FACTOR * fl:
            break
    else:
        raise InputError(
            f"tol = {tol:g} not reached by the responses at O with up to {sizes[-1]} modes "
            f"and their residual vectors (error {errors[-1]:.3g}, the full solves' own "
            f"accuracy {floors[-1]:.2g}); raise the tolerance or lower the highest "
            "harmonic order"
        )
    rpm = tuple(float(to_rpm(v)) for v in compared)
    return sizes[-1], ResponseCheck(tuple(sizes), tuple(errors), rpm, len(solves.transfer),
                                    tuple(floors), at_floor=errors[-1] > tol)
