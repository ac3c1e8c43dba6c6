"""Output folders that never lose a user's data, and never reach outside themselves.

Every file wheeliso writes goes through an :class:`OutputFolder`:

- a **manifest** (``.wheeliso-manifest.json``) in the folder records each file wheeliso
  wrote there: its SHA-256, its size, the command that wrote it and which job it belongs
  to (``analyze`` or ``init-config``);
- a file wheeliso would write that is not in the manifest, or whose hash or identity
  (device and inode, recorded when wheeliso wrote it) no longer matches (the user edited,
  replaced or copied it; a manifest written by hand or copied from elsewhere therefore owns
  nothing), is a **blocker**: the run stops before anything is written, with a
  one-line error naming the file, unless ``force`` (``--force``) is given. Folders, and
  anything else that is not a regular file, are never replaced, not even with ``force``;
- outputs are **staged** in a hidden folder inside the destination and swapped in all at
  once: every blocker is checked first, the previous versions are set aside, the new files
  are moved in, and on any failure the previous versions are put back;
- files an earlier run of the same job recorded and this run did not write are removed,
  but only if they are unchanged since (an edited one is left, with a warning);
- a **lock** (``.wheeliso.lock``, ``flock``) keeps two runs out of one folder: the second
  is refused with a message naming the first's process;
- a folder created for the run is removed again when the run fails or is interrupted.

**Nothing outside the folder.** Every name wheeliso reads from a manifest or a journal, or
writes into the folder, is a plain file name in it: not empty, no ``/``, not ``.`` or
``..``, no NUL, at most 255 bytes, and not one of wheeliso's own ``.wheeliso*`` names. A
manifest listing anything else is refused with one line naming the entry, and nothing is
deleted. The folder is opened once (``O_DIRECTORY | O_NOFOLLOW``: ``--out`` itself may not
be a symbolic link) and every later step is relative to that descriptor (``dir_fd``), so
renaming or replacing a folder on the way cannot redirect it. No symbolic link in the
folder is ever followed, for reading or writing: new files are created with
``O_CREAT | O_EXCL | O_NOFOLLOW``, files are hashed and read through ``O_NOFOLLOW``, renames
and removals act on the link, never its target. A symbolic link (or a hard link, for the
files written in place: the lock and the study results) where an output or a bookkeeping
file should be is a one-line refusal; with ``force`` the link itself is replaced, its
target is never written. The report writers write by path into the staging folder, which
this run created (mode 0700) and only it writes; the swap then acts on its descriptor.

**Crash recovery.** A journal (``.wheeliso-journal.json``) records, written to a temporary
file, fsynced, renamed into place and the folder fsynced, each step before it is taken:
the staging folder before any output is written into it, and the whole swap (every name,
the hashes of the new and the previous file, the stale files and the new manifest) before
the first rename. The next run into the folder (or ``wheeliso recover DIR``) reads it:
before the swap began, the interrupted run is rolled back (its staging folder removed);
once it began, the swap is rolled forward to the complete new set (it can always be: the
new files are staged and their hashes recorded), after checking that every file is still
as the journal says (otherwise nothing is changed and the refusal names the file). Either
way one line says what was done, and only the folders the journal names are removed; a
``.wheeliso-staging-*`` folder no journal names is removed only when empty. So after any
kill (``SIGKILL`` included) the folder, once the next run has started, holds either the
complete previous set or the complete new one, and that run needs no ``--force``.

**Disk full.** ``ENOSPC`` or ``EDQUOT`` while writing the lock, a staged file, the journal
or the manifest is a one-line error (exit status 2) naming the folder and the bytes the
run needs; the folder is left as it was (no lock, staging folder or journal left behind).

POSIX only (``dir_fd``, ``O_NOFOLLOW``, ``flock``); Windows is not a target.

Nothing here knows what a report contains; the CLI names the files.
"""

from __future__ import annotations

import errno
import fcntl
import os
import stat
from pathlib import Path
from types import TracebackType

from wheeliso.io.outfolder.files import (
    _DISK_FULL,
    _NOFOLLOW,
    _STAGING_PREFIX,
    JOURNAL,
    KILL_AT_RENAME_ENV,
    LOCK,
    MANIFEST,
    OutputError,
    _kind,
    _lstat,
    _now,
    _read_small,
    _signals_deferred,
    _unlink_quiet,
    log,
    plain_name,
    sha256_of,
)
from wheeliso.io.outfolder.recovery import _Recovering

__all__ = ["MANIFEST", "LOCK", "JOURNAL", "KILL_AT_RENAME_ENV", "OutputError",
           "OutputFolder", "plain_name", "recover", "sha256_of"]


class OutputFolder(_Recovering):
    """A destination folder, locked for one run; see the module docstring.

    Parameters
    ----------
    path : Path
        The folder (created with its missing parents if absent and ``create``).
    job : str
        Which job writes (``"analyze"``, ``"init-config"``): stale files are only those an
        earlier run of the same job recorded.
    force : bool
        Replace files wheeliso did not record, or that were edited since, and symbolic
        links in the place of an output or a bookkeeping file (the link, not its target).
    command : sequence of str
        The command line, recorded in the manifest.
    option : str
        How the user named the folder in messages (``"--out"``).
    create : bool
        Create the folder when missing (``wheeliso recover`` does not).
    """

    # ---------------------------------------------------------------- lifecycle
    def __enter__(self) -> OutputFolder:
        self._prepare_folder()
        try:
            self._acquire_lock()
            try:
                self._check_bookkeeping()
                self.recovered = self._recover()
                if self.recovered and self.job != "recover":
                    log.warning("%s", self.recovered)
                self._manifest = self._read_manifest()
            except OSError as exc:  # the folder itself failing (EIO, EACCES, ...)
                raise self._os_error(exc, "cannot use that folder") from None
        except BaseException:
            self._release_lock()
            self._close()
            self._remove_created()
            raise
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        with _signals_deferred():
            try:
                self._drop_staging()
            finally:
                self._release_lock()
                self._close()
                if not self.committed:
                    self._remove_created()

    def _prepare_folder(self) -> None:
        try:
            self._make_folder()
        except OSError as exc:
            self._remove_created()
            raise self._os_error(exc, "cannot use that folder") from None
        try:
            self._fd = os.open(self.path, os.O_RDONLY | os.O_DIRECTORY | _NOFOLLOW)
        except OSError as exc:
            self._remove_created()
            if exc.errno in (errno.ELOOP, errno.ENOTDIR) and self.path.is_symlink():
                raise OutputError(
                    f"{self._where()} is a symbolic link; wheeliso writes only into a real "
                    f"folder (give the folder it points to)") from None
            if exc.errno == errno.ENOTDIR:
                raise OutputError(f"{self._where()} is a file, not a folder") from None
            raise self._os_error(exc, "cannot open that folder") from None
        if not os.access(self.path, os.W_OK | os.X_OK):
            self._close()
            raise OutputError(f"{self._where()}: cannot write there (permission denied)")

    def _make_folder(self) -> None:
        p = self.path
        if p.exists() and not p.is_dir():
            raise OutputError(f"{self._where()} is a file, not a folder")
        if not self.create and not p.exists():
            raise OutputError(f"{self._where()}: no such folder")
        missing = []
        q = p
        while not q.exists():
            if q.is_symlink():
                raise OutputError(f"{self._where()}: {str(q)!r} is a symbolic link to a "
                                  "missing folder")
            missing.append(q)
            if q.parent == q:
                break
            q = q.parent
        if q.exists() and not q.is_dir():
            raise OutputError(f"{self._where()}: {str(q)!r} is a file, not a folder")
        for d in reversed(missing):
            try:
                d.mkdir()
            except OSError as exc:
                self._remove_created()
                raise self._os_error(exc, f"cannot create folder {str(d)!r}") from None
            self._created.append(d)

    def _close(self) -> None:
        if self._staging_fd is not None:
            os.close(self._staging_fd)
            self._staging_fd = None
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None

    def _remove_created(self) -> None:
        for d in reversed(self._created):
            try:
                d.rmdir()  # only if empty: never removes anything the user put there
            except OSError:
                break
        self._created = []

    def _refuse_link(self, name: str, what: str = "") -> OutputError:
        return OutputError(
            f"{self._where()}: {name!r}{what} is a symbolic link; wheeliso never writes "
            "through one (remove it, or pass --force to replace the link itself; its "
            "target is never touched)")

    def _acquire_lock(self) -> None:
        fd_dir = self.dir_fd
        text = f"pid {os.getpid()}, since {_now()}".encode()
        while True:
            try:
                fd = os.open(LOCK, os.O_RDWR | os.O_CREAT | os.O_NONBLOCK | _NOFOLLOW, 0o644,
                             dir_fd=fd_dir)
            except OSError as exc:
                if exc.errno == errno.ELOOP:
                    if self.force:
                        os.unlink(LOCK, dir_fd=fd_dir)  # the link, not its target
                        continue
                    raise self._refuse_link(LOCK) from None
                if exc.errno in _DISK_FULL:
                    raise self._disk_full(exc, len(text)) from None
                raise self._os_error(exc, "cannot write there") from None
            st = os.fstat(fd)
            if not stat.S_ISREG(st.st_mode):
                os.close(fd)
                raise OutputError(f"{self._where()}: {LOCK!r} is {_kind(st)}, not wheeliso's "
                                  "lock file; move it away")
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as exc:
                holder = _read_small(fd)
                os.close(fd)
                if exc.errno in (errno.EAGAIN, errno.EACCES, errno.EWOULDBLOCK):
                    who = f" ({holder})" if holder else ""
                    raise OutputError(
                        f"{self._where()} is in use by another wheeliso run{who}; wait for "
                        "it to finish or choose another folder") from None
                raise
            # the holder before us may have removed the lock file after we opened it
            now = _lstat(LOCK, fd_dir)
            if now is not None and (now.st_ino, now.st_dev) == (st.st_ino, st.st_dev):
                break
            os.close(fd)
        if st.st_nlink > 1:  # a hard link: writing it would write the other name's file
            os.close(fd)
            if not self.force:
                raise OutputError(
                    f"{self._where()}: {LOCK!r} is a hard link to another file; wheeliso "
                    "will not write it (remove it, or pass --force to replace the link)")
            os.unlink(LOCK, dir_fd=fd_dir)
            self._acquire_lock()
            return
        self._lock_fd = fd
        try:
            os.ftruncate(fd, 0)
            os.write(fd, text)
        except OSError as exc:
            self._release_lock()  # no empty lock file left behind
            if exc.errno in _DISK_FULL:
                raise self._disk_full(exc, len(text)) from None
            raise self._os_error(exc, "cannot write there") from None

    def _release_lock(self) -> None:
        if self._lock_fd is None:
            return
        if self._fd is not None:
            _unlink_quiet(LOCK, self._fd)
        os.close(self._lock_fd)  # closing releases the flock
        self._lock_fd = None

    def _check_bookkeeping(self) -> None:
        """Refuse a link or a folder where a bookkeeping file goes (``force``: the link
        is removed, never its target), before any work."""
        for name in (MANIFEST, MANIFEST + ".tmp", JOURNAL, JOURNAL + ".tmp"):
            st = _lstat(name, self.dir_fd)
            if st is None or stat.S_ISREG(st.st_mode):
                continue
            if stat.S_ISLNK(st.st_mode):
                if not self.force:
                    raise self._refuse_link(name)
                os.unlink(name, dir_fd=self.dir_fd)
                continue
            raise OutputError(f"{self._where()}: {name!r} is {_kind(st)}, not a file of "
                              "wheeliso's; move it away")

    def state_path(self, name: str) -> Path:
        """A hidden file of wheeliso's own state in the folder (``.wheeliso-*``, e.g. a
        study's results file), written in place while this run holds the lock, kept for
        the next run; never in the manifest, so never a blocker nor removed as stale.
        Open it only relative to :attr:`dir_fd`, with ``O_NOFOLLOW``. A link (symbolic or
        hard) there is refused (``force``: the link is removed, never its target)."""
        if not plain_name(name) or not name.startswith(".wheeliso-") or name in (
                MANIFEST, LOCK, JOURNAL) or name.startswith(_STAGING_PREFIX):
            raise ValueError(f"state file name {name!r} must be a plain .wheeliso-* name")
        st = _lstat(name, self.dir_fd)
        if st is not None:
            linked = stat.S_ISLNK(st.st_mode) or (stat.S_ISREG(st.st_mode)
                                                 and st.st_nlink > 1)
            if linked and not self.force:
                raise (self._refuse_link(name) if stat.S_ISLNK(st.st_mode) else OutputError(
                    f"{self._where()}: {name!r} is a hard link to another file; wheeliso "
                    "will not write it (remove it, or pass --force to replace the link)"))
            if linked:
                os.unlink(name, dir_fd=self.dir_fd)
            elif not stat.S_ISREG(st.st_mode):
                raise OutputError(f"{self._where()}: {name!r} is {_kind(st)}, not a file of "
                                  "wheeliso's; move it away")
        return self.path / name


def recover(path: Path, *, option: str = "recover") -> str:
    """Finish or undo an interrupted run in the folder ``path`` (``wheeliso recover``);
    returns one line saying what was done."""
    folder = OutputFolder(path, job="recover", option=option, create=False)
    with folder:
        pass
    return folder.recovered or (f"{folder._where()}: nothing to recover (no interrupted "
                                "run recorded there)")
