"""The report's figures drawn by several processes (io/reports/figure_files.FigurePool):
the same files, byte for byte, as drawn in turn; a worker that fails has its figures
drawn by the caller; the default worker count; the CLI's --figure-workers."""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Any

import pytest

from wheeliso.cli import main as cli
from wheeliso.io.reports import figure_files as ff
from wheeliso.io.reports.write import write_report
from wheeliso.pipeline import DesignAnalysis

linux = pytest.mark.skipif(not sys.platform.startswith("linux"),
                           reason="figure workers are forks: Linux only")


def _files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


@linux
@pytest.mark.slow
def test_report_is_the_same_bytes_with_workers(paper_analysis: DesignAnalysis,
                                               tmp_path: Path) -> None:
    """PNG, SVG, CSVs, summaries and report.html are identical with 1, 2 and 3 workers
    (every figure drawn in some other process than in the serial run)."""
    runs = {}
    for n in (1, 2, 3):
        folder = tmp_path / f"w{n}"
        folder.mkdir()
        written, _ = write_report(paper_analysis, folder, formats=("png", "svg"),
                                  figure_workers=n)
        runs[n] = (written, _files(folder))
    assert runs[1][1]  # something was written
    assert any(name.endswith(".png") for name in runs[1][1])
    for n in (2, 3):
        assert runs[n][0] == runs[1][0]
        assert runs[n][1].keys() == runs[1][1].keys()
        for name, data in runs[1][1].items():
            assert runs[n][1][name] == data, name


def _tiny_figures(fail_in_child: bool, parent: int) -> Any:
    """``draw(i)``: a one-axes figure with ``i`` in its title; in a forked worker it
    raises when ``fail_in_child``."""
    def draw(i: int) -> Any:
        from matplotlib.figure import Figure

        if fail_in_child and os.getpid() != parent:
            raise RuntimeError("a worker's failure")
        fig = Figure(figsize=(2, 1.5))
        fig.add_subplot().set_title(f"figure {i}")
        return fig
    return draw


@linux
def test_a_failing_worker_leaves_its_figures_to_the_caller(tmp_path: Path) -> None:
    stems = [f"f{i}" for i in range(5)]
    results = {}
    for name, fail, n in (("serial", False, 1), ("failing", True, 3)):
        folder = tmp_path / name
        folder.mkdir()
        out = ff.FigureWriter(("png",))
        with ff.FigurePool(_tiny_figures(fail, os.getpid()), stems, folder, out, n) as pool:
            written = pool.finish()
        results[name] = (written, [s for s, _ in out.images], _files(folder))
    assert results["failing"] == results["serial"]
    assert results["serial"][0] == [f"{s}.png" for s in stems]


@linux
def test_a_figure_that_fails_everywhere_raises(tmp_path: Path) -> None:
    def draw(i: int) -> Any:
        raise ValueError(f"cannot draw {i}")

    with pytest.raises(ValueError, match="cannot draw"), ff.FigurePool(
            draw, ["a", "b", "c"], tmp_path, ff.FigureWriter(("png",)), 2) as pool:
        pool.finish()


def test_default_workers_is_one_on_one_core(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(ff.os, "cpu_count", lambda: 1)
    assert ff.default_workers() == 1
    monkeypatch.setattr(ff.os, "cpu_count", lambda: 64)
    assert ff.default_workers() == (ff.MAX_FIGURE_WORKERS
                                    if sys.platform.startswith("linux") else 1)


def test_no_process_without_being_asked(tmp_path: Path) -> None:
    """The library's default (one worker) draws here: no fork, no shared counter."""
    pool = ff.FigurePool(_tiny_figures(False, os.getpid()), ["a", "b"], tmp_path,
                         ff.FigureWriter(("png",)))
    assert pool.children == [] and pool.next is None


@pytest.mark.parametrize("value", ["0", "-2", "1000"])
def test_cli_refuses_a_worker_count_out_of_range(value: str, tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    code = cli(["analyze", "--out", str(tmp_path / "o"), "--quiet",
                "--figure-workers", value])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2
    assert len(err) == 1 and "--figure-workers" in err[0] and value in err[0]
    assert not (tmp_path / "o").exists()


@linux
def test_figures_taken_in_another_order_are_the_same_files_in_writing_order(
        tmp_path: Path) -> None:
    # the drawing order (costliest first) changes which process draws what and when,
    # not the files nor the order of report.html's images
    stems = [f"f{i}" for i in range(5)]
    results = {}
    for name, order, n in (("serial", None, 1), ("reversed", [4, 3, 2, 1, 0], 2)):
        folder = tmp_path / name
        folder.mkdir()
        out = ff.FigureWriter(("png",))
        with ff.FigurePool(_tiny_figures(False, os.getpid()), stems, folder, out, n,
                           order=order) as pool:
            written = pool.finish()
        results[name] = (written, [s for s, _ in out.images], _files(folder))
    assert results["reversed"] == results["serial"]


def test_the_costliest_figures_are_taken_first_equal_costs_in_writing_order() -> None:
    from wheeliso.io.designfile.config import load_design
    from wheeliso.io.reports.figures import drawing_order, figures_of

    root = Path(__file__).resolve().parents[2]
    figs = figures_of(load_design(root / "examples" / "zhou_li_2012_spectra.toml")[0])
    stems = [figs[i].stem for i in drawing_order(figs)]
    # the costs stated in the figure table: spectra 1.8 each, transmission 1, campbell 0.8
    assert stems == ["spectra_force", "spectra_moment", "transmission_static",
                     "transmission_dynamic", "campbell"]
    assert sorted(drawing_order(figs)) == list(range(len(figs)))


@linux
def test_the_pool_and_its_processes_share_one_counter(tmp_path: Path) -> None:
    """The counter the pool names is the one its processes take from: after the draw,
    every figure taken once and the two workers' last takes past the end (each worker
    takes until it finds none left: ``len(stems)`` taken, then one failed take each)."""
    with ff.FigurePool(_tiny_figures(False, os.getpid()), ["a", "b", "c"], tmp_path,
                       ff.FigureWriter(("png",)), 2) as pool:
        assert pool._share is not None and pool.next is pool._share.counter
        names = pool.finish()
    assert names == ["a.png", "b.png", "c.png"]
    assert pool.next.value == 3 + 2
