"""Benchmark: cost of the FE path against mesh size (issue 10, section 1).

Run: ``OMP_NUM_THREADS=1 PYTHONPATH=src python benchmarks/bench_fe_scaling.py`` (options:
``--elements 4 8 16 32 64 84`` elements per segment, ``--beams N`` beams instead of the
paper's 4, ``--skip-basis-above DOFS``, ``--rounds N`` for the ratio, ``--record`` to keep
the rows in performance.json). The 10^5-dof case of issue 28: ``--beams 12 --elements 278
--rounds 1`` (100,014 dofs, about 1 GB).
The paper's wheel (Zhou & Li 2012 Table 1) on the paper's platform design, one BLAS
thread. Stages, each timed once in CPU seconds (``time.process_time``) with the peak of
Python/numpy memory (``tracemalloc``) and the process's peak resident memory after it:

* build: ``wheel_on_platform`` (assembly, constraints, positive-definiteness check);
* K_A: ``effective_stiffness`` (its own assembly, one factorisation, 6 right-hand sides);
* modes: ``mode_set(system, 40)``, the pipeline's mode set (the 40 lowest modes; the
  build's factorisation of ``K`` is reused);
* modal reduction to 20 modes: ``modal_reduction(system, 20)``;
* basis check: ``select_basis`` as the pipeline calls it (candidates
  ``BASIS_CANDIDATES``, 7 frequencies, the design's tolerance, at 0, mid and top speed;
  each candidate with its residual vectors, the static correction);
* pipeline basis: ``choose_basis``, the pipeline's whole choice: one mode set, the
  frequency check and the check by the responses at O against direct solves of the full
  model at the peak speeds (the design's imbalances);
* response sweep: the combined imbalance over the pipeline's grid (1201 speeds) on the
  basis the pipeline chose.

Each row ends with the pipeline basis over the modes stage (issue 28's target: at most 3),
measured in one process with the two interleaved, the smallest CPU time of ``--rounds``
rounds each (robust to a busy machine; the table's own cells are the first round's).
A stage that fails prints its one-line error instead of a time.
The last lines fit the growth exponent ``t ~ dofs^p`` of each stage over the meshes run.
Not a test: timings depend on the machine and its load.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import resource  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
import tracemalloc  # noqa: E402
from collections.abc import Callable  # noqa: E402
from dataclasses import replace  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402

from wheeliso.analysis.response import disturbance_response  # noqa: E402
from wheeliso.design.settings import AnalysisSettings  # noqa: E402
from wheeliso.disturbance import Imbalance  # noqa: E402
from wheeliso.errors import InputError  # noqa: E402
from wheeliso.fe.model import wheel_on_platform  # noqa: E402
from wheeliso.fe.stiffness import effective_stiffness  # noqa: E402
from wheeliso.models.modal_basis import modal_reduction, mode_set, select_basis  # noqa: E402
from wheeliso.papers.zhou_li_2012.designs import zhou_li_2012_platform  # noqa: E402
from wheeliso.pipeline import (  # noqa: E402
    BASIS_CANDIDATES,
    BASIS_COMPARE,
    choose_basis,
    speed_grid,
)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from perf_record import Row as Record  # noqa: E402
from perf_record import add_record_flag, record  # noqa: E402

STAGES = ("build", "K_A", "modes (40)", "reduction (20 modes)", "basis check",
          "pipeline basis", "response sweep")


def _measure(fn: Callable[[], object]) -> tuple[object, float, float, float]:
    """Result, CPU seconds, traced peak [MiB], process peak RSS [MiB] after it."""
    tracemalloc.start()
    t0 = time.process_time()
    out = fn()
    cpu = time.process_time() - t0
    peak = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return out, cpu, peak, rss


Row = dict[str, "tuple[float, float, float] | str"]


def _stage(rows: Row, name: str, fn: Callable[[], object]) -> object:
    """Measure ``fn`` into ``rows[name]``; a stage that fails keeps its one-line error."""
    try:
        out, *rows[name] = _measure(fn)  # type: ignore[misc]
    except InputError as exc:
        rows[name] = f"failed: {exc}"
        return None
    return out


def _ratio(design: Any, system: Any, speeds: np.ndarray, rounds: int) -> float:
    """Pipeline basis over modes: the smallest CPU time of ``rounds`` of each, interleaved."""
    modes, basis = [], []
    for _ in range(rounds):
        t0 = time.process_time()
        mode_set(system, 40)
        modes.append(time.process_time() - t0)
        t0 = time.process_time()
        choose_basis(design, system, speeds)
        basis.append(time.process_time() - t0)
    return min(basis) / min(modes)


def run(eps: int, skip_basis_above: int, rounds: int = 1, beams: int | None = None
        ) -> tuple[int, Row]:
    design = zhou_li_2012_platform()
    pd = design.platform
    assert pd is not None
    platform = (pd.platform if beams is None else pd.platform.with_n_beams(beams)
                ).with_elements_per_segment(eps)
    pd = replace(pd, platform=platform)
    rows: Row = {}
    system: Any = _stage(rows, "build", lambda: wheel_on_platform(
        platform, design.wheel, h_AF=pd.h_AF, h_AO=pd.h_AO, rayleigh=pd.rayleigh))
    if system is None:
        return 0, rows
    _stage(rows, "K_A", lambda: effective_stiffness(platform))
    _stage(rows, "modes (40)", lambda: mode_set(system, 40))
    _stage(rows, "reduction (20 modes)", lambda: modal_reduction(system, 20))
    n = system.n_dofs
    if n <= skip_basis_above:
        speeds = speed_grid(design, AnalysisSettings())
        check = np.array([0.0, speeds[speeds.size // 2], speeds[-1]])
        _stage(rows, "basis check", lambda: select_basis(
            system, tol=pd.modal_tolerance, speeds=check,
            n_compare=BASIS_COMPARE, candidates=BASIS_CANDIDATES))
        d = replace(design, platform=pd)
        chosen: Any = _stage(rows, "pipeline basis", lambda: choose_basis(d, system, speeds))
        if chosen is not None:
            _stage(rows, "response sweep", lambda: disturbance_response(
                chosen.system, design.wheel, Imbalance("combined"), speeds))
            rows["ratio"] = f"{_ratio(d, system, speeds, rounds):.4g}"
    return n, rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--elements", type=int, nargs="+", default=[4, 8, 16, 32, 64, 84])
    ap.add_argument("--beams", type=int, default=None, metavar="N",
                    help="beams of the platform (default: the paper's 4)")
    ap.add_argument("--skip-basis-above", type=int, default=10**9, metavar="DOFS")
    ap.add_argument("--rounds", type=int, default=3, help="rounds of the ratio (min)")
    add_record_flag(ap)
    args = ap.parse_args()
    print("| elements per segment | dofs | " + " | ".join(STAGES)
          + " | pipeline basis / modes |")
    print("|---|---|" + "---|" * (len(STAGES) + 1))
    run(2, 0)  # warm-up (imports, first calls), not printed
    dofs: list[int] = []
    times: dict[str, list[float]] = {s: [] for s in STAGES}
    records: list[Record] = []
    last: tuple[int, Row] = (0, {})
    for eps in args.elements:
        n, rows = run(eps, args.skip_basis_above, args.rounds, args.beams)
        if not n:
            print(f"| {eps} | - | {rows['build']} |", flush=True)
            continue
        dofs.append(n)
        cells = []
        for s in STAGES:
            row = rows.get(s, "skipped")
            if isinstance(row, str):
                times[s].append(np.nan)
                cells.append(row)
            else:
                cpu, peak, rss = row
                times[s].append(cpu)
                cells.append(f"{cpu:.3g} s, {peak:.0f} MiB (RSS {rss:.0f})")
        ratio = rows.get("ratio")
        if isinstance(ratio, str):
            records.append(Record(f"pipeline basis / modes at {n} dofs", float(ratio), "x", 3))
        last = (n, rows)
        print(f"| {eps} | {n} | " + " | ".join(cells) + f" | {ratio or '-'} |", flush=True)
    print()
    for s in STAGES:
        t = np.array(times[s])
        ok = np.isfinite(t) & (t > 0)
        if ok.sum() >= 2:
            p = np.polyfit(np.log(np.array(dofs)[ok]), np.log(t[ok]), 1)[0]
            print(f"growth exponent of {s}: {p:.2f} (t ~ dofs^p, {ok.sum()} meshes)")
    n_last, rows_last = last
    for stage in STAGES:
        cell = rows_last.get(stage)
        if n_last and isinstance(cell, tuple):
            records.append(Record(f"{stage} at {n_last} dofs [CPU]", round(cell[0], 4), "s",
                                  5.0 if n_last >= 10**5 else None))
    if args.record:
        record("bench_fe_scaling", records, sys.argv)
    try:
        import openseespy  # noqa: F401
    except ImportError:
        print("openseespy is not installed: no side-by-side timing of OpenSees")


if __name__ == "__main__":
    main()
