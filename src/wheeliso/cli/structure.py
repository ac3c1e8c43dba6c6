"""``wheeliso structure convert FILE.op2 --interface 101 --outputs 202 --damping 0.005
--out bus.nc`` and ``wheeliso structure show FILE`` (see :mod:`wheeliso.cli`; the library:
:mod:`wheeliso.structure`, docs/structure.md)."""

from __future__ import annotations

import argparse
import re
from pathlib import Path
from typing import Any

from wheeliso.cli.terminal import _EXIT_PLAIN, EXIT_OK
from wheeliso.errors import InputError, quoted

__all__ = ["run_structure", "structure_parser"]


def _grid_ids(text: str) -> list[int]:
    """``101,202``: Nastran grid ids (1 to 10^8, as Nastran allows), comma-separated."""
    ids = [t.strip() for t in text.split(",") if t.strip()]
    if not ids or any(re.fullmatch(r"[0-9]{1,9}", t) is None or not 0 < int(t) < 10**8
                      for t in ids):
        raise argparse.ArgumentTypeError(f"expected grid ids (whole numbers 1 to 99999999) "
                                         f"separated by commas, got {text[:40]!r}")
    return [int(t) for t in ids]


def structure_parser(sub: Any, common: argparse.ArgumentParser) -> None:
    """The ``structure`` command's options (a sub-command per job)."""
    from wheeliso.cli.parser import _number

    s = sub.add_parser("structure", epilog=_EXIT_PLAIN,
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       help="the spacecraft structure as a modal model: convert a Nastran "
                       "SOL 103 OP2, show a structure file (docs/structure.md)")
    jobs = s.add_subparsers(dest="structure_command", required=True)
    c = jobs.add_parser("convert", parents=[common], epilog=_EXIT_PLAIN,
                        formatter_class=argparse.RawDescriptionHelpFormatter,
                        help="write the structure file of a SOL 103 OP2 (pyNastran in its "
                        "own venv)")
    c.add_argument("op2", help="the OP2 of a SOL 103 run (modes normalised to unit mass, "
                   "geometry included: PARAM,POST,-1), in SI units")
    c.add_argument("--interface", type=_grid_ids, required=True, metavar="GRIDS",
                   help="grid ids where wheels or isolators attach, e.g. 101,102")
    c.add_argument("--outputs", type=_grid_ids, default=[], metavar="GRIDS",
                   help="grid ids of the payload (default: none)")
    c.add_argument("--damping", type=_number, required=True, metavar="RATIO",
                   help="modal damping ratio of every elastic mode (SOL 103 has none), "
                   "e.g. 0.005")
    c.add_argument("--out", required=True, metavar="FILE",
                   help="structure file to write: netCDF (.nc), or CSV when it ends in .csv")
    c.add_argument("--subcase", type=int, help="the subcase, when the OP2 holds several")
    c.add_argument("--rigid-below", type=_number, metavar="HZ",
                   help="modes below this frequency are rigid-body modes at 0 Hz "
                   "(default: 0.01)")
    c.add_argument("--name", default="", help="the structure's label (default: from the "
                   "OP2's file name)")
    v = jobs.add_parser("show", epilog=_EXIT_PLAIN,
                        formatter_class=argparse.RawDescriptionHelpFormatter,
                        help="print a structure file's nodes and modes")
    v.add_argument("file", help="structure file (.nc or .csv), or 'example' for the "
                   "built-in example bus")
    v.set_defaults(verbose=False, quiet=False, force=False)


def run_structure(args: argparse.Namespace, argv: list[str]) -> int:
    """Run ``structure convert`` or ``structure show``."""
    if args.structure_command == "show":
        return _show(args.file)
    return _convert(args, argv)


def _convert(args: argparse.Namespace, argv: list[str]) -> int:
    from wheeliso.cli.commands import _write_one
    from wheeliso.structure.modal_file import save_structure
    from wheeliso.structure.modal_model import _MAX_NAME
    from wheeliso.structure.op2 import (
        RIGID_BODY_HZ,
        _check_damping,
        _label,
        read_op2_tables,
        structure_from_tables,
    )
    from wheeliso.user_text import check_text

    # every option before the OP2 is read (one line naming the option)
    rigid = RIGID_BODY_HZ if args.rigid_below is None else args.rigid_below
    if not 0.0 <= rigid < 1.0:
        raise InputError(f"--rigid-below {quoted(rigid)} [Hz]: must be in [0, 1)")
    _check_damping(args.damping, "--damping")
    if args.name:
        check_text(args.name, "--name", _MAX_NAME)
    grids = list(dict.fromkeys([*args.interface, *args.outputs]))
    tables = read_op2_tables(Path(args.op2), grids, args.subcase)
    s = structure_from_tables(tables, interface=[str(g) for g in args.interface],
                              outputs=[str(g) for g in args.outputs], damping=args.damping,
                              name=args.name, rigid_below_hz=rigid,
                              source=_label(args.op2))
    _write_one(Path(args.out), lambda p: save_structure(s, p), force=args.force, argv=argv,
               command="structure convert")
    print(_summary(s))
    return EXIT_OK


def _summary(s: Any) -> str:
    rigid = int((s.frequencies_hz == 0.0).sum())
    first = s.frequencies_hz[rigid] if rigid < s.n_modes else float("nan")
    return (f"{s.name}: {s.n_modes} modes ({rigid} rigid-body, first elastic "
            f"{first:.4g} Hz) at {s.n_nodes} nodes; interface {' '.join(s.interface_nodes)}; "
            f"outputs {' '.join(s.output_nodes) or '-'}")


def _show(file: str) -> int:
    from wheeliso.structure.example_bus import example_bus
    from wheeliso.structure.modal_file import load_structure

    s = example_bus() if file == "example" else load_structure(Path(file))
    lines = [_summary(s), "", "node            role       x [m]     y [m]     z [m]"]
    for n, x in zip(s.node_names, s.node_positions_m, strict=True):
        role = "interface" if n in s.interface_nodes else (
            "output" if n in s.output_nodes else "")
        lines.append(f"{n:<15} {role:<9} {x[0]:>8.4f}  {x[1]:>8.4f}  {x[2]:>8.4f}")
    lines += ["", "mode  f [Hz]      damping"]
    lines += [f"{k + 1:>4}  {f:>10.4f}  {z:.4f}"
              for k, (f, z) in enumerate(zip(s.frequencies_hz, s.damping_ratios,
                                             strict=True))]
    print("\n".join(lines))
    return EXIT_OK
