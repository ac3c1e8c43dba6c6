"""``report.html``: one self-contained file a reviewer opens, built from templates.

The page is the Jinja2 template ``templates/report.html.j2`` with the stylesheet
``templates/report.css`` (screen and A4 print). Its text is the summary's: each ``##``
section of ``summary.md`` becomes a section of the page (Markdown rendered by
markdown-it-py, raw HTML disabled), so the HTML holds everything the Markdown holds and
the two cannot drift apart. Beside them: the design as resolved (from the provenance) with
the unit of every key, every figure as inline SVG (text as text) with
its caption
(:mod:`wheeliso.io.reports.captions`) and links to the files behind it, and a table of contents.
Nothing is computed here: the inputs are the resolved design, the summary's Markdown
and the figures already written.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from html import escape, unescape
from importlib import resources
from typing import Any

from wheeliso._version import __version__
from wheeliso.io.reports.captions import caption

__all__ = ["REPORT_HTML", "HtmlPage", "html_report", "inline_svg", "key_unit"]

#: File name of the report.
REPORT_HTML = "report.html"

#: Unit suffixes of design-file keys, longest first (``speed_range_rpm`` -> rpm).
_SUFFIX_UNITS = (
    ("_N_m_s_per_rad", "N m s/rad"), ("_N_m_per_rad", "N m/rad"), ("_N_s_per_m", "N s/m"),
    ("_N_per_m", "N/m"), ("_kg_m2", "kg m^2"), ("_kg_m", "kg m"), ("_g_cm2", "g cm^2"),
    ("_g_cm", "g cm"), ("_per_s", "1/s"), ("_rpm", "rpm"), ("_deg", "deg"), ("_hz", "Hz"),
    ("_kg", "kg"), ("_Pa", "Pa"), ("_kg_per_m3", "kg/m^3"), ("_V", "V"), ("_m", "m"),
    ("_s", "s"),
)


def key_unit(key: str) -> str:
    """The unit a design-file key carries in its name (``""`` when it carries none)."""
    for suffix, unit in sorted(_SUFFIX_UNITS, key=lambda su: -len(su[0])):
        if key.endswith(suffix):
            return unit
    return ""


@dataclass(frozen=True)
class _Section:
    id: str
    title: str
    kind: str
    html: str = ""
    groups: list[dict[str, Any]] = field(default_factory=list)
    figures: list[dict[str, Any]] = field(default_factory=list)
    files: list[str] = field(default_factory=list)


def _slug(title: str, taken: set[str]) -> str:
    base = re.sub(r"[^a-z0-9]+", "-", title.lower()).strip("-") or "section"
    slug, i = base, 2
    while slug in taken:
        slug, i = f"{base}-{i}", i + 1
    taken.add(slug)
    return slug


def _heading_text(md: Any, heading: str) -> str:
    """A heading's Markdown as the text a renderer shows (``A\\<B> & C`` -> ``A<B> & C``:
    its escapes undone, its code spans and emphasis plain text), for the page's
    ``<title>``, ``<h1>``, ``<h2>`` and contents, which the template HTML-escapes."""
    return unescape(re.sub(r"<[^>]*>", "", md.renderInline(heading)))


def _markdown_sections(markdown: str, md: Any) -> tuple[str, list[tuple[str, str]]]:
    """The title (``# ...``) and the ``(heading, body)`` pairs of the ``##`` sections, the
    headings as text (:func:`_heading_text`, by the renderer ``md``); the text before the
    first ``##`` is the section "Overview"."""
    lines = markdown.splitlines()
    title = (_heading_text(md, lines[0][2:].strip())
             if lines and lines[0].startswith("# ") else "wheeliso report")
    body = lines[1:] if lines and lines[0].startswith("# ") else lines
    sections: list[tuple[str, list[str]]] = [("Overview", [])]
    for line in body:
        if line.startswith("## "):
            sections.append((_heading_text(md, line[3:].strip()), []))
        else:
            sections[-1][1].append(line)
    return title, [(t, "\n".join(b).strip()) for t, b in sections if "\n".join(b).strip()]


#: Significant digits of a float in the "Design as resolved" tables (summary.json keeps
#: every digit): 12, far more than any design value is given to, far fewer than the 17 that
#: show a product's round-off.
RESOLVED_DIGITS = 12


def _value(v: Any) -> str:
    if isinstance(v, list) and v and all(isinstance(r, dict) for r in v):
        return "; ".join(", ".join(f"{k} = {x}" for k, x in r.items()) for r in v)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, float):  # the design's own digits, without binary round-off
        return format(v, f".{RESOLVED_DIGITS}g")  # (0.1 * 3 -> 0.3, not 0.30000000000000004)
    return str(v)


def inline_svg(svg: bytes, stem: str) -> str:
    """A figure's SVG file as an ``<svg>`` element of the page: without the XML prolog,
    the doctype and the metadata block, without its fixed width and height (the page
    scales it by its ``viewBox``), labelled ``stem`` for assistive technology."""
    text = svg.decode("utf-8")
    text = text[text.index("<svg"):]
    text = re.sub(r"\s*<metadata>.*?</metadata>", "", text, count=1, flags=re.S)
    head, rest = text.split(">", 1)
    head = re.sub(r'\s(width|height)="[^"]*"', "", head)
    return f'{head} role="img" aria-label="{stem}" class="figure">{rest}'.rstrip()


def _figure(stem: str, svg: bytes, files: Sequence[str],
            captions: Mapping[str, str] | None = None,
            tables: Mapping[str, str] | None = None) -> dict[str, Any]:
    """What the template needs of one figure: its inline SVG, caption (from ``captions``
    when given, else the report's) and files: its own, and the table it shares with
    other figures (``tables[stem]``) where that was written."""
    text = caption(stem) if captions is None else captions[stem]
    shared = (tables or {}).get(stem)
    return {"stem": stem, "caption": text, "svg": inline_svg(svg, stem),
            "files": [f for f in files if f.rsplit(".", 1)[0] == stem or f == shared]}


def _design_groups(resolved: Mapping[str, Any]) -> list[dict[str, Any]]:
    """The resolved design as tables: top-level values, then one table per section."""
    top = [{"key": k, "value": _value(v), "unit": key_unit(k)}
           for k, v in resolved.items() if not isinstance(v, dict)]
    groups = [{"name": "design", "rows": top}] if top else []
    for name, table in resolved.items():
        if isinstance(table, dict):
            rows = [{"key": k, "value": _value(v), "unit": key_unit(k)}
                    for k, v in table.items()]
            groups.append({"name": f"[{name}]", "rows": rows})
    return groups


def html_report(resolved: Mapping[str, Any] | None, markdown: str,
                figures: Sequence[tuple[str, bytes]], files: Sequence[str], *,
                figures_drawn: bool = True, captions: Mapping[str, str] | None = None,
                lead: str | None = None, command: str = "wheeliso analyze",
                tables: Mapping[str, str] | None = None) -> str:
    """The text of ``report.html``.

    Parameters
    ----------
    resolved : mapping, optional
        The design as resolved (``summary.json``'s ``provenance.design_resolved``): the
        section "Design as resolved", when given.
    markdown : str
        ``summary.md``.
    figures : sequence of (stem, SVG bytes)
        The figures in report order, each held inline (:func:`inline_svg`).
    files : sequence of str
        Every other file the run writes beside the report (linked).
    figures_drawn : bool
        ``False`` for a run without figures (``--no-figures``): the section "Figures"
        says so instead.
    captions : mapping, optional
        The caption of each figure by stem (default: the analysis report's,
        :mod:`wheeliso.io.reports.captions`); ``lead`` the line under the title and
        ``command`` the command named by a run without figures (another report's).
    tables : mapping, optional
        The CSV a figure shares with other figures, by stem (``spectra.csv`` beside
        ``spectra_force`` and ``spectra_moment``): linked under each of them.
    """
    page = HtmlPage(resolved, markdown, captions=captions, lead=lead, command=command,
                    tables=tables)
    return page.render(figures, files, figures_drawn=figures_drawn)


class HtmlPage:
    """:func:`html_report` in two steps: what needs neither the figures nor the list of
    files (importing Jinja2 and markdown-it, the Markdown rendered, the template
    compiled) when made, the page when :meth:`render` is given them. The report makes it
    while its figures are being drawn, so that this work is not left until they are
    (the same text as :func:`html_report`'s)."""

    def __init__(self, resolved: Mapping[str, Any] | None, markdown: str, *,
                 captions: Mapping[str, str] | None = None, lead: str | None = None,
                 command: str = "wheeliso analyze",
                 tables: Mapping[str, str] | None = None) -> None:
        from jinja2 import Environment, StrictUndefined
        from markdown_it import MarkdownIt

        md = MarkdownIt("commonmark", {"html": False}).enable("table")
        self.title, parts = _markdown_sections(markdown, md)
        self.taken: set[str] = {"contents"}
        self.sections = [_Section(_slug(t, self.taken), t, "markdown", html=md.render(b))
                         for t, b in parts]
        if resolved:
            self.sections.append(_Section(_slug("Design as resolved", self.taken),
                                          "Design as resolved", "design",
                                          groups=_design_groups(resolved)))
        self.captions, self.command, self.tables = captions, command, tables
        self.lead = lead or ("Everything summary.md and summary.json hold, with the "
                             "figures; written by wheeliso analyze.")
        pkg = resources.files("wheeliso").joinpath("io", "reports", "templates")
        env = Environment(autoescape=True, undefined=StrictUndefined,
                          keep_trailing_newline=True)
        self.template = env.from_string(pkg.joinpath("report.html.j2").read_text("utf-8"))
        self.stylesheet = pkg.joinpath("report.css").read_text("utf-8")

    def render(self, figures: Sequence[tuple[str, bytes]], files: Sequence[str], *,
               figures_drawn: bool = True) -> str:
        """The page with ``figures`` and ``files`` (:func:`html_report`'s arguments)."""
        taken = set(self.taken)
        sections = list(self.sections)
        if figures:
            figs = [_figure(stem, svg, files, self.captions, self.tables)
                    for stem, svg in figures]
            sections.append(_Section(_slug("Figures", taken), "Figures", "figures",
                                     figures=figs))
        elif not figures_drawn:
            sections.append(_Section(_slug("Figures", taken), "Figures", "markdown", html=(
                f"<p>No figures: this run was made with <code>{escape(self.command)} "
                "--no-figures</code>. The data behind each figure is in its CSV (section "
                "Files).</p>")))
        sections.append(_Section(_slug("Files", taken), "Files", "files", files=list(files)))
        return self.template.render(title=self.title, lead=self.lead,
                                    version=__version__, sections=sections,
                                    stylesheet=self.stylesheet)
