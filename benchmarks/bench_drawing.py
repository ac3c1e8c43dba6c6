"""Benchmark: what drawing the figures costs, per example design (issue 11, section 3).

Run: ``PYTHONPATH=src python benchmarks/bench_drawing.py [--skip-above SECONDS]``.
For each design file ``examples/*.toml`` (not the study files ``study_*.toml``) it runs
``wheeliso analyze`` twice in a fresh process, with the default figures (PNG) and with
``--no-figures``, and prints the CPU time of each run
(user + system of the child process, ``resource.getrusage(RUSAGE_CHILDREN)``, so a busy
machine changes the wall time but hardly the CPU time) and their ratio. An example whose
run without figures takes longer than ``--skip-above`` (default 120 s) CPU is skipped.
``--repeat N`` runs each pair N times and keeps the smallest CPU time of each (on a
shared machine the load inflates CPU time too, by cache and core sharing; the minimum is
the steadiest estimate). ``--only STEM ...`` runs only those examples. ``--per-figure``
also prints, for each example, the CPU of each figure's build, PNG and SVG
(``benchmarks/figure_times.py``, one more run in a fresh process). ``--floor`` also
prints the floor under the ratio: the CPU of importing matplotlib and of drawing each
figure's axes with nothing on them (``benchmarks/drawing_floor.py``, the smallest of
``--repeat`` more runs), and the smallest ratio it allows, (no figures + floor) / no
figures.
Target: ratio <= 2 (drawing every figure costs no more CPU than computing the results).
``--wall`` also prints what a user waits for: the wall time of the run with figures (the
figures drawn by ``wheeliso analyze``'s default workers), of the same with
``--figure-workers 1`` (drawn in turn) and without figures, the smallest of ``--repeat``
each, against issue 28's target: an example whose run without figures takes under
2 s wall completes with its figures in at most 3 s wall. Wall times need a quiet machine;
they are measured only for examples under ``WALL_CPU_BELOW`` CPU seconds without figures.
``--record`` (implies ``--wall``) writes one row per such example, "<stem>: wall with
figures" [s] against 3 s, and one per control example, "<stem>: CPU with figures" [s]
against issue 28's ``CPU_TARGETS``, to ``benchmarks/performance.json``
(:mod:`perf_record`).
One BLAS thread. Not part of the test suite.
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from perf_record import Row, add_record_flag, as_a_user, record

ROOT = Path(__file__).resolve().parents[1]
TARGET_RATIO = 2.0
#: Issue 28: a run under WALL_QUICK s without figures takes at most WALL_TARGET s with them.
WALL_QUICK, WALL_TARGET = 2.0, 3.0
#: Issue 28, section 3: the control examples' CPU with figures [s].
CPU_TARGETS = {"zhou_li_2012_control_laws": 8.0, "zhou_li_2012_actuator_limits": 8.0,
               "zhou_li_2012_intelligent": 6.0}
#: Wall times are measured only for examples under this many CPU seconds without figures
#: (a run that takes longer on CPU cannot compute in under WALL_QUICK s wall on 2 cores).
WALL_CPU_BELOW = 2.0 * WALL_QUICK
WALLS: dict[str, float] = {}


def cpu_seconds(args: list[str]) -> float:
    """CPU time [s] of ``python -m wheeliso <args>`` in a child process (its wall time
    in ``WALLS``, keyed by the output folder)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    env = as_a_user(dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1",
                         PYTHONPATH=str(ROOT / "src")))
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "wheeliso", *args], check=True, env=env,
                   stdout=subprocess.DEVNULL)
    WALLS[args[args.index("--out") + 1]] = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def _walls(cfg: Path, repeat: int) -> dict[str, float]:
    """Print the wall times of ``cfg`` with figures (default workers, one worker) and
    without, against the wall target; return them (``default``, ``one``, ``none``)."""
    best = {"default": float("inf"), "one": float("inf"), "none": float("inf")}
    extra = {"default": [], "one": ["--figure-workers", "1"], "none": ["--no-figures"]}
    for _ in range(max(1, repeat)):
        for key, more in extra.items():
            with tempfile.TemporaryDirectory() as tmp:
                cpu_seconds(["analyze", str(cfg), "--out", f"{tmp}/w", "--quiet", *more])
                best[key] = min(best[key], WALLS[f"{tmp}/w"])
    quick = best["none"] < WALL_QUICK
    ok = not quick or best["default"] <= WALL_TARGET
    note = (f"target <= {WALL_TARGET:g} s: {'ok' if ok else 'ABOVE TARGET'}" if quick
            else f"computes in >= {WALL_QUICK:g} s: no wall target")
    print(f"    wall: figures {best['default']:.1f} s, figures drawn in turn "
          f"{best['one']:.1f} s, no figures {best['none']:.1f} s ({note})")
    return best


def _script(name: str, cfg: Path) -> list[str]:
    """The lines ``benchmarks/<name> cfg`` prints, run in a fresh process."""
    env = as_a_user(dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1",
                         PYTHONPATH=str(ROOT / "src")))
    out = subprocess.run([sys.executable, str(ROOT / "benchmarks" / name), str(cfg)],
                         check=True, env=env, capture_output=True, text=True)
    return out.stdout.splitlines()


def _per_figure(cfg: Path) -> None:
    """Each figure's build, PNG and SVG CPU for ``cfg``, indented under its ratio."""
    for line in _script("figure_times.py", cfg):
        print(f"    {line}")


def _floor(cfg: Path, bare: float, repeat: int) -> float:
    """Print the floor of drawing ``cfg``'s figures (the run of ``repeat`` with the
    smallest floor, as ``bare`` is the smallest of its runs); return the smallest ratio
    it allows."""
    def floor_of(lines: list[str]) -> float:  # "... floor 1.517 s CPU", the last line
        return float(lines[-1].split("floor ")[1].split(" s")[0])

    lines = min((_script("drawing_floor.py", cfg) for _ in range(max(1, repeat))),
                key=floor_of)
    floor = floor_of(lines)
    for line in lines:
        print(f"    {line}")
    print(f"    smallest ratio the floor allows: ({bare:.1f} + {floor:.1f}) / {bare:.1f}"
          f" = {(bare + floor) / bare:.2f}")
    return (bare + floor) / bare


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--skip-above", type=float, default=120.0, metavar="SECONDS")
    p.add_argument("--repeat", type=int, default=1, metavar="N")
    p.add_argument("--only", nargs="+", metavar="STEM")
    p.add_argument("--per-figure", action="store_true")
    p.add_argument("--floor", action="store_true")
    p.add_argument("--wall", action="store_true")
    add_record_flag(p)
    args = p.parse_args()
    rows: list[Row] = []
    print(f"{'example':34s} {'figures [s]':>12s} {'no figures [s]':>15s} {'ratio':>6s}")
    worst = 0.0
    for cfg in sorted((ROOT / "examples").glob("*.toml")):
        if cfg.name.startswith("study_"):  # study files (wheeliso study), not designs
            continue
        if args.only and cfg.stem not in args.only:
            continue
        bare = full = float("inf")
        for _ in range(max(1, args.repeat)):
            with tempfile.TemporaryDirectory() as tmp:
                bare = min(bare, cpu_seconds(["analyze", str(cfg), "--out", f"{tmp}/a",
                                              "--quiet", "--no-figures"]))
                if bare > args.skip_above:
                    break
                full = min(full, cpu_seconds(["analyze", str(cfg), "--out", f"{tmp}/b",
                                              "--quiet"]))
        if bare > args.skip_above:
            print(f"{cfg.stem:34s} {'skipped':>12s} {bare:15.1f}      -")
            continue
        worst = max(worst, full / bare)
        print(f"{cfg.stem:34s} {full:12.1f} {bare:15.1f} {full / bare:6.2f}", flush=True)
        if args.per_figure:
            _per_figure(cfg)
        if args.floor:
            _floor(cfg, bare, args.repeat)
        if cfg.stem in CPU_TARGETS:
            rows.append(Row(f"{cfg.stem}: CPU with figures", round(full, 1), "s",
                            CPU_TARGETS[cfg.stem]))
        if (args.wall or args.record) and bare < WALL_CPU_BELOW:
            walls = _walls(cfg, args.repeat)
            if walls["none"] < WALL_QUICK:
                rows.append(Row(f"{cfg.stem}: wall with figures", round(walls["default"], 2),
                                "s", WALL_TARGET))
    print(f"largest ratio {worst:.2f} (target <= {TARGET_RATIO:g})")
    if args.record:
        quick = sum(r.measure.endswith("wall with figures") for r in rows)
        record("bench_drawing", rows, sys.argv,
               note=f"wall rows: the {quick} examples computing in under {WALL_QUICK:g} s "
                    "wall without figures")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
