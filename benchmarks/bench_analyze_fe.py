"""Benchmark: the whole ``wheeliso analyze`` of the platform example on a fine mesh
(issue 10, "Speed and memory": under 30 s wall at 64 elements per segment, figures
included, peak memory under 1 GiB; since the design file's cap became 32 elements per
segment, an accuracy bound (docs/fe.md, "Where the mesh limits come from"), measured at
its finest accepted mesh, 32).

Run: ``PYTHONPATH=src python benchmarks/bench_analyze_fe.py [--elements 16 32]
[--threads 1]``. For each mesh it writes ``examples/zhou_li_2012_platform.toml`` with
``elements_per_segment`` replaced into a temporary folder, runs ``python -m wheeliso
analyze`` on it in a fresh child process with the default figures and with
``--no-figures``, and prints the wall time, the CPU time (user + system of the child) and
the child's peak resident memory (``ru_maxrss`` of ``RUSAGE_CHILDREN``; one child at a
time, so the peak is that run's, or an earlier larger one's: the meshes run smallest
first). ``--threads`` sets ``OMP_NUM_THREADS``/``OPENBLAS_NUM_THREADS`` of the child
(default 1; ``0``: leave the environment as it is). Not a test: timings depend on the
machine and its load.
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "zhou_li_2012_platform.toml"
TARGET_WALL_S = 30.0
TARGET_RSS_MIB = 1024.0


def design_file(folder: Path, elements: int) -> Path:
    """The platform example with ``elements_per_segment = elements``."""
    text, n = re.subn(r"(?m)^elements_per_segment = \d+",
                      f"elements_per_segment = {elements}", EXAMPLE.read_text("utf-8"))
    if n != 1:
        raise SystemExit(f"{EXAMPLE}: no single 'elements_per_segment' line to replace")
    path = folder / f"platform_{elements}.toml"
    path.write_text(text, encoding="utf-8")
    return path


def run(args: list[str], threads: int) -> tuple[float, float, float]:
    """Wall [s], CPU [s] and peak RSS so far [MiB] of ``python -m wheeliso <args>``."""
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    if threads > 0:
        env.update(OMP_NUM_THREADS=str(threads), OPENBLAS_NUM_THREADS=str(threads))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "wheeliso", *args], check=True, env=env,
                   stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, after.ru_maxrss / 1024.0


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--elements", type=int, nargs="+", default=[4, 16, 32])
    p.add_argument("--threads", type=int, default=1)
    args = p.parse_args()
    print(f"{'elements/segment':>16s} {'figures':>8s} {'wall [s]':>9s} {'CPU [s]':>8s} "
          f"{'peak RSS [MiB]':>15s}")
    with tempfile.TemporaryDirectory() as tmp:
        for eps in sorted(args.elements):
            cfg = design_file(Path(tmp), eps)
            for label, extra in (("none", ["--no-figures"]), ("png", [])):
                wall, cpu, rss = run(["analyze", str(cfg), "--out", f"{tmp}/out_{eps}",
                                      "--quiet", "--force", *extra], args.threads)
                print(f"{eps:16d} {label:>8s} {wall:9.1f} {cpu:8.1f} {rss:15.0f}", flush=True)
    print(f"targets at the finest accepted mesh (32 elements per segment), figures "
          f"included: wall < {TARGET_WALL_S:g} s, "
          f"peak RSS < {TARGET_RSS_MIB:g} MiB")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
