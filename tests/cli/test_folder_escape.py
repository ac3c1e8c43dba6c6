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
from wheeliso.io.outputs import JOURNAL, LOCK, MANIFEST, OutputError, OutputFolder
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


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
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
