"""Critical speeds: crossings of tracked Campbell branches with ``omega = k |Omega|``.

``k`` is any real order ``> 0``: whole (the imbalance, ``k = 1``; its harmonics) or
fractional (a harmonic table's ``h = 2.9``, a bearing cage order ``0.4``).

Crossings are bracketed on the Campbell grid (where the branch changes its shape over a
grid step, on the finer path the tracking follows it over there) and refined by Brent's
method on the branch followed by eigenvector similarity, or where that jumps between two
close modes by the mode nearest the branch's chord, to a speed tolerance of :data:`XTOL`
= 1e-6 rad/s (~1e-5 rpm); a root is reported refined only when certified within it
(:mod:`wheeliso.analysis.critical_refine`), else the grid's estimate is kept with a
warning. A refined crossing is typed by the followed mode's shape at the root itself; on
a realisation (:mod:`wheeliso.analysis.nonlinear_modes`) too: the branch is followed by
Newton's method on its physical coordinates from one end of the bracket, certified by the
mode followed from the other end, and typed by the physical rows of that mode at the root.

A crossing of a forward-whirl branch (or, without gyroscopic coupling, of a radial
branch) is excited by imbalance: that is a critical speed in the sense of the
paper (Zhou & Li 2012, section 3.3.2). Backward and axial (translation, rotation) crossings are
reported too, flagged as not excited by imbalance in an axisymmetric system.

Any :class:`~wheeliso.disturbance.Disturbance` generalises the rule
(:meth:`CriticalSpeed.excited_by`): a crossing with ``omega = k |Omega|`` of a branch of
type ``t`` is excited when a harmonic of order ``|h| = k`` has, at that speed, a non-zero
load of a kind that drives type ``t`` (:data:`EXCITING_LOADS`). For the imbalance
(``h = 1``, radial loads turning with the spin) this is exactly the rule above.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from wheeliso.analysis.campbell import CampbellResult
from wheeliso.analysis.critical_refine import (
    XTOL,
    kept_modes,
    pencil_root,
    refine,
    resolved_step,
    unresolved_step,
)
from wheeliso.analysis.modal import MODE_TYPES, RowSolver, energy_factor, row_solver, type_codes
from wheeliso.analysis.nonlinear_modes import Pencil, pencil, physical_rows, physical_view
from wheeliso.disturbance import Disturbance, Harmonic
from wheeliso.errors import InputError
from wheeliso.models.system import SecondOrderSystem
from wheeliso.units import to_rpm
from wheeliso.wheel import Wheel

__all__ = ["CriticalSpeed", "critical_speeds", "imbalance_critical_rpm", "mark_excited",
           "XTOL", "EXCITING_LOADS", "IMBALANCE_EXCITED", "JUMP", "JUMP_SLOPE", "jumps"]

#: Branch types whose crossing with omega = Omega is excited by a rotating imbalance
#: (the wheel's own forward and sense-less radial/rocking modes too: the imbalance acts
#: on the flywheel, which moves in them).
IMBALANCE_EXCITED = ("forward", "radial", "wheel_rocking_forward", "wheel_rocking",
                     "wheel_radial_forward", "wheel_radial")

#: Which loads at the wheel CoM (:meth:`wheeliso.disturbance.Harmonic.components`) drive
#: a branch of each mode type: a whirl is driven by the radial load turning its way, a
#: radial mode (no whirl sense) by either, the axial translation by ``Fz``, the axial
#: rotation by ``Tz``; a local mode (the wheel hardly moves) by none of the wheel's loads.
EXCITING_LOADS: dict[str, tuple[str, ...]] = {
    "forward": ("co-rotating",),
    "backward": ("counter-rotating",),
    "radial": ("co-rotating", "counter-rotating"),
    "axial_translation": ("axial_force",),
    "axial_rotation": ("axial_torque",),
    "local": (),
    "wheel_rocking_forward": ("co-rotating",),
    "wheel_rocking_backward": ("counter-rotating",),
    "wheel_rocking": ("co-rotating", "counter-rotating"),
    "wheel_radial_forward": ("co-rotating",),
    "wheel_radial_backward": ("counter-rotating",),
    "wheel_radial": ("co-rotating", "counter-rotating"),
    "wheel_axial": ("axial_force",),
}

@dataclass(frozen=True)
class CriticalSpeed:
    """One crossing of a Campbell branch with ``omega = order * |Omega|``.

    Attributes
    ----------
    speed : float
        Spin speed [rad/s] (signed, as on the Campbell grid).
    frequency_hz : float
        Natural frequency of the branch there [Hz] (= ``order * |speed| / 2 pi``).
    branch : int
        Branch index in the Campbell result.
    mode_type : str
        Type of the mode at the crossing (``forward``, ``backward``, ...): of its shape at
        the root when refined, else of the branch at the bracket's spinning end.
    order : float
        Harmonic order ``k > 0`` of the excitation line (whole or fractional; a
        harmonic ``h`` of a disturbance lies on the line ``k = |h|``).
    refined : bool
        ``True`` when the root is certified within :data:`XTOL` (Brent's last bracket is
        a sign change of the followed mode's residual, and that mode is the branch's at
        both ends of the grid step, or of the step of the finer path inside it where the
        branch changes its shape: :mod:`wheeliso.analysis.critical_refine`); ``False``
        when the branch could not be followed inside the bracket and the speed is the
        linear interpolation on that step (accurate to its spacing only; a warning says
        so).
    excitations : tuple of str
        Names of the disturbances found to excite this crossing by :func:`mark_excited`
        (the pipeline marks every crossing with the design's disturbances); empty when
        none does or when it was never marked.
    """

    speed: float
    frequency_hz: float
    branch: int
    mode_type: str
    order: float
    refined: bool = True
    excitations: tuple[str, ...] = ()

    @property
    def excited_by_imbalance(self) -> bool:
        """True for forward-whirl (or non-gyroscopic radial) crossings at order 1.

        The imbalance rule for any non-zero imbalance; equal to
        ``excited_by(Imbalance(), wheel)`` for a wheel with imbalance.
        """
        return self.order == 1 and self.mode_type in IMBALANCE_EXCITED

    def excited_by(self, disturbance: Disturbance, wheel: Wheel) -> bool:
        """Whether a harmonic of ``disturbance`` (on ``wheel``) drives this crossing.

        True when a harmonic of order ``|h| == order`` has, at this speed, a load of a
        kind in :data:`EXCITING_LOADS` for this mode type.
        """
        return self._driven_by(disturbance.harmonics(wheel, [self.speed]), 0)

    def _driven_by(self, harmonics: Iterable[Harmonic], index: int) -> bool:
        """Whether a harmonic of order ``|h| == order`` among ``harmonics`` has, at speed
        number ``index`` of their grid, a load that drives this mode type."""
        drivers = EXCITING_LOADS.get(self.mode_type, ())
        for h in harmonics:
            if abs(h.order) == self.order:
                present = h.components(index)
                if any(present[d] for d in drivers):
                    return True
        return False


#: A branch's frequency change between two grid speeds that is no continuous mode but a
#: change of the modes kept (:func:`critical_speeds`): more than :data:`JUMP` of the
#: larger frequency and more than :data:`JUMP_SLOPE` times the speed step. A gyroscopic
#: branch moves by less than ``2 |r| dW`` (``|dw/dW| < 2`` for Ifz < 2 Ifx, times a wheel's
#: speed ratio, at most 10): a steep branch on a coarse grid is a crossing still; a free
#: bus's nutation mode turning oscillatory and entering the kept branches (a 282 Hz
#: branch falling to 0.007 Hz in 30 rpm, a slope of 560) is not.
JUMP = 0.5
JUMP_SLOPE = 50.0


def _brackets(gb: np.ndarray, jumped: np.ndarray) -> np.ndarray:
    """The grid intervals where ``gb`` (a branch's frequency less the line's) changes
    sign, but for those where the branch jumps (``jumped``, per interval: :func:`jumps`):
    no crossing."""
    idx = np.nonzero(np.sign(gb[:-1]) * np.sign(gb[1:]) < 0)[0]
    return idx[~jumped[idx]]


def jumps(ob: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Per grid interval of speeds ``w`` [rad/s], whether branch frequency ``ob``
    [rad/s] (or [Hz] with ``w`` in [rev/s]: a ratio of rates) jumps there (:data:`JUMP`,
    :data:`JUMP_SLOPE`); ``ob`` of shape (N,) or (N, branches), speeds along axis 0."""
    ob = np.asarray(ob, dtype=float)
    step = np.abs(np.diff(np.asarray(w, dtype=float)))
    step = step if ob.ndim == 1 else step[:, None]
    d = np.abs(np.diff(ob, axis=0))
    big = d > JUMP * np.maximum(np.abs(ob[1:]), np.abs(ob[:-1]))
    return np.asarray(big & (d > JUMP_SLOPE * step))


def critical_speeds(
    system: SecondOrderSystem,
    diagram: CampbellResult,
    *,
    orders: tuple[float, ...] = (1.0,),
) -> list[CriticalSpeed]:
    """All crossings of ``diagram``'s branches with ``omega = k |Omega|``, k in ``orders``.

    Parameters
    ----------
    system : SecondOrderSystem
        The system the diagram was computed for (used to refine each root).
    diagram : CampbellResult
        Tracked branches; crossings outside its speed grid are not found.
    orders : tuple of float
        Orders ``k > 0`` of the lines (1: imbalance); fractional orders are searched like
        whole ones.

    Returns
    -------
    list of CriticalSpeed
        Sorted by speed; duplicates from degenerate branches (x/y pairs without
        gyroscopic coupling) are merged.
    """
    for k in orders:
        if isinstance(k, bool) or not np.isfinite(k) or k <= 0:
            raise InputError(f"orders must be finite numbers > 0, got {orders!r}")
    orders = tuple(sorted({float(k) for k in orders}))
    w = diagram.speeds
    # a realisation: each branch's mode followed by Newton, typed on its physical view
    p = pencil(system) if system.internal_dofs else None
    typed = system if p is None else physical_view(system)
    U = energy_factor(typed)
    kept = kept_modes(system) if p is None else None  # set up once for every root
    omega = np.abs(diagram.eigenvalues.imag)
    jumped = jumps(omega, w)  # (N - 1, branches), the same for every order's line
    steps = _Steps(system, U, p)  # finer paths of unresolved steps
    found: list[CriticalSpeed] = []
    at_root: list[tuple[int, float, np.ndarray]] = []  # a refined crossing's mode there
    for k in orders:
        g = omega - k * np.abs(w)[:, None]
        for b in range(diagram.n_branches):
            gb = g[:, b]
            for i in _brackets(gb, jumped[:, b]):
                # type at a spinning end of the bracket (at rest every radial mode is
                # "radial", which would count a backward crossing as imbalance-excited)
                grid_type = str(diagram.types[i + 1 if w[i] == 0.0 else i, b])
                for d, j in _steps(steps, diagram, i, b, k):
                    lo, hi = float(d.speeds[j]), float(d.speeds[j + 1])
                    f = np.abs(d.eigenvalues.imag)
                    got = (refine(kept, U, d, f, j, b, k) if kept is not None
                           else pencil_root(p, U, d, f, j, b, k) if p is not None else None)
                    root, shape = (None, None) if got is None else got
                    refined = root is not None
                    if root is None:
                        g0, g1 = (abs(d.eigenvalues[j + q, b].imag) - k * abs(d.speeds[j + q])
                                  for q in (0, 1))
                        root = float(lo - g0 * (hi - lo) / (g1 - g0))
                        warnings.warn(
                            f"critical speed near {root * 30 / np.pi:.1f} rpm (branch {b},"
                            f" k = {k:g}) could not be refined: grid interpolation used;"
                            " refine the speed grid", stacklevel=2)
                    found.append(_make(root, k, b, grid_type, refined))
                    if shape is not None:
                        at_root.append((len(found) - 1, root, shape))
            for i in np.nonzero(gb == 0.0)[0]:
                found.append(_make(float(w[i]), k, b, str(diagram.types[i, b])))
    _typed_at_roots(typed, None if kept is None else U, found, at_root)
    return _merged(found)


def _merged(found: list[CriticalSpeed]) -> list[CriticalSpeed]:
    """``found`` sorted by speed, a crossing of the same type and order as one kept
    before within ``1e3 XTOL`` of it (the other branch of a degenerate pair) left out."""
    found.sort(key=lambda c: (c.speed, c.order))
    merged: list[CriticalSpeed] = []
    for c in found:
        # another crossing at the same speed (e.g. axial) may sort between the two
        # branches of a degenerate pair: compare with every crossing kept so far
        if any(abs(c.speed - m.speed) < 1e3 * XTOL and c.mode_type == m.mode_type
               and c.order == m.order for m in merged):
            continue
        merged.append(c)
    return merged


class _Steps:
    """The finer paths inside unresolved grid steps (:func:`unresolved_step`,
    :func:`resolved_step`), each made once for every branch and order, with the row
    solver set up on first use (a realisation's: its physical modes, ``p`` its pencil,
    continued from rest as the diagram's are)."""

    def __init__(self, system: SecondOrderSystem, U: np.ndarray, p: Pencil | None) -> None:
        self.system, self.U, self.p = system, U, p
        self.solve: RowSolver | None = None
        self.paths: dict[int, CampbellResult | None] = {}

    def path(self, diagram: CampbellResult, i: int) -> CampbellResult | None:
        """The finer path the tracking followed inside grid step ``i``, or ``None``."""
        if i not in self.paths:
            if not unresolved_step(self.U, diagram, i):
                self.paths[i] = None
            else:
                if self.solve is None:
                    self.solve = (row_solver(self.system) if self.p is None else
                                  physical_rows(self.system, self.p, diagram.speeds))
                self.paths[i] = resolved_step(self.solve, self.U, diagram, i)
        return self.paths[i]


def _steps(steps: _Steps | None, diagram: CampbellResult, i: int, b: int,
           k: float) -> list[tuple[CampbellResult, int]]:
    """The brackets ``(diagram, step)`` to refine branch ``b``'s crossing with ``k |W|``
    in grid step ``i`` on: that step; or where the tracking followed it over a finer path
    (:meth:`_Steps.path`), the steps of that path where the branch changes sign, each
    over which it keeps its shape."""
    sub = None if steps is None else steps.path(diagram, i)
    if sub is None:
        return [(diagram, i)]
    g = np.abs(sub.eigenvalues[:, b].imag) - k * np.abs(sub.speeds)
    return [(sub, int(j)) for j in np.nonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0)[0]]


def _typed_at_roots(system: SecondOrderSystem, U: np.ndarray | None,
                    found: list[CriticalSpeed],
                    at_root: list[tuple[int, float, np.ndarray]]) -> None:
    """Type each refined crossing ``found[i]`` by the followed mode's shape at its root
    (``U v`` of unit norm; with ``U`` None, a realisation's, the displacements ``v`` on
    ``system``, its physical view), not by the branch's at a grid speed: over a coarse
    step a branch's whirl may turn (a linear orbit near rest becoming circular, two
    branches exchanging their shapes), and the crossing is the mode at its own speed. All
    in one :func:`~wheeliso.analysis.modal.type_codes` call."""
    if not at_root:
        return
    idx, speeds, uv = zip(*at_root, strict=True)
    # displacements, unit kinetic energy
    v = np.stack(uv, axis=1) if U is None else np.linalg.solve(U, np.stack(uv, axis=1))
    codes = type_codes(system, np.asarray(speeds), v.T[:, :, None])[:, 0]
    for i, c in zip(idx, codes, strict=True):
        found[i] = replace(found[i], mode_type=MODE_TYPES[int(c)])


def mark_excited(criticals: Iterable[CriticalSpeed], disturbances: Iterable[Disturbance],
                 wheel: Wheel) -> list[CriticalSpeed]:
    """Copies of ``criticals`` with ``excitations``: the names of the ``disturbances``
    that excite each (:meth:`CriticalSpeed.excited_by`)."""
    cs = list(criticals)
    if not cs:
        return []
    speeds = np.array([c.speed for c in cs])
    names: list[list[str]] = [[] for _ in cs]
    for d in disturbances:  # one evaluation per disturbance, at every crossing's speed
        by_order: dict[float, list[Harmonic]] = {}
        for h in d.harmonics(wheel, speeds):
            by_order.setdefault(abs(h.order), []).append(h)
        for i, c in enumerate(cs):
            if c._driven_by(by_order.get(c.order, ()), i):
                names[i].append(d.name)
    return [replace(c, excitations=tuple(n)) for c, n in zip(cs, names, strict=True)]


def imbalance_critical_rpm(criticals: Sequence[CriticalSpeed]) -> list[float]:
    """``|speed|`` [rpm] of the imbalance-excited critical speeds, in order."""
    return [abs(float(to_rpm(c.speed))) for c in criticals if c.excited_by_imbalance]


def _make(speed: float, order: float, branch: int, mode_type: str,
          refined: bool = True) -> CriticalSpeed:
    return CriticalSpeed(
        speed=speed, frequency_hz=order * abs(speed) / (2 * np.pi), branch=branch,
        mode_type=mode_type, order=order, refined=refined,
    )
