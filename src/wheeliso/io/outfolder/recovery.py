"""Finishing or undoing what an interrupted run left in the output folder, from its
journal (see :mod:`wheeliso.io.outfolder.folder`)."""

from __future__ import annotations

import json
import os
import shutil
import stat
from contextlib import suppress
from typing import Any

from wheeliso.io.outfolder.files import (
    _JOURNAL_FORMAT,
    _STAGING_PREFIX,
    JOURNAL,
    MANIFEST,
    OutputError,
    _fingerprint_at,
    _hash_at,
    _journal_job,
    _kind,
    _lstat,
    _open_dir,
    _output_name,
    _read_bounded,
    _shown,
    log,
    plain_name,
)
from wheeliso.io.outfolder.swap import _Swapping


class _Recovering(_Swapping):
    """Recovery from the journal an interrupted run left."""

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
