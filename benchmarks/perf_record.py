"""The benchmarks' measurements, kept for the README's Performance table.

A benchmark run with ``--record`` writes its rows to ``benchmarks/performance.json``
(one entry per benchmark, replaced whole); ``python docs/make_performance.py`` renders
the README's table from that file, and a test keeps the two equal. Each row is one
measure: what was measured, its value, its unit, the target and whether lower or higher
is better. The entry states the command, the date, the machine and its load average, so a
reader can tell a quiet machine's figures from a busy one's.

Usage in a benchmark::

    from perf_record import Row, add_record_flag, record
    add_record_flag(parser)
    ...
    if args.record:
        record("bench_reduced", [Row("Campbell / eig", 1.18, "x", 1.2)], sys.argv)
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

PERFORMANCE_JSON = Path(__file__).with_name("performance.json")


@dataclass(frozen=True)
class Row:
    """One measure: ``value`` in ``unit`` against ``target`` (None: no target)."""

    measure: str
    value: float
    unit: str
    target: float | None = None
    better: str = "lower"  # "lower" or "higher"

    def met(self) -> bool | None:
        if self.target is None:
            return None
        return self.value <= self.target if self.better == "lower" else self.value >= self.target


def best_cpu(fn: Callable[[], object], repeat: int = 3) -> float:
    """The smallest CPU time (``time.process_time``) of ``repeat`` calls of ``fn`` [s]."""
    best = float("inf")
    for _ in range(repeat):
        t = time.process_time()
        fn()
        best = min(best, time.process_time() - t)
    return best


def add_record_flag(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--record", action="store_true",
                        help="write this run's rows to benchmarks/performance.json")


def _machine() -> str:
    return (f"{os.cpu_count()} cores, {platform.machine()}, {platform.system()} "
            f"{platform.release()}, Python {platform.python_version()}")


def record(bench: str, rows: Sequence[Row], argv: Sequence[str], note: str = "") -> None:
    """Replace ``bench``'s entry in ``performance.json`` with ``rows``."""
    data = json.loads(PERFORMANCE_JSON.read_text()) if PERFORMANCE_JSON.exists() else {}
    benches = data.setdefault("benchmarks", {})
    load = os.getloadavg() if hasattr(os, "getloadavg") else (float("nan"),) * 3
    benches[bench] = {
        "command": "PYTHONPATH=src python benchmarks/" + " ".join(
            [Path(argv[0]).name, *argv[1:]]),
        "measured": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "machine": _machine(),
        "load_average_1min": round(load[0], 2),
        "note": note,
        "rows": [asdict(r) for r in rows],
    }
    data["benchmarks"] = dict(sorted(benches.items()))
    PERFORMANCE_JSON.write_text(json.dumps(data, indent=2) + "\n")
    print(f"recorded {len(rows)} rows of {bench} in {PERFORMANCE_JSON.name}")


_COMPILED: list[bool] = []


def as_a_user(env: dict[str, str]) -> dict[str, str]:
    """``env`` for a child process timed as a user runs it: with Python's bytecode cache.

    A machine that sets ``PYTHONDONTWRITEBYTECODE`` (this project's 2-core machine does,
    for every process) makes each fresh process compile all of wheeliso's modules again,
    about 450 of them and 0.7 s of CPU, which no installed copy does (pip writes the
    cache when it installs; an editable install writes it on the first import). So the
    variable is dropped from the child's environment and ``src/`` is compiled once, here,
    before the first timed run (into the ``__pycache__`` folders git ignores)."""
    if not _COMPILED:
        import compileall

        compileall.compile_dir(Path(__file__).resolve().parents[1] / "src", quiet=1)
        _COMPILED.append(True)
    return {k: v for k, v in env.items() if k != "PYTHONDONTWRITEBYTECODE"}
