"""Global assembly, rigid links and clamps by constraint transformation.

The constrained coordinates ``q`` relate to all nodal dofs ``u`` by ``u = T q``: clamped
nodes contribute nothing, a slave node of a rigid body follows its master by the
small-rotation rigid-body kinematics ``u_s = u_m + theta_m x (x_s - x_m)``,
``theta_s = theta_m``, and every other node keeps its six dofs. Then
``K_q = T^T K T``, ``M_q = T^T M T`` and nodal loads map as ``f_q = T^T f``.

The beams are assembled on a cached sparsity pattern (:func:`assemble`); the other element
kinds of :mod:`wheeliso.fe.elements` (``mesh.discrete``) are summed onto them.
:func:`assemble_parts` also keeps apart what the Rayleigh damping acts on and the
elements' own viscous matrices, from which :mod:`wheeliso.fe.model` builds ``C``, and
each material's share of ``K`` (the elements with one :class:`~wheeliso.models.moduli.Modulus`
object, summed), from which it builds the spine's frequency-dependent stiffness terms.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Generic, TypeVar, cast

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from wheeliso.errors import InputError
from wheeliso.fe.elements import ElementKind
from wheeliso.fe.mesh import DOF_NAMES, FrameMesh
from wheeliso.models.moduli import Modulus
from wheeliso.models.sparse_linalg import SPDFactor, factorize_spd

FloatArray = NDArray[np.float64]
A = TypeVar("A")
B = TypeVar("B")

__all__ = [
    "element_matrices",
    "assemble",
    "MatrixParts",
    "assemble_parts",
    "ConstrainedFrame",
    "constrain",
    "check_constrained",
]


def element_matrices(mesh: FrameMesh) -> tuple[FloatArray, FloatArray]:
    """Global-axis beam stiffness and mass matrices, each of shape ``(ne, 12, 12)``."""
    mats = mesh.beams.matrices(mesh.nodes)
    if mats.M is None:  # pragma: no cover - the beams always give their mass
        raise RuntimeError("beam elements gave no mass matrix")
    return mats.K, mats.M


@dataclass(frozen=True, eq=False)
class _Pattern:
    """The sparsity of a mesh's global matrices, from its connectivity alone: the CSR
    structure, where each element entry lands in it, and the transpose's order."""

    indptr: NDArray[np.int32]
    indices: NDArray[np.int32]
    scatter: NDArray[np.intp]
    transpose: NDArray[np.intp]


@lru_cache(maxsize=16)
def _pattern(elements: bytes, n_nodes: int) -> _Pattern:
    """The assembly pattern of a connectivity (cached: designs that change only sections,
    lengths or materials share it, so the topology is built once).

    Built on the node pairs (the 6 x 6 blocks), not on the 144 entries of every element:
    the CSR rows are the blocks of their node in column order, each six columns wide, so
    every entry's place follows from its block's rank in the block pattern."""
    el = np.frombuffer(elements, dtype=np.int64).reshape(-1, 2)
    ne, nn = el.shape[0], n_nodes
    pairs = (el[:, :, None] * nn + el[:, None, :]).reshape(-1)  # (ne, 2, 2): (a|b, a|b)
    blocks, inverse = np.unique(pairs, return_inverse=True)
    bi, bj = blocks // nn, blocks % nn  # block row and column nodes, sorted by (bi, bj)
    per_row = np.bincount(bi, minlength=nn)
    first = np.zeros(nn + 1, dtype=np.int64)
    np.cumsum(per_row, out=first[1:])
    six = np.arange(6)
    # entry (i, j) of block b at row 6 I + i, 6 (b - first[I]) + j into that row
    base = 36 * first[bi] + 6 * (np.arange(blocks.size) - first[bi])
    pos = (base[:, None, None] + (6 * per_row[bi])[:, None, None] * six[:, None]
           + six[None, None, :])  # (nb, 6, 6)
    nnz = 36 * blocks.size
    indices = np.empty(nnz, dtype=np.int32)
    indices[pos.reshape(-1)] = np.broadcast_to(6 * bj[:, None, None] + six, pos.shape).ravel()
    # the element entries in the order of (ne, 12, 12): (a|b, i, a|b, j)
    b_el = inverse.reshape(ne, 2, 1, 2, 1)
    scatter = pos[b_el, six[None, None, :, None, None], six[None, None, None, None, :]]
    # every element block is square in its dofs, so the pattern is symmetric: the entry
    # (c, r) exists for each (r, c); block (J, I) of each block (I, J), its entry (j, i)
    bt = np.searchsorted(blocks, bj * nn + bi)
    transpose = np.empty(nnz, dtype=np.intp)
    transpose[pos.reshape(-1)] = pos[bt].transpose(0, 2, 1).reshape(-1)
    indptr = np.zeros(6 * nn + 1, dtype=np.int32)
    np.cumsum(np.repeat(6 * per_row, 6), out=indptr[1:])
    return _Pattern(indptr, indices, scatter.reshape(-1).astype(np.intp), transpose)


def _assemble_beams(mesh: FrameMesh) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """The beams' global stiffness and consistent mass (sparse, 6 nn square)."""
    ke, me = element_matrices(mesh)
    pat = _pattern(np.ascontiguousarray(mesh.elements, dtype=np.int64).tobytes(),
                   mesh.n_nodes)
    n = 6 * mesh.n_nodes
    out = []
    for e in (ke, me):
        summed = np.bincount(pat.scatter, weights=e.ravel(), minlength=pat.indices.size)
        # exact symmetry (the rotation leaves round-off of order 1e-16 relative)
        data = np.asarray((summed + summed[pat.transpose]) * 0.5, dtype=float)
        a = sp.csr_matrix((data, pat.indices.copy(), pat.indptr.copy()), shape=(n, n))
        a.eliminate_zeros()  # entries zero by the geometry (axis-aligned elements)
        out.append(a)
    return out[0], out[1]


def _sum_elements(elements: list[FloatArray], conn: list[NDArray[np.int64]],
                  n: int) -> sp.csr_matrix:
    """Sum ``(ne, 12, 12)`` blocks on their nodes' dofs into a sparse ``n x n`` matrix."""
    if not elements:
        return sp.csr_matrix((n, n))
    e = np.concatenate(elements)
    el = np.concatenate(conn)
    dofs = (6 * el[:, :, None] + np.arange(6)[None, None, :]).reshape(-1, 12)
    rows = np.repeat(dofs, 12, axis=1).ravel()
    cols = np.tile(dofs, (1, 12)).ravel()
    a = sp.coo_matrix((e.ravel(), (rows, cols)), shape=(n, n)).tocsr()
    a = (a + a.T) * 0.5
    a.eliminate_zeros()
    return sp.csr_matrix(a)


@dataclass(frozen=True, eq=False)
class MatrixParts(Generic[A]):
    """A mesh's matrices by what damps them, kept through every linear map the model
    applies (constraints, condensation, reactions) so ``C`` is built last.

    Attributes
    ----------
    K, M : matrix
        Stiffness and mass of every element.
    K_rayleigh, M_rayleigh : matrix
        The part the global Rayleigh damping acts on (the beams, and the elements with
        ``rayleigh`` true); the same objects as ``K``, ``M`` when that is every element,
        so a mesh of beams only gives ``C = aa M + bb K`` to the last bit.
    C : matrix or None
        The elements' own viscous damping (``None``: no element has any).
    moduli : tuple of (Modulus, matrix)
        Each material's share ``K_j`` of ``K`` at its reference modulus: the elements
        whose ``modulus`` is that one object, summed (first appearance first; empty for
        an elastic mesh). ``K`` holds them already.
    """

    K: A
    M: A
    K_rayleigh: A
    M_rayleigh: A
    C: A | None
    moduli: tuple[tuple[Modulus, A], ...] = ()

    def map(self, stiffness: Callable[[A], B], mass: Callable[[A], B] | None = None
            ) -> MatrixParts[B]:
        """Apply ``stiffness`` to ``K``, ``K_rayleigh``, ``C`` and each of ``moduli``,
        and ``mass`` (default the same) to ``M``, ``M_rayleigh``; a shared object is
        mapped once."""
        f_m = stiffness if mass is None else mass
        K, M = stiffness(self.K), f_m(self.M)
        KR = K if self.K_rayleigh is self.K else stiffness(self.K_rayleigh)
        MR = M if self.M_rayleigh is self.M else f_m(self.M_rayleigh)
        C = None if self.C is None else stiffness(self.C)
        moduli = tuple((mod, stiffness(Kj)) for mod, Kj in self.moduli)
        return MatrixParts(K, M, KR, MR, C, moduli)

    def damping(self, aa: float, bb: float) -> Any:
        """``aa M_rayleigh + bb K_rayleigh`` plus the elements' viscous ``C``."""
        MR, KR, C = cast(Any, self.M_rayleigh), cast(Any, self.K_rayleigh), cast(Any, self.C)
        out = aa * MR + bb * KR
        return out if C is None else out + C


def assemble_parts(mesh: FrameMesh) -> MatrixParts[sp.csr_matrix]:
    """Assemble every element kind of ``mesh`` (beams first, then ``mesh.discrete``)."""
    Kb, Mb = _assemble_beams(mesh)
    if not mesh.discrete:
        return MatrixParts(Kb, Mb, Kb, Mb, None)
    n = 6 * mesh.n_nodes
    blocks: dict[str, list[FloatArray]] = {"K": [], "M": [], "C": [], "KR": [], "MR": []}
    conns: dict[str, list[NDArray[np.int64]]] = {k: [] for k in blocks}

    def put(key: str, value: FloatArray | None, e: ElementKind) -> None:
        if value is not None:
            blocks[key].append(value)
            conns[key].append(e.connectivity)

    for e in mesh.discrete:
        mats = e.matrices(mesh.nodes)
        put("K", mats.K, e)
        put("M", mats.M, e)
        put("C", mats.C, e)
        if e.rayleigh:
            put("KR", mats.K, e)
            put("MR", mats.M, e)
    K, M = Kb + _sum_elements(blocks["K"], conns["K"], n), Mb + _sum_elements(
        blocks["M"], conns["M"], n)
    every = all(e.rayleigh for e in mesh.discrete)
    KR = K if every else Kb + _sum_elements(blocks["KR"], conns["KR"], n)
    MR = M if every else Mb + _sum_elements(blocks["MR"], conns["MR"], n)
    C = _sum_elements(blocks["C"], conns["C"], n) if blocks["C"] else None
    return MatrixParts(K, M, KR, MR, C, _material_shares(mesh, n))


def _material_shares(mesh: FrameMesh, n: int) -> tuple[tuple[Modulus, sp.csr_matrix], ...]:
    """The stiffness of the elements of each ``Modulus`` object, summed (the order of
    first appearance in ``mesh.discrete``)."""
    groups: dict[int, tuple[Modulus, list[FloatArray], list[NDArray[np.int64]]]] = {}
    for e in mesh.discrete:
        mod = getattr(e, "modulus", None)
        if mod is None:
            continue
        _, ks, cs = groups.setdefault(id(mod), (mod, [], []))
        ks.append(e.matrices(mesh.nodes).K)
        cs.append(e.connectivity)
    return tuple((mod, _sum_elements(ks, cs, n)) for mod, ks, cs in groups.values())


def assemble(mesh: FrameMesh) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """Unconstrained global stiffness ``K`` and mass ``M`` of every element (sparse,
    6 nn square): for a mesh of beams only, the beams' consistent matrices."""
    parts = assemble_parts(mesh)
    return parts.K, parts.M


def _skew(r: FloatArray) -> FloatArray:
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


@dataclass(frozen=True, eq=False)
class ConstrainedFrame:
    """Constraint transformation of a mesh.

    Attributes
    ----------
    T : scipy.sparse.csr_matrix, shape (6 nn, nq)
        ``u = T q``.
    dofs : tuple of str
        Names of the constrained coordinates ``q`` (``"n1_ux"`` ...).
    free_nodes : ndarray of int
        Nodes that keep their own six dofs, in the order of ``q``.
    clamped_dofs : ndarray of int
        Indices into ``u`` of the clamped dofs (for reactions).
    """

    T: sp.csr_matrix
    dofs: tuple[str, ...]
    free_nodes: NDArray[np.int64]
    clamped_dofs: NDArray[np.int64]

    def node_slice(self, node: int) -> slice:
        """Slice of ``q`` holding the six dofs of free node ``node``."""
        pos = int(np.flatnonzero(self.free_nodes == node)[0]) if np.any(
            self.free_nodes == node) else -1
        if pos < 0:
            raise InputError(f"node index {node} is not a free node (clamped or a slave)")
        return slice(6 * pos, 6 * pos + 6)


def constrain(mesh: FrameMesh) -> ConstrainedFrame:
    """Build the transformation ``u = T q`` for the mesh's rigid links and clamps."""
    nn = mesh.n_nodes
    master = np.arange(nn)
    for m, ss in mesh.rigid.items():
        master[list(ss)] = m
    clamped = np.zeros(nn, dtype=bool)
    clamped[list(mesh.clamped)] = True
    slave = master != np.arange(nn)
    free = np.flatnonzero(~slave & ~clamped).astype(np.int64)
    col = np.full(nn, -1, dtype=np.int64)
    col[free] = 6 * np.arange(free.size)
    kept = np.flatnonzero(~clamped)
    six = np.arange(6)
    # u_i = u_m(i) (identity blocks; m(i) = i for a free node), and for a slave
    # u_s = u_m + theta_m x r = u_m - [r]x theta_m, r = x_s - x_m
    rows = [(6 * kept[:, None] + six).ravel()]
    cols = [(col[master[kept]][:, None] + six).ravel()]
    vals = [np.ones(6 * kept.size)]
    s = np.flatnonzero(slave & ~clamped)
    r = mesh.nodes[s] - mesh.nodes[master[s]]
    for i, j, v in ((0, 4, r[:, 2]), (0, 5, -r[:, 1]), (1, 3, -r[:, 2]), (1, 5, r[:, 0]),
                    (2, 3, r[:, 1]), (2, 4, -r[:, 0])):
        rows.append(6 * s + i)
        cols.append(col[master[s]] + j)
        vals.append(v)
    v_all = np.concatenate(vals)
    keep = v_all != 0.0
    T = sp.csr_matrix((v_all[keep], (np.concatenate(rows)[keep], np.concatenate(cols)[keep])),
                      shape=(6 * nn, 6 * free.size))
    T.sort_indices()
    ids = mesh.node_ids
    labels = tuple(f"n{ids[i]}_{d}" for i in free.tolist() for d in DOF_NAMES)
    cdofs = np.array(sorted(6 * c + k for c in set(mesh.clamped) for k in range(6)),
                     dtype=np.int64)
    return ConstrainedFrame(T=T, dofs=labels, free_nodes=free, clamped_dofs=cdofs)


def check_constrained(K: FloatArray | sp.sparray, dofs: tuple[str, ...]) -> SPDFactor:
    """Factorise the constrained stiffness (sparse ``L D L^T``) and raise
    :class:`InputError` if it is not positive definite; returns the factor for solves.

    A zero or negative pivot means a mechanism: the structure (or part of it) is not
    held by the clamps, so statics and the effective stiffness are undefined
    (:func:`wheeliso.models.sparse_linalg.factorize_spd`: Jacobi scaling keeps the test
    independent of the spread of element stiffnesses, axial EA/L vs bending EI/L^3).
    """
    return factorize_spd(K, dofs)
