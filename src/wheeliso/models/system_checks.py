"""The checks behind :meth:`wheeliso.models.system.SecondOrderSystem.build`: matrices of
the right shape and finite, names unique, the input and output maps with their
defaults, the symmetries, the rotor and two-body wheel maps."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wheeliso.errors import InputError
from wheeliso.models.sparse_linalg import Matrix, as_sparse

FloatArray = NDArray[np.float64]
#: Names of the five coordinates of a two-body wheel's flywheel relative to its base, at
#: the bearing centre, in the order of :attr:`SecondOrderSystem.wheel_map` (the spin
#: angle has none: it is tied to the base).
WHEEL_DOF_NAMES = ("x", "y", "z", "alpha", "beta")


def _as_matrix(name: str, value: ArrayLike, shape: tuple[int, int]) -> FloatArray:
    arr = np.asarray(value, dtype=float)
    if arr.shape != shape:
        raise InputError(f"{name} must have shape {shape}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} contains non-finite entries")
    return arr


def _as_sparse_matrix(name: str, value: ArrayLike | Matrix, shape: tuple[int, int]) -> Matrix:
    arr = as_sparse(value)
    if arr.shape != shape:
        raise InputError(f"{name} must have shape {shape}, got {arr.shape}")
    if not np.all(np.isfinite(arr.data)):
        raise InputError(f"{name} contains non-finite entries")
    return arr


def _abs_max(a: Matrix) -> float:
    """The largest ``|entry|`` of a dense or sparse ``a`` (0 for an empty one). A CSR or
    CSC matrix without duplicate entries reads its stored entries alone: the number
    scipy's ``abs(a).max()`` gives (the implicit zeros cannot raise a maximum of absolute
    values), without making ``abs(a)`` and its conversion to COO."""
    if not np.prod(a.shape):
        return 0.0
    if getattr(a, "format", None) in ("csr", "csc") and a.has_canonical_format:
        return float(np.abs(a.data).max()) if a.nnz else 0.0
    return float(abs(a).max())


def _names(name: str, values: Sequence[str], count: int) -> tuple[str, ...]:
    out = tuple(str(v) for v in values)
    if len(out) != count:
        raise InputError(f"{name} must hold {count} names, got {len(out)}")
    if len(set(out)) != len(out):
        raise InputError(f"{name} must be unique, got {out}")
    return out


def _index(kind: str, name: str, names: tuple[str, ...]) -> int:
    try:
        return names.index(name)
    except ValueError:
        raise InputError(f"unknown {kind} {name!r}; available: {', '.join(names)}") from None


def _input_map(B: ArrayLike | None, inputs: Sequence[str] | None,
               dof_names: tuple[str, ...]) -> tuple[FloatArray, tuple[str, ...]]:
    """``B`` and the input names of :meth:`SecondOrderSystem.build` (the identity, one
    input per dof named after it, when ``B`` is omitted)."""
    n = len(dof_names)
    if B is None:
        return np.eye(n), dof_names if inputs is None else _names("inputs", inputs, n)
    Bm = np.asarray(B, dtype=float)
    if Bm.ndim != 2 or Bm.shape[0] != n:
        raise InputError(f"B must have shape ({n}, m), got {Bm.shape}")
    if inputs is None:
        raise InputError("inputs (names) are required when B is given")
    return Bm, _names("inputs", inputs, Bm.shape[1])


def _output_maps(Cd: ArrayLike | None, Cv: ArrayLike | None, Ca: ArrayLike | None,
                 outputs: Sequence[str] | None, dof_names: tuple[str, ...],
                 ) -> tuple[FloatArray, FloatArray, FloatArray, tuple[str, ...]]:
    """``Cd, Cv, Ca`` and the output names of :meth:`SecondOrderSystem.build` (the
    displacements of all dofs when no output map is given)."""
    n = len(dof_names)
    if Cd is None and Cv is None and Ca is None:
        Cdm = np.eye(n)
        p = n
        out_names = dof_names if outputs is None else _names("outputs", outputs, n)
    else:
        given = next(np.asarray(a) for a in (Cd, Cv, Ca) if a is not None)
        p = given.shape[0]
        Cdm = _as_matrix("Cd", np.zeros((p, n)) if Cd is None else Cd, (p, n))
        if outputs is None:
            raise InputError("outputs (names) are required when an output map is given")
        out_names = _names("outputs", outputs, p)
    Cvm = _as_matrix("Cv", np.zeros((p, n)) if Cv is None else Cv, (p, n))
    Cam = _as_matrix("Ca", np.zeros((p, n)) if Ca is None else Ca, (p, n))
    return Cdm, Cvm, Cam, out_names


def _check_symmetry(Mm: Matrix, Km: Matrix, Gm: Matrix, symmetry_rtol: float) -> None:
    """``M`` and ``K`` symmetric, ``G1`` skew-symmetric, each to ``symmetry_rtol`` of its
    largest entry."""
    scale_m = max(_abs_max(Mm), 1e-300)
    scale_k = max(_abs_max(Km), 1e-300)
    if _abs_max(Mm - Mm.T) > symmetry_rtol * scale_m:
        raise InputError("M must be symmetric")
    if _abs_max(Km - Km.T) > symmetry_rtol * scale_k:
        raise InputError("K must be symmetric")
    scale_g = max(_abs_max(Gm), 1e-300)
    if _abs_max(Gm + Gm.T) > symmetry_rtol * scale_g:
        raise InputError("G1 must be skew-symmetric")


def _rotor_map(rotor_map: ArrayLike | None, rotor_dofs: Sequence[int] | None,
               n: int) -> FloatArray | None:
    """The rotor map (6, n), given or from six dof indices; None without either."""
    if rotor_map is not None:
        return _as_matrix("rotor_map", rotor_map, (6, n))
    if rotor_dofs is None:
        return None
    idx = [int(i) for i in rotor_dofs]
    if len(idx) != 6 or min(idx) < 0 or max(idx) >= n:
        raise InputError(
            f"rotor_dofs must be 6 indices in [0, {n - 1}], got {list(rotor_dofs)}"
        )
    Rm = np.zeros((6, n))
    Rm[np.arange(6), idx] = 1.0
    return Rm


def _wheel_maps(wheel_map: ArrayLike | None, wheel_stiffness: ArrayLike | None, n: int,
                ) -> tuple[FloatArray | None, FloatArray | None]:
    """A two-body wheel's map and stiffnesses (both or neither)."""
    Wm = None if wheel_map is None else _as_matrix(
        "wheel_map", wheel_map, (len(WHEEL_DOF_NAMES), n))
    if (wheel_map is None) != (wheel_stiffness is None):
        raise InputError("wheel_map and wheel_stiffness go together (a two-body wheel)")
    Wk = None
    if wheel_stiffness is not None:
        Wk = np.asarray(wheel_stiffness, dtype=float).reshape(-1)
        if Wk.shape != (len(WHEEL_DOF_NAMES),) or not np.all(np.isfinite(Wk)) or np.any(
                Wk <= 0):
            raise InputError(f"wheel_stiffness must be {len(WHEEL_DOF_NAMES)} finite "
                             f"values > 0, got {wheel_stiffness!r}")
    return Wm, Wk
