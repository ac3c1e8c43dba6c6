"""The README's Performance table is what docs/make_performance.py renders from
benchmarks/performance.json, and every row there comes from a benchmark that records it:
a number typed into the README by hand, or a benchmark renamed without re-recording,
fails here."""

from __future__ import annotations

import importlib.util
import json
import math
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "benchmarks" / "performance.json"


def _generator():
    spec = importlib.util.spec_from_file_location("make_performance",
                                                  ROOT / "docs" / "make_performance.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_readme_table_is_up_to_date():
    page = (ROOT / "README.md").read_text(encoding="utf-8")
    # regenerate with: python docs/make_performance.py
    assert page == _generator().text(page)


def test_every_recorded_benchmark_exists_and_records():
    data = json.loads(DATA.read_text(encoding="utf-8"))
    assert data["benchmarks"], "no benchmark recorded"
    for name, entry in data["benchmarks"].items():
        src = (ROOT / "benchmarks" / f"{name}.py").read_text(encoding="utf-8")
        assert "add_record_flag" in src and f'record("{name}"' in src, name
        assert entry["command"].startswith(f"PYTHONPATH=src python benchmarks/{name}.py"), name
        for row in entry["rows"]:
            assert math.isfinite(row["value"]) and row["unit"], (name, row)
            assert row["better"] in ("lower", "higher"), (name, row)


def test_a_missed_target_shows_as_missed():
    mod = _generator()
    data = {"benchmarks": {"bench_x": {
        "command": "PYTHONPATH=src python benchmarks/bench_x.py", "measured": "d",
        "machine": "m", "load_average_1min": 0.5, "note": "",
        "rows": [{"measure": "a", "value": 1.3, "unit": "x", "target": 1.2, "better": "lower"},
                 {"measure": "b", "value": 3.0e5, "unit": "designs/h", "target": 1e5,
                  "better": "higher"}]}}}
    text = mod.block(data)
    assert "| `bench_x` | a | 1.30x | <= 1.20x | **no** |" in text
    assert "| `bench_x` | b | 300,000 designs/h | >= 100,000 designs/h | yes |" in text
