"""A Nastran SOL 103 result (OP2) converted to the structure file.

pyNastran pins numpy < 2, so wheeliso never imports it: the reader
(:mod:`wheeliso.structure._op2_reader`) runs in pyNastran's own environment
(``$WHEELISO_NASTRAN_PYTHON``, else ``$WHEELISO_NASTRAN_VENV/bin/python``, else
``~/.cache/wheeliso/nastran-venv/bin/python``; the Nastran tests use the same one) and
prints the tables at the grids asked for as JSON; :func:`structure_from_tables` maps them
to a :class:`ModalStructure`:

- modes in the eigenvector table's order; the eigenvalues ``lambda = omega^2`` and the
  generalised masses from the eigenvalue table (LAMA) when the OP2 holds one, else the
  eigenvalues the eigenvector table carries (and no generalised masses: no check);
- frequency ``sqrt(|lambda|) / 2 pi``; a mode below ``rigid_below_hz`` is a rigid-body
  mode at exactly 0 Hz (Nastran finds them at round-off, of either sign); a negative
  eigenvalue above it is refused (a mechanism, or an unconverged solution);
- shapes T1 T2 T3 R1 R2 R3 of each grid as ux uy uz rx ry rz, which needs every grid's
  output frame to be the basic one (CD = 0; others are refused); positions in the basic
  frame from the OP2's geometry;
- node names are the grid ids; SOL 103 has no damping, so the caller gives the elastic
  modes' damping ratio (the rigid-body modes get none).

Units: the OP2 holds numbers in the model's units; wheeliso reads them as SI (m, kg, s).
A model in mm, t, s has the same frequencies but other shapes and positions: convert the
model (or its result) to SI first. The mass normalisation check (generalised masses 1)
does not see the units.

The OP2 must be a regular file, not a symbolic link (it is opened here with
``O_NOFOLLOW`` and handed to the reader as an open file), at most :data:`MAX_OP2_BYTES`,
beginning with a Fortran record marker; the reader is given :data:`OP2_TIMEOUT_S`.
"""

from __future__ import annotations

import json
import math
import os
import stat
import subprocess
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from wheeliso.errors import InputError, quoted
from wheeliso.reading import MAX_QUOTED_PATH
from wheeliso.structure.modal_model import MAX_NODES, ModalStructure

__all__ = ["MAX_OP2_BYTES", "OP2_TIMEOUT_S", "RIGID_BODY_HZ", "convert_op2",
           "nastran_python", "read_op2_tables", "structure_from_tables"]

#: Largest OP2 [bytes]: the modes of a whole spacecraft model at every grid (SOL 103 with
#: DISPLACEMENT = ALL: 100 000 grids x 6 x 500 modes of float32 take 1.2 GB); write a SET
#: of the grids wheeliso needs to stay far below.
MAX_OP2_BYTES = 4_000_000_000
#: Seconds the reader may take (pyNastran reads a 1 GB OP2 in about a minute).
OP2_TIMEOUT_S = 900
#: Below this frequency [Hz] a mode is a rigid-body mode (exactly 0): Nastran's
#: rigid-body eigenvalues are round-off, well below 0.01 Hz for a model in SI units,
#: while a spacecraft's first elastic mode is above 0.1 Hz.
RIGID_BODY_HZ = 0.01
_READER = Path(__file__).with_name("_op2_reader.py")
_FORMAT = "wheeliso-op2-tables-1"
_MARKERS = (b"\x04\x00\x00\x00", b"\x00\x00\x00\x04")  # Fortran record of 4 bytes


def _label(path: str | Path) -> str:
    return f"OP2 {quoted(str(path), MAX_QUOTED_PATH)}"


def nastran_python() -> str:
    """The python of pyNastran's environment (module docstring), or a one-line error."""
    env = os.environ.get("WHEELISO_NASTRAN_PYTHON")
    venv = Path(os.environ.get("WHEELISO_NASTRAN_VENV",
                               Path.home() / ".cache" / "wheeliso" / "nastran-venv"))
    candidate = Path(env) if env else venv / "bin" / "python"
    if candidate.is_file() and os.access(candidate, os.X_OK):
        return str(candidate)
    raise InputError(f"reading an OP2 needs pyNastran in its own environment: no python at "
                     f"{quoted(str(candidate), MAX_QUOTED_PATH)}; make it with python -m venv "
                     "~/.cache/wheeliso/nastran-venv && ~/.cache/wheeliso/nastran-venv/bin/"
                     "pip install pyNastran==1.4.1")


def _open_op2(path: Path) -> int:
    """An open descriptor of the regular file ``path`` (not a link), its kind checked."""
    name = _label(path)
    try:
        st = os.lstat(path)
        if stat.S_ISLNK(st.st_mode):
            raise InputError(f"{name} is a symbolic link; links are not followed")
        if not stat.S_ISREG(st.st_mode):
            raise InputError(f"{name} is not a regular file")
        if st.st_size > MAX_OP2_BYTES:
            raise InputError(f"{name} has {st.st_size} bytes; at most {MAX_OP2_BYTES} "
                             "(MAX_OP2_BYTES): write a SET of the grids wheeliso needs")
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC)
    except InputError:
        raise
    except FileNotFoundError:
        raise InputError(f"{name} does not exist") from None
    except OSError as exc:
        raise InputError(f"{name} cannot be read ({exc.strerror})") from None
    st = os.fstat(fd)
    if not stat.S_ISREG(st.st_mode) or os.pread(fd, 4, 0) not in _MARKERS:
        os.close(fd)
        raise InputError(f"{name} is not an OP2 file (no Fortran record marker at its "
                         "start)")
    return fd


def read_op2_tables(path: str | Path, grids: Sequence[int], subcase: int | None = None,
                    python: str | None = None) -> dict[str, Any]:
    """The reader's tables (module docstring) of the OP2 ``path`` at ``grids``."""
    p = Path(path)
    py = python or nastran_python()
    fd = _open_op2(p)
    try:
        args = [py, "-I", str(_READER), f"/dev/fd/{fd}", ",".join(str(int(g)) for g in grids)]
        if subcase is not None:
            args.append(str(int(subcase)))
        try:
            run = subprocess.run(args, pass_fds=(fd,), capture_output=True, text=True,
                                 timeout=OP2_TIMEOUT_S, check=False)
        except subprocess.TimeoutExpired:
            raise InputError(f"{_label(p)}: pyNastran took more than {OP2_TIMEOUT_S} s "
                             "(OP2_TIMEOUT_S)") from None
    finally:
        os.close(fd)
    try:
        out = json.loads(run.stdout.strip().splitlines()[-1])
    except (ValueError, IndexError):
        out = None
    if isinstance(out, dict) and isinstance(out.get("error"), str):
        raise InputError(f"{_label(p)} {out['error'][:300]}")
    if run.returncode != 0 or not isinstance(out, dict):
        raise InputError(f"{_label(p)}: pyNastran's reader failed (exit code "
                         f"{run.returncode}); the file is not an OP2 it reads")
    return out


def _frequencies(lam: np.ndarray, rigid_below_hz: float, name: str) -> np.ndarray:
    f = np.sqrt(np.abs(lam)) / (2.0 * math.pi)
    rigid = f < rigid_below_hz
    bad = np.flatnonzero((lam < 0.0) & ~rigid)
    if bad.size:
        i = int(bad[0])
        raise InputError(f"{name}: mode {i + 1} has eigenvalue {lam[i]:.6g} < 0 (|f| = "
                         f"{f[i]:.4g} Hz, above the rigid-body bound {rigid_below_hz} Hz): "
                         "a mechanism or an unconverged solution")
    return np.where(rigid, 0.0, f)


def _check_damping(damping: float, key: str = "damping") -> None:
    """``damping`` (given as ``key``) is every elastic mode's damping ratio: in [0, 1)."""
    if not 0.0 <= damping < 1.0 or not math.isfinite(damping):
        raise InputError(f"{key} must be a ratio in [0, 1), got {quoted(damping)}")


def structure_from_tables(tables: dict[str, Any], *, interface: Sequence[str],
                          outputs: Sequence[str], damping: float, name: str = "",
                          rigid_below_hz: float = RIGID_BODY_HZ,
                          source: str = "OP2") -> ModalStructure:
    """The :class:`ModalStructure` of the reader's ``tables`` (module docstring).

    ``interface`` and ``outputs`` name grids of ``tables`` (their ids as text);
    ``damping`` is every elastic mode's damping ratio."""
    try:
        if tables.get("format") != _FORMAT:
            raise KeyError("format")
        grids: dict[str, Any] = tables["grids"]
        modes = [int(m) for m in tables["modes"]]
        lam = np.array(tables["eigenvalues"], dtype=float)
        gen = None
        lama = tables.get("lama")
        if lama is not None:
            by_mode = dict(zip((int(m) for m in lama["modes"]),
                               zip(lama["eigenvalues"], lama["generalised_masses"],
                                   strict=True), strict=True))
            missing = [m for m in modes if m not in by_mode]
            if missing:
                raise InputError(f"{source}: mode {missing[0]} of the eigenvectors is not "
                                 "in the eigenvalue table (LAMA)")
            lam = np.array([by_mode[m][0] for m in modes], dtype=float)
            gen = np.array([by_mode[m][1] for m in modes], dtype=float)
        if len(grids) > MAX_NODES:
            raise InputError(f"{source}: {len(grids)} grids; at most {MAX_NODES} "
                             "(MAX_NODES)")
        for g, v in grids.items():
            if int(v["cd"]) != 0:
                raise InputError(f"{source}: grid {g} gives its motion in coordinate system "
                                 f"{int(v['cd'])} (CD); wheeliso reads CD = 0 (basic) only")
        names = tuple(grids)
        shapes = np.array([np.array(grids[g]["shape"], dtype=float).T for g in names])
        positions = np.array([grids[g]["position"] for g in names], dtype=float)
    except InputError:
        raise
    except (KeyError, TypeError, ValueError) as exc:
        raise InputError(f"{source}: the reader's tables are damaged ({type(exc).__name__})"
                         ) from None
    _check_damping(damping)
    freq = _frequencies(lam, rigid_below_hz, source)
    from wheeliso.structure.modal_file import structure_or_refusal

    return structure_or_refusal(source, dict(
        name=name or f"from {Path(source).name}"[:200], frequencies_hz=freq,
        damping_ratios=np.where(freq == 0.0, 0.0, damping), node_names=names,
        node_positions_m=positions, shapes=shapes.reshape(len(names), 6, lam.size),
        interface_nodes=tuple(interface), output_nodes=tuple(outputs),
        generalised_masses=gen))


def convert_op2(path: str | Path, out: str | Path, *, interface: Sequence[int],
                outputs: Sequence[int], damping: float, name: str = "",
                subcase: int | None = None, rigid_below_hz: float = RIGID_BODY_HZ,
                python: str | None = None) -> ModalStructure:
    """Convert the OP2 ``path`` to the structure file ``out`` (netCDF, or CSV when it
    ends in ``.csv``) at the ``interface`` and ``outputs`` grids; returns the structure."""
    from wheeliso.structure.modal_file import save_structure

    _check_damping(damping)  # before the OP2 is read
    grids = list(dict.fromkeys([*interface, *outputs]))
    tables = read_op2_tables(path, grids, subcase, python)
    s = structure_from_tables(tables, interface=[str(g) for g in interface],
                              outputs=[str(g) for g in outputs],
                              damping=damping, name=name, rigid_below_hz=rigid_below_hz,
                              source=_label(path))
    save_structure(s, out)
    return s
