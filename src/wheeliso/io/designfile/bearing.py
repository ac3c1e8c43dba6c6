"""The ``[wheel.bearing]`` table of a design file: the two-body wheel (docs/wheel.md).

The flywheel's bearing in the base, by its stiffness::

    [wheel.bearing]
    radial_stiffness_N_per_m = 1.0106e6
    axial_stiffness_N_per_m = 6.3165e6
    rocking_stiffness_N_m_per_rad = 1.1938e4

or by the wheel's own frequencies on a rigid mount (base fixed, at rest), e.g. a data
sheet's (Zhou & Li 2012, Table 2)::

    [wheel.bearing]
    radial_frequency_hz = 80.0
    axial_frequency_hz = 200.0
    rocking_frequency_hz = 120.0

Damping: ``damping_ratio`` (each bearing mode's on a rigid mount at rest; default
:data:`wheeliso.wheel.DEFAULT_BEARING_DAMPING_RATIO`) or the three viscous coefficients
``radial_damping_N_s_per_m``, ``axial_damping_N_s_per_m``,
``rocking_damping_N_m_s_per_rad``. The resolved design writes stiffness and damping
coefficients (the rows of :data:`~wheeliso.io.designfile.schema_wheel.BEARING`),
which read back to the same bearing.
"""

from __future__ import annotations

from typing import Any

from wheeliso.errors import InputError
from wheeliso.io.designfile.bounds import MAX_BEARING_FREQUENCY_HZ, MIN_BEARING_FREQUENCY_HZ
from wheeliso.io.designfile.schema import check_table, read
from wheeliso.io.designfile.schema_wheel import BEARING
from wheeliso.io.designfile.values import build, kind_of
from wheeliso.wheel import Bearing, RigidBody

__all__ = ["parse_bearing"]

WHERE = "wheel.bearing"
# the three keys of each group (all three or none), in the order radial, axial, rocking
_STIFFNESS, _FREQUENCY, _DAMPING = (tuple(k.name for k in BEARING.keys if group in k.name)
                                    for group in ("_stiffness_", "_frequency_", "_damping_"))


def _group(table: dict[str, Any], keys: tuple[str, ...]) -> bool:
    """Whether the table gives the group ``keys``: all three or none."""
    given = [k for k in keys if k in table]
    if given and len(given) != len(keys):
        missing = ", ".join(f"{WHERE}.{k}" for k in keys if k not in table)
        raise InputError(f"{WHERE}.{given[0]} needs its two companions: missing {missing}")
    return bool(given)


def parse_bearing(value: Any, flywheel: RigidBody) -> Bearing:
    """The bearing of ``[wheel.bearing]`` for ``flywheel`` (whose mass and ``Ifx`` turn
    rigid-mount frequencies and a damping ratio into stiffness and damping)."""
    if not isinstance(value, dict):
        raise InputError(f"[{WHERE}] must be a table, got {kind_of(value)}")
    check_table(value, BEARING)
    by_k, by_f = _group(value, _STIFFNESS), _group(value, _FREQUENCY)
    if by_k == by_f:
        raise InputError(f"[{WHERE}] needs either the three stiffness keys "
                         f"({', '.join(_STIFFNESS)}) or the three rigid-mount frequency keys "
                         f"({', '.join(_FREQUENCY)}), {'not both' if by_k else 'got neither'}")
    explicit = _group(value, _DAMPING)
    if explicit and "damping_ratio" in value:
        raise InputError(f"give either {WHERE}.damping_ratio or the three damping "
                         "coefficients, not both")
    zeta = read(value, BEARING, "damping_ratio")
    if zeta >= 1.0:
        raise InputError(f"{WHERE}.damping_ratio must be < 1 (an underdamped bearing "
                         f"mode), got {zeta:g}")
    if by_f:
        f = [read(value, BEARING, k) for k in _FREQUENCY]
        bearing = build(WHERE, Bearing.from_rigid_mount, flywheel, radial_hz=f[0],
                        axial_hz=f[1], rocking_hz=f[2], damping_ratio=zeta)
    else:
        k = [read(value, BEARING, key) for key in _STIFFNESS]
        bearing = build(WHERE, Bearing.from_stiffness, flywheel, radial=k[0], axial=k[1],
                        rocking=k[2], damping_ratio=zeta)
    if explicit:
        c = [read(value, BEARING, key) for key in _DAMPING]
        bearing = build(WHERE, Bearing, bearing.radial_stiffness, bearing.axial_stiffness,
                        bearing.rocking_stiffness, *c)
    _check_frequencies(bearing, flywheel, by_f)
    return bearing


def _check_frequencies(bearing: Bearing, flywheel: RigidBody, by_frequency: bool) -> None:
    """The rigid-mount frequencies a stiffness gives stay below the bound (the eigenproblem
    spans the isolator's few Hz to them)."""
    if by_frequency:
        return
    for key, f in zip(_STIFFNESS, bearing.rigid_mount_frequencies_hz(flywheel), strict=True):
        if f < MIN_BEARING_FREQUENCY_HZ:
            raise InputError(
                f"{WHERE}.{key} = {getattr(bearing, key.split('_')[0] + '_stiffness'):g} "
                f"gives the flywheel a rigid-mount frequency of {f:.4g} Hz; at least "
                f"{MIN_BEARING_FREQUENCY_HZ:g} Hz (below every isolator mode a bearing "
                "holds nothing)")
        if f > MAX_BEARING_FREQUENCY_HZ:
            raise InputError(
                f"{WHERE}.{key} = {getattr(bearing, key.split('_')[0] + '_stiffness'):g} "
                f"gives the flywheel a rigid-mount frequency of {f:.4g} Hz; at most "
                f"{MAX_BEARING_FREQUENCY_HZ:g} Hz (above any wheel's own modes; a stiffer "
                "bearing is the rigid wheel: omit [wheel.bearing])")
