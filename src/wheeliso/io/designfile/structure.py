"""The ``[structure]`` and ``[pointing]`` tables of a design file (parse only).

::

    [structure]
    file = "bus.nc"              # a structure file in the design's folder; or
    # example = "bus"            # the built-in example bus (docs/structure.md)
    interface_node = "wheel"     # default: the structure's first interface node
    position_mm = [0.0, 0.0, 400.0]   # O in the structure's frame; default: at the node
    axis = [0.0, 0.0, 1.0]       # the wheel's spin axis in the structure's frame
    # several wheels instead: [[structure.wheel]] entries of these three keys and
    # speed_ratio (the wheel's speed over the sweep's; default 1)

    [pointing]
    sensitivity = "los.csv"      # the LOS sensitivity matrix (docs/pointing.md)
    [[pointing.requirement]]
    index = "RPE"
    limit_urad = 0.5
    window_s = 0.1

Every value is checked at its key by its row (:mod:`~wheeliso.io.designfile.
schema_structure`); the files are read by their own bounded readers, inside the design
file's folder (:func:`~wheeliso.io.designfile.values.named_file`), links refused.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from wheeliso.analysis.pointing_budget import PointingBudget, requirement
from wheeliso.analysis.pointing_settings import PointingSettings
from wheeliso.errors import InputError, quoted
from wheeliso.io.designfile.bounds import MAX_NAME_LENGTH
from wheeliso.io.designfile.schema import check_table, read
from wheeliso.io.designfile.schema_structure import (
    POINTING,
    REQUIREMENT,
    STRUCTURE,
    WHEEL_PLACE,
)
from wheeliso.io.designfile.values import (
    check_keys,
    check_label,
    design_relative_file,
    kind_of,
    read_table,
)
from wheeliso.structure.coupling import MIN_SPEED_RATIO
from wheeliso.structure.mounting import MAX_WHEELS, StructureMounting, WheelPlace

__all__ = ["MAX_REQUIREMENTS", "parse_pointing", "parse_structure"]

#: Most ``[[pointing.requirement]]`` entries (a budget has a handful; each is one pass
#: over the LOS spectra per speed).
MAX_REQUIREMENTS = 50


def _structure(s: dict[str, Any], folder: Path | None) -> tuple[Any, str, str | None,
                                                               str | None]:
    """The structure, its source in words, the file read (absolute) and the example."""
    if ("file" in s) == ("example" in s):
        raise InputError("[structure] needs exactly one of structure.file (a structure file) "
                         "and structure.example = \"bus\" (the built-in example bus)")
    if "example" in s:
        read(s, STRUCTURE, "example")
        from wheeliso.structure.example_bus import example_bus

        return example_bus(), "the example bus", None, "bus"
    from wheeliso.structure.modal_file import load_structure

    path = design_relative_file(s["file"], "structure.file", folder, "a structure file")
    try:
        structure = load_structure(path)
    except InputError as exc:
        raise InputError(f"structure.file: {exc}") from None
    return structure, str(s["file"]), str(path.resolve()), None


def _place(s: dict[str, Any], structure: Any, where: str = "structure") -> WheelPlace:
    """One wheel's place: the keys of ``[structure]`` or of a ``[[structure.wheel]]``."""
    at = s.get("interface_node", structure.interface_nodes[0])
    if not isinstance(at, str) or at not in structure.interface_nodes:
        raise InputError(
            f"{where}.interface_node must be one of the structure's interface nodes "
            f"({quoted(', '.join(structure.interface_nodes), 120)}), got {kind_of(at)}")
    pos = read(s, WHEEL_PLACE, "position_mm", where=where)
    axis = read(s, WHEEL_PLACE, "axis", where=where)
    if axis is None:
        axis = (0.0, 0.0, 1.0)
    elif not any(axis):
        raise InputError(f"{where}.axis must be a direction (3 numbers, not all 0), got "
                         f"{list(axis)}")
    x, y, z = (float(v) for v in axis)
    position = None if pos is None else (pos[0] * 1e-3, pos[1] * 1e-3, pos[2] * 1e-3)
    ratio = 1.0 if where == "structure" else read(s, WHEEL_PLACE, "speed_ratio", where=where)
    if ratio != 0.0 and abs(ratio) < MIN_SPEED_RATIO:
        raise InputError(f"{where}.speed_ratio = {ratio:g}: a spinning wheel needs "
                         f"|speed_ratio| >= {MIN_SPEED_RATIO:g} (MIN_SPEED_RATIO, "
                         "structure/coupling.py); 0 for a wheel that stands still")
    return WheelPlace(at, position, (x, y, z), float(ratio))


def _places(s: dict[str, Any], structure: Any) -> tuple[WheelPlace, ...]:
    """The wheels' places: ``[structure]``'s own keys (one wheel) or the entries of
    ``[[structure.wheel]]`` (2 to :data:`MAX_WHEELS`)."""
    if "wheel" not in s:
        return (_place(s, structure),)
    given = sorted(k.name for k in WHEEL_PLACE.keys if k.name in s)
    if given:
        raise InputError(f"give the wheels' places either as structure.{given[0]} (one "
                         "wheel) or as [[structure.wheel]] entries, not both")
    rows = _entries(s["wheel"], "structure.wheel", 2, MAX_WHEELS,
                    " (MAX_WHEELS; one wheel: the keys of [structure])")
    out = []
    for i, r in enumerate(rows):
        check_keys(r, WHEEL_PLACE.names, f"structure.wheel[{i}].")
        out.append(_place(r, structure, f"structure.wheel[{i}]"))
    if all(w.speed_ratio == 0.0 for w in out):
        raise InputError("structure.wheel: every speed_ratio is 0; at least one wheel must "
                         "spin (a wheel at 0 stands still and makes no disturbance)")
    return tuple(out)


def _entries(rows: Any, key: str, lo: int, hi: int, note: str = "") -> list[dict[str, Any]]:
    """``[[key]]`` entries, ``lo`` to ``hi`` tables; else one line naming ``key``."""
    if (not isinstance(rows, list) or not lo <= len(rows) <= hi
            or not all(isinstance(r, dict) for r in rows)):
        got = f"a list of {len(rows)}" if isinstance(rows, list) else kind_of(rows)
        raise InputError(f"{key} must be {lo} to {hi} [[{key}]] entries{note}, got {got}")
    return rows


def parse_structure(data: dict[str, Any], folder: Path | None) -> StructureMounting | None:
    """``[structure]`` of ``data`` (the whole design file), or ``None`` without one."""
    if "structure" not in data:
        return None
    s = read_table(data, "structure", True)
    if "speed_ratio" in s:
        raise InputError("structure.speed_ratio is a key of each [[structure.wheel]] entry "
                         "(several wheels); one wheel spins at the sweep's speed")
    check_table(s, STRUCTURE)
    structure, source, path, example = _structure(s, folder)
    places = _places(s, structure)
    wheel = data.get("wheel")
    if isinstance(wheel, dict) and wheel.get("kind") == "MWA":
        for i, w in enumerate(places):
            if w.speed_ratio < 0:  # as wheel.speed_range_rpm: an MWA spins one way
                raise InputError(
                    f"structure.wheel[{i}].speed_ratio = {w.speed_ratio:g}: an MWA spins "
                    "in one direction, ratios must be >= 0 (turn the wheel's axis to spin "
                    "it the other way, or use wheel.kind = \"RWA\")")
    try:
        return StructureMounting(structure, places, source, path, example)
    except InputError as exc:
        raise InputError(f"[structure] {exc}") from None


def _requirements(p: dict[str, Any], los_names: tuple[str, ...]) -> PointingBudget:
    rows = _entries(p.get("requirement"), "pointing.requirement", 1, MAX_REQUIREMENTS)
    out = []
    for i, r in enumerate(rows):
        where = f"pointing.requirement[{i}]"
        check_keys(r, REQUIREMENT.names, f"{where}.")
        if "index" not in r:
            raise InputError(f"missing key {where}.index (one of APE, MPE, RPE, PDE)")
        values = {k.name: read(r, REQUIREMENT, k.name, where=where)
                  for k in REQUIREMENT.keys if k.kind != "other"}
        los = _los(r, where, los_names)
        try:
            out.append(requirement(values["index"], limit_urad=values["limit_urad"],
                                   window_s=values["window_s"],
                                   separation_s=values["separation_s"],
                                   confidence=values["confidence"],
                                   interpretation=values["interpretation"], los=los))
        except InputError as exc:
            raise InputError(f"{where}: {exc}") from None
    return PointingBudget(tuple(out), name="pointing budget")


def _los(r: dict[str, Any], where: str, names: tuple[str, ...]) -> tuple[str, ...]:
    v = r.get("los", [])
    if (not isinstance(v, list) or any(not isinstance(x, str) or x not in names for x in v)
            or len(set(v)) != len(v)):
        raise InputError(f"{where}.los must be a list of distinct lines of sight of the "
                         f"sensitivity file ({', '.join(names)}), got {quoted(v)}")
    return tuple(v)


def parse_pointing(data: dict[str, Any], folder: Path | None,
                   structure: StructureMounting | None) -> PointingSettings | None:
    """``[pointing]`` of ``data``, or ``None`` without one; it needs ``[structure]``."""
    if "pointing" not in data:
        return None
    p = read_table(data, "pointing", True)
    check_table(p, POINTING)
    if structure is None:
        raise InputError("[pointing] needs a [structure]: the line of sight is a function of "
                         "the payload's motion on the structure")
    if "sensitivity" not in p:
        raise InputError("missing key pointing.sensitivity (a CSV file of the line of "
                         "sight's sensitivities, docs/pointing.md)")
    from wheeliso.analysis.pointing_los import read_line_of_sight

    name = p["sensitivity"]
    path = design_relative_file(name, "pointing.sensitivity", folder)
    try:
        los = read_line_of_sight(path)
    except InputError as exc:
        raise InputError(f"pointing.sensitivity: {exc}") from None
    for i, los_name in enumerate(los.los_names):  # they label rows of the CSVs, summary.md
        check_label(los_name, f"pointing.sensitivity: line of sight {i + 1}", MAX_NAME_LENGTH)
    _check_dofs(los, structure)
    return PointingSettings(los, _requirements(p, los.los_names), str(name),
                            str(path.resolve()))


def _check_dofs(los: Any, structure: StructureMounting) -> None:
    """Every dof the LOS sees is a payload output of the coupled system (a structure
    output node's displacement or rotation: ``<node>_ux .. <node>_rz``)."""
    from wheeliso.structure.coupling import PAYLOAD_DISPLACEMENTS

    have = [f"{n}_{d}" for n in structure.structure.output_nodes for d in PAYLOAD_DISPLACEMENTS]
    missing = [d for d in los.dof_names if d not in have]
    if missing:
        raise InputError(
            f"pointing.sensitivity: dof {quoted(missing[0])} is no payload dof of "
            f"{quoted(structure.source)}; allowed: <node>_ux .. <node>_rz of its output "
            f"nodes ({quoted(', '.join(structure.structure.output_nodes), 120)})")
