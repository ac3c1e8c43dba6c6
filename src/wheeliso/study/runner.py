"""The study runner: points -> designs -> chunks on an executor -> the results file.

:class:`MemoEvaluator` is the kinds' :data:`~wheeliso.study.seam.PointEvaluator`. Each
call numbers the points it has not seen before (in first-request order: the ``point``
column), cuts those into chunks of ``chunk_size``, serves every chunk the results file
already holds and sends the others to the executor; each finished chunk is appended to
the results file at once. The chunks are the same in an interrupted, a resumed, a serial
and a Dask run of one study file (the kinds ask for the same points in the same order, the
seed being recorded), so their tables are equal to the last bit.

A design that cannot be built (its values fail a design-file check) or evaluated is a
row with its one-line error and NaN metrics.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from wheeliso.errors import InputError
from wheeliso.progress import Stages
from wheeliso.study.design_points import parse_point
from wheeliso.study.executors import Executor
from wheeliso.study.results_file import ResultsFile, Row
from wheeliso.study.seam import ERROR_COLUMN, POINT_COLUMN, Parameter

__all__ = ["ChunkJob", "MemoEvaluator", "Progress", "evaluate_chunk"]

log = logging.getLogger("wheeliso.study")

#: ``evaluate(designs, metrics, settings=...) -> [Evaluation]`` (wheeliso.study.evaluate).
EvaluateFn = Callable[..., Sequence[Any]]


@dataclass(frozen=True)
class ChunkJob:
    """What a worker needs to evaluate a chunk of points (pickled with each task)."""

    document: Mapping[str, Any]
    folder: Path
    parameters: tuple[Parameter, ...]
    metrics: tuple[str, ...] | None
    evaluate: EvaluateFn | None = None  # None: wheeliso.study.evaluate.evaluate
    cache_key: str = ""  # the study's hash: names the nominal basis cached per process

    def __call__(self, points: np.ndarray) -> list[Row]:
        return evaluate_chunk(self, points)


def evaluate_chunk(job: ChunkJob, points: np.ndarray) -> list[Row]:
    """Rows of one chunk: designs grouped by their sweep settings, evaluated in batches.

    Every chunk passes the same ``nominal`` (the base design at the parameters' nominal
    values; for FE designs its basis check, run once per process), whose modal-basis size
    the FE designs reuse, so a row depends neither on its chunk nor on the executor
    (``evaluate``: a row does not depend on the batch).
    """
    fn = job.evaluate if job.evaluate is not None else _batch_evaluate()
    keys = [tuple(float(x) for x in p) for p in points]
    out: dict[int, Row] = {}
    groups: dict[Any, list[tuple[int, Any]]] = {}
    for i, key in enumerate(keys):
        try:
            design, settings = parse_point(job.document, job.folder, job.parameters, key)
        except InputError as exc:
            out[i] = (key, {}, _one_line(exc))
            continue
        groups.setdefault(settings, []).append((i, design))
    nominal, _ = parse_point(job.document, job.folder, job.parameters,
                             [p.nominal for p in job.parameters])
    for settings, members in groups.items():
        evaluations = fn([d for _, d in members], job.metrics, settings=settings,
                         nominal=_nominal(job, nominal, settings))
        for (i, _), ev in zip(members, evaluations, strict=True):
            out[i] = (keys[i], dict(ev.values), ev.error or "")
    return [out[i] for i in range(len(keys))]


def _nominal(job: ChunkJob, nominal: Any, settings: Any) -> Any:
    """The nominal basis for the real evaluation of FE designs, else the design: the
    nominal's check runs once per (study, sweep settings) in each process (its result is
    two whole numbers, the same in every process, so the rows do not depend on where they
    ran; None when it fails, and each design gets the full check and its own error)."""
    if (job.evaluate is not None or nominal.platform is None or not job.cache_key
            or job.metrics == ("mass",)):
        return nominal
    from wheeliso.study.fe_basis import remembered_nominal_basis

    return remembered_nominal_basis(nominal, settings, key=job.cache_key)


def _batch_evaluate() -> EvaluateFn:
    from wheeliso.study.evaluate import evaluate

    return evaluate


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


class Progress:
    """Logs the designs done and the rate (the CLI shows the log), and tells ``units``
    (:class:`wheeliso.progress.Stages`) of one unit per design done, evaluated or read
    from the results file."""

    def __init__(self, every_s: float = 2.0, units: Stages | None = None) -> None:
        self.start = time.monotonic()
        self.evaluated = 0
        self.served = 0
        self.every_s = every_s
        self.units = units
        self._last = -math.inf

    def update(self, evaluated: int = 0, served: int = 0, pending: int = 0) -> None:
        self.evaluated += evaluated
        self.served += served
        if self.units is not None:
            self.units.advance(evaluated + served)
        now = time.monotonic()
        if now - self._last < self.every_s and pending:
            return
        self._last = now
        rate = self.evaluated / max(now - self.start, 1e-9)
        log.info("study: %d designs evaluated, %d from the results file, %d pending; "
                 "%.1f designs/s", self.evaluated, self.served, pending, rate)


class MemoEvaluator:
    """The kinds' point evaluator; see the module docstring.

    ``on_chunk(n)`` is called after the n-th chunk of this run was stored (tests
    interrupt a study there).
    """

    def __init__(self, job: ChunkJob, results: ResultsFile, executor: Executor,
                 chunk_size: int, *, progress: Progress | None = None,
                 on_chunk: Callable[[int], None] | None = None) -> None:
        self.job = job
        self.results = results
        self.executor = executor
        self.chunk_size = chunk_size
        self.progress = progress or Progress()
        self.on_chunk = on_chunk
        self.index: dict[tuple[float, ...], int] = {}
        self.chunks_done = 0
        self.keys = [p.key for p in job.parameters]

    @property
    def columns(self) -> tuple[str, ...]:
        """The table's columns: point, parameters, metrics, error."""
        return (POINT_COLUMN, *self.keys, *self.results.columns, ERROR_COLUMN)

    def __call__(self, points: np.ndarray) -> pd.DataFrame:
        pts = np.asarray(points, dtype=float).reshape(-1, len(self.keys))
        if not np.isfinite(pts).all():
            raise ValueError("a study kind asked for a point with a non-finite value")
        keys = [tuple(float(x) for x in p) for p in pts]
        new = [k for k in dict.fromkeys(keys) if k not in self.index]
        for k in new:
            self.index[k] = len(self.index)
        chunks = [new[i:i + self.chunk_size] for i in range(0, len(new), self.chunk_size)]
        todo = [c for c in chunks if any(self.results.get(k) is None for k in c)]
        if new:
            self.progress.update(served=len(new) - sum(map(len, todo)),
                                 pending=sum(map(len, todo)))
        self._evaluate(todo)
        return self._table(keys)

    def _evaluate(self, todo: list[list[tuple[float, ...]]]) -> None:
        pending = sum(map(len, todo))
        arrays = [np.array(c, dtype=float) for c in todo]
        for i, rows in self.executor.map(self.job, arrays):
            if len(rows) != len(todo[i]):
                raise RuntimeError(f"chunk {i} returned {len(rows)} rows for {len(todo[i])}")
            self.results.append(rows)
            pending -= len(rows)
            self.progress.update(evaluated=len(rows), pending=pending)
            self.chunks_done += 1
            if self.on_chunk is not None:
                self.on_chunk(self.chunks_done)

    def _table(self, keys: list[tuple[float, ...]]) -> pd.DataFrame:
        data: dict[str, Any] = {POINT_COLUMN: np.array([self.index[k] for k in keys],
                                                       dtype=np.int64)}
        arr = np.array(keys, dtype=float).reshape(len(keys), len(self.keys))
        for j, key in enumerate(self.keys):
            data[key] = arr[:, j]
        stored = [self.results.rows[k] for k in keys]
        for c in self.results.columns:
            data[c] = np.array([v.get(c, math.nan) for v, _ in stored], dtype=float)
        data[ERROR_COLUMN] = pd.array([e for _, e in stored], dtype=object)
        return pd.DataFrame(data, columns=list(self.columns))
