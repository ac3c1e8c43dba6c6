"""Reading a user's input file: the one reader of every design, study, CSV and deck file.

Every file a user names (the design file, a study file, a harmonic table, a broadband PSD,
a speed profile, a Nastran deck) is read by :func:`read_input`, which

* reads regular files only: a symbolic link, a folder, a FIFO, a device, a socket or a
  missing file is refused by name, and nothing is opened that could block (the file is
  opened non-blocking and without following a link, and checked again once open, so a
  FIFO or a link swapped in cannot hang the run or redirect it);
* reads at most the size bound of the file's kind (:data:`INPUT_KINDS`): a larger file is
  refused from its size, and a file that reports no size (``/proc``) is read only up to
  its bound plus one byte;
* decodes UTF-8, a byte-order mark accepted, and names the encoding when the bytes are not
  UTF-8 (or hold NUL characters: UTF-16).

:func:`read_toml` adds the bounds of a TOML document, checked before the parser sees it:
arrays and inline tables nest at most :data:`MAX_TOML_DEPTH` deep and no string, key or
bare word is longer than :data:`MAX_TOML_STRING` characters.

Errors are one line naming the file and its kind; they never quote the file's content
(a TOML parser's message keeps its place, line and column, and drops the key it names).
docs/input.md ("What wheeliso refuses, and why") is generated from the data here
(``python docs/make_refusals.py``).

Symbolic links are never followed as the file itself: a folder from someone else can hold
``data.csv -> ~/.ssh/id_rsa``, and wheeliso reads no link it did not make (the user names
the file itself). The folders on the way to a file named on the command line are the
user's own path and may be links (a home folder often is). A file a design file names
(``harmonics_csv``, ``broadband_psd_csv``, ``profile_csv``, ``bdf``, ``table``) is found
by :func:`wheeliso.io.designfile.values.named_file`: a relative path inside the design
file's folder, with no ``..`` and no symbolic link among its folders below it.
"""

from __future__ import annotations

import errno
import hashlib
import os
import re
import stat
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from wheeliso.errors import InputError, quoted, toml_message

__all__ = ["BROADBAND_PSD", "DESIGN_FILE", "HARMONIC_TABLE", "INPUT_KINDS", "MAX_QUOTED_PATH",
           "MAX_TOML_DEPTH", "MAX_TOML_STRING", "MODULUS_TABLE", "NASTRAN_DECK", "REFUSALS",
           "SPEED_PROFILE", "STUDY_FILE", "TEST_RECORD", "InputFile", "InputKind",
           "check_toml_text", "label", "open_input", "read_input", "read_toml"]


@dataclass(frozen=True)
class InputKind:
    """A kind of input file: its name in messages, format, size bound and the reason."""

    name: str
    format: str
    max_bytes: int
    constant: str
    reason: str


DESIGN_FILE = InputKind(
    "design file", "TOML", 1_000_000, "MAX_FILE_BYTES",
    "a design file is a few kB (the largest shipped one has 7 kB); a harmonic table or "
    "PSD given inline has its own row bound")
STUDY_FILE = InputKind(
    "study file", "TOML", 1_000_000, "MAX_FILE_BYTES",
    "a study file is a [study] table and its parameters: the shipped ones have under 3 kB, "
    "comments included")
HARMONIC_TABLE = InputKind(
    "harmonic table", "CSV", 1_000_000, "MAX_TABLE_BYTES",
    "1000 rows (MAX_HARMONICS) of seven numbers take under 200 kB")
BROADBAND_PSD = InputKind(
    "broadband PSD", "CSV", 20_000_000, "MAX_PSD_BYTES",
    "100 000 rows (MAX_PSD_ROWS) of seven numbers take under 20 MB")
SPEED_PROFILE = InputKind(
    "speed profile", "CSV", 1_000_000, "MAX_PROFILE_BYTES",
    "10 000 rows (MAX_PROFILE_ROWS) of two numbers take under 500 kB")
MODULUS_TABLE = InputKind(
    "modulus table", "CSV", 1_000_000, "MAX_MODULUS_TABLE_BYTES",
    "1000 rows (MAX_MODULUS_ROWS) of three numbers take under 100 kB; a dynamic test "
    "measures tens of frequencies")
NASTRAN_DECK = InputKind(
    "Nastran deck", "Nastran bulk data", 10_000_000, "MAX_DECK_BYTES",
    "a deck at MAX_FE_ELEMENTS = 16384 beam elements takes about 1.7 MB in free field "
    "(the exported paper platform: 7 kB for 85 GRIDs and 80 CBARs; a 12-beam one of 16 200 "
    "CBARs: 1.73 MB, read in 0.5 s); 5x leaves room for "
    "comments, while the deck of a whole spacecraft is refused before it is read")
TEST_RECORD = InputKind("test record", "CSV", 100_000_000, "MAX_RECORD_BYTES", "60 s at 5 kHz "
    "(300 000 rows: a time, six loads, a speed; ~15 characters each) take about 40 MB")
#: Every kind of input file, in the order docs/input.md lists them.
INPUT_KINDS: tuple[InputKind, ...] = (DESIGN_FILE, STUDY_FILE, HARMONIC_TABLE, BROADBAND_PSD,
                                      SPEED_PROFILE, MODULUS_TABLE, NASTRAN_DECK, TEST_RECORD)

#: Deepest nesting of arrays and inline tables (and of tables, counting dotted keys) in a
#: design or study file: the deepest key wheeliso reads (a segment of a beam's own fold,
#: ``[[platform.beam.fold.segment]]``) nests 7 levels, counting the document as one and
#: each table and array as one more; Python's TOML parser recurses once per level (50 000
#: levels end in a RecursionError) and takes time as the square of a dotted key's parts
#: (a 50 000-part key: about 100 s).
MAX_TOML_DEPTH = 20
#: Longest string, key or bare word [characters] of a design or study file (PATH_MAX);
#: names have at most 200, and int() refuses an integer of over 4300 digits itself.
MAX_TOML_STRING = 4096
#: Most characters of a path quoted in an error message.
MAX_QUOTED_PATH = 200

#: What every input file is refused for, beside its kind's size bound: (what, the rule,
#: why). docs/input.md ("What wheeliso refuses, and why") lists these rows.
REFUSALS: tuple[tuple[str, str, str], ...] = (
    ("a symbolic link", "the file itself is a link (to a file, a missing file or another "
     "link): refused by name, its target neither read nor named; the file is opened "
     "without following a link (O_NOFOLLOW), so a link swapped in after the check is "
     "refused too", "a folder from someone else can hold data.csv -> ~/.ssh/id_rsa; "
     "wheeliso reads no link it did not make: name the file itself"),
    ("a file a design file names, outside its folder", "harmonics_csv, "
     "broadband_psd_csv, profile_csv, platform.bdf and platform.material.table: a "
     "relative path inside the design file's folder, no .. part and no symbolic link "
     "among its folders; an absolute path is refused naming the key (copy the file next "
     "to the design file)",
     "a design file from someone else naming /home/u/.aws/credentials or "
     "../../.ssh/id_rsa would make wheeliso read the user's secrets"),
    ("anything but a regular file", "a folder, a FIFO (named pipe), a character or block "
     "device, a socket and a missing file are each refused by name", "a FIFO blocks its "
     "reader forever and /dev/zero never ends; the kind is checked before the file is "
     "opened and again once it is open (non-blocking), so a file swapped in meanwhile "
     "cannot hang the run"),
    ("a file over its kind's size bound", "refused from its size; a file that reports "
     "none (/proc) is read only to the bound plus one byte", "memory stays bounded "
     "whatever the file"),
    ("text that is not UTF-8", "the error names the byte and the encoding expected; a "
     "byte-order mark is accepted in every kind", "the files are text; a BOM is what "
     "some editors write first"),
    ("NUL characters", "refused (UTF-16 text holds them)", "no input is binary"),
    ("TOML nested too deep", f"arrays, inline tables and the parts of a dotted key at "
     f"most {MAX_TOML_DEPTH} levels (MAX_TOML_DEPTH), checked before parsing",
     "the deepest key wheeliso reads ([[platform.beam.fold.segment]]) nests 7 levels, the "
     "document counted as one; Python's TOML parser recurses per level (50 000 levels end "
     "in a RecursionError) and takes time as the square of a dotted key's parts (a "
     "50 000-part key: about 100 s)"),
    ("long TOML strings, keys and words", f"at most {MAX_TOML_STRING} characters "
     "(MAX_TOML_STRING), checked before parsing", "the longest path Linux accepts; names "
     "are at most 200 characters"),
    ("a file of another kind", "a CSV whose header names none of its kind's columns, a "
     "deck none of whose lines starts with BEGIN BULK or a card wheeliso reads: refused "
     "without quoting any of it", "a password file or a process environment given by "
     "mistake must not reach a terminal or a log"),
    ("a bad cell, header or field", "named by row and column (a header shown only when it "
     "is one of the kind's column names), its text described, not quoted (\"7 characters "
     "that are not a number\"), unless it holds only the characters of a number (digits, sign, "
     "point, exponent letter, blanks: \"1.2.3\" is shown); a TOML error keeps its line "
     "and column, not the key it names", "a file given by mistake may hold a secret: "
     "its first characters must not reach a terminal or a CI log"),
    ("an id defined twice in a deck", "a GRID, element (CBAR, CBEAM, RBE2, CONM2), "
     "property (PBAR, PBEAM, PBEAML) or material (MAT1) id: the error names the id and "
     "both lines", "which of the two a reader keeps is not defined: the model would "
     "depend on the reader"),
)

_CHUNK = 1 << 16


@dataclass(frozen=True)
class InputFile:
    """The bytes of an input file, as read once, and their text."""

    path: Path
    raw: bytes
    text: str

    @property
    def sha256(self) -> str:
        """The SHA-256 of the bytes read (the provenance's design-file hash)."""
        return hashlib.sha256(self.raw).hexdigest()


def label(path: str | Path, kind: InputKind) -> str:
    """``design file '/path/x.toml'``: how messages name an input file."""
    return f"{kind.name} {quoted(str(path), MAX_QUOTED_PATH)}"


_KINDS = {stat.S_IFDIR: "a folder", stat.S_IFIFO: "a FIFO (named pipe)",
          stat.S_IFCHR: "a character device", stat.S_IFBLK: "a block device",
          stat.S_IFSOCK: "a socket"}


def _not_regular(mode: int) -> str | None:
    """What a file of ``mode`` is, when it is not a regular file."""
    return None if stat.S_ISREG(mode) else _KINDS.get(stat.S_IFMT(mode), "a special file")


def _os_error(exc: OSError, p: Path, name: str) -> InputError:
    """The one-line message of an OSError met while opening ``p``."""
    if exc.errno == errno.ELOOP:
        if os.path.islink(p):  # O_NOFOLLOW met a link swapped in after the check
            return _link(name)
        return InputError(f"{name}: its path passes through a symbolic link loop")
    if exc.errno == errno.ENOENT:
        return InputError(f"{name} does not exist")
    if exc.errno == errno.ENOTDIR:
        return InputError(f"{name} does not exist (a part of its path is a file, not a "
                          "folder)")
    if exc.errno in (errno.EACCES, errno.EPERM):
        return InputError(f"{name} is not readable: permission denied")
    if exc.errno == errno.ENAMETOOLONG:
        return InputError(f"{name}: the path is too long for the file system")
    if exc.errno == errno.ENXIO:  # a socket, or a device without its driver
        return InputError(f"{name} is not a regular file (a socket or a device)")
    return InputError(f"{name} cannot be read ({exc.strerror})")


def _link(name: str) -> InputError:
    return InputError(f"{name} is a symbolic link; wheeliso reads no link it did not make: "
                      "name the file itself (or put a copy of it in the link's place)")


def _refuse_kind(what: str, name: str, kind: InputKind) -> InputError:
    if what == "a folder":
        return InputError(f"{name} is a folder, not a {kind.name}")
    return InputError(f"{name} is {what}, not a {kind.name}: wheeliso reads regular files "
                      "only")


def _too_big(name: str, size: str, kind: InputKind) -> InputError:
    return InputError(f"{name} has {size} bytes; a {kind.name} has at most "
                      f"{kind.max_bytes} ({kind.constant})")


def _problem(st: os.stat_result, name: str, kind: InputKind) -> InputError | None:
    what = _not_regular(st.st_mode)
    if what:
        return _refuse_kind(what, name, kind)
    return _too_big(name, str(st.st_size), kind) if st.st_size > kind.max_bytes else None


def open_input(p: Path, kind: InputKind, name: str) -> int:
    """A descriptor of the regular file ``p`` of ``kind`` (``name`` in messages), opened
    without following a link, its kind and size checked before and after opening."""
    try:
        st = os.lstat(p)  # classify first: a link, a device or a FIFO is never opened
    except (OSError, ValueError) as exc:
        if isinstance(exc, ValueError):  # a NUL in the path
            raise InputError(f"{name}: a path cannot hold NUL characters") from None
        raise _os_error(exc, p, name) from None
    if stat.S_ISLNK(st.st_mode):
        raise _link(name)
    if err := _problem(st, name, kind):
        raise err
    flags = os.O_RDONLY | sum(getattr(os, f"O_{f}", 0) for f in
                              ("NONBLOCK", "CLOEXEC", "NOCTTY", "BINARY", "NOFOLLOW"))
    try:
        fd = os.open(p, flags)
    except OSError as exc:
        raise _os_error(exc, p, name) from None
    if err := _problem(os.fstat(fd), name, kind):  # what was opened: the path may change
        os.close(fd)
        raise err
    return fd


def read_input(path: str | Path, kind: InputKind) -> InputFile:
    """Read the input file ``path`` of ``kind`` (module docstring): its bytes and text.

    Raises
    ------
    InputError
        One line naming the file and its kind: not a regular file (which kind it is),
        missing, unreadable, larger than ``kind.max_bytes``, not UTF-8, holding NULs.
    """
    p = Path(path)
    name = label(p, kind)
    with os.fdopen(open_input(p, kind, name), "rb", buffering=0) as f:
        chunks: list[bytes] = []
        total = 0
        while total <= kind.max_bytes:
            try:
                chunk = f.read(min(_CHUNK, kind.max_bytes + 1 - total))
            except OSError as exc:
                raise InputError(f"{name} cannot be read ({exc.strerror})") from None
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
    if total > kind.max_bytes:
        raise _too_big(name, f"more than {kind.max_bytes}", kind)
    raw = b"".join(chunks)
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"{name}: not UTF-8 text (byte {exc.start}); a {kind.name} must be "
                         f"UTF-8 {kind.format}") from None
    if "\x00" in text:
        raise InputError(f"{name} holds NUL characters, so it is not text; a {kind.name} "
                         f"must be UTF-8 {kind.format} (UTF-16 is not read)")
    return InputFile(path=p, raw=raw, text=text)


# ------------------------------------------------------------------------------- TOML
_TOKEN = re.compile(r"""#[^\n]*|\"\"\"|'''|"|'|[\[\]{}=,\n]|[^\s\[\]{}=,#"']+""")
_STRING_END = {
    '"""': re.compile(r'(?:[^"\\]|\\.|"(?!""))*"""("{0,2})', re.DOTALL),
    "'''": re.compile(r"(?:[^']|'(?!''))*'''('{0,2})"),
    '"': re.compile(r'(?:[^"\\\n]|\\.)*"'),
    "'": re.compile(r"[^'\n]*'"),
}
_DEEP = "(MAX_TOML_DEPTH; the deepest design-file key nests 7)"


def check_toml_text(text: str, name: str) -> None:
    """Refuse a TOML text nesting arrays or inline tables more than
    :data:`MAX_TOML_DEPTH` deep, a dotted key of more than :data:`MAX_TOML_DEPTH` parts,
    or a string, key or bare word longer than :data:`MAX_TOML_STRING` characters, before
    the parser reads it (it recurses per level and slows down with the parts of a key).
    A text this scan cannot follow (an unterminated string) is left to the parser, which
    reports it."""
    open_: list[str] = []  # "h" (a table header), "[" (an array), "{" (an inline table)
    key = True  # at a key: a statement's start, in a header, after { or , in { }
    parts = 1
    i = 0
    while (m := _TOKEN.search(text, i)) is not None:
        tok, i = m.group(), m.end()
        length = 0
        if tok == "\n":
            if not open_:
                key, parts = True, 1
        elif tok[0] == "#":
            pass
        elif tok in _STRING_END:
            end = _STRING_END[tok].match(text, i)
            if end is None:
                return  # unterminated: the parser says where
            length, i = end.end() - i - len(tok), end.end()
        elif tok in ("[", "{"):
            header = tok == "[" and key and (not open_ or open_[-1] == "h")
            open_.append("h" if header else tok)
            if len(open_) > MAX_TOML_DEPTH:
                raise InputError(f"{name}: arrays and inline tables nest more than "
                                 f"{MAX_TOML_DEPTH} levels deep at line {_line(text, m)} "
                                 f"{_DEEP}")
            if not header:
                key, parts = tok == "{", 1
        elif tok in ("]", "}"):
            if open_:
                open_.pop()
            key = False
        elif tok in ("=", ","):
            key, parts = tok == "," and bool(open_) and open_[-1] == "{", 1
        else:
            length = len(tok)
            if key:
                parts += tok.count(".")
                if parts > MAX_TOML_DEPTH:
                    raise InputError(f"{name}: a dotted key of more than {MAX_TOML_DEPTH} "
                                     f"parts at line {_line(text, m)}: tables and keys nest "
                                     f"more than {MAX_TOML_DEPTH} levels deep {_DEEP}")
        if length > MAX_TOML_STRING:
            raise InputError(f"{name}: line {_line(text, m)} holds a string, key or value of "
                             f"{length} characters; at most {MAX_TOML_STRING} "
                             "(MAX_TOML_STRING)")


def _line(text: str, m: re.Match[str]) -> int:
    return text.count("\n", 0, m.start()) + 1


def _depth(data: dict[str, Any]) -> int:
    """The nesting depth of a parsed document (tables and arrays), without recursion."""
    deepest = 0
    stack: list[tuple[Any, int]] = [(data, 1)]
    while stack:
        node, d = stack.pop()
        deepest = max(deepest, d)
        if d > MAX_TOML_DEPTH:
            return d
        children = node.values() if isinstance(node, dict) else node
        stack.extend((c, d + 1) for c in children if isinstance(c, dict | list))
    return deepest


def read_toml(path: str | Path, kind: InputKind) -> tuple[dict[str, Any], InputFile]:
    """The TOML document of the input file ``path`` and the file as read
    (:func:`read_input`, :func:`check_toml_text`, then the parser; its depth, dotted keys
    counted, is checked again)."""
    f = read_input(path, kind)
    name = label(f.path, kind)
    check_toml_text(f.text, name)
    try:
        data = tomllib.loads(f.text)
    except RecursionError:  # pragma: no cover - check_toml_text bounds the nesting
        raise InputError(f"{name}: nests too deep (MAX_TOML_DEPTH = {MAX_TOML_DEPTH})"
                         ) from None
    except ValueError as exc:  # TOMLDecodeError, or int() past 4300 digits
        raise InputError(f"{name}: not valid TOML: {toml_message(str(exc))}") from None
    if _depth(data) > MAX_TOML_DEPTH:
        raise InputError(f"{name}: tables and keys nest more than {MAX_TOML_DEPTH} levels "
                         f"deep {_DEEP}")
    return data, f
