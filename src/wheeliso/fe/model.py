"""Wheel on an isolator: the finite element :class:`SecondOrderSystem`.

Zhou & Li (2012) Eqs. (24)-(25) without the piezo terms::

    M d'' + (Cs + Omega G1) d' + K d = Ds Fs(t),   Cs = aa M + bb K   (Rayleigh)

with ``Cs`` summed per element (:mod:`wheeliso.fe.elements`): Rayleigh on the beams' ``M``
and ``K`` (and the rigid wheel's mass), plus the own viscous matrices of the bushings and
struts; for a mesh of beams only that is ``aa M + bb K`` exactly. The share of ``K`` of
each viscoelastic material (bushings and struts with a ``modulus``) goes to the spine as a
:class:`~wheeliso.models.moduli.ModulusTerm` (``SecondOrderSystem.moduli``), mapped by the
same constraints and condensation as ``K``, with its share ``Cd_j`` of the reactions at O
(the material's elements on the clamps), so the transmitted load follows it too. Without
beam mass (``include_beam_mass=False``) every element is massless, the struts' end masses
too.

Node 1 (mesh index 0) is the wheel CoM, ``h_AF`` above A on the axis; the rigid wheel
(mass, three inertias) sits on it and the plate-edge nodes are rigid slaves of it (the
paper's rigid links A-D). The base nodes are clamped; the outputs are the force and moment
transmitted to the base, resolved at O (``h_AO`` below A), from the base-node reactions
as ``r x F`` (Eq. 8), including the inertial and damping parts of the reactions.

With ``free_base=True`` the base nodes are not clamped but rigid slaves of a base node at
O whose six dofs stay free, named :data:`~wheeliso.models.six_dof.FREE_BASE_DOF_NAMES`
and last: the isolated wheel :func:`wheeliso.structure.coupling.couple` attaches to a
structure (``M`` and ``K`` singular until then). The outputs are then the isolator's force
on that base, the same resultant of the elements' forces at the base nodes; holding the
base still gives the clamped model. Rayleigh's ``aa M`` damps absolute motion, so on a
free base it also damps the rigid motion of whatever the base is tied to: ``aa = 0``
keeps every damper relative. Condensed (no beam mass), it keeps node 1's and the base's
twelve dofs.

A wheel with a bearing (the two-body wheel) puts only its base (with the flywheel's polar
inertia on the spin-axis rotation) on node 1 and the flywheel on the bearing springs to
node 1 as five extra dofs (:func:`wheeliso.models.two_body.attach_flywheel`).
"""

from __future__ import annotations

import hashlib
import threading
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike, NDArray

from wheeliso.errors import InputError, check_finite, check_positive
from wheeliso.fe.assembly import (
    ConstrainedFrame,
    MatrixParts,
    assemble_parts,
    check_constrained,
    constrain,
)
from wheeliso.fe.mesh import FrameMesh
from wheeliso.models.fe_data import FEData, MeshData
from wheeliso.models.moduli import ModulusTerm
from wheeliso.models.outputs import OUTPUT_NAMES
from wheeliso.models.six_dof import FREE_BASE_DOF_NAMES
from wheeliso.models.system import SecondOrderSystem
from wheeliso.models.two_body import attach_flywheel, base_body

if TYPE_CHECKING:
    from wheeliso.fe.isolator import Isolator

FloatArray = NDArray[np.float64]

__all__ = ["WheelLike", "wheel_on_platform", "isolator_mesh", "INPUTS"]

#: Inputs: forces [N] and torques [N m] on the wheel CoM (node 1), global axes.
INPUTS = ("Fx", "Fy", "Fz", "Tx", "Ty", "Tz")


class WheelLike(Protocol):
    """What :func:`wheel_on_platform` needs of a wheel (duck-typed)."""

    @property
    def mass(self) -> float: ...  # total mass (flywheel + base) [kg]

    @property
    def inertia(self) -> ArrayLike: ...  # (Ix, Iy, Iz) of the assembly about its CoM

    @property
    def spin_inertia(self) -> float: ...  # Ifz of the spinning flywheel [kg m^2]


def _same(A: Any) -> Any:
    return A


def _symmetric(A: Any) -> Any:
    """``(A + A^T) / 2``, exactly symmetric (sparse stays sparse, dense dense)."""
    sym = 0.5 * (A + A.T)
    return sp.csr_array(sym) if sp.issparse(sym) else sym


def _wheel_properties(wheel: WheelLike) -> tuple[float, FloatArray, float]:
    try:
        mass, inertia, ifz = wheel.mass, wheel.inertia, wheel.spin_inertia
    except AttributeError as exc:
        raise InputError(
            f"wheel must have attributes mass, inertia (3,) and spin_inertia: {exc}"
        ) from None
    m = check_positive("wheel mass [kg]", mass)
    inertia_arr = np.asarray(inertia, dtype=float).reshape(-1)
    if inertia_arr.shape != (3,):
        raise InputError(f"wheel inertia must hold 3 values (Ix, Iy, Iz), got {inertia!r}")
    for ax, v in zip("xyz", inertia_arr, strict=True):
        check_positive(f"wheel inertia I{ax} [kg m^2]", v)
    return m, inertia_arr, check_positive("wheel spin_inertia [kg m^2]", ifz, allow_zero=True)


def _base_resultant_map(nodes: FloatArray, clamped: tuple[int, ...], h_AO: float) -> FloatArray:
    """6 x (6 nb) map from base-node forces/moments to the resultant about O (Eq. 8)."""
    r = nodes[sorted(clamped)] - np.array([0.0, 0.0, -h_AO])  # from O
    c = 6 * np.arange(len(clamped))
    P = np.zeros((6, 6 * len(clamped)))
    for i in range(3):
        P[i, c + i] = P[3 + i, c + 3 + i] = 1.0
    for i, j, v in ((3, 1, -r[:, 2]), (3, 2, r[:, 1]), (4, 0, r[:, 2]), (4, 2, -r[:, 0]),
                    (5, 0, -r[:, 1]), (5, 1, r[:, 0])):
        P[i, c + j] = v  # r x F
    return P


def _sparse(shape: tuple[int, int], rows: Any, cols: Any, values: Any) -> sp.csr_array:
    """The CSR matrix of the entries ``(rows, cols, values)`` (no two at one place), as
    ``sp.csr_array((values, (rows, cols)), shape)`` makes it (zeros stored), sorted."""
    rows, cols = np.asarray(rows, dtype=np.intp), np.asarray(cols, dtype=np.intp)
    order = np.lexsort((cols, rows))
    indptr = np.zeros(shape[0] + 1, dtype=np.int32)
    np.cumsum(np.bincount(rows, minlength=shape[0]), out=indptr[1:])
    return sp.csr_array((np.asarray(values, dtype=float)[order],
                         cols[order].astype(np.int32), indptr), shape=shape)


def _sparse_of(P: FloatArray) -> sp.csr_array:
    """``sp.csr_array(P)`` of a dense ``P`` (its nonzeros, row by row)."""
    rows, cols = np.nonzero(P)
    return _sparse(P.shape, rows, cols, P[rows, cols])


def wheel_on_platform(
    platform: Isolator,
    wheel: WheelLike,
    *,
    h_AF: float = 0.02,
    h_AO: float = 0.055,
    rayleigh: tuple[float, float] = (1e-4, 1e-4),
    include_beam_mass: bool = True,
    name: str | None = None, free_base: bool = False,
) -> SecondOrderSystem:
    """Finite element model of a rigid wheel on an isolator.

    Parameters
    ----------
    platform : Isolator
        Any :class:`~wheeliso.fe.isolator.Isolator`: the folded-beam template (geometry,
        section, material, layout, mesh density), a general platform, a platform given
        by its mesh (:mod:`wheeliso.fe.mesh_platform`, e.g. read from a Nastran deck).
    wheel : WheelLike
        ``mass`` [kg], ``inertia`` (Ix, Iy, Iz about the CoM) [kg m^2], ``spin_inertia``
        (Ifz of the flywheel) [kg m^2]; the wheel spins about +z. A
        :class:`~wheeliso.wheel.Wheel` with a ``bearing`` is the two-body wheel: five
        more dofs ``x_f .. beta_f`` (the flywheel), appended.
    h_AF : float
        Height of the wheel CoM (node 1) above A [m] (paper 0.02).
    h_AO : float
        Height of A above O, the centre of the mounting plane [m] (paper 0.055).
    rayleigh : (aa, bb)
        Rayleigh damping ``aa M + bb K`` [1/s, s] of the beams (paper 1e-4, 1e-4, 4.3);
        bushings and struts add their own viscous matrices (module docstring).
    include_beam_mass : bool
        With ``False`` the beams are massless; the internal dofs are then condensed
        statically (exactly) onto node 1's six dofs, giving the FE counterpart of the
        effective-stiffness model. The viscoelastic shares of ``K`` are condensed with
        the reference's static shapes: exact when the condensed dofs' stiffness follows
        one ratio (a mount's two halves), not when elastic and viscoelastic elements
        meet on them.
    free_base : bool
        ``True``: the base free at O, dofs ``base_x .. base_gamma`` last (module docstring).

    Returns
    -------
    SecondOrderSystem
        dofs ``"n<label>_<ux|uy|uz|rx|ry|rz>"`` (node 1 first: ``rotor_dofs`` = 0..5);
        inputs :data:`INPUTS`; outputs the force and moment transmitted to the base about
        O, in the order of :data:`wheeliso.models.outputs.TRANSMITTED_OUTPUTS`
        (``y = Cd q + Cv q' + Ca q''``); ``G1[alpha, beta] = +Ifz``,
        ``G1[beta, alpha] = -Ifz`` at node 1. ``fe``: the mesh (nodes [m], elements,
        tags, the wheel node, plate nodes and clamped nodes), the expansion (6 nn, n) to
        all nodal dofs ``u = expansion @ q`` (zero at the clamps), ``h_AF``, ``h_AO``, the
        platform and ``include_beam_mass``. ``M, C, K, G1`` and the expansion are
        ``scipy.sparse`` (CSR); the massless case is condensed to six dense dofs.

    Notes
    -----
    Static check of the sign convention: a force ``+Fx`` at the CoM gives
    ``Fx_out = +Fx`` and ``My_out = +(h_AF + h_AO) Fx``.
    """
    h_AF, h_AO, aa, bb = _checked_inputs(platform, h_AF, h_AO, rayleigh)
    bearing = getattr(wheel, "bearing", None)  # a two-body wheel: its base on node 1
    mass, inertia, ifz = _wheel_properties(
        wheel if bearing is None else base_body(wheel))  # type: ignore[arg-type]
    mesh = isolator_mesh(platform, h_AF)
    m = _assembled(mesh, h_AO, include_beam_mass, mass, inertia, ifz, free_base)
    if not include_beam_mass:
        m = _condensed(m)
    q, out = m.q, m.out
    C, Cv = q.damping(aa, bb), out.damping(aa, bb)  # Rayleigh + the elements' viscous
    fe = FEData(mesh=_mesh_data(mesh), expansion=m.expansion, h_AF=h_AF, h_AO=h_AO,
                platform=platform, include_beam_mass=include_beam_mass,
                viscous_pattern=_viscous_pattern(q.C))
    system = SecondOrderSystem.build(
        M=q.M, C=C, K=q.K, G1=m.G1, dofs=m.dofs, B=m.B, inputs=INPUTS, Cd=out.K, Cv=Cv,
        Ca=out.M, outputs=OUTPUT_NAMES, rotor_dofs=list(range(m.rotor.start, m.rotor.stop)),
        name=name or f"wheel on {platform.describe()} (FE, layout {platform.label!r})",
        fe=fe, moduli=[ModulusTerm(K=Kj, modulus=mod, Cd=Cdj) for (mod, Kj), (_, Cdj)
                       in zip(q.moduli, out.moduli, strict=True)],
    )
    return system if bearing is None else attach_flywheel(
        system, wheel, name=name or f"{system.name}, two-body wheel")  # type: ignore[arg-type]


#: Meshes :func:`isolator_mesh` keeps, the most recent, by (isolator, master height).
KEEP_MESHES = 4
_MESHES: dict[tuple[Any, float], FrameMesh] = {}
_LOCK = threading.Lock()


def isolator_mesh(platform: Isolator, master_height: float) -> FrameMesh:
    """``platform.mesh(master_height=...)``, built once for the model and what else reads
    the same mesh (a study's mass metric: :func:`wheeliso.study.metrics.mass_values`).
    An isolator that is not hashable (one holding arrays) is meshed every time."""
    key = (platform, float(master_height))
    try:
        with _LOCK:
            mesh = _MESHES.get(key)
    except (TypeError, ValueError):  # not hashable, or not comparable
        return platform.mesh(master_height=master_height)
    if mesh is None:
        mesh = platform.mesh(master_height=master_height)
        with _LOCK:  # threads of one process share the store
            while len(_MESHES) >= KEEP_MESHES:
                del _MESHES[next(iter(_MESHES))]  # the oldest
            _MESHES[key] = mesh
    return mesh


#: Constraint transformations :func:`_constrained` keeps, the most recent, by content.
KEEP_FRAMES = 4
_FRAMES: dict[bytes, ConstrainedFrame] = {}


def _constrained(mesh: FrameMesh) -> ConstrainedFrame:
    """``constrain(mesh)``, built once for every mesh of the same nodes, rigid links,
    clamps and labels, what it depends on (designs that vary sections or materials share
    it: at 32 elements per segment it is a third of the build). Keyed by a digest of that
    content; the frame is read only."""
    h = hashlib.blake2b(digest_size=16)
    h.update(np.ascontiguousarray(mesh.nodes, dtype=np.float64).tobytes())
    h.update(repr((mesh.nodes.shape, sorted((int(m), tuple(int(x) for x in ss))
                                            for m, ss in mesh.rigid.items()),
                   tuple(int(c) for c in mesh.clamped),
                   tuple(int(i) for i in mesh.node_ids))).encode())
    key = h.digest()
    with _LOCK:
        frame = _FRAMES.get(key)
    if frame is None:
        frame = constrain(mesh)
        with _LOCK:
            while len(_FRAMES) >= KEEP_FRAMES:
                del _FRAMES[next(iter(_FRAMES))]  # the oldest
            _FRAMES[key] = frame
    return frame


def _checked_inputs(platform: Isolator, h_AF: float, h_AO: float,
                    rayleigh: tuple[float, float]) -> tuple[float, float, float, float]:
    """``h_AF``, ``h_AO`` (O not above the isolator's lowest point) and Rayleigh's pair."""
    h_AF = check_finite("h_AF [m]", h_AF)
    h_AO = check_positive("h_AO [m]", h_AO)
    if not isinstance(rayleigh, tuple | list) or len(rayleigh) != 2:
        raise InputError(f"rayleigh must be a pair (aa, bb) of numbers >= 0, got {rayleigh!r}")
    aa = check_positive("rayleigh aa [1/s]", rayleigh[0], allow_zero=True)
    bb = check_positive("rayleigh bb [s]", rayleigh[1], allow_zero=True)
    z_low = float(platform.lowest_z())
    if z_low < -h_AO * (1.0 + 1e-12):  # O may lie in the plane of the lowest point
        raise InputError(
            f"h_AO [m] = {h_AO:g} puts the base plane above the lowest point of the "
            f"folds (z = {z_low:g} m below A); h_AO must be >= {-z_low:g}"
        )
    return h_AF, h_AO, aa, bb


@dataclass(frozen=True)
class _Model:
    """The constrained model's parts before ``C`` is built (fields of the spine)."""

    q: MatrixParts[Any]
    out: MatrixParts[Any]
    G1: Any
    B: np.ndarray
    expansion: Any
    dofs: tuple[str, ...]
    rotor: slice
    base: slice | None = None  # the free base's six dofs (None: clamped)


def _with_base_node(mesh: FrameMesh, h_AO: float) -> FrameMesh:
    """``mesh`` with a node at O (last) whose rigid slaves are the base nodes, unclamped."""
    nodes = np.vstack([mesh.nodes, [[0.0, 0.0, -h_AO]]])
    rigid = {**mesh.rigid, mesh.n_nodes: tuple(mesh.clamped)}
    return replace(mesh, nodes=nodes, rigid=rigid, clamped=(),
                   node_ids=(*mesh.node_ids, max(mesh.node_ids) + 1))


def _assembled(mesh: FrameMesh, h_AO: float, include_beam_mass: bool, mass: float,
               inertia: Any, ifz: float, free_base: bool = False) -> _Model:
    """The mesh assembled and constrained, the wheel on node 1, the reactions at O."""
    if not isinstance(free_base, bool):
        raise InputError(f"free_base must be True or False, got {free_base!r}")
    work = _with_base_node(mesh, h_AO) if free_base else mesh
    parts = assemble_parts(work)  # every element kind, split by what damps it
    if not include_beam_mass:
        parts = parts.map(_same, lambda A: A * 0.0)
    cf = _constrained(work)
    T = sp.csr_array(cf.T)
    q = parts.map(lambda A: _symmetric(T.T @ A @ T))  # sparse until the reduction
    n = q.K.shape[0]
    base, dofs = None, cf.dofs
    if free_base:  # the base held, a mechanism is the clamped model's
        base = slice(n - 6, n)
        check_constrained(q.K[:n - 6, :n - 6], cf.dofs[:n - 6])
        dofs = (*cf.dofs[:n - 6], *FREE_BASE_DOF_NAMES)
    else:
        check_constrained(q.K, cf.dofs)  # one-line error on a mechanism
    rotor = cf.node_slice(0)
    r = np.arange(rotor.start, rotor.stop)
    wheel_mass = _sparse((n, n), r, r, [mass, mass, mass, *inertia])
    q = q.map(_same, lambda A: A + wheel_mass)  # Rayleigh's aa acts on the wheel too
    # Zhou & Li (2012) Eq. (7): G[3,4] = Omega Ifz
    G1 = _sparse((n, n), [r[3], r[4]], [r[4], r[3]], [ifz, -ifz])
    B = np.zeros((n, 6))
    B[rotor, :] = np.eye(6)
    # Reactions of the clamps on the structure: r_b = K_bq q + C_bq q' + M_bq q'';
    # the base receives -r_b, resolved about O.
    P = _sparse_of(_base_resultant_map(mesh.nodes, mesh.clamped, h_AO))
    if not free_base:
        out = parts.map(lambda A: -(P @ (A[cf.clamped_dofs, :] @ T)).toarray())
        return _Model(q, out, G1, B, T, cf.dofs, rotor)
    at_base = np.array(sorted(6 * c + k for c in mesh.clamped for k in range(6)))
    out = parts.map(lambda A: -(P @ (A[at_base, :] @ T)).toarray())
    return _Model(q, out, G1, B, sp.csr_array(T[:6 * mesh.n_nodes]), dofs, rotor, base)


def _condensed(m: _Model) -> _Model:
    """Exact static condensation of the massless dofs onto node 1 (dense: 6 dofs; with a
    free base, node 1's and the base's 12)."""
    n = m.q.K.shape[0]
    keep = np.arange(m.rotor.start, m.rotor.stop)
    if m.base is not None:
        keep = np.r_[keep, np.arange(m.base.start, m.base.stop)]
    drop = np.setdiff1d(np.arange(n), keep)
    R = np.zeros((n, keep.size))
    R[keep, :] = np.eye(keep.size)
    Kc = sp.csc_array(m.q.K)
    R[drop, :] = -check_constrained(Kc[drop][:, drop], tuple(m.dofs[i] for i in drop)
                                    ).solve(Kc[drop][:, keep].toarray())
    q = m.q.map(lambda A: _symmetric(R.T @ (A @ R)), lambda A: R.T @ (A @ R))
    return _Model(q, m.out.map(lambda A: A @ R), R.T @ (m.G1 @ R), R.T @ m.B,
                  m.expansion @ R, tuple(m.dofs[i] for i in keep), slice(0, 6),
                  None if m.base is None else slice(6, 12))


def _viscous_pattern(C: Any) -> np.ndarray | None:
    """The non-zero columns of the elements' own viscous ``C`` (dense), or ``None``."""
    if C is None:
        return None
    Cs = sp.csc_array(C)
    used = np.flatnonzero(np.asarray(abs(Cs).sum(axis=0)).reshape(-1) > 0)
    return np.asarray(Cs[:, used].toarray(), dtype=float) if used.size else None


def _mesh_data(mesh: FrameMesh) -> MeshData:
    """The mesh's geometry and node sets: the rigid master (node index 0, the wheel CoM)
    and its slaves (the plate nodes), and the clamped base nodes."""
    (master, plate), = mesh.rigid.items()  # Isolator.mesh: one rigid body
    return MeshData(nodes=mesh.nodes, elements=mesh.elements, node_ids=mesh.node_ids,
                    wheel_node=master, plate_nodes=plate, clamp_nodes=mesh.clamped,
                    element_tags=dict(mesh.tags))
