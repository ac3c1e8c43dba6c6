"""Benchmark: four control laws over 500 speeds with margins (issue 13, "Speed").

Run: ``PYTHONPATH=src python benchmarks/bench_control_laws.py [--speeds 500] [--limit 30]
[--no-anti-windup]``.
Builds the paper's intelligent platform (examples/zhou_li_2012_control_laws.toml: 4
elements per segment, the study's Ritz basis of 24 modes + 9 static shapes), runs the
active-control study once (not timed), then times
:func:`wheeliso.control.study.compare.compare_laws` for velocity feedback, PPF, LQG and H2
(H2 skipped without slycot) over ``--speeds`` speeds from 0 to 4000 rpm: the design of
each law, its closed-loop eigenvalues and steady imbalance response at every speed, the
per-loop margins and the disk margins at two speeds; then, for each law, the clipped
run-up of ``control.limits`` (:func:`wheeliso.control.limits.clipped.clipped_run_up`: the
study's default ramp over 0.9 to 1.1 x the design speed in ``clipped_duration_s``, the
actuators clipped at ``--limit``, by default 30 V: below every law's peak demand in the
run, so the clipping engages, which the script prints law by law; the design's own
125 V limit is never reached; with anti-windup unless ``--no-anti-windup``). Prints the
wall and CPU time of each part; the target is on the CPU time of both together (a shared
machine stretches the wall time, hardly the CPU). Target: under 30 s. One BLAS thread
(set before numpy loads: with several threads on a shared machine OpenBLAS thrashes,
15x slower on 132 x 132 eigenproblems). ``--record`` writes the CPU rows to
benchmarks/performance.json (benchmarks/perf_record.py). Not a test.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from perf_record import Row, add_record_flag, record  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "zhou_li_2012_control_laws.toml"
TARGET_S = 30.0
#: Default clipping limit [V]: below every law's peak demand in the run-up (52-88 V).
LIMIT_V = 30.0


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--speeds", type=int, default=500)
    p.add_argument("--limit", type=float, default=LIMIT_V, metavar="VOLTS",
                   help=f"clip the run-ups here (default {LIMIT_V:g} V: below every law's "
                   "demand, so the clipping engages; 0: the design's voltage_limit_V)")
    p.add_argument("--no-anti-windup", action="store_true",
                   help="drive the laws' own states with the commanded voltage")
    add_record_flag(p)
    args = p.parse_args()

    from wheeliso.control.study.compare import compare_laws
    from wheeliso.control.study.run import active_control_study
    from wheeliso.io.designfile.config import load_design
    from wheeliso.pipeline import design_model
    from wheeliso.units import rpm

    design, _ = load_design(EXAMPLE)
    assert design.control is not None
    bare = design_model(design)
    result = active_control_study(bare, design.wheel, design.control)
    speeds = rpm(np.linspace(0.0, 4000.0, args.speeds))
    wall, cpu = time.perf_counter(), time.process_time()
    cmp = compare_laws(result, design.control.compare, speeds, design.wheel)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    print(f"{len(cmp.laws)} laws ({', '.join(r.name for r in cmp.laws)}) over "
          f"{speeds.size} speeds on {result.modal_system.n_dofs} Ritz dofs: "
          f"{wall:.1f} s wall, {cpu:.1f} s CPU (target {TARGET_S:g} s)")
    for r in cmp.laws:
        print(f"  {r.name:9s} stable={r.stable_over_speed_range} "
              f"min zeta={r.min_damping_ratio:.2g} peak Fx_out={r.peak_Fx_out_N:.3g} N")
    for name, why in cmp.skipped:
        print(f"  {name}: {why}")
    clipped_cpu = clipped_runs(design, result, [r.law for r in cmp.laws],
                               [r.name for r in cmp.laws], args.limit or None,
                               not args.no_anti_windup)
    total = cpu + clipped_cpu
    print(f"comparison + clipped run-ups: {total:.1f} s CPU (target {TARGET_S:g} s)")
    if args.record:
        record("bench_control_laws", [
            Row(f"{len(cmp.laws)} laws over {speeds.size} speeds with margins, CPU", round(cpu, 2),
                "s"),
            Row(f"clipped run-ups of the {len(cmp.laws)} laws, CPU", round(clipped_cpu, 2), "s"),
            Row("comparison + clipped run-ups, CPU", round(total, 2), "s", TARGET_S)], sys.argv)
    return 0 if total < TARGET_S else 1  # CPU: a busy machine stretches the wall time


def clipped_runs(design: object, result: object, laws: list[object], names: list[str],
                 limit: float | None, anti_windup: bool) -> float:
    """CPU seconds of the clipped run-up of every law (a law whose clipped run fails,
    e.g. chatters past the solver bound, is reported with its message)."""
    from wheeliso.analysis.run_up import run_up_disturbances
    from wheeliso.control.limits.clipped import clipped_run_up
    from wheeliso.disturbance.speed_profile import SpeedProfile
    from wheeliso.errors import InputError

    s = result.settings  # type: ignore[attr-defined]
    lo, hi = s.clipped_speeds or (0.9 * result.speed, 1.1 * result.speed)  # type: ignore[attr-defined]
    profile = SpeedProfile.ramp(lo, hi, s.clipped_duration)
    dists = run_up_disturbances(design.disturbances)  # type: ignore[attr-defined]
    limit = s.actuator_limit if limit is None else limit
    print(f"clipped run-ups at {limit:.3g} V, anti-windup {'on' if anti_windup else 'off'}:")
    total = 0.0
    for name, law in zip(names, laws, strict=True):
        cpu = time.process_time()
        try:
            sim = clipped_run_up(result.modal_system, result.modal_loops, law,  # type: ignore[attr-defined]
                                 design.wheel, dists, profile, limit,  # type: ignore[attr-defined]
                                 anti_windup=anti_windup)
            demand = float(np.max(np.abs(sim.va_linear)))
            peak = float(np.max(np.abs(sim.va_commanded)))
            state = "ENGAGED" if demand > limit else "not reached"
            what = (f"{sim.times.size} samples, {sim.evaluations} evaluations; peak demand "
                    f"{demand:.3g} V (linear run) vs limit {limit:.3g} V: {state}, "
                    f"saturated {100 * sim.saturated_fraction:.0f} % of the time, peak "
                    f"command {peak:.3g} V; peak Fx_out {sim.peak('Fx_out', clipped=False):.4g}"
                    f" -> {sim.peak('Fx_out'):.4g} N")
        except (InputError, RuntimeError) as exc:
            what = f"failed: {exc}"
        cpu = time.process_time() - cpu
        total += cpu
        print(f"  clipped run-up {name:9s} {cpu:6.1f} s CPU ({what})", flush=True)
    return total


if __name__ == "__main__":
    raise SystemExit(main())
