"""The ``Disturbance`` seam: what a spinning wheel puts into the spine, as harmonics.

A disturbance answers one question: at the spin speeds ``W`` (signed, rad/s), which
harmonics does the wheel excite, and with which force and moment phasors at which named
inputs of the spine (``Fx, Fy, Fz`` [N] and ``Tx, Ty, Tz`` [N m] at the wheel CoM, body
axes, z = spin axis)?

Sign and phase convention
-------------------------
A :class:`Harmonic` of order ``h`` with phasor ``F`` at an input contributes::

    u(t) = Re(F e^{i h W t})

so its excitation frequency is ``h W`` [rad/s] and ``angle(F)`` is the phase at
``t = 0``. ``h`` may be fractional (e.g. bearing cage orders) or negative. For the
planar pair ``(Fx, Fy)`` (and likewise ``(Tx, Ty)``), ``Fx + i Fy = a+ e^{i h W t} +
a- e^{-i h W t}`` with ``a+ = (Fx + i Fy) / 2`` and ``a- = conj(Fx - i Fy) / 2``: the
``a+`` part turns *with the spin* when ``h > 0`` and *against it* when ``h < 0``; the
``a-`` part the other way. The imbalance (Zhou & Li 2012, Eq. 5) is ``h = 1``,
``F = (Us W^2, -i Us W^2)``: purely ``a+``, turning with the spin for either sign of
``W``. Since ``Re(F e^{-i w t}) = Re(conj(F) e^{i w t})``, the harmonics ``h`` and
``-h`` share one physical frequency; the response combines them (see
:func:`wheeliso.analysis.response.disturbance_response`).

How to add a disturbance
------------------------
Write a small frozen dataclass with a ``name``, a ``description`` and
``harmonics(wheel, speeds)`` returning a tuple of :class:`Harmonic` (one per order, the
same orders at every speed, phasors of shape ``(len(speeds),)``). That is all: the
response, the critical-speed flags and the pipeline take any :class:`Disturbance`.

A load that also depends on the angular acceleration ``dW/dt`` (a run-up) adds
``acceleration_harmonics(wheel, speeds)`` (:class:`AcceleratingDisturbance`).

- a user's own disturbance (a script, a test): touches **no** wheeliso source file;
- a new built-in one: its own module in ``wheeliso/disturbance/`` plus one line in
  ``wheeliso/disturbance/__init__.py`` (two files at most); a design file reading it
  would add its parser in ``io/designfile/config.py``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wheeliso.errors import InputError
from wheeliso.wheel import Wheel

__all__ = ["INPUT_NAMES", "AcceleratingDisturbance", "Disturbance", "Harmonic",
           "check_disturbances", "harmonic_orders"]

ComplexArray = NDArray[np.complex128]
FloatArray = NDArray[np.float64]

#: Names of the six disturbance inputs at the wheel CoM, in the order of f1 (Eq. 5).
INPUT_NAMES = ("Fx", "Fy", "Fz", "Tx", "Ty", "Tz")

#: A rotating or axial component counts as exciting when it exceeds this fraction of the
#: harmonic's largest phasor of the same kind (forces or moments): it separates a true
#: zero from the round-off of ``Fx - i Fy`` for a purely co-rotating load.
EXCITATION_RTOL = 1e-9


@dataclass(frozen=True)
class Harmonic:
    """One harmonic of a disturbance over a speed grid.

    Attributes
    ----------
    order : float
        ``h``: the excitation frequency is ``h W`` [rad/s]; finite and non-zero (a
        steady load is no vibration). See the module docstring for signs.
    phasors : dict of str to ndarray of complex, each shape (N,)
        ``F`` per named input of the spine (``"Fx"`` [N], ``"Tx"`` [N m], ...), one value
        per spin speed; inputs not named are zero.
    """

    order: float
    phasors: Mapping[str, ComplexArray] = field(default_factory=dict)

    def __post_init__(self) -> None:
        h = float(self.order)
        if not np.isfinite(h) or h == 0.0:
            raise InputError(f"harmonic order must be finite and non-zero, got {self.order!r}")
        arrays = {str(k): np.atleast_1d(np.asarray(v, dtype=complex))
                  for k, v in self.phasors.items()}
        sizes = {a.shape for a in arrays.values()}
        if len(sizes) > 1 or any(len(s) != 1 for s in sizes):
            raise InputError(f"harmonic phasors must be 1-D arrays of one length (one value "
                             f"per speed), got shapes {sorted(sizes)}")
        if not all(np.all(np.isfinite(a)) for a in arrays.values()):
            raise InputError(f"harmonic phasors of order {h:g} must be finite")
        object.__setattr__(self, "order", h)
        object.__setattr__(self, "phasors", arrays)

    def components(self, index: int) -> dict[str, bool]:
        """Which parts of the load are present at speed number ``index``.

        Returns ``{"co-rotating", "counter-rotating", "axial_force", "axial_torque"}``
        -> bool:
        radial force or moment turning with / against the spin, ``Fz``, ``Tz`` (each
        above :data:`EXCITATION_RTOL` of the largest phasor of its kind).
        """
        at = {k: complex(v[index]) for k, v in self.phasors.items()}
        fx, fy, fz, tx, ty, tz = (at.get(k, 0j) for k in INPUT_NAMES)
        f_scale = max(abs(fx), abs(fy), abs(fz)) * EXCITATION_RTOL
        t_scale = max(abs(tx), abs(ty), abs(tz)) * EXCITATION_RTOL
        # a+ = (x + i y) / 2 turns with exp(i h W t): with the spin for h > 0
        plus = abs(fx + 1j * fy) / 2 > f_scale or abs(tx + 1j * ty) / 2 > t_scale
        minus = abs(fx - 1j * fy) / 2 > f_scale or abs(tx - 1j * ty) / 2 > t_scale
        with_spin, against = (plus, minus) if self.order > 0 else (minus, plus)
        return {"co-rotating": with_spin, "counter-rotating": against,
                "axial_force": abs(fz) > f_scale, "axial_torque": abs(tz) > t_scale}


@runtime_checkable
class Disturbance(Protocol):
    """Anything that gives a spinning wheel's excitation as harmonics.

    ``name`` keys the result (``DesignAnalysis.responses[name]``), ``description`` is a
    few words for reports and logs (``"static imbalance"``).
    """

    @property
    def name(self) -> str:
        """Short unique key, e.g. ``"static"``."""
        ...

    @property
    def description(self) -> str:
        """A few words for reports, e.g. ``"static imbalance"``."""
        ...

    def harmonics(self, wheel: Wheel, speeds: ArrayLike) -> tuple[Harmonic, ...]:
        """The harmonics at spin speeds ``speeds`` [rad/s, signed], phasors (N,) each.

        The orders must not depend on the speeds (a harmonic with zero amplitude at some
        speed keeps its place).
        """
        ...


@runtime_checkable
class AcceleratingDisturbance(Disturbance, Protocol):
    """A disturbance whose load also depends on the angular acceleration ``dW/dt``.

    At a varying speed (a run-up, :mod:`wheeliso.analysis.run_up`) a harmonic of order
    ``h`` is ``u(t) = Re((F(W) + Fa dW/dt) e^{i h theta(t)})``, ``theta = integral of W dt``:
    ``F`` from :meth:`harmonics`, ``Fa`` [N, N m per rad/s^2] from
    :meth:`acceleration_harmonics` (same orders). A disturbance without this method has no
    such term (e.g. an empirical harmonic table measured at constant speeds).
    """

    def acceleration_harmonics(self, wheel: Wheel, speeds: ArrayLike) -> tuple[Harmonic, ...]:
        """``Fa`` per harmonic at spin speeds ``speeds`` [rad/s], phasors (N,) each."""
        ...


def check_disturbances(disturbances: Iterable[object]) -> tuple[Disturbance, ...]:
    """The disturbances as a tuple, each a :class:`Disturbance`, names unique and non-empty."""
    out: list[Disturbance] = []
    for d in disturbances:
        if not isinstance(d, Disturbance):
            raise InputError(f"disturbances must provide name, description and "
                             f"harmonics(wheel, speeds), got {d!r}")
        names = [e.name for e in out]
        if not d.name or d.name in names:
            raise InputError(f"disturbance names must be non-empty and unique, got "
                             f"{[*names, d.name]!r}")
        out.append(d)
    return tuple(out)


def harmonic_orders(disturbance: Disturbance, wheel: Wheel) -> tuple[float, ...]:
    """Orders ``h`` of the harmonics of ``disturbance`` (read at the top working speed)."""
    return tuple(h.order for h in disturbance.harmonics(wheel, [wheel.max_abs_speed]))
