"""``[platform] isolator = "mounts"``: the plate on elastomer or viscoelastic mounts
(docs/isolators.md), and the ``[platform.material]`` a mount set's or a hexapod's struts'
stiffness follows with frequency.

.. code-block:: toml

    [platform]
    isolator = "mounts"
    n_mounts = 4                   # a ring, mount 1 on +x (or [[platform.mount]] entries)
    radius_mm = 60.0
    depth_mm = 30.0
    axial_N_per_m = 1.0e5          # at the material's reference
    shear_N_per_m = 3.0e4
    h_AO_m = 0.035

    [platform.material]
    model = "fractional"           # or "constant_loss", "prony", "table"
    E_0_MPa = 1.0
    E_inf_MPa = 20.0
    tau_s = 1.0e-3
    alpha = 0.5
    reference_hz = 10.0            # the stiffness keys are the real stiffness at 10 Hz

The keys are the rows of :mod:`~wheeliso.io.designfile.schema_mounts`; the row of the
isolator registry is in :mod:`~wheeliso.io.designfile.isolators`. Reading never solves
anything (a measured table's causality check fits a Prony series: a small least-squares
fit, no model of the design).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso.errors import InputError
from wheeliso.fe.mount_set import Mount, axial_shear, mount_set_stiffness
from wheeliso.fe.mounts import MountSet, ring_of_mounts
from wheeliso.fe.viscoelastic import ConstantLoss, FractionalDerivative, Prony
from wheeliso.io.designfile.moduli import material_written, parse_material
from wheeliso.io.designfile.schema import Table, check_table, in_unit, read, record
from wheeliso.io.designfile.schema_mounts import (
    MAX_MOUNTS,
    MOUNT,
    MOUNT_ROWS,
    RING,
    STIFFNESS,
)
from wheeliso.io.designfile.schema_platform import ISOLATOR, MOUNTING
from wheeliso.io.designfile.values import kind_of
from wheeliso.models.moduli import Modulus
from wheeliso.spec import PlatformDesign
from wheeliso.user_text import md_code

if TYPE_CHECKING:
    from wheeliso.wheel import Wheel

__all__ = ["MOUNTS", "parse_mounts", "mounts_record", "mounts_summary", "mounts_words",
           "written"]

_NAMED = replace(ISOLATOR, write=lambda pd: MountSet.kind, unwritten="")
#: The keys of a mount set's ``[platform]`` (its name, its own, then the shared ones).
MOUNTS = Table("platform", (_NAMED, *MOUNT_ROWS, *MOUNTING),
               doc='a set of elastomer or viscoelastic mounts (`isolator = "mounts"`, '
                   "docs/isolators.md)")

_G_CM2 = 1e-7  # kg m^2 per g cm^2


def _frame(axis: np.ndarray) -> np.ndarray:
    """A right-handed frame whose z is ``axis`` (unit, to the 15 digits the resolved design
    writes, so it reads back the same) and whose x is global x across it (global y when
    the axis is along x)."""
    z = np.array([float(f"{c:.15g}") for c in axis / np.linalg.norm(axis)])
    ref = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = ref - (ref @ z) * z
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def _local(k: dict[str, float]) -> np.ndarray:
    return np.real(axial_shear(k["axial_N_per_m"], k["shear_N_per_m"])) + np.diag(
        [0.0] * 3 + [k["rotational_N_m_per_rad"]] * 3)


def _explicit(entries: Any, own: dict[str, float]) -> tuple[Mount, ...]:
    if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries) \
            or not 1 <= len(entries) <= MAX_MOUNTS:
        got = f"{len(entries)} entries" if isinstance(entries, list) else kind_of(entries)
        raise InputError(f"platform.mount must be 1 .. {MAX_MOUNTS} [[platform.mount]] "
                         f"tables (one per mount), got {got}")
    mounts = []
    for i, e in enumerate(entries):
        where = f"platform.mount[{i}]"
        check_table(e, Table(where, MOUNT.keys))
        pos = np.array(read(e, MOUNT, "position_mm", where=where)) * 1e-3
        axis = np.array(read(e, MOUNT, "axis", where=where, default=None)
                        if "axis" in e else MOUNT["axis"].default, dtype=float)
        if not np.linalg.norm(axis) > 0.0:
            raise InputError(f"{where}.axis = {list(axis)} must not be all zero (the "
                             "mount's axial direction)")
        k = {n: own[n] if n not in e else read(e, MOUNT, n, where=where) for n in STIFFNESS}
        mounts.append(Mount(position=pos, frame=_frame(axis), stiffness=_local(k)))
    return tuple(mounts)


def _check_held(mounts: tuple[Mount, ...]) -> None:
    """Refuse mounts that leave the plate free (a singular 6x6 at A): a 6x6 sum, no solve."""
    k = np.real(mount_set_stiffness(mounts, (0.0, 0.0, 0.0)))
    w = np.linalg.eigvalsh(0.5 * (k + k.T))
    if not w.min() > 1e-9 * w.max():
        raise InputError(f"platform.mount: the {len(mounts)} mount(s) leave the plate free "
                         "in some direction (their 6x6 stiffness at A is singular); add "
                         "mounts, spread them, or give them rotational stiffness")


def parse_mounts(p: dict[str, Any], folder: Path | None = None,
                 wheel: Wheel | None = None) -> PlatformDesign:
    """The :class:`~wheeliso.spec.PlatformDesign` of a mount set's ``[platform]`` table."""
    check_table(p, MOUNTS)
    own = {n: read(p, MOUNTS, n) for n in STIFFNESS}
    if "mount" in p:
        stray = [k for k in RING if k in p]
        if stray:
            raise InputError(f"platform.{stray[0]} is a key of a ring; with "
                             "[[platform.mount]] entries give each mount's position_mm")
        mounts = _explicit(p["mount"], own)
    else:
        mounts = ring_of_mounts(read(p, MOUNTS, "n_mounts"),
                                radius_m=read(p, MOUNTS, "radius_mm") * 1e-3,
                                depth_m=read(p, MOUNTS, "depth_mm") * 1e-3,
                                tilt_deg=read(p, MOUNTS, "tilt_deg"),
                                axial_N_per_m=own["axial_N_per_m"],
                                shear_N_per_m=own["shear_N_per_m"],
                                rotational_N_m_per_rad=own["rotational_N_m_per_rad"])
    _check_held(mounts)
    extra: dict[str, Any] = {}
    if "material" in p:
        extra["material"] = parse_material(p["material"], folder, "mount material")
    iso = MountSet(mounts, mount_mass_kg=read(p, MOUNTS, "mount_mass_g") * 1e-3,
                   mount_rotary_inertia_kg_m2=read(p, MOUNTS, "mount_rotary_inertia_g_cm2")
                   * _G_CM2, damping_s=read(p, MOUNTS, "damping_s"), **extra)
    h_ao = read(p, MOUNTS, "h_AO_m")
    if h_ao < -iso.lowest_z():
        raise InputError(f"platform.h_AO_m = {h_ao:g} m puts the mounting plane O above the "
                         f"mounts' base ({-iso.lowest_z():.4g} m below A)")
    return PlatformDesign(iso, h_AF=read(p, MOUNTS, "h_AF_m"), h_AO=h_ao,
                          rayleigh=(read(p, MOUNTS, "rayleigh_alpha_per_s"),
                                    read(p, MOUNTS, "rayleigh_beta_s")),
                          include_beam_mass=read(p, MOUNTS, "include_beam_mass"),
                          modal_tolerance=read(p, MOUNTS, "modal_basis_tolerance"))


def _stiffness_of(m: Mount, where: str) -> dict[str, float]:
    """A mount's axial, shear and rotational stiffness, when its 6x6 is of that form."""
    k = np.real(m.stiffness)
    out = {"axial_N_per_m": float(k[2, 2]), "shear_N_per_m": float(k[0, 0]),
           "rotational_N_m_per_rad": float(k[3, 3])}
    if not np.allclose(k, _local(out), rtol=0.0, atol=1e-12 * np.abs(k).max()):
        raise InputError(f"{where}: its 6x6 stiffness is not an axial, a shear and a "
                         "rotational stiffness about its axis; a design file holds only "
                         "those (build the design in Python)")
    return out


def _ring(mounts: tuple[Mount, ...]) -> dict[str, Any] | None:
    """The ring keys that rebuild ``mounts`` exactly, or None when they are no ring."""
    m = mounts[0]
    radius, depth = float(np.hypot(*m.position[:2])), -float(m.position[2])
    if len(mounts) < 3 or not radius > 0 or depth < 0 or abs(m.position[1]) > 1e-15:
        return None
    tilt = float(np.degrees(np.arctan2(-m.frame[0, 2], m.frame[2, 2])))
    if not 0.0 <= tilt < 80.0:
        return None
    try:
        k = _stiffness_of(m, "mount 1")
    except InputError:
        return None
    again = ring_of_mounts(len(mounts), radius_m=radius, depth_m=depth, tilt_deg=tilt, **k)
    same = all(np.allclose(a.position, b.position, rtol=0, atol=1e-12)
               and np.allclose(a.frame, b.frame, rtol=0, atol=1e-12)
               and np.allclose(a.stiffness, b.stiffness, rtol=1e-12, atol=0)
               for a, b in zip(mounts, again, strict=True))
    return {"n_mounts": len(mounts), "radius_mm": in_unit(radius * 1e3),
            "depth_mm": in_unit(depth * 1e3), "tilt_deg": in_unit(tilt) + 0.0,
            **{n: in_unit(v) for n, v in k.items()}} if same else None


def _platform_written(pd: PlatformDesign) -> dict[str, Any]:
    iso: Any = pd.platform
    ring = _ring(iso.mounts)
    out: dict[str, Any] = dict(ring) if ring is not None else {
        "mount": [record(MOUNT, m) for m in iso.mounts]}
    out |= {"mount_mass_g": in_unit(iso.mount_mass_kg * 1e3),
            "mount_rotary_inertia_g_cm2": in_unit(iso.mount_rotary_inertia_kg_m2 / _G_CM2),
            "damping_s": float(iso.damping_s)}
    material = getattr(iso, "material", None)
    if material is not None:
        out["material"] = material_written(material)
    return out


def _mount_written(m: Mount) -> dict[str, Any]:
    k = _stiffness_of(m, f"mount at {[in_unit(x * 1e3) for x in m.position]} mm")
    return {"position_mm": [in_unit(x * 1e3) for x in m.position],
            "axis": [in_unit(x) for x in m.frame[:, 2]], **{n: in_unit(v) for n, v in k.items()}}


def written(source: Any) -> dict[str, Any]:
    """The resolved keys of ``source``: a mount set's design (``[platform]``), one mount
    (a ``[[platform.mount]]`` entry) or a material (``[platform.material]``)."""
    if isinstance(source, PlatformDesign):
        return _platform_written(source)
    if isinstance(source, Mount):
        return _mount_written(source)
    if isinstance(source, Modulus):
        return material_written(source)
    return {}


def mounts_record(pd: PlatformDesign) -> dict[str, Any]:
    """The resolved ``[platform]`` of a mount set: ``isolator = "mounts"`` and its rows."""
    return record(MOUNTS, pd)


_MODEL_NAMES = {ConstantLoss: "constant_loss", FractionalDerivative: "fractional",
                Prony: "prony"}


def mounts_summary(iso: Any) -> dict[str, Any]:
    """``summary.json``'s rows of a mount set: the generic ones, the count, the material."""
    material = getattr(iso, "material", None)
    model = None if material is None else _MODEL_NAMES.get(type(material.material), "table")
    return {"isolator": iso.kind, "layout": iso.label, "description": iso.describe(),
            "elements_per_segment": None, "n_mounts": len(iso.mounts), "material": model,
            "bdf": None}


def mounts_words(p: Any) -> str:
    """``summary.md``'s opening words of a mount set's platform line."""
    material = p.get("material")
    tail = "" if material is None else f" of a {str(material).replace('_', ' ')} material"
    return f"{p.get('n_mounts')} mounts ({md_code(str(p.get('layout')))}){tail}"

