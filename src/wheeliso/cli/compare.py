"""``wheeliso compare A.toml B.toml ... --out DIR``: designs side by side, one report (see
:mod:`wheeliso.cli`; the numbers: :mod:`wheeliso.pipeline.compare`, docs/compare.md)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from wheeliso.cli.commands import _out_folder
from wheeliso.cli.terminal import _EXIT_COMMON, end_of_run
from wheeliso.errors import InputError

__all__ = ["COMPARE_EXIT_TEXT", "compare_parser", "run_compare"]

COMPARE_EXIT_TEXT = """exit status:
  0    success (criteria verdicts do not change it unless --strict)
  1    compare --strict and at least one design fails a criterion (on any model its
       verdict counts: criteria.apply_to)
""" + _EXIT_COMMON


def compare_parser(sub: Any, common: argparse.ArgumentParser) -> None:
    """The ``compare`` command's options."""
    c = sub.add_parser("compare", parents=[common], epilog=COMPARE_EXIT_TEXT,
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       help="analyse several designs and write one report with them side "
                       "by side (docs/compare.md)")
    c.add_argument("designs", nargs="+", metavar="DESIGN",
                   help="design files (TOML), compared in this order")
    c.add_argument("--out", default="compare-out",
                   help="output folder (default: %(default)s)")
    c.add_argument("--disturbance", metavar="NAME",
                   help="the response compared, a disturbance every design has (default: "
                   "combined when all have it, else the first they share)")
    c.add_argument("--linear", action="store_true",
                   help="linear amplitude axis of the transmissibility figure")
    figs = c.add_mutually_exclusive_group()
    figs.add_argument("--formats", metavar="LIST",
                      help="figure formats, comma-separated, from png, svg, pdf "
                      "(default: png; compare.html holds every figure as inline SVG)")
    figs.add_argument("--no-figures", action="store_true",
                      help="draw no figures (the CSVs behind them are written anyway)")
    c.add_argument("--strict", action="store_true",
                   help="exit with status 1 when any design fails a criterion its verdict "
                   "counts")


def _stems(paths: list[Path]) -> list[str]:
    """What tells two designs of one name apart: the file stem, or the path as given when
    two stems are equal too."""
    stems = [p.stem for p in paths]
    return [s if stems.count(s) == 1 else str(p) for s, p in zip(stems, paths, strict=True)]


def run_compare(args: argparse.Namespace, argv: list[str]) -> int:
    """Load every design (all refused before anything runs), check the folder, run the
    comparison, write its report, print the short table."""
    from wheeliso.cli.analyze import _tqdm
    from wheeliso.io.designfile.config import load_design
    from wheeliso.io.outfolder.folder import OutputFolder
    from wheeliso.io.reports.compare_write import compare_files, write_compare
    from wheeliso.io.reports.figure_files import parse_formats
    from wheeliso.pipeline.compare import (
        MAX_DESIGNS,
        common_disturbance,
        compare,
        compare_size,
    )

    asked = "png" if args.formats is None else args.formats  # "" names no format: refused
    formats = () if args.no_figures else parse_formats(asked)
    if len(args.designs) > MAX_DESIGNS:
        raise InputError(f"compare: {len(args.designs)} design files given; allowed: at "
                         f"most {MAX_DESIGNS}")
    paths = [Path(p) for p in args.designs]
    if any(not p.name for p in paths):
        raise InputError("compare: a design file is named ''; give a TOML file")
    loaded = [load_design(p) for p in paths]  # each error names its file
    designs = [d for d, _ in loaded]
    common_disturbance(designs, args.disturbance)  # refused before the folder is touched
    out = _out_folder(args.out)
    with OutputFolder(out, job="compare", force=args.force,
                      command=["wheeliso", *argv]) as folder:
        folder.check(compare_files(formats))  # before any analysis
        stems = _stems(paths)
        settings = [s for _, s in loaded]
        bar = None if args.quiet or args.verbose else _tqdm(compare_size(designs, settings))
        try:
            done = compare(designs, settings, sources=[str(p) for p in paths],
                           names=_names(designs, stems), disturbance=args.disturbance,
                           progress=bar)
        finally:
            if bar is not None:
                bar.close()
        try:
            written, summary = write_compare(done, folder.staging(), formats=formats,
                                             log=not args.linear)
        except OSError as exc:
            raise folder.write_failed(exc) from None
        removed = folder.commit(written)
    failed = [d.name for d in done.columns if not d.passes]
    return end_of_run(args, out, removed, _table(summary.to_json()), written, failed,
                      "compare.md")


def _names(designs: list[Any], stems: list[str]) -> list[str]:
    """The designs' names, a name shared by several replaced by each one's file stem."""
    names = [d.name for d in designs]
    return [n if names.count(n) == 1 else s for n, s in zip(names, stems, strict=True)]


def _table(summary: dict[str, Any]) -> str:
    """The printed table: one line per design."""
    rows = ["", f"{'design':<50} {'f1 [Hz]':>8} {'peak F [N]':>11} {'RMS F [dB]':>11} "
            f"{'verdict':>8}"]
    for d in summary["designs"]:
        f1 = d["natural_frequencies_at_rest"][0]["frequency_hz"]
        rms = d["speed_averaged_rms"]["force_dB"]
        rows.append(f"{d['name'][:50]:<50} {_g(f1, '.2f'):>8} "
                    f"{_g(d['peak_force_N']['amplitude'], '.4g'):>11} {_g(rms, '.1f'):>11} "
                    f"{'pass' if d['all_criteria_pass'] else 'fail':>8}")
    return "\n".join(rows) + "\n"


def _g(x: Any, spec: str) -> str:
    return "-" if x is None else format(x, spec)
