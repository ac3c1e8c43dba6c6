"""The output folder's low-level steps: plain names, hashes and file identities, writes
that never follow a link, the test-only kill point, and the bytes of the manifest and the
journal (see :mod:`wheeliso.io.outfolder.folder`)."""

from __future__ import annotations

import errno
import hashlib
import json
import logging
import os
import re
import signal
import stat
from collections.abc import Iterator
from contextlib import contextmanager, suppress
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from wheeliso._version import __version__
from wheeliso.errors import InputError, quoted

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
