"""The drawing process forked before the analysis (io/reports/early_drawers.EarlyDrawers,
``wheeliso analyze``): the report's files the same bytes as drawn in turn, with one
drawer and with siblings; an analysis that cannot be pickled, or a drawer that fails,
drawn by the caller; no process without being asked, none left after the context."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

from wheeliso.io.reports import early_drawers as ed
from wheeliso.io.reports import figure_files as ff
from wheeliso.io.reports.write import write_report
from wheeliso.pipeline import DesignAnalysis

linux = pytest.mark.skipif(not sys.platform.startswith("linux"),
                           reason="the drawers are forks: Linux only")


def _files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def _report(analysis: DesignAnalysis, folder: Path, drawers: int | None) -> tuple:
    folder.mkdir()
    if drawers is None:
        written, _ = write_report(analysis, folder, formats=("png", "svg"))
    else:
        with ed.EarlyDrawers(drawers) as early:
            assert early.active
            written, _ = write_report(analysis, folder, formats=("png", "svg"),
                                      figure_workers=drawers, drawers=early)
    return written, _files(folder)


@linux
def test_same_bytes_as_drawn_in_turn(paper_analysis: DesignAnalysis, tmp_path: Path) -> None:
    serial = _report(paper_analysis, tmp_path / "serial", None)
    assert any(name.endswith(".png") for name in serial[0])
    for n in (2, 3):  # the drawer alone with one sibling, and with two
        assert _report(paper_analysis, tmp_path / f"early{n}", n) == serial


@linux
@pytest.mark.slow  # in the full suite (CI): keeps the fast run under 2 min
def test_an_analysis_that_cannot_be_pickled_is_drawn_by_the_caller(
        paper_analysis: DesignAnalysis, tmp_path: Path,
        monkeypatch: pytest.MonkeyPatch) -> None:
    serial = _report(paper_analysis, tmp_path / "serial", None)

    def refuse(*args: object, **kwargs: object) -> bytes:
        raise TypeError("cannot pickle this")

    monkeypatch.setattr(ed.pickle, "dumps", refuse)
    with ed.EarlyDrawers(2) as early:
        assert not early.hand(paper_analysis, tmp_path, ("png",), True)
        assert not early.active  # ended at once
    assert _report(paper_analysis, tmp_path / "fallback", 2) == serial


@linux
@pytest.mark.slow  # in the full suite (CI): keeps the fast run under 2 min
def test_a_failing_drawer_leaves_its_figures_to_the_caller(
        paper_analysis: DesignAnalysis, tmp_path: Path,
        monkeypatch: pytest.MonkeyPatch) -> None:
    serial = _report(paper_analysis, tmp_path / "serial", None)
    parent, save = os.getpid(), ff.FigureWriter.save

    def save_here_only(self: ff.FigureWriter, fig: object, stem: Path) -> list[str]:
        if os.getpid() != parent:
            raise RuntimeError("a drawer's failure")
        return save(self, fig, stem)

    monkeypatch.setattr(ff.FigureWriter, "save", save_here_only)  # the forks inherit it
    assert _report(paper_analysis, tmp_path / "failing", 2) == serial


@linux
def test_leaving_the_context_ends_the_drawer() -> None:
    with ed.EarlyDrawers(2) as early:
        (proc, _, _), = early.children
        assert proc.is_alive()
    assert early.children == [] and not proc.is_alive()
    assert proc.exitcode == 0  # it saw its pipe close and ended on its own


def test_no_process_without_being_asked() -> None:
    early = ed.EarlyDrawers(1)
    assert not early.active and early.children == []
    assert not early.hand(None, Path("."), ("png",), True)  # type: ignore[arg-type]



@linux
def test_the_job_travels_with_its_arrays_out_of_band() -> None:
    """The handover (``_dumps``, ``_send``, ``_receive``): every array back equal to the
    byte and of its dtype and shape (C and Fortran order, a strided view, none at all,
    integers), the other objects as sent, and the large arrays outside the pickle proper
    (its head stays far below their 8 MB)."""
    import multiprocessing

    import numpy as np

    rng = np.random.default_rng(28)
    big = rng.standard_normal((1000, 1000))
    job = ({"big": big, "fortran": np.asfortranarray(big[:7, :5]), "view": big[::3, 1],
            "empty": np.zeros((0, 4)), "ints": np.arange(10, dtype=np.int32)},
           Path("staging"), ("png", "svg"), True)
    head, buffers = ed._dumps(job)
    assert len(head) < 100_000 and sum(b.nbytes for b in buffers) >= big.nbytes
    ctx = multiprocessing.get_context("fork")
    recv, send = ctx.Pipe(duplex=False)
    sender = ctx.Process(target=ed._send, args=(send, head, buffers))
    sender.start()  # a pipe holds 64 kB: the sender in a process of its own
    got = ed._receive(recv)
    sender.join()
    assert sender.exitcode == 0
    arrays = job[0]
    assert got[1:] == job[1:] and set(got[0]) == set(arrays)
    for name, a in arrays.items():
        b = got[0][name]
        assert b.dtype == a.dtype and b.shape == a.shape, name
        assert np.array_equal(a, b) and a.tobytes() == b.tobytes(), name
    assert got[0]["fortran"].flags.f_contiguous


@linux
@pytest.mark.slow  # in the full suite (CI): keeps the fast run under 2 min
def test_a_drawer_that_failed_before_its_job_leaves_the_figures_to_the_caller(
        paper_analysis: DesignAnalysis, tmp_path: Path,
        monkeypatch: pytest.MonkeyPatch) -> None:
    """Its warm-up failed, so it ended before the job came: handing it the job finds its
    pipe broken (or the job unread), and the caller draws every figure, the same bytes
    as drawn in turn (the handover used to raise the broken pipe into the run)."""
    serial = _report(paper_analysis, tmp_path / "serial", None)
    parent, warm_up = os.getpid(), ff._warm_up

    def fail_in_the_drawer() -> None:
        if os.getpid() != parent:
            raise ImportError("no matplotlib here")
        warm_up()

    monkeypatch.setattr(ff, "_warm_up", fail_in_the_drawer)  # the fork inherits it
    with ed.EarlyDrawers(2) as early:
        (proc, _, _), = early.children
        proc.join(timeout=60.0)  # it ends at once, having sent that it drew nothing
        assert not proc.is_alive()
        (tmp_path / "failed").mkdir()
        written, _ = write_report(paper_analysis, tmp_path / "failed", formats=("png", "svg"),
                                  figure_workers=2, drawers=early)
    assert (written, _files(tmp_path / "failed")) == serial
