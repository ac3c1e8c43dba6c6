"""Benchmark: writing the long control records of the actuator-limits example (issue 28 §3).

Run: ``PYTHONPATH=src python benchmarks/bench_report_write.py [--repeat 3]``.
Analyses examples/zhou_li_2012_actuator_limits.toml once (not timed), then, for each of its
long all-float records (every ``control_<case>.csv``: the time responses without and with
control), measures in this process the CPU time (minimum of ``--repeat``) of

- ``report``: :func:`wheeliso.io.reports.figure_data._write_columns`, the report's writer
  (one ``"%r,...\\n"`` row format per row);
- ``blocks``: ``repr`` of a block of 2048 rows (a list of lists), its separators replaced:
  checked to be the same bytes as ``report``;
- ``floor``: ``repr`` of every value alone, nothing joined or written: no text writer that
  keeps today's bytes (the shortest round-trip text of each double) can beat it;
- ``binary``: ``numpy.save`` of the same array (lossless, not text).

and prints each one's ratio to ``report``. One BLAS thread. Not a test.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import csv  # noqa: E402
import tempfile  # noqa: E402
from collections.abc import Sequence  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402
from perf_record import best_cpu as _cpu  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "zhou_li_2012_actuator_limits.toml"


def block_writer(path: Path, header: Sequence[str], columns: Sequence[Any]) -> None:
    """``repr`` of 2048 rows at a time; ``", "`` and ``"], ["`` never occur in a float's
    text, so two replacements make CSV rows of it."""
    data = np.column_stack([np.asarray(c, dtype=float) for c in columns])
    with path.open("w", encoding="utf-8", newline="") as fh:
        csv.writer(fh, lineterminator="\n").writerow(header)
        for i in range(0, data.shape[0], 2048):
            block = repr(data[i:i + 2048].tolist())
            fh.write(block[2:-2].replace("], [", "\n").replace(", ", ",") + "\n")


def floor(columns: Sequence[Any]) -> list[str]:
    """The text of every value, nothing else."""
    data = np.column_stack([np.asarray(c, dtype=float) for c in columns])
    return list(map(repr, data.ravel().tolist()))


def binary(path: Path, columns: Sequence[Any]) -> None:
    np.save(path, np.column_stack([np.asarray(c, dtype=float) for c in columns]))


def records() -> list[tuple[str, tuple[str, ...], tuple[Any, ...]]]:
    """``(file name, header, columns)`` of every control record, as the report writes them."""
    from wheeliso.io.designfile.config import load_design
    from wheeliso.io.reports import figure_data as fd
    from wheeliso.pipeline import analyze_design

    design, settings = load_design(EXAMPLE)
    analysis = analyze_design(design, settings)
    assert analysis.control is not None
    out = []
    for case, resp in analysis.control.responses.items():
        cols = {**{fd._in_col(n): v for n, v in resp.input.items()},
                **{f"{n}_{fd._signal_unit(n)}_open_loop": v for n, v in resp.open_loop.items()},
                **{f"{n}_{fd._signal_unit(n)}_closed_loop": v
                   for n, v in resp.closed_loop.items()}}
        out.append((f"control_{case}.csv", ("time_s", *cols), (resp.t, *cols.values())))
    return out


def _times(tmp: Path, name: str, header: Sequence[str], cols: Sequence[Any],
           repeat: int) -> dict[str, float]:
    """CPU seconds of each way of writing one record (module docstring)."""
    from wheeliso.io.reports.figure_data import _write_columns

    a, b, c = (tmp / f"{k}_{name}" for k in ("report", "blocks", "binary.npy"))
    t = {"report": _cpu(lambda: _write_columns(a, header, cols), repeat),
         "blocks": _cpu(lambda: block_writer(b, header, cols), repeat),
         "floor": _cpu(lambda: floor(cols), repeat),
         "binary": _cpu(lambda: binary(c, cols), repeat)}
    assert a.read_bytes() == b.read_bytes(), f"{name}: the texts differ"
    return t


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=3)
    args = p.parse_args()
    recs = records()
    total = dict.fromkeys(("report", "blocks", "floor", "binary"), 0.0)
    cells = 0
    with tempfile.TemporaryDirectory() as tmp:
        for name, header, cols in recs:
            t = _times(Path(tmp), name, header, cols, args.repeat)
            n = np.asarray(cols[0]).size
            cells += n * len(cols)
            for k in total:
                total[k] += t[k]
            print(f"{name:26s} {n:6d} x {len(cols):2d}: " + ", ".join(
                f"{k} {v:.3f} s" for k, v in t.items()))
    ref = total["report"]
    print(f"all {len(recs)} records, {cells} values, CPU: " + ", ".join(
        f"{k} {v:.2f} s ({ref / v:.2f}x)" for k, v in total.items()))
    print(f"report {1e6 * ref / cells:.2f} us a value, floor {1e6 * total['floor'] / cells:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
