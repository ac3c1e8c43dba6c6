"""Benchmark: an example beside a busy core, with BLAS's default threads and with
wheeliso's policy of one BLAS thread (issue 28, section 5).

Run: ``PYTHONPATH=src python benchmarks/bench_threads.py [DESIGN.toml] [--repeat N]
[--busy K] [--figures]``.
Starts ``--busy`` (default 1) CPU-burning subprocesses (a pure-Python loop each, so one
core is taken the way another job takes it), then runs ``wheeliso analyze DESIGN.toml``
(default examples/zhou_li_2012_platform.toml, with ``--no-figures`` unless ``--figures``)
in a fresh process, ``--repeat`` times (default 3) for each setting, alternating:

- **default**: ``WHEELISO_BLAS_THREADS=auto``, BLAS's own choice (one thread per core);
- **policy**: what a user who sets nothing gets, one BLAS thread (wheeliso/cli/threads.py).

``OPENBLAS_NUM_THREADS``, ``OMP_NUM_THREADS`` and ``MKL_NUM_THREADS`` are removed from
the children's environment. Prints the wall and CPU time (user + system of the child) of
each run, the smallest of each setting and the ratio default / policy. Not a test.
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
DEFAULT = ROOT / "examples" / "zhou_li_2012_platform.toml"
_BURN = "while True:\n    pass\n"


def _env(policy: bool) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS",
                        "WHEELISO_BLAS_THREADS")}
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src"), env.get("PYTHONPATH", "")])
    env["MPLBACKEND"] = "Agg"
    if not policy:
        env["WHEELISO_BLAS_THREADS"] = "auto"
    return as_a_user(env)


def _run(design: Path, policy: bool, figures: bool) -> tuple[float, float]:
    """Wall and CPU time [s] of one ``wheeliso analyze`` in a fresh process."""
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "wheeliso", "analyze", str(design), "--out",
               str(Path(tmp) / "out"), "--quiet"] + ([] if figures else ["--no-figures"])
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        done = subprocess.run(cmd, env=_env(policy), capture_output=True, text=True,
                              check=False)
        wall = time.perf_counter() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode not in (0, 1):  # 1: a criterion failed, the run itself is fine
        raise SystemExit(f"wheeliso analyze exited {done.returncode}: {done.stderr[-400:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("design", nargs="?", type=Path, default=DEFAULT)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--busy", type=int, default=1, help="CPU-burning processes beside it")
    p.add_argument("--figures", action="store_true", help="draw the figures too")
    add_record_flag(p)
    args = p.parse_args()
    burners = [subprocess.Popen([sys.executable, "-c", _BURN]) for _ in range(args.busy)]
    best: dict[str, tuple[float, float]] = {}
    try:
        time.sleep(0.5)
        print(f"{args.design.name}, {'with' if args.figures else 'without'} figures, "
              f"{args.busy} busy process(es) beside it, {os.cpu_count()} cores, "
              f"load average {os.getloadavg()[0]:.1f}")
        for k in range(args.repeat):
            for name, policy in (("default", False), ("policy", True)):
                wall, cpu = _run(args.design, policy, args.figures)
                print(f"  run {k + 1} {name:8s} wall {wall:6.2f} s  cpu {cpu:6.2f} s")
                w0, c0 = best.get(name, (wall, cpu))
                best[name] = (min(w0, wall), min(c0, cpu))
    finally:
        for b in burners:
            b.kill()
            b.wait()
    (wd, cd), (wp, cp) = best["default"], best["policy"]
    print(f"smallest: default threads wall {wd:.2f} s cpu {cd:.2f} s; one BLAS thread "
          f"wall {wp:.2f} s cpu {cp:.2f} s")
    print(f"ratio default / one thread: wall {wd / wp:.2f}, cpu {cd / cp:.2f}")
    if args.record:
        what = f"{args.design.stem}, {'with' if args.figures else 'no'} figures"
        record("bench_threads", [
            Row(f"{what}, {args.busy} busy core(s): wall, one BLAS thread", wp, "s"),
            Row(f"{what}: wall, default threads / one thread", wd / wp, "x", 1.0, "higher"),
        ], sys.argv)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
