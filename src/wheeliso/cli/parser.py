"""The command line's options: one parser, a sub-parser per command, and the hint for
a misspelt option (see :mod:`wheeliso.cli`)."""

from __future__ import annotations

import argparse
import re
from typing import Any

from wheeliso._version import __version__
from wheeliso.cli.compare import compare_parser
from wheeliso.cli.identify import identify_parser
from wheeliso.cli.structure import structure_parser
from wheeliso.cli.terminal import _EXIT_PLAIN, _EXIT_TEXT


def _number(text: str) -> float:
    """An option's number in ASCII decimal: float() also takes "1_0" and non-ASCII digits."""
    from wheeliso.disturbance.csv_rows import decimal_number

    x = decimal_number(text)
    if x is None:
        raise argparse.ArgumentTypeError(f"expected a number in ASCII decimal, got "
                                         f"{text[:40]!r}")
    return x


def _whole(text: str) -> int:
    """An option's whole number in ASCII digits: int() also takes "1_0" and non-ASCII ones."""
    t = text.strip()
    if not re.fullmatch(r"[+-]?[0-9]{1,18}", t):
        raise argparse.ArgumentTypeError(f"expected a whole number in ASCII digits, got "
                                         f"{text[:40]!r}")
    return int(t)


#: The options whose value may be a negative number (a speed of either sign).
_SIGNED = ("--speed",)
_NEGATIVE = re.compile(r"-(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")


def signed_values(argv: list[str]) -> list[str]:
    """``argv`` with ``--speed -3e3`` written ``--speed=-3e3``: argparse reads a token
    starting with ``-`` as an option unless it looks like ``-3000`` or ``-3.5``, so a
    negative speed in exponent form stopped with "expected one argument"."""
    out: list[str] = []
    for tok in argv:
        if out and out[-1] in _SIGNED and _NEGATIVE.fullmatch(tok):
            out[-1] = f"{out[-1]}={tok}"
        else:
            out.append(tok)
    return out


def _parser() -> argparse.ArgumentParser:
    common = argparse.ArgumentParser(add_help=False)
    verbosity = common.add_mutually_exclusive_group()
    verbosity.add_argument("-v", "--verbose", action="store_true",
                           help="log what each stage does and how long it takes")
    verbosity.add_argument("--quiet", action="store_true",
                           help="errors only: no progress bar, no table, no warnings")
    common.add_argument("--force", action="store_true",
                        help="replace files wheeliso did not write, or that were edited "
                        "since (never folders)")
    p = argparse.ArgumentParser(
        prog="wheeliso",
        description="Isolation platforms for spacecraft reaction/momentum wheels.",
        epilog=_EXIT_TEXT, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--version", action="version", version=f"wheeliso {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    _analyze_parser(sub, common)
    compare_parser(sub, common)
    _init_config_parser(sub, common)
    _export_parser(sub, common)
    _study_parser(sub, common)
    _recover_parser(sub)
    structure_parser(sub, common)
    identify_parser(sub, common)
    r = sub.add_parser("presets", epilog=_EXIT_PLAIN,
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       help="list the wheel presets (wheel.preset) with their sources")
    r.add_argument("name", nargs="?", help="show this preset in full, its source block "
                   "included")
    r.set_defaults(verbose=False, quiet=False)  # it prints, writes nothing
    p.wheeliso_commands = sub.choices  # type: ignore[attr-defined]  # for _unrecognized
    return p


def _analyze_parser(sub: Any, common: argparse.ArgumentParser) -> None:
    """The ``analyze`` command's options."""
    a = sub.add_parser("analyze", parents=[common], epilog=_EXIT_TEXT,
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       help="run the analysis of a design and write the report")
    a.add_argument("config", nargs="?", help="design file (TOML); default: the built-in "
                   "Zhou & Li (2012) design")
    a.add_argument("--out", help="output folder (default: named for the job: wheeliso-out "
                   "for the built-in design, wheeliso-out-<design file name> for a design "
                   "file, -<speed>rpm appended with --speed)")
    scale = a.add_mutually_exclusive_group()
    scale.add_argument("--log", action="store_true",
                       help="logarithmic amplitude axes (the default; kept for old scripts)")
    scale.add_argument("--linear", action="store_true", help="linear amplitude axes")
    figs = a.add_mutually_exclusive_group()
    figs.add_argument("--formats", metavar="LIST",
                      help="figure formats, comma-separated, from png, svg, pdf "
                      "(default: png; report.html holds every figure as inline SVG)")
    figs.add_argument("--no-figures", action="store_true",
                      help="draw no figures (the CSV behind each figure is written anyway)")
    a.add_argument("--figure-workers", type=_whole, metavar="N",
                   help="processes drawing the figures at once, forks of this one (default: "
                   "the cores, at most 4; 1: drawn in turn here; Linux only, elsewhere 1)")
    a.add_argument("--speed", type=_number, metavar="RPM",
                   help="spin speed of interest [rpm]: modes there, and the active-control "
                   "study evaluated there (default: the controlled critical speed)")
    a.add_argument("--netcdf", action="store_true",
                   help="also write results.nc: the Campbell diagram and the transmitted "
                   "force and moment as one labelled dataset (needs wheeliso[netcdf])")
    a.add_argument("--strict", action="store_true",
                   help="exit with status 1 when any design criterion fails on a model "
                   "the verdict counts (every model evaluated, unless criteria.apply_to)")


def _init_config_parser(sub: Any, common: argparse.ArgumentParser) -> None:
    """The ``init-config`` command's options."""
    i = sub.add_parser("init-config", parents=[common], epilog=_EXIT_PLAIN,
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       help="write the default design file as a template")
    i.add_argument("path", nargs="?", default="wheeliso.toml",
                   help="file to write (default: %(default)s)")
    which = i.add_mutually_exclusive_group()
    which.add_argument("--template", default="passive",
                       help="which shipped template: passive (default), platform, "
                       "intelligent, harmonics, study (a study file for wheeliso study)")
    which.add_argument("--from", dest="source", metavar="DESIGN",
                       help="write this design file as resolved (every default filled in, a "
                       "harmonic table's rows inline) instead of a commented template")


def _export_parser(sub: Any, common: argparse.ArgumentParser) -> None:
    """The ``export`` command's options."""
    e = sub.add_parser("export", parents=[common], epilog=_EXIT_PLAIN,
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       help="write a design's model for other tools (MATLAB .mat, Nastran "
                       ".bdf)")
    e.add_argument("config", help="design file (TOML)")
    e.add_argument("--mat", metavar="FILE",
                   help="MATLAB file to write: M, C, K, G1, B, Cd, Cv, Ca with the names "
                   "and units of dofs, inputs and outputs")
    e.add_argument("--speed", type=_number, metavar="RPM",
                   help="with --mat: write state-space models at this spin speed instead "
                   "(A, B, C, D of the closed loop and the open-loop plant of a [control] "
                   "design, with named, united signals; docs/control.md)")
    e.add_argument("--bdf", metavar="FILE",
                   help="Nastran bulk data deck to write (SOL 103 modes of a [platform] "
                   "design: GRID, CBAR, PBAR, MAT1, RBE2, CONM2, SPC1, EIGRL)")


def _unrecognized(parser: argparse.ArgumentParser, command: str,
                  unknown: list[str]) -> None:
    """Exit 2 naming the arguments ``command`` does not take, with the nearest option it
    does take for each misspelt one (``--output``: did you mean ``--out``?)."""
    import difflib

    sub = parser.wheeliso_commands[command]  # type: ignore[attr-defined]
    options = [o for action in sub._actions for o in action.option_strings
               if o.startswith("--")]
    hints = []
    for arg in unknown:
        close = difflib.get_close_matches(arg.split("=", 1)[0], options, n=1, cutoff=0.75)
        if arg.startswith("--") and close:
            hints.append(f"{arg}: did you mean {close[0]}?")
    sub.error(f"unrecognized argument{'s' if len(unknown) > 1 else ''}: "
              f"{' '.join(unknown)}" + (f" ({'; '.join(hints)})" if hints else ""))


def _study_parser(sub: Any, common: argparse.ArgumentParser) -> None:
    s = sub.add_parser("study", parents=[common], epilog=_EXIT_PLAIN,
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       help="run a design study (grid, sample, tolerance, optimise) from a "
                       "study file, in parallel on Dask; an interrupted study resumes")
    s.add_argument("study", help="study file (TOML with a [study] table; docs/studies.md)")
    s.add_argument("--out", default="study-out", help="output folder; it keeps the results "
                   "file a rerun resumes from (default: %(default)s)")
    where = s.add_mutually_exclusive_group()
    where.add_argument("--serial", action="store_true",
                       help="evaluate in this process, no Dask")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="an existing Dask scheduler you trust (tcp://host:8786 or "
                       "tls://host:8786; it can run code on this machine); default: a "
                       "LocalCluster on this machine")
    where.add_argument("--workers", type=_whole, metavar="N",
                       help="worker processes of the LocalCluster (default: the cores)")
    s.add_argument("--trust-study-scheduler", action="store_true",
                   help="use the study file's [study] scheduler (refused without this)")
    s.add_argument("--scheduler-timeout", type=_number, metavar="SECONDS",
                   help="give up on a scheduler that does not answer within this time "
                   "(default: 10 s)")
    s.add_argument("--no-figures", action="store_true", help="draw no figure")


def _recover_parser(sub: Any) -> None:
    c = sub.add_parser("recover", epilog=_EXIT_PLAIN,
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       help="finish or undo a run that was killed while writing into a "
                       "folder (the next run into it does this by itself)")
    c.add_argument("folder", help="the output folder")
    c.set_defaults(verbose=False, quiet=False)
