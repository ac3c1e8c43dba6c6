"""Command line: ``wheeliso analyze [CONFIG.toml] [--out DIR]`` and ``wheeliso init-config``.

Thin: parses, calls the library, writes files. Invalid input ends with a one-line
message naming the parameter and exit status 2; results are written to a temporary
folder first and moved into place only when everything succeeded.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from wheeliso import __version__
from wheeliso.errors import InputError

if TYPE_CHECKING:
    from wheeliso.disturbance import ImbalanceCase
    from wheeliso.pipeline import DesignAnalysis

__all__ = ["main"]

EXIT_INPUT = 2


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="wheeliso",
        description="Isolation platforms for spacecraft reaction/momentum wheels.",
    )
    p.add_argument("--version", action="version", version=f"wheeliso {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    a = sub.add_parser("analyze", help="run the analysis of a design and write the report")
    a.add_argument("config", nargs="?", help="design file (TOML); default: the built-in "
                   "Zhou & Li (2012) design")
    a.add_argument("--out", default="wheeliso-out", help="output folder (default: %(default)s)")
    a.add_argument("--log", action="store_true", help="logarithmic amplitude axes")
    a.add_argument("--quiet", action="store_true", help="no progress bar and no table")
    i = sub.add_parser("init-config", help="write the default design file as a template")
    i.add_argument("path", nargs="?", default="wheeliso.toml",
                   help="file to write (default: %(default)s)")
    i.add_argument("--force", action="store_true", help="overwrite an existing file")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``wheeliso`` command; returns the exit status."""
    args = _parser().parse_args(argv)
    try:
        if args.command == "init-config":
            return _init_config(Path(args.path), force=args.force)
        return _analyze(args)
    except InputError as exc:
        print(f"wheeliso: error: {exc}", file=sys.stderr)
        return EXIT_INPUT


def _init_config(path: Path, *, force: bool) -> int:
    from wheeliso.io.config import template_text

    if path.exists() and not force:
        raise InputError(f"{path} exists; pass --force to overwrite it")
    path.write_text(template_text(), encoding="utf-8")
    print(f"wrote {path}")
    return 0


def _analyze(args: argparse.Namespace) -> int:
    from wheeliso.io.config import load_default, load_design
    from wheeliso.pipeline import analyze_design, sweep_size

    design, settings = load_default() if args.config is None else load_design(args.config)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise InputError(f"--out {str(out)!r} exists and is not a folder")

    bar = None
    if not args.quiet:
        from tqdm import tqdm

        bar = tqdm(total=sweep_size(settings), desc="speed sweeps", unit="speed",
                   file=sys.stderr, leave=False)
    try:
        analysis = analyze_design(design, settings, progress=bar.update if bar else None)
    finally:
        if bar is not None:
            bar.close()

    out.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=".wheeliso-", dir=out.parent))
    try:
        summary = _write_all(analysis, staging, log=args.log)
        out.mkdir(exist_ok=True)
        for f in sorted(staging.iterdir()):
            f.replace(out / f.name)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    if not args.quiet:
        print(_table(summary))
    print(f"wrote {out}/: summary.md, summary.json, campbell.png/.svg, "
          "transmission_static.png/.svg, transmission_dynamic.png/.svg")
    return 0


def _write_all(analysis: DesignAnalysis, folder: Path, *, log: bool) -> dict[str, Any]:
    import numpy as np
    from matplotlib.figure import Figure

    from wheeliso.io.summary import summary_dict, summary_markdown
    from wheeliso.plot import plot_campbell, plot_transmission
    from wheeliso.units import to_g_cm, to_g_cm2

    summary = summary_dict(analysis)
    (folder / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=False) + "\n",
                                         encoding="utf-8")
    (folder / "summary.md").write_text(summary_markdown(summary), encoding="utf-8")

    fig = Figure(figsize=(13.0, 5.5), layout="constrained")
    ax_full, ax_zoom = fig.subplots(1, 2)
    common: dict[str, Any] = dict(critical=analysis.critical, speed_range=analysis.speed_range,
                                  orders=analysis.settings.harmonic_orders)
    plot_campbell(analysis.campbell, ax_full, title="full view", **common)
    f0 = float(analysis.at_rest.frequencies_hz.max())
    w_zoom = 2.0 * np.pi * 1.6 * f0  # where the omega = Omega line leaves the view
    plot_campbell(analysis.campbell, ax_zoom, title="local view", speed_max=min(
        w_zoom, float(analysis.campbell.speeds[-1])), frequency_max_hz=1.6 * f0, **common)
    fig.suptitle(f"Campbell diagram: {analysis.design.name} ({analysis.system.name})")
    _save(fig, folder / "campbell")

    wheel = analysis.design.wheel
    us, ud = to_g_cm(wheel.static_imbalance), to_g_cm2(wheel.dynamic_imbalance)
    cases: tuple[tuple[ImbalanceCase, str], ...] = (
        ("static", f"static imbalance Us = {us:g} g cm"),
        ("dynamic", f"dynamic imbalance Ud = {ud:g} g cm^2"))
    for case, what in cases:
        fig = Figure(figsize=(11.0, 4.5), layout="constrained")
        ax_f, ax_m = fig.subplots(1, 2)
        resp = analysis.responses[case]
        quantities: tuple[tuple[Any, Literal["force", "moment"]], ...] = (
            (ax_f, "force"), (ax_m, "moment"))
        for ax, q in quantities:
            plot_transmission(resp, ax, quantity=q, log=log, speed_range=analysis.speed_range,
                              title=f"{q}: input at the wheel, output at O")
        fig.suptitle(f"Transmitted to the spacecraft, {what} ({analysis.design.name})")
        _save(fig, folder / f"transmission_{case}")
    return summary


def _save(fig: Any, stem: Path) -> None:
    fig.savefig(stem.with_suffix(".png"), dpi=130)
    fig.savefig(stem.with_suffix(".svg"))


def _table(summary: dict[str, Any]) -> str:
    rows = ["", f"{summary['design']} ({summary['model']})", "",
            "natural frequencies at rest [Hz]: " + ", ".join(
                f"{m['frequency_hz']:.2f} ({m['mode_type']})"
                for m in summary["natural_frequencies_at_rest"])]
    for key, title in (("with_gyroscopic", "critical speeds"),
                       ("without_gyroscopic", "critical speeds without gyroscopic term")):
        crit = [c for c in summary["critical_speeds"][key] if c["excited_by_imbalance"]]
        rows.append(f"{title} [rpm]: " + (", ".join(
            f"{c['speed_rpm']:.1f}" + (f" (k={c['order']})" if c["order"] != 1 else "")
            for c in crit) or "none in sweep"))
    rows.append("")
    rows.append(f"{'criterion':<68} {'value':>10} {'limit':>14} {'verdict':>7}")
    for c in summary["criteria"]:
        thr = c["threshold"]
        limit = f"{thr[0]:g}-{thr[1]:g}" if isinstance(thr, list) else f"{thr:.4g}"
        value = "-" if c["value"] is None else f"{c['value']:.4g}"
        rows.append(f"{c['description'][:68]:<68} {value:>10} {limit + ' ' + c['unit']:>14} "
                    f"{c['verdict']:>7}")
    return "\n".join(rows) + "\n"


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
