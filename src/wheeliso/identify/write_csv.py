"""Writing a test's records as record files (the format :func:`read_test` reads,
docs/identify.md "Records"): a synthetic test to share, or to run the command on.

Each record becomes one CSV file in the folder given: ``time [s]``, its channels in N
and N m, and for a run-up its ``speed [rpm]``; a constant-speed record's speed is in a
``# speed_rpm`` line and its name (``speed_3000rpm.csv``). Numbers keep 10 significant
digits. An existing file is never overwritten."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from wheeliso.errors import InputError, excerpt, quoted
from wheeliso.identify.records import CHANNEL_UNITS, Record, TestData

__all__ = ["record_file_name", "write_test"]


def record_file_name(record: Record, index: int) -> str:
    """``speed_<rpm>rpm.csv`` for a constant-speed record, ``run_up_<index>.csv`` for a
    run-up (``index`` from 1)."""
    if record.speed_rpm is not None:
        return f"speed_{record.speed_rpm:g}rpm.csv"
    return f"run_up_{index}.csv"


def _comment(name: str) -> str:
    """A record's name as the comment line shows it: one printable line
    (:func:`~wheeliso.errors.excerpt`), ``,`` and ``;`` as blanks, so that a spreadsheet
    opening the file splits no cell off it (one starting ``=cmd|...`` would be a formula)."""
    return excerpt(name, 200).replace(",", " ").replace(";", " ")


def _write(record: Record, path: Path) -> None:
    n = record.n_samples
    cols = [np.arange(n) / record.sample_rate_hz, *record.data.T]
    head = ["time [s]", *(f"{c} [{CHANNEL_UNITS[c]}]" for c in record.channels)]
    if record.speed_trace_rpm is not None:
        cols.append(record.speed_trace_rpm)
        head.append("speed [rpm]")
    meta = "" if record.speed_rpm is None else f"# speed_rpm = {record.speed_rpm!r}\n"
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0),
                 0o644)
    with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
        f.write(f"# wheeliso test record: {_comment(record.name)}\n{meta}{','.join(head)}\n")
        np.savetxt(f, np.column_stack(cols), delimiter=",", fmt="%.10g")


def write_test(test: TestData, folder: str | Path) -> list[Path]:
    """Write every record of ``test`` into ``folder`` (created if missing; its parent
    must exist) and return the files written. A file already there is refused, not
    overwritten."""
    out = Path(folder)
    if out.is_symlink() or (out.exists() and not out.is_dir()):
        raise InputError(f"output folder {quoted(str(out))} is not a folder (or is a link)")
    out.mkdir(exist_ok=True)
    paths = [out / record_file_name(r, i) for i, r in enumerate(test.records, start=1)]
    if len(set(paths)) != len(paths):
        raise InputError("two records of the test have the same speed; write them to "
                         "separate folders")
    for p in paths:
        if os.path.lexists(p):
            raise InputError(f"{quoted(str(p))} exists; wheeliso does not overwrite a file")
    for r, p in zip(test.records, paths, strict=True):
        _write(r, p)
    return paths
