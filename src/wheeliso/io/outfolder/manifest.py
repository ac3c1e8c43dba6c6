"""What in the output folder is wheeliso's: the manifest read back, and the blockers
(see :mod:`wheeliso.io.outfolder.folder`)."""

from __future__ import annotations

import errno
import json
import stat
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from wheeliso.io.outfolder.files import (
    MANIFEST,
    MAX_NAME_BYTES,
    OutputError,
    _fingerprint_at,
    _kind,
    _lstat,
    _output_name,
    _read_bounded,
    _shown,
    log,
)


class _FolderBase:
    """The open folder's state and its manifest; :class:`~wheeliso.io.outfolder.folder.
    OutputFolder` adds the lock and the lifecycle, its other bases the swap and recovery."""

    def __init__(self, path: Path, *, job: str, force: bool = False,
                 command: Sequence[str] = (), option: str = "--out",
                 create: bool = True) -> None:
        self.path = Path(path)
        self.job = job
        self.force = force
        self.command = list(command)
        self.option = option
        self.create = create
        #: What recovering an interrupted earlier run did (one line), or None.
        self.recovered: str | None = None
        self._created: list[Path] = []
        self._fd: int | None = None
        self._lock_fd: int | None = None
        self._staging: str | None = None
        self._staging_fd: int | None = None
        self._manifest: dict[str, dict[str, Any]] = {}
        self.committed = False

    @property
    def dir_fd(self) -> int:
        """The descriptor of the open folder (for ``dir_fd=`` of the ``os`` functions)."""
        if self._fd is None:
            raise RuntimeError("the output folder is not open")
        return self._fd

    def _where(self) -> str:
        text = str(self.path)
        return f"{self.option} {_shown(text, 120) if len(text) > 120 else repr(text)}"

    def _os_error(self, exc: OSError, what: str) -> OutputError:
        if exc.errno == errno.ENAMETOOLONG:
            return OutputError(f"{self._where()}: {what} (a name in the path is longer than "
                               f"the file system allows, usually {MAX_NAME_BYTES} bytes)")
        return OutputError(f"{self._where()}: {what} ({exc.strerror})")

    def _disk_full(self, exc: OSError, needed: int, at_least: bool = False) -> OutputError:
        what = "no space left on device" if exc.errno == errno.ENOSPC else (
            "disk quota exceeded")
        code = errno.errorcode.get(exc.errno or 0, "?")
        more = "more than " if at_least else ""
        return OutputError(
            f"{self._where()}: {what} ({code}); this run needs {more}{needed} bytes there "
            f"({more}{needed / 2**20:.3g} MiB); the folder is as it was")

    # ---------------------------------------------------------------- manifest
    def _read_manifest(self) -> dict[str, dict[str, Any]]:
        if _lstat(MANIFEST, self.dir_fd) is None:
            return {}
        try:
            data = json.loads(_read_bounded(MANIFEST, self.dir_fd).decode("utf-8"))
            files = data["files"]
            if not isinstance(files, dict):
                raise TypeError
        except (OSError, ValueError, KeyError, TypeError):
            # unknown history: nothing in the folder counts as ours
            log.warning("%s: %s is not a wheeliso manifest; treating every file there as "
                        "the user's", self._where(), MANIFEST)
            return {}
        self._check_entries(files, MANIFEST)
        try:
            return {str(k): dict(v) for k, v in files.items()}
        except (ValueError, TypeError):
            log.warning("%s: %s is not a wheeliso manifest; treating every file there as "
                        "the user's", self._where(), MANIFEST)
            return {}

    def _check_entries(self, names: Iterable[str], record: str) -> None:
        for name in names:
            if not _output_name(name):
                raise OutputError(
                    f"{self._where()}: {record} lists {_shown(name)}, which is not a plain "
                    "file name of an output in this folder; nothing was changed (move "
                    f"{record} away if wheeliso did not write it)")

    def _ours(self, name: str) -> bool:
        """Whether ``name`` is a regular file wheeliso recorded and nobody changed since."""
        entry = self._manifest.get(name)
        if entry is None or not isinstance(entry.get("file_id"), str):
            return False  # a record without the file's identity (hand-written, copied, or
            # an older wheeliso's) owns nothing
        return f"{entry.get('sha256')}@{entry['file_id']}" == _fingerprint_at(name,
                                                                              self.dir_fd)

    def check(self, names: Iterable[str]) -> None:
        """Refuse (``OutputError``) if any of ``names`` may not be replaced.

        Called before the work starts, so a run that would be refused wastes no time, and
        again by :meth:`commit` just before the swap.
        """
        for name in names:
            if not _output_name(name):
                raise OutputError(
                    f"{self._where()}: {_shown(name)} is not a file name wheeliso can write "
                    f"there (a plain name of at most {MAX_NAME_BYTES} bytes, not one of "
                    "wheeliso's own .wheeliso* names)")
            st = _lstat(name, self.dir_fd)
            if st is None:
                continue
            if not stat.S_ISREG(st.st_mode):
                if stat.S_ISLNK(st.st_mode) and self.force:
                    continue  # the rename replaces the link itself, never its target
                raise OutputError(
                    f"{self._where()}: {name!r} is {_kind(st)}; wheeliso will not replace it "
                    "(move it away or choose another folder)")
            if self.force or self._ours(name):
                continue
            entry = self._manifest.get(name)
            why = ("was not written by wheeliso" if entry is None else
                   "is recorded without its file identity (a manifest written by hand or by "
                   "a wheeliso before 0.2), so wheeliso cannot tell it is its own,"
                   if not isinstance(entry.get("file_id"), str) else
                   "was edited since wheeliso wrote it")
            raise OutputError(
                f"{self._where()}: {name!r} {why} and would be overwritten; move it away, "
                "choose another folder, or pass --force to replace it")
