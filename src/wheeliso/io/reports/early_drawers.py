"""Drawing processes started before the analysis, for ``wheeliso analyze``.

:class:`~wheeliso.io.reports.figure_files.FigurePool` forks its workers once the analysis
is done and matplotlib imported, so a short run waits for that import (0.4 to 0.6 s)
before any figure is drawn. :class:`EarlyDrawers` forks one drawing process before the
analysis instead: it imports matplotlib and the plotting modules on the other core while
the analysis runs, then waits. Once the analysis is done, :meth:`EarlyDrawers.hand`
sends it (pickled once, its arrays out of band: sent from their own memory and read into
memory of their own, not copied through one blob); the drawer forks ``workers - 1``
siblings of itself (matplotlib and the analysis already in their memory), and each
takes the next figure not yet taken (the costliest first), saves it into the report's
staging folder (nowhere else) and hands back the SVG for ``report.html``, while the
caller writes the summaries and CSVs: the loop of
:class:`~wheeliso.io.reports.figure_files.FigurePool`'s workers
(:class:`~wheeliso.io.reports.figure_files.SharedFigures`). The caller draws
only what no process delivered, so the files are the same bytes as drawn in turn
(tests/report/test_early_drawers.py). Linux only (forks), and only where asked for
(``workers`` > 1); an analysis that cannot be pickled, or a drawer that failed, is drawn
by the caller as before. Leaving the context (an error, an interrupt) ends the drawer:
it blocks on its pipe, which closes.
"""

from __future__ import annotations

import gc
import pickle
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from wheeliso.io.reports.figure_files import Draw, FigureWriter, SharedFigures, collect, complete

if TYPE_CHECKING:
    from wheeliso.pipeline import DesignAnalysis

__all__ = ["EarlyDrawers", "HandedPool"]


class EarlyDrawers:
    """The drawing process forked now, to draw with ``workers`` processes (none with
    ``workers`` < 2 or off Linux: :attr:`active` is then false and the report draws as
    it would without it)."""

    def __init__(self, workers: int) -> None:
        self.children: list[tuple[Any, Any, Any]] = []
        if workers < 2 or not sys.platform.startswith("linux"):
            return
        import multiprocessing

        ctx = multiprocessing.get_context("fork")
        job_recv, job_send = ctx.Pipe(duplex=False)
        res_recv, res_send = ctx.Pipe(duplex=False)
        # not a daemon: it forks its siblings once it has the job (a daemon may not)
        proc = ctx.Process(target=_drawer, args=(job_recv, res_send, int(workers),
                                                 (job_send, res_recv)))
        proc.start()
        job_recv.close()
        res_send.close()
        self.children.append((proc, job_send, res_recv))

    @property
    def active(self) -> bool:
        """Whether there are drawers waiting to be handed an analysis."""
        return bool(self.children)

    def __enter__(self) -> EarlyDrawers:
        return self

    def __exit__(self, *exc: object) -> None:
        for proc, job_send, res_recv in self.children:
            job_send.close()  # a drawer still waiting for its job ends
            res_recv.close()
            proc.join(timeout=5.0)
            if proc.is_alive():
                proc.terminate()
                proc.join()
        self.children = []

    def hand(self, analysis: DesignAnalysis, folder: Path, formats: tuple[str, ...],
             log: bool) -> bool:
        """Send the drawers their job (the analysis, the staging folder, the formats);
        false, and the drawers ended, where there are none, the analysis cannot be
        pickled or a drawer has already ended (its pipe broken: it failed before the job
        came)."""
        if not self.children:
            return False
        try:
            head, buffers = _dumps((analysis, Path(folder), tuple(formats), bool(log)))
            for _, job_send, _ in self.children:
                _send(job_send, head, buffers)
        except Exception:  # noqa: BLE001  (drawn by the caller instead)
            self.__exit__()
            return False
        return True

    def images(self) -> dict[str, bytes]:
        """The SVGs the drawers delivered, by stem (a failed drawer delivers none)."""
        return collect([(proc, res_recv) for proc, _, res_recv in self.children])


class HandedPool:
    """What :func:`~wheeliso.io.reports.write.write_report` draws with once the drawers
    have their job: :meth:`finish` as :class:`FigurePool`'s (the SVGs the drawers
    delivered, the rest drawn here). Leaving it leaves the drawers to their context."""

    def __init__(self, drawers: EarlyDrawers, draw: Draw, stems: list[str], folder: Path,
                 out: FigureWriter) -> None:
        self.drawers, self.draw, self.stems, self.folder, self.out = (
            drawers, draw, stems, folder, out)

    def __enter__(self) -> HandedPool:
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    def finish(self) -> list[str]:
        """Collect the drawers' SVGs, draw what is missing, return the names written."""
        return complete(self.drawers.images(), self.draw, self.stems, self.folder, self.out)


def _dumps(job: tuple[Any, ...]) -> tuple[bytes, list[memoryview]]:
    """``job`` pickled with its large arrays out of band (pickle protocol 5): the pickle
    proper and the arrays' own memory, not copied into it (a control example's analysis
    holds 60 MB of time records; copying them into one blob and out of it again in the
    drawer took 0.25 s of the 0.4 s the handover cost)."""
    buffers: list[pickle.PickleBuffer] = []
    head = pickle.dumps(job, protocol=5, buffer_callback=buffers.append)
    return head, [b.raw() for b in buffers]


def _send(conn: Any, head: bytes, buffers: list[memoryview]) -> None:
    """Send a job of :func:`_dumps` through the pipe ``conn`` (for :func:`_receive`)."""
    conn.send([b.nbytes for b in buffers])
    conn.send_bytes(head)
    for b in buffers:
        conn.send_bytes(b)


def _receive(conn: Any) -> Any:
    """The job :func:`_send` sent through ``conn``, each array read straight into memory
    of its own (no blob to copy it out of)."""
    sizes = conn.recv()
    head = conn.recv_bytes()
    buffers = [bytearray(size) for size in sizes]
    for buf in buffers:
        conn.recv_bytes_into(buf)
    return pickle.loads(head, buffers=buffers)


def _shared(job: tuple[Any, ...], counter: Any) -> SharedFigures:
    """The report's figures of the job (the analysis, the staging folder, the formats,
    ``log``), taken through ``counter``, the costliest first."""
    from wheeliso.io.reports.figures import drawing_order, figures_of

    analysis, folder, formats, log = job
    figs = figures_of(analysis.design)

    def draw(i: int) -> Any:
        return figs[i].draw(analysis, log)

    return SharedFigures(counter, drawing_order(figs), draw, [f.stem for f in figs],
                         folder, formats)


def _drawer(jobs: Any, results: Any, workers: int, callers_ends: tuple[Any, ...]) -> None:
    """The drawing process: import what drawing needs, wait for the job, fork
    ``workers - 1`` siblings (matplotlib and the analysis already in memory), draw its
    share, send every SVG drawn (those of a sibling that failed are drawn by the
    caller; ``None`` if this process failed). ``callers_ends``: the caller's ends of the
    two pipes, inherited by the fork and closed here, so that the job pipe reads as closed
    once the caller closes it."""
    for end in callers_ends:
        end.close()
    images: list[tuple[str, bytes]] | None = None
    try:
        import multiprocessing

        from wheeliso.io.reports.figure_files import _warm_up

        _warm_up()
        job = _receive(jobs)
        # what this process holds now (modules, the analysis) lives until it ends: out of
        # the collector's way, so its collections walk only the figures' objects (and a
        # sibling's do not write into the pages it shares with this process)
        gc.freeze()
        ctx = multiprocessing.get_context("fork")
        share = _shared(job, ctx.Value("i", 0))
        siblings = share.fork(ctx, workers - 1)
        images = share.draw()
        images += list(collect(siblings).items())
    except BaseException:  # noqa: BLE001  (EOF: no job came; else drawn by the caller)
        images = None
    try:
        results.send(images)
    except BaseException:  # noqa: BLE001  (the caller has gone: nothing to tell)
        pass
