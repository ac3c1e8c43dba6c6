"""Element kinds of the FE mesh: the beam, the 6x6 bushing and the axial strut.

Every kind is an :class:`ElementKind`: it names its two-node connectivity and gives, in
global axes, the 12 x 12 stiffness, mass and viscous damping of each of its elements on
the dofs ``[ux uy uz rx ry rz]`` of its first, then its second node. ``rayleigh`` says
whether the global Rayleigh damping ``aa M + bb K`` acts on its mass and stiffness (the
beams: yes; a bushing or strut: no by default, its damping is its own viscous matrix).
:func:`wheeliso.fe.assembly.assemble_parts` sums them, and
:func:`wheeliso.fe.model.wheel_on_platform` builds ``C`` from them::

    C = aa M_R + bb K_R + sum of the elements' viscous matrices

``M_R``, ``K_R``: the mass (with the rigid wheel's) and stiffness of the elements with
``rayleigh`` true; for a mesh of beams only this is ``aa M + bb K`` exactly.

- :class:`Beams`: the mesh's Euler-Bernoulli / Timoshenko frame elements
  (:mod:`wheeliso.fe.beam`, held as arrays in :class:`~wheeliso.fe.mesh.FrameMesh`).
- :class:`Bushing`: a 6 x 6 spring-damper ``K_b`` (and ``C_b``) between two nodes, in a
  local frame ``F`` (columns = the local axes in global coordinates): ``Q K_b Q^T`` with
  ``Q = diag(F, F)``. The spring sits at a point ``p`` on the line from node a to node b
  (``position``, 0 at a, 1 at b, as Nastran CBUSH's ``S``); each node reaches it by a rigid
  arm, ``u_p = E_i u_i``, ``E_i = [[I, -[p - x_i]x], [0, I]]``, and the element matrix is
  ``B^T (Q K_b Q^T) B`` with ``B = [-E_a, E_b]``. For coincident nodes (the usual
  bushing) ``E = I`` and it is ``[[K, -K], [-K, K]]``; for nodes apart the arms keep the
  element in moment equilibrium (six rigid-body modes). Grounded: make node b a clamped
  node (:meth:`FrameMesh.with_nodes` with ``clamped=True``), so its force reaches the
  transmitted outputs as a clamp reaction.
- :class:`Strut`: axial stiffness ``k`` (and damping ``c``) along the unit vector ``n``
  from node a to node b: ``k n n^T`` blocks on the translations, nothing on the
  rotations; optional mass, lumped half at each end on the translations.

A bushing or a strut of a viscoelastic material (``modulus``, a
:class:`~wheeliso.models.moduli.Modulus`) has its stiffness given at the material's
reference modulus; the assembly sums the elements of one ``Modulus`` object into that
material's share ``K_j`` of ``K``, and the model hands it to the spine as a
:class:`~wheeliso.models.moduli.ModulusTerm`, so ``K(f) = K + sum_j (r_j(f) - 1) K_j``.
A kind without a ``modulus`` attribute (the beams, a point mass) is elastic.

Usage (four bushings from plate nodes to ground, assembled by ``wheel_on_platform`` as
any mesh element)::

    >>> import numpy as np
    >>> from wheeliso.fe.elements import Bushing
    >>> from wheeliso.fe.mesh import FrameMesh
    >>> mesh = FrameMesh.without_beams([[0, 0, 0], [0.05, 0, 0]], rigid={0: (1,)})
    >>> ground = mesh.n_nodes                     # index of the node added next
    >>> mesh = mesh.with_nodes([[0.05, 0, -0.01]], clamped=True)
    >>> K_b = np.diag([1e4, 1e4, 2e4, 5.0, 5.0, 8.0])   # N/m, N m/rad, local axes
    >>> mesh = mesh.with_elements(Bushing((1, ground), K_b, damping=1e-3 * K_b))
    >>> mesh.element_counts()
    {'beam': 0, 'bushing': 1, 'strut': 0, 'point_mass': 0}
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import ClassVar, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wheeliso.errors import InputError, check_positive, quoted
from wheeliso.fe.beam import (
    ElementProperties,
    distinct_rows,
    global_matrices,
    local_mass,
    local_stiffness,
    rotation_matrices,
)
from wheeliso.models.moduli import Modulus

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

__all__ = ["ElementMatrices", "ElementKind", "Beams", "Bushing", "Strut", "PointMass",
           "ELEMENT_KINDS"]


@dataclass(frozen=True, eq=False)
class ElementMatrices:
    """Global-axis matrices of a kind's elements, each ``(ne, 12, 12)`` or ``None``
    (nothing of that kind: massless, undamped)."""

    K: FloatArray
    M: FloatArray | None = None
    C: FloatArray | None = None


class ElementKind(Protocol):
    """What the assembly needs of an element kind (one or more two-node elements); a kind
    may also have ``modulus`` (a :class:`~wheeliso.models.moduli.Modulus` or ``None``),
    the material its stiffness follows."""

    kind: ClassVar[str]

    @property
    def rayleigh(self) -> bool: ...  # the global aa M + bb K acts on its M and K

    @property
    def connectivity(self) -> IntArray: ...  # (ne, 2) node indices, 0-based

    def matrices(self, nodes: FloatArray) -> ElementMatrices: ...  # nodes: (nn, 3) [m]

    def rotated(self, rotation: FloatArray) -> ElementKind: ...  # after a rigid rotation


@dataclass(frozen=True, eq=False)
class Beams:
    """The mesh's frame elements (:mod:`wheeliso.fe.beam`), damped by Rayleigh."""

    elements: IntArray
    reference: FloatArray
    props: ElementProperties
    kind: ClassVar[str] = "beam"
    rayleigh: bool = True

    @property
    def connectivity(self) -> IntArray:
        """Node indices of each beam, ``(ne, 2)``."""
        return self.elements

    def matrices(self, nodes: FloatArray) -> ElementMatrices:
        """Consistent stiffness and mass of every beam, rotated to global axes; made once
        per distinct beam (length, properties and rotation equal to the bit, as a segment's
        mostly are) and copied: each entry is its own beam's arithmetic all the same."""
        L, R = rotation_matrices(nodes[self.elements[:, 0]], nodes[self.elements[:, 1]],
                                 self.reference)
        p = self.props
        columns = [c for f in fields(p) if (c := getattr(p, f.name)) is not None]
        first, inverse = distinct_rows(L, *columns, R.reshape(-1, 9))
        pu, Lu, Ru = p.take(first), L[first], R[first]
        return ElementMatrices(K=global_matrices(local_stiffness(pu, Lu), Ru)[inverse],
                               M=global_matrices(local_mass(pu, Lu), Ru)[inverse])

    def rotated(self, rotation: FloatArray) -> Beams:
        """The beams after a rigid rotation (their reference vectors turn)."""
        return Beams(self.elements, self.reference @ np.asarray(rotation).T, self.props)


def _two_nodes(name: str, nodes: object) -> tuple[int, int]:
    try:
        a, b = (int(n) for n in nodes)  # type: ignore[attr-defined]
    except (TypeError, ValueError):
        raise InputError(f"{name} nodes must be two node indices, got {quoted(nodes)}"
                         ) from None
    if a < 0 or b < 0 or a == b:
        raise InputError(f"{name} nodes must be two different indices >= 0, got {(a, b)}")
    return a, b


def _matrix6(name: str, value: ArrayLike) -> FloatArray:
    """A finite, symmetric, positive semi-definite 6 x 6 matrix (symmetrised exactly)."""
    a = np.asarray(value, dtype=float)
    if a.shape != (6, 6) or not np.all(np.isfinite(a)):
        raise InputError(f"{name} must be a finite 6x6 matrix, got shape {a.shape}")
    scale = float(np.max(np.abs(a))) or 1.0
    if np.max(np.abs(a - a.T)) > 1e-12 * scale:
        raise InputError(f"{name} must be symmetric (|A - A^T| <= 1e-12 max|A|)")
    a = 0.5 * (a + a.T)
    low = float(np.linalg.eigvalsh(a)[0])
    if low < -1e-12 * scale:
        raise InputError(f"{name} must be positive semi-definite, its lowest eigenvalue is "
                         f"{low:.3g}")
    return a


def _frame(value: ArrayLike) -> FloatArray:
    F = np.asarray(value, dtype=float)
    if F.shape != (3, 3) or not np.all(np.isfinite(F)) or not np.allclose(
            F.T @ F, np.eye(3), atol=1e-12) or np.linalg.det(F) < 0:
        raise InputError("bushing frame must be a 3x3 rotation matrix (orthonormal "
                         "columns, the local axes in global coordinates, det +1)")
    return F


def _check_modulus(name: str, modulus: object) -> None:
    if modulus is not None and not isinstance(modulus, Modulus):
        raise InputError(f"{name} modulus must be a wheeliso.models.moduli.Modulus or None, "
                         f"got {type(modulus).__name__}")


def _skew(r: FloatArray) -> FloatArray:
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


@dataclass(frozen=True, eq=False)
class Bushing:
    """A 6 x 6 spring-damper between two nodes (module docstring for the matrices).

    Parameters
    ----------
    nodes : (int, int)
        Node indices a, b (0-based); b clamped grounds the bushing.
    stiffness : array_like, shape (6, 6)
        ``K_b`` in the local frame, dofs ``[ux uy uz rx ry rz]`` [N/m, N/rad, N m/rad].
    damping : array_like, shape (6, 6), optional
        Viscous ``C_b`` in the same frame [N s/m, N s/rad, N m s/rad].
    frame : array_like, shape (3, 3)
        Rotation whose columns are the local x, y, z axes in global coordinates.
    position : float
        Where the spring sits on the line from a (0) to b (1); no effect if they coincide.
    rayleigh : bool
        Let the global Rayleigh damping act on ``K_b`` too (default: ``C_b`` alone).
    modulus : Modulus, optional
        The material ``K_b`` follows: ``K_b`` is given at ``modulus.reference_pa`` and
        scales with ``modulus.ratio(f)`` (:mod:`wheeliso.models.moduli`); ``None``: elastic.
    """

    nodes: tuple[int, int]
    stiffness: FloatArray
    damping: FloatArray | None = None
    frame: FloatArray = field(default_factory=lambda: np.eye(3))
    position: float = 0.5
    rayleigh: bool = False
    modulus: Modulus | None = None
    kind: ClassVar[str] = "bushing"

    def __post_init__(self) -> None:
        object.__setattr__(self, "nodes", _two_nodes("bushing", self.nodes))
        object.__setattr__(self, "stiffness", _matrix6("bushing stiffness", self.stiffness))
        if self.damping is not None:
            object.__setattr__(self, "damping", _matrix6("bushing damping", self.damping))
        object.__setattr__(self, "frame", _frame(self.frame))
        s = check_positive("bushing position", self.position, allow_zero=True)
        if s > 1.0:
            raise InputError(f"bushing position must be in [0, 1] (0 at node a, 1 at b), "
                             f"got {s:g}")
        object.__setattr__(self, "position", s)
        _check_modulus("bushing", self.modulus)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Bushing):
            return NotImplemented
        a, b = self.damping, other.damping
        same_c = (a is None and b is None) or (
            a is not None and b is not None and np.array_equal(a, b))
        return (self.nodes == other.nodes and np.array_equal(self.stiffness, other.stiffness)
                and same_c and np.array_equal(self.frame, other.frame)
                and self.position == other.position and self.rayleigh == other.rayleigh
                and self.modulus is other.modulus)

    __hash__ = None  # type: ignore[assignment]  # arrays inside

    @property
    def connectivity(self) -> IntArray:
        """``[[a, b]]``."""
        return np.array([self.nodes], dtype=np.int64)

    def arms(self, nodes: FloatArray) -> FloatArray:
        """``B = [-E_a, E_b]`` (6 x 12): the spring's deformation from the nodal dofs."""
        xa, xb = nodes[self.nodes[0]], nodes[self.nodes[1]]
        p = xa + self.position * (xb - xa)
        B = np.zeros((6, 12))
        for sign, x, c in ((-1.0, xa, 0), (1.0, xb, 6)):
            E = np.eye(6)
            E[:3, 3:] = -_skew(p - x)  # u_p = u_i + theta_i x (p - x_i)
            B[:, c:c + 6] = sign * E
        return B

    def matrices(self, nodes: FloatArray) -> ElementMatrices:
        """``B^T Q K_b Q^T B`` and ``B^T Q C_b Q^T B``; no mass."""
        Q = np.zeros((6, 6))
        Q[:3, :3] = Q[3:, 3:] = self.frame
        B = self.arms(nodes)

        def element(local: FloatArray) -> FloatArray:
            e = B.T @ (Q @ local @ Q.T) @ B
            return np.asarray(0.5 * (e + e.T))[None]

        C = None if self.damping is None else element(self.damping)
        return ElementMatrices(K=element(self.stiffness), C=C)

    def rotated(self, rotation: FloatArray) -> Bushing:
        """The bushing after a rigid rotation of the mesh: its frame turns with it."""
        return Bushing(self.nodes, self.stiffness, self.damping,
                       np.asarray(rotation) @ self.frame, self.position, self.rayleigh,
                       self.modulus)


@dataclass(frozen=True)
class Strut:
    """A two-node axial spring-damper, optionally with mass lumped at its ends.

    Parameters
    ----------
    nodes : (int, int)
        Node indices a, b (0-based), at distinct points.
    stiffness : float
        Axial stiffness ``k`` [N/m] along the line from a to b.
    damping : float
        Axial viscous damping ``c`` [N s/m].
    mass : float
        Mass of the strut [kg], half lumped on each end's translations.
    rayleigh : bool
        Let the global Rayleigh damping act on its stiffness and mass too.
    modulus : Modulus, optional
        The material (or stiffness model, in N/m) ``k`` follows: ``k`` is given at
        ``modulus.reference_pa`` and scales with ``modulus.ratio(f)``; ``None``: elastic.
    """

    nodes: tuple[int, int]
    stiffness: float
    damping: float = 0.0
    mass: float = 0.0
    rayleigh: bool = False
    modulus: Modulus | None = None
    kind: ClassVar[str] = "strut"

    def __post_init__(self) -> None:
        object.__setattr__(self, "nodes", _two_nodes("strut", self.nodes))
        object.__setattr__(self, "stiffness", check_positive(
            "strut stiffness [N/m]", self.stiffness, allow_zero=True))
        object.__setattr__(self, "damping", check_positive(
            "strut damping [N s/m]", self.damping, allow_zero=True))
        if not self.stiffness > 0.0 and not (self.damping > 0.0 and self.modulus is None):
            raise InputError("strut stiffness [N/m] must be > 0, or 0 for a dashpot alone "
                             f"(damping > 0, no modulus), got {self.stiffness!r}")
        object.__setattr__(self, "mass",
                           check_positive("strut mass [kg]", self.mass, allow_zero=True))
        _check_modulus("strut", self.modulus)

    @property
    def connectivity(self) -> IntArray:
        """``[[a, b]]``."""
        return np.array([self.nodes], dtype=np.int64)

    def axis(self, nodes: FloatArray) -> FloatArray:
        """Unit vector ``n`` from node a to node b."""
        d = nodes[self.nodes[1]] - nodes[self.nodes[0]]
        length = float(np.linalg.norm(d))
        if not length > 0.0:
            raise InputError(f"strut between nodes {self.nodes} has zero length; its nodes "
                             "must be at distinct points")
        return np.asarray(d / length)

    def matrices(self, nodes: FloatArray) -> ElementMatrices:
        """``k n n^T`` (and ``c n n^T``) blocks on the translations; lumped end masses."""
        n = self.axis(nodes)
        nn = np.outer(n, n)

        def element(value: float) -> FloatArray:
            e = np.zeros((12, 12))
            for i, j, sign in ((0, 0, 1.0), (0, 6, -1.0), (6, 0, -1.0), (6, 6, 1.0)):
                e[i:i + 3, j:j + 3] = sign * value * nn
            return e[None]

        M = None
        if self.mass > 0.0:
            M = np.zeros((1, 12, 12))
            t = np.array([0, 1, 2, 6, 7, 8])
            M[0, t, t] = 0.5 * self.mass
        C = element(self.damping) if self.damping > 0.0 else None
        return ElementMatrices(K=element(self.stiffness), M=M, C=C)

    def rotated(self, rotation: FloatArray) -> Strut:
        """The strut after a rigid rotation (its axis follows the nodes)."""
        return self


@dataclass(frozen=True, eq=False)
class PointMass:
    """A rigid point mass on node a: ``mass`` [kg] on its translations and one rotary
    inertia ``rotary_inertia`` [kg m^2] about every axis (so it turns with the mesh
    unchanged). It has no stiffness; node b is any other node and carries nothing (the
    two-node form of the assembly): the mass of a mount or a joint between two springs.
    """

    nodes: tuple[int, int]
    mass: float
    rotary_inertia: float = 0.0
    rayleigh: bool = False
    kind: ClassVar[str] = "point_mass"

    def __post_init__(self) -> None:
        object.__setattr__(self, "nodes", _two_nodes("point mass", self.nodes))
        object.__setattr__(self, "mass", check_positive("point mass [kg]", self.mass))
        object.__setattr__(self, "rotary_inertia", check_positive(
            "point mass rotary inertia [kg m^2]", self.rotary_inertia, allow_zero=True))

    @property
    def connectivity(self) -> IntArray:
        """``[[a, b]]``."""
        return np.array([self.nodes], dtype=np.int64)

    def matrices(self, nodes: FloatArray) -> ElementMatrices:
        """No stiffness; ``diag(m, m, m, J, J, J)`` on node a's dofs."""
        M = np.zeros((1, 12, 12))
        M[0, :6, :6] = np.diag([self.mass] * 3 + [self.rotary_inertia] * 3)
        return ElementMatrices(K=np.zeros((1, 12, 12)), M=M)

    def rotated(self, rotation: FloatArray) -> PointMass:
        """The same point mass (its inertia is the same about every axis)."""
        return self


#: The element kinds by name (the registry a design file or a summary names them by).
ELEMENT_KINDS: Mapping[str, type] = {"beam": Beams, "bushing": Bushing, "strut": Strut,
                                     "point_mass": PointMass}
