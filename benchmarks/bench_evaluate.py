"""Benchmark: batch evaluation (wheeliso.study.evaluate), designs per hour on one core.

Run: ``PYTHONPATH=src python benchmarks/bench_evaluate.py [--reduced N] [--fe N]
[--check N] [--growth N] [--record]``. One BLAS thread; CPU time of this process
(``time.process_time``), so a busy machine changes the wall time but hardly the figures.

- reduced: ``N`` (default 2000) variants of the paper's reduced design (``zhou_li_2012``:
  support stiffnesses and imbalances drawn +/-20 %), the default metrics and sweep
  (1201 speeds). Target 100,000 designs per hour per core (issue 12).
- lean FE: ``N`` (default 200) variants of the paper's platform
  (``zhou_li_2012_platform``: strip thickness +/-0.05 mm, width +/-0.2 mm, modulus
  +/-5 %, imbalances +/-20 %), with the nominal design's basis size
  (``evaluate(..., nominal=...)``), 4 elements per segment (462 dofs). Target 300,000
  designs per hour per core (issue 28; 12 ms per design).
- growth: for ``--growth`` (default 10) of the FE variants at 4 and 32 elements per
  segment (462 and 3822 dofs), the per-design cost of ``evaluate`` and of the modes stage
  (``mode_set`` of the check's larger size), each the smallest CPU time of
  :data:`ROUNDS` rounds, interleaved; the row is the ratio of the two growths (target
  <= 1: the batch grows no faster than the modes with the mesh). The line also gives the
  build's cost per design (``design_model``: mesh, assembly, constraints and the
  mechanism check's factorisation), to read the floor the build sets beside the modes.
- basis check on a sample: for ``--check`` (default 10) of the FE variants, the
  pipeline's full basis check (candidate reductions against the full FE model's damped
  frequencies at rest, mid-sweep and top): the size it chooses and the error of the
  nominal's size against the full model, which must stay within the tolerance.
Not part of the test suite.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import argparse  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from dataclasses import replace  # noqa: E402

import numpy as np  # noqa: E402
from perf_record import Row, add_record_flag, record  # noqa: E402

from wheeliso.design.settings import AnalysisSettings  # noqa: E402
from wheeliso.models.modal_basis import modal_convergence, mode_set  # noqa: E402
from wheeliso.papers.zhou_li_2012 import zhou_li_2012, zhou_li_2012_platform  # noqa: E402
from wheeliso.pipeline import (  # noqa: E402
    BASIS_CANDIDATES,
    basis_size,
    design_model,
    speed_grid,
)
from wheeliso.spec import Design  # noqa: E402
from wheeliso.study.evaluate import evaluate  # noqa: E402
from wheeliso.study.fe_basis import NominalBasis, nominal_basis  # noqa: E402

TARGET_REDUCED_PER_HOUR = 100_000
TARGET_FE_PER_HOUR = 300_000
TARGET_GROWTH = 1.0
GROWTH_MESHES = (4, 32)
ROUNDS = 3
SEED = 12


def _imbalance(d: Design, rng: np.random.Generator) -> Design:
    w = d.wheel
    f = rng.uniform(0.8, 1.2, 2)
    return replace(d, wheel=w.with_imbalance(static=f[0] * w.static_imbalance,
                                             dynamic=f[1] * w.dynamic_imbalance))


def reduced_designs(n: int, rng: np.random.Generator) -> list[Design]:
    d = replace(zhou_li_2012(), reference=None)
    s = d.support
    out = []
    for _ in range(n):
        k = tuple(float(v) for v in np.asarray(s.stiffness) * rng.uniform(0.8, 1.2, 6))
        out.append(_imbalance(replace(d, support=replace(s, stiffness=k)), rng))
    return out


def fe_designs(n: int, rng: np.random.Generator) -> tuple[Design, list[Design]]:
    d = replace(zhou_li_2012_platform(), reference=None)
    pd = d.platform
    assert pd is not None
    pf = pd.platform
    out = []
    for _ in range(n):
        m, f = pf.material, rng.uniform(0.95, 1.05)
        mat = replace(m, E=f * m.E, G=f * m.G)  # the same Poisson ratio
        p = replace(pf, thickness=pf.thickness + rng.uniform(-5e-5, 5e-5),
                    width=pf.width + rng.uniform(-2e-4, 2e-4), material=mat)
        out.append(_imbalance(replace(d, platform=replace(pd, platform=p)), rng))
    return d, out


def rate(label: str, designs: list[Design], target: float, **kw: object) -> float:
    t0 = time.process_time()
    rows = evaluate(designs, **kw)  # type: ignore[arg-type]
    cpu = time.process_time() - t0
    per_hour = 3600.0 * len(designs) / cpu
    failed = sum(r.error is not None for r in rows)
    verdict = "meets" if per_hour >= target else "MISSES"
    print(f"{label}: {len(designs)} designs in {cpu:.2f} s CPU = {1e3 * cpu / len(designs):.1f}"
          f" ms/design = {per_hour:,.0f} designs/hour/core (target {target:,.0f}: "
          f"{verdict}); {failed} error rows")
    return per_hour


def refined(d: Design, elements_per_segment: int) -> Design:
    pd = d.platform
    assert pd is not None
    return replace(d, platform=replace(pd, platform=replace(
        pd.platform, elements_per_segment=elements_per_segment)))


def _per_design(designs: list[Design], nb: NominalBasis) -> tuple[float, float, float]:
    """CPU seconds per design of ``evaluate``, of the modes stage and of the build
    (``design_model``: mesh, assembly, constraints, the mechanism check; one round)."""
    t0 = time.process_time()
    evaluate(designs, nominal=nb)
    batch = time.process_time() - t0
    modes = build = 0.0
    for d in designs:
        t0 = time.process_time()
        full = design_model(d)  # the build is not the modes stage
        build += time.process_time() - t0
        bigger = [c for c in BASIS_CANDIDATES if c > nb.n_modes]  # fe_basis's check size
        t0 = time.process_time()
        mode_set(full, min(bigger[0] if bigger else nb.n_modes + 8, full.n_dofs))
        modes += time.process_time() - t0
    return batch / len(designs), modes / len(designs), build / len(designs)


def growth(nominal: Design, designs: list[Design], settings: AnalysisSettings) -> float:
    """How much faster the batch's per-design cost grows than the modes stage's from the
    coarse to the fine mesh of :data:`GROWTH_MESHES` (module docstring)."""
    cases = []
    for e in GROWTH_MESHES:
        nb = nominal_basis(refined(nominal, e), settings)
        batch = [refined(d, e) for d in designs]
        evaluate(batch[:1], nominal=nb)  # warm
        cases.append((nb, batch))
    best = [[np.inf, np.inf, np.inf] for _ in cases]
    for _ in range(ROUNDS):  # interleaved: the coarse and fine meshes see the same load
        for b, (nb, batch) in zip(best, cases, strict=True):
            b[:] = np.minimum(b, _per_design(batch, nb))
    (ev0, ms0, bu0), (ev1, ms1, bu1) = best
    ratio = (ev1 / ev0) / (ms1 / ms0)
    lo, hi = GROWTH_MESHES
    print(f"growth {lo} -> {hi} elements per segment: evaluate {1e3 * ev0:.1f} -> "
          f"{1e3 * ev1:.1f} ms/design (x{ev1 / ev0:.2f}), modes {1e3 * ms0:.1f} -> "
          f"{1e3 * ms1:.1f} ms (x{ms1 / ms0:.2f}); ratio {ratio:.2f} (target <= "
          f"{TARGET_GROWTH:g}: {'meets' if ratio <= TARGET_GROWTH else 'MISSES'}); "
          f"the build (design_model) {1e3 * bu0:.1f} -> {1e3 * bu1:.1f} ms "
          f"(x{bu1 / bu0:.2f})")
    return ratio


def basis_sample(nominal: Design, designs: list[Design], settings: AnalysisSettings) -> None:
    nb = nominal_basis(nominal, settings)
    worst = 0.0
    sizes = []
    for d in designs:
        full = design_model(d)
        speeds = speed_grid(d, settings)
        n, _ = basis_size(d, full, speeds)
        sizes.append(n)
        check = np.array([0.0, speeds[speeds.size // 2], speeds[-1]])
        conv = modal_convergence(full, [nb.n_modes], check, n_compare=nb.n_compare)
        worst = max(worst, float(conv.max_error()[0]))
    tol = nominal.platform.modal_tolerance if nominal.platform else float("nan")
    print(f"basis check on {len(designs)} FE variants: nominal size {nb.n_modes}; sizes the "
          f"full check chooses: {sorted(set(sizes))}; error of the nominal size against the "
          f"full FE model: {worst:.2e} (tolerance {tol:g}: "
          f"{'within' if worst <= tol else 'EXCEEDED'})")


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--reduced", type=int, default=2000, metavar="N")
    p.add_argument("--fe", type=int, default=200, metavar="N")
    p.add_argument("--check", type=int, default=10, metavar="N")
    p.add_argument("--growth", type=int, default=10, metavar="N")
    add_record_flag(p)
    args = p.parse_args()
    rng = np.random.default_rng(SEED)
    settings = AnalysisSettings()
    evaluate(reduced_designs(2, rng))  # imports and caches warm
    reduced = rate("reduced", reduced_designs(args.reduced, rng), TARGET_REDUCED_PER_HOUR)
    nominal, designs = fe_designs(args.fe, rng)
    nb = nominal_basis(nominal, settings)  # once per study, not counted per design
    lean = rate("lean FE", designs, TARGET_FE_PER_HOUR, nominal=nb)
    basis_sample(nominal, designs[:args.check], settings)
    rows = [Row("reduced evaluate", round(reduced), "designs/h/core",
                TARGET_REDUCED_PER_HOUR, "higher"),
            Row("lean FE evaluate (4 el/segment)", round(lean), "designs/h/core",
                TARGET_FE_PER_HOUR, "higher")]
    if args.growth > 0:
        ratio = growth(nominal, designs[:args.growth], settings)
        lo, hi = GROWTH_MESHES
        rows.append(Row(f"lean FE evaluate's growth {lo} -> {hi} el/segment / the modes'",
                        round(ratio, 2), "x", TARGET_GROWTH, "lower"))
    if args.record:
        record("bench_evaluate", rows, sys.argv)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
