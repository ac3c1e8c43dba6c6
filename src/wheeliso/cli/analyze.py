"""``wheeliso analyze``: the run, its report, and the table it prints (see
:mod:`wheeliso.cli`)."""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path
from typing import Any

from wheeliso.cli.commands import _out_folder, _speed
from wheeliso.cli.terminal import end_of_run


def _tqdm(total: int) -> Any:
    """The run's one progress bar, its total exact."""
    from tqdm import tqdm

    return tqdm(total=total, desc="wheeliso", unit="step", file=sys.stderr, leave=False,
                dynamic_ncols=True)


def _analyze(args: argparse.Namespace, argv: list[str]) -> int:
    from wheeliso.errors import InputError
    from wheeliso.io.designfile.config import load_default, load_design
    from wheeliso.io.designfile.provenance import provenance
    from wheeliso.io.outfolder.folder import OutputFolder
    from wheeliso.io.reports.early_drawers import EarlyDrawers
    from wheeliso.io.reports.figure_files import MAX_FIGURE_WORKERS, default_workers, parse_formats
    from wheeliso.io.reports.write import report_files, write_report
    from wheeliso.pipeline import analyze_design, run_size

    asked = "png" if args.formats is None else args.formats  # "" names no format: refused
    formats = () if args.no_figures else parse_formats(asked)
    workers = default_workers() if args.figure_workers is None else args.figure_workers
    if not 1 <= workers <= MAX_FIGURE_WORKERS * 16:
        raise InputError(f"--figure-workers = {workers}: allowed: a whole number in "
                         f"[1, {MAX_FIGURE_WORKERS * 16}]")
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
        # the drawing processes import matplotlib on the other core while the analysis
        # runs (io/reports/early_drawers.py); leaving the block ends them
        with EarlyDrawers(workers if formats else 1) as drawers:
            # the log lines of -v replace the bar; analyze_design names each stage on it
            # (wheeliso.progress.Stages drives a tqdm bar as it is)
            bar = None if args.quiet or args.verbose else _tqdm(run_size(design, settings))
            try:
                analysis = analyze_design(design, settings, progress=bar, speed=speed)
            finally:
                if bar is not None:
                    bar.close()
            try:
                written, summary = write_report(
                    analysis, folder.staging(), log=not args.linear, provenance=prov,
                    formats=formats, netcdf=args.netcdf, figure_workers=workers,
                    drawers=drawers)
            except OSError as exc:
                raise folder.write_failed(exc) from None
        removed = folder.commit(written)
    failed = [f"{f.key} ({f.model})" for f in summary.verdict.failures]
    return end_of_run(args, out, removed, _table(summary.to_json()), written, failed,
                      "summary.md")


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
