"""The isolators a design file's ``[platform]`` can name: one row of :data:`ISOLATORS` each.

A row holds an isolator's design-file hooks, by its ``kind``
(:class:`wheeliso.fe.isolator.Isolator`): which ``[platform]`` tables it claims by their
keys, the parser, the writer of the design as resolved, its ``summary.json`` rows and the
words ``summary.md`` makes of them. The first three:

* ``"folded_beam"``: the paper's template (``layout``, ``n_beams``, ``lh*_m`` ...), every
  table without ``bdf`` and without a general key;
* ``"general"``: a table with any of ``fold``, ``beam_angles_deg``, ``beam``,
  ``hub_radius_mm`` (io/designfile/fold.py);
* ``"mesh"``: a table with ``bdf`` (a Nastran deck, io/designfile/bdf.py);
* ``"hexapod"``: a plate on six struts, named by ``isolator = "hexapod"``
  (io/designfile/hexapod.py);
* ``"mounts"``: a plate on elastomer or viscoelastic mounts, named by
  ``isolator = "mounts"`` (io/designfile/mounts.py).

A table may also name its isolator, ``isolator = "<name>"``; an isolator registered by
:func:`register_isolator` (from a script or a test: no wheeliso file changes) is selected
that way, or by keys its row claims. Reading a table never solves anything.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from wheeliso.errors import InputError, quoted
from wheeliso.io.designfile.fold import (
    control_segments,
    general_platform_markdown,
    general_platform_summary,
)
from wheeliso.io.designfile.hexapod import HEXAPOD, hexapod_record, parse_hexapod
from wheeliso.io.designfile.mounts import (
    MOUNTS,
    mounts_record,
    mounts_summary,
    mounts_words,
    parse_mounts,
)
from wheeliso.io.designfile.schema import Table as Rows
from wheeliso.io.designfile.schema import record
from wheeliso.io.designfile.schema_platform import (
    FOLDED_BEAM,
    GENERAL,
    GENERAL_KEYS,
    MESH,
    MOUNTING,
)
from wheeliso.user_text import md_code

if TYPE_CHECKING:
    from wheeliso.fe.isolator import Isolator
    from wheeliso.spec import PlatformDesign
    from wheeliso.wheel import Wheel

__all__ = ["ISOLATORS", "IsolatorFormat", "register_isolator", "parse_isolator",
           "table_format", "format_of", "isolator_record", "isolator_summary", "isolator_words",
           "mounting_record"]

Table = dict[str, Any]


def _never(p: Mapping[str, Any]) -> bool:
    return False


def generic_summary(iso: Isolator) -> Table:
    """``summary.json`` rows of any isolator: its kind, label, words and mesh density."""
    return {"isolator": iso.kind, "layout": iso.label, "description": iso.describe(),
            "elements_per_segment": iso.mesh_density}


def generic_words(p: Mapping[str, Any]) -> str:
    """``summary.md``'s words of :func:`generic_summary`'s rows."""
    return f"{str(p['description']).capitalize()} ({md_code(str(p['layout']))})"


@dataclass(frozen=True)
class IsolatorFormat:
    """One isolator's design-file hooks.

    Parameters
    ----------
    name : str
        The isolator's ``kind`` and the value of ``platform.isolator``.
    parse : callable
        ``parse(table, folder, wheel) -> PlatformDesign`` (``folder``: the design file's,
        for relative paths; ``wheel``: the design's, or None).
    record : callable
        ``record(platform_design) -> dict``: the ``[platform]`` table as resolved (every
        default filled in), which ``parse`` reads back to the same design.
    claims : callable
        ``claims(table) -> bool``: the table is this isolator's by its keys (without
        ``platform.isolator``); default: only when named.
    summary : callable
        ``summary(isolator) -> dict``: its rows of ``summary.json``'s platform section.
    words : callable
        ``words(rows) -> str``: the opening words of ``summary.md``'s platform line.
    control_segments : callable or None
        ``control_segments(control_table, isolator)``: ``control.laminated_segments`` read
        its own way (None: the template's, 1..5).
    table : wheeliso.io.designfile.schema.Table or None
        The rows of the ``[platform]`` keys it reads (:mod:`wheeliso.io.designfile.schema`;
        the shipped three's in :mod:`~wheeliso.io.designfile.schema_platform`): its
        ``parse`` reads through them (``schema.read``), its ``record`` may write by them
        (``schema.record``), docs/make_input.py lists them. None: keys of its own.
    """

    name: str
    parse: Callable[[Table, Path | None, Wheel | None], PlatformDesign]
    record: Callable[[PlatformDesign], Table]
    claims: Callable[[Mapping[str, Any]], bool] = _never
    summary: Callable[[Isolator], Table] = generic_summary
    words: Callable[[Mapping[str, Any]], str] = generic_words
    control_segments: Callable[[Table, Any], tuple[int, ...] | None] | None = None
    table: Rows | None = None


_MOUNTING = Rows("platform", MOUNTING)


def mounting_record(pd: PlatformDesign) -> Table:
    """The ``[platform]`` keys of every isolator: beam mass, heights, damping, basis (the
    rows of :data:`~wheeliso.io.designfile.schema_platform.MOUNTING`)."""
    return record(_MOUNTING, pd)


def _template_record(pd: PlatformDesign) -> Table:
    """``[platform]`` of the template: layout, lengths, strip, material, mesh, damping."""
    return record(FOLDED_BEAM, pd)


def _general_record(pd: PlatformDesign) -> Table:
    """``[platform]`` of a general platform: section, mesh, heights, damping and the
    general keys (:func:`wheeliso.io.designfile.fold.general_record`)."""
    return record(GENERAL, pd)


def _mesh_record(pd: PlatformDesign) -> Table:
    """``[platform] bdf``: the deck holds the geometry (its absolute path)."""
    return record(MESH, pd)


def _beam_summary(g: Any) -> Table:
    return {"layout": g.layout, "n_beams": g.n_beams,
            "elements_per_segment": g.elements_per_segment, "bdf": None}


def _beam_words(p: Mapping[str, Any]) -> str:
    return (f"Layout {md_code(str(p['layout']))}, {p['n_beams']} folded beams, "
            f"{p['elements_per_segment']} elements per segment")


def _general_summary(g: Any) -> Table:
    return {**_beam_summary(g), **general_platform_summary(g)}


def _general_words(p: Mapping[str, Any]) -> str:
    return _beam_words(p) + general_platform_markdown(dict(p))


def _mesh_summary(m: Any) -> Table:
    return {"layout": m.layout, "n_beams": m.n_beams, "elements_per_segment": None,
            "bdf": m.source}  # bdf as the design file gives it


def _mesh_words(p: Mapping[str, Any]) -> str:
    return (f"Read from the Nastran deck {md_code(str(p.get('bdf')))}: {p['n_beams']} "
            "plate nodes")


def _parse_beams(p: Table, folder: Path | None, wheel: Wheel | None) -> PlatformDesign:
    from wheeliso.io.designfile.sections import parse_beam_platform

    return parse_beam_platform(p)


def _parse_bdf(p: Table, folder: Path | None, wheel: Wheel | None) -> PlatformDesign:
    from wheeliso.io.designfile.bdf import parse_bdf_platform

    return parse_bdf_platform(p, folder, wheel)


def _is_general(p: Mapping[str, Any]) -> bool:
    return "bdf" not in p and bool(GENERAL_KEYS & set(p))


#: Every isolator a design file can name, by ``kind`` (the built-in three first).
ISOLATORS: dict[str, IsolatorFormat] = {
    "folded_beam": IsolatorFormat(
        "folded_beam", _parse_beams, _template_record,
        claims=lambda p: "bdf" not in p and not _is_general(p),
        summary=_beam_summary, words=_beam_words, table=FOLDED_BEAM),
    "general": IsolatorFormat(
        "general", _parse_beams, _general_record, claims=_is_general,
        summary=_general_summary, words=_general_words, control_segments=control_segments,
        table=GENERAL),
    "mesh": IsolatorFormat(
        "mesh", _parse_bdf, _mesh_record, claims=lambda p: "bdf" in p,
        summary=_mesh_summary, words=_mesh_words, table=MESH),
    "hexapod": IsolatorFormat(  # named only: isolator = "hexapod" (docs/isolators.md)
        "hexapod", parse_hexapod, hexapod_record, table=HEXAPOD),
    "mounts": IsolatorFormat(  # named only: isolator = "mounts" (docs/isolators.md)
        "mounts", parse_mounts, mounts_record, summary=mounts_summary, words=mounts_words,
        table=MOUNTS),
}


def register_isolator(fmt: IsolatorFormat) -> IsolatorFormat:
    """Add ``fmt`` to :data:`ISOLATORS` (a name taken is refused); returns it."""
    if not isinstance(fmt, IsolatorFormat):
        raise InputError(f"register_isolator needs an IsolatorFormat, got "
                         f"{type(fmt).__name__}")
    if fmt.name in ISOLATORS:
        raise InputError(f"isolator {fmt.name!r} is registered already; known: "
                         f"{', '.join(repr(k) for k in ISOLATORS)}")
    ISOLATORS[fmt.name] = fmt
    return fmt


def parse_isolator(p: Table, folder: Path | None = None,
                   wheel: Wheel | None = None) -> PlatformDesign:
    """The ``[platform]`` table ``p`` through its isolator's parser: the one named by
    ``platform.isolator``, else the last registered whose row claims the table's keys."""
    rest = {k: v for k, v in p.items() if k != "isolator"}
    fmt = table_format(p)
    pd = fmt.parse(rest, folder, wheel)
    if pd.platform.kind != fmt.name:
        raise InputError(f"platform.isolator = {fmt.name!r}, but the other [platform] keys "
                         f"describe a {pd.platform.kind!r} isolator; drop platform.isolator "
                         f"or give the keys of {fmt.name!r}")
    return pd


def table_format(p: Mapping[str, Any]) -> IsolatorFormat:
    """The row of the isolator a ``[platform]`` table describes (nothing is parsed): the
    one ``platform.isolator`` names, else the last registered whose row claims its keys."""
    if "isolator" in p:
        name = p["isolator"]
        if not isinstance(name, str) or name not in ISOLATORS:
            raise InputError(f"platform.isolator = {quoted(name)} is not a known isolator; "
                             f"known: {', '.join(repr(k) for k in ISOLATORS)}")
        return ISOLATORS[name]
    rest = {k: v for k, v in p.items() if k != "isolator"}
    return next(f for f in reversed(ISOLATORS.values()) if f.claims(rest))


def format_of(iso: Isolator) -> IsolatorFormat:
    """The row of ``iso``'s kind; an unregistered isolator has no design-file form."""
    fmt = ISOLATORS.get(iso.kind)
    if fmt is None:
        raise InputError(f"isolator {iso.kind!r} ({iso.describe()}) has no design-file form: "
                         "register it with wheeliso.io.designfile.isolators.register_isolator")
    return fmt


def isolator_record(pd: PlatformDesign) -> Table:
    """``[platform]`` of ``pd`` as resolved, by its isolator's row."""
    return format_of(pd.platform).record(pd)


def isolator_summary(iso: Isolator) -> Table:
    """``summary.json``'s isolator rows of ``iso`` (the generic ones when unregistered)."""
    fmt = ISOLATORS.get(iso.kind)
    return (generic_summary if fmt is None else fmt.summary)(iso)


def isolator_words(p: Mapping[str, Any]) -> str:
    """``summary.md``'s opening words of the platform line, from its rows: a registered
    isolator's own (rows with ``isolator``), else the built-in three's."""
    if "isolator" in p:
        fmt = ISOLATORS.get(str(p["isolator"]))
        return (generic_words if fmt is None else fmt.words)(p)
    if p.get("elements_per_segment") is None:
        return _mesh_words(p)
    return _general_words(p) if "beam_angles_deg" in p else _beam_words(p)
