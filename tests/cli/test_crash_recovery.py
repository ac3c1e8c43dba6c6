"""A run killed at any rename of its swap leaves a folder that recovers by itself
(issue 21, section 2), and a full disk is exit status 2 with the folder as it was.

The kills are real: a subprocess with ``WHEELISO_TEST_KILL_AT_RENAME=N`` (test only,
io/outfolder/files.py) sends itself SIGKILL just before its N-th rename. N runs from 1 until the
process finishes; after each kill the next run (or ``wheeliso recover``) must find either
the complete previous set or the complete new one, with a manifest that matches it, and
proceed without ``--force``.
"""

from __future__ import annotations

import errno
import hashlib
import json
import logging
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from wheeliso.cli import main
from wheeliso.io.outfolder import swap
from wheeliso.io.outfolder.folder import (
    JOURNAL,
    KILL_AT_RENAME_ENV,
    LOCK,
    MANIFEST,
    OutputError,
    OutputFolder,
    recover,
)

ROOT = Path(__file__).resolve().parents[2]
OLD = {"a.txt": b"old a", "b.txt": b"old b", "d.txt": b"old d (stale in the new run)"}
NEW = {"a.txt": b"new a", "b.txt": b"new b", "c.txt": b"new c"}
USER = {"mine.txt": b"the user's"}

#: The run the subprocess does: three files into the folder, over two previous ones.
SCRIPT = textwrap.dedent("""
    import sys
    from pathlib import Path
    from wheeliso.io.outfolder.folder import OutputFolder
    new = {"a.txt": b"new a", "b.txt": b"new b", "c.txt": b"new c"}
    with OutputFolder(Path(sys.argv[1]), job="analyze") as f:
        for n, data in new.items():
            (f.staging() / n).write_bytes(data)
        f.commit(list(new))
""")


def _env(kill_at: int | None) -> dict[str, str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    env.pop(KILL_AT_RENAME_ENV, None)
    if kill_at is not None:
        env[KILL_AT_RENAME_ENV] = str(kill_at)
    return env


def _run(args: list[str], kill_at: int | None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, *args], env=_env(kill_at), capture_output=True,
                          text=True, check=False, timeout=300)


def _contents(out: Path) -> dict[str, bytes]:
    """The folder's files besides wheeliso's bookkeeping (a folder or link fails)."""
    found = {}
    for p in out.iterdir():
        if p.name in (MANIFEST, LOCK):
            continue
        assert p.is_file() and not p.is_symlink(), f"{p.name} left in the folder"
        found[p.name] = p.read_bytes()
    return found


def _consistent(out: Path, job: str = "analyze") -> dict[str, bytes]:
    """The job's files, checked against the manifest: every recorded file there with its
    recorded hash, nothing else of the job's. Returns them."""
    files = json.loads((out / MANIFEST).read_text())["files"]
    ours = {n for n, e in files.items() if e["job"] == job}
    here = _contents(out)
    for n in ours:
        assert hashlib.sha256(here[n]).hexdigest() == files[n]["sha256"], n
    return {n: here[n] for n in ours}


def _old_folder(out: Path) -> None:
    out.mkdir()
    with OutputFolder(out, job="analyze") as f:
        for n, data in OLD.items():
            (f.staging() / n).write_bytes(data)
        f.commit(list(OLD))
    for n, data in USER.items():
        (out / n).write_bytes(data)


@pytest.mark.slow  # 8 kill points x a subprocess each (~30 s); runs with --full
def test_every_kill_point_of_a_swap_recovers_to_one_complete_set(tmp_path, caplog):
    seen = {"old": 0, "new": 0}
    n = 0
    while True:
        n += 1
        out = tmp_path / f"kill{n}"
        _old_folder(out)
        proc = _run(["-c", SCRIPT, str(out)], kill_at=n)
        if proc.returncode == 0:
            break
        assert proc.returncode == -signal.SIGKILL, proc.stderr
        caplog.clear()
        if n % 2:  # the next run recovers by itself, and needs no --force
            with caplog.at_level(logging.WARNING, "wheeliso"), \
                    OutputFolder(out, job="analyze") as f:
                state = _consistent(out)
                f.check(list(NEW))
            said = [r.getMessage() for r in caplog.records]
        else:  # wheeliso recover, a real command
            proc = _run(["-m", "wheeliso", "recover", str(out)], kill_at=None)
            assert proc.returncode == 0 and proc.stderr == "", proc.stderr
            said = proc.stdout.strip().splitlines()
            state = _consistent(out)
        assert len(said) == 1, said
        assert state in (OLD, NEW), (n, state)
        which = "old" if state == OLD else "new"
        seen[which] += 1
        assert ("rolled back" if which == "old" else "completed the swap") in said[0]
        assert {k: v for k, v in _contents(out).items() if k in USER} == USER
        assert set(_contents(out)) == set(state) | set(USER)  # no journal, no staging
        proc = _run(["-c", SCRIPT, str(out)], kill_at=None)  # and the rerun: no --force
        assert proc.returncode == 0, proc.stderr
        assert _consistent(out) == NEW
    # 1 journal of the staging folder, 1 of the swap, 2 files aside, 3 in, 1 manifest
    assert n == 9, n
    assert seen == {"old": 2, "new": 6}  # before the swap's journal: back; after: forward
    assert _consistent(tmp_path / "kill9") == NEW


@pytest.mark.slow  # runs with --full (the fast run stays under 2 min)
def test_a_kill_during_recovery_is_recovered_too(tmp_path):
    out = tmp_path / "out"
    _old_folder(out)
    assert _run(["-c", SCRIPT, str(out)], kill_at=4).returncode == -signal.SIGKILL
    # recovery renames b.txt aside, then moves a.txt, b.txt, c.txt in: kill it at its 2nd
    proc = _run(["-m", "wheeliso", "recover", str(out)], kill_at=2)
    assert proc.returncode == -signal.SIGKILL
    assert (out / JOURNAL).exists()
    assert "completed the swap" in recover(out)
    assert _consistent(out) == NEW
    assert recover(out).endswith("nothing to recover (no interrupted run recorded there)")


@pytest.mark.slow
def test_init_config_killed_at_each_rename(tmp_path, capsys):
    target = tmp_path / "cfg" / "design.toml"
    assert main(["init-config", str(target)]) == 0
    old = target.read_bytes()
    n = 0
    while True:
        n += 1
        proc = _run(["-m", "wheeliso", "init-config", str(target), "--template", "platform"],
                    kill_at=n)
        if proc.returncode == 0:
            break
        assert proc.returncode == -signal.SIGKILL
        assert main(["init-config", str(target)]) == 0  # recovers, then writes: no --force
        assert "wheeliso: warning:" in capsys.readouterr().err
        assert target.read_bytes() == old
        assert sorted(p.name for p in target.parent.iterdir()) == [MANIFEST, "design.toml"]
    assert n == 6  # staging journal, swap journal, the old file aside, the new in, manifest


@pytest.mark.slow
def test_a_killed_analyze_recovers_to_its_complete_report(tmp_path):
    """One real analysis, killed with half its files moved in."""
    from wheeliso import zhou_li_2012
    from wheeliso.io.reports.write import report_files

    out = tmp_path / "out"
    proc = _run(["-m", "wheeliso", "analyze", "--out", str(out), "--quiet"], kill_at=6)
    assert proc.returncode == -signal.SIGKILL
    names = report_files(zhou_li_2012())
    assert len(names) > 6
    said = recover(out)
    assert "completed the swap" in said and f"{len(names)} new files" in said
    assert set(_consistent(out)) == set(names) == set(_contents(out))
    with OutputFolder(out, job="analyze") as f:
        f.check(names)  # the next analyze needs no --force


def test_staging_folders_are_removed_only_when_recorded_or_empty(tmp_path):
    out = tmp_path / "out"
    _old_folder(out)
    (out / ".wheeliso-staging-abc").mkdir()  # empty: a kill before it was recorded
    (out / ".wheeliso-staging-mine").mkdir()  # not empty, recorded nowhere: left
    (out / ".wheeliso-staging-mine" / "notes.txt").write_text("keep")
    with OutputFolder(out, job="analyze"):
        pass
    assert not (out / ".wheeliso-staging-abc").exists()
    assert (out / ".wheeliso-staging-mine" / "notes.txt").read_text() == "keep"


def test_a_journal_that_does_not_match_the_folder_changes_nothing(tmp_path):
    out = tmp_path / "out"
    _old_folder(out)
    assert _run(["-c", SCRIPT, str(out)], kill_at=5).returncode == -signal.SIGKILL
    (out / "c.txt").write_bytes(b"the user put this here since")  # c.txt was not there
    def state() -> dict[str, bytes | None]:  # the killed run's lock is the next one's
        return {p.name: (p.read_bytes() if p.is_file() else None) for p in out.iterdir()
                if p.name != LOCK}

    before = state()
    with pytest.raises(OutputError, match=r"'c.txt' appeared in the folder since; nothing "
                                          "was changed"):
        recover(out)
    assert state() == before


# --------------------------------------------------------- disk full
@pytest.mark.parametrize("code", [errno.ENOSPC, errno.EDQUOT])
@pytest.mark.parametrize("at", [1, 2, 3, 4])
def test_disk_full_while_writing_bookkeeping_is_exit_2_and_the_folder_as_it_was(
        tmp_path, monkeypatch, capsys, code, at):
    """os.write is used for the lock (1st), the staging journal (2nd), the swap journal
    (3rd) and the manifest (4th): fail each."""
    target = tmp_path / "cfg" / "design.toml"
    assert main(["init-config", str(target)]) == 0
    before = {p.name: p.read_bytes() for p in target.parent.iterdir()}
    real, calls = os.write, {"n": 0}

    def write(fd, data):
        calls["n"] += 1
        if calls["n"] == at:
            raise OSError(code, os.strerror(code))
        return real(fd, data)

    # os.write is called by the lock (io/outfolder/folder.py) and by files._write_new
    # (the journal and the manifest): patched where both find it
    monkeypatch.setattr(os, "write", write)
    assert main(["init-config", str(target), "--template", "platform"]) == 2
    monkeypatch.setattr(os, "write", real)
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    word = "no space left on device (ENOSPC)" if code == errno.ENOSPC else (
        "disk quota exceeded (EDQUOT)")
    assert f"init-config folder {str(target.parent)!r}: {word}; this run needs " in err[0]
    assert "the folder is as it was" in err[0]
    assert {p.name: p.read_bytes() for p in target.parent.iterdir()} == before


def test_disk_full_names_the_bytes_the_swap_needs(tmp_path, monkeypatch):
    """The manifest's temporary file is the last write before the renames: the message
    names the staged bytes (3 + 3 + 3 here)."""
    out = tmp_path / "out"
    _old_folder(out)
    before = _contents(out)
    real = swap._write_new  # the commit (io/outfolder/swap.py) writes the manifest with it

    def write_new(name, data, dir_fd):
        if name == MANIFEST + ".tmp":
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(name, data, dir_fd)

    monkeypatch.setattr(swap, "_write_new", write_new)
    needed = sum(len(v) for v in NEW.values())
    with pytest.raises(OutputError, match=f"this run needs {needed} bytes there"), \
            OutputFolder(out, job="analyze") as f:
        for n, data in NEW.items():
            (f.staging() / n).write_bytes(data)
        f.commit(list(NEW))
    assert _contents(out) == before and _consistent(out) == OLD


def test_disk_full_in_a_writer_is_exit_2_with_the_bytes_staged(tmp_path, monkeypatch,
                                                               capsys):
    import pathlib

    real = pathlib.Path.write_text

    def write_text(self, text, *args, **kwargs):
        real(self, text[:100], *args, **kwargs)  # part of it, then the disk is full
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(pathlib.Path, "write_text", write_text)
    target = tmp_path / "cfg" / "design.toml"
    assert main(["init-config", str(target)]) == 2
    monkeypatch.setattr(pathlib.Path, "write_text", real)
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no space left on device (ENOSPC); this run needs more than " \
        "100 bytes there" in err[0], err
    assert not (tmp_path / "cfg").exists()  # created for the run, removed again


def test_disk_full_in_the_study_results_file_is_one_line(tmp_path, monkeypatch):
    from wheeliso.errors import InputError
    from wheeliso.study import results_file
    from wheeliso.study.results_file import ResultsFile

    r = ResultsFile(tmp_path / "r.jsonl", study_sha256="x", seed=1, columns=["m"])

    def fsync(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(results_file.os, "fsync", fsync)
    line = '{"p": [1.0], "v": [2.0], "e": ""}\n'  # the row as the file writes it
    with pytest.raises(InputError, match=f"No space left on device while adding {len(line)} "
                                         "bytes to the study results file r.jsonl") as exc:
        r.append([((1.0,), {"m": 2.0}, "")])
    r.close()
    assert "\n" not in str(exc.value)


def test_a_swap_that_can_be_neither_finished_nor_undone_is_left_for_recovery(
        tmp_path, monkeypatch):
    """Every rename fails from the 2nd output moved in on, the undo's too: the journal
    and both folders stay, and recovery completes the swap."""
    out = tmp_path / "out"
    _old_folder(out)
    real, calls = os.replace, {"n": 0}

    def replace(src, dst, **fds):
        calls["n"] += 1
        if calls["n"] >= 6:  # 1 the swap's journal, 2-3 aside, 4-5 in, 6 in: fails
            raise OSError(errno.EIO, "Input/output error")
        return real(src, dst, **fds)

    with pytest.raises(OutputError, match="could not all be put back; the next run"), \
            OutputFolder(out, job="analyze") as f:
        for n, data in NEW.items():
            (f.staging() / n).write_bytes(data)
        # os.replace makes the swap's renames (files._rename) and the undo's (swap._undo)
        monkeypatch.setattr(os, "replace", replace)
        f.commit(list(NEW))
    monkeypatch.setattr(os, "replace", real)
    assert (out / JOURNAL).exists()
    assert "completed the swap" in recover(out)
    assert _consistent(out) == NEW
