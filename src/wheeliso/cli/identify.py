"""``wheeliso identify TEST --out DIR``: a wheel's harmonic model from a force-table test
(see :mod:`wheeliso.cli`; the method: :mod:`wheeliso.identify`, docs/identify.md).

Reads the test and identifies the model before the output folder is touched (a bad
record is one line and exit 2, nothing written), then writes through
:class:`~wheeliso.io.outfolder.folder.OutputFolder`: ``harmonics.csv`` (wheeliso's
harmonic table), ``identification.md``, ``.html`` and ``.json`` (the report), one
``residual_<rpm>rpm.csv`` per speed (the broadband residual) and the figures; with
``--wheel DESIGN``, the wheel's own modes: ``bearing.toml`` (its ``[wheel.bearing]``),
``harmonics_two_body.csv`` (the table refitted with them) and ``identified_design.toml``
(DESIGN on the identified wheel, for ``wheeliso analyze``).
"""

from __future__ import annotations

import argparse
import json
import re
from pathlib import Path
from typing import Any

from wheeliso.cli.commands import _out_folder
from wheeliso.cli.terminal import _EXIT_PLAIN, EXIT_OK, log, shown_path
from wheeliso.errors import InputError

__all__ = ["identify_parser", "run_identify"]

#: The channels of the figures: one per table quantity.
FIGURE_CHANNELS = ("Fx", "Fz", "Mx")
_EXCLUDE = re.compile(r"\s*([0-9]+(?:\.[0-9]*)?)\s*@\s*([0-9]+(?:\.[0-9]*)?)\s*")


def identify_parser(sub: Any, common: argparse.ArgumentParser) -> None:
    """The ``identify`` command's options."""
    from wheeliso.cli.parser import _number

    c = sub.add_parser("identify", parents=[common], epilog=_EXIT_PLAIN,
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       help="identify a wheel's harmonic table and broadband residual from "
                       "a force-table test (docs/identify.md)")
    c.add_argument("test", metavar="TEST",
                   help="a record file (CSV) or a folder of them, one per speed or a run-up")
    c.add_argument("--out", default="identify-out", help="output folder (default: "
                   "%(default)s)")
    c.add_argument("--segment", type=_number, metavar="SECONDS",
                   help="Welch segment [s]: the frequency resolution is its inverse "
                   "(default: 1 s)")
    c.add_argument("--min-fraction", type=_number, default=0.6, metavar="X",
                   help="a harmonic is a peak at one order on at least this share of the "
                   "speeds (default: %(default)s)")
    c.add_argument("--amplification", type=_number, default=2.0, metavar="X",
                   help="a speed whose line exceeds the fitted C W^2 by this factor sits on "
                   "a structural mode and is excluded (default: %(default)s)")
    c.add_argument("--confidence", type=_number, default=0.95, metavar="X",
                   help="level of the confidence intervals (default: %(default)s)")
    c.add_argument("--exclude", action="append", default=[], metavar="ORDER@RPM",
                   help="leave the harmonic ORDER out of the fit at the speed RPM (a "
                   "structural mode you know of); repeatable")
    c.add_argument("--wheel", metavar="DESIGN",
                   help="a design file whose [wheel] gives the wheel's mass properties: "
                   "fit its own modes as the two-body wheel's bearing (bearing.toml; a "
                   "[wheel.bearing] it has fills in a mode the test does not show)")
    c.add_argument("--no-figures", action="store_true", help="draw no figure")


def _excluded(values: list[str]) -> dict[float, list[float]]:
    out: dict[float, list[float]] = {}
    for v in values:
        m = _EXCLUDE.fullmatch(v)
        if m is None:
            raise InputError(f"--exclude {v[:40]!r}: write ORDER@RPM, e.g. 2@3000 (the "
                             "harmonic 2 at 3000 rpm)")
        out.setdefault(float(m.group(1)), []).append(float(m.group(2)))
    return out


def _files(ident: Any, figures: bool, base: Any = None) -> dict[str, Any]:
    """Every output file's name -> a function writing it to a path (the figures drawn
    here, once each, as PNG files and as the SVG the HTML page holds); with ``base`` (the
    ``--wheel`` design) and an identified bearing, the design on the identified wheel."""
    from wheeliso.identify.report import (
        TABLE_FILE,
        identification_markdown,
        residual_csv,
        residual_file,
        table_csv,
    )
    from wheeliso.io.reports.html import html_report

    chans = [c for c in FIGURE_CHANNELS if c in ident.waterfall.channels]
    stems = ([f"identify_{c}" for c in chans] + [f"amplitudes_{c}" for c in chans]
             if figures else [])
    drawn = {stem: _draw(ident, stem) for stem in stems}
    markdown = identification_markdown(ident, [f"{s}.png" for s in stems])

    def text(s: str) -> Any:
        return lambda p: p.write_text(s, encoding="utf-8")

    files: dict[str, Any] = {
        TABLE_FILE: text(table_csv(ident.table)),
        "identification.json": text(json.dumps(ident.to_json(), indent=1, allow_nan=False)),
        "identification.md": text(markdown),
    }
    fit = ident.bearing_fit
    if fit is not None and fit.bearing is not None:  # --wheel: the two-body wheel
        from wheeliso.identify.report_modes import BEARING_FILE, TWO_BODY_TABLE_FILE, bearing_toml

        files[BEARING_FILE] = text(bearing_toml(fit))
        files[TWO_BODY_TABLE_FILE] = text(table_csv(fit.table))
        if base is not None and fit.wheel is not None:
            files[IDENTIFIED_DESIGN] = text(identified_design(base, fit))
    for speed, psd in zip(ident.residual.speeds_rpm, ident.residual.psds, strict=True):
        files[residual_file(speed)] = text(residual_csv(psd))
    for stem, (png, _) in drawn.items():
        files[f"{stem}.png"] = lambda p, b=png: p.write_bytes(b)
    page = html_report(
        None, markdown, [(stem, svg) for stem, (_, svg) in drawn.items()],
        [*files, "identification.html"], figures_drawn=figures,
        captions={stem: _CAPTIONS[stem.split("_")[0]].format(stem.split("_")[1])
                  for stem in stems},
        lead="Everything identification.md and identification.json hold, with the "
        "figures; written by wheeliso identify.", command="wheeliso identify")
    files["identification.html"] = text(page)
    return files


#: The ``--wheel`` design on the identified wheel, for ``wheeliso analyze``.
IDENTIFIED_DESIGN = "identified_design.toml"


def identified_design(base: Any, fit: Any) -> str:
    """``base`` (a design) on the identified two-body wheel with the refitted harmonic
    table as its only disturbance, as a design file: the test's order-1 line is the
    measured imbalance, so the wheel's own imbalance keys are set to 0 (else it would
    count twice); the paper comparison is dropped (another wheel)."""
    import dataclasses

    from wheeliso.io.designfile.writer import design_toml

    wheel = dataclasses.replace(fit.wheel, static_imbalance=0.0, dynamic_imbalance=0.0)
    table = dataclasses.replace(fit.table, name="harmonics")
    design = dataclasses.replace(base, wheel=wheel, disturbances=(table,), reference=None,
                                 name=f"{base.name}, identified wheel"[:200])
    head = ("# The design of wheeliso identify --wheel on the wheel identified from the "
            "test:\n# its bearing (bearing.toml) and the harmonic table refitted with the "
            "modes\n# (harmonics_two_body.csv; its order 1 is the measured imbalance, so "
            "the\n# imbalance keys are 0). Run it: wheeliso analyze identified_design.toml\n")
    return head + design_toml(design)


#: The caption of each kind of figure ({} is the channel).
_CAPTIONS = {
    "identify": "{}: the measured waterfall (left) and the modelled one (right: the "
    "broadband residual plus each fitted line (C W^2)^2 / 2 in its nearest bin); dotted, "
    "the identified orders.",
    "amplitudes": "{}: the measured line amplitude of each harmonic against speed (dots; "
    "crosses: excluded) and its fitted C W^2 line: the residuals of the fit."}


def _draw(ident: Any, stem: str) -> tuple[bytes, bytes]:
    """The figure ``stem`` (``identify_Fx``) as PNG and SVG bytes."""
    import io

    from wheeliso.plot.identify import plot_identification, plot_residuals

    kind, channel = stem.split("_")
    fig = (plot_identification if kind == "identify" else plot_residuals)(ident, channel)
    out = []
    for fmt in ("png", "svg"):
        buf = io.BytesIO()
        fig.savefig(buf, format=fmt, dpi=110, metadata={"Date": None} if fmt == "svg"
                    else {"Software": None})
        out.append(buf.getvalue())
    return out[0], out[1]


def run_identify(args: argparse.Namespace, argv: list[str]) -> int:
    """Read the test, identify, write the files, print one line per harmonic."""
    from wheeliso.identify import identify
    from wheeliso.io.outfolder.folder import OutputFolder

    if not args.test:
        raise InputError("identify '': give a record file or a folder of records")
    _check_options(args)
    options = {"min_fraction": args.min_fraction, "amplification": args.amplification,
               "confidence": args.confidence, "exclude": _excluded(args.exclude)}
    base = None
    if args.wheel:
        from wheeliso.io.designfile.config import load_design

        base = load_design(Path(args.wheel))[0]
        options["wheel"] = base.wheel
    ident = identify(Path(args.test), segment_s=args.segment, **options)
    out = _out_folder(args.out)
    files = _files(ident, not args.no_figures, base)
    with OutputFolder(out, job="identify", force=args.force,
                      command=["wheeliso", *argv]) as folder:
        folder.check(list(files))
        try:
            for name, write in files.items():
                write(folder.staging() / name)
        except OSError as exc:
            raise folder.write_failed(exc) from None
        removed = folder.commit(list(files))
    if removed:
        log.info("removed outputs of an earlier run that this one did not write: %s",
                 ", ".join(removed))
    if not args.quiet:
        print(_summary(ident))
        print(f"wrote {shown_path(out)}/: {len(files)} files (identification.md, "
              "harmonics.csv, ...)")
    return EXIT_OK


def _check_options(args: argparse.Namespace) -> None:
    """Each option's range, before the test is read (one line naming the option)."""
    import math

    checks = [("--min-fraction", args.min_fraction, 0.0 < args.min_fraction <= 1.0,
               "0 < X <= 1 (a share of the speeds)"),
              ("--amplification", args.amplification, args.amplification > 1.0,
               "X > 1 (a factor over the fitted line)"),
              ("--confidence", args.confidence, 0.0 < args.confidence < 1.0, "0 < X < 1")]
    if args.segment is not None:
        checks.append(("--segment", args.segment, 0.0 < args.segment <= 3600.0,
                       "0 < SECONDS <= 3600"))
    for option, value, ok, allowed in checks:
        if not (math.isfinite(value) and ok):
            raise InputError(f"{option} {value:g}: allowed {allowed}")


def _summary(ident: Any) -> str:
    rows = ["", f"{'order':>8} {'radial F [kg m]':>16} {'axial F [kg m]':>16} "
            f"{'radial T [kg m^2]':>18} {'excluded':>9}"]
    t = ident.table
    for i, h in enumerate(t.orders):
        n = sum(1 for e in ident.exclusions if e.order == h and "_" in e.target)
        rows.append(f"{h:>8.4f} {t.radial_force[i]:>16.4g} {t.axial_force[i]:>16.4g} "
                    f"{t.radial_torque[i]:>18.4g} {n:>9d}")
    return "\n".join(rows) + "\n"
