"""Benchmark: cost of the FE path against mesh size (issue 10, section 1).

Run: ``OMP_NUM_THREADS=1 PYTHONPATH=src python benchmarks/bench_fe_scaling.py`` (options:
``--elements 4 8 16 32 64 84`` elements per segment, ``--skip-basis-above DOFS``).
The paper's wheel (Zhou & Li 2012 Table 1) on the paper's platform design, one BLAS
thread. Stages, each timed once in CPU seconds (``time.process_time``) with the peak of
Python/numpy memory (``tracemalloc``) and the process's peak resident memory after it:

* build: ``wheel_on_platform`` (assembly, constraints, positive-definiteness check);
* K_A: ``effective_stiffness`` (its own assembly, one factorisation, 6 right-hand sides);
* modal reduction to 20 modes: ``modal_reduction(system, 20)``;
* basis check: ``select_basis`` as the pipeline calls it (candidates
  ``BASIS_CANDIDATES``, 7 frequencies, the design's tolerance, at 0, mid and top speed;
  each candidate with its residual vectors, the static correction);
* pipeline basis: ``choose_basis``, the pipeline's whole choice: one mode set, the
  frequency check and the check by the responses at O against direct solves of the full
  model at the peak speeds (the design's imbalances).

The last lines fit the growth exponent ``t ~ dofs^p`` of each stage over the meshes run.
Not a test: timings depend on the machine and its load.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import resource  # noqa: E402
import time  # noqa: E402
import tracemalloc  # noqa: E402
from collections.abc import Callable  # noqa: E402
from dataclasses import replace  # noqa: E402

import numpy as np  # noqa: E402

from wheeliso.design.settings import AnalysisSettings  # noqa: E402
from wheeliso.fe.model import wheel_on_platform  # noqa: E402
from wheeliso.fe.stiffness import effective_stiffness  # noqa: E402
from wheeliso.models.modal_basis import modal_reduction, select_basis  # noqa: E402
from wheeliso.papers.zhou_li_2012.designs import zhou_li_2012_platform  # noqa: E402
from wheeliso.pipeline import (  # noqa: E402
    BASIS_CANDIDATES,
    BASIS_COMPARE,
    choose_basis,
    speed_grid,
)

STAGES = ("build", "K_A", "reduction (20 modes)", "basis check", "pipeline basis")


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


def run(eps: int, skip_basis_above: int) -> tuple[int, dict[str, tuple[float, float, float]]]:
    design = zhou_li_2012_platform()
    pd = design.platform
    assert pd is not None
    platform = pd.platform.with_elements_per_segment(eps)
    pd = replace(pd, platform=platform)
    rows: dict[str, tuple[float, float, float]] = {}
    system, *rows["build"] = _measure(lambda: wheel_on_platform(
        platform, design.wheel, h_AF=pd.h_AF, h_AO=pd.h_AO, rayleigh=pd.rayleigh))
    _, *rows["K_A"] = _measure(lambda: effective_stiffness(platform))
    _, *rows["reduction (20 modes)"] = _measure(lambda: modal_reduction(system, 20))
    n = system.n_dofs  # type: ignore[attr-defined]
    if n <= skip_basis_above:
        speeds = speed_grid(design, AnalysisSettings())
        check = np.array([0.0, speeds[speeds.size // 2], speeds[-1]])
        _, *rows["basis check"] = _measure(lambda: select_basis(
            system, tol=pd.modal_tolerance, speeds=check,  # type: ignore[arg-type]
            n_compare=BASIS_COMPARE, candidates=BASIS_CANDIDATES))
        d = replace(design, platform=pd)
        _, *rows["pipeline basis"] = _measure(lambda: choose_basis(
            d, system, speeds))  # type: ignore[arg-type]
    return n, rows  # type: ignore[return-value]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--elements", type=int, nargs="+", default=[4, 8, 16, 32, 64, 84])
    ap.add_argument("--skip-basis-above", type=int, default=10**9, metavar="DOFS")
    args = ap.parse_args()
    print("| elements per segment | dofs | " + " | ".join(STAGES) + " |")
    print("|---|---|" + "---|" * len(STAGES))
    dofs: list[int] = []
    times: dict[str, list[float]] = {s: [] for s in STAGES}
    for eps in args.elements:
        n, rows = run(eps, args.skip_basis_above)
        dofs.append(n)
        cells = []
        for s in STAGES:
            if s in rows:
                cpu, peak, rss = rows[s]
                times[s].append(cpu)
                cells.append(f"{cpu:.3g} s, {peak:.0f} MiB (RSS {rss:.0f})")
            else:
                times[s].append(np.nan)
                cells.append("skipped")
        print(f"| {eps} | {n} | " + " | ".join(cells) + " |", flush=True)
    print()
    for s in STAGES:
        t = np.array(times[s])
        ok = np.isfinite(t) & (t > 0)
        if ok.sum() >= 2:
            p = np.polyfit(np.log(np.array(dofs)[ok]), np.log(t[ok]), 1)[0]
            print(f"growth exponent of {s}: {p:.2f} (t ~ dofs^p, {ok.sum()} meshes)")
    try:
        import openseespy  # noqa: F401
    except ImportError:
        print("openseespy is not installed: no side-by-side timing of OpenSees")


if __name__ == "__main__":
    main()
