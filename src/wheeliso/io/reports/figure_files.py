"""Which figure files a run writes, and writing them: ``--formats`` and ``--no-figures``.

A figure is saved once per chosen format (PNG only by default). ``report.html`` holds
every figure drawn as inline SVG, text as text (:func:`svg_bytes`), drawn from the same
figure right after its files, so the page costs a fraction of a drawing, not a second
one; when ``svg`` is among the formats, ``<stem>.svg`` is that same SVG. With no format
(``--no-figures``) nothing is drawn; the CSV of each figure's curves is written anyway.

The figures can be drawn by several processes at once (:class:`FigurePool`,
``workers``): matplotlib draws in Python, one core per process, and a report's figures
are independent. The library draws in its own process unless asked (``workers=1``, the
default of :func:`~wheeliso.io.reports.write.write_report`); ``wheeliso analyze`` asks
for :func:`default_workers` (``--figure-workers N`` to choose, 1 for none). Each worker
is a fork of the process that ran the analysis (Linux only; elsewhere the figures are
drawn in turn), made after matplotlib is imported once; the workers and the calling
process each take the next figure not yet drawn, save it into the same folder (the
report's staging folder, nowhere else) and keep its SVG for ``report.html``, which the
workers send back. The files are the same bytes as drawn in turn
(tests/report/test_figure_workers.py); a figure a worker failed to deliver is drawn
again by the calling process, which then raises what a serial run would. ``wheeliso
analyze`` forks its drawing process before the analysis instead
(:mod:`wheeliso.io.reports.early_drawers`), so matplotlib is imported while it runs.
"""

from __future__ import annotations

import gc
import os
import sys
from collections.abc import Callable, Sequence
from io import StringIO
from pathlib import Path
from typing import Any

from wheeliso.errors import InputError

__all__ = ["DEFAULT_FORMATS", "FIGURE_FORMATS", "FigurePool", "FigureWriter", "SharedFigures",
           "collect", "complete", "default_workers", "parse_formats", "svg_bytes",
           "MAX_FIGURE_WORKERS"]

#: The figure formats wheeliso writes, in writing order.
FIGURE_FORMATS = ("png", "svg", "pdf")
#: The formats written when none are asked for.
DEFAULT_FORMATS: tuple[str, ...] = ("png",)
#: Resolution of the PNG files [dots per inch].
PNG_DPI = 130
#: Most processes :func:`default_workers` draws a report's figures with.
MAX_FIGURE_WORKERS = 4


def parse_formats(text: str) -> tuple[str, ...]:
    """``"png,svg"`` -> ``("png", "svg")`` in :data:`FIGURE_FORMATS` order, each once.

    Raises :class:`~wheeliso.errors.InputError` naming ``--formats`` for an empty list or
    an unknown format.
    """
    asked = [f.strip().lower() for f in text.split(",")]
    bad = [f for f in asked if f not in FIGURE_FORMATS]
    if bad or not asked:
        raise InputError(f"--formats = {text!r}: unknown format {', '.join(map(repr, bad))}; "
                         f"allowed: a comma-separated list of {', '.join(FIGURE_FORMATS)} "
                         "(or --no-figures for none)")
    return tuple(f for f in FIGURE_FORMATS if f in asked)


class FigureWriter:
    """Saves each figure in ``formats`` and keeps the SVG ``report.html`` holds inline."""

    def __init__(self, formats: Sequence[str]) -> None:
        self.formats = tuple(formats)
        #: ``(stem, SVG bytes)`` of every figure saved, in order: what ``report.html``
        #: holds inline (:meth:`save`).
        self.images: list[tuple[str, bytes]] = []

    def names(self, stem: str) -> list[str]:
        """The files :meth:`save` writes for ``stem``."""
        return [f"{stem}.{ext}" for ext in self.formats]

    def save(self, fig: Any, stem: Path) -> list[str]:
        """Write ``fig`` as ``stem.<format>`` for each format; return the names written.

        Log axes are labelled in plain text (:func:`wheeliso.plot.style.plain_log_labels`),
        every text is drawn as written (:func:`~wheeliso.plot.style.plain_texts`: a ``$``
        in a user's name is no mathtext) and the figure made cheaper to draw
        (:func:`wheeliso.plot.lean.lean_figure`), the PNG written by
        :class:`wheeliso.plot.lean_png.LeanCanvasAgg` (the pixels matplotlib draws,
        written without Pillow's row filters). The SVG kept for
        ``report.html`` (:func:`svg_bytes`) is drawn from the same figure after the other
        formats (its ticks and text layouts already made, so it costs a fraction of the
        first drawing) and is also the file ``stem.svg`` when SVG is asked.
        """
        from wheeliso.plot.lean import lean_figure
        from wheeliso.plot.lean_png import LeanCanvasAgg
        from wheeliso.plot.style import plain_log_labels, plain_texts

        plain_log_labels(fig)
        lean_figure(fig)
        plain_texts(fig)  # after lean_figure: it makes no ticks on the lean axes
        for ext in self.formats:
            if ext == "png":
                LeanCanvasAgg(fig)  # the figure's canvas from now on
                fig.savefig(stem.with_suffix(".png"), dpi=PNG_DPI)
            elif ext != "svg":
                fig.savefig(stem.with_suffix(f".{ext}"))
        image = svg_bytes(fig, stem.name)
        if "svg" in self.formats:
            stem.with_suffix(".svg").write_bytes(image)
        self.images.append((stem.name, image))
        return self.names(stem.name)


def svg_bytes(fig: Any, name: str) -> bytes:
    """``fig`` as SVG with its text as text (``svg.fonttype = "none"``: no glyph outlines,
    a third of the size; the font named in each text's style, DejaVu Sans first, then
    common sans-serif fonts), without a date and with ids salted by ``name`` (the same
    figure gives the same bytes, two figures of one page never share an id)."""
    from matplotlib import rc_context

    # into text: matplotlib writes a binary file through a codec writer, a call per
    # element; the same UTF-8 bytes, encoded once
    buf = StringIO()
    with rc_context({"svg.fonttype": "none", "svg.hashsalt": f"wheeliso-{name}"}):
        fig.savefig(buf, format="svg", metadata={"Date": None})
    return buf.getvalue().encode("utf-8")


def default_workers() -> int:
    """The processes ``wheeliso analyze`` draws with: the cores (``os.cpu_count``), at
    most :data:`MAX_FIGURE_WORKERS`; 1 (drawing in turn) on one core or where processes
    cannot be forked."""
    if not sys.platform.startswith("linux"):
        return 1
    return max(1, min(MAX_FIGURE_WORKERS, os.cpu_count() or 1))


#: ``draw(i)``: the matplotlib figure number ``i`` of the report.
Draw = Callable[[int], Any]


class FigurePool:
    """Draws figure ``i`` (``draw(i)``) as ``folder / stems[i]`` in ``out``'s formats for
    every ``i``, with ``workers`` processes (module docstring), taken in ``order``.

    With ``workers > 1`` (on Linux) the forks start drawing at once, taking the next
    figure not yet taken, while the caller goes on (writing the CSVs);
    :meth:`finish` draws what is left here too and returns the names written, in order,
    with ``out.images`` in that order. A figure no worker delivered is drawn here. Use
    it as a context manager: leaving it stops the workers.
    """

    def __init__(self, draw: Draw, stems: Sequence[str], folder: Path, out: FigureWriter,
                 workers: int = 1, order: Sequence[int] | None = None) -> None:
        self.draw, self.stems, self.folder, self.out = draw, list(stems), folder, out
        #: The order the processes take the figures in (default: writing order).
        self.order = list(range(len(self.stems))) if order is None else list(order)
        self.children: list[tuple[Any, Any]] = []
        n = len(self.stems)
        workers = max(1, min(int(workers), n)) if sys.platform.startswith("linux") else 1
        self._share: SharedFigures | None = None
        if workers == 1:
            return
        import multiprocessing

        _warm_up()  # imported and loaded once here, before the forks
        ctx = multiprocessing.get_context("fork")
        self._share = SharedFigures(ctx.Value("i", 0), self.order, draw, self.stems, folder,
                                    out.formats)
        self.children = self._share.fork(ctx, workers - 1)

    @property
    def next(self) -> Any:
        """The shared counter of the figures taken, :class:`SharedFigures`' ``counter``
        (``None``: one process, no fork)."""
        return None if self._share is None else self._share.counter

    def __enter__(self) -> FigurePool:
        return self

    def __exit__(self, *exc: object) -> None:
        for proc, recv in self.children:
            recv.close()
            if proc.is_alive():
                proc.terminate()
            proc.join()
        self.children = []

    def finish(self) -> list[str]:
        """Draw the figures left, collect the workers', and return the names written."""
        if self._share is None:  # one process: every figure here, in order
            return [name for i, stem in enumerate(self.stems)
                    for name in self.out.save(self.draw(i), self.folder / stem)]
        images = dict(self._share.draw())
        images.update(collect(self.children))
        return complete(images, self.draw, self.stems, self.folder, self.out)


class SharedFigures:
    """Figures ``draw(i)`` -> ``folder / stems[i]`` in ``formats`` that several processes
    share, each taking the next of ``order`` that none has taken (``counter``: a
    ``multiprocessing.Value`` made before the forks). The loop of
    :class:`FigurePool`'s workers and of the early drawers
    (:mod:`~wheeliso.io.reports.early_drawers`) alike."""

    def __init__(self, counter: Any, order: Sequence[int], draw: Draw, stems: Sequence[str],
                 folder: Path, formats: Sequence[str]) -> None:
        self.counter, self.order, self.draw_figure = counter, list(order), draw
        self.stems, self.folder, self.formats = list(stems), Path(folder), tuple(formats)

    def take(self) -> int:
        """The next place in ``order`` no process has taken (``len(order)``: none left)."""
        with self.counter.get_lock():
            k = int(self.counter.value)
            self.counter.value = k + 1
        return min(k, len(self.order))

    def draw(self) -> list[tuple[str, bytes]]:
        """Draw and save the figures taken one by one until none is left; their SVGs."""
        writer = FigureWriter(self.formats)
        while (k := self.take()) < len(self.order):
            i = self.order[k]
            writer.save(self.draw_figure(i), self.folder / self.stems[i])
        return writer.images

    def fork(self, ctx: Any, n: int) -> list[tuple[Any, Any]]:
        """Start ``n`` forks (``ctx``: multiprocessing's fork context), each drawing its
        share (:meth:`work`); their ``(process, receiving end)`` for :func:`collect`."""
        children = []
        for _ in range(n):
            recv, send = ctx.Pipe(duplex=False)
            proc = ctx.Process(target=self.work, args=(send,), daemon=True)
            proc.start()
            send.close()
            children.append((proc, recv))
        return children

    def work(self, send: Any) -> None:
        """A forked process's share: the SVGs it drew through ``send``, or ``None`` if
        drawing failed (its figures are then drawn again by the caller, which raises
        what fails), and ``send`` closed. What the fork inherited lives until it ends:
        it is frozen out of the collector's way (``gc.freeze``), so that collections here
        walk only the figures' objects."""
        gc.freeze()
        try:
            images: list[tuple[str, bytes]] | None = self.draw()
        except BaseException:  # noqa: BLE001  (reported by drawing again in the caller)
            images = None
        try:
            send.send(images)
        except BaseException:  # noqa: BLE001  (the caller has gone: nobody to tell)
            pass
        finally:
            send.close()


def collect(children: Sequence[tuple[Any, Any]]) -> dict[str, bytes]:
    """The SVGs, by stem, that the processes ``children`` (``(process, receiving end)``)
    sent, each joined in turn; one that died without a word or failed sends none."""
    images: dict[str, bytes] = {}
    for proc, recv in children:
        try:
            got = recv.recv()
        except (EOFError, OSError):  # the process died without a word
            got = None
        proc.join()
        images.update(got or [])
    return images


def complete(images: dict[str, bytes], draw: Draw, stems: Sequence[str], folder: Path,
             out: FigureWriter) -> list[str]:
    """Draw here every figure of ``stems`` no other process delivered (``images``: the
    SVGs delivered, by stem), add all SVGs to ``out.images`` in order and return the
    names written."""
    writer = FigureWriter(out.formats)
    for i, stem in enumerate(stems):
        if stem not in images:
            writer.save(draw(i), folder / stem)
    images.update(writer.images)
    out.images.extend((stem, images[stem]) for stem in stems)
    return [name for stem in stems for name in out.names(stem)]


def _warm_up() -> None:
    """Import matplotlib's side of wheeliso, the Agg and SVG backends and the figure
    with its axes and projections (0.2 s CPU), and load the font list: what every
    drawing process would otherwise do again after the fork."""
    import matplotlib.backends.backend_agg  # noqa: F401
    import matplotlib.backends.backend_svg  # noqa: F401
    import matplotlib.figure  # noqa: F401
    import matplotlib.font_manager  # noqa: F401

    import wheeliso.plot  # noqa: F401
