"""Run a study file into an output folder: the job behind ``wheeliso study``.

The folder is an :class:`~wheeliso.io.outfolder.folder.OutputFolder` (lock, manifest,
all-or-nothing swap of the final files); the results file streams into it while the
lock is held and stays for a later rerun (resume).
"""

from __future__ import annotations

import logging
import secrets
import time
from collections.abc import Callable, Sequence
from contextlib import AbstractContextManager, nullcontext
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wheeliso.errors import InputError
from wheeliso.io.designfile.bounds import MAX_NAME_LENGTH
from wheeliso.io.designfile.values import check_label
from wheeliso.io.designfile.writer import design_toml
from wheeliso.io.outfolder.folder import OutputFolder
from wheeliso.progress import ProgressLike, Stages
from wheeliso.study.design_points import parse_point
from wheeliso.study.executors import Executor, SerialExecutor
from wheeliso.study.kinds import KINDS
from wheeliso.study.results_file import RESULTS_FILE, ResultsFile
from wheeliso.study.runner import ChunkJob, EvaluateFn, MemoEvaluator, Progress
from wheeliso.study.seam import StudyOutcome
from wheeliso.study.study_file import StudyFile, check_named_columns, study_metric_columns
from wheeliso.study.study_report import (
    StudyContext,
    design_file_name,
    fixed_files,
    write_study_files,
)

__all__ = ["StudyRun", "run_study"]

log = logging.getLogger("wheeliso.study")


@dataclass(frozen=True, eq=False)
class StudyRun:
    """A finished study: its outcome, the recorded seed and what was written."""

    outcome: StudyOutcome
    seed: int
    evaluated: int
    served: int
    files: tuple[str, ...]
    out: Path


def run_study(study: StudyFile, out: Path, *,
              executor: Executor | AbstractContextManager[Executor] | None = None,
              force: bool = False, command: Sequence[str] = (), figures: bool = True,
              evaluate: EvaluateFn | None = None, metric_columns: Sequence[str] | None = None,
              on_chunk: Callable[[int], None] | None = None,
              progress: ProgressLike = None) -> StudyRun:
    """Run ``study`` into ``out``; ``executor`` defaults to serial. ``evaluate`` and
    ``metric_columns`` replace the batch evaluation (tests pass small fakes).

    ``progress`` (:mod:`wheeliso.progress`: a tqdm bar, a callable or a ``Progress``) is
    told of the stages and of one unit per design done, evaluated or read from the
    results file: ``evaluated + served`` of the returned run in all (an optimisation's
    count is not known before it ends, so a bar gets no total). The stages and the
    designs done with their rate also go to the ``wheeliso.study`` log.
    """
    if metric_columns is None:
        metric_columns = study_metric_columns(study)
    check_named_columns(study, metric_columns)  # before the folder, the cluster, a design
    start = time.monotonic()
    stages = Stages.of(progress, logger=log)
    with OutputFolder(out, job="study", force=force, command=list(command)) as folder:
        folder.check(fixed_files(figures))  # before the run
        results = ResultsFile(folder.state_path(RESULTS_FILE), dir_fd=folder.dir_fd,
                              study_sha256=study.sha256,
                              seed=secrets.randbits(63) if study.seed is None else study.seed,
                              columns=metric_columns)
        try:
            job = ChunkJob(study.design_document, study.design_path.parent, study.parameters,
                           study.metrics, evaluate, cache_key=study.sha256)
            manager = executor if isinstance(executor, AbstractContextManager) else (
                nullcontext(executor or SerialExecutor()))
            with manager as ex:
                stages.stage(f"study: {study.kind}, {len(study.parameters)} parameters")
                evaluator = MemoEvaluator(job, results, ex, study.chunk_size,
                                          progress=Progress(units=stages),
                                          on_chunk=on_chunk)
                outcome = KINDS[study.kind].run(study.settings, study.parameters, evaluator,
                                                np.random.default_rng(results.seed))
                description = getattr(ex, "description", type(ex).__name__)
        finally:
            results.close()
        progress = evaluator.progress
        context = StudyContext(
            study_path=str(study.path), study_sha256=study.sha256,
            design_path=str(study.design_path),
            design_name=str(study.design_document.get("name", study.design_path.stem)),
            kind=study.kind, seed=results.seed, seed_given=study.seed is not None,
            executor=description, evaluated=progress.evaluated, served=progress.served,
            elapsed_s=time.monotonic() - start)
        stages.stage("study: table, figure and study.md")
        text = _design_text(study, outcome)
        try:
            files = write_study_files(outcome, study.parameters, context, text,
                                      folder.staging(), figures=figures)
        except OSError as exc:
            raise folder.write_failed(exc) from None
        folder.commit(files)
    stages.done()
    return StudyRun(outcome=outcome, seed=results.seed, evaluated=progress.evaluated,
                    served=progress.served, files=tuple(files), out=out)


def _best_name(document: dict[str, object], study: StudyFile, label: str) -> str:
    """The written design's ``name``: the base design's name (a checked label) or its file's
    stem, then the study's file name; where a file name would not make a label (an escape
    sequence, a leading ``=``), the label without the file names, so the written design
    reads back."""
    base = str(document.get("name", study.design_path.stem))
    shown = study.path.name if study.path.name.isprintable() else ascii(study.path.name)
    name = f"{base}: {label} design of study {shown}"[:MAX_NAME_LENGTH]
    try:
        return check_label(name, "name", MAX_NAME_LENGTH)
    except InputError:  # a file stem that is no label
        return f"the {label} design of study {shown}"[:MAX_NAME_LENGTH]


def _design_text(study: StudyFile, outcome: StudyOutcome) -> str | None:
    if outcome.best is None:
        return None
    values = [outcome.best[p.key] for p in study.parameters]
    document = dict(study.design_document)
    document["name"] = _best_name(document, study, outcome.best_label)
    design, settings = parse_point(document, study.design_path.parent, study.parameters,
                                   values)
    head = "".join(f"# {p.key} = {v!r} {p.unit}\n" for p, v in zip(study.parameters, values,
                                                                   strict=True))
    shown = study.path.name if study.path.name.isprintable() else ascii(study.path.name)
    return (f"# The {outcome.best_label} design of the {study.kind} study {shown}"
            f" (wheeliso study), written as {design_file_name(outcome.best_label)}:\n"
            + head + design_toml(design, settings))
