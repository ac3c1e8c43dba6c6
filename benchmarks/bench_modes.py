"""Benchmark: the modes stage of the FE path (``mode_set(system, 40)``) at about 10^4,
5 x 10^4 and 10^5 dofs, on a well-conditioned and a clustered spectrum (issue 28, section
2: every FE stage at most 5 s at 10^5 dofs).

Run: ``python benchmarks/bench_modes.py [--repeat N] [--sizes small mid large] [--record]``
(``--record``: the rows "modes at N dofs (...)" into ``benchmarks/performance.json``,
:mod:`perf_record`). One BLAS thread. The models, built once each (not timed):

* **well-conditioned**: the paper's wheel on the paper's platform (Zhou & Li 2012) with 12
  beams of 5 segments, 28 / 140 / 278 elements per segment (10 014 / 50 334 / 100 014 dofs);
* **clustered**: 12 equal beams on a 200 mm hub, each a general fold of 2 / 10 / 20
  segments (out 5 mm, down 10, out 5, up 10, ...), 64 elements per segment (9150 / 46 014 /
  92 094 dofs; ``tests/unit/test_mesh_cap.py``'s design): the equal beams' local modes come
  in clusters of up to 12 (the 40th mode cuts one at 1947.94 Hz, spread 1e-6).

Per model, in one process, interleaved for ``N`` rounds (default 3), the smallest CPU time
(``time.process_time``) of

* **wheeliso**: ``mode_set(system, 40)`` (as in the pipeline, after the build's check),
* **SuperLU solves**: the same ARPACK call with the build's SuperLU factor's solves (the
  modes before QDLDL, ``models/sparse_linalg.lowest_modes``), and
* **scipy default**: ``scipy.sparse.linalg.eigsh(K, 40, M, sigma=0)`` with scipy's default
  settings (its own LU of ``K``, ``ncv = 2k + 1``, ``tol = 0``): the reference,

then one more round of each under ``tracemalloc`` for the peak of Python/numpy memory (the
factors' own memory, held in C by SuperLU and QDLDL, is outside it: stated as SuperLU's
``nnz``) and the process's peak resident memory. Accuracy, against the SuperLU solves (the
path the goldens were made with): the largest
relative difference of the eigenvalues, the largest principal angle between the two mode
subspaces (the whole 40, and the leading modes up to the last gap between clusters), and of every
returned mode the residual ``||K x - w2 M x|| / ||K x||`` and the relative difference of
its Rayleigh quotient ``x^T K x / x^T M x`` (unfactored matrices: its error is of second
order in the vector's) from ``w2`` (the error the factor's solves leave in ``w2``), and
the two solvers' Rayleigh quotients compared. Not part of the test suite: timings depend
on the machine and its load.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import resource
import sys
import time
import tracemalloc
from collections.abc import Callable
from pathlib import Path
from typing import Any

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import tomllib  # noqa: E402

import numpy as np  # noqa: E402
import scipy.linalg as sla  # noqa: E402
import scipy.sparse as sp  # noqa: E402
import scipy.sparse.linalg as spla  # noqa: E402
from perf_record import Row, add_record_flag, record  # noqa: E402

from wheeliso.fe.model import wheel_on_platform  # noqa: E402
from wheeliso.io.designfile.config import parse_design  # noqa: E402
from wheeliso.models import sparse_linalg  # noqa: E402
from wheeliso.models.modal_basis import mode_set  # noqa: E402
from wheeliso.papers.zhou_li_2012.designs import zhou_li_2012_platform  # noqa: E402

N_MODES = 40
#: The case the others' results are compared with: the path the goldens were made with.
REFERENCE = "SuperLU solves"
TARGET_S = 5.0
#: size -> (elements per segment of the well-conditioned model, segments per fold of the
#: clustered one)
SIZES = {"small": (28, 2), "mid": (140, 10), "large": (278, 20)}
EXAMPLE = Path(__file__).parents[1] / "examples" / "three_fold_platform.toml"
#: Relative spread within which neighbouring eigenvalues count as one cluster: above the
#: eigenvalues' accuracy at 10^5 dofs (the two solvers differ by up to about 1e-4 there).
CLUSTER_RTOL = 1e-3


def well_conditioned(eps: int) -> Any:
    design = zhou_li_2012_platform()
    pd = design.platform
    assert pd is not None
    platform = pd.platform.with_n_beams(12).with_elements_per_segment(eps)
    return wheel_on_platform(platform, design.wheel, h_AF=pd.h_AF, h_AO=pd.h_AO,
                             rayleigh=pd.rayleigh)


def clustered(n_segments: int, n_beams: int = 12, eps: int = 64) -> Any:
    """The design file's platform read at 32 elements per segment (its cap,
    ``MAX_ELEMENTS_PER_SEGMENT``, a bound of the response check's accuracy, not of the
    modes), then meshed at ``eps`` through the API (``dataclasses.replace``)."""
    data = tomllib.loads(EXAMPLE.read_text(encoding="utf-8"))
    cycle = (("out", 5.0), ("down", 10.0), ("out", 5.0), ("up", 10.0))
    data["platform"].update(
        beam_angles_deg=[360.0 * k / n_beams for k in range(n_beams)], hub_radius_mm=200.0,
        elements_per_segment=min(eps, 32),
        fold={"name": "long", "segment": [
            {"direction": cycle[i % 4][0], "length_mm": cycle[i % 4][1]}
            for i in range(n_segments)]})
    design, _ = parse_design(data)
    pd = design.platform
    platform = dataclasses.replace(pd.platform, elements_per_segment=eps)
    return wheel_on_platform(platform, design.wheel, h_AF=pd.h_AF, h_AO=pd.h_AO,
                             rayleigh=pd.rayleigh)


def ours(system: Any) -> tuple[np.ndarray, np.ndarray]:
    ms = mode_set(system, N_MODES)
    return np.asarray(ms.w2), np.asarray(ms.phi)


def superlu_solves(system: Any) -> tuple[np.ndarray, np.ndarray]:
    """The modes as before QDLDL: the same ARPACK call on the build's SuperLU factor."""
    f = sparse_linalg.factorize_spd(system.K)
    w2, phi = spla.eigsh(sp.csr_array(system.K), k=N_MODES, M=sp.csr_array(system.M),
                         sigma=0.0, which="LM", OPinv=f.operator(),
                         v0=sparse_linalg._start_vector(f.n), ncv=2 * N_MODES + 1, tol=0.0)
    order = np.argsort(w2)
    return w2[order], phi[:, order]


def scipy_default(system: Any) -> tuple[np.ndarray, np.ndarray]:
    w2, phi = spla.eigsh(sp.csc_array(system.K), k=N_MODES, M=sp.csc_array(system.M),
                         sigma=0.0)
    order = np.argsort(w2)
    return w2[order], phi[:, order]


def _untraced(fn: Callable[[], Any]) -> tuple[Any, float]:
    t0 = time.process_time()
    out = fn()
    return out, time.process_time() - t0


def _traced(fn: Callable[[], Any]) -> float:
    tracemalloc.start()
    fn()
    peak = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    return peak


def _whole_clusters(w2: np.ndarray) -> int:
    """How many leading modes end at a gap: the largest ``m < w2.size`` with ``w2[m]``
    more than :data:`CLUSTER_RTOL` above ``w2[m - 1]`` (the subspace of the first ``m``
    is then defined to the solver's accuracy; a cut inside a cluster is not)."""
    for m in range(w2.size - 1, 0, -1):
        if w2[m] - w2[m - 1] > CLUSTER_RTOL * w2[m]:
            return m
    return w2.size


def _rayleigh(system: Any, phi: np.ndarray) -> np.ndarray:
    return np.asarray(np.sum(phi * (system.K @ phi), 0) / np.sum(phi * (system.M @ phi), 0))


def accuracy(system: Any, got: tuple[np.ndarray, np.ndarray],
             ref: tuple[np.ndarray, np.ndarray]) -> dict[str, float]:
    (w2, phi), (w2r, phir) = got, ref
    Kx, Mx = system.K @ phi, system.M @ phi
    rq = _rayleigh(system, phi)
    m = _whole_clusters(w2r)
    return {
        "eigenvalue diff": float(np.max(np.abs(w2 / w2r - 1))),
        "RQ diff": float(np.max(np.abs(rq / _rayleigh(system, phir) - 1))),
        "angle, all 40": float(np.max(sla.subspace_angles(phi, phir))),
        f"angle, first {m}": float(np.max(sla.subspace_angles(phi[:, :m], phir[:, :m]))),
        "residual max": float(np.max(np.linalg.norm(Kx - Mx * w2, axis=0)
                                     / np.linalg.norm(Kx, axis=0))),
        "RQ - w2 max": float(np.max(np.abs(rq / w2 - 1))),
    }


def run(kind: str, system: Any, repeat: int) -> dict[str, Any]:
    cases: dict[str, Callable[[], Any]] = {
        "wheeliso": lambda: ours(system), "SuperLU solves": lambda: superlu_solves(system),
        "scipy default": lambda: scipy_default(system)}
    best = dict.fromkeys(cases, np.inf)
    out: dict[str, Any] = {}
    for _ in range(repeat):
        for name, fn in cases.items():
            out[name], t = _untraced(fn)
            best[name] = min(best[name], t)
    peaks = {name: _traced(fn) for name, fn in cases.items()}
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    lu = sparse_linalg.factorize_spd(system.K).lu
    return {"kind": kind, "dofs": system.n_dofs, "best": best, "peaks": peaks, "rss": rss,
            "factor nnz": int(lu.L.nnz + lu.U.nnz),
            "acc": {n: accuracy(system, out[n], out[REFERENCE]) for n in cases}}


def _print(r: dict[str, Any]) -> None:
    b, p = r["best"], r["peaks"]
    print(f"{r['kind']}, {r['dofs']} dofs (SuperLU factor nnz {r['factor nnz']}, process "
          f"peak RSS {r['rss']:.0f} MiB):", flush=True)
    for name, acc in r["acc"].items():
        print(f"    {name:14s} {b[name]:6.2f} s ({p[name]:4.0f} MiB traced, "
              f"{b[name] / b['scipy default']:.2f}x scipy default) "
              + ", ".join(f"{k} {v:.1e}" for k, v in acc.items()))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--sizes", nargs="+", choices=list(SIZES), default=list(SIZES))
    add_record_flag(ap)
    args = ap.parse_args()
    print(f"mode_set(system, {N_MODES}), one BLAS thread, smallest CPU time of {args.repeat} "
          f"interleaved rounds; load average {os.getloadavg()[0]:.1f}")
    rows = []
    for size in args.sizes:
        eps, segs = SIZES[size]
        for kind, build, arg in (("well-conditioned", well_conditioned, eps),
                                 ("clustered", clustered, segs)):
            r = run(kind, build(arg), args.repeat)
            _print(r)
            rows.append(Row(f"modes at {r['dofs']} dofs ({kind})",
                            round(r["best"]["wheeliso"], 3), "s", TARGET_S))
    if args.record:
        record("bench_modes", rows, sys.argv)


if __name__ == "__main__":
    main()
