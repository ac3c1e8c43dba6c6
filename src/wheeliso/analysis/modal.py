"""Complex modal analysis of a spinning system and the classification of its modes.

Modes are computed from the first-order form ``X' = A(W) X`` (``X = [q, q']``); each
mode keeps the eigenvalue ``lambda = s + i wd`` with ``wd > 0``, its damping ratio
``z = -s / |lambda|`` (Zhou & Li 2012, Eq. 29) and the displacement part of its
eigenvector. Stacks of speeds are solved in one batched call.

Mode types, read from the rotor point's six coordinates weighted by kinetic energy:

``forward`` / ``backward``
    radial (translation + tilt) motion whose orbit turns with / against the spin;
``radial``
    radial motion without a whirl sense (the system does not spin, or has no
    gyroscopic coupling);
``axial_translation`` / ``axial_rotation``
    translation along the spin axis / rotation about it (the paper's words, one
    vocabulary with the reports: :mod:`wheeliso.models.dof_words`; the old names
    ``axial`` and ``torsional`` are read as aliases, :data:`MODE_TYPE_ALIASES`);
``local``
    the rotor point hardly moves (less than :data:`LOCAL_SHARE` of the mode's
    kinetic energy is at the rotor), e.g. a platform beam mode.

The wheel's own modes (a system with a two-body wheel: ``wheel_map``, the flywheel
relative to its base, and the bearing's ``wheel_stiffness``; docs/wheel.md) are those
whose strain energy lies mostly (more than half) in the bearing; the bearing's share of
each direction types them ``wheel_axial`` (relative translation along the spin axis),
``wheel_rocking`` (relative tilt) or ``wheel_radial`` (relative radial translation), the
last two with ``_forward`` / ``_backward`` when their orbit, read from the relative
coordinates scaled by the bearing's stiffness, has a whirl sense (:data:`WHEEL_MODE_TYPES`).
The other modes are typed from the ``rotor_map`` (for a two-body wheel: the assembly's
CoM) as above.

A realisation of a viscoelastic system (:func:`wheeliso.models.realisation.realise`) has
internal coordinates (``internal_dofs``). Its modes are those of the physical coordinates'
nonlinear eigenproblem (:mod:`wheeliso.analysis.nonlinear_modes`), followed from the
modes at rest, so the material's own modes never appear; the shapes are the physical
rows and the types are read on the physical coordinates. A system with internal
coordinates of another form is solved in full, and a mode with more than
:data:`INTERNAL_SHARE` of its kinetic-plus-strain energy in them (the diagonal blocks of
``M`` and ``K``) is dropped like an overdamped one.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wheeliso.analysis.mode_filters import (
    INTERNAL_SHARE,
    RIGID_MODE_HZ,
    RIGID_STRAIN,
    internal_share,
    rigid_body,
)
from wheeliso.analysis.nonlinear_modes import pencil, physical_modes_stack, physical_view
from wheeliso.as_data import AsData
from wheeliso.models.dof_words import AXIAL_ROTATION, AXIAL_TRANSLATION
from wheeliso.models.modal_basis import oscillatory
from wheeliso.models.system import SecondOrderSystem
from wheeliso.units import spin_speeds

__all__ = ["ModalResult", "modal", "MODE_TYPES", "MODE_TYPE_NAMES", "MODE_TYPE_ALIASES",
           "mode_type", "mode_type_name", "LOCAL_SHARE", "WHIRL_THRESHOLD", "WHEEL_MODE_TYPES",
           "WHEEL_SHARE", "is_wheel_mode", "INTERNAL_SHARE", "internal_share", "mode_solver",
           "ModeSolver", "row_solver", "RowSolver", "state_line", "type_codes", "MODE_TYPE_ARRAY",
           "RIGID_MODE_HZ", "RIGID_STRAIN", "rigid_body"]

#: The wheel's own modes (two-body wheel): relative rocking and radial translation, each
#: with or without a whirl sense, and the relative axial translation.
WHEEL_MODE_TYPES = ("wheel_rocking_forward", "wheel_rocking_backward", "wheel_rocking",
                    "wheel_radial_forward", "wheel_radial_backward", "wheel_radial",
                    "wheel_axial")
MODE_TYPES = ("forward", "backward", "radial", "axial_translation", "axial_rotation", "local",
              *WHEEL_MODE_TYPES)
#: The names of wheeliso up to 0.1.0 for the two axial mode types, still accepted
#: wherever a mode type is read (:func:`mode_type`); results carry the new names.
MODE_TYPE_ALIASES: dict[str, str] = {"axial": "axial_translation",
                                     "torsional": "axial_rotation"}
#: Display name of each mode type in reports and figures (the paper's words): the one
#: place they are defined.
MODE_TYPE_NAMES: dict[str, str] = {
    "forward": "forward whirl", "backward": "backward whirl", "radial": "radial",
    "axial_translation": AXIAL_TRANSLATION, "axial_rotation": AXIAL_ROTATION,
    "local": "local", "wheel_rocking_forward": "wheel rocking, forward whirl",
    "wheel_rocking_backward": "wheel rocking, backward whirl", "wheel_rocking": "wheel rocking",
    "wheel_radial_forward": "wheel radial, forward whirl",
    "wheel_radial_backward": "wheel radial, backward whirl", "wheel_radial": "wheel radial",
    "wheel_axial": "wheel axial",
}
#: Below this share of kinetic energy at the rotor point a mode is "local".
LOCAL_SHARE = 0.02
#: A radial mode whose orbit is more than this circular (``|a+|^2 - |a-|^2`` over their sum)
#: gets a whirl sense; below it, the orbit is nearly a line and the mode is "radial".
WHIRL_THRESHOLD = 0.05

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


@dataclass(frozen=True, repr=False)
class ModalResult(AsData):
    """Modes of a system at one spin speed, sorted by damped natural frequency.

    Attributes
    ----------
    speed : float
        Spin speed [rad/s].
    eigenvalues : ndarray of complex, shape ``(n_modes,)``
        ``lambda = s + i wd`` [rad/s], ``wd >= 0``.
    shapes : ndarray of complex, shape ``(n_dofs, n_modes)``
        Displacement part of the eigenvectors, unit kinetic-energy norm.
    types : tuple of str
        Mode type per mode, one of :data:`MODE_TYPES`.
    dofs : tuple of str
        Names of the rows of ``shapes``.
    """

    _dims: ClassVar[Mapping[str, tuple[str, ...]]] = {
        "eigenvalues": ("mode",), "shapes": ("dof", "mode")}
    _units: ClassVar[Mapping[str, str]] = {"eigenvalues": "rad/s"}
    _coords: ClassVar[Mapping[str, str]] = {"dof": "dofs"}

    speed: float
    eigenvalues: ComplexArray
    shapes: ComplexArray
    types: tuple[str, ...]
    dofs: tuple[str, ...]

    @property
    def frequencies_hz(self) -> FloatArray:
        """Damped natural frequencies ``wd / 2 pi`` [Hz]."""
        return np.abs(self.eigenvalues.imag) / (2 * np.pi)

    @property
    def damping_ratios(self) -> FloatArray:
        """Damping ratios ``-s / |lambda|`` (Zhou & Li 2012, Eq. 29)."""
        return damping_ratio(self.eigenvalues)


def is_wheel_mode(mode_type: str) -> bool:
    """Whether ``mode_type`` is one of the wheel's own modes (:data:`WHEEL_MODE_TYPES`)."""
    return mode_type in WHEEL_MODE_TYPES


def mode_type(name: str) -> str:
    """The mode type ``name`` names: itself, or the new name of an old one
    (:data:`MODE_TYPE_ALIASES`: ``"torsional"`` -> ``"axial_rotation"``)."""
    return MODE_TYPE_ALIASES.get(name, name)


def mode_type_name(mode_type: str) -> str:
    """Display name of ``mode_type`` (:data:`MODE_TYPE_NAMES`; an old name of
    :data:`MODE_TYPE_ALIASES` too); a label that is no mode type (e.g. ``"overdamped
    when damped"``) is returned unchanged."""
    t = MODE_TYPE_ALIASES.get(mode_type, mode_type)
    return MODE_TYPE_NAMES.get(t, t)


def damping_ratio(eigenvalues: ArrayLike) -> FloatArray:
    """``z = -Re(lambda) / |lambda|`` for each eigenvalue (0 where ``lambda = 0``)."""
    lam = np.asarray(eigenvalues, dtype=complex)
    mag = np.abs(lam)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(mag > 0, -lam.real / np.where(mag > 0, mag, 1.0), 0.0)
    return out.astype(float)


def energy_factor(system: SecondOrderSystem) -> FloatArray:
    """Upper Cholesky factor ``U`` of ``M`` so that ``|U v|^2 = v^H M v``."""
    system = system.dense()
    return np.asarray(np.linalg.cholesky(system.M).T, dtype=float)


def modes_stack(
    system: SecondOrderSystem, speeds: ArrayLike
) -> tuple[ComplexArray, ComplexArray, NDArray[np.intp]]:
    """Eigenvalues ``(N, n)``, displacement eigenvectors ``(N, n_dofs, n)`` and the
    number of oscillatory modes ``(N,)`` per speed, ``n = n_dofs``.

    The oscillatory modes (upper half of each conjugate pair, damping ratio < 0.999, see
    :func:`~wheeliso.models.modal_basis.oscillatory`) come first, sorted by frequency; the
    remaining columns (overdamped, real eigenvalues) follow and are no vibration modes.
    Eigenvectors have unit kinetic-energy norm ``v^H M v = 1``. On a basis with residual
    vectors (the static correction, ``system.basis.n_modes``) only the ``n_modes`` lowest
    count: the residual vectors' Ritz frequencies lie above the kept modes and are no
    natural frequencies of the full model. On a realisation, the modes that live in its
    internal coordinates (:func:`internal_share` above :data:`INTERNAL_SHARE`) do not
    count either; a realisation of :func:`~wheeliso.models.realisation.realise`'s form is
    solved on its physical coordinates instead (the shapes are their rows, ``n`` the
    modes followed: :func:`~wheeliso.analysis.nonlinear_modes.physical_modes_stack`).
    :func:`mode_solver` gives the same with the speed-independent work done once.
    """
    return mode_solver(system)(speeds)


ModeSolver = Callable[[ArrayLike], tuple[ComplexArray, ComplexArray, NDArray[np.intp]]]
#: :func:`row_solver`'s function: eigenvalues ``(N, n)``, the displacement eigenvectors as
#: rows ``(N, n, n_dofs)``, the same times ``U^T`` (the energy factor, ``|U v| = 1``) and
#: the count of oscillatory modes ``(N,)``.
RowSolver = Callable[[ArrayLike], tuple[ComplexArray, ComplexArray, ComplexArray,
                                        NDArray[np.intp]]]


def mode_solver(system: SecondOrderSystem) -> ModeSolver:
    """:func:`modes_stack` of ``system`` as a function of the speeds, with what does not
    depend on them (``A(0)``, ``dA/dW``, the energy factor) computed once: for callers
    that solve one system at many speeds in turn (root refinement, batches)."""
    p = pencil(system) if system.internal_dofs else None
    if p is not None:
        return lambda speeds: physical_modes_stack(
            system, np.atleast_1d(np.asarray(speeds, dtype=float)), p)
    rows = row_solver(system)

    def solve(speeds: ArrayLike) -> tuple[ComplexArray, ComplexArray, NDArray[np.intp]]:
        lam, vt, _, count = rows(speeds)
        return lam, np.swapaxes(vt, 1, 2), count

    return solve


def state_line(dense: SecondOrderSystem) -> tuple[np.ndarray, np.ndarray]:
    """``(A0, dA)``: the first-order matrix of the dense system ``dense`` at a speed ``W``
    [rad/s] is ``A0 + W dA`` (``dA``: ``-M^-1 G1`` in its velocity block, zero elsewhere)."""
    A0 = dense.state_matrices(0.0)[0]
    dA = np.zeros_like(A0)
    dA[dense.n_dofs:, dense.n_dofs:] = -np.linalg.solve(dense.M, dense.G1)
    return A0, dA


def _eig_distinct(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``np.linalg.eig`` of the stack ``A``, each distinct matrix (by its bytes) solved once:
    the same doubles (without a speed term, ``dA = 0``, the stack repeats its matrices)."""
    first: dict[bytes, int] = {}
    rows = np.array([first.setdefault(a.tobytes(), i) for i, a in enumerate(A)], dtype=np.intp)
    reps, at = np.unique(rows, return_inverse=True)
    lam, vec = np.linalg.eig(A[reps])
    return lam[at], vec[at]


def row_solver(system: SecondOrderSystem) -> RowSolver:
    """:func:`mode_solver`'s modes of a system solved in full (no realisation of
    :func:`~wheeliso.models.realisation.realise`'s form), each mode's displacements a
    row, with their energy-weighted form ``v^T U^T`` (what tracking compares): the
    Campbell's one pass over the eigenvectors."""
    dense = system.dense()  # the dense first-order form (bounded: MAX_DENSE_DOFS)
    n = dense.n_dofs
    A0, dA = state_line(dense)
    UT = np.asarray(energy_factor(dense).T, dtype=complex)  # one complex product below
    modes = n if system.basis is None or system.basis.n_modes is None else (
        system.basis.n_modes)

    def solve(speeds: ArrayLike) -> tuple[ComplexArray, ComplexArray, ComplexArray,
                                          NDArray[np.intp]]:
        w = np.atleast_1d(np.asarray(speeds, dtype=float))
        A = np.multiply(w[:, None, None], dA[None])
        A += A0
        lam, vec = np.linalg.eig(A) if dA.any() else _eig_distinct(A)
        osc = oscillatory(lam) & ~rigid_body(system, lam, vec[:, :n, :])
        if system.internal_dofs:
            osc &= internal_share(system, lam, vec[:, :n, :]) <= INTERNAL_SHARE
        key = np.where(osc, lam.imag, np.inf)
        order = np.argsort(key, axis=1, kind="stable")[:, :n]
        rows = np.arange(w.size)[:, None]
        lam = np.asarray(lam[rows, order], dtype=complex)
        vt = np.asarray(np.swapaxes(vec, 1, 2)[rows, order, :n], dtype=complex)
        count = np.minimum(osc.sum(axis=1), modes)
        wt = (vt.reshape(-1, n) @ UT).reshape(vt.shape)  # one product for the stack
        re = wt.view(np.float64)
        norms = np.sqrt(np.einsum("ijk,ijk->ij", re, re))
        norms[norms == 0] = 1.0
        vt.view(np.float64)[...] /= norms[:, :, None]  # real division: as by a real
        wt.view(np.float64)[...] /= norms[:, :, None]
        return lam, vt, wt, count

    return solve


def classify(
    system: SecondOrderSystem, speeds: ArrayLike, shapes: ComplexArray
) -> NDArray[np.str_]:
    """Mode types ``(N, n_modes)`` for eigenvector stacks ``shapes`` (N, n_dofs, n_modes).

    Requires ``system.rotor_map``; without it every mode is labelled ``"local"``.
    """
    return np.asarray(MODE_TYPE_ARRAY[type_codes(system, speeds, shapes)])


#: :data:`MODE_TYPES` as an array: a stack of :func:`type_codes` indexes it.
MODE_TYPE_ARRAY = np.asarray(MODE_TYPES)
MODE_TYPE_ARRAY.setflags(write=False)
_CODE = {t: i for i, t in enumerate(MODE_TYPES)}


def type_codes(
    system: SecondOrderSystem, speeds: ArrayLike, shapes: ComplexArray
) -> NDArray[np.intp]:
    """:func:`classify` as indices into :data:`MODE_TYPES` ``(N, n_modes)``."""
    w = np.atleast_1d(np.asarray(speeds, dtype=float))
    n_speeds, _, n_modes = shapes.shape
    R = system.rotor_map
    if R is None:
        return np.full((n_speeds, n_modes), _CODE["local"], dtype=np.intp)
    system = system.dense()
    e, direction = _energies(system, R, w, shapes)
    radial = e[:, 0] + e[:, 1] + e[:, 3] + e[:, 4]
    axial, torsion = e[:, 2], e[:, 5]
    share = radial + axial + torsion
    out = np.full((n_speeds, n_modes), _CODE["radial"], dtype=np.intp)
    out[direction > WHIRL_THRESHOLD] = _CODE["forward"]
    out[direction < -WHIRL_THRESHOLD] = _CODE["backward"]
    out[(axial > radial) & (axial >= torsion)] = _CODE["axial_translation"]
    out[(torsion > radial) & (torsion > axial)] = _CODE["axial_rotation"]
    out[share < LOCAL_SHARE] = _CODE["local"]
    if system.wheel_map is not None:
        _wheel_types(system, w, shapes, out)
    return out


def _energies(system: SecondOrderSystem, R: FloatArray, w: FloatArray, shapes: ComplexArray,
              weights: FloatArray | None = None) -> tuple[FloatArray, FloatArray]:
    """Energies ``(N, rows, modes)`` of the coordinates ``R q`` and the signed whirl sense
    ``(N, modes)`` of their radial part (0 where nothing spins). ``weights``: per row
    (e.g. a stiffness, for strain energies); default the kinetic-energy weights."""
    rt = np.swapaxes(shapes, 1, 2)  # each mode a row: one product for the whole stack
    r = ((rt.reshape(-1, rt.shape[2]) @ R.T).reshape(*rt.shape[:2], R.shape[0])
         if rt.flags.c_contiguous else np.swapaxes(R @ shapes, 1, 2))  # (N, modes, rows)
    if weights is None:
        # kinetic-energy weights of the coordinates: 1 / diag(R M^-1 R^T)
        # (exactly the mass and inertias for a rigid rotor on massless supports)
        mob = np.einsum("ij,ji->i", R, np.linalg.solve(system.M, R.T))
        weights = 1.0 / np.where(mob > 0, mob, np.inf)
    e = np.abs(r)
    e *= e
    e *= weights  # energies (modal norm 1: kinetic), (N, modes, rows)
    radial = e[..., 0] + e[..., 1] + e[..., 3] + e[..., 4]
    # orbit sense: translation (x, y) and axis-tip (beta, -alpha) both turning about +z
    # in energy-scaled coordinates (sqrt(w) r), so anisotropic weights are honoured
    root = np.sqrt(weights)
    x, y, a, b = r[..., 0], r[..., 1], r[..., 3], r[..., 4]
    sense = (root[0] * root[1] * np.imag(x * np.conj(y))
             + root[3] * root[4] * np.imag(b * np.conj(-a)))
    sense = 2.0 * sense / np.where(radial > 0, radial, 1.0)  # in [-1, 1]
    spinning = (w != 0.0)[:, None] & bool(np.any(system.G1))
    return np.swapaxes(e, 1, 2), np.where(spinning, np.sign(w)[:, None] * sense, 0.0)


#: A mode is the wheel's own when more than this share of its strain energy is in the
#: bearing (two-body wheel).
WHEEL_SHARE = 0.5


def _wheel_types(system: SecondOrderSystem, w: FloatArray, shapes: ComplexArray,
                 out: NDArray[np.intp]) -> None:
    """Overwrite in ``out`` (type codes) the types of the modes that are the wheel's own:
    more than :data:`WHEEL_SHARE` of the strain energy ``Re(v^H K v)`` in the bearing."""
    assert system.wheel_map is not None and system.wheel_stiffness is not None
    e, direction = _energies(system, system.wheel_map, w, shapes, system.wheel_stiffness)
    total = np.sum(shapes.conj() * (np.asarray(system.K) @ shapes), axis=1).real
    trans, axial, tilt = e[:, 0] + e[:, 1], e[:, 2], e[:, 3] + e[:, 4]
    wheel = trans + axial + tilt > WHEEL_SHARE * np.where(total > 0, total, np.inf)
    # WHEEL_MODE_TYPES: rocking then radial, each forward, backward, without a sense
    kind = np.where(tilt >= trans, _CODE["wheel_rocking_forward"],
                    _CODE["wheel_radial_forward"])
    sense = np.where(direction > WHIRL_THRESHOLD, 0,
                     np.where(direction < -WHIRL_THRESHOLD, 1, 2))
    typed = np.where(axial > trans + tilt, _CODE["wheel_axial"], kind + sense)
    out[wheel] = typed[wheel]


def modal(system: SecondOrderSystem, speed: float | None = None, *,
          speed_rpm: float | None = None) -> ModalResult:
    """Complex modes of ``system`` at spin speed ``speed`` [rad/s], or ``speed_rpm``
    [rpm] (at most one of the two; neither: at rest).

    Only oscillatory modes are kept (see :func:`oscillatory`), sorted by frequency.

    Examples
    --------
    >>> from wheeliso import zhou_li_2012
    >>> from wheeliso.models import reduced_model
    >>> d = zhou_li_2012()
    >>> res = modal(reduced_model(d.wheel, d.support), 0.0)
    >>> [round(float(f), 2) for f in res.frequencies_hz]
    [7.49, 7.49, 9.37, 13.94, 16.16, 16.16]
    """
    speed = spin_speeds(speed, speed_rpm, where="modal", name="speed", default=0.0)
    lam, vec, count = modes_stack(system, [speed])
    if vec.shape[1] != system.n_dofs:  # a realisation: its physical coordinates
        system = physical_view(system)
    k = int(count[0])  # overdamped pairs are not vibration modes
    types = classify(system, [speed], vec[:, :, :k])[0]
    return ModalResult(
        speed=float(speed), eigenvalues=lam[0, :k], shapes=vec[0][:, :k],
        types=tuple(str(t) for t in types), dofs=system.dofs,
    )

