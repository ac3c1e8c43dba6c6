"""Staging a run's files and swapping them into the output folder all at once, undone on
failure (see :mod:`wheeliso.io.outfolder.folder`)."""

from __future__ import annotations

import os
import secrets
import shutil
import stat
from collections.abc import Sequence
from contextlib import suppress
from pathlib import Path
from typing import Any

from wheeliso.io.outfolder.files import (
    _DISK_FULL,
    _NOFOLLOW,
    _STAGING_PREFIX,
    JOURNAL,
    MANIFEST,
    OutputError,
    _file_id,
    _fingerprint_at,
    _hash_fd,
    _journal_bytes,
    _lstat,
    _manifest_bytes,
    _now,
    _open_dir,
    _output_name,
    _rename,
    _signals_deferred,
    _unlink_quiet,
    _write_atomic,
    _write_new,
    log,
)
from wheeliso.io.outfolder.manifest import _FolderBase


class _Swapping(_FolderBase):
    """The staging folder and the swap, journaled step by step."""

    # ---------------------------------------------------------------- writing

    def staging(self) -> Path:
        """The hidden folder to write this run's files into (inside the destination),
        created on the first call and recorded in the journal before anything is written
        into it."""
        if self._staging is None:
            name = self._new_dir()
            self._staging = name
            self._staging_fd = _open_dir(name, self.dir_fd)
            record = _journal_bytes({"state": "staging", "staging": name, "job": self.job})
            try:
                _write_atomic(JOURNAL, record, self.dir_fd)
            except OSError as exc:
                self._drop_staging()
                if exc.errno in _DISK_FULL:
                    raise self._disk_full(exc, len(record)) from None
                raise self._os_error(exc, "cannot write there") from None
        return self.path / self._staging

    def _new_dir(self) -> str:
        """Create a fresh ``.wheeliso-staging-*`` folder (``mkdir`` fails on anything
        already there, a link included); returns its name."""
        while True:
            name = _STAGING_PREFIX + secrets.token_hex(6)
            try:
                os.mkdir(name, 0o700, dir_fd=self.dir_fd)
                return name
            except FileExistsError:
                continue
            except OSError as exc:
                if exc.errno in _DISK_FULL:
                    raise self._disk_full(exc, 0) from None
                raise self._os_error(exc, "cannot write there") from None

    def _drop_staging(self) -> None:
        """Remove this run's staging folder and its journal (not committed, or done)."""
        if self._staging is None or self._fd is None:
            return
        if self._staging_fd is not None:
            os.close(self._staging_fd)
            self._staging_fd = None
        with suppress(OSError):
            shutil.rmtree(self._staging, dir_fd=self._fd)
        self._staging = None
        _unlink_quiet(JOURNAL, self._fd)
        with suppress(OSError):
            os.fsync(self._fd)

    def _staged_bytes(self) -> int:
        """Bytes of the regular files staged so far."""
        if self._staging_fd is None:
            return 0
        total = 0
        with suppress(OSError), os.scandir(self._staging_fd) as it:
            for e in it:
                with suppress(OSError):
                    st = e.stat(follow_symlinks=False)
                    if stat.S_ISREG(st.st_mode):
                        total += st.st_size
        return total

    def write_failed(self, exc: OSError) -> OutputError:
        """The one-line error for a writer that failed writing into :meth:`staging`
        (disk full: the bytes staged so far, which the run needs at least)."""
        if exc.errno in _DISK_FULL:
            return self._disk_full(exc, self._staged_bytes(), at_least=True)
        return OutputError(f"{self._where()}: cannot write there ({exc.strerror}); the "
                           "folder is as it was")

    def commit(self, names: Sequence[str]) -> list[str]:
        """Move the staged ``names`` into the folder, all or nothing; returns what was
        removed as stale (files an earlier run of this job recorded and this one did not
        write)."""
        self.staging()
        s_fd = self._staging_fd
        assert s_fd is not None and self._staging is not None
        names = list(names)
        for n in names:
            if not _output_name(n):
                raise ValueError(f"output name {n!r} must be a plain file name")
            st = _lstat(n, s_fd)
            if st is None or not stat.S_ISREG(st.st_mode):
                raise ValueError(f"output {n!r} was not staged")
        self.check(names)
        try:
            record = self._record(names, s_fd)
        except OSError as exc:
            raise self._os_error(exc, "cannot write there") from None
        stale = {n: f"{e.get('sha256')}@{e.get('file_id')}" for n, e in self._manifest.items()
                 if e.get("job") == self.job and n not in record}
        files = {n: e for n, e in self._manifest.items() if n not in record and n not in stale}
        now = _now()
        for n, r in record.items():
            files[n] = {"sha256": r["sha256"], "file_id": r["file_id"], "bytes": r["bytes"],
                        "job": self.job,
                        "written_utc": now, "command": self.command}
        needed = sum(r["bytes"] for r in record.values())
        with _signals_deferred():
            try:
                backup = self._new_dir()
                journal = {"state": "swapping", "job": self.job, "staging": self._staging,
                           "backup": backup, "names": record, "stale": stale,
                           "files": files}
                _write_atomic(JOURNAL, _journal_bytes(journal), self.dir_fd)
                _write_new(MANIFEST + ".tmp", _manifest_bytes(files), self.dir_fd)
            except OSError as exc:
                _unlink_quiet(MANIFEST + ".tmp", self.dir_fd)
                with suppress(OSError):
                    shutil.rmtree(backup, dir_fd=self.dir_fd)
                if exc.errno in _DISK_FULL:
                    raise self._disk_full(exc, needed) from None
                raise self._os_error(exc, "cannot write there") from None
            removed = self._swap(journal, manifest_staged=True)
            self._staging = None  # removed by the swap
            if self._staging_fd is not None:
                os.close(self._staging_fd)
                self._staging_fd = None
            self._manifest = files
            self.committed = True
        return removed

    def _record(self, names: Sequence[str], s_fd: int) -> dict[str, dict[str, Any]]:
        """Each staged file's hash and size (fsynced first: on disk before the journal
        says it is there) and what it replaces: None, "link" or the old file's hash."""
        record: dict[str, dict[str, Any]] = {}
        for n in names:
            fd = os.open(n, os.O_RDONLY | _NOFOLLOW, dir_fd=s_fd)
            try:
                os.fsync(fd)
                st = os.fstat(fd)
                record[n] = {"sha256": _hash_fd(fd), "bytes": st.st_size,
                             "file_id": _file_id(st)}  # kept by the rename into the folder
            finally:
                os.close(fd)
            old = _lstat(n, self.dir_fd)
            record[n]["old"] = None if old is None else (
                "link" if stat.S_ISLNK(old.st_mode) else _fingerprint_at(n, self.dir_fd))
        os.fsync(s_fd)
        return record

    def _swap(self, journal: dict[str, Any], *, manifest_staged: bool,
              plan: Sequence[tuple[str, str]] | None = None) -> list[str]:
        """Carry out a swap the journal records: previous files aside, new ones in, stale
        ones removed, the new manifest in place, the two folders and the journal removed.
        ``plan`` (recovery) lists the renames still to do; by default (a run's own swap),
        all of them, and on an error those done are undone and the journal is turned back
        into a staging record. An error in recovery, or a kill, leaves the journal, so
        the next run completes the swap."""
        fd = self.dir_fd
        names: dict[str, dict[str, Any]] = journal["names"]
        recovering = plan is not None
        if plan is None:
            plan = [("aside", n) for n, r in names.items() if r["old"] is not None]
            plan += [("in", n) for n in names]
        s_fd = _open_dir(journal["staging"], fd)
        b_fd = _open_dir(journal["backup"], fd)
        done: list[tuple[str, str]] = []
        try:
            if b_fd is None and any(step == "aside" for step, _ in plan):
                os.mkdir(journal["backup"], 0o700, dir_fd=fd)
                b_fd = _open_dir(journal["backup"], fd)
            for step, n in plan:
                if step == "aside":
                    assert b_fd is not None
                    _rename(n, n, fd, b_fd)
                else:
                    assert s_fd is not None
                    _rename(n, n, s_fd, fd)
                done.append((step, n))
            os.fsync(fd)
        except OSError as exc:
            if recovering:
                raise self._recovery_failed(exc) from None
            self._undo(exc, journal, done, s_fd, b_fd)
        finally:
            for d in (s_fd, b_fd):
                if d is not None:
                    os.close(d)
        try:
            return self._finish(journal, manifest_staged=manifest_staged)
        except OSError as exc:
            self._leave_for_recovery()
            raise self._recovery_failed(exc) from None

    def _leave_for_recovery(self) -> None:
        """Keep the journal and both folders of a swap that could not be finished nor
        undone: the next run, or ``wheeliso recover``, completes it."""
        self._staging = None
        if self._staging_fd is not None:
            os.close(self._staging_fd)
            self._staging_fd = None

    def _undo(self, exc: OSError, journal: dict[str, Any], done: list[tuple[str, str]],
              s_fd: int | None, b_fd: int | None) -> None:
        """Put the previous files back after a failed rename of this run's swap; raises
        the one-line error."""
        fd = self.dir_fd
        try:
            for step, n in reversed(done):
                if step == "aside":
                    os.replace(n, n, src_dir_fd=b_fd, dst_dir_fd=fd)
                else:
                    os.replace(n, n, src_dir_fd=fd, dst_dir_fd=s_fd)
        except OSError:  # the journal stays: the next run completes the swap
            self._leave_for_recovery()
            raise OutputError(f"{self._where()}: cannot write there ({exc.strerror}), and "
                              "the previous files could not all be put back; the next run "
                              "into the folder, or `wheeliso recover`, completes this "
                              "one") from None
        with suppress(OSError):
            shutil.rmtree(journal["backup"], dir_fd=fd)
        _unlink_quiet(MANIFEST + ".tmp", fd)
        try:  # the staging folder is this run's again, until __exit__ removes it
            _write_atomic(JOURNAL, _journal_bytes({"state": "staging", "job": self.job,
                                                   "staging": journal["staging"]}), fd)
        except OSError:
            _unlink_quiet(JOURNAL, fd)
        if exc.errno in _DISK_FULL:
            needed = sum(int(r["bytes"]) for r in journal["names"].values())
            raise self._disk_full(exc, needed) from None
        raise OutputError(f"{self._where()}: cannot write there ({exc.strerror}); the "
                          "folder is as it was") from None

    def _recovery_failed(self, exc: OSError) -> OutputError:
        return OutputError(
            f"{self._where()}: cannot finish the swap recorded in {JOURNAL} "
            f"({exc.strerror}); the files are all kept, and the next run into the folder, "
            "or `wheeliso recover`, completes it")

    def _finish(self, journal: dict[str, Any], *, manifest_staged: bool) -> list[str]:
        """After the renames: stale files, the manifest, the folders, the journal."""
        fd = self.dir_fd
        removed = []
        for n, digest in journal["stale"].items():
            if _fingerprint_at(n, fd) == digest:  # the file wheeliso wrote, not a copy
                try:
                    os.unlink(n, dir_fd=fd)
                    removed.append(n)
                except OSError as exc:
                    log.warning("%s: could not remove %r, an output of an earlier run (%s)",
                                self._where(), n, exc.strerror)
            elif _lstat(n, fd) is not None:
                log.warning("%s: left %r, which an earlier run wrote and which was "
                            "edited since", self._where(), n)
        if manifest_staged:
            _rename(MANIFEST + ".tmp", MANIFEST, fd, fd)
            os.fsync(fd)
        else:
            _write_atomic(MANIFEST, _manifest_bytes(journal["files"]), fd)
        for d in (journal["backup"], journal["staging"]):
            with suppress(OSError):
                shutil.rmtree(d, dir_fd=fd)
        os.unlink(JOURNAL, dir_fd=fd)
        os.fsync(fd)
        return removed
