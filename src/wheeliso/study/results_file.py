"""The results file of a study: every evaluated design, appended as chunks finish.

``.wheeliso-study.jsonl`` in the ``--out`` folder (next to wheeliso's manifest and lock,
written while the folder's lock is held): a JSON header line (the study's SHA-256, its
seed, the table's columns) and one line per design: its parameter values and its metric
values as JSON numbers (Python writes the shortest text that reads back to the same
double, so a served value equals the computed one to the last bit) and its error.
A run appends whole chunks and flushes them; a rerun of the same study file serves
every design found there (resume). A last line cut short by a kill is dropped and its
chunk evaluated again. The results of a different study file (or of an edited one, or
of the base design edited) are refused, never mixed.

Given the output folder's descriptor (``dir_fd``), every open is relative to it and never
follows a symbolic link (``O_NOFOLLOW``); a file with other hard links is refused before
anything is written into it. No space left while appending is a one-line error; the rows
appended before are kept for the rerun.
"""

from __future__ import annotations

import errno
import json
import math
import os
import stat
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import IO, Any

from wheeliso.errors import InputError

__all__ = ["RESULTS_FILE", "ResultsFile", "Row", "holds_designs"]

RESULTS_FILE = ".wheeliso-study.jsonl"
_FORMAT = 1

#: Largest results file read back [bytes]: a design's line is 1-3 kB, so this holds some
#: 100 000 designs, far beyond a study's hours; a larger file (a sparse or hostile one)
#: is refused from its size before it is read, so it cannot exhaust memory.
MAX_RESULTS_BYTES = 256 * 2**20

#: One design: (its parameter values, column -> metric value, error or "").
Row = tuple[tuple[float, ...], Mapping[str, float], str]


class ResultsFile:
    """The open results file; see the module docstring.

    Parameters
    ----------
    path : Path
        The file (created when absent).
    study_sha256 : str
        The study's hash; a file holding another is refused.
    seed : int
        The seed to record when the file is new; :attr:`seed` is the recorded one.
    columns : sequence of str
        The metric columns; a file with other columns (another wheeliso) is refused.
    dir_fd : int, optional
        The descriptor of the folder holding ``path``: the file is then opened relative to
        it, by its name.
    """

    def __init__(self, path: Path, *, study_sha256: str, seed: int,
                 columns: Sequence[str], dir_fd: int | None = None) -> None:
        self.path = path
        self._dir_fd = dir_fd
        self._broken = False
        self.columns = tuple(columns)
        self.rows: dict[tuple[float, ...], tuple[dict[str, float], str]] = {}
        header = {"wheeliso_study_results": _FORMAT, "study_sha256": study_sha256,
                  "seed": seed, "columns": list(self.columns)}
        try:
            os.stat(self._name, dir_fd=dir_fd, follow_symlinks=False)
            exists = True
        except FileNotFoundError:
            exists = False
        if exists:
            self.seed = self._load(header)
            self._file: IO[str] = self._open(os.O_WRONLY | os.O_APPEND, "a")
        else:
            self.seed = seed
            self._file = self._open(os.O_WRONLY | os.O_CREAT | os.O_EXCL, "w")
            self._write(json.dumps(header) + "\n")
        self.resumed = len(self.rows)

    @property
    def _name(self) -> str:
        return self.path.name if self._dir_fd is not None else str(self.path)

    def _open(self, flags: int, mode: str) -> IO[Any]:
        """The file, opened with ``flags`` and never through a link (``O_TRUNC`` only
        after the checks)."""
        try:
            fd = os.open(self._name, (flags & ~os.O_TRUNC) | os.O_NOFOLLOW | os.O_CLOEXEC
                         | os.O_NONBLOCK, 0o644, dir_fd=self._dir_fd)
        except OSError as exc:
            if exc.errno == errno.ELOOP:
                raise InputError(f"{self.path} is a symbolic link; wheeliso never reads or "
                                 "writes through one (remove it)") from None
            raise self._failed(exc, 0) from None
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode) or (flags & os.O_ACCMODE != os.O_RDONLY
                                            and st.st_nlink > 1):
            os.close(fd)
            what = "a hard link to another file" if stat.S_ISREG(st.st_mode) else (
                "not a regular file")
            raise InputError(f"{self.path} is {what}; wheeliso will not write it (remove "
                             "it)")
        os.set_blocking(fd, True)
        if flags & os.O_TRUNC:
            os.ftruncate(fd, 0)
        if "b" in mode:
            return os.fdopen(fd, mode)
        return os.fdopen(fd, mode, encoding="utf-8")

    def _failed(self, exc: OSError, size: int) -> InputError:
        if exc.errno in (errno.ENOSPC, errno.EDQUOT):
            return InputError(
                f"{self.path.parent}: {exc.strerror} while adding {size} bytes to the study "
                f"results file {self.path.name}; the designs evaluated before are kept "
                "there (free some space and run the same command again to resume)")
        return InputError(f"{self.path}: cannot write it ({exc.strerror})")

    def _write(self, text: str) -> None:
        try:
            self._file.write(text)
            self._flush()
        except OSError as exc:
            self._broken = True
            raise self._failed(exc, len(text.encode("utf-8"))) from None

    def _load(self, header: Mapping[str, Any]) -> int:
        with self._open(os.O_RDONLY, "rb") as f:
            size = os.fstat(f.fileno()).st_size
            data = f.read(MAX_RESULTS_BYTES + 1) if size <= MAX_RESULTS_BYTES else b""
            if size > MAX_RESULTS_BYTES or len(data) > MAX_RESULTS_BYTES:
                raise InputError(
                    f"{self.path} holds {max(size, len(data))} bytes, more than a study's "
                    f"results file may ({MAX_RESULTS_BYTES} bytes, MAX_RESULTS_BYTES); move "
                    "it away or choose another --out")
            lines = data.split(b"\n")
        try:
            old = json.loads(lines[0])
            if not isinstance(old, dict) or old.get("wheeliso_study_results") != _FORMAT:
                raise ValueError
        except ValueError:
            raise InputError(f"{self.path} is not a wheeliso study results file; move it "
                             "away or choose another --out") from None
        if not any(line.strip() for line in lines[1:]):
            # no design yet (a run stopped before its first chunk, e.g. by a misspelt
            # metric): start afresh, whichever study wrote the header, so fixing the study
            # file and running again is not refused as "another study"
            with self._open(os.O_WRONLY | os.O_TRUNC, "w") as f:
                f.write(json.dumps(header) + "\n")
            return int(header["seed"])
        if old.get("study_sha256") != header["study_sha256"]:
            raise InputError(
                f"{self.path.parent} holds the results of another study file (or of this one, "
                "or its base design, before an edit); choose another --out, or delete "
                f"{self.path.name} there to start this study afresh")
        if old.get("columns") != header["columns"]:
            raise InputError(f"{self.path} has other metric columns (another wheeliso "
                             "version); choose another --out")
        good = len(lines[0]) + 1
        for line in lines[1:-1]:  # the part after the last newline is never a whole row
            try:
                rec = json.loads(line)
                self.rows[tuple(float(x) for x in rec["p"])] = (
                    {c: float(v) for c, v in zip(self.columns, rec["v"], strict=True)},
                    str(rec["e"]))
            except (ValueError, KeyError, TypeError):
                break  # a line cut short by a kill: it and what follows are dropped
            good += len(line) + 1
        with self._open(os.O_RDWR, "r+b") as f:
            f.truncate(good)
        return int(old["seed"])

    def get(self, point: tuple[float, ...]) -> tuple[dict[str, float], str] | None:
        """The stored metrics and error of a point, or ``None``."""
        return self.rows.get(point)

    def append(self, rows: Iterable[Row]) -> None:
        """Store rows (one chunk) and flush them to disk."""
        text = []
        for point, values, error in rows:
            vals = [float(values.get(c, math.nan)) for c in self.columns]
            text.append(json.dumps({"p": list(point), "v": vals, "e": error}) + "\n")
            self.rows[point] = (dict(zip(self.columns, vals, strict=True)), error)
        self._write("".join(text))

    def _flush(self) -> None:
        self._file.flush()
        os.fsync(self._file.fileno())

    def close(self) -> None:
        """Close the file (every row is already on disk)."""
        try:
            self._file.close()
        except OSError as exc:
            if not self._broken:  # the error of the failed write is already raised
                raise self._failed(exc, 0) from None


def holds_designs(path: Path) -> bool:
    """Whether the results file at ``path`` holds any design: a line after its header
    (a file without one is started afresh by :class:`ResultsFile`). Reads at most up to
    the first design line."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC)
    except OSError:
        return False
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            return False
        with os.fdopen(os.dup(fd), "rb") as f:
            f.readline(1 << 20)  # the header (bounded: a line of a hostile file may be huge)
            while line := f.readline(1 << 20):
                if line.strip():
                    return True
            return False
    except OSError:
        return False
    finally:
        os.close(fd)
