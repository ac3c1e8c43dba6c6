"""Benchmark: the reduced model's Campbell diagram, critical speeds and imbalance
responses over 1000 speeds, each as a ratio to its floor, measured in one process.

Run: ``python benchmarks/bench_reduced.py [--repeat N] [--record]`` (``--record``: the four
ratios into ``benchmarks/performance.json``, :mod:`perf_record`). One BLAS thread. Every case and
its floor run once per round, interleaved, for ``N`` rounds (default 40); the smallest
CPU time of each is kept (``time.process_time``: with one thread, the wall time of a quiet
machine; on a busy one the wall time of a 30 ms call varies by 2x, its CPU time by a few
per cent). Each timed call follows an untimed one of the same case: a case timed right
after the Campbell's few MB of eigenvectors pays for that case's cold caches (that, not
the solve, made the static imbalance response, timed there, look slower than the
combined one). Not part of the test suite.

The floors, the least work any implementation must do for the same result:

- **Campbell** (tracked and classified): one batched ``numpy.linalg.eig`` of the
  ``(1000, 12, 12)`` state matrices, built beforehand (tracking needs the vectors).
- **Campbell + critical speeds** (orders 1 and 2): that ``eig``, plus Brent's method on
  each crossing the Campbell finds, in the bracket of its grid, with the cheapest
  residual there is: the ``eigvals`` of the one ``12 x 12`` state matrix, the frequency
  nearest the branch's at the bracket's start (no vectors, no tracking), to the same
  ``XTOL``.
- **Imbalance response** (static; combined): the dynamic stiffness
  ``K + i W (C + W G1) - W^2 M`` formed for the 1000 speeds and one batched complex
  ``numpy.linalg.solve`` with the loads ``B F``.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from perf_record import Row, add_record_flag, record  # noqa: E402
from scipy.optimize import brentq  # noqa: E402

from wheeliso import (  # noqa: E402
    campbell,
    critical_speeds,
    imbalance_phasor,
    imbalance_response,
    reduced_model,
    rpm,
    zhou_li_2012,
)
from wheeliso.analysis.critical import XTOL  # noqa: E402

#: The targets of issue 28, section 1: case -> (floor, largest ratio).
TARGETS = {"campbell": ("eig", 1.2), "campbell + critical": ("eig + brentq", 1.5),
           "static imbalance": ("solve static", 1.2),
           "combined imbalance": ("solve combined", 1.2)}
ORDERS = (1.0, 2.0)


def _cases() -> dict[str, Callable[[], object]]:
    design = zhou_li_2012()
    system = reduced_model(design.wheel, design.support)
    w = rpm(np.linspace(0.0, 6600.0, 1000))
    n = system.n_dofs
    A0 = system.state_matrices(0.0)[0]
    dA = np.zeros_like(A0)
    dA[n:, n:] = -np.linalg.solve(system.M, system.G1)
    A = A0[None] + w[:, None, None] * dA[None]
    diagram = campbell(system, w)
    brackets = []
    for c in critical_speeds(system, diagram, orders=ORDERS):
        i = int(np.searchsorted(w, c.speed)) - 1
        if 0 <= i < w.size - 1:
            brackets.append((i, abs(float(diagram.eigenvalues[i, c.branch].imag)), c.order))

    def brent_floor() -> None:
        np.linalg.eig(A)
        for i, f0, k in brackets:
            def resid(s: float, f0: float = f0, k: float = k) -> float:
                f = np.linalg.eigvals(A0 + s * dA).imag
                return float(f[np.argmin(np.abs(f - f0))]) - k * abs(s)
            brentq(resid, w[i], w[i + 1], xtol=XTOL)

    def solve_floor(case: str) -> Callable[[], object]:
        rhs = (imbalance_phasor(design.wheel, w, case=case) @ system.B.T)[..., None]  # type: ignore[arg-type]

        def run() -> object:
            o = w[:, None, None]
            Z = system.K + 1j * o * (system.C + o * system.G1) - o**2 * system.M
            return np.linalg.solve(Z, rhs)
        return run

    return {
        "eig": lambda: np.linalg.eig(A),
        "campbell": lambda: campbell(system, w),
        "eig + brentq": brent_floor,
        "campbell + critical": lambda: critical_speeds(system, campbell(system, w),
                                                       orders=ORDERS),
        "solve static": solve_floor("static"),
        "static imbalance": lambda: imbalance_response(system, design.wheel, w,
                                                       case="static"),
        "solve combined": solve_floor("combined"),
        "combined imbalance": lambda: imbalance_response(system, design.wheel, w,
                                                         case="combined"),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=40, help="interleaved rounds")
    add_record_flag(parser)
    args = parser.parse_args()
    cases = _cases()
    best = dict.fromkeys(cases, np.inf)
    for _ in range(args.repeat):
        for name, fn in cases.items():
            fn()  # untimed: the timed call finds the caches as its own work left them
            t0 = time.process_time()
            fn()
            best[name] = min(best[name], time.process_time() - t0)
    print(f"1000 speeds, one BLAS thread, smallest CPU time of {args.repeat} interleaved rounds")
    rows = []
    for name, (floor, target) in TARGETS.items():
        ratio = best[name] / best[floor]
        flag = "ok" if ratio <= target else "ABOVE TARGET"
        print(f"{name:20s} {best[name] * 1e3:7.2f} ms / {floor:14s} {best[floor] * 1e3:7.2f} ms"
              f" = {ratio:5.2f}x   (target <= {target:.1f}x: {flag})")
        rows.append(Row(f"reduced model, 1000 speeds: {name} / {floor}", round(ratio, 3), "x",
                        target))
    if args.record:
        record("bench_reduced", rows, sys.argv)


if __name__ == "__main__":
    main()
