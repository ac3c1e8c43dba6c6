"""Transmission figures: log amplitude axes, channels zero by symmetry, the difference panel."""

from __future__ import annotations

import numpy as np
import pytest

from wheeliso import imbalance_response, rpm
from wheeliso.io.reports.summary import ROUNDOFF_RTOL
from wheeliso.plot.response import (
    LOG_DECADES,
    plot_transmission,
    plot_transmission_difference,
    zero_by_symmetry,
)

pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def static(paper_system, paper_design):
    return imbalance_response(paper_system, paper_design.wheel,
                              rpm(np.linspace(0.0, 6000.0, 201)), case="static")


def test_axial_force_of_a_radial_imbalance_is_zero_by_symmetry(static):
    """The static imbalance is a radial rotating force; the axisymmetric model transmits
    no axial force Fz_out (round-off only, below ROUNDOFF_RTOL of the largest force)."""
    peaks = {n: float(static.amplitude(n).max()) for n in ("Fx_out", "Fy_out", "Fz_out")}
    assert peaks["Fz_out"] <= ROUNDOFF_RTOL * peaks["Fx_out"]
    assert zero_by_symmetry(static, ["Fx_out", "Fy_out", "Fz_out"], ROUNDOFF_RTOL) == [
        "Fz_out"]
    assert zero_by_symmetry(static, ["Fx_out", "Fz_out"], 0.0) == []  # rule off
    ax = plot_transmission(static, quantity="force", log=True, zero_rtol=ROUNDOFF_RTOL)
    assert "force Fz at O" not in ax.get_legend_handles_labels()[1]
    assert "force Fx at O" in ax.get_legend_handles_labels()[1]
    assert ax.get_legend().get_title().get_text() == (
        "force Fz at O: zero by symmetry (not drawn)")


def test_log_axis_spans_the_stated_decades(static):
    ax = plot_transmission(static, quantity="force", log=True, zero_rtol=ROUNDOFF_RTOL)
    lo, hi = ax.get_ylim()
    assert ax.get_yscale() == "log"
    assert np.isclose(np.log10(hi / lo), LOG_DECADES + np.log10(2.0))


def _ratio_line(ax):
    return next(ln for ln in ax.get_lines() if ln.get_label() != "_child0")


def test_difference_panel_is_the_signed_local_ratio_in_db(static):
    """Identical responses: 0 dB at every speed where the amplitude is not zero (at rest
    it is: left out). A response scaled by 0.92 (an 8 % under-prediction) reads
    20 log10(0.92) = -0.724 dB at every speed, not a fraction of the peak; by 1.1,
    +0.828 dB."""
    ax = plot_transmission_difference({"same": (static, static)})
    y = _ratio_line(ax).get_ydata()
    # left out: 0 rpm (zero amplitude) and the speeds where the amplitude is below the
    # log panels' floor, LOG_DECADES under its peak (round-off-sized near rest)
    a = static.amplitude("Fx_out")
    kept = a >= 10.0 ** -LOG_DECADES * a.max()
    assert not kept[0] and kept[1:].any() and not kept.all()
    assert np.array_equal(np.isnan(y), ~kept) and np.allclose(y[kept], 0.0)
    assert ax.get_yscale() == "linear"
    for factor, db in ((0.92, -0.7242), (1.1, 0.8279)):
        scaled = type(static)(**{**static.__dict__, "outputs": factor * static.outputs})
        ax = plot_transmission_difference({"scaled": (static, scaled)})
        y = _ratio_line(ax).get_ydata()
        assert np.allclose(y[np.isfinite(y)], db, atol=1e-4)
        assert np.isfinite(y).sum() >= kept.sum()
    assert ax.get_ylabel() == "amplitude ratio of force Fx at O [dB]"


def test_the_default_title_says_whether_the_load_has_an_input_of_its_quantity(
        paper_system, paper_design):
    """Any loaded input component counts, not only the x one drawn: an axial force
    (Fz only) is a force input; the static imbalance has a force input and no moment
    input (a rotating force at the wheel CoM)."""
    from dataclasses import dataclass

    from wheeliso import Harmonic, disturbance_response

    @dataclass(frozen=True)
    class Axial:
        name: str = "axial"
        description: str = "axial force"

        def harmonics(self, wheel, speeds):
            n = np.atleast_1d(np.asarray(speeds)).size
            return (Harmonic(2.0, {"Fz": np.ones(n, complex)}),)

    axial = disturbance_response(paper_system, paper_design.wheel, Axial(),
                                 rpm(np.linspace(100.0, 6000.0, 20)))
    assert plot_transmission(axial, quantity="force").get_title() == (
        "force: input at the wheel, output at O")
    assert plot_transmission(axial, quantity="moment").get_title() == (
        "moment at O (no moment input at the wheel)")
    static = imbalance_response(paper_system, paper_design.wheel,
                                rpm(np.linspace(100.0, 6000.0, 20)), case="static")
    assert plot_transmission(static, quantity="force").get_title() == (
        "force: input at the wheel, output at O")
    assert plot_transmission(static, quantity="moment").get_title() == (
        "moment at O (no moment input at the wheel)")


def test_transmissibility_panel_draws_the_output_over_the_rigid_mounts(paper_analysis):
    from wheeliso.plot.response import plot_transmissibility

    resp, rigid = paper_analysis.responses["static"], paper_analysis.rigid_mount["static"]
    ax = plot_transmissibility(resp, rigid, quantity="force", log=True,
                               zero_rtol=ROUNDOFF_RTOL)
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    assert list(lines) == ["1: rigid mount (no isolation)", "force Fx at O", "force Fy at O"]
    # rigid mount, closed form: the force at O is the force at the wheel CoM
    expected = resp.amplitude("Fx_out")[1:] / resp.amplitude("Fx")[1:]
    np.testing.assert_allclose(lines["force Fx at O"].get_ydata()[1:], expected, rtol=1e-12)
    assert ax.get_ylabel() == "transmissibility of the force [-]"
    # the isolation above resonance stays on the axis
    assert ax.get_ylim()[0] < np.nanmin(expected)


def test_transmissibility_panel_says_a_pure_moment_has_no_force_to_divide_by(
        paper_analysis):
    from wheeliso.plot.response import plot_transmissibility

    # the dynamic imbalance is a pure moment at the wheel CoM: on a rigid mount the force
    # at O is the force at the wheel, zero (M_O = T + r x F, F_O = F), so no force ratio
    # exists; the isolator does transmit Fx, Fy (its tilt couples to translation)
    resp, rigid = paper_analysis.responses["dynamic"], paper_analysis.rigid_mount["dynamic"]
    for name in ("Fx_out", "Fy_out", "Fz_out"):
        assert not np.any(rigid.amplitude(name) > 0)
    assert resp.amplitude("Fx_out").max() > 0
    ax = plot_transmissibility(resp, rigid, quantity="force", log=True,
                               zero_rtol=ROUNDOFF_RTOL)
    assert [ln.get_label() for ln in ax.get_lines()] == ["1: rigid mount (no isolation)"]
    assert ax.get_legend().get_title().get_text().splitlines() == [
        "force Fz at O: zero by symmetry (not drawn)",
        "force Fx, Fy at O: no rigid-mount force to divide by (not drawn)"]


def test_rigid_mount_moment_is_t_plus_r_cross_f(paper_analysis, paper_design):
    # M_O = T + r x F, r = (0, 0, h) from O to the wheel CoM: Mx = Tx - h Fy,
    # My = Ty + h Fx, with phases: the combined imbalance loads both, so a wrong sign
    # of either term changes the magnitude
    s = paper_design.support
    h = s.h_AF + s.h_AO
    rigid = paper_analysis.rigid_mount["combined"].harmonics[0]
    for out, expected in (("Mx_out", rigid.input("Tx") - h * rigid.input("Fy")),
                          ("My_out", rigid.input("Ty") + h * rigid.input("Fx")),
                          ("Fx_out", rigid.input("Fx")), ("Mz_out", rigid.input("Tz"))):
        np.testing.assert_allclose(rigid.output(out), expected, rtol=1e-13, atol=1e-300)


def test_transmission_axes_say_peak_amplitude(static):
    ax = plot_transmission(static, quantity="force")
    assert ax.get_ylabel() == "force: peak amplitude [N]"
