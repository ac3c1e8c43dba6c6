"""The command line's terminal side: exit statuses, one-line messages, logging to
stderr above the progress bar, signals that unwind (see :mod:`wheeliso.cli`)."""

from __future__ import annotations

import argparse
import logging
import signal
import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from types import FrameType
from typing import Any

from wheeliso.errors import InputError
from wheeliso.user_text import one_line, shown_path

EXIT_OK = 0
EXIT_CRITERIA = 1
EXIT_INPUT = 2
EXIT_INTERNAL = 3

_EXIT_COMMON = """\
  2    bad input: design file, option or output folder; one line on stderr names it,
       and nothing is written
  3    internal error (a bug: please report it; -v prints the traceback)
  130  interrupted (SIGINT, Ctrl-C): no partial output
  143  terminated (SIGTERM): no partial output
"""
#: The exit statuses of ``wheeliso`` and ``analyze`` (the only command with --strict).
_EXIT_TEXT = """exit status:
  0    success (criteria verdicts do not change it unless --strict)
  1    analyze --strict and at least one design criterion fails (on any model the
       verdict counts: criteria.apply_to)
""" + _EXIT_COMMON
#: The exit statuses of the other commands.
_EXIT_PLAIN = "exit status:\n  0    success\n" + _EXIT_COMMON

log = logging.getLogger("wheeliso")


def end_of_run(args: argparse.Namespace, out: Any, removed: Sequence[str], table: str,
               written: Sequence[str], failed: Sequence[str], report: str) -> int:
    """The end of a run that wrote a report into ``out`` (``analyze``, ``compare``): the
    outputs of an earlier run it removed (logged), the short ``table`` and the files
    ``written`` (unless ``--quiet``), and the exit status: :data:`EXIT_CRITERIA` with
    ``--strict`` when ``failed`` names what fails (logged, pointing to ``report``)."""
    if removed:
        log.info("removed outputs of an earlier run that this one did not write: %s",
                 ", ".join(removed))
    if not args.quiet:
        print(table)
        print(f"wrote {shown_path(out)}/: {', '.join(written)}")
    if failed and args.strict:
        log.error("--strict: design criteria fail: %s (see %s)", "; ".join(failed),
                  out / report)
        return EXIT_CRITERIA
    return EXIT_OK


class Interrupted(BaseException):
    """SIGINT or SIGTERM arrived: unwind, clean up, exit ``128 + signum``."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


#: Longest error line [characters]: values in it are already quoted short
#: (wheeliso.errors.quoted); this bounds whatever else a message holds.
MAX_MESSAGE = 2000
def _check_arguments_text(arguments: Sequence[str]) -> None:
    """Refuse, before anything runs, an argument the locale could not decode (a C locale
    without UTF-8 mode decodes the bytes of a non-ASCII name as surrogates): its path
    cannot be written into the outputs' UTF-8 records."""
    for a in arguments:
        try:
            a.encode("utf-8")
        except UnicodeEncodeError:
            raise InputError(
                f"argument {ascii(a)[:80]} is not text in this system's file-name encoding "
                f"({sys.getfilesystemencoding()}, from the locale); run wheeliso under a UTF-8 "
                "locale (LC_ALL=C.UTF-8) or with PYTHONUTF8=1") from None


@contextmanager
def _printable_stdout() -> Iterator[None]:
    """Print what the terminal's encoding cannot show as escapes (\\xe9), not as a crash
    after the run: stdout under LC_ALL=C or PYTHONIOENCODING=ascii."""
    out = sys.stdout
    errors = getattr(out, "errors", None)
    reconfigure = getattr(out, "reconfigure", None)
    if reconfigure is None or errors in (None, "backslashreplace"):
        yield
        return
    reconfigure(errors="backslashreplace")
    try:
        yield
    finally:
        reconfigure(errors=errors)


def _one_line(text: str) -> str:
    """``text`` as one printable line of at most :data:`MAX_MESSAGE` characters."""
    text = one_line(text)
    if len(text) > MAX_MESSAGE:
        text = f"{text[:MAX_MESSAGE]}... (cut at {MAX_MESSAGE} of {len(text)} characters)"
    return text


class _Formatter(logging.Formatter):
    def format(self, record: logging.LogRecord) -> str:
        # a path in the message (--out) as the "wrote" line shows it: no escape sequence
        text = f"wheeliso: {record.levelname.lower()}: {shown_path(record.getMessage())}"
        if record.exc_info:  # each line of the traceback by the same rule (a value in it)
            text += "\n" + "\n".join(shown_path(line) for line in
                                     self.formatException(record.exc_info).splitlines())
        return text


class _BarAwareHandler(logging.StreamHandler):
    """Writes log lines above a running tqdm bar instead of through it."""

    def emit(self, record: logging.LogRecord) -> None:
        try:
            from tqdm import tqdm

            tqdm.write(self.format(record), file=sys.stderr)
        except Exception:  # pragma: no cover - logging must never raise
            self.handleError(record)


@contextmanager
def _logging(args: argparse.Namespace) -> Iterator[None]:
    level = (logging.ERROR if args.quiet else logging.DEBUG if args.verbose
             else logging.WARNING)
    handler = _BarAwareHandler(sys.stderr)
    handler.setFormatter(_Formatter())
    old = (log.level, log.propagate)
    log.addHandler(handler)
    log.setLevel(level)
    log.propagate = False
    try:
        yield
    finally:
        log.removeHandler(handler)
        log.setLevel(old[0])
        log.propagate = old[1]


@contextmanager
def _signals() -> Iterator[None]:
    """SIGINT and SIGTERM unwind as :class:`Interrupted`, so every ``finally`` (staging
    folders, locks) runs; the previous handlers come back afterwards."""

    def handler(signum: int, frame: FrameType | None) -> None:
        raise Interrupted(signum)

    old = {sig: signal.signal(sig, handler) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, h in old.items():
            signal.signal(sig, h)


def _show_warning(message: Warning | str, category: type[Warning], filename: str,
                  lineno: int, file: Any = None, line: str | None = None) -> None:
    """Warnings as one log line on stderr, without the source line."""
    log.warning("%s", _one_line(str(message)))
