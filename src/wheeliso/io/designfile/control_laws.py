"""The control laws of a design file: ``[control] law``, ``[control.<law>]`` and
``[[control.compare]]`` (parse only; the laws are designed in the pipeline).

.. code-block:: toml

    [control]
    law = "velocity"            # the study's law: "velocity" (default) | "ppf" | "lqg" | "h2"
    [control.ppf]               # that law's own keys (see LAW_KEYS)
    gain = 0.05

    [[control.compare]]         # every entry: law = "...", its keys, optional name
    law = "velocity"
    [[control.compare]]
    law = "lqg"
    voltage_weight_per_V2 = 1e-4
"""

from __future__ import annotations

from typing import Any

from wheeliso.errors import InputError, quoted
from wheeliso.io.designfile.bounds import MAX_NAME_LENGTH
from wheeliso.io.designfile.schema import read, record
from wheeliso.io.designfile.schema_laws import LAW_TABLES, LAWS, MAX_DESIGN_MODES
from wheeliso.io.designfile.values import check_keys, check_label, kind_of

__all__ = ["LAWS", "LAW_KEYS", "MAX_COMPARED_LAWS", "MAX_DESIGN_MODES", "parse_law",
           "parse_compare", "law_record", "laws_record"]

#: Each law's own keys (besides ``law`` and ``name`` in a compare entry): the rows of its
#: table (io/designfile/schema_laws.py).
LAW_KEYS: dict[str, set[str]] = {law: t.names for law, t in LAW_TABLES.items()}

#: At most this many laws in ``[[control.compare]]`` (each is a sweep over every speed).
MAX_COMPARED_LAWS = 8


def _law_table(law: str, t: dict[str, Any], where: str, velocity: tuple[float, str],
               name: str) -> Any:
    from wheeliso.control.laws.h2 import H2Design
    from wheeliso.control.laws.lqg import LQGDesign
    from wheeliso.control.laws.ppf import PPFDesign
    from wheeliso.control.study.compare import VelocityDesign

    rows = LAW_TABLES[law]
    try:
        if law == "velocity":
            gain = read(t, rows, "gain", where=where, default=velocity[0])
            loops = read(t, rows, "loops", where=where, default=velocity[1])
            return VelocityDesign(gain, str(loops), name)
        if law == "ppf":
            mode = read(t, rows, "mode", where=where)  # checked first, as ever
            return PPFDesign(
                gain=read(t, rows, "gain", where=where),
                mode=mode,
                frequency_hz=read(t, rows, "frequency_hz", where=where),
                damping=read(t, rows, "damping_ratio", where=where),
                name=name, where=where)
        cls = H2Design if law == "h2" else LQGDesign
        return cls(
            force_weight=read(t, rows, "force_weight_per_N2", where=where),
            voltage_weight=read(t, rows, "voltage_weight_per_V2", where=where),
            process_noise=read(t, rows, "process_noise_N2_s", where=where),
            sensor_noise=read(t, rows, "sensor_noise_V2_s", where=where),
            n_modes=read(t, rows, "n_modes", where=where),
            name=name, where=where)
    except InputError as exc:
        msg = str(exc)
        raise InputError(msg if msg.startswith(where) else f"{where}: {msg}") from None


def parse_law(c: dict[str, Any], velocity: tuple[float, str]) -> Any:
    """The study's law (``None``: the paper's velocity feedback, as before).

    ``velocity``: ``[control] gain, loops`` (the defaults of a velocity entry).
    """
    from wheeliso.io.designfile.schema_control import CONTROL

    law = str(read(c, CONTROL, "law"))
    for other in LAWS:
        if other in c and other != law:
            raise InputError(f"[control.{other}] is given but control.law = {law!r}; "
                             f"set law = {other!r} or drop the table")
    if law == "velocity":
        if "velocity" in c:
            raise InputError("[control.velocity] is not used: the study's velocity law "
                             "takes control.gain and control.loops")
        return None
    t = c.get(law, {})
    if not isinstance(t, dict):
        raise InputError(f"[control.{law}] must be a table, got {kind_of(t)}")
    check_keys(t, LAW_KEYS[law], f"control.{law}.")
    return _law_table(law, t, f"control.{law}", velocity, law)


def parse_compare(c: dict[str, Any], velocity: tuple[float, str]) -> tuple[Any, ...]:
    """The laws of ``[[control.compare]]``, in order (empty: no comparison)."""
    entries = c.get("compare", [])
    if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries):
        raise InputError(f"control.compare must be an array of tables ([[control.compare]]), "
                         f"got {kind_of(entries)}")
    if len(entries) > MAX_COMPARED_LAWS:
        raise InputError(f"control.compare has {len(entries)} laws; at most "
                         f"MAX_COMPARED_LAWS = {MAX_COMPARED_LAWS} (each sweeps every speed)")
    out: list[Any] = []
    names: dict[str, int] = {}
    for i, e in enumerate(entries):
        where = f"control.compare[{i}]"
        law = e.get("law")
        if law not in LAWS:
            raise InputError(f"{where}.law must be one of {', '.join(LAWS)}, got "
                             f"{kind_of(law) if law is not None else 'nothing'}")
        check_keys(e, LAW_KEYS[law] | {"law", "name"}, f"{where}.")
        name = check_label(e.get("name", law), f"{where}.name", MAX_NAME_LENGTH)
        if name in names:
            given = "" if "name" in e else " (its law's, by default)"
            raise InputError(f"{where}.name = {quoted(name)}{given} repeats the name of "
                             f"control.compare[{names[name]}]; allowed: a label no other "
                             "compared law has (give `name` when a law appears twice)")
        names[name] = i
        out.append(_law_table(law, e, where, velocity, name))
    return tuple(out)


def _law_of(d: Any) -> str:
    """The law a design is (its class's law: :data:`LAWS`)."""
    from wheeliso.control.laws.h2 import H2Design
    from wheeliso.control.laws.lqg import LQGDesign
    from wheeliso.control.laws.ppf import PPFDesign
    from wheeliso.control.study.compare import VelocityDesign

    laws = {VelocityDesign: "velocity", PPFDesign: "ppf", LQGDesign: "lqg", H2Design: "h2"}
    return laws[type(d)]


def law_record(d: Any) -> dict[str, Any]:
    """A law design back to its design-file keys (``law`` and, if not the law, ``name``),
    by the rows of its table (io/designfile/schema_laws.py)."""
    law = _law_of(d)
    out: dict[str, Any] = {"law": law, **record(LAW_TABLES[law], d)}
    if d.name != law:
        out["name"] = d.name
    return out


def laws_record(law_design: Any, compare: tuple[Any, ...]) -> dict[str, Any]:
    """The ``[control]`` keys of the laws (:func:`parse_law`, :func:`parse_compare`)."""
    out: dict[str, Any] = {"law": "velocity"}
    if law_design is not None:
        rec = law_record(law_design)
        law = rec.pop("law")
        rec.pop("name", None)
        out = {"law": law, law: rec}
    if compare:
        out["compare"] = [law_record(d) for d in compare]
    return out
