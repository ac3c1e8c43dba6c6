"""Text from the user (a design's, fold's, material's or law's name, a record file's
name, a path) as the outputs show it: the label rule every such name is checked by at
its key, and its escape for Markdown. Every layer's writers use these (identify's as the
design-file reader's), hence their place in the lowest layer.

:func:`check_text`: one printable line of 1 to ``longest`` characters not starting like
a spreadsheet formula (:data:`FORMULA_STARTS`).

:func:`md_text` and :func:`md_code`: the text in ``summary.md``, ``compare.md`` and
``identification.md`` shown as written by any CommonMark renderer (report.html's
markdown-it, GitHub's), never read as Markdown or raw HTML. Every summary writer
(``wheeliso.io.reports.*summary*``, the isolators' words of
:mod:`wheeliso.io.designfile.isolators`) puts such text through :func:`md_text` (running
text and table cells) or :func:`md_code` (a code span); the text wheeliso writes itself
goes in as it is. Only the characters that would start Markdown there are escaped
(CommonMark 0.31, 2.4: a backslash before ASCII punctuation shows it as written), so a
plain name such as ``Zhou & Li (2012) MWA on folded-beam platform`` is written unchanged
and ``A<B> & C`` is written ``A\\<B> & C``.

:func:`shown_path`: a path (an explicit ``--out``) as a terminal line shows it, every
unprintable character by its escape (the command line's and the study command's
"wrote ..." lines, the log lines).
"""

from __future__ import annotations

import re
from typing import Any

from wheeliso.errors import InputError, excerpt, quoted

__all__ = ["FORMULA_STARTS", "check_text", "md_text", "md_code", "one_line", "shown_path"]

#: First characters a spreadsheet reads as the start of a formula (OWASP, "CSV
#: injection": ``=cmd|' /C calc'!A0`` runs a program when the CSV is opened): a label
#: written into the CSVs (a design's ``name``, a compared law's) may not start with one.
FORMULA_STARTS = ("=", "+", "-", "@")


def check_text(value: str, key: str, longest: int) -> str:
    """The string ``value`` as a label the reports and CSVs show: one printable line of
    1 to ``longest`` characters (no escape sequence reaches a terminal) that does not
    start with one of :data:`FORMULA_STARTS`; otherwise a one-line
    :class:`~wheeliso.errors.InputError` naming ``key``."""
    if not value.strip() or len(value) > longest or not value.isprintable():
        raise InputError(f"{key} must be one printable line of 1 to {longest} "
                         f"characters, got {len(value)} characters: {value[:40]!r}")
    if value.lstrip().startswith(FORMULA_STARTS):
        raise InputError(f"{key} = {quoted(value)} starts with {value.lstrip()[0]!r}, "
                         "which a spreadsheet opening the CSV files it labels reads as a "
                         f"formula; allowed: a label not starting with {' '.join(FORMULA_STARTS)}"
                         " (e.g. 'case -10 C' for '-10 C case')")
    return value


#: Characters escaped wherever they stand: a backslash, a code span, a table cell's end.
_ALWAYS = frozenset("\\`|")
#: Delimiters of emphasis and (GFM) strikethrough: inert between two blanks, which neither
#: opens nor closes a span (CommonMark 6.2, "flanking"), e.g. ``sqrt(2)/120 * R1``.
_FLANKED = frozenset("*_~")

#: An entity or numeric character reference (CommonMark 6.2): ``&amp;`` would show as
#: ``&``, so its ``&`` is escaped; an ``&`` before anything else is text.
_ENTITY = re.compile(r"&(?:#[0-9]{1,7}|#[xX][0-9a-fA-F]{1,6}|[A-Za-z][A-Za-z0-9]{0,31});")

#: A line starting like a heading, a block quote, a list item or a setext underline.
_BLOCK_START = re.compile(r"[#>+=-]|[0-9]{1,9}[.)]")


def _active(s: str, i: int) -> bool:
    """Whether ``s[i]`` would start Markdown or HTML in running text."""
    ch, nxt = s[i], s[i + 1:i + 2]
    if ch in _ALWAYS:
        return True
    if ch in _FLANKED:
        prev = s[i - 1] if i > 0 else ""  # an end: the text around it is not known
        if prev == " " and nxt == " ":
            return False
        # inside a word ``_`` is text (CommonMark 6.2: ``a_b_c``); ``*`` and ``~`` are not
        return not (ch == "_" and prev.isalnum() and nxt.isalnum())
    if ch == "<":  # raw HTML, an HTML comment, an autolink
        return nxt.isascii() and (nxt.isalpha() or nxt in "/!?")
    if ch == "&":
        return _ENTITY.match(s, i) is not None
    if ch == "]":  # an inline link or image, a reference or its definition
        return nxt in ("(", "[", ":")
    return False


def one_line(s: str) -> str:
    """``s`` on one printable line: runs of white space one blank, any other character
    that is not printable (an escape sequence in a file's name) written as its escape."""
    s = " ".join(s.split())
    if s.isprintable():
        return s
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii")
                   for c in s)


def md_text(s: str) -> str:
    """``s`` on one printable line (:func:`one_line`), escaped where it would start
    Markdown or raw HTML, so that a CommonMark renderer shows it as written."""
    s = one_line(s)
    out = ["\\" + ch if _active(s, i) else ch for i, ch in enumerate(s)]
    start = _BLOCK_START.match(s)
    if start:  # the text may begin a line: escape the punctuation that would open a block
        j = start.end() - 1
        out[j] = "\\" + s[j]
    return "".join(out)


def md_code(s: str) -> str:
    """``s`` on one line as a code span (shown as written, no escape needed): fenced by
    one backtick more than the longest run of backticks in it (CommonMark 6.1); not for
    a table cell, where ``|`` ends the cell even inside a code span."""
    s = one_line(s)
    fence = "`" * (max((len(r) for r in re.findall("`+", s)), default=0) + 1)
    pad = " " if s.startswith("`") or s.endswith("`") else ""
    return f"{fence}{pad}{s}{pad}{fence}"


def shown_path(path: Any) -> str:
    """``path`` as a line on the terminal shows it: as given when printable, else with
    every character that is not (an escape sequence in an explicit ``--out``) written as
    its escape (:func:`~wheeliso.errors.excerpt`, never cut), so none reaches the
    terminal."""
    text = str(path)
    return text if text.isprintable() else excerpt(text, 10 * len(text))
