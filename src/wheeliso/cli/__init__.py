"""Command line: ``wheeliso analyze [CONFIG.toml] [--out DIR]``, ``wheeliso init-config
[--from DESIGN]``, ``wheeliso export DESIGN --mat FILE``, ``wheeliso presets [NAME]`` and
``wheeliso compare A.toml B.toml ... [--out DIR]``, ``wheeliso structure convert|show``
and ``wheeliso identify TEST [--out DIR]``.

Thin: parses, calls the library, writes files through :class:`wheeliso.io.outfolder.folder.
OutputFolder` (manifest, lock, all-or-nothing swap). Invalid input ends with a one-line
message naming the parameter and exit status 2, before anything is written.
"""

from __future__ import annotations

import argparse
import gc
import signal
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path

from wheeliso.cli.analyze import _analyze
from wheeliso.cli.commands import _export, _init_config, _presets, _recover, _study
from wheeliso.cli.compare import run_compare
from wheeliso.cli.identify import run_identify
from wheeliso.cli.parser import _parser, _unrecognized, signed_values
from wheeliso.cli.structure import run_structure
from wheeliso.cli.terminal import (
    EXIT_CRITERIA,
    EXIT_INPUT,
    EXIT_INTERNAL,
    EXIT_OK,
    Interrupted,
    _check_arguments_text,
    _logging,
    _one_line,
    _printable_stdout,
    _show_warning,
    _signals,
    log,
)
from wheeliso.cli.threads import blas_policy
from wheeliso.errors import InputError

__all__ = ["main", "command", "EXIT_OK", "EXIT_CRITERIA", "EXIT_INPUT", "EXIT_INTERNAL"]


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``wheeliso`` command; returns the exit status."""
    args_list = signed_values(list(sys.argv[1:] if argv is None else argv))
    parser = _parser()
    args, unknown = parser.parse_known_args(args_list)
    if unknown:
        _unrecognized(parser, args.command, unknown)
    with _logging(args), _signals(), warnings.catch_warnings(), _printable_stdout():
        warnings.showwarning = _show_warning
        try:
            _check_arguments_text(args_list)
            with blas_policy():  # one BLAS thread unless told otherwise (cli/threads.py)
                return _dispatch(args, args_list)
        except InputError as exc:
            log.error("%s", _one_line(str(exc)))
            return EXIT_INPUT
        except Interrupted as exc:
            name = signal.Signals(exc.signum).name
            log.error("interrupted by %s; no partial output was left", name)
            return 128 + exc.signum
        except Exception as exc:  # a bug: one line, the traceback only with -v
            log.debug("traceback of the internal error:", exc_info=True)
            log.error("internal error: %s: %s (please report it; -v prints the traceback)",
                      type(exc).__name__, _one_line(str(exc)))
            return EXIT_INTERNAL


def command() -> int:
    """The ``wheeliso`` command and ``python -m wheeliso``: :func:`main` on ``sys.argv``,
    then the process ends without collecting what the run left behind (``gc.freeze``
    before the interpreter's last collection). Every file is written and closed when
    :func:`main` returns (the output folder is swapped in before), and every ``atexit``
    handler still runs; only the freeing of memory the operating system takes back
    anyway is skipped. Collecting a report's matplotlib figures at exit took about 0.25 s
    of a short example's 3 s wall time (issue 28; measured with and without, the 2-core
    machine). Not for a caller that goes on: use :func:`main` there."""
    code = main()
    gc.freeze()
    return code


def _dispatch(args: argparse.Namespace, args_list: list[str]) -> int:
    """The command's function and its exit status."""
    if args.command == "init-config":
        return _init_config(Path(args.path), force=args.force, argv=args_list,
                            source=args.source, template=args.template)
    if args.command == "export":
        return _export(args, args_list)
    if args.command == "presets":
        return _presets(args.name)
    if args.command == "study":
        return _study(args, args_list)
    if args.command == "recover":
        return _recover(args)
    if args.command == "compare":
        return run_compare(args, args_list)
    if args.command == "structure":
        return run_structure(args, args_list)
    if args.command == "identify":
        return run_identify(args, args_list)
    return _analyze(args, args_list)
