"""``wheeliso study STUDY.toml --out DIR``: choose the executor, run, print the numbers.

Executor: ``--serial`` runs in this process; ``--scheduler ADDRESS`` sends the chunks to
an existing Dask cluster (connected, within ``--scheduler-timeout`` seconds, before the
output folder is touched); otherwise a ``distributed.LocalCluster`` with ``--workers N``
processes (default: this machine's cores). A study file's ``[study] scheduler`` is used
only with ``--trust-study-scheduler`` (study.executors: a scheduler can run code here).
Progress (designs done and their rate) goes to stderr; ``--quiet`` hides it.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from contextlib import AbstractContextManager
from pathlib import Path

from wheeliso.errors import InputError
from wheeliso.study.executors import (
    SCHEDULER_TIMEOUT_S,
    Executor,
    SerialExecutor,
    check_scheduler_address,
    check_timeout,
    dask_executor,
)
from wheeliso.study.results_file import RESULTS_FILE, holds_designs
from wheeliso.study.run import StudyRun, run_study
from wheeliso.study.study_file import (
    StudyFile,
    check_named_columns,
    load_study,
    study_metric_columns,
)
from wheeliso.study.study_report import STUDY_MD
from wheeliso.user_text import shown_path

__all__ = ["MAX_WORKERS", "run_command"]

log = logging.getLogger("wheeliso.study")

#: Most local worker processes (``--workers``): each holds a Python with numpy and scipy
#: (about 150 MB); 256 is past any one machine's cores.
MAX_WORKERS = 256


def run_command(study_path: Path, out: Path, *, serial: bool = False,
                scheduler: str | None = None, workers: int | None = None,
                force: bool = False, figures: bool = True, quiet: bool = False,
                command: Sequence[str] = (), trust_study_scheduler: bool = False,
                scheduler_timeout: float | None = None) -> int:
    """Run the study file into ``out``; returns the exit status (0). ``scheduler_timeout``
    [s]: how long a scheduler has to answer (default :data:`SCHEDULER_TIMEOUT_S`)."""
    if workers is not None and not 1 <= workers <= MAX_WORKERS:
        raise InputError(f"--workers must be a whole number in [1, {MAX_WORKERS}] "
                         f"(MAX_WORKERS), got {workers}")
    if scheduler is not None:
        check_scheduler_address(scheduler, "--scheduler")
    if scheduler_timeout is None:
        scheduler_timeout = SCHEDULER_TIMEOUT_S
    check_timeout(scheduler_timeout)
    study = load_study(study_path)
    if not quiet and log.level == logging.NOTSET:
        log.setLevel(logging.INFO)
    # --scheduler, else --workers (a LocalCluster), else the study file's scheduler if
    # the user trusts it
    address = scheduler
    if address is None and workers is None and not serial and study.scheduler is not None:
        if not trust_study_scheduler:
            raise InputError(
                f"{study.path}: study.scheduler = {study.scheduler!r}: a study file does not "
                "choose where its designs run (a Dask scheduler can run code on this "
                "machine, and its results are unpickled here); give --scheduler ADDRESS, "
                "or --trust-study-scheduler to use the file's")
        address = study.scheduler
    check_named_columns(study, study_metric_columns(study))  # before connecting
    try:
        if serial:
            run = _run(study, out, SerialExecutor(), force, figures, command)
        elif address is not None:  # connected before the output folder is touched
            with dask_executor(scheduler=address, workers=None, retries=study.retries,
                               timeout=scheduler_timeout) as connected:
                run = _run(study, out, connected, force, figures, command)
        else:  # the LocalCluster starts once the output folder is checked
            run = _run(study, out, dask_executor(scheduler=None, workers=workers,
                                                 retries=study.retries),
                       force, figures, command)
    except BaseException:
        if holds_designs(out / RESULTS_FILE):
            log.warning("the designs evaluated so far are kept in %s; run the same "
                        "command again to resume", out / RESULTS_FILE)
        raise
    if not quiet:
        for k, v in run.outcome.numbers.items():
            print(f"{k}: {v:.6g}")
        print(f"{run.evaluated} designs evaluated, {run.served} served from the results "
              f"file; seed {run.seed}")
        print(f"wrote {shown_path(out)}/: {', '.join(run.files)} (see {STUDY_MD})")
    return 0


def _run(study: StudyFile, out: Path, executor: Executor | AbstractContextManager[Executor],
         force: bool, figures: bool, command: Sequence[str]) -> StudyRun:
    return run_study(study, out, executor=executor, force=force, figures=figures,
                     command=["wheeliso", *command])
