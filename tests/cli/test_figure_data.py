"""The CSV behind each figure: its numbers equal the summary's at the marked points."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

#: whole analyze runs in a module fixture: the full suite's (``--full``), to keep the
#: fast default run under 2 minutes
pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[2]


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(encoding="utf-8", newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def run(example_run):
    # `analyze examples/zhou_li_2012.toml --out <out> --quiet`, run once for the files
    # that only read it (tests/conftest.py)
    out = example_run.out
    return out, json.loads((out / "summary.json").read_text())


def test_campbell_csv_passes_through_every_critical_speed(run):
    out, summary = run
    rows = _rows(out / "campbell.csv")
    assert list(rows[0]) == ["speed_rpm", "branch", "label", "mode_type", "frequency_hz",
                             "damping_ratio"]
    branches: dict[str, list[tuple[float, float]]] = {}
    for r in rows:
        branches.setdefault(r["branch"], []).append((float(r["speed_rpm"]),
                                                     float(r["frequency_hz"])))
    crit = summary["critical_speeds"]["with_gyroscopic"]
    assert crit
    for c in crit:
        # some branch, interpolated on the 5 rpm grid, has the critical frequency there
        # (branches are smooth: linear interpolation errs by < 1e-4 relative)
        gaps = [abs(np.interp(c["speed_rpm"], *np.array(pts).T) - c["frequency_hz"])
                for pts in branches.values()]
        assert min(gaps) < 1e-4 * c["frequency_hz"], c


@pytest.mark.parametrize("case", ["static", "dynamic"])
def test_transmission_csv_peaks_are_the_summarys(run, case):
    out, summary = run
    rows = _rows(out / f"transmission_{case}.csv")
    lo, hi = summary["abs_speed_range_rpm"]
    inside = [r for r in rows if lo <= float(r["speed_rpm"]) <= hi]
    for col in ("Fx_out_N", "My_out_N_m"):
        best = max(inside, key=lambda r: float(r[col]))
        peak = summary["peak_transmission_in_speed_range"][case][col]
        assert float(best[col]) == pytest.approx(peak["amplitude"], rel=1e-9)
        assert float(best["speed_rpm"]) == pytest.approx(peak["at_speed_rpm"], rel=1e-9)
    # the input beside the output: the static imbalance force is Us W^2 (1.8 g cm)
    r = rows[-1]
    w = float(r["speed_rpm"]) * np.pi / 30
    if case == "static":
        assert float(r["Fx_in_N"]) == pytest.approx(1.8e-5 * w**2, rel=1e-12)
    else:
        assert float(r["Tx_in_N_m"]) == pytest.approx(3.6e-7 * w**2, rel=1e-12)


def test_report_links_the_csv_files(run):
    out, _ = run
    html = (out / "report.html").read_text(encoding="utf-8")
    for name in ("campbell.csv", "transmission_static.csv", "transmission_dynamic.csv"):
        assert f'href="{name}"' in html


def test_transmission_csv_phase_columns_beside_the_amplitudes(run):
    # the amplitude columns keep their names and order; each has its phase after them
    out, _ = run
    with (out / "transmission_static.csv").open(encoding="utf-8") as fh:
        header = fh.readline().strip().split(",")
    amps = ["Fx_in_N", "Fy_in_N", "Fz_in_N", "Tx_in_N_m", "Ty_in_N_m", "Tz_in_N_m",
            "Fx_out_N", "Fy_out_N", "Fz_out_N", "Mx_out_N_m", "My_out_N_m", "Mz_out_N_m"]
    assert header == ["speed_rpm", *amps, *(f"{c}_phase_deg" for c in amps),
                      *(f"{c}_transmissibility" for c in amps[6:])]


@pytest.mark.parametrize("case", ["static", "dynamic"])
def test_transmissibility_is_the_output_over_the_rigid_mounts(run, case):
    # Rigid mount, closed form: the wheel bolted at O passes its load through, F_O = F and
    # M_O = T + r x F with r = (0, 0, h) from O up to the wheel CoM, h = h_AF + h_AO
    # (0.02 + 0.055 m in the example design, Table 1): |Mx_O| = |Tx - h Fy|, |My_O| = |Ty + h Fx|.
    # For the static imbalance T = 0; for the dynamic one F = 0. So the transmissibility
    # columns are the output over |F| or h |F| (static), over |T| (dynamic).
    out, _ = run
    h = 0.02 + 0.055
    for r in _rows(out / f"transmission_{case}.csv")[1:]:
        v = {k: float(x) for k, x in r.items()}
        if case == "static":
            rigid = {"Fx_out_N": v["Fx_in_N"], "Fy_out_N": v["Fy_in_N"],
                     "Mx_out_N_m": h * v["Fy_in_N"], "My_out_N_m": h * v["Fx_in_N"]}
        else:
            rigid = {"Mx_out_N_m": v["Tx_in_N_m"], "My_out_N_m": v["Ty_in_N_m"]}
            assert math.isnan(v["Fx_out_N_transmissibility"])  # no force to transmit
        for col, load in rigid.items():
            assert v[f"{col}_transmissibility"] == pytest.approx(v[col] / load, rel=1e-12)
        assert math.isnan(v["Mz_out_N_m_transmissibility"])  # no torque about the spin axis


def test_transmissibility_is_one_in_the_quasi_static_limit(run):
    # far below the lowest mode the isolator passes the load through as a rigid mount
    # does: |H| = 1 + O(r^2), r = f / f_mode = 0.011 at 5 rpm, so within 1e-3
    out, _ = run
    r = _rows(out / "transmission_static.csv")[1]
    for col in ("Fx_out_N", "My_out_N_m"):
        assert float(r[f"{col}_transmissibility"]) == pytest.approx(1.0, abs=1e-3)


def test_transmission_phase_in_the_quasi_static_limit(run):
    # Closed form: the static imbalance's force is U W^2 (cos W t, sin W t), so
    # Fx_in = U W^2 cos(W t + 0) and Fy_in = U W^2 cos(W t - 90 deg). Far below the
    # lowest mode (7.49 Hz) the isolator passes the load through unchanged: the force at O
    # lags it by about 2 zeta r rad (r = f / f_mode, zeta < 0.01): at the first speed
    # above rest (5 rpm, r = 0.011) below 0.013 deg; 0.05 deg allowed.
    out, _ = run
    r = _rows(out / "transmission_static.csv")[1]
    assert 0 < float(r["speed_rpm"]) <= 10
    assert float(r["Fx_in_N_phase_deg"]) == 0.0
    assert float(r["Fy_in_N_phase_deg"]) == pytest.approx(-90.0, abs=1e-12)
    assert float(r["Fx_out_N_phase_deg"]) == pytest.approx(0.0, abs=0.05)
    assert float(r["Fy_out_N_phase_deg"]) == pytest.approx(-90.0, abs=0.05)


def test_transmission_phase_is_the_phase_of_the_time_response(paper_analysis, tmp_path):
    # An independent solve in the time domain: the reduced 6-DOF model integrated by
    # scipy's DOP853 over 0.37 of a period from the steady state the response holds at
    # t = 0 (q = Re X, q' = Re(i w X)), under the imbalance load u(t) = Re(F e^{i w t}).
    # The CSV says y(t) = amplitude cos(w t + phase): its outputs there must match. A wrong
    # sign or unit of the phase, or a state that is not the steady one, misses by O(1);
    # the integration errs by < 1e-9 of the amplitude (rtol 1e-11).
    from scipy.integrate import solve_ivp

    from wheeliso.io.reports.figure_data import write_transmission_csv

    a = paper_analysis
    resp, sysm = a.responses["static"], a.system
    write_transmission_csv(resp, tmp_path / "t.csv")
    rows = _rows(tmp_path / "t.csv")
    h = resp.harmonics[0]
    # near the first forward-whirl resonance and above the working range
    for i in (int(np.argmax(resp.amplitude("Fx_out"))), resp.speeds.size - 1):
        W = float(resp.speeds[i])
        assert float(rows[i]["speed_rpm"]) == pytest.approx(W * 30 / np.pi, rel=1e-15)
        X, F = h.dofs[i], h.inputs[i]
        n = X.size
        Minv = np.linalg.inv(sysm.M)
        D = sysm.C + W * sysm.G1

        def qdd(t, q, v, W=W, F=F, D=D, Minv=Minv):
            u = np.real(F * np.exp(1j * W * t))
            return Minv @ (sysm.B @ u - sysm.K @ q - D @ v)

        def rhs(t, s, qdd=qdd, n=n):
            return np.concatenate([s[n:], qdd(t, s[:n], s[n:])])

        t1 = 0.37 * 2 * np.pi / W
        s0 = np.concatenate([np.real(X), np.real(1j * W * X)])
        sol = solve_ivp(rhs, (0.0, t1), s0, method="DOP853", rtol=1e-11, atol=1e-16)
        q, v = sol.y[:n, -1], sol.y[n:, -1]
        y = sysm.Cd @ q + sysm.Cv @ v + sysm.Ca @ qdd(t1, q, v)
        for name, col in (("Fx_out", "Fx_out_N"), ("Fy_out", "Fy_out_N"),
                          ("Mx_out", "Mx_out_N_m"), ("My_out", "My_out_N_m")):
            amp, phase = float(rows[i][col]), float(rows[i][f"{col}_phase_deg"])
            expected = amp * np.cos(W * t1 + np.radians(phase))
            assert y[sysm.output_index(name)] == pytest.approx(expected, abs=1e-8 * amp), (
                i, name)


def test_comparison_csv_carries_the_phases_too(paper_analysis, tmp_path):
    from wheeliso.io.reports.figure_data import write_comparison_csv, write_transmission_csv

    resp = paper_analysis.responses["static"]
    write_comparison_csv([("static", "reduced", resp)], tmp_path / "c.csv")
    write_transmission_csv(resp, tmp_path / "t.csv")
    long, wide = _rows(tmp_path / "c.csv"), _rows(tmp_path / "t.csv")
    assert list(long[0])[:4] == ["speed_rpm", "case", "model", "Fx_out_N"]
    for col in ("Fx_out_N", "Fx_out_N_phase_deg", "My_out_N_m_phase_deg"):
        # the same doubles (both written with every digit)
        assert [float(r[col]) for r in long] == [float(r[col]) for r in wide]
