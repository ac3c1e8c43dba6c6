"""Reading a test: one record file or a folder of them (docs/identify.md, "Records").

A folder is read file by file: its entries ending in ``.csv``, ``.h5`` or ``.hdf5`` (any
case), sorted by name, at most :data:`MAX_RECORD_FILES` of them; other files, hidden ones
and subfolders are left alone (not searched). A symbolic link named like a record is
refused, never followed; so is a record file whose name is not a label
(:func:`wheeliso.user_text.check_text`: one printable line, not starting like a
spreadsheet formula), since its name labels the record in messages and written records.
A CSV file is one record (:mod:`~wheeliso.identify.read_csv`), an HDF5 file one or more
(:mod:`~wheeliso.identify.read_hdf5`, imported only when one is met).
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from wheeliso.errors import InputError, excerpt, quoted
from wheeliso.identify.read_csv import read_record
from wheeliso.identify.records import Record, TestData
from wheeliso.reading import MAX_QUOTED_PATH
from wheeliso.user_text import check_text

__all__ = ["HDF5_SUFFIXES", "MAX_FOLDER_ENTRIES", "MAX_RECORD_FILES", "MAX_RECORD_NAME",
           "MAX_TEST_SAMPLES", "read_path"]

#: Most record files in a folder (a test of 50 speeds has 50).
MAX_RECORD_FILES = 500
#: Most entries of a folder looked at (files of any kind).
MAX_FOLDER_ENTRIES = 10_000
#: Most samples in all the records of a test: 50 speeds x 60 s x 5 kHz is 1.5e7; six
#: loads and a speed per sample take 56 bytes, so at most about 1.1 GB.
MAX_TEST_SAMPLES = 20_000_000
#: Suffixes of HDF5 record files.
HDF5_SUFFIXES = (".h5", ".hdf5")
#: Longest record file name (most file systems allow 255 bytes).
MAX_RECORD_NAME = 255


def _name(p: Path) -> str:
    return quoted(excerpt(str(p), MAX_QUOTED_PATH), MAX_QUOTED_PATH)


def _labelled(p: Path) -> Path:
    """``p``, its file name checked as a label (refused in one line naming it)."""
    check_text(p.name, "test record file name", MAX_RECORD_NAME)
    return p


def _record_files(folder: Path, name: str) -> list[Path]:
    files = []
    with os.scandir(folder) as it:
        for n, entry in enumerate(it):
            if n >= MAX_FOLDER_ENTRIES:
                raise InputError(f"test folder {name} has more than {MAX_FOLDER_ENTRIES} "
                                 "entries (MAX_FOLDER_ENTRIES)")
            low = entry.name.lower()
            if entry.name.startswith(".") or not low.endswith((".csv", *HDF5_SUFFIXES)):
                continue
            where = _name(folder / entry.name)
            if entry.is_symlink():
                raise InputError(f"test record {where} is a symbolic link; wheeliso reads "
                                 "no link it did not make: put the file itself there")
            files.append(_labelled(folder / entry.name))
    if not files:
        raise InputError(f"test folder {name} holds no record file (*.csv, *.h5, *.hdf5)")
    if len(files) > MAX_RECORD_FILES:
        raise InputError(f"test folder {name} holds {len(files)} record files; at most "
                         f"{MAX_RECORD_FILES} (MAX_RECORD_FILES)")
    return sorted(files)


def _read_file(p: Path, left: int) -> list[Record]:
    """The records of the file ``p``: CSV one, HDF5 (by its suffix) one or more, at most
    ``left`` samples in an HDF5 file (checked before its datasets are read)."""
    if p.suffix.lower() in HDF5_SUFFIXES:
        from wheeliso.identify.read_hdf5 import read_hdf5

        return read_hdf5(p, left)
    return [read_record(p)]


def read_path(path: Path) -> TestData:
    """The records of the file or folder ``path`` (module docstring)."""
    name = _name(path)
    try:
        st = os.lstat(path)
    except OSError:
        raise InputError(f"test {name} does not exist or cannot be read") from None
    if stat.S_ISLNK(st.st_mode):
        raise InputError(f"test {name} is a symbolic link; wheeliso reads no link it did "
                         "not make: name the file or folder itself")
    files = _record_files(path, name) if stat.S_ISDIR(st.st_mode) else [_labelled(path)]
    records: list[Record] = []
    total = 0
    for p in files:
        for rec in _read_file(p, MAX_TEST_SAMPLES - total):
            total += rec.n_samples
            if total > MAX_TEST_SAMPLES:
                raise InputError(f"test {name}: its records hold more than "
                                 f"{MAX_TEST_SAMPLES} samples in all (MAX_TEST_SAMPLES), "
                                 f"reached at record {rec.name}")
            records.append(rec)
    return TestData(records=tuple(records), source=str(path))
