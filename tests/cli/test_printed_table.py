"""The table ``wheeliso analyze`` prints, with and without ``--quiet``.

The printed numbers must be summary.json's to the printed precision, and both must be
the closed forms of the built-in design (Zhou & Li 2012 Table 1 wheel on the section
3.3.1 support): axial sqrt(kz / m), axial rotation sqrt(kg / Iz), the radial (x, beta)
pair from m It w^4 - (m (ka + kx h1^2) + It kx) w^2 + kx ka = 0, and the forward-whirl
critical speed from (kx - m W^2)(ka + kx h1^2 - (It - Ip) W^2) - kx^2 h1^2 = 0. The
support damping (Cs = 1e-4 s Ks) shifts the damped frequencies by a relative
zeta^2 / 2 < 1e-5 (zeta = 1e-4 w / 2 < 5e-3), below the printed precision. Other lines
(progress, logging, a manifest) may come and go: only the table's own lines are checked.
"""

from __future__ import annotations

import contextlib
import io
import json
import re
import textwrap

import numpy as np
import pytest

from wheeliso import zhou_li_2012
from wheeliso.analysis.modal import mode_type_name
from wheeliso.cli import main


def _run(out, *extra: str) -> tuple[str, dict]:  # type: ignore[no-untyped-def]
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        assert main(["analyze", "--out", str(out), *extra]) == 0
    return stdout.getvalue(), json.loads((out / "summary.json").read_text())


@pytest.fixture(scope="module")
def loud(tmp_path_factory):
    return _run(tmp_path_factory.mktemp("loud") / "out")


@pytest.fixture(scope="module")
def quiet(builtin_run):
    # the same `analyze --out <out> --quiet` as _run's, run once for the files that only
    # read it (tests/conftest.py)
    return builtin_run.stdout, json.loads((builtin_run.out / "summary.json").read_text())


def _closed_forms() -> tuple[list[tuple[float, str]], float, list[float]]:
    """At-rest frequencies [Hz] with types, forward critical speed and the two
    no-gyroscope critical speeds [rpm] of the built-in design."""
    d = zhou_li_2012()
    kx, _, kz, ka, _, kg = d.support.stiffness
    h1, m = d.support.h1, d.wheel.mass
    it, _, iz = d.wheel.inertia
    ip = d.wheel.spin_inertia
    b = m * (ka + kx * h1**2) + it * kx
    disc = np.sqrt(b**2 - 4 * m * it * kx * ka)
    radial = np.sqrt(np.array([b - disc, b + disc]) / (2 * m * it))
    hz = 1 / (2 * np.pi)
    modes = sorted([(radial[0] * hz, "radial")] * 2 + [(radial[1] * hz, "radial")] * 2
                   + [(np.sqrt(kz / m) * hz, "axial_translation"),
                      (np.sqrt(kg / iz) * hz, "axial_rotation")])
    roots = np.roots([m * (it - ip), -(m * (ka + kx * h1**2) + kx * (it - ip)), kx * ka])
    forward = np.sqrt(roots[(roots.real > 0) & (np.abs(roots.imag) < 1e-9)].real)
    assert forward.size == 1  # Ip > It: one forward crossing (paper section 3.3.2)
    rpm = 60 * hz
    return modes, float(forward[0] * rpm), list(radial * rpm)


def _line(text: str, prefix: str) -> str:
    lines = [ln for ln in text.splitlines() if ln.startswith(prefix)]
    assert len(lines) == 1, (prefix, text)
    return lines[0][len(prefix):]


def test_printed_frequencies_are_summary_json_and_closed_form(loud):
    text, summary = loud
    printed = re.findall(r"(\d+\.\d\d) \(([^)]+)\)",
                         _line(text, "natural frequencies at rest [Hz, damped]: "))
    stored = summary["natural_frequencies_at_rest"][:7]
    # the mode types in the plain words of summary.md, not the internal names
    assert [t for _, t in printed] == [mode_type_name(m["mode_type"]) for m in stored]
    for (value, _), m in zip(printed, stored, strict=True):
        assert float(value) == pytest.approx(m["frequency_hz"], abs=0.005 + 1e-12)
    modes, _, _ = _closed_forms()
    assert [t for _, t in printed] == [mode_type_name(t) for _, t in modes]
    assert "axial rotation" in {t for _, t in printed}  # not "axial_rotation"
    for (value, _), (f, _) in zip(printed, modes, strict=True):
        assert abs(float(value) - f) <= 0.005 + 1e-5 * f  # rounding + damping shift


def test_printed_critical_speeds_are_summary_json_and_closed_form(loud):
    text, summary = loud
    _, forward, plain = _closed_forms()
    for prefix, key, expected in (
        ("critical speeds, excited by the imbalance [rpm]: ", "with_gyroscopic", [forward]),
        ("critical speeds without gyroscopic term, excited by the imbalance [rpm]: ",
         "without_gyroscopic", plain),
    ):
        line = _line(text, prefix)
        speeds, _, rest = line.partition(";")
        printed = [float(v) for v in re.findall(r"\d+\.\d", speeds)]
        every = summary["critical_speeds"][key]
        stored = [c["speed_rpm"] for c in every if c["excited_by_imbalance"]]
        # the crossings not excited are counted, not hidden
        others = len(every) - len(stored)
        assert others > 0 and rest.startswith(f" {others} more crossings, not excited")
        assert len(printed) == len(stored) == len(expected), prefix
        # printed with one decimal; the damped model moves the roots by < 0.01 rpm
        np.testing.assert_allclose(printed, stored, rtol=0, atol=0.05 + 1e-9)
        np.testing.assert_allclose(printed, expected, rtol=0, atol=0.05 + 0.01)


def test_printed_criteria_rows_are_summary_json(loud):
    text, summary = loud
    lines = text.splitlines()
    models = summary["verdict"]["models"]
    # one block per model the criteria were evaluated on, headed by its model in words
    header = [i for i, ln in enumerate(lines) if ln.startswith("criteria on the ")]
    assert len(header) == len(models) == 2  # the rigid wheel and the Table 2 two-body wheel
    assert [m["model"] for m in models][0] == summary["criteria_model"]
    assert summary["verdict"]["models"][0]["criteria"] == summary["criteria"]
    for start, m in zip(header, models, strict=True):
        head = " ".join([lines[start][:68], *(ln[2:] for ln in lines[start + 1:start + 3]
                                               if ln.startswith("  "))])
        assert f"criteria on the {m['model']}" in " ".join(head.split())
        block = lines[start:]
        for c in m["criteria"]:
            first = textwrap.wrap(c["description"], 68)[0]
            i = next(i for i, ln in enumerate(block) if ln.startswith(first))
            cells = block[i][68:].split()
            # the description in full: its first line here, the rest on indented lines
            following = [ln[2:] for ln in block[i + 1:i + 4] if ln.startswith("  ")]
            assert c["description"] in " ".join([first, *following]), c["key"]
            if c["value"] is None and c["note"]:  # why there is no value: in the table too
                assert f"({c['note']})" in " ".join(following)
            assert cells[-1] == c["verdict"]
            if c["value"] is None:
                assert cells[0] == "-"
            else:  # four significant digits
                assert float(cells[0]) == pytest.approx(c["value"], rel=5e-4)
            assert cells[-2] == c["unit"]


def test_quiet_prints_no_table(quiet, loud):
    text, summary = quiet
    loud_text, _ = loud
    starts = ("natural frequencies", "critical speeds", "criteria on the", "verdict: ")
    every = [c for m in summary["verdict"]["models"] for c in m["criteria"]]
    table = [ln for ln in loud_text.splitlines()
             if ln.startswith(starts) or any(ln.startswith(c["description"][:40])
                                             for c in every)]
    n_verdict = len(summary["verdict"]["failures"]) or 1
    # the loud run has the table...
    assert len(table) == 3 + len(summary["verdict"]["models"]) + len(every) + n_verdict
    for ln in text.splitlines():  # ...the quiet one none of it
        assert ln not in table
        assert not ln.startswith(starts)
    assert summary["critical_speeds"]["with_gyroscopic"]  # the analysis still ran


def test_printed_verdict_names_the_failing_criterion_and_its_model(loud):
    # the built-in design passes with its rigid wheel and fails with the wheel's own
    # modes (the Table 2 study: tests/papers/test_zhou_li_2012_two_body.py checks the
    # 4956 rpm against the two-body whirl determinant): one line says which and why
    text, summary = loud
    (line,) = [ln for ln in text.splitlines() if ln.startswith("verdict: ")]
    assert line == ("verdict: fail: no_critical_speed_in_range on the reduced model, wheel "
                    "with its own modes (Table 2 bearing, paper study): critical speed 4956 "
                    "rpm in 3600-6000 rpm")
    (f,) = summary["verdict"]["failures"]
    assert f"{f['shortfall']}" in line and f["model"] in line


def test_readme_quick_start_output_is_what_analyze_prints(loud):
    # the README's Quick-start block, abridged with "...", holds lines of the printed table
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    quick = readme.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    (block,) = re.findall(r"```text\n(.*?)```", quick, flags=re.S)
    printed = loud[0].splitlines()
    shown = [ln for ln in block.splitlines() if ln.strip() != "..."]
    assert len(shown) == 4
    for ln in shown:
        assert ln in printed, ln
    assert shown[-1] == next(ln for ln in printed if ln.startswith("verdict: "))
