"""``summary.json`` is a typed record: read back, it is the object that wrote it, its
``to_json`` the file's text and its Markdown ``summary.md``; a file that is not one
wheeliso writes is refused in one line naming the key.

Source of every expected value: the file the CLI wrote (``builtin_run``, ``example_run``)
or the summary the same analysis gave (an independent write and read, compared whole).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from wheeliso import AnalysisSettings, analyze_design, zhou_li_2012
from wheeliso.errors import InputError
from wheeliso.io.designfile.config import load_design
from wheeliso.io.reports.control_summary import ControlSummary
from wheeliso.io.reports.record import SummaryError
from wheeliso.io.reports.summary import SUMMARY_FILE, Summary
from wheeliso.units import rpm

ROOT = Path(__file__).resolve().parents[2]


def _text(s: Summary) -> str:
    """``summary.json`` as :func:`wheeliso.io.reports.write.write_report` writes it."""
    return json.dumps(s.to_json(), indent=2, allow_nan=False) + "\n"


def _round_trip(s: Summary) -> None:
    back = Summary.from_json(json.loads(_text(s)))
    assert back == s
    assert _text(back) == _text(s)  # the same keys in the same order, the same digits
    assert back.markdown() == s.markdown()


def test_the_default_designs_summary_round_trips(paper_analysis):
    s = Summary.of(paper_analysis)
    assert s.reference is not None and s.platform is None  # the sections it has
    _round_trip(s)


def test_a_platform_designs_summary_round_trips():
    design, settings = load_design(ROOT / "examples" / "three_fold_platform.toml")
    s = Summary.of(analyze_design(design, AnalysisSettings(n_speeds=41)))
    assert s.platform is not None and s.platform.isolator["n_beams"] == 3
    _round_trip(s)


def test_the_modes_at_a_speed_round_trip():
    s = Summary.of(analyze_design(zhou_li_2012(), AnalysisSettings(n_speeds=31),
                                  speed=rpm(3000.0)))
    assert s.modes_at_speed is not None and s.modes_at_speed.speed_rpm == 3000.0
    _round_trip(s)


def test_the_active_control_section_round_trips(paper_control_study):
    c = ControlSummary.of(paper_control_study)
    assert ControlSummary.from_json(json.loads(json.dumps(c.to_json()))) == c


@pytest.mark.slow
def test_a_control_designs_summary_round_trips():
    """Active control, actuator limits, layer placement and the paper comparison."""
    design, settings = load_design(ROOT / "examples" / "zhou_li_2012_actuator_limits.toml")
    s = Summary.of(analyze_design(design, settings))
    assert None not in (s.active_control, s.actuator_limits, s.placement, s.platform)
    _round_trip(s)


@pytest.mark.parametrize("run", ["builtin_run", "example_run"])
def test_a_summary_the_cli_wrote_loads_as_the_object_that_wrote_it(run, request):
    out = request.getfixturevalue(run).out
    s = Summary.load(out / "summary.json")
    assert _text(s) == (out / "summary.json").read_text(encoding="utf-8")
    assert s.markdown() == (out / "summary.md").read_text(encoding="utf-8")
    assert s.provenance is not None and s.provenance.design_resolved


@pytest.fixture(scope="module")
def data(builtin_run) -> dict:
    return json.loads((builtin_run.out / "summary.json").read_text(encoding="utf-8"))


def _refused(data: object, match: str) -> None:
    with pytest.raises(SummaryError, match=match) as e:
        Summary.from_json(data)
    assert "\n" not in str(e.value) and len(str(e.value)) < 1000


def test_a_summary_that_is_not_an_object_is_refused():
    _refused([1, 2], r"^summary: expected an object, got a list$")


@pytest.mark.parametrize(("path", "value", "match"), [
    (("wheel", "mass_kg"), "heavy", r"^summary\.wheel\.mass_kg: expected a number, got a "
                                    r"string$"),
    (("wheel", "mass_kg"), float("nan"), r"^summary\.wheel\.mass_kg: nan is not a finite"),
    (("sweep_rpm", "n_speeds"), True, r"^summary\.sweep_rpm\.n_speeds: expected an integer, "
                                      r"got a boolean$"),
    (("sweep_rpm", "n_speeds"), 2.5, r"n_speeds: expected an integer, got a number$"),
    (("critical_speeds", "with_gyroscopic"), {"a": 1},
     r"with_gyroscopic: expected a list, got an object$"),
    (("verdict", "passes"), None, r"^summary\.verdict\.passes: expected a boolean, got null$"),
    (("design",), ["x"], r"^summary\.design: expected a string, got a list$"),
])
def test_a_value_of_the_wrong_kind_is_refused_naming_its_key(data, path, value, match):
    bad = json.loads(json.dumps(data))
    *head, last = path
    node = bad
    for k in head:
        node = node[k]
    node[last] = value
    _refused(bad, match)


def test_a_missing_or_unknown_key_is_refused(data):
    bad = dict(data)
    del bad["verdict"]
    _refused(bad, r"^summary: missing key 'verdict'$")
    _refused(dict(data, extra=1), r"^summary: unknown key 'extra'; allowed: wheeliso_version, ")
    long = dict(data, **{"k" * 10_000: 1})  # the key is cut, not echoed whole
    _refused(long, r"unknown key 'kkkk")


def test_a_resolved_design_nested_too_deep_is_refused(data):
    deep: object = 1
    for _ in range(200):
        deep = [deep]
    bad = json.loads(json.dumps(data))
    bad["provenance"]["design_resolved"]["x"] = deep
    _refused(bad, r"^summary\.provenance\.design_resolved\['x'\]\[0\].*nested deeper than 32")


def test_a_file_that_is_not_a_summary_is_refused_in_one_line(tmp_path, builtin_run):
    cases = {"not_json.json": "{\"design\": ", "nan.json": '{"design": NaN}',
             "list.json": "[]", "deep.json": "[" * 100_000 + "]" * 100_000}
    for name, text in cases.items():
        (tmp_path / name).write_text(text, encoding="utf-8")
        with pytest.raises(SummaryError) as e:
            Summary.load(tmp_path / name)
        assert "\n" not in str(e.value), name
    with pytest.raises(SummaryError, match=r"not JSON \(line 1, column 12"):
        Summary.load(tmp_path / "not_json.json")
    with pytest.raises(SummaryError, match=r"NaN is not a number JSON allows"):
        Summary.load(tmp_path / "nan.json")
    big = tmp_path / "big.json"
    with open(big, "wb") as f:  # sparse: its size is refused before a byte is read
        f.truncate(SUMMARY_FILE.max_bytes + 1)
    for path in (big, tmp_path, tmp_path / "missing.json"):
        with pytest.raises(InputError) as e:
            Summary.load(path)
        assert "\n" not in str(e.value) and "summary file" in str(e.value)
    if hasattr(os, "mkfifo"):  # a FIFO would block its reader: refused from its kind
        os.mkfifo(tmp_path / "fifo.json")
        with pytest.raises(InputError, match="FIFO"):
            Summary.load(tmp_path / "fifo.json")
