"""The output folder cannot reach outside itself (issue 21, section 1).

A folder received from someone else may hold a manifest naming files outside it, links
where wheeliso's own files go, or links where outputs go. Whatever it holds, no byte
outside ``--out`` changes: the examples of the issue first, then a property test over
random manifests, journals and links against the real :class:`OutputFolder` commit and
the real study results file.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from wheeliso.cli import main
from wheeliso.errors import InputError
from wheeliso.io.outfolder.folder import JOURNAL, LOCK, MANIFEST, OutputError, OutputFolder
from wheeliso.study.results_file import RESULTS_FILE, ResultsFile

VICTIM = b"the victim's own bytes\n"


def _tree(root: Path, skip: Path) -> dict[str, object]:
    """Every entry below ``root`` except ``skip``'s subtree, links not followed: a file's
    bytes, a link's target, None for a folder."""
    out: dict[str, object] = {}
    for dirpath, dirnames, filenames in os.walk(root, followlinks=False):
        d = Path(dirpath)
        if d == skip:
            dirnames[:] = []
            continue
        for name in dirnames + filenames:
            p = d / name
            if p == skip:
                continue
            key = str(p.relative_to(root))
            if p.is_symlink():
                out[key] = ("link", os.readlink(p))
            elif p.is_dir():
                out[key] = None
            else:
                out[key] = p.read_bytes()
    return out


def _setup(tmp: Path) -> tuple[Path, Path]:
    """``tmp/victim.txt``, ``tmp/sub/deep.txt`` outside; ``tmp/out`` with an output."""
    (tmp / "victim.txt").write_bytes(VICTIM)
    (tmp / "sub").mkdir()
    (tmp / "sub" / "deep.txt").write_bytes(b"deep\n")
    out = tmp / "out"
    out.mkdir()
    return tmp / "victim.txt", out


def _sha(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _manifest(out: Path, entries: dict[str, str], job: str = "analyze") -> None:
    (out / MANIFEST).write_text(json.dumps({"wheeliso_manifest": 1, "files": {
        n: {"sha256": h, "bytes": 1, "job": job} for n, h in entries.items()}}))


def _commit(out: Path, names: dict[str, bytes], *, force: bool = False,
            job: str = "analyze") -> list[str]:
    with OutputFolder(out, job=job, force=force) as f:
        for n, data in names.items():
            (f.staging() / n).write_bytes(data)
        return f.commit(list(names))


# --------------------------------------------------------- the examples
@pytest.mark.parametrize("entry", ["../victim.txt", "ABS", "up/victim.txt",
                                   "sub/../../victim.txt", "", ".", "..", "a\x00b",
                                   "x" * 300, ".wheeliso.lock"])
def test_a_manifest_naming_anything_but_a_plain_name_is_refused(tmp_path, entry, capsys):
    victim, out = _setup(tmp_path)
    (out / "up").symlink_to("..")
    (out / "a.txt").write_bytes(b"old a")
    name = str(victim) if entry == "ABS" else entry
    _manifest(out, {name: _sha(VICTIM), "a.txt": _sha(b"old a")})
    before = _tree(tmp_path, Path("/nonexistent"))
    with pytest.raises(OutputError) as err:
        _commit(out, {"b.txt": b"new"})
    msg = str(err.value)
    assert "\n" not in msg and MANIFEST in msg and repr(name[:60]) in msg
    assert "not a plain file name" in msg and "nothing was changed" in msg
    assert _tree(tmp_path, Path("/nonexistent")) == before  # nothing deleted, nothing added
    # the same through the command line: exit 2, one line
    assert main(["init-config", str(out / "design.toml")]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and MANIFEST in lines[0]
    assert _tree(tmp_path, Path("/nonexistent")) == before


@pytest.mark.parametrize("name", [LOCK, MANIFEST + ".tmp", MANIFEST, JOURNAL,
                                  JOURNAL + ".tmp"])
@pytest.mark.parametrize("target", ["../victim.txt", "../escaped.txt", "ABS"])
def test_a_link_where_a_bookkeeping_file_goes_is_refused_and_force_replaces_the_link(
        tmp_path, name, target):
    victim, out = _setup(tmp_path)
    (out / name).symlink_to(str(victim) if target == "ABS" else target)
    outside = _tree(tmp_path, out)
    inside = _tree(out, Path("/nonexistent"))
    with pytest.raises(OutputError, match="is a symbolic link; wheeliso never writes "
                                          "through one") as err:
        _commit(out, {"a.txt": b"new"})
    assert repr(name) in str(err.value)
    assert _tree(tmp_path, out) == outside and _tree(out, Path("/nonexistent")) == inside
    _commit(out, {"a.txt": b"new"}, force=True)
    assert _tree(tmp_path, out) == outside  # the target never written, nothing created
    assert (out / "a.txt").read_bytes() == b"new"
    assert not (out / name).is_symlink()


def test_a_hard_linked_lock_is_never_written(tmp_path):
    victim, out = _setup(tmp_path)
    os.link(victim, out / LOCK)
    with pytest.raises(OutputError, match="is a hard link to another file"):
        _commit(out, {"a.txt": b"new"})
    _commit(out, {"a.txt": b"new"}, force=True)
    assert victim.read_bytes() == VICTIM


def test_an_output_that_is_a_link_is_refused_and_force_replaces_only_the_link(tmp_path):
    victim, out = _setup(tmp_path)
    (out / "a.txt").symlink_to("../victim.txt")
    with pytest.raises(OutputError, match="'a.txt' is a symbolic link; wheeliso will not "
                                          "replace it"):
        _commit(out, {"a.txt": b"new"})
    _commit(out, {"a.txt": b"new"}, force=True)
    assert victim.read_bytes() == VICTIM
    assert not (out / "a.txt").is_symlink() and (out / "a.txt").read_bytes() == b"new"


def test_a_recorded_output_replaced_by_a_link_is_not_ours(tmp_path):
    """The manifest records a.txt with the victim's hash; a.txt is now a link to it: the
    hash is never taken through the link, so it is neither replaced nor removed."""
    victim, out = _setup(tmp_path)
    (out / "a.txt").symlink_to("../victim.txt")
    _manifest(out, {"a.txt": _sha(VICTIM)})
    with pytest.raises(OutputError, match="'a.txt' is a symbolic link"):
        _commit(out, {"a.txt": b"new"})
    _commit(out, {"b.txt": b"new"})  # a.txt is stale: not ours, left
    assert (out / "a.txt").is_symlink() and victim.read_bytes() == VICTIM


@pytest.mark.parametrize("target", ["../escaped.jsonl", "../victim.txt"])
def test_the_study_results_file_is_never_written_through_a_link(tmp_path, target):
    victim, out = _setup(tmp_path)
    (out / RESULTS_FILE).symlink_to(target)
    with OutputFolder(out, job="study") as f, \
            pytest.raises(OutputError, match="is a symbolic link"):
        f.state_path(RESULTS_FILE)
    with OutputFolder(out, job="study", force=True) as f:  # the link itself replaced
        r = ResultsFile(f.state_path(RESULTS_FILE), dir_fd=f.dir_fd, study_sha256="x",
                        seed=1, columns=["m"])
        r.append([((1.0,), {"m": 2.0}, "")])
        r.close()
    assert not (tmp_path / "escaped.jsonl").exists() and victim.read_bytes() == VICTIM
    assert (out / RESULTS_FILE).read_text().count("\n") == 2


def test_the_results_file_refuses_a_link_that_appears_after_the_check(tmp_path):
    victim, out = _setup(tmp_path)
    with OutputFolder(out, job="study") as f:
        path = f.state_path(RESULTS_FILE)
        path.symlink_to("../victim.txt")  # a race: the link comes after the check
        with pytest.raises(InputError, match="is a symbolic link"):
            ResultsFile(path, dir_fd=f.dir_fd, study_sha256="x", seed=1, columns=["m"])
        path.unlink()
        os.link(victim, path)
        with pytest.raises(InputError, match="not a wheeliso study results file"):
            ResultsFile(path, dir_fd=f.dir_fd, study_sha256="x", seed=1, columns=["m"])
        # a results file outside, hard-linked in: resuming would cut its last line, or
        # start it afresh; both are writes, refused
        header = json.dumps({"wheeliso_study_results": 1, "study_sha256": "x", "seed": 1,
                             "columns": ["m"]}) + "\n"
        for text in (header, header + '{"p": [1.0], "v": [2.0], "e": ""}\n{"p": [2'):
            other = tmp_path / "other.jsonl"
            other.write_text(text)
            path.unlink()
            os.link(other, path)
            with pytest.raises(InputError, match="is a hard link to another file"):
                ResultsFile(path, dir_fd=f.dir_fd, study_sha256="x", seed=1, columns=["m"])
            assert other.read_text() == text
    assert victim.read_bytes() == VICTIM


def test_out_itself_may_not_be_a_link(tmp_path, capsys):
    _, out = _setup(tmp_path)
    (tmp_path / "link").symlink_to("out")
    (out / "inner").mkdir()
    # a link on the way is the user's path; only the folder itself must be real
    assert main(["init-config", str(tmp_path / "link" / "inner" / "d.toml")]) == 0
    for argv in (["init-config", str(tmp_path / "link" / "d.toml")],
                 ["analyze", "--out", str(tmp_path / "link"), "--quiet"]):
        assert main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "is a symbolic link; wheeliso writes only into a real " \
            "folder" in err[0]
    assert sorted(p.name for p in out.iterdir()) == ["inner"]


def test_out_empty_and_names_too_long_are_one_line_exit_2(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for argv in (["analyze", "--out", ""], ["study", "s.toml", "--out", ""]):
        assert main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert err == ["wheeliso: error: --out '': give a folder name (--out . for the "
                       "current folder)"]
    assert list(tmp_path.iterdir()) == []
    long = "x" * 300
    for argv in (["analyze", "--out", str(tmp_path / long), "--quiet"],
                 ["analyze", "--out", str(tmp_path / long / "sub"), "--quiet"],
                 ["init-config", str(tmp_path / long)],
                 ["init-config", str(tmp_path / long / "d.toml")]):
        assert main(argv) == 2, argv
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1, err
        assert ("longer than the file system allows" in err[0]
                or "at most 255 bytes" in err[0]), err
    assert list(tmp_path.iterdir()) == []


# --------------------------------------------------------- the property
_NAMES = ["a.txt", "b.txt", "c.txt", "../victim.txt", "ABS", "up/victim.txt", "up/sub",
          "sub/../../victim.txt", "nested/x.txt", "..", ".", "", "a\x00b", LOCK, MANIFEST,
          "up", "dangling"]
_LINK_SPOTS = [LOCK, MANIFEST, MANIFEST + ".tmp", JOURNAL, JOURNAL + ".tmp", RESULTS_FILE,
               "a.txt", "b.txt", "c.txt", "dangling", ".wheeliso-staging-000000000000"]
_TARGETS = ["../victim.txt", "../escaped.txt", "..", "../sub", "ABS", "../sub/deep.txt",
            "HARD", "FIFO", "DIR"]
_HASHES = ["victim", "deep", "old", "junk"]


@st.composite
def _folders(draw: st.DrawFn) -> dict[str, object]:
    return {
        "manifest": draw(st.one_of(st.none(), st.dictionaries(
            st.sampled_from(_NAMES), st.tuples(st.sampled_from(_HASHES),
                                               st.sampled_from(["analyze", "other"])),
            max_size=6))),
        "journal": draw(st.one_of(st.none(), st.fixed_dictionaries({
            "state": st.sampled_from(["staging", "swapping"]),
            "staging": st.sampled_from([".wheeliso-staging-000000000000", "..", "../sub",
                                        "sub", ".wheeliso-staging-x/../.."]),
            "names": st.dictionaries(st.sampled_from(_NAMES), st.sampled_from(_HASHES),
                                     max_size=3),
            "old": st.sampled_from(_HASHES + [None]),
        }))),
        "links": draw(st.dictionaries(st.sampled_from(_LINK_SPOTS), st.sampled_from(_TARGETS),
                                      max_size=4)),
        "old_files": draw(st.sets(st.sampled_from(["a.txt", "b.txt", "nested"]))),
        "write": draw(st.lists(st.sampled_from(["a.txt", "b.txt", "c.txt"]), min_size=1,
                               max_size=3, unique=True)),
        "force": draw(st.booleans()),
        "study": draw(st.booleans()),
    }


def _build(tmp: Path, case: dict[str, object]) -> Path:
    victim, out = _setup(tmp)
    (out / "up").symlink_to("..")
    digests = {"victim": _sha(VICTIM), "deep": _sha(b"deep\n"), "old": _sha(b"old"),
               "junk": "0" * 64}
    for n in case["old_files"]:  # type: ignore[attr-defined]
        if n == "nested":
            (out / "nested").mkdir()
            (out / "nested" / "x.txt").write_bytes(b"old")
        else:
            (out / n).write_bytes(b"old")
    for spot, target in case["links"].items():  # type: ignore[attr-defined]
        p = out / spot
        if p.exists() or p.is_symlink():
            continue
        if target == "HARD":
            os.link(victim, p)
        elif target == "FIFO":
            os.mkfifo(p)
        elif target == "DIR":
            p.mkdir()
            (p / "inside.txt").write_bytes(b"a file in a folder in the way")
        else:
            p.symlink_to(str(victim) if target == "ABS" else target)

    def name(n: str) -> str:
        return str(victim) if n == "ABS" else n

    m = case["manifest"]
    if m is not None and not os.path.lexists(out / MANIFEST):
        (out / MANIFEST).write_text(json.dumps({"wheeliso_manifest": 1, "files": {
            name(n): {"sha256": digests[h], "job": job}
            for n, (h, job) in m.items()}}))  # type: ignore[attr-defined]
    j = case["journal"]
    if j is not None and not os.path.lexists(out / JOURNAL):
        staging = j["staging"]  # type: ignore[index]
        (out / JOURNAL).write_text(json.dumps({
            "wheeliso_journal": 1, "state": j["state"], "job": "analyze",  # type: ignore[index]
            "staging": staging, "backup": staging, "stale": {}, "files": {},
            "names": {name(n): {"sha256": digests[h], "bytes": 1,
                                "old": None if j["old"] is None  # type: ignore[index]
                                else digests[j["old"]]}  # type: ignore[index]
                      for n, h in j["names"].items()}}))  # type: ignore[index]
    return out


@pytest.mark.slow  # runs with --full (the fast run stays under 2 min)
# derandomize: the same 200 folders on every run (seeded by the test's name), so a CI
# failure reproduces; database=None keeps no state between runs
@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow],
          derandomize=True, database=None)
@given(case=_folders())
def test_no_byte_outside_out_ever_changes(case):
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        out = _build(tmp, case)
        before = _tree(tmp, out)
        try:
            with OutputFolder(out, job="analyze", force=bool(case["force"])) as f:
                if case["study"]:
                    r = ResultsFile(f.state_path(RESULTS_FILE), dir_fd=f.dir_fd,
                                    study_sha256="x", seed=1, columns=["m"])
                    r.append([((1.0,), {"m": 2.0}, "")])
                    r.close()
                for n in case["write"]:  # type: ignore[attr-defined]
                    (f.staging() / n).write_bytes(b"new " + n.encode())
                f.commit(list(case["write"]))  # type: ignore[call-overload]
        except InputError as exc:  # OutputError included: one line, never a crash
            assert "\n" not in str(exc)
        assert _tree(tmp, out) == before


@pytest.mark.parametrize("state", ["staging", "swapping"])
@pytest.mark.parametrize("staging", ["link", "file", "absent", "../sub", "up"])
def test_a_hostile_journal_changes_nothing_outside(tmp_path, state, staging):
    """A journal naming a link, a file or a path as its staging folder, and outputs with
    the hashes of files outside: refused, or done inside the folder only."""
    victim, out = _setup(tmp_path)
    (out / "up").symlink_to("..")
    name = {"link": ".wheeliso-staging-1", "file": ".wheeliso-staging-2",
            "absent": ".wheeliso-staging-3"}.get(staging, staging)
    if staging == "link":
        (out / name).symlink_to("..")
    if staging == "file":
        (out / name).write_bytes(b"x")
    (out / JOURNAL).write_text(json.dumps({
        "wheeliso_journal": 1, "state": state, "job": "analyze", "staging": name,
        "backup": name, "stale": {"victim.txt": _sha(VICTIM)}, "files": {},
        "names": {"victim.txt": {"sha256": _sha(VICTIM), "bytes": 1, "old": None}}}))
    outside = _tree(tmp_path, out)
    try:
        _commit(out, {"a.txt": b"new"})
    except OutputError as exc:
        assert "\n" not in str(exc) and JOURNAL in str(exc)
    assert _tree(tmp_path, out) == outside


# ---------------------------------------------------------------- inside the folder
# A manifest or journal is text anyone can write: carrying a user file's real SHA-256
# (public for a README or a committed file) must not make wheeliso own it. Ownership is
# the hash and the file's identity (device, inode) wheeliso recorded when it wrote it.

def _claim(name: str, data: bytes, job: str) -> dict[str, object]:
    return {"sha256": hashlib.sha256(data).hexdigest(), "bytes": len(data), "job": job}


@pytest.mark.parametrize("with_id", [False, True])
def test_a_hand_written_manifest_owns_no_user_file(tmp_path, with_id, capsys):
    """``init-config`` into a folder whose manifest claims the user's notes (stale for the
    job: it would be removed) and the design file it writes (it would be replaced): the
    notes survive and the design file is refused, with or without a guessed identity."""
    out = tmp_path / "work"
    out.mkdir()
    notes = b"my notes, committed to a public repository\n"
    (out / "notes.txt").write_bytes(notes)
    (out / "design.toml").write_bytes(b"# my own design\n")
    job = "init-config:design.toml"
    files = {"notes.txt": _claim("notes.txt", notes, job),
             "design.toml": _claim("design.toml", b"# my own design\n", job)}
    if with_id:  # a guess: the right device, an inode off by one
        st = (out / "notes.txt").stat()
        files["notes.txt"]["file_id"] = f"{st.st_dev}:{st.st_ino + 1}"
        st = (out / "design.toml").stat()
        files["design.toml"]["file_id"] = f"{st.st_dev}:{st.st_ino + 1}"
    (out / MANIFEST).write_text(json.dumps({"wheeliso_manifest": 1, "files": files}))
    assert main(["init-config", str(out / "design.toml"), "--quiet"]) == 2
    assert "'design.toml'" in capsys.readouterr().err
    assert (out / "design.toml").read_bytes() == b"# my own design\n"
    assert (out / "notes.txt").read_bytes() == notes
    # a design file of another name is written; the claimed notes still survive as stale
    assert main(["init-config", str(out / "other.toml"), "--quiet"]) == 0
    assert (out / "notes.txt").read_bytes() == notes


def test_a_copied_folder_owns_nothing_and_its_files_survive(tmp_path):
    """A real wheeliso folder copied elsewhere (a received archive): same hashes, new
    inodes. Its outputs are no longer wheeliso's own; a rerun refuses instead of replacing
    them, and nothing of it is removed as stale."""
    import shutil

    first = tmp_path / "first"
    with OutputFolder(first, job="analyze") as folder:
        for n in ("a.csv", "b.csv"):
            (folder.staging() / n).write_bytes(n.encode())
        folder.commit(["a.csv", "b.csv"])
    copy = tmp_path / "copy"
    shutil.copytree(first, copy)
    with OutputFolder(copy, job="analyze") as folder, pytest.raises(OutputError):
        folder.check(["a.csv"])
    with OutputFolder(copy, job="analyze") as folder:  # writes c.csv only: a, b are stale
        (folder.staging() / "c.csv").write_bytes(b"c")
        assert folder.commit(["c.csv"]) == []
    assert (copy / "a.csv").read_bytes() == b"a.csv" and (copy / "b.csv").read_bytes() == b"b.csv"
    # in the folder wheeliso wrote itself, the same rerun removes them (they are its own)
    with OutputFolder(first, job="analyze") as folder:
        (folder.staging() / "c.csv").write_bytes(b"c")
        assert sorted(folder.commit(["c.csv"])) == ["a.csv", "b.csv"]


def test_a_hand_written_journal_cannot_set_a_user_file_aside(tmp_path):
    """A journal in the middle of a swap whose 'previous version' of notes.txt is the
    user's file (its real hash): recovery refuses and changes nothing."""
    from wheeliso.io.outfolder.folder import recover

    out = tmp_path / "out"
    out.mkdir()
    notes = b"the user's notes\n"
    (out / "notes.txt").write_bytes(notes)
    staging, backup = ".wheeliso-staging-aaaa", ".wheeliso-staging-bbbb"
    (out / staging).mkdir()
    (out / staging / "notes.txt").write_bytes(b"attacker\n")
    journal = {"wheeliso_journal": 1, "state": "swapping", "job": "analyze",
               "staging": staging, "backup": backup,
               "names": {"notes.txt": {"sha256": hashlib.sha256(b"attacker\n").hexdigest(),
                                       "bytes": 9,
                                       "old": hashlib.sha256(notes).hexdigest()}},
               "stale": {}, "files": {}}
    (out / JOURNAL).write_text(json.dumps(journal))
    with pytest.raises(OutputError, match="notes.txt"):
        recover(out)
    assert (out / "notes.txt").read_bytes() == notes


@pytest.mark.parametrize("job", ["\x1b]0;PWNED\x07\x1b[2J", "analyze" + "x" * 200_000,
                                 "analyze:../x", "analyze:", ":x", 7])
def test_a_journal_job_wheeliso_never_writes_is_refused_unechoed(tmp_path, job, capsys):
    """The journal's ``job`` is printed in recovery's one line: anything but the jobs
    wheeliso writes is refused, and nothing of it reaches the terminal."""
    out = tmp_path / "out"
    out.mkdir()
    (out / ".wheeliso-staging-aaaa").mkdir()
    (out / JOURNAL).write_text(json.dumps({"wheeliso_journal": 1, "state": "staging",
                                           "job": job, "staging": ".wheeliso-staging-aaaa"}))
    assert main(["recover", str(out)]) == 2
    err = capsys.readouterr().err
    assert "\x1b" not in err and "PWNED" not in err and len(err) < 1000
    assert err.count("\n") == 1 and "not a wheeliso journal" in err


def test_an_oversized_results_file_is_refused_before_it_is_read(tmp_path):
    """A sparse results file of MAX_RESULTS_BYTES + 1 bytes (no disk, but it would take
    gigabytes of memory to read): one line naming the bound, and holds_designs reads at
    most a bounded line of it."""
    import tracemalloc

    from wheeliso.study.results_file import MAX_RESULTS_BYTES, holds_designs

    f = tmp_path / RESULTS_FILE
    with open(f, "wb") as fh:
        fh.write(b'{"wheeliso_study_results": 1}\n')
        fh.truncate(MAX_RESULTS_BYTES + 1)
    tracemalloc.start()
    with pytest.raises(InputError, match="MAX_RESULTS_BYTES"):
        ResultsFile(f, study_sha256="x", seed=0, columns=("a",))
    assert holds_designs(f)  # the zeros after the header are a non-blank line
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 16 * 2**20, peak
