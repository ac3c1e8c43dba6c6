"""The commands other than ``analyze``: ``init-config``, ``export``, ``presets``,
``study`` and ``recover``, each writing through the output folder (see :mod:`wheeliso.cli`)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from wheeliso.cli.terminal import EXIT_OK, log, shown_path
from wheeliso.errors import InputError


def _init_config(path: Path, *, force: bool, argv: list[str], source: str | None,
                 template: str) -> int:
    from wheeliso.io.designfile.config import load_design, template_text
    from wheeliso.io.designfile.writer import design_toml

    if source is None:
        text = template_text(template)
    else:
        text = design_toml(*load_design(Path(source)), folder=path.parent)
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
    print(f"wrote {shown_path(path)}")


def _presets(name: str | None) -> int:
    from wheeliso.io.designfile.presets import preset_listing, preset_text

    print(preset_listing() if name is None else preset_text(name), end="")
    return EXIT_OK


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


def _recover(args: argparse.Namespace) -> int:
    from wheeliso.io.outfolder.folder import recover

    if not args.folder:
        raise InputError("recover '': give a folder name")
    print(recover(Path(args.folder)))
    return EXIT_OK
