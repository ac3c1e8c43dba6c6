"""Decoupled elastic support at point S and its transfer matrices (Zhou & Li 2012, appendix).

Geometry on the spin axis (z up)::

    P1  wheel CoM (node 1)          h_AF above A
    A   centre of the upper plate   (the wheel's mounting interface)
    S   decoupled elastic support   h_AS below A
    O   centre of the mounting plane on the spacecraft, h_AO below A

so ``h1 = h_AS + h_AF`` (S below P1) and ``h2 = h_AO - h_AS`` (O below S).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from wheeliso.errors import InputError, check_finite, check_positive

__all__ = [
    "ElasticSupport",
    "displacement_transfer",
    "force_transfer",
    "STIFFNESS_NAMES",
]

#: Names and units of the six diagonal stiffness terms of Ks.
STIFFNESS_NAMES = (
    ("kx", "N/m"), ("ky", "N/m"), ("kz", "N/m"),
    ("ka", "N m/rad"), ("kb", "N m/rad"), ("kg", "N m/rad"),
)

FloatArray = NDArray[np.float64]


def displacement_transfer(h: float) -> FloatArray:
    """Small-angle displacement transfer from a point to one ``h`` below it.

    ``x_below = T x_point`` with ``T[0, 4] = -h`` and ``T[1, 3] = +h``: a rotation
    ``beta`` about y moves a point below the pivot by ``-h beta`` in x
    (Zhou & Li 2012 appendix, ``Tsx1`` with ``h = h1``).
    """
    t = np.eye(6)
    t[0, 4] = -h
    t[1, 3] = h
    return t


def force_transfer(h: float) -> FloatArray:
    """Force/moment transfer from a point to one ``h`` below it (moments as r x F).

    ``f_below = T f_point`` with ``T[3, 1] = -h`` and ``T[4, 0] = +h``
    (Zhou & Li 2012 appendix, ``Ts2`` with ``h = h2``). Its transpose maps
    generalised forces the other way: ``Ts1 = displacement_transfer(h1).T``.
    """
    t = np.eye(6)
    t[3, 1] = -h
    t[4, 0] = h
    return t


@dataclass(frozen=True)
class ElasticSupport:
    """Diagonal stiffness ``Ks`` and damping ``Cs`` at S, with the platform geometry.

    Parameters
    ----------
    stiffness : tuple of 6 float
        ``(kx, ky, kz, ka, kb, kg)`` [N/m, N/m, N/m, N m/rad, N m/rad, N m/rad], each > 0.
    damping : tuple of 6 float
        ``(csx, csy, csz, csa, csb, csg)`` [N s/m ..., N m s/rad], each >= 0. The paper
        gives none for its passive model; :meth:`proportional` builds the default.
    h_AS : float
        Distance from A down to the equivalent support point S [m] (may be negative
        if S lies above A).
    h_AF : float
        Height of the wheel CoM above A [m].
    h_AO : float
        Height of A above the mounting-plane centre O [m], > 0.
    """

    stiffness: tuple[float, float, float, float, float, float]
    damping: tuple[float, float, float, float, float, float]
    h_AS: float
    h_AF: float
    h_AO: float

    def __post_init__(self) -> None:
        if len(self.stiffness) != 6:
            raise InputError(f"stiffness must hold 6 values (kx..kg), got {self.stiffness!r}")
        if len(self.damping) != 6:
            raise InputError(f"damping must hold 6 values (csx..csg), got {self.damping!r}")
        k = tuple(
            check_positive(f"support stiffness {n} [{u}]", v)
            for (n, u), v in zip(STIFFNESS_NAMES, self.stiffness, strict=True)
        )
        c = tuple(
            check_positive(f"support damping c{n[1:]} [{u} s]", v, allow_zero=True)
            for (n, u), v in zip(STIFFNESS_NAMES, self.damping, strict=True)
        )
        object.__setattr__(self, "stiffness", k)
        object.__setattr__(self, "damping", c)
        object.__setattr__(self, "h_AS", check_finite("h_AS [m]", self.h_AS))
        object.__setattr__(self, "h_AF", check_finite("h_AF [m]", self.h_AF))
        object.__setattr__(self, "h_AO", check_positive("h_AO [m]", self.h_AO))

    @classmethod
    def proportional(
        cls,
        stiffness: tuple[float, float, float, float, float, float],
        *,
        h_AS: float,
        h_AF: float,
        h_AO: float,
        beta: float = 1e-4,
    ) -> ElasticSupport:
        """Support with stiffness-proportional damping ``Cs = beta Ks``.

        ``beta`` [s] defaults to 1e-4 s, the paper's Rayleigh stiffness coefficient
        ``bb`` of its FE model (section 4.3); each support mode then has a damping
        ratio ``beta * omega / 2`` (0.3 % at 10 Hz).
        """
        b = check_positive("damping beta [s]", beta, allow_zero=True)
        return cls(
            stiffness=stiffness,
            damping=tuple(b * float(k) for k in stiffness),  # type: ignore[arg-type]
            h_AS=h_AS, h_AF=h_AF, h_AO=h_AO,
        )

    @property
    def h1(self) -> float:
        """Distance from the wheel CoM P1 down to S: ``h_AS + h_AF`` [m]."""
        return self.h_AS + self.h_AF

    @property
    def h2(self) -> float:
        """Distance from S down to O: ``h_AO - h_AS`` [m]."""
        return self.h_AO - self.h_AS

    @property
    def Ks(self) -> FloatArray:
        """Diagonal stiffness matrix at S."""
        return np.diag(self.stiffness)

    @property
    def Cs(self) -> FloatArray:
        """Diagonal damping matrix at S."""
        return np.diag(self.damping)

    def with_geometry(
        self, *, h_AS: float | None = None, h_AF: float | None = None, h_AO: float | None = None
    ) -> ElasticSupport:
        """A copy with some of the heights replaced [m]."""
        return replace(
            self,
            h_AS=self.h_AS if h_AS is None else h_AS,
            h_AF=self.h_AF if h_AF is None else h_AF,
            h_AO=self.h_AO if h_AO is None else h_AO,
        )
