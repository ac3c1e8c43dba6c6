"""Command line: ``wheeliso analyze [CONFIG.toml] [--out DIR]``, ``wheeliso init-config
[--from DESIGN]``, ``wheeliso export DESIGN --mat FILE`` and ``wheeliso presets [NAME]``.

Thin: parses, calls the library, writes files through :class:`wheeliso.io.outfolder.folder.
OutputFolder` (manifest, lock, all-or-nothing swap). Invalid input ends with a one-line
message naming the parameter and exit status 2, before anything is written.
"""

from __future__ import annotations

import argparse
import logging
import re
import signal
import sys
import warnings
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from types import FrameType
from typing import Any

from wheeliso._version import __version__
from wheeliso.errors import InputError

__all__ = ["main", "EXIT_OK", "EXIT_CRITERIA", "EXIT_INPUT", "EXIT_INTERNAL"]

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


class Interrupted(BaseException):
    """SIGINT or SIGTERM arrived: unwind, clean up, exit ``128 + signum``."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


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
    import re

    t = text.strip()
    if not re.fullmatch(r"[+-]?[0-9]{1,18}", t):
        raise argparse.ArgumentTypeError(f"expected a whole number in ASCII digits, got "
                                         f"{text[:40]!r}")
    return int(t)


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
    a.add_argument("--speed", type=_number, metavar="RPM",
                   help="spin speed of interest [rpm]: modes there, and the active-control "
                   "study evaluated there (default: the controlled critical speed)")
    a.add_argument("--netcdf", action="store_true",
                   help="also write results.nc: the Campbell diagram and the transmitted "
                   "force and moment as one labelled dataset (needs wheeliso[netcdf])")
    a.add_argument("--strict", action="store_true",
                   help="exit with status 1 when any design criterion fails on a model "
                   "the verdict counts (every model evaluated, unless criteria.apply_to)")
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
    _study_parser(sub, common)
    _recover_parser(sub)
    r = sub.add_parser("presets", epilog=_EXIT_PLAIN,
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       help="list the wheel presets (wheel.preset) with their sources")
    r.add_argument("name", nargs="?", help="show this preset in full, its source block "
                   "included")
    r.set_defaults(verbose=False, quiet=False)  # it prints, writes nothing
    p.wheeliso_commands = sub.choices  # type: ignore[attr-defined]  # for _unrecognized
    return p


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


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``wheeliso`` command; returns the exit status."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    parser = _parser()
    args, unknown = parser.parse_known_args(args_list)
    if unknown:
        _unrecognized(parser, args.command, unknown)
    with _logging(args), _signals(), warnings.catch_warnings(), _printable_stdout():
        warnings.showwarning = _show_warning
        try:
            _check_arguments_text(args_list)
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
            return _analyze(args, args_list)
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
    text = "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii")
                   for c in " ".join(text.split()))
    if len(text) > MAX_MESSAGE:
        text = f"{text[:MAX_MESSAGE]}... (cut at {MAX_MESSAGE} of {len(text)} characters)"
    return text


class _Formatter(logging.Formatter):
    def format(self, record: logging.LogRecord) -> str:
        text = f"wheeliso: {record.levelname.lower()}: {record.getMessage()}"
        if record.exc_info:
            text += "\n" + self.formatException(record.exc_info)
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


def _init_config(path: Path, *, force: bool, argv: list[str], source: str | None,
                 template: str) -> int:
    from wheeliso.io.designfile.config import load_design, template_text
    from wheeliso.io.designfile.writer import design_toml

    if source is None:
        text = template_text(template)
    else:
        text = design_toml(*load_design(Path(source)))
    _write_one(path, lambda p: p.write_text(text, encoding="utf-8"), force=force, argv=argv,
               command="init-config")
    return EXIT_OK


def _export(args: argparse.Namespace, argv: list[str]) -> int:
    from wheeliso.io.designfile.config import load_design
    from wheeliso.io.exports.mat import write_mat
    from wheeliso.pipeline import design_model

    if args.mat is None and args.bdf is None:
        raise InputError("export: give --mat FILE, --bdf FILE or both")
    if args.speed is not None and args.mat is None:
        raise InputError(f"export --speed {args.speed:g}: the speed is for the state-space "
                         "models of --mat FILE; give --mat FILE too")
    if args.mat is not None and args.bdf is not None and (
            Path(args.mat).resolve() == Path(args.bdf).resolve()):
        raise InputError(f"export --mat {args.mat!r} --bdf {args.bdf!r}: both name the same "
                         "file, and one would replace the other; give two files")
    design, _ = load_design(Path(args.config))
    if args.bdf is not None:
        _export_bdf(design, Path(args.config), Path(args.bdf), args, argv)
    if args.mat is None:
        return EXIT_OK
    if getattr(args, "speed", None) is not None:
        from wheeliso.io.exports.plant_mat import plant_mat_variables, write_plant_mat
        from wheeliso.pipeline import design_plant_export

        variables = plant_mat_variables(design_plant_export(design, _speed(args.speed,
                                                                            design)))
        _write_one(Path(args.mat), lambda p: write_plant_mat(variables, p),
                   force=args.force, argv=argv, command="export")
        return EXIT_OK
    system = design_model(design)
    _write_one(Path(args.mat), lambda p: write_mat(system, design.wheel, p), force=args.force,
               argv=argv, command="export")
    return EXIT_OK


def _export_bdf(design: Any, config: Path, path: Path, args: argparse.Namespace,
                argv: list[str]) -> None:
    """``export --bdf``: the Nastran deck of a ``[platform]`` design (io.nastran)."""
    from wheeliso.io.exports.nastran import bdf_text
    from wheeliso.reading import DESIGN_FILE, read_input

    digest = read_input(config, DESIGN_FILE).sha256
    text = bdf_text(design, design_sha256=digest, source=config.name)
    _write_one(path, lambda p: p.write_text(text, encoding="ascii"), force=args.force,
               argv=argv, command="export")


def _write_one(path: Path, write: Any, *, force: bool, argv: list[str], command: str) -> None:
    """Write one file through :class:`~wheeliso.io.outfolder.folder.OutputFolder` (never over a
    file wheeliso did not write, unless ``--force``; whole or not at all)."""
    from wheeliso.io.outfolder.folder import OutputFolder

    name = path.name
    if not name or name in (".", ".."):
        raise InputError(f"{command} {str(path)!r}: give a file name, not a folder")
    # the job names the file, so writing b.toml never counts a.toml as a stale output
    with OutputFolder(path.parent, job=f"{command}:{name}", force=force,
                      command=["wheeliso", *argv], option=f"{command} folder") as folder:
        folder.check([name])
        try:
            write(folder.staging() / name)
        except OSError as exc:
            raise folder.write_failed(exc) from None
        folder.commit([name])
    log.info("wrote %s", path)
    print(f"wrote {path}")


def _presets(name: str | None) -> int:
    from wheeliso.io.designfile.presets import preset_listing, preset_text

    print(preset_listing() if name is None else preset_text(name), end="")
    return EXIT_OK


def _tqdm(total: int) -> Any:
    """The run's one progress bar, its total exact."""
    from tqdm import tqdm

    return tqdm(total=total, desc="wheeliso", unit="step", file=sys.stderr, leave=False,
                dynamic_ncols=True)


def _analyze(args: argparse.Namespace, argv: list[str]) -> int:
    from wheeliso.io.designfile.config import load_default, load_design
    from wheeliso.io.designfile.provenance import provenance
    from wheeliso.io.outfolder.folder import OutputFolder
    from wheeliso.io.reports.figure_files import parse_formats
    from wheeliso.io.reports.write import report_files, write_report
    from wheeliso.pipeline import analyze_design, run_size

    formats = () if args.no_figures else parse_formats(args.formats or "png")
    config = None if args.config is None else Path(args.config)
    design, settings = load_default() if config is None else load_design(config)
    speed = None if args.speed is None else _speed(args.speed, design)
    prov = provenance(argv, config, design, settings)
    out = _out_folder(args.out) if args.out is not None else default_out(config, args.speed)
    with OutputFolder(out, job="analyze", force=args.force,
                      command=["wheeliso", *argv]) as folder:
        if args.netcdf:
            from wheeliso.io.exports.netcdf import netcdf_available

            netcdf_available()
        folder.check(report_files(design, formats, netcdf=args.netcdf))  # before the run
        # the log lines of -v replace the bar; analyze_design names each stage on it
        # (wheeliso.progress.Stages drives a tqdm bar as it is)
        bar = None if args.quiet or args.verbose else _tqdm(run_size(design, settings))
        try:
            analysis = analyze_design(design, settings, progress=bar, speed=speed)
        finally:
            if bar is not None:
                bar.close()
        try:
            written, summary = write_report(analysis, folder.staging(), log=not args.linear,
                                            provenance=prov, formats=formats,
                                            netcdf=args.netcdf)
        except OSError as exc:
            raise folder.write_failed(exc) from None
        removed = folder.commit(written)
    if removed:
        log.info("removed outputs of an earlier run that this one did not write: %s",
                 ", ".join(removed))
    if not args.quiet:
        print(_table(summary.to_json()))
        print(f"wrote {out}/: {', '.join(written)}")
    failed = [f"{f.key} ({f.model})" for f in summary.verdict.failures]
    if failed and args.strict:
        log.error("--strict: design criteria fail: %s (see %s)", "; ".join(failed),
                  out / "summary.md")
        return EXIT_CRITERIA
    return EXIT_OK


def default_out(config: Path | None, speed_rpm: float | None) -> Path:
    """``analyze``'s folder without ``--out``, named for the job, so a second job never
    replaces the first's: ``wheeliso-out`` for the built-in design, else
    ``wheeliso-out-<design file stem>``, with ``-<speed>rpm`` for ``--speed`` (a stem's
    characters other than letters, digits, ``.``, ``_``, ``-`` become ``_``)."""
    name = "wheeliso-out"
    if config is not None:
        name += "-" + re.sub(r"[^A-Za-z0-9._-]", "_", config.stem)[:80]
    if speed_rpm is not None:
        name += f"-{speed_rpm:g}rpm"
    return Path(name)


def _speed(value_rpm: float, design: Any) -> float:
    """``--speed`` [rpm] -> rad/s: finite, within the speed bound, one way for an MWA (the
    checks of every ``*_rpm`` key of a design file)."""
    from wheeliso.io.designfile.values import as_float, check_speed_rpm
    from wheeliso.units import rpm

    x = check_speed_rpm(as_float(value_rpm, "--speed [rpm]"), "--speed", design.wheel.kind)
    if x == 0 and design.control is not None:
        raise InputError("--speed 0 rpm: the active-control study needs a spinning wheel; "
                         "give a non-zero --speed or omit it")
    return rpm(x)


#: Width of the criterion column of the printed table; a longer description wraps.
_CRITERION_WIDTH = 68


def _criterion_lines(text: str) -> list[str]:
    """``text`` in lines of at most :data:`_CRITERION_WIDTH` characters (words kept)."""
    import textwrap

    return textwrap.wrap(text, _CRITERION_WIDTH) or [""]


def _table(summary: dict[str, Any]) -> str:
    from wheeliso.analysis.modal import mode_type_name
    from wheeliso.io.reports.criteria_summary import Verdict, verdict_lines

    rows = ["", f"{summary['design']} ({summary['model']})", "",
            "natural frequencies at rest [Hz, damped]: " + ", ".join(
                f"{m['frequency_hz']:.2f} ({mode_type_name(m['mode_type'])})"
                for m in summary["natural_frequencies_at_rest"][:7])]
    for key, title in (("with_gyroscopic", "critical speeds"),
                       ("without_gyroscopic", "critical speeds without gyroscopic term")):
        every = summary["critical_speeds"][key]
        crit = [c for c in every if c["excited_by_imbalance"]]
        others = len(every) - len(crit)
        rest = (f"; {others} more crossing{'s' if others > 1 else ''}, not excited by it "
                "(summary.md)") if others else ""
        rows.append(f"{title}, excited by the imbalance [rpm]: " + (", ".join(
            f"{c['speed_rpm']:.1f}" + (f" (k={c['order']:g})" if c["order"] != 1 else "")
            for c in crit) or "none in the sweep") + rest)
    ac = summary.get("active_control")
    if ac is not None:
        st = ac["steady_amplitudes"]["static_imbalance"]
        rows.append(
            f"active control at {ac['evaluation_speed_rpm']:.1f} rpm (Gc = {ac['gain']:g}): "
            f"steady Fx_out {st['without_control']['Fx_out_N']:.3g} N -> "
            f"{st['with_control']['Fx_out_N']:.3g} N (static imbalance); controllability "
            f"rank {ac['controllability']['rank']} of {ac['controllability']['size']}")
    w = _CRITERION_WIDTH
    for m in summary["verdict"]["models"]:
        rows.append("")
        counted = "" if m["counted"] else " (not counted: criteria.apply_to)"
        head, *wrapped = _criterion_lines(f"criteria on the {m['model']}{counted}")
        rows.append(f"{head:<{w}} {'value':>10} {'limit':>14} {'verdict':>7}")
        rows += [f"  {line}" for line in wrapped]
        for c in m["criteria"]:
            thr = c["threshold"]
            limit = f"{thr[0]:g}-{thr[1]:g}" if isinstance(thr, list) else f"{thr:.4g}"
            value = "-" if c["value"] is None else f"{c['value']:.4g}"
            first, *more = _criterion_lines(c["description"])
            rows.append(f"{first:<{w}} {value:>10} {limit + ' ' + c['unit']:>14} "
                        f"{c['verdict']:>7}")
            rows += [f"  {line}" for line in more]
            if c["value"] is None and c.get("note"):  # why there is no value
                rows += [f"  ({line})" for line in _criterion_lines(c["note"])]
    rows += ["", *verdict_lines(Verdict.from_json(summary["verdict"]))]
    return "\n".join(rows) + "\n"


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


#: What ``wheeliso study`` imports from the ``study`` extra (pyproject.toml), with Dask only
#: for a parallel run.
STUDY_MODULES = ("pandas", "pyarrow")
DASK_MODULES = ("dask", "distributed")


def _check_study_extra(serial: bool) -> None:
    """One line naming the extra when a module of it is missing, before anything runs."""
    import importlib.util

    wanted = STUDY_MODULES + (() if serial else DASK_MODULES)
    missing = [m for m in wanted if importlib.util.find_spec(m) is None]
    if missing:
        raise InputError(
            f"wheeliso study needs {', '.join(missing)} (not installed): install the study "
            "extra, python -m pip install 'wheeliso[study]'"
            + ("" if serial or set(missing) & set(STUDY_MODULES) else ", or run with --serial"))


def _study(args: argparse.Namespace, argv: list[str]) -> int:
    _check_study_extra(bool(args.serial) and not args.scheduler)
    from wheeliso.study.command import run_command

    return run_command(Path(args.study), _out_folder(args.out), serial=args.serial,
                       scheduler=args.scheduler, workers=args.workers, force=args.force,
                       figures=not args.no_figures, quiet=args.quiet, command=argv,
                       trust_study_scheduler=args.trust_study_scheduler,
                       scheduler_timeout=args.scheduler_timeout)  # None: the default


def _out_folder(value: str) -> Path:
    """``--out``: an empty value would be the current folder; it is refused."""
    if not value:
        raise InputError("--out '': give a folder name (--out . for the current folder)")
    return Path(value)


def _recover_parser(sub: Any) -> None:
    c = sub.add_parser("recover", epilog=_EXIT_PLAIN,
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       help="finish or undo a run that was killed while writing into a "
                       "folder (the next run into it does this by itself)")
    c.add_argument("folder", help="the output folder")
    c.set_defaults(verbose=False, quiet=False)


def _recover(args: argparse.Namespace) -> int:
    from wheeliso.io.outfolder.folder import recover

    if not args.folder:
        raise InputError("recover '': give a folder name")
    print(recover(Path(args.folder)))
    return EXIT_OK


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
