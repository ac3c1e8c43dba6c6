"""A structure (spacecraft bus, test fixture) as a modal model: :class:`ModalStructure`.

The structure's free (or clamped) modes are given at a few named nodes only: the interface
nodes, where wheels and isolators attach, and the output nodes, the payload's. Every
array is checked when the object is made (shapes, finiteness, physical ranges, size
bounds), and an error is one line naming the field, its value and what is allowed. A file
reader prefixes the file's name (:mod:`wheeliso.structure.modal_file`). docs/structure.md
describes the fields and their units.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import TypeVar

import numpy as np
from numpy.typing import NDArray

from wheeliso.errors import InputError, quoted
from wheeliso.user_text import check_text

FloatArray = NDArray[np.float64]

__all__ = ["DOF_NAMES", "MASS_NORMALISATION_TOL", "MAX_MODES", "MAX_NODES",
           "MAX_SHAPE_VALUES", "ModalStructure", "NODE_NAME"]

#: The six dofs of a node, in the order of :attr:`ModalStructure.shapes`' second axis.
DOF_NAMES = ("ux", "uy", "uz", "rx", "ry", "rz")
#: Most modes of a structure: a bus model reduced for micro-vibration keeps tens to
#: hundreds of modes below a few hundred hertz; the issue's benchmark goes to 2000.
MAX_MODES = 5000
#: Most nodes of a structure: the interface and payload nodes (tens), not the FE mesh.
MAX_NODES = 1000
#: Most values of ``shapes`` (nodes x 6 x modes): 96 MB of doubles.
MAX_SHAPE_VALUES = 12_000_000
#: How far each generalised mass may be from 1 (relative) for the shapes to count as
#: mass-normalised: a solver writes them in single precision (OP2: 7 digits), so 1e-4
#: leaves room for its round-off while a unit or scaling error (x 1000, x g) is refused.
MASS_NORMALISATION_TOL = 1e-4
#: A node name: a letter, digit or underscore, then up to 63 of those or ``. : + -``
#: (a Nastran grid id, ``payload_bench``); no spaces or commas, so a CSV cell holds it.
NODE_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.:+-]{0,63}")
_MAX_NAME = 200
_T = TypeVar("_T")


def _array(field: str, value: object, ndim: int) -> FloatArray:
    """``value`` as a read-only float64 array of ``ndim`` dimensions, finite."""
    try:
        a = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(f"ModalStructure {field} must be an array of numbers, "
                         f"got {quoted(value)}") from None
    if a.ndim != ndim:
        raise InputError(f"ModalStructure {field} must have {ndim} dimension(s), "
                         f"got shape {a.shape}")
    bad = np.argwhere(~np.isfinite(a))
    if bad.size:
        where = ",".join(str(int(i)) for i in bad[0])
        raise InputError(f"ModalStructure {field}[{where}] = {a[tuple(bad[0])]}; "
                         "must be finite")
    a.flags.writeable = False
    return a


def _names(field: str, value: object, *, at_least: int) -> tuple[str, ...]:
    """``value`` as a tuple of unique node names (:data:`NODE_NAME`)."""
    if isinstance(value, str) or not isinstance(value, tuple | list):
        raise InputError(f"ModalStructure {field} must be a tuple of names, "
                         f"got {quoted(value)}")
    if len(value) > MAX_NODES:
        raise InputError(f"ModalStructure {field} has {len(value)} names; at most "
                         f"{MAX_NODES} (MAX_NODES)")
    if len(value) < at_least:
        raise InputError(f"ModalStructure {field} is empty; at least one node is needed")
    seen: set[str] = set()
    for n in value:
        if not isinstance(n, str) or NODE_NAME.fullmatch(n) is None:
            raise InputError(f"ModalStructure {field}: {quoted(n)} is no node name "
                             "(1-64 of A-Z a-z 0-9 _ . : + -, not starting with . : + -)")
        if n in seen:
            raise InputError(f"ModalStructure {field}: {quoted(n)} is given twice; "
                             "names must be unique")
        seen.add(n)
    return tuple(value)


@dataclass(frozen=True, eq=False)
class ModalStructure:
    """A structure (spacecraft bus, test fixture) as a modal model, SI inside.

    Attributes
    ----------
    name : str
        A label (1-200 printable characters, one line, not starting like a spreadsheet
        formula: :func:`wheeliso.user_text.check_text`).
    frequencies_hz : ndarray, shape (N,)
        Natural frequencies [Hz], >= 0 and ascending; rigid-body modes at 0.
    damping_ratios : ndarray, shape (N,)
        Modal damping ratios, in [0, 1).
    node_names : tuple of str, length n_nodes
        Unique node names (:data:`NODE_NAME`).
    node_positions_m : ndarray, shape (n_nodes, 3)
        Node positions in the structure's frame [m].
    shapes : ndarray, shape (n_nodes, 6, N)
        Mass-normalised mode shapes (``shapes[:, :, k]^T M shapes[:, :, k] = 1`` over the
        whole model), dofs ux uy uz rx ry rz (:data:`DOF_NAMES`): with the modal
        coordinate in sqrt(kg) m, translations in 1/sqrt(kg) (m per sqrt(kg) m) and
        rotations in rad/(sqrt(kg) m).
    interface_nodes : tuple of str
        Where wheels and isolators attach: at least one, each in ``node_names``.
    output_nodes : tuple of str
        The payload nodes (may be empty), each in ``node_names``.
    generalised_masses : ndarray, shape (N,), optional
        The solver's generalised masses, as given: each must be 1 within
        :data:`MASS_NORMALISATION_TOL`, or the shapes are not mass-normalised.
    residual_flexibility : ndarray, shape (6 n_i, 6 n_i), optional
        The static flexibility of the modes not kept at the interface nodes (n_i of them,
        in the order of ``interface_nodes``, six dofs each) [m/N, rad/N, rad/(N m)];
        symmetric positive semi-definite.
    """

    name: str
    frequencies_hz: FloatArray
    damping_ratios: FloatArray
    node_names: tuple[str, ...]
    node_positions_m: FloatArray
    shapes: FloatArray
    interface_nodes: tuple[str, ...]
    output_nodes: tuple[str, ...]
    generalised_masses: FloatArray | None = None
    residual_flexibility: FloatArray | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str):
            raise InputError(f"ModalStructure name must be a string, got {quoted(self.name)}")
        check_text(self.name, "ModalStructure name", _MAX_NAME)  # the label rule
        f = self._set("frequencies_hz", _array("frequencies_hz", self.frequencies_hz, 1))
        n = f.shape[0]
        if not 1 <= n <= MAX_MODES:
            raise InputError(f"ModalStructure frequencies_hz has {n} modes; 1 to "
                             f"{MAX_MODES} (MAX_MODES) allowed")
        _check_frequencies(f)
        z = self._set("damping_ratios", _array("damping_ratios", self.damping_ratios, 1))
        _check_shape("damping_ratios", z, (n,))
        bad = np.flatnonzero((z < 0.0) | (z >= 1.0))
        if bad.size:
            i = int(bad[0])
            raise InputError(f"ModalStructure damping_ratios[{i}] = {z[i]}; must be in "
                             "[0, 1)")
        names = self._set("node_names", _names("node_names", self.node_names, at_least=1))
        nn = len(names)
        if nn * 6 * n > MAX_SHAPE_VALUES:
            raise InputError(f"ModalStructure shapes would hold {nn} x 6 x {n} values; at "
                             f"most {MAX_SHAPE_VALUES} (MAX_SHAPE_VALUES)")
        x = self._set("node_positions_m",
                      _array("node_positions_m", self.node_positions_m, 2))
        _check_shape("node_positions_m", x, (nn, 3))
        phi = self._set("shapes", _array("shapes", self.shapes, 3))
        _check_shape("shapes", phi, (nn, 6, n))
        known = set(names)
        for field, at_least in (("interface_nodes", 1), ("output_nodes", 0)):
            sub = self._set(field, _names(field, getattr(self, field), at_least=at_least))
            missing = [s for s in sub if s not in known]
            if missing:
                raise InputError(f"ModalStructure {field}: node {quoted(missing[0])} is "
                                 "not in node_names")
        if self.generalised_masses is not None:
            g = self._set("generalised_masses",
                          _array("generalised_masses", self.generalised_masses, 1))
            _check_shape("generalised_masses", g, (n,))
            off = np.abs(g - 1.0)
            if off.max() > MASS_NORMALISATION_TOL:
                i = int(np.argmax(off))
                raise InputError(
                    f"ModalStructure generalised_masses[{i}] = {g[i]}: the shapes are not "
                    f"mass-normalised (each must be 1 within {MASS_NORMALISATION_TOL}, "
                    "MASS_NORMALISATION_TOL); normalise the modes to unit modal mass")
        if self.residual_flexibility is not None:
            r = self._set("residual_flexibility",
                          _array("residual_flexibility", self.residual_flexibility, 2))
            _check_flexibility(r, 6 * len(self.interface_nodes))

    def _set(self, field: str, value: _T) -> _T:
        object.__setattr__(self, field, value)
        return value

    @property
    def n_modes(self) -> int:
        """Number of modes N."""
        return int(self.frequencies_hz.shape[0])

    @property
    def n_nodes(self) -> int:
        """Number of nodes."""
        return len(self.node_names)

    def node_index(self, name: str) -> int:
        """The row of node ``name`` in ``shapes`` and ``node_positions_m``."""
        try:
            return self.node_names.index(name)
        except ValueError:
            raise InputError(f"structure {quoted(self.name)} has no node {quoted(name)} "
                             f"(its nodes: {quoted(', '.join(self.node_names), 120)})"
                             ) from None

    def node_shape(self, name: str) -> FloatArray:
        """The mode shapes at node ``name``, shape (6, N) (:attr:`shapes`)."""
        return self.shapes[self.node_index(name)]


def _check_shape(field: str, a: FloatArray, shape: tuple[int, ...]) -> None:
    if a.shape != shape:
        raise InputError(f"ModalStructure {field} must have shape {shape}, got {a.shape}")


def _check_frequencies(f: FloatArray) -> None:
    neg = np.flatnonzero(f < 0.0)
    if neg.size:
        i = int(neg[0])
        raise InputError(f"ModalStructure frequencies_hz[{i}] = {f[i]}; must be >= 0 "
                         "(rigid-body modes at 0)")
    down = np.flatnonzero(np.diff(f) < 0.0)
    if down.size:
        i = int(down[0]) + 1
        raise InputError(f"ModalStructure frequencies_hz[{i}] = {f[i]} is below "
                         f"frequencies_hz[{i - 1}] = {f[i - 1]}; must be ascending")


def _check_flexibility(r: FloatArray, m: int) -> None:
    """``r`` is (m, m), symmetric and positive semi-definite (relative to its largest
    entry, to 1e-9: a flexibility computed in double precision)."""
    _check_shape("residual_flexibility", r, (m, m))
    scale = float(np.abs(r).max()) or 1.0
    asym = float(np.abs(r - r.T).max())
    if asym > 1e-9 * scale:
        raise InputError(f"ModalStructure residual_flexibility is not symmetric "
                         f"(|R - R^T| = {asym:.3g} of max |R| = {scale:.3g})")
    low = float(np.linalg.eigvalsh(0.5 * (r + r.T)).min())
    if low < -1e-9 * scale:
        raise InputError(f"ModalStructure residual_flexibility has eigenvalue {low:.3g}; "
                         "must be positive semi-definite")
