"""Every long example of README.md states its run time on the 2-core reference machine,
within a factor of 2 of the benchmark's measurement (issue 23, section 3).

The examples are those ``benchmarks/bench_examples.py`` runs (its ``readme_examples``,
read here from the same file so both agree on what an example is): every
``wheeliso analyze`` / ``wheeliso study`` command of a shell block on the built-in design
or a file under ``examples/`` (not the ``--scheduler`` one: it needs a Dask cluster), and
every ```python block marked ``<!-- test: slow -->``. A command states its time in its
trailing comment, a python block in its first line, as ``about N s on 2 cores`` (or
``min``). The measurements are ``benchmarks/example_times.json``, written by the
benchmark (it does the timing, this test only reads): regenerate it with the command it
records. Wall times on a shared machine vary by tens of per cent, hence the factor 2.
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TIMES = ROOT / "benchmarks" / "example_times.json"


def _bench():
    spec = importlib.util.spec_from_file_location("bench_examples",
                                                  ROOT / "benchmarks" / "bench_examples.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod  # its dataclass looks its module up there
    spec.loader.exec_module(mod)
    return mod


BENCH = _bench()
EXAMPLES = BENCH.readme_examples()
DATA = json.loads(TIMES.read_text(encoding="utf-8"))


def test_the_times_file_says_where_when_and_how_it_was_measured():
    assert DATA["machine"].startswith("2 cores")
    assert DATA["command"] == BENCH.COMMAND and DATA["date"].endswith("UTC")
    assert "load" in DATA["note"]  # how busy the machine was
    assert set(DATA["examples"]) == {e.key for e in EXAMPLES}, "rerun the benchmark"


def test_the_readme_holds_the_long_examples():
    kinds = [e.kind for e in EXAMPLES]
    assert kinds.count("cli") >= 12 and kinds.count("python") >= 1
    assert "wheeliso analyze" in {e.key for e in EXAMPLES}  # the quick start's


@pytest.mark.parametrize("example", EXAMPLES, ids=[e.key for e in EXAMPLES])
def test_each_example_states_its_time_within_a_factor_2_of_the_measurement(example):
    assert example.stated_s is not None, (
        f"README.md:{example.line}: state the run time, 'about N s on 2 cores'")
    measured = DATA["examples"][example.key]
    assert measured["exit_status"] == 0
    ratio = example.stated_s / measured["wall_s"]
    assert 0.5 <= ratio <= 2.0, (
        f"README.md:{example.line} states {example.stated_s:g} s, measured "
        f"{measured['wall_s']:g} s")


def test_the_rules_on_a_page_written_for_this_test(tmp_path):
    page = tmp_path / "README.md"
    page.write_text("\n".join([
        "# Top", "```bash",
        "python -m pip install . && wheeliso analyze   # about 7 s on 2 cores",
        "wheeliso analyze my_wheel.toml --out mine   # the user's file: not run",
        "wheeliso study examples/s.toml --scheduler tcp://head:8786",
        "wheeliso export examples/a.toml --mat a.mat",
        "wheeliso analyze examples/a.toml --speed 681   # at 681 rpm; about 2 min on 2 cores",
        "```", "## Long one", "<!-- test: slow -->", "```python",
        "# about 1.5 min on 2 cores", "print(1)", "```", "```python", "print(2)", "```",
    ]) + "\n", encoding="utf-8")
    quick, speed, snippet = BENCH.readme_examples(page)
    assert (quick.key, quick.text, quick.stated_s, quick.line) == (
        "wheeliso analyze", "analyze", 7.0, 3)
    assert speed.key == "wheeliso analyze examples/a.toml --speed 681"
    assert speed.stated_s == 120.0
    assert (snippet.key, snippet.kind, snippet.stated_s) == ("python: Long one #1",
                                                             "python", 90.0)
    assert BENCH.stated_seconds("about 40 s on 4 cores") is None
