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
import hashlib
import json
import logging
import os
import re
import secrets
import shutil
import signal
import stat
from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager, suppress
from datetime import UTC, datetime
from pathlib import Path
from types import TracebackType
from typing import Any

from wheeliso._version import __version__
from wheeliso.errors import InputError, quoted

__all__ = ["MANIFEST", "LOCK", "JOURNAL", "KILL_AT_RENAME_ENV", "OutputError",
           "OutputFolder", "plain_name", "recover", "sha256_of"]

MANIFEST = ".wheeliso-manifest.json"
LOCK = ".wheeliso.lock"
JOURNAL = ".wheeliso-journal.json"
_RESERVED = ".wheeliso"  # every bookkeeping name starts so; no output may
_STAGING_PREFIX = ".wheeliso-staging-"
_MANIFEST_FORMAT = 1
#: The command part of a journal's ``job`` (``analyze``, ``study``, ``init-config``, or
#: ``<command>:<file name>`` of a single-file write, the name a plain output name).
_JOB = re.compile(r"[a-z][a-z-]{0,30}")
_JOURNAL_FORMAT = 1
#: Longest manifest or journal read [bytes]: a real one lists a few hundred files (kB).
MAX_BOOKKEEPING_BYTES = 64 * 2**20
#: Longest file name [bytes] (NAME_MAX of Linux and macOS file systems).
MAX_NAME_BYTES = 255

#: TEST ONLY. When set to N, the process kills itself with SIGKILL just before the N-th
#: rename this module makes (journal, outputs set aside and moved in, manifest), so the
#: crash-recovery tests can stop a real run at every step of its swap. Never set it
#: otherwise.
KILL_AT_RENAME_ENV = "WHEELISO_TEST_KILL_AT_RENAME"

_NOFOLLOW = os.O_NOFOLLOW | os.O_CLOEXEC
_DISK_FULL = (errno.ENOSPC, errno.EDQUOT)

log = logging.getLogger("wheeliso.io.outfolder.folder")


class OutputError(InputError):
    """The output folder cannot take this run's files (exit status 2, nothing written)."""


def plain_name(name: object) -> bool:
    """Whether ``name`` is a plain file name inside a folder (no separator, not ``.`` or
    ``..``, not empty, no NUL, at most :data:`MAX_NAME_BYTES`)."""
    if not isinstance(name, str) or name in ("", ".", "..") or "/" in name or "\0" in name:
        return False
    try:
        return len(name.encode("utf-8", "surrogateescape")) <= MAX_NAME_BYTES
    except UnicodeError:
        return False


def _output_name(name: object) -> bool:
    """A name wheeliso may write or remove as an output: plain, and not its own."""
    return plain_name(name) and not str(name).startswith(_RESERVED)


def _shown(text: str, limit: int = 60) -> str:
    """A name from the folder or its records, quoted for a message the one way messages
    quote (:func:`wheeliso.errors.quoted`: escaped, cut to ``limit``), with room for a
    file name."""
    return quoted(text, limit)


def sha256_of(path: Path) -> str:
    """SHA-256 of a regular file's bytes, as hex (never through a symbolic link)."""
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | _NOFOLLOW)
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise OSError(errno.EINVAL, "not a regular file", str(path))
        return _hash_fd(fd)
    finally:
        os.close(fd)


def _hash_fd(fd: int) -> str:
    h = hashlib.sha256()
    while block := os.read(fd, 1 << 20):
        h.update(block)
    return h.hexdigest()


def _lstat(name: str, dir_fd: int | None) -> os.stat_result | None:
    """The entry ``name`` itself (a link is not followed), or ``None`` when absent."""
    if dir_fd is None:
        return None
    try:
        return os.stat(name, dir_fd=dir_fd, follow_symlinks=False)
    except (FileNotFoundError, NotADirectoryError):
        return None


def _hashed_at(name: str, dir_fd: int | None) -> tuple[str, os.stat_result] | None:
    """SHA-256 and status of ``name`` when it is a regular file (opened once, never
    through a link), else None."""
    if dir_fd is None:
        return None
    try:
        fd = os.open(name, os.O_RDONLY | os.O_NONBLOCK | _NOFOLLOW, dir_fd=dir_fd)
    except OSError:  # ELOOP: a symbolic link; absent; unreadable
        return None
    try:
        st = os.fstat(fd)
        return (_hash_fd(fd), st) if stat.S_ISREG(st.st_mode) else None
    finally:
        os.close(fd)


def _hash_at(name: str, dir_fd: int | None) -> str | None:
    """SHA-256 of ``name`` when it is a regular file (never through a link), else None."""
    got = _hashed_at(name, dir_fd)
    return None if got is None else got[0]


def _file_id(st: os.stat_result) -> str:
    """A file's identity on this machine (device and inode): kept by a rename inside the
    folder, new for every file created, so nobody can write it into a manifest ahead."""
    return f"{st.st_dev}:{st.st_ino}"


def _fingerprint_at(name: str, dir_fd: int | None) -> str | None:
    """``sha256@device:inode`` of ``name`` when it is a regular file (never through a
    link), else None: what a manifest or journal must match before wheeliso replaces or
    removes a file, so a hand-written or copied record carrying a file's public hash owns
    nothing."""
    got = _hashed_at(name, dir_fd)
    return None if got is None else f"{got[0]}@{_file_id(got[1])}"


def _kind(st: os.stat_result) -> str:
    if stat.S_ISLNK(st.st_mode):
        return "a symbolic link"
    if stat.S_ISDIR(st.st_mode):
        return "a folder"
    if stat.S_ISREG(st.st_mode):
        return "a file"
    return "a special file (FIFO, socket or device)"


_renames = [0]


def _rename(src: str, dst: str, src_fd: int, dst_fd: int) -> None:
    """``os.replace`` between two open folders; the test-only kill point."""
    kill_at = os.environ.get(KILL_AT_RENAME_ENV)
    if kill_at:
        _renames[0] += 1
        if _renames[0] == int(kill_at):
            os.kill(os.getpid(), signal.SIGKILL)
    os.replace(src, dst, src_dir_fd=src_fd, dst_dir_fd=dst_fd)


def _unlink_quiet(name: str, dir_fd: int) -> None:
    with suppress(OSError):
        os.unlink(name, dir_fd=dir_fd)


def _write_new(name: str, data: bytes, dir_fd: int) -> None:
    """Create ``name`` (``O_EXCL``: never through a link, never over anything), write it
    whole and fsync it; on failure it is removed again."""
    fd = os.open(name, os.O_WRONLY | os.O_CREAT | os.O_EXCL | _NOFOLLOW, 0o644,
                 dir_fd=dir_fd)
    try:
        view = memoryview(data)
        while view:
            view = view[os.write(fd, view):]
        os.fsync(fd)
    except BaseException:
        os.close(fd)
        _unlink_quiet(name, dir_fd)
        raise
    os.close(fd)


def _write_atomic(name: str, data: bytes, dir_fd: int) -> None:
    """Replace ``name`` by ``data`` whole: a temporary file, fsynced, renamed, folder
    fsynced. A leftover temporary file (a killed run's) is removed first; anything else
    there makes the ``O_EXCL`` create fail."""
    tmp = name + ".tmp"
    st = _lstat(tmp, dir_fd)
    if st is not None and stat.S_ISREG(st.st_mode):
        os.unlink(tmp, dir_fd=dir_fd)
    _write_new(tmp, data, dir_fd)
    try:
        _rename(tmp, name, dir_fd, dir_fd)
    except BaseException:
        _unlink_quiet(tmp, dir_fd)
        raise
    os.fsync(dir_fd)


def _read_bounded(name: str, dir_fd: int) -> bytes:
    """The bytes of the regular file ``name`` (never through a link), at most
    :data:`MAX_BOOKKEEPING_BYTES`."""
    fd = os.open(name, os.O_RDONLY | os.O_NONBLOCK | _NOFOLLOW, dir_fd=dir_fd)
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise ValueError(f"it is {_kind(st)}")
        if st.st_size > MAX_BOOKKEEPING_BYTES:
            raise ValueError(f"it is larger than {MAX_BOOKKEEPING_BYTES} bytes")
        chunks = []
        while block := os.read(fd, 1 << 20):
            chunks.append(block)
        return b"".join(chunks)
    finally:
        os.close(fd)


def _open_dir(name: str, dir_fd: int) -> int | None:
    """A descriptor of the folder ``name`` (not through a link), or None when absent."""
    try:
        return os.open(name, os.O_RDONLY | os.O_DIRECTORY | _NOFOLLOW, dir_fd=dir_fd)
    except FileNotFoundError:
        return None


class OutputFolder:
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

    @property
    def dir_fd(self) -> int:
        """The descriptor of the open folder (for ``dir_fd=`` of the ``os`` functions)."""
        if self._fd is None:
            raise RuntimeError("the output folder is not open")
        return self._fd

    def _where(self) -> str:
        text = str(self.path)
        return f"{self.option} {_shown(text, 120) if len(text) > 120 else repr(text)}"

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

    def _os_error(self, exc: OSError, what: str) -> OutputError:
        if exc.errno == errno.ENAMETOOLONG:
            return OutputError(f"{self._where()}: {what} (a name in the path is longer than "
                               f"the file system allows, usually {MAX_NAME_BYTES} bytes)")
        return OutputError(f"{self._where()}: {what} ({exc.strerror})")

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

    # ---------------------------------------------------------------- writing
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

    def _disk_full(self, exc: OSError, needed: int, at_least: bool = False) -> OutputError:
        what = "no space left on device" if exc.errno == errno.ENOSPC else (
            "disk quota exceeded")
        code = errno.errorcode.get(exc.errno or 0, "?")
        more = "more than " if at_least else ""
        return OutputError(
            f"{self._where()}: {what} ({code}); this run needs {more}{needed} bytes there "
            f"({more}{needed / 2**20:.3g} MiB); the folder is as it was")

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

    # ---------------------------------------------------------------- recovery
    def _recover(self) -> str | None:
        """Finish or undo what an interrupted run left (see the module docstring);
        returns the one line saying what was done, or None when nothing was left."""
        fd = self.dir_fd
        said = None
        if _lstat(JOURNAL, fd) is not None:
            journal = self._read_journal()
            if journal["state"] == "staging":
                with suppress(OSError):
                    shutil.rmtree(journal["staging"], dir_fd=fd)
                os.unlink(JOURNAL, dir_fd=fd)
                os.fsync(fd)
                said = (f"{self._where()}: rolled back an interrupted "
                        f"{_shown(journal['job'])} run (it had replaced nothing): removed its "
                        "staging folder")
            else:
                plan = self._recovery_plan(journal)
                self._swap(journal, manifest_staged=False, plan=plan)
                said = (f"{self._where()}: completed the swap of an interrupted "
                        f"{_shown(journal['job'])} run: its {len(journal['names'])} new files "
                        "are in place, with their manifest")
        cleared = []
        for tmp in (JOURNAL + ".tmp", MANIFEST + ".tmp"):
            st = _lstat(tmp, fd)
            if st is not None and stat.S_ISREG(st.st_mode):
                os.unlink(tmp, dir_fd=fd)  # written by a run killed before its rename
                cleared.append(tmp)
        emptied, left = self._unrecorded_staging()
        if said is None and (cleared or emptied):
            said = (f"{self._where()}: rolled back an interrupted run (it had replaced "
                    f"nothing): removed {', '.join(cleared + emptied)}")
        if left:
            log.warning("%s: left %s: staging folders no wheeliso journal records (an older "
                        "wheeliso's, or not wheeliso's); look inside, then delete them",
                        self._where(), ", ".join(repr(n) for n in left))
        return said

    def _read_journal(self) -> dict[str, Any]:
        def bad(why: str) -> OutputError:
            return OutputError(
                f"{self._where()}: {JOURNAL} (the record of an interrupted run) {why}; "
                f"nothing was changed: look at the folder, then delete {JOURNAL}")

        try:
            data = json.loads(_read_bounded(JOURNAL, self.dir_fd).decode("utf-8"))
        except (OSError, ValueError) as exc:
            raise bad(f"cannot be read ({exc})" if isinstance(exc, OSError)
                      else "is not valid JSON") from None
        if not isinstance(data, dict) or data.get("wheeliso_journal") != _JOURNAL_FORMAT:
            raise bad("is not a wheeliso journal")
        state = data.get("state")
        dirs = ["staging"] + (["backup"] if state == "swapping" else [])
        job = data.get("job")
        if state not in ("staging", "swapping") or not _journal_job(job):
            raise bad("is not a wheeliso journal")
        for key in dirs:
            d = data.get(key)
            if not (plain_name(d) and str(d).startswith(_STAGING_PREFIX)):
                raise bad(f"names {key} folder {_shown(str(d))}, not a "
                          f"{_STAGING_PREFIX}* folder")
            st = _lstat(str(d), self.dir_fd)
            if st is not None and not stat.S_ISDIR(st.st_mode):
                raise bad(f"names {key} folder {d!r}, which is {_kind(st)}")
        if state == "staging":
            return data
        names, stale, files = data.get("names"), data.get("stale"), data.get("files")
        if not (isinstance(names, dict) and isinstance(stale, dict)
                and isinstance(files, dict)):
            raise bad("is not a wheeliso journal")
        for group in (names, stale, files):
            for n in group:
                if not _output_name(n):
                    raise bad(f"lists {_shown(n)}, which is not a plain file name of an "
                              "output in this folder")
        for r in names.values():
            if not (isinstance(r, dict) and isinstance(r.get("sha256"), str)
                    and isinstance(r.get("bytes"), int)
                    and (r.get("old") is None or isinstance(r.get("old"), str))):
                raise bad("is not a wheeliso journal")
        if not (all(isinstance(v, str) for v in stale.values())
                and all(isinstance(v, dict) for v in files.values())):
            raise bad("is not a wheeliso journal")
        return data

    def _recovery_plan(self, journal: dict[str, Any]) -> list[tuple[str, str]]:
        """The renames still to do, after checking every file is as the journal says."""
        fd = self.dir_fd
        s_fd = _open_dir(journal["staging"], fd)
        b_fd = _open_dir(journal["backup"], fd)
        try:
            aside: list[tuple[str, str]] = []
            moves: list[tuple[str, str]] = []
            for n, r in journal["names"].items():
                why = self._recovery_step(n, r, s_fd, b_fd, aside, moves)
                if why:
                    raise OutputError(
                        f"{self._where()}: cannot complete the interrupted "
                        f"{_shown(journal['job'])} run recorded in {JOURNAL}: {_shown(n)} "
                        f"{why}; nothing "
                        f"was changed (look at the folder, then delete {JOURNAL} and the "
                        f"folders {journal['staging']}, {journal['backup']})")
            return aside + moves
        finally:
            for d in (s_fd, b_fd):
                if d is not None:
                    os.close(d)

    def _recovery_step(self, n: str, r: dict[str, Any], s_fd: int | None, b_fd: int | None,
                       aside: list[tuple[str, str]], moves: list[tuple[str, str]]) -> str:
        fd = self.dir_fd
        staged, here, set_aside = _lstat(n, s_fd), _lstat(n, fd), _lstat(n, b_fd)
        if staged is None:  # moved in already
            if _hash_at(n, fd) != r["sha256"]:
                return "is neither staged nor the new file"
            return ""
        if _hash_at(n, s_fd) != r["sha256"]:
            return "was changed in the staging folder"
        if here is not None:
            if r["old"] is None or set_aside is not None:
                return "appeared in the folder since"
            now = "link" if stat.S_ISLNK(here.st_mode) else _fingerprint_at(n, fd)
            if now != r["old"]:
                return "was changed in the folder since"
            aside.append(("aside", n))
        elif r["old"] is not None and set_aside is None:
            return "is missing, its previous version too"
        moves.append(("in", n))
        return ""

    def _unrecorded_staging(self) -> tuple[list[str], list[str]]:
        """Remove empty ``.wheeliso-staging-*`` folders (a run killed between creating one
        and recording it); return their names and those of the others, which are left."""
        left, emptied = [], []
        with os.scandir(self.dir_fd) as it:
            entries = [e.name for e in it if e.name.startswith(_STAGING_PREFIX)
                       and e.is_dir(follow_symlinks=False)]
        for name in entries:
            try:
                os.rmdir(name, dir_fd=self.dir_fd)  # only if empty
                emptied.append(f"the empty folder {_shown(name)}")
            except OSError:
                left.append(name)
        return sorted(emptied), sorted(left)


def recover(path: Path, *, option: str = "recover") -> str:
    """Finish or undo an interrupted run in the folder ``path`` (``wheeliso recover``);
    returns one line saying what was done."""
    folder = OutputFolder(path, job="recover", option=option, create=False)
    with folder:
        pass
    return folder.recovered or (f"{folder._where()}: nothing to recover (no interrupted "
                                "run recorded there)")


def _journal_job(job: object) -> bool:
    """Whether a journal's ``job`` is one wheeliso writes (it is printed, so nothing else
    is read: no escape sequences, no 200 kB lines)."""
    if not isinstance(job, str):
        return False
    command, _, name = job.partition(":")
    return bool(_JOB.fullmatch(command)) and (
        not name and ":" not in job or (_output_name(name) and name.isprintable()))


def _journal_bytes(data: dict[str, Any]) -> bytes:
    body = {"wheeliso_journal": _JOURNAL_FORMAT, "wheeliso_version": __version__,
            "note": "an unfinished wheeliso run in this folder; the next run, or `wheeliso "
                    "recover`, finishes or undoes it", "pid": os.getpid(), **data}
    return (json.dumps(body, indent=1) + "\n").encode("utf-8")


def _manifest_bytes(files: dict[str, dict[str, Any]]) -> bytes:
    data = {"wheeliso_manifest": _MANIFEST_FORMAT, "wheeliso_version": __version__,
            "note": "files wheeliso wrote into this folder; a run replaces or removes "
                    "only these, and only while their hash matches",
            "files": dict(sorted(files.items()))}
    return (json.dumps(data, indent=2) + "\n").encode("utf-8")


def _now() -> str:
    return datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ")


def _read_small(fd: int) -> str:
    try:
        os.lseek(fd, 0, os.SEEK_SET)
        return os.read(fd, 200).decode("utf-8", "replace").strip()
    except OSError:
        return ""


@contextmanager
def _signals_deferred() -> Iterator[None]:
    """Hold SIGINT and SIGTERM while files are swapped or cleaned up; they are delivered
    (and handled) right after, when the folder is consistent again."""
    sigs = {signal.SIGINT, signal.SIGTERM}
    old = signal.pthread_sigmask(signal.SIG_BLOCK, sigs)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)
