"""Refinement of one bracketed critical speed (:func:`wheeliso.analysis.critical.critical_speeds`).

A branch of the Campbell diagram whose frequency less the line's ``k |W|`` changes sign
between two grid speeds is refined by Brent's method on a residual that follows it inside
the bracket: first the mode most like the branch (the kinetic-energy MAC), then, where
that one jumps, the mode nearest by frequency to the branch's chord between the grid
values. A root is kept only when it is certified (:func:`certified_root`): one continuous
mode's residual changes sign within :data:`XTOL` of it, and the modes most like the
branch at either end of the bracket are that mode there (on a realisation, the mode
followed by Newton from either end of the bracket has one frequency at the root).
Otherwise the caller reports the crossing as not refined. Every certified root comes
with the followed mode's shape there, which types the crossing.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from wheeliso.analysis.campbell import CampbellResult
from wheeliso.analysis.campbell_tracking import (
    RESOLUTION,
    PathPoint,
    finer_path,
    match_macs,
    path_orders,
    unsure,
)
from wheeliso.analysis.modal import RowSolver, energy_factor, state_line
from wheeliso.analysis.mode_filters import INTERNAL_SHARE, internal_share, rigid_body
from wheeliso.analysis.nonlinear_modes import Pencil, follow
from wheeliso.models.damped import oscillatory
from wheeliso.models.system import SecondOrderSystem

__all__ = ["CONTINUATION_STEPS", "XTOL", "KeptModes", "PencilMode", "certified_root",
           "kept_modes", "pencil_root", "reference", "refine", "resolved_step",
           "unresolved_step"]

#: Tolerance of the root refinement [rad/s].
XTOL = 1e-6

#: :func:`kept_modes`'s function: at a speed [rad/s], the kept modes' eigenvalues and
#: their shapes' kinetic-energy factors ``U v``, normalised.
KeptModes = Callable[[float], tuple[np.ndarray, np.ndarray]]
#: A mode picked among the kept ones at a speed: (eigenvalues, ``U v``, speed) -> index.
Pick = Callable[[np.ndarray, np.ndarray, float], int]
Residual = Callable[[float], float]


def kept_modes(system: SecondOrderSystem) -> KeptModes:
    """The modes :func:`~wheeliso.analysis.modal.mode_solver` keeps at a speed (the
    oscillatory ones, rigid-body and internal ones dropped, at most the basis's
    ``n_modes`` lowest), from one ``eig`` of the state matrix and nothing sorted or
    gathered but them: what Brent's method evaluates ten times per root. Their ``U v``
    (``U``: :func:`energy_factor`) times a reference's ``conj(U ref)`` is the square root
    of the kinetic-energy MAC (:func:`~wheeliso.analysis.campbell.mac_matrix`) up to the
    reference's norm."""
    dense = system.dense()
    n = dense.n_dofs
    A0, dA = state_line(dense)
    U = energy_factor(dense)
    modes = n if system.basis is None or system.basis.n_modes is None else (
        system.basis.n_modes)

    def kept(speed: float) -> tuple[np.ndarray, np.ndarray]:
        lam, vec = np.linalg.eig(A0 + speed * dA)
        v = vec[:n]
        osc = oscillatory(lam) & ~rigid_body(system, lam[None], v[None])[0]
        if system.internal_dofs:
            osc &= internal_share(system, lam[None], v[None])[0] <= INTERNAL_SHARE
        idx = np.flatnonzero(osc)
        if idx.size > modes:  # the lowest by frequency (mode_solver's order)
            idx = idx[np.argsort(lam.imag[idx], kind="stable")[:modes]]
        uv = U @ v[:, idx]
        norms = np.linalg.norm(uv, axis=0)
        norms[norms == 0] = 1.0
        return lam[idx], uv / norms

    return kept


def _mac(ref_c: np.ndarray) -> Pick:
    """The kept mode most like a reference (``conj(U ref)``): largest MAC."""
    return lambda lam, uv, s: int(np.argmax(np.abs(ref_c @ uv)))


def _chord(lo: float, hi: float, f_lo: float, f_hi: float) -> Pick:
    """The kept mode nearest by frequency to the branch's chord between its grid values
    ``f_lo`` at ``lo`` and ``f_hi`` at ``hi`` [rad/s]: at the bracket's ends the branch
    itself, so the grid's sign change is this residual's; inside, the mode on the branch
    wherever the branch departs from its chord by less than half its distance to the
    next mode."""
    slope = (f_hi - f_lo) / (hi - lo)
    return lambda lam, uv, s: int(np.argmin(np.abs(np.abs(lam.imag) - f_lo - slope * (s - lo))))


def reference(diagram: CampbellResult, omega: np.ndarray, U: np.ndarray, i: int,
              b: int) -> np.ndarray:
    """The shape branch ``b`` is followed by in the bracket from grid speed ``i``: its
    shape there; but where other modes lie closer to it there than it moves over the
    bracket (a degenerate x/y pair at rest, where any mix of the forward and backward
    whirl is a shape of the pair, or two close modes the spin separates), the mix of them
    most like the branch at the bracket's other end (least squares in the kinetic-energy
    norm), which tells the two whirls apart."""
    near = np.abs(omega[i] - omega[i, b]) <= abs(omega[i + 1, b] - omega[i, b])
    if np.count_nonzero(near) < 2:
        return np.asarray(diagram.shapes[i, :, b])
    basis = diagram.shapes[i][:, near]
    mix = np.linalg.lstsq(U @ basis, U @ diagram.shapes[i + 1, :, b], rcond=None)[0]
    return np.asarray(basis @ mix)


def certified_root(resid: Residual, lo: float, hi: float, k: float) -> float | None:
    """Brent's root of ``resid`` in ``[lo, hi]`` to :data:`XTOL`, or ``None`` when it is
    no root of one continuous mode. Brent's method stops on a sign change of its last
    bracket, two evaluated points less than ``XTOL`` apart; that is a root within ``XTOL``
    when one mode's residual changes sign there, i.e. the two values differ by at most a
    branch's slope times their distance, ``|dw/dW| + k < 10 (k + 2)`` (``|dw/dW| < 2`` for
    ``Ifz < 2 Ifx``, times a wheel's speed ratio). A jump of the followed mode (the
    residual's sign changes between two modes, e.g. where the MAC passes from one to the
    other) differs by the two modes' distance and is refused."""
    from scipy.optimize import brentq  # only where a crossing is refined

    seen: dict[float, float] = {}

    def recorded(s: float) -> float:
        seen[s] = f = resid(s)
        return f

    try:
        root = float(brentq(recorded, lo, hi, xtol=XTOL))
    except ValueError:  # no sign change of the followed mode over the bracket
        return None
    f0 = seen[root] if root in seen else recorded(root)
    if f0 == 0.0:
        return root
    d, f1 = min((abs(s - root), f) for s, f in seen.items() if f * f0 <= 0.0)
    rounding = 1e-9 * max(1.0, k * abs(root))  # a 12 x 12 eigenvalue's, relative
    ok = (d <= XTOL + 4 * np.finfo(float).eps * abs(root)
          and abs(f1 - f0) <= 10 * (k + 2) * d + rounding)
    return root if ok else None


def refine(kept: KeptModes, U: np.ndarray, diagram: CampbellResult, omega: np.ndarray,
           i: int, b: int, k: float) -> tuple[float, np.ndarray] | None:
    """The certified root of branch ``b``'s crossing with ``k |W|`` in the grid interval
    ``i`` (``omega``: the diagram's frequencies [rad/s], ``U``: :func:`energy_factor`)
    and the followed mode's ``U v`` there (unit norm: what types the crossing), or
    ``None``. The branch is followed by the MAC with :func:`reference`, then, where
    that jumps, by the chord's nearest mode; a root is kept where the modes most like the
    branch at the bracket's two ends have the followed mode's frequency (not so where the
    diagram's branch is no one mode over a coarse step, or a reference is like two)."""
    lo, hi = float(diagram.speeds[i]), float(diagram.speeds[i + 1])
    cache: dict[float, tuple[np.ndarray, np.ndarray]] = {}

    def modes(s: float) -> tuple[np.ndarray, np.ndarray]:
        got = cache.get(s)
        if got is None:
            got = cache[s] = kept(s)
        return got

    ends = (_mac(np.conj(U @ reference(diagram, omega, U, i, b))),
            _mac(np.conj(U @ diagram.shapes[i + 1, :, b])))
    for pick in (ends[0], _chord(lo, hi, float(omega[i, b]), float(omega[i + 1, b]))):
        def resid(s: float, pick: Pick = pick) -> float:
            lam, uv = modes(s)
            return float(abs(lam[pick(lam, uv, s)].imag)) - k * abs(s)

        root = certified_root(resid, lo, hi, k)
        if root is None:
            continue
        lam, uv = modes(root)
        f = np.abs(lam.imag)
        j = pick(lam, uv, root)
        if all(abs(f[e(lam, uv, root)] - f[j]) <= 1e-9 * max(1.0, f[j]) for e in ends):
            return root, uv[:, j]
    return None


def _point(diagram: CampbellResult, U: np.ndarray, j: int) -> PathPoint:
    """Grid speed ``j`` of ``diagram`` as a point of a path (its branches in order; the
    weighted rows at unit norm, as the tracking's: a realisation's physical shapes have
    less than unit kinetic energy, the rest in its internal coordinates)."""
    vt = np.ascontiguousarray(diagram.shapes[j].T)  # branch order, each a row
    wt = vt @ U.T
    return float(diagram.speeds[j]), diagram.eigenvalues[j], vt, wt / np.linalg.norm(
        wt, axis=1, keepdims=True)


def unresolved_step(U: np.ndarray, diagram: CampbellResult, i: int) -> bool:
    """Whether the tracking looked for a finer path inside grid step ``i``
    (:func:`resolved_step`; ``U``: :func:`energy_factor`): the tracking's own test,
    :func:`~wheeliso.analysis.campbell_tracking.unsure`, on the match of the diagram's
    modes at the step's two ends (the tracking's modes there, in branch order: the same
    match)."""
    w = diagram.speeds
    ends = _point(diagram, U, i), _point(diagram, U, i + 1)
    return bool(unsure(match_macs(*ends), w[i + 1] - w[i], (w[-1] - w[0]) / RESOLUTION))


def resolved_step(solve: RowSolver, U: np.ndarray, diagram: CampbellResult,
                  i: int) -> CampbellResult | None:
    """The branches of ``diagram`` over the finer path the tracking follows inside grid
    step ``i`` (:func:`~wheeliso.analysis.campbell.campbell`: bisected where a match's MAC
    is below :data:`~wheeliso.analysis.campbell_tracking.MAC_CLEAR` or modes change order
    over a wide step or with a match below
    :data:`~wheeliso.analysis.campbell_tracking.MAC_SURE`), as a diagram from ``speeds[i]``
    to ``speeds[i + 1]`` (``solve``: the system's
    :func:`~wheeliso.analysis.modal.row_solver`; no types); ``None`` where the step is
    resolved or no finer path resolves it. A crossing's bracket on it is a step over
    which the branch keeps its shape, as on a fine grid."""
    n = diagram.n_branches
    ends = _point(diagram, U, i), _point(diagram, U, i + 1)
    path = finer_path(solve, n, *ends, (diagram.speeds[-1] - diagram.speeds[0]) / RESOLUTION)
    if len(path) == 2:
        return None
    order = path_orders(path)
    if not np.array_equal(order[-1], np.arange(n)):  # not the diagram's match
        return None
    lam = np.stack([q[1][o] for q, o in zip(path, order, strict=True)])
    shapes = np.stack([q[2][o].T for q, o in zip(path, order, strict=True)])
    return CampbellResult(speeds=np.array([q[0] for q in path]), eigenvalues=lam,
                          shapes=shapes, types=np.full(lam.shape, "", dtype=str),
                          labels=diagram.labels, system_name=diagram.system_name)


#: Equal steps a realisation's branch is continued over inside a grid step where Newton
#: from either end of it reaches another mode (:func:`pencil_root`).
CONTINUATION_STEPS = 16

#: A mode of a realisation at a speed: (eigenvalue, physical rows).
PencilMode = tuple[complex, np.ndarray]


def pencil_root(p: Pencil, U: np.ndarray, diagram: CampbellResult, omega: np.ndarray,
                i: int, b: int, k: float) -> tuple[float, np.ndarray] | None:
    """:func:`refine` on a realisation (``p``: its pencil, ``U``: the
    :func:`energy_factor` of its physical coordinates): the certified root of branch
    ``b``'s crossing with ``k |W|`` in grid interval ``i`` and the followed mode's
    displacements there (physical rows, unit kinetic energy of the full vector, of the
    eigenvalue in the upper half-plane: Newton may reach the conjugate, whose shape whirls
    the other way), or ``None``. The branch is followed by Newton from one end of the
    bracket (:func:`_root_between`: its eigenvalue and :func:`reference` at the start,
    or its mode at the other end); where neither is certified (one Newton reached another
    mode: a degenerate pair at rest, a step too coarse), over the branch continued by
    Newton in :data:`CONTINUATION_STEPS` steps from the start, when that reaches the
    branch's frequency at the other end: the first of those steps where it crosses."""
    lo, hi = float(diagram.speeds[i]), float(diagram.speeds[i + 1])
    start = complex(diagram.eigenvalues[i, b]), reference(diagram, omega, U, i, b)
    end = complex(diagram.eigenvalues[i + 1, b]), diagram.shapes[i + 1, :, b]
    got = _root_between(p, lo, hi, start, end, k)
    if got is not None:
        return got
    speeds = np.linspace(lo, hi, CONTINUATION_STEPS + 1)
    nodes = [start]
    for s in speeds[1:]:
        nodes.append(follow(p, float(s), *nodes[-1]))
    f = abs(end[0].imag)
    if abs(abs(nodes[-1][0].imag) - f) > 1e-9 * max(1.0, f):
        return None
    g = np.array([abs(q[0].imag) for q in nodes]) - k * np.abs(speeds)
    for j in np.flatnonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0):
        got = _root_between(p, float(speeds[j]), float(speeds[j + 1]), nodes[j],
                            nodes[j + 1], k)
        if got is not None:
            return got
    return None


def _root_between(p: Pencil, lo: float, hi: float, start: PencilMode, end: PencilMode,
                  k: float) -> tuple[float, np.ndarray] | None:
    """The certified root in ``[lo, hi]`` of the mode ``start`` at ``lo`` (``end`` at
    ``hi``) followed by Newton from ``start``, or where that fails from ``end``, kept
    where the mode followed from the other one has its frequency there; with its shape
    (:func:`pencil_root`)."""
    for (s0, x0), other in ((start, end), (end, start)):
        def resid(s: float, s0: complex = s0, x0: np.ndarray = x0) -> float:
            return abs(follow(p, s, s0, x0)[0].imag) - k * abs(s)

        root = certified_root(resid, lo, hi, k)
        if root is None:
            continue
        lam, x = follow(p, root, s0, x0)
        f = abs(lam.imag)
        if abs(abs(follow(p, root, *other)[0].imag) - f) > 1e-9 * max(1.0, f):
            continue
        if lam.imag < 0:
            lam, x = lam.conjugate(), x.conj()
        return root, x / np.sqrt(p.kinetic(np.array([lam]), x[:, None])[0])
    return None
