"""Benchmark: 1000-speed Campbell diagram (with tracking) and response sweep, reduced model.

Run: ``python benchmarks/bench_reduced.py``. Target on one core: under 50 ms each.
Reports the best of several repeats (wall time); not part of the test suite.
"""

from __future__ import annotations

import os
import timeit

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from wheeliso import campbell, imbalance_response, reduced_model, rpm, zhou_li_2012  # noqa: E402

TARGET_S = 0.050


def main() -> None:
    design = zhou_li_2012()
    system = reduced_model(design.wheel, design.support)
    speeds = rpm(np.linspace(0.0, 6600.0, 1000))
    cases = {
        "campbell, 1000 speeds, tracked": lambda: campbell(system, speeds),
        "imbalance response, 1000 speeds": lambda: imbalance_response(
            system, design.wheel, speeds, case="combined"),
    }
    for name, fn in cases.items():
        fn()  # warm up
        best = min(timeit.repeat(fn, number=1, repeat=7))
        flag = "ok" if best < TARGET_S else "SLOWER THAN TARGET"
        print(f"{name:36s} {best * 1e3:8.2f} ms   (target {TARGET_S * 1e3:.0f} ms: {flag})")


if __name__ == "__main__":
    main()
