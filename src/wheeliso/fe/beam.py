"""3-D Euler-Bernoulli frame element (12 dof): local matrices and orientation.

Nodal dofs, in this order for each of the two nodes::

    [ux, uy, uz, rx, ry, rz]

Axial bar, Saint-Venant torsion and two cubic-Hermite bending planes, uncoupled in the
element's principal axes (Przemieniecki, *Theory of Matrix Structural Analysis*, 1968,
section 5.6; the same element as Zhou & Li 2012, section 4.2.2). Shear deformation is
neglected by default (Euler-Bernoulli). Optionally (``ElementProperties`` with shear
rigidities ``GAy``, ``GAz``) the stiffness takes the Timoshenko correction
``phi = 12 EI / (kappa G A L^2)`` per bending plane (Przemieniecki 1968, Eq. 5.116); the
mass stays the Euler-Bernoulli consistent mass. For the platform strips shear matters only
for bending across the 10 mm width of the short segments (L/b = 2 to 5), which the soft
fold mechanism barely uses; see ``docs/fe.md`` for its effect on Ks.

The consistent mass matrix includes the torsional rotary inertia ``rho Ip L / 3``
(``Ip = Iy + Iz``) but not the rotary inertia of the cross-sections in bending (also an
Euler-Bernoulli assumption).

All functions are vectorised over elements: arrays of shape ``(ne,)`` in,
``(ne, 12, 12)`` out.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wheeliso.errors import InputError
from wheeliso.fe.material import Material
from wheeliso.fe.section import RectangularSection

FloatArray = NDArray[np.float64]

__all__ = [
    "ElementProperties",
    "local_stiffness",
    "local_mass",
    "rotation_matrices",
    "global_matrices",
    "distinct_rows",
]

# Index sets of the two bending planes in the 12-dof local vector.
_XY = np.array([1, 5, 7, 11])  # v, rz  (deflection along local y, bending about z: Iz)
_XZ = np.array([2, 4, 8, 10])  # w, ry  (deflection along local z, bending about y: Iy)
# ry = -dw/dx, so the x-z plane matrices are the x-y ones with the rotation signs flipped.
_FLIP = np.array([1.0, -1.0, 1.0, -1.0])


@dataclass(frozen=True, eq=False)
class ElementProperties:
    """Per-element section and material properties (arrays of shape ``(ne,)``).

    Attributes
    ----------
    EA, EIy, EIz, GJ : ndarray
        Axial [N], bending about local y and z [N m^2] and torsional [N m^2] rigidities.
    rhoA, rhoIp : ndarray
        Mass per length [kg/m] and polar rotary inertia per length [kg m].
    GAy, GAz : ndarray or None
        Shear rigidities ``kappa G A`` [N] for shear along local y and z; ``None``:
        Euler-Bernoulli (no shear deformation).
    """

    EA: FloatArray
    EIy: FloatArray
    EIz: FloatArray
    GJ: FloatArray
    rhoA: FloatArray
    rhoIp: FloatArray
    GAy: FloatArray | None = None
    GAz: FloatArray | None = None

    @classmethod
    def uniform(
        cls,
        section: RectangularSection,
        material: Material,
        n_elements: int,
        *,
        shear_coefficient: float | None = None,
    ) -> ElementProperties:
        """The same section and material for ``n_elements`` elements.

        ``shear_coefficient`` ``kappa`` (5/6 for a rectangle) switches on the Timoshenko
        correction; ``None`` keeps Euler-Bernoulli.
        """
        one = np.ones(int(n_elements))
        shear = None if shear_coefficient is None else (
            one * float(shear_coefficient) * material.G * section.area)
        return cls(
            EA=one * material.E * section.area,
            EIy=one * material.E * section.Iy,
            EIz=one * material.E * section.Iz,
            GJ=one * material.G * section.J,
            rhoA=one * material.density * section.area,
            rhoIp=one * material.density * section.polar,
            GAy=shear,
            GAz=shear,
        )

    @property
    def n_elements(self) -> int:
        """Number of elements."""
        return int(self.EA.shape[0])

    def take(self, index: ArrayLike) -> ElementProperties:
        """Properties of a subset (or a repetition) of the elements."""
        idx = np.asarray(index, dtype=int)
        return ElementProperties(
            self.EA[idx], self.EIy[idx], self.EIz[idx], self.GJ[idx], self.rhoA[idx],
            self.rhoIp[idx],
            None if self.GAy is None else self.GAy[idx],
            None if self.GAz is None else self.GAz[idx],
        )


def _hermite_stiffness(
    EI: FloatArray, L: FloatArray, GA: FloatArray | None = None
) -> FloatArray:
    """Bending stiffness of the x-y plane, dofs (v1, rz1, v2, rz2), shape (ne, 4, 4).

    With shear rigidity ``GA`` the Timoshenko form with ``phi = 12 EI / (GA L^2)``.
    """
    phi = np.zeros_like(L) if GA is None else 12.0 * EI / (GA * L * L)
    k = np.empty((L.size, 4, 4))
    L2 = L * L
    z = 0 * L
    k[:, 0] = np.stack([12 + z, 6 * L, -12 + z, 6 * L], axis=1)
    k[:, 1] = np.stack([6 * L, (4 + phi) * L2, -6 * L, (2 - phi) * L2], axis=1)
    k[:, 2] = np.stack([-12 + z, -6 * L, 12 + z, -6 * L], axis=1)
    k[:, 3] = np.stack([6 * L, (2 - phi) * L2, -6 * L, (4 + phi) * L2], axis=1)
    return k * (EI / (L**3 * (1 + phi)))[:, None, None]


def _hermite_mass(rhoA: FloatArray, L: FloatArray) -> FloatArray:
    """Consistent bending mass of the x-y plane, dofs (v1, rz1, v2, rz2), shape (ne, 4, 4)."""
    m = np.empty((L.size, 4, 4))
    L2 = L * L
    z = 0 * L
    m[:, 0] = np.stack([156 + z, 22 * L, 54 + z, -13 * L], axis=1)
    m[:, 1] = np.stack([22 * L, 4 * L2, 13 * L, -3 * L2], axis=1)
    m[:, 2] = np.stack([54 + z, 13 * L, 156 + z, -22 * L], axis=1)
    m[:, 3] = np.stack([-13 * L, -3 * L2, -22 * L, 4 * L2], axis=1)
    return m * (rhoA * L / 420.0)[:, None, None]


def _put_pair(out: FloatArray, i: int, j: int, block: FloatArray) -> None:
    """Scatter a (ne, 2, 2) block onto dofs (i, j) of (ne, 12, 12)."""
    idx = np.array([i, j])
    out[:, idx[:, None], idx[None, :]] += block


def local_stiffness(props: ElementProperties, L: ArrayLike) -> FloatArray:
    """Local stiffness matrices ``k_e`` [N/m, N, N m], shape ``(ne, 12, 12)``.

    Axial ``EA/L``, torsion ``GJ/L`` and the two Hermite bending planes (Timoshenko
    corrected when ``props`` has shear rigidities).
    """
    Lv = np.asarray(L, dtype=float)
    k = np.zeros((Lv.size, 12, 12))
    bar = np.array([[1.0, -1.0], [-1.0, 1.0]])
    _put_pair(k, 0, 6, bar[None] * (props.EA / Lv)[:, None, None])
    _put_pair(k, 3, 9, bar[None] * (props.GJ / Lv)[:, None, None])
    # x-y plane: deflection along y (shear along y, GAy); x-z plane: along z (GAz)
    k[:, _XY[:, None], _XY[None, :]] += _hermite_stiffness(props.EIz, Lv, props.GAy)
    flip = np.outer(_FLIP, _FLIP)
    k[:, _XZ[:, None], _XZ[None, :]] += _hermite_stiffness(props.EIy, Lv, props.GAz) * flip
    return k


def local_mass(props: ElementProperties, L: ArrayLike) -> FloatArray:
    """Local consistent mass matrices ``m_e`` [kg, kg m, kg m^2], shape ``(ne, 12, 12)``.

    Axial and torsional parts are the linear-shape-function ``(L/6) [[2, 1], [1, 2]]``
    matrices (mass ``rho A`` and rotary inertia ``rho Ip`` per length); bending parts are
    the cubic Hermite consistent matrices ``rho A L / 420 [...]``.
    """
    Lv = np.asarray(L, dtype=float)
    m = np.zeros((Lv.size, 12, 12))
    bar = np.array([[2.0, 1.0], [1.0, 2.0]]) / 6.0
    _put_pair(m, 0, 6, bar[None] * (props.rhoA * Lv)[:, None, None])
    _put_pair(m, 3, 9, bar[None] * (props.rhoIp * Lv)[:, None, None])
    hm = _hermite_mass(props.rhoA, Lv)
    m[:, _XY[:, None], _XY[None, :]] += hm
    m[:, _XZ[:, None], _XZ[None, :]] += hm * np.outer(_FLIP, _FLIP)
    return m


def rotation_matrices(
    start: ArrayLike, end: ArrayLike, reference: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """Element lengths and direction-cosine matrices.

    Parameters
    ----------
    start, end : array_like, shape (ne, 3)
        Global coordinates of the element's first and second node [m].
    reference : array_like, shape (ne, 3)
        A vector, not parallel to the element, that fixes the local ``y`` axis (the
        section's width direction): local ``z = x cross ref``, ``y = z cross x``.

    Returns
    -------
    L : ndarray, shape (ne,)
        Lengths [m].
    R : ndarray, shape (ne, 3, 3)
        Rows are the local x, y, z unit vectors in global coordinates, so that
        ``u_local = R u_global``.
    """
    a = np.atleast_2d(np.asarray(start, dtype=float))
    b = np.atleast_2d(np.asarray(end, dtype=float))
    ref = np.atleast_2d(np.asarray(reference, dtype=float))
    d = b - a
    L = np.linalg.norm(d, axis=1)
    if np.any(L <= 0.0):
        bad = int(np.argmin(L))
        raise InputError(f"element {bad} has zero length; its nodes must be distinct")
    ex = d / L[:, None]
    ez = np.cross(ex, ref)
    nz = np.linalg.norm(ez, axis=1)
    ref_norm = np.linalg.norm(ref, axis=1)
    if np.any(nz <= 1e-9 * np.maximum(ref_norm, 1e-300)):
        bad = int(np.argmin(nz / np.maximum(ref_norm, 1e-300)))
        raise InputError(
            f"element {bad}: reference vector {ref[bad].tolist()} is zero or parallel to the "
            "element axis; it must fix the section's width direction"
        )
    ez = ez / nz[:, None]
    ey = np.cross(ez, ex)
    return L, np.stack([ex, ey, ez], axis=1)


def global_matrices(
    local: FloatArray, R: FloatArray
) -> FloatArray:
    """Rotate local 12x12 element matrices to global axes: ``T^T k T``, ``T = I4 (x) R``."""
    ne = R.shape[0]
    T = np.zeros((ne, 12, 12))
    for blk in range(4):
        s = slice(3 * blk, 3 * blk + 3)
        T[:, s, s] = R
    return np.swapaxes(T, 1, 2) @ local @ T  # batched matmul: ~100x the einsum's speed


def distinct_rows(*columns: ArrayLike) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """The first of each distinct row of ``columns`` side by side (rows equal to the bit,
    compared as bytes) and each row's distinct row: ``rows == rows[first][inverse]``."""
    rows = np.ascontiguousarray(np.column_stack(columns), dtype=np.float64)
    _, first, inverse = np.unique(rows.view(np.dtype((np.void, 8 * rows.shape[1]))),
                                  return_index=True, return_inverse=True)
    return np.asarray(first, dtype=np.intp), np.asarray(inverse, dtype=np.intp).reshape(-1)
