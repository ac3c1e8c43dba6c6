"""Wheel presets: ``wheel.preset = "<name>"`` fills a design's ``[wheel]`` from a cited source.

A preset is a mapping, either a data file ``wheeliso/data/presets/<name>.toml`` or a
paper's entry of :data:`wheeliso.papers.WHEEL_PRESETS` (numbers that live in
``wheeliso.papers``), with

- ``name`` and ``title``;
- ``[wheel]``: design-file ``[wheel]`` keys in their units, only those the source gives;
- ``[harmonics]`` (optional): a harmonic table as the source gives it, one pair of lists
  per load, ``<load>_harmonic`` (the orders) and ``<load>_<unit>`` (the coefficients, a
  column name of :func:`wheeliso.disturbance.read_harmonic_table`); it becomes the
  design's :class:`~wheeliso.disturbance.HarmonicTable`, named ``"harmonics"``;
- ``[reference]`` (optional): numbers the source gives that fill no key (shown, not used);
- ``[source]``: ``citation``, ``where``, ``licence``, ``transcription`` (how the numbers
  were read: from code, a data file, a printed table, or a figure and how), ``derived``,
  ``not_given`` and ``caveats``.

The rule: keys given in the design file's ``[wheel]`` override the preset's. Keys the
design needs that neither gives are an error naming the preset and the keys.
"""

from __future__ import annotations

import difflib
import functools
import math
import textwrap
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from typing import Any

from wheeliso.disturbance import HarmonicTable, read_harmonic_table
from wheeliso.disturbance.table import QUANTITIES
from wheeliso.errors import InputError
from wheeliso.io.designfile.values import check_keys, kind_of
from wheeliso.papers import WHEEL_PRESETS

__all__ = ["NEEDED_WHEEL_KEYS", "PresetChoice", "WheelPreset", "apply_preset", "preset",
           "preset_listing", "preset_text", "presets"]

#: The ``[wheel]`` keys a design file must give (they have no default).
NEEDED_WHEEL_KEYS = ("flywheel_mass_kg", "flywheel_inertia_kg_m2", "base_mass_kg",
                     "base_inertia_kg_m2", "speed_range_rpm")
_TOP = {"name", "title", "wheel", "harmonics", "reference", "source"}
_SOURCE = ("citation", "where", "licence", "transcription", "derived", "not_given",
           "caveats")


@dataclass(frozen=True, eq=False)
class WheelPreset:
    """One preset: what its source gives, in design-file keys, and the source itself.

    Attributes
    ----------
    name, title : str
    wheel : dict
        Design-file ``[wheel]`` keys -> values (their units in the keys).
    harmonics : dict
        ``<load>_harmonic`` and ``<load>_<unit>`` -> lists, as the source gives them
        (empty: no harmonic table).
    reference : dict
        Numbers of the source that fill no key (units in the keys); shown only.
    source : dict
        The ``[source]`` block (every key of ``_SOURCE``), strings.
    origin : str
        Where wheeliso holds it (a data file, or a paper package).
    """

    name: str
    title: str
    wheel: dict[str, Any]
    harmonics: dict[str, list[float]] = field(default_factory=dict)
    reference: dict[str, Any] = field(default_factory=dict)
    source: dict[str, str] = field(default_factory=dict)
    origin: str = ""

    @property
    def kind(self) -> str:
        """``"harmonic table"`` when the preset carries one, else ``"wheel"``."""
        return "harmonic table" if self.harmonics else "wheel"

    def rows(self) -> list[dict[str, float]]:
        """The table as rows of :func:`~wheeliso.disturbance.read_harmonic_table`: one per
        distinct order (ascending), coefficient 0 for a load the source has not there."""
        loads = _loads(self.harmonics)
        coeff = {q: dict(zip(self.harmonics[f"{q}_harmonic"], self.harmonics[col],
                             strict=True)) for q, col in loads.items()}
        orders = sorted({h for q in loads for h in coeff[q]})
        return [{"harmonic": h, **{col: coeff[q].get(h, 0.0) for q, col in loads.items()}}
                for h in orders]

    def table(self) -> HarmonicTable | None:
        """The harmonic table, or ``None`` for a preset without one."""
        if not self.harmonics:
            return None
        return read_harmonic_table(self.rows(), name="harmonics",
                                   description=f"{self.title}, preset {self.name}")

    def summary(self) -> str:
        """One line: what the preset fills (kind, imbalances, speed range, harmonics) and
        what the design file must add."""
        w = self.wheel
        masses = [k for k in NEEDED_WHEEL_KEYS if k != "speed_range_rpm"]
        parts = [str(w.get("kind", "kind not given"))]
        given = ["mass properties"] if all(k in w for k in masses) else []
        if "static_imbalance_g_cm" in w:
            given.append(f"Us {w['static_imbalance_g_cm']:g} g cm")
        if "dynamic_imbalance_g_cm2" in w:
            given.append(f"Ud {w['dynamic_imbalance_g_cm2']:g} g cm^2")
        parts.append(", ".join(given))
        r = w.get("speed_range_rpm")
        if r is not None:
            parts.append(f"{r[0]:g} to {r[1]:g} rpm")
        if self.harmonics:
            n = sum(len(self.harmonics[f"{q}_harmonic"]) for q in _loads(self.harmonics))
            parts.append(f"{n} harmonics")
        absent = (["mass properties"] if not all(k in w for k in masses) else []) + (
            ["speed range"] if r is None else [])
        if absent:
            parts.append(f"not given: {', '.join(absent)}")
        return "; ".join(p for p in parts if p)


def _loads(harmonics: dict[str, list[float]]) -> dict[str, str]:
    """load -> its coefficient column, in the order of :data:`QUANTITIES`."""
    return {q: next(k for k in harmonics if k.startswith(q + "_") and k != f"{q}_harmonic")
            for q in QUANTITIES if f"{q}_harmonic" in harmonics}


def _numbers(value: Any, key: str) -> list[float]:
    if not isinstance(value, list) or not value or not all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in value):
        raise InputError(f"{key} must be a non-empty list of numbers, got {kind_of(value)}")
    out = [float(v) for v in value]
    if not all(math.isfinite(v) for v in out):
        raise InputError(f"{key} must be finite, got {out}")
    return out


def _harmonics(h: dict[str, Any]) -> dict[str, list[float]]:
    """The ``[harmonics]`` lists, checked pairwise (orders distinct, one per coefficient)."""
    out = {k: _numbers(v, f"harmonics.{k}") for k, v in h.items()}
    for q in QUANTITIES:
        cols = [k for k in out if k.startswith(q + "_") and k != f"{q}_harmonic"]
        if (f"{q}_harmonic" in out) != bool(cols) or len(cols) > 1:
            given = sorted(k for k in out if k.startswith(q + "_"))
            raise InputError(f"harmonics: give {q}_harmonic with exactly one {q}_<unit> "
                             f"list, got {given}")
        if cols and len(out[cols[0]]) != len(out[f"{q}_harmonic"]):
            raise InputError(f"harmonics.{cols[0]} has {len(out[cols[0]])} values, "
                             f"{q}_harmonic {len(out[f'{q}_harmonic'])}")
        if cols and len(set(out[f"{q}_harmonic"])) != len(out[f"{q}_harmonic"]):
            raise InputError(f"harmonics.{q}_harmonic repeats an order")
    stray = set(out) - {k for q in _loads(out).items() for k in (f"{q[0]}_harmonic", q[1])}
    if stray:
        raise InputError(f"harmonics: unknown lists {sorted(stray)}")
    return out


def _parse(data: dict[str, Any]) -> WheelPreset:
    """A preset mapping -> :class:`WheelPreset`; the table is built once to check it."""
    check_keys(data, _TOP, "")
    for key in ("name", "title"):
        if not isinstance(data.get(key), str) or not data[key].strip():
            raise InputError(f"{key} must be a non-empty string, got {kind_of(data.get(key))}")
    source = data.get("source")
    if not isinstance(source, dict):
        raise InputError("missing table [source]")
    check_keys(source, set(_SOURCE), "source.")
    for key in _SOURCE:
        if not isinstance(source.get(key), str) or not source[key].strip():
            raise InputError(f"source.{key} must be a non-empty string (say 'nothing' when "
                             f"there is nothing to say), got {kind_of(source.get(key))}")
    wheel, reference = data.get("wheel", {}), data.get("reference", {})
    if not isinstance(wheel, dict) or not isinstance(reference, dict):
        raise InputError("[wheel] and [reference] must be tables")
    if "preset" in wheel:
        raise InputError("a preset's [wheel] cannot name another preset")
    found = WheelPreset(name=data["name"], title=data["title"], wheel=dict(wheel),
                        harmonics=_harmonics(data.get("harmonics", {})),
                        reference=dict(reference), source={k: source[k] for k in _SOURCE})
    found.table()
    return found


def _with_origin(p: WheelPreset, origin: str) -> WheelPreset:
    return WheelPreset(p.name, p.title, p.wheel, p.harmonics, p.reference, p.source, origin)


@functools.cache
def presets() -> dict[str, WheelPreset]:
    """Every shipped preset by name: the papers' first, then the data files (by name).

    A malformed shipped preset is a bug of wheeliso, not of the user's input: it raises
    :class:`RuntimeError` naming the file.
    """
    found: list[WheelPreset] = []
    for entry in WHEEL_PRESETS:
        origin = f"wheeliso.papers ({entry.get('name')!r})"
        found.append(_with_origin(_checked(entry, origin), origin))
    folder = resources.files("wheeliso").joinpath("data", "presets")
    for item in sorted(folder.iterdir(), key=lambda f: f.name):
        if item.name.endswith(".toml"):
            origin = f"wheeliso/data/presets/{item.name}"
            p = _with_origin(_checked(tomllib.loads(item.read_text("utf-8")), origin), origin)
            if p.name != item.name.removesuffix(".toml"):
                raise RuntimeError(f"{origin}: name = {p.name!r} differs from the file name")
            found.append(p)
    out = {p.name: p for p in found}
    if len(out) != len(found):
        raise RuntimeError(f"two shipped presets share a name: {[p.name for p in found]}")
    return out


def _checked(data: dict[str, Any], origin: str) -> WheelPreset:
    try:
        return _parse(data)
    except InputError as exc:
        raise RuntimeError(f"shipped wheel preset {origin} is malformed: {exc}") from None


def preset(name: Any, *, where: str = "wheel.preset = ") -> WheelPreset:
    """The preset ``name``; otherwise a one-line :class:`InputError` listing them all."""
    known = presets()
    if not isinstance(name, str):
        raise InputError(f"{where}{kind_of(name)}: a preset is named by a string, one of "
                         f"{', '.join(known)}")
    if name not in known:
        short = name[:100]  # the message and the matching stay small for any input
        close = difflib.get_close_matches(short, list(known), n=1, cutoff=0.5) or [
            k for k in known if short.strip().lower() in k and short.strip()]
        hint = f"; did you mean {' or '.join(map(repr, close))}?" if close else ";"
        shown = repr(short) + ("..." if len(name) > len(short) else "")
        raise InputError(f"{where}{shown} is not a known preset{hint} known: "
                         f"{', '.join(known)} (wheeliso presets lists them with their sources)")
    return known[name]


@dataclass(frozen=True)
class PresetChoice:
    """A design file's ``[wheel]`` with its preset applied.

    Attributes
    ----------
    preset : WheelPreset or None
        The preset named by ``wheel.preset`` (``None``: none named).
    wheel : dict
        The ``[wheel]`` keys to parse: the preset's, overridden by the file's.
    filled : tuple of str
        The keys whose value came from the preset.
    """

    preset: WheelPreset | None
    wheel: dict[str, Any]
    filled: tuple[str, ...] = ()

    def explain(self, exc: InputError) -> InputError:
        """``exc`` with the keys of the preset it names marked as the preset's."""
        if self.preset is None:
            return exc
        keys = [k for k in self.filled if f"wheel.{k}" in str(exc)]
        if not keys:
            return exc
        return InputError(f"{exc} ({', '.join(f'wheel.{k}' for k in keys)} from wheel.preset "
                          f"= {self.preset.name!r}; give the key in [wheel] to override it)")

    def with_table(self, table: HarmonicTable | None) -> HarmonicTable | None:
        """The design's harmonic table: the preset's or ``[disturbance]``'s, not both."""
        own = None if self.preset is None else self.preset.table()
        if own is not None and table is not None and self.preset is not None:
            raise InputError(f"wheel.preset = {self.preset.name!r} brings a harmonic table "
                             "and [disturbance] gives another; a design holds one: remove "
                             "[disturbance] or the preset")
        return table if own is None else own


def apply_preset(wheel: dict[str, Any], allowed: set[str]) -> PresetChoice:
    """Resolve ``wheel.preset``: the preset's keys, then the file's over them.

    ``allowed`` are the ``[wheel]`` keys of the design-file schema: the file's keys are
    checked against them first, so a misspelt key is named before any missing one.

    Raises
    ------
    InputError
        An unknown preset (with the known ones), or a key the design needs that neither
        the preset nor the file gives (naming the preset, the keys and that its source
        does not give them).
    """
    check_keys(wheel, allowed, "wheel.")
    if "preset" not in wheel:
        return PresetChoice(None, dict(wheel))
    chosen = preset(wheel["preset"])
    own = {k: v for k, v in wheel.items() if k != "preset"}
    merged = {**chosen.wheel, **own}
    missing = ", ".join(f"wheel.{k}" for k in NEEDED_WHEEL_KEYS if k not in merged)
    if missing:
        raise InputError(
            f"wheel.preset = {chosen.name!r} does not give {missing}: its source "
            f"({chosen.source['citation']}) does not give them; add them to [wheel] "
            f"(wheeliso presets {chosen.name} shows what the source gives)")
    return PresetChoice(chosen, merged, tuple(k for k in chosen.wheel if k not in own))


def preset_listing() -> str:
    """``wheeliso presets``: per preset its name and kind, a summary and its source."""
    lines = []
    for p in presets().values():
        lines += [f"{p.name} ({p.kind})", _fill(p.summary(), "    ", 4),
                  _fill(p.source["citation"], "    source: ", 12)]
    lines += ["", 'In a design file: [wheel] preset = "NAME"; keys given in [wheel] override '
              "the preset's.", "wheeliso presets NAME shows one with its source block."]
    return "\n".join(lines) + "\n"


def preset_text(name: str) -> str:
    """``wheeliso presets NAME``: the preset in full, its source block included."""
    p = preset(name, where="presets ")
    out = [f"{p.name}: {p.title}", f"kind: {p.kind}; held in {p.origin}", "",
           "[wheel] keys it fills (a design file's own [wheel] keys override them):"]
    out += [f"  {k} = {_toml(v)}" for k, v in p.wheel.items()]
    absent = [k for k in NEEDED_WHEEL_KEYS if k not in p.wheel]
    if absent:
        out.append(_fill(", ".join(absent), "  not given (the design file must give them): ",
                         4))
    if p.reference:
        out += ["", "[reference] numbers of the source that fill no key (not used):"]
        out += [f"  {k} = {_toml(v)}" for k, v in p.reference.items()]
    if p.harmonics:
        loads = _loads(p.harmonics)
        out += ["", f"[harmonics] as the source gives them; the design's table has "
                f"{len(p.rows())} orders (columns {', '.join(loads.values())}):"]
        for q, col in loads.items():
            out += [f"  {q}_harmonic = {_toml(p.harmonics[f'{q}_harmonic'])}",
                    f"  {col} = {_toml(p.harmonics[col])}"]
    out += ["", "[source]"]
    out += [_fill(p.source[key], f"  {key}: ", 4) for key in _SOURCE]
    return "\n".join(out) + "\n"


def _fill(text: str, first: str, indent: int) -> str:
    """``text`` after ``first``, wrapped at 99 columns, later lines indented."""
    return textwrap.fill(text, 99, initial_indent=first, subsequent_indent=" " * indent,
                         break_on_hyphens=False, break_long_words=False)


def _toml(v: Any) -> str:
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, list):
        return "[" + ", ".join(_toml(x) for x in v) + "]"
    return f"{v!r}"
