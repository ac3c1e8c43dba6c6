"""Figures of the active-control study: panels, lines, labels, no pyplot state."""

from __future__ import annotations

import numpy as np
import pytest

from wheeliso.control.study.results import ControlledResponse
from wheeliso.control.study.run import ActiveControlSettings, active_control_study
from wheeliso.fe import FoldedBeamPlatform
from wheeliso.fe.model import wheel_on_platform
from wheeliso.papers.zhou_li_2012 import zhou_li_2012
from wheeliso.plot.control import (
    ENVELOPE_CYCLES,
    ENVELOPE_DECADES,
    MAX_VOLTAGE_LINES,
    SIGNAL_AXES,
    _loops_label,
    loop_label,
    plot_gain_study,
    plot_impulse,
    plot_response,
    plot_time_responses,
    zero_by_symmetry,
)

pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def result():
    w = zhou_li_2012().wheel
    fe = wheel_on_platform(FoldedBeamPlatform(elements_per_segment=1), w)
    s = ActiveControlSettings(n_modes=8, imbalance_duration=1.0, harmonic_duration=1.0,
                              impulse_duration=0.5, gains=(0.0, 100.0, 200.0, 300.0))
    return active_control_study(fe, w, s)


def _labelled(ax):
    return "[" in ax.get_xlabel() and "[" in ax.get_ylabel()


@pytest.mark.parametrize(("case", "panels"), [("static", 4), ("dynamic", 4),
                                              ("axial_harmonic", 2)])
def test_time_responses_two_lines_per_panel(result, case, panels):
    fig = plot_time_responses(result, case=case)
    axes = fig.get_axes()
    assert len(axes) == panels
    for ax in axes:
        assert len(ax.get_lines()) == 2  # without and with control
        assert "[" in ax.get_ylabel()
    assert axes[-1].get_xlabel() == "time [s]"
    labels = [t.get_text() for t in axes[0].get_legend().get_texts()]
    assert labels == ["without control", "with control"]


def test_impulse_time_and_log_spectrum(result):
    """Fig. 14-15 panels: each force at O over time and its log spectrum, the wheel
    CoM's displacements and the actuator voltages; a channel zero by symmetry gets no
    panel and is named in the title. On the axisymmetric platform the axial motion is
    decoupled from the lateral one (the gyroscopic terms couple the tilts only): an
    axial impulse leaves Fx, Fy, x, y at round-off and a lateral one Fz, z."""
    expected = {"x": (["Fx_out", "Fy_out"], ["x", "y"], ["Fz_out", "z"]),
                "z": (["Fz_out"], ["z"], ["Fx_out", "Fy_out", "x", "y"])}
    for axis, (forces, moves, zero) in expected.items():
        resp = result.responses[f"impulse_{axis}"]
        assert zero_by_symmetry(resp, ("Fx_out", "Fy_out", "Fz_out")) + \
            zero_by_symmetry(resp, ("x", "y", "z")) == zero
        fig = plot_impulse(result, axis=axis)
        axes = fig.get_axes()
        assert len(axes) == 2 * len(forces) + len(moves) + 1
        labels = [ax.get_ylabel() for ax in axes]
        want = [lab for n in forces for lab in (SIGNAL_AXES[n][0],
                SIGNAL_AXES[n][0].replace(" [N]", " amplitude [N]"))]
        want += [SIGNAL_AXES[n][0] for n in moves] + ["actuator voltage with control [V]"]
        assert labels == want
        for ax in axes[:-1]:
            assert _labelled(ax)
            assert len(ax.get_lines()) == 2  # without and with control
        spectra = axes[1:2 * len(forces):2]
        assert all(ax.get_yscale() == "log" for ax in spectra)
        assert spectra[0].get_xlabel() == "frequency [Hz]"
        # the spectrum runs to 100 Hz: w4 (~55 Hz at 3000 rpm) is in view
        assert spectra[0].get_xlim()[1] == 100.0
        title = fig._suptitle.get_text().replace("\n", " ")  # wrapped to the width
        assert "zero by symmetry (round-off, not drawn): " in title
        for n in zero:
            assert SIGNAL_AXES[n][0].rsplit(" [", 1)[0] in title
        assert len(axes[-1].get_lines()) >= 1


def test_many_distinct_voltages_are_the_largest_loop_in_the_band_of_all():
    """More than MAX_VOLTAGE_LINES distinct loops: one trace (the loop with the largest
    |Va|) inside the band of the largest |Va| of all loops, not a line per loop."""
    t = np.linspace(0.0, 1.0, 201)
    va = {f"Va_b{k}_s2": (k + 1) * np.sin(2 * np.pi * 5 * t + k) for k in range(4)}
    va |= {f"Va_b{k}_s4": 0.5 * np.cos(2 * np.pi * 5 * t + k) for k in range(4)}
    assert len(va) > MAX_VOLTAGE_LINES
    rec = ControlledResponse(name="impulse_x", description="test", t=t, speed=0.0,
                             input={}, open_loop={"Fx_out": np.sin(t), "x": np.sin(t)},
                             closed_loop={"Fx_out": np.sin(t), "x": np.sin(t), **va},
                             frequencies_hz=np.linspace(0.0, 100.0, 11),
                             spectra_open={"Fx_out": np.ones(11)},
                             spectra_closed={"Fx_out": np.ones(11)})
    ax = plot_response(rec).get_axes()[-1]
    (line,) = ax.get_lines()
    assert np.allclose(line.get_ydata(), va["Va_b3_s2"])  # amplitude 4: the largest
    assert line.get_label() == "largest loop: fold 4, first vertical beam lv1"
    (band,) = ax.collections
    top = band.get_paths()[0].vertices[:, 1].max()
    assert top == pytest.approx(max(float(np.max(np.abs(v))) for v in va.values()))


def test_gain_study_two_panels(result):
    fig = plot_gain_study(result)
    left, right = fig.get_axes()
    # left: Fx_out and the chosen-gain marker; right: one line per group of equal
    # voltages (segments 2 and 4 of the four symmetric beams) and the marker
    assert len(left.get_lines()) == 2
    assert len(right.get_lines()) == 3
    assert _labelled(left) and _labelled(right)
    assert left.get_xlabel() == "signal gain Gc [-]"
    # with the actuators' limit: one more line on the voltages, flat at the limit
    _, right = plot_gain_study(result, voltage_limit=30.0).get_axes()
    (limit,) = [ln for ln in right.get_lines() if ln.get_label() == "voltage limit 30 V"]
    assert np.allclose(limit.get_ydata(), 30.0) and len(right.get_lines()) == 4


def test_a_note_is_the_second_title_line(result):
    fig = plot_time_responses(result, case="static", note="linear: limit not applied")
    lines = fig._suptitle.get_text().split("\n")
    assert "linear: limit not applied" in lines  # a line of its own
    # wrapped to the figure's width (11 characters an inch), never cut
    assert max(len(line) for line in lines) <= max(40, int(11 * fig.get_figwidth()))
    fig = plot_impulse(result, axis="z")  # the impulse titles wrap too
    lines = fig._suptitle.get_text().split("\n")
    assert max(len(line) for line in lines) <= max(40, int(11 * fig.get_figwidth()))


def test_given_figure_is_used_and_bad_options_raise(result):
    from matplotlib.figure import Figure

    fig = Figure()
    assert plot_gain_study(result, fig=fig) is fig
    with pytest.raises(ValueError, match="case"):
        plot_time_responses(result, case="sideways")
    with pytest.raises(ValueError, match="axis"):
        plot_impulse(result, axis="y")


def test_result_types_plot_by_delegating(result):
    # every result type draws through wheeliso.plot.control and returns what it drew on
    from matplotlib.figure import Figure

    static = result.responses["static"]
    fig = static.plot()
    assert len(fig.get_axes()) == 4  # the static-imbalance panels of Fig. 11
    # Fz over time and its spectrum, z, the voltages (Fx, Fy, x, y zero by symmetry)
    assert len(result.responses["impulse_z"].plot().get_axes()) == 4
    gs_fig = Figure()
    assert result.gain_study.plot(fig=gs_fig) is gs_fig
    assert result.plot("gain_study").get_axes()[0].get_xlabel() == "signal gain Gc [-]"
    ax = result.steady["static"].plot()
    assert len(ax.patches) == 2 * 6  # without / with control for the six outputs at O
    ax = result.plot("damping")
    assert len(ax.patches) == 2 * len(result.damping)
    assert ax.get_yscale() == "log" and _labelled_y(ax)
    assert len(result.damping[0].plot().patches) == 2
    assert result.plot("axial_harmonic").get_axes()[-1].get_xlabel() == "time [s]"
    from wheeliso.errors import InputError

    with pytest.raises(InputError, match="kind"):
        result.plot("sideways")


def _labelled_y(ax):
    return "[" in ax.get_ylabel()


def test_zero_by_symmetry_is_the_round_off_rule_on_the_data(result):
    """A radial impulse Fx at the wheel CoM of the symmetric platform excites no axial
    force at O: Fz_out is round-off. The rule is the summary's (ROUNDOFF_RTOL = 1e-9 of
    the largest force of the record), checked here on the record's own samples."""
    from wheeliso.io.reports.summary import ROUNDOFF_RTOL

    resp = result.responses["impulse_x"]
    forces = ("Fx_out", "Fy_out", "Fz_out")
    peak = {n: max(float(np.abs(resp.signal(n, controlled=c)).max()) for c in (False, True))
            for n in forces}
    expected = [n for n in forces if peak[n] <= ROUNDOFF_RTOL * max(peak.values())]
    assert "Fz_out" in expected and "Fx_out" not in expected  # the symmetry, stated
    assert zero_by_symmetry(resp, forces) == expected
    assert zero_by_symmetry(resp, forces, rtol=0.0) == []  # exact zero only: none here
    # the largest of its kind is never zero by symmetry, whatever the tolerance
    assert "Fx_out" not in zero_by_symmetry(resp, forces, rtol=0.5)


def test_long_record_is_drawn_as_its_envelope():
    """More than ENVELOPE_CYCLES cycles: the envelope of |y| of each loop on a log axis
    reaching ENVELOPE_DECADES below the smaller steady amplitude (so a controlled 2.5 %
    of the uncontrolled amplitude is a line of its own, not a line at zero), and the
    steady amplitudes (largest |y| over the last tenth) written in the panel."""
    t = np.linspace(0.0, 30.0, 30001)
    osc = np.sin(2 * np.pi * 11.0 * t)  # 330 cycles
    assert 330 > ENVELOPE_CYCLES
    rec = ControlledResponse(name="record", description="test record", t=t, speed=0.0,
                             input={}, open_loop={"Fx_out": 2.0 * osc},
                             closed_loop={"Fx_out": 0.05 * osc})
    ax = plot_response(rec, signals=("Fx_out",)).get_axes()[0]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["without control (envelope of |y|)", "with control (envelope of |y|)"]
    opened, closed = (line.get_ydata() for line in ax.get_lines())
    assert np.allclose(opened, 2.0, rtol=1e-3)  # two cycles a span: a crest in each
    assert np.allclose(closed, 0.05, rtol=1e-3)
    assert ax.get_yscale() == "log"
    assert ax.get_ylim() == pytest.approx((0.05 * 10.0 ** -ENVELOPE_DECADES, 4.0), rel=1e-3)
    assert ax.get_ylabel().startswith("|") and ax.get_ylabel().endswith("| [N]")
    text = " ".join(t.get_text() for t in ax.texts)
    assert "without control: 2, with control: 0.05 N" in text


def test_loops_in_plain_words():
    assert loop_label("b0_s2") == "fold 1, first vertical beam lv1"
    assert loop_label("b3_s4") == "fold 4, second vertical beam lv2"
    assert loop_label("Va_custom") == "Va_custom"
    assert _loops_label(["b0_s2", "b1_s2", "b2_s2", "b3_s2"]) == (
        "first vertical beam lv1, folds 1-4")
    assert _loops_label(["b0_s2", "b2_s4"]) == (
        "fold 1, first vertical beam lv1; fold 3, second vertical beam lv2")
