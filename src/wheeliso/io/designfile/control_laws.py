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

from wheeliso.errors import InputError
from wheeliso.io.designfile.bounds import MAX_LQG_WEIGHT, MIN_LQG_WEIGHT
from wheeliso.io.designfile.values import check_keys, kind_of, read_choice, read_number, read_whole

__all__ = ["LAWS", "LAW_KEYS", "MAX_COMPARED_LAWS", "parse_law", "parse_compare",
           "law_record", "laws_record"]

#: The laws a design file can name.
LAWS = ("velocity", "ppf", "lqg", "h2")

_WEIGHTS = {"force_weight_per_N2", "voltage_weight_per_V2", "process_noise_N2_s",
            "sensor_noise_V2_s", "n_modes"}
#: Each law's own keys (besides ``law`` and ``name`` in a compare entry).
LAW_KEYS: dict[str, set[str]] = {
    "velocity": {"gain", "loops"},
    "ppf": {"gain", "mode", "frequency_hz", "damping_ratio"},
    "lqg": _WEIGHTS,
    "h2": _WEIGHTS,
}

#: At most this many laws in ``[[control.compare]]`` (each is a sweep over every speed).
MAX_COMPARED_LAWS = 8
#: The design model of LQG / H2 has at most this many modal coordinates.
MAX_DESIGN_MODES = 200


def _law_table(law: str, t: dict[str, Any], where: str, velocity: tuple[float, str],
               name: str) -> Any:
    from wheeliso.control.laws.h2 import H2Design
    from wheeliso.control.laws.lqg import LQGDesign
    from wheeliso.control.laws.ppf import PPFDesign
    from wheeliso.control.study.compare import VelocityDesign

    try:
        if law == "velocity":
            gain = read_number(t, "gain", where, velocity[0], lo=-1e5, hi=1e5,
                               why="1000x the paper's knee of Fig. 16")
            loops = read_choice(t, "loops", where, ("independent", "common"), velocity[1])
            return VelocityDesign(gain, str(loops), name)
        if law == "ppf":
            mode = None if "mode" not in t else read_whole(t, "mode", where, 1, lo=1,
                                                           hi=10_000, why="a mode number")
            return PPFDesign(
                gain=read_number(t, "gain", where, PPFDesign.gain, lo=0.0, hi=1.0,
                                 lo_open=True, why="g in (0, 1): g >= 1 is unstable"),
                mode=mode,
                frequency_hz=(None if "frequency_hz" not in t else read_number(
                    t, "frequency_hz", where, lo=0.0, lo_open=True, hi=1e5, unit="Hz")),
                damping=(None if "damping_ratio" not in t else read_number(
                    t, "damping_ratio", where, lo=0.0, lo_open=True, hi=1.0)),
                name=name, where=where)
        d = LQGDesign()
        cls = H2Design if law == "h2" else LQGDesign
        return cls(
            force_weight=read_number(t, "force_weight_per_N2", where, d.force_weight,
                                     lo=MIN_LQG_WEIGHT, hi=MAX_LQG_WEIGHT, unit="1/N^2",
                                     why=_WEIGHT_WHY),
            voltage_weight=read_number(t, "voltage_weight_per_V2", where, d.voltage_weight,
                                       lo=MIN_LQG_WEIGHT, hi=MAX_LQG_WEIGHT, unit="1/V^2",
                                       why=_WEIGHT_WHY),
            process_noise=read_number(t, "process_noise_N2_s", where, d.process_noise,
                                      lo=MIN_LQG_WEIGHT, hi=MAX_LQG_WEIGHT, unit="N^2 s",
                                      why=_WEIGHT_WHY),
            sensor_noise=read_number(t, "sensor_noise_V2_s", where, d.sensor_noise,
                                     lo=MIN_LQG_WEIGHT, hi=MAX_LQG_WEIGHT, unit="V^2 s",
                                     why=_WEIGHT_WHY),
            n_modes=(None if "n_modes" not in t else read_whole(
                t, "n_modes", where, 1, lo=1, hi=MAX_DESIGN_MODES,
                why="the design model's size; Riccati equations grow with it")),
            name=name, where=where)
    except InputError as exc:
        msg = str(exc)
        raise InputError(msg if msg.startswith(where) else f"{where}: {msg}") from None


_WEIGHT_WHY = "only ratios count; 24 decades is the Riccati solvers' round-off"


def parse_law(c: dict[str, Any], velocity: tuple[float, str]) -> Any:
    """The study's law (``None``: the paper's velocity feedback, as before).

    ``velocity``: ``[control] gain, loops`` (the defaults of a velocity entry).
    """
    law = str(read_choice(c, "law", "control", LAWS, "velocity"))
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
    out, names = [], set()
    for i, e in enumerate(entries):
        where = f"control.compare[{i}]"
        law = e.get("law")
        if law not in LAWS:
            raise InputError(f"{where}.law must be one of {', '.join(LAWS)}, got "
                             f"{kind_of(law) if law is not None else 'nothing'}")
        check_keys(e, LAW_KEYS[law] | {"law", "name"}, f"{where}.")
        name = e.get("name", law)
        if not isinstance(name, str) or not name.strip() or name in names:
            raise InputError(f"{where}.name must be a unique, non-empty label, got "
                             f"{kind_of(name)} (give `name` when a law appears twice)")
        names.add(name)
        out.append(_law_table(law, e, where, velocity, name))
    return tuple(out)


def law_record(d: Any) -> dict[str, Any]:
    """A law design back to its design-file keys (``law`` and, if not the law, ``name``)."""
    from wheeliso.control.laws.h2 import H2Design
    from wheeliso.control.laws.ppf import PPFDesign
    from wheeliso.control.study.compare import VelocityDesign

    out: dict[str, Any]
    if isinstance(d, VelocityDesign):
        out = {"law": "velocity", "gain": float(d.gain), "loops": d.loops}
    elif isinstance(d, PPFDesign):
        out = {"law": "ppf", "gain": float(d.gain)}
        for key, v in (("mode", d.mode), ("frequency_hz", d.frequency_hz),
                       ("damping_ratio", d.damping)):
            if v is not None:
                out[key] = v
    else:
        out = {"law": "h2" if isinstance(d, H2Design) else "lqg",
               "force_weight_per_N2": float(d.force_weight),
               "voltage_weight_per_V2": float(d.voltage_weight),
               "process_noise_N2_s": float(d.process_noise),
               "sensor_noise_V2_s": float(d.sensor_noise)}
        if d.n_modes is not None:
            out["n_modes"] = d.n_modes
    if d.name != out["law"]:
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
