"""``[run_up]`` in design files: a ramp, a CSV profile (relative path) or inline lists;
one-line errors naming the key; the sample bound checked before anything is solved."""

from __future__ import annotations

import tomllib

import pytest

from wheeliso import InputError, load_design
from wheeliso.analysis.run_up import MAX_RUN_UP_SAMPLES, RunUpSettings, run_up_disturbances
from wheeliso.disturbance import IMBALANCES, HarmonicTable, Imbalance, SpeedProfile
from wheeliso.io.designfile.config import parse_design, template_text
from wheeliso.io.designfile.provenance import resolved_design
from wheeliso.io.reports.write import report_files
from wheeliso.units import rpm

RAMP = "[run_up]\nfrom_rpm = 0.0\nto_rpm = 6000.0\nduration_s = 60.0\n"


def _parse(extra: str):
    return parse_design(tomllib.loads(template_text() + "\n" + extra))


def _design_file(folder, extra: str):
    p = folder / "design.toml"
    p.write_text(template_text() + "\n" + extra, encoding="utf-8")
    return p


def test_a_ramp():
    design, _ = _parse(RAMP)
    assert design.run_up == RunUpSettings(SpeedProfile.ramp(0.0, rpm(6000.0), 60.0))
    assert design.run_up.samples_per_period == 32 and design.run_up.initial == "steady"
    assert _parse("")[0].run_up is None


def test_a_csv_profile_relative_to_the_design_file(tmp_path, monkeypatch):
    sub = tmp_path / "designs"
    sub.mkdir()
    (sub / "spin.csv").write_text("time_s,speed_rpm\n0,6000\n10,3000\n20,3000\n", "utf-8")
    monkeypatch.chdir(tmp_path)
    design, _ = load_design(_design_file(sub, '[run_up]\nprofile_csv = "spin.csv"\n'
                                              'initial_state = "rest"\n'))
    p = design.run_up.profile
    assert p.times == (0.0, 10.0, 20.0)
    assert p.speeds == pytest.approx(tuple(rpm(v) for v in (6000.0, 3000.0, 3000.0)))
    assert design.run_up.initial == "rest"


def test_inline_lists_and_the_resolved_design_reads_back():
    extra = ("[run_up]\nprofile_time_s = [0.0, 5.0, 30.0]\n"
             "profile_speed_rpm = [1000.0, 1000.0, 3000.0]\nsamples_per_period = 16\n")
    design, settings = _parse(extra)
    assert design.run_up.samples_per_period == 16
    for d in (design, _parse(RAMP)[0]):
        resolved = resolved_design(d, settings)
        assert parse_design(resolved)[0] == d
    assert resolved["run_up"] == {"from_rpm": 0.0, "to_rpm": 6000.0, "duration_s": 60.0,
                                  "samples_per_period": 32, "initial_state": "steady"}


def test_the_report_lists_the_run_up_files():
    design, _ = _parse(RAMP)
    files = report_files(design)
    assert {"run_up.csv", "run_up.png"} <= set(files)  # PNG only by default
    assert "run_up.csv" not in report_files(_parse("")[0])


def test_which_disturbances_drive_the_run():
    """The combined imbalance stands for static + dynamic; a table is added to it."""
    table = HarmonicTable(orders=(2.0,), radial_force=(0.0,), axial_force=(1e-6,),
                          radial_torque=(0.0,), radial_force_phase=(0.0,),
                          axial_force_phase=(0.0,), radial_torque_phase=(0.0,))
    assert run_up_disturbances((*IMBALANCES, table)) == (Imbalance("combined"), table)
    assert run_up_disturbances(IMBALANCES[:2]) == IMBALANCES[:2]


@pytest.mark.parametrize(("extra", "match"), [
    ("[run_up]\nfrom_rpm = 0\nto_rpm = 6000\nduration = 60\n",
     r"unknown key 'run_up.duration'; did you mean 'duration_s'\?"),
    ("[run_up]\nfrom_rpm = 0\nto_rpm = 6000\n", r"\[run_up\] gives from_rpm, to_rpm but not "
                                                r"duration_s"),
    ("[run_up]\nsamples_per_period = 32\n", r"\[run_up\] needs exactly one of"),
    (RAMP + 'profile_csv = "p.csv"\n', r"needs exactly one of"),
    ("[run_up]\nfrom_rpm = 0\nto_rpm = 6000\nduration_s = 0\n",
     r"run_up.duration_s must be > 0 s, got 0 s"),
    ("[run_up]\nfrom_rpm = -100\nto_rpm = 6000\nduration_s = 60\n",
     r"run_up.from_rpm = -100 rpm: an MWA spins in one direction"),
    ("[run_up]\nfrom_rpm = 0\nto_rpm = 2e5\nduration_s = 60\n",
     r"\|run_up.to_rpm\| must be <= 100000 rpm"),
    ("[run_up]\nfrom_rpm = 0\nto_rpm = 0\nduration_s = 60\n", r"never spins the wheel"),
    ("[run_up]\nfrom_rpm = 0\nto_rpm = 6\nduration_s = 1\n", r"turns the wheel 0.05 "
                                                            r"revolutions, less than one"),
    ("[run_up]\nfrom_rpm = 0\nto_rpm = 6000\nduration_s = 1e4\n",
     r"needs 32000001 samples .* at most 2000000 \(MAX_RUN_UP_SAMPLES\); shorten the run"),
    # 3200 samples a second (the line above): 3.2e303 for 1e300 s, shown to 3 digits, not
    # as its 304 digits; past 1.8e308 the count is inf (no OverflowError)
    ("[run_up]\nfrom_rpm = 0\nto_rpm = 6000\nduration_s = 1e300\n",
     r"needs 3\.2e\+303 samples \(the duration 1e\+300 s .* at most 2000000"),
    ("[run_up]\nfrom_rpm = 0\nto_rpm = 6000\nduration_s = 1e308\n",
     r"needs inf samples \(the duration 1e\+308 s .* at most 2000000"),
    (RAMP + "samples_per_period = 4\n", r"run_up.samples_per_period must be a whole number "
                                        r"in \[8, 1024\]"),
    (RAMP + 'initial_state = "moving"\n', r"run_up.initial_state must be one of steady, rest"),
    ("[run_up]\nprofile_time_s = [0, 1]\nprofile_speed_rpm = [0, 10, 20]\n",
     r"profile_time_s has 2 values and run_up.profile_speed_rpm 3"),
    ("[run_up]\nprofile_time_s = [0, 1, 1]\nprofile_speed_rpm = [0, 10, 20]\n",
     r"times must increase strictly, but point 3 \(1 s\) does not come after point 2"),
    ("[run_up]\nprofile_time_s = 3\nprofile_speed_rpm = [0, 10]\n",
     r"run_up.profile_time_s must be a list of 2 to 10000 numbers"),
    ('[run_up]\nprofile_csv = "missing.csv"\n',
     r"profile_csv: speed profile '.*missing.csv' does not exist"),
])
def test_bad_sections_name_the_key(tmp_path, extra, match):
    p = _design_file(tmp_path, extra)
    with pytest.raises(InputError, match=match) as exc:
        load_design(p)
    assert str(exc.value).startswith(str(p)) and "\n" not in str(exc.value)


def test_the_sample_bound_docs_input_states_is_the_constant():
    """docs/input.md's row for MAX_RUN_UP_SAMPLES states the constant's value."""
    import re
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[2] / "docs" / "input.md").read_text("utf-8")
    (row,) = [ln for ln in doc.splitlines() if "`MAX_RUN_UP_SAMPLES`" in ln]
    stated = re.search(r"<= ([0-9 ]+) samples", row)
    assert stated is not None, row
    assert int(stated.group(1).replace(" ", "")) == MAX_RUN_UP_SAMPLES


@pytest.mark.parametrize(("text", "match"), [
    ("time_s,speed\n0,1\n1,2\n", r"the columns must be time_s, speed_rpm"),
    ("time_s,speed_rpm\n0,100\n", r"needs at least two rows"),
    ("time_s,speed_rpm\n0,100\n2,x\n", r"row 2, column 'speed_rpm': expected a number"),
    ("time_s,speed_rpm\n0,100\n2,nan\n", r"row 2, column 'speed_rpm': must be finite"),
    ("time_s,speed_rpm\n0,100\n0,200\n", r"row 2: time_s = 0 s does not come after 0 s"),
    ("time_s,speed_rpm\n0,100\n2,-5\n", r"row 2, speed_rpm = -5 rpm: an MWA spins in one"),
    ("time_s,speed_rpm\n0,100\n2\n", r"row 2 has 1 cells, the header has 2"),
    ("", r"the file is empty"),
])
def test_bad_csv_profiles_name_the_row(tmp_path, text, match):
    (tmp_path / "p.csv").write_text(text, encoding="utf-8")
    p = _design_file(tmp_path, '[run_up]\nprofile_csv = "p.csv"\n')
    with pytest.raises(InputError, match=r"run_up.profile_csv: speed profile p.csv: " + match):
        load_design(p)
