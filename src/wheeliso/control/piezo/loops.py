"""Collocated piezo sensor/actuator pairs on a second-order system (Zhou & Li 2012 Eqs. 19-24).

A :class:`FeedbackLoops` describes the pairs on the generalised coordinates ``q`` of a
:class:`~wheeliso.models.system.SecondOrderSystem`:

* sensor voltages ``V_s = S_v q'``  (current amplifier, Eq. 19; ``S_v`` is (n_s, n)),
* actuator loads ``F = B_a V_a``    (Eq. 22-24; ``B_a`` is (n, n_a)).

What drives ``V_a`` from ``V_s`` is a control law (:mod:`wheeliso.control.laws.law`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wheeliso.control.piezo.beam import PiezoBeamElement
from wheeliso.errors import InputError, check_finite
from wheeliso.models.system import SecondOrderSystem

FloatArray = NDArray[np.float64]

__all__ = ["FeedbackLoops", "loop_from_element", "gain_matrix", "with_rayleigh_damping"]

@dataclass(frozen=True, eq=False)
class FeedbackLoops:
    """Collocated sensor/actuator pairs on ``q``: ``V_s = S_v q'``, ``F = B_a V_a``.

    Pair ``i`` is sensor row ``S_v[i]`` and actuator column ``B_a[:, i]``, named
    ``names[i]`` (outputs ``"Vs_<name>"``, ``"Va_<name>"``).
    """

    S_v: FloatArray
    B_a: FloatArray
    names: tuple[str, ...]

    def __post_init__(self) -> None:
        S = np.atleast_2d(np.asarray(self.S_v, dtype=float))
        B = np.asarray(self.B_a, dtype=float)
        B = B.reshape(-1, 1) if B.ndim == 1 else B
        if S.shape[0] != B.shape[1] or S.shape[1] != B.shape[0]:
            raise InputError(
                f"S_v must be (k, n) and B_a (n, k) for k pairs, got {S.shape} and {B.shape}"
            )
        if len(self.names) != S.shape[0] or len(set(self.names)) != len(self.names):
            raise InputError(f"need {S.shape[0]} unique loop names, got {self.names}")
        if not (np.all(np.isfinite(S)) and np.all(np.isfinite(B))):
            raise InputError("S_v and B_a must be finite")
        object.__setattr__(self, "S_v", S)
        object.__setattr__(self, "B_a", B)
        object.__setattr__(self, "names", tuple(str(n) for n in self.names))

    @property
    def n_pairs(self) -> int:
        """Number of sensor/actuator pairs."""
        return int(self.S_v.shape[0])

    @property
    def n_dofs(self) -> int:
        """Size of ``q``."""
        return int(self.S_v.shape[1])

    def __add__(self, other: FeedbackLoops) -> FeedbackLoops:
        return FeedbackLoops(
            np.vstack([self.S_v, other.S_v]), np.hstack([self.B_a, other.B_a]),
            self.names + other.names,
        )


def loop_from_element(
    element: PiezoBeamElement,
    dof_map: ArrayLike,
    *,
    Rf: float,
    name: str,
    sensor: int | str = "sensor",
    actuator: int | str = "actuator",
) -> FeedbackLoops:
    """One pair from a piezo element whose in-plane dofs are ``d = dof_map @ q``.

    ``dof_map`` (4, n) maps the system's ``q`` to ``[w1, theta1, w2, theta2]`` of the
    element (selection, signs of :func:`~wheeliso.control.piezo.beam.frame_dofs` and
    the element's rotation to global axes all go in it).
    """
    L = np.asarray(dof_map, dtype=float)
    if L.ndim != 2 or L.shape[0] != 4:
        raise InputError(f"dof_map must have shape (4, n), got {L.shape}")
    s = element.sensor_row(sensor, Rf) @ L
    a = L.T @ element.actuator_column(actuator)
    return FeedbackLoops(s[None, :], a[:, None], (name,))


def gain_matrix(
    loops: FeedbackLoops,
    gain: float | ArrayLike,
    *,
    groups: str | Sequence[Sequence[int]] = "independent",
) -> FloatArray:
    """Feedback matrix ``H`` (n_pairs, n_pairs) of the law ``V_a = H V_s`` (Eq. 21).

    ``groups="independent"``: ``V_a,i = Gc_i V_s,i`` (``gain`` scalar or one per pair).
    ``groups="common"``: one loop, every actuator gets ``Gc`` times the sum of all sensor
    voltages. A list of index lists makes one common loop per group (``gain`` scalar or
    one per group). An (n_pairs, n_pairs) ``gain`` array is used as ``H`` itself.
    """
    k = loops.n_pairs
    g = np.asarray(gain, dtype=float)
    if g.ndim == 2:
        if g.shape != (k, k):
            raise InputError(f"gain matrix must be ({k}, {k}), got {g.shape}")
        return g.copy()
    if groups == "independent":
        groups_list = [[i] for i in range(k)]
    elif groups == "common":
        groups_list = [list(range(k))]
    elif isinstance(groups, str):
        raise InputError(f"groups must be 'independent', 'common' or index lists, got {groups!r}")
    else:
        groups_list = [list(map(int, grp)) for grp in groups]
    flat = [i for grp in groups_list for i in grp]
    if sorted(flat) != sorted(set(flat)) or any(not 0 <= i < k for i in flat):
        raise InputError(f"groups must be disjoint pair indices in 0..{k - 1}, got {groups}")
    gains = np.broadcast_to(g, (len(groups_list),)) if g.ndim == 0 else g
    if gains.shape != (len(groups_list),):
        raise InputError(
            f"gain must be a scalar or hold one value per loop ({len(groups_list)}), "
            f"got shape {g.shape}"
        )
    for i, gi in enumerate(gains):
        check_finite(f"gain[{i}]", gi)
    H = np.zeros((k, k))
    for grp, gi in zip(groups_list, gains, strict=True):
        H[np.ix_(grp, grp)] = gi
    return H


def with_rayleigh_damping(system: SecondOrderSystem, aa: float, bb: float) -> SecondOrderSystem:
    """A copy with ``C = aa M + bb K`` (Zhou & Li 2012 Eq. 24; the paper: aa = bb = 1e-4)."""
    a, b = check_finite("aa", aa), check_finite("bb", bb)
    return system.with_damping(a * system.M + b * system.K)
