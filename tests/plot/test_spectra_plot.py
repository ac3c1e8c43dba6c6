"""The spectra figure (wheeliso.plot.spectra) draws the result's own numbers.

The reference is the :class:`~wheeliso.analysis.spectra.Spectra` drawn: each line's data
must be that spectrum's frequencies and PSD (or cumulative RMS), on log axes, with the
outputs that are zero on both mounts left out.
"""

from __future__ import annotations

import numpy as np
import pytest

from wheeliso import zhou_li_2012
from wheeliso.analysis.spectra import design_spectra
from wheeliso.analysis.spectrum_settings import SpectrumSettings
from wheeliso.disturbance import Imbalance, read_broadband_psd
from wheeliso.models.six_dof import reduced_model
from wheeliso.plot.spectra import plot_spectra


@pytest.fixture(scope="module")
def spectra():
    d = zhou_li_2012()
    assert d.support is not None
    psd = read_broadband_psd([{"frequency_hz": 1.0, "Fz_N2_per_Hz": 1e-6},
                              {"frequency_hz": 300.0, "Fz_N2_per_Hz": 1e-6}])
    settings = SpectrumSettings(n_frequencies=100, broadband=psd)
    return design_spectra(reduced_model(d.wheel, d.support), d.wheel,
                          (Imbalance("static"),), settings,
                          com_height=d.support.h_AF + d.support.h_AO)


def test_one_row_of_four_log_log_panels_per_entry(spectra):
    fig = spectra.plot()
    axes = fig.axes
    assert len(axes) == 4 * len(spectra.entries) == 8
    for ax in axes:
        assert ax.get_xscale() == "log" and ax.get_xlabel() == "frequency [Hz]"
        assert ax.get_yscale() == ("log" if ax.lines else "linear")
    # the broadband row has an axial force only: its moment panels say so, empty
    for ax in axes[6:]:
        assert not ax.lines and "no moment at O" in ax.texts[0].get_text()
    assert all(ax.lines for ax in axes[:6])
    assert axes[0].get_ylabel() == "PSD [N^2/Hz]"
    assert axes[1].get_ylabel() == "cumulative RMS [N]"
    assert axes[2].get_ylabel() == "PSD [(N m)^2/Hz]"
    assert axes[3].get_ylabel() == "cumulative RMS [N m]"


def test_lines_are_the_spectra_and_zero_outputs_are_left_out(spectra):
    static = spectra.entry("speed_averaged", "static")
    ax_psd, ax_cum = static.plot(quantity="force")
    labels = [ln.get_label() for ln in ax_psd.lines]
    # an imbalance has no axial force on either mount: Fz_out is not drawn, but named
    assert labels == ["Fx, on the isolator", "Fy, on the isolator",
                      "Fx, hard-mounted", "Fy, hard-mounted"]
    assert ax_psd.get_legend().get_title().get_text() == "zero, not drawn: Fz on both mounts"
    for line, cum, (mount, name) in zip(ax_psd.lines, ax_cum.lines,
                                        [("isolator", "Fx_out"), ("isolator", "Fy_out"),
                                         ("hard_mounted", "Fx_out"),
                                         ("hard_mounted", "Fy_out")], strict=True):
        sp = getattr(static, mount)
        j = sp.index(name)
        assert np.array_equal(line.get_xdata(), sp.frequencies_hz)
        # zeros are left out of a log axis (NaN)
        for drawn, data in ((line, sp.psd[:, j]), (cum, sp.cumulative_rms[:, j])):
            assert np.array_equal(drawn.get_ydata(), np.where(data > 0, data, np.nan),
                                  equal_nan=True)
        assert sp.cumulative_rms[0, j] == 0.0  # the first point: nothing below the band
        assert line.get_linestyle() == ("-" if mount == "isolator" else "--")
    # the broadband Fz only: one force component per mount, no moment about z
    bb = spectra.entry("broadband", "broadband")
    ax_psd, _ = bb.plot(quantity="force")
    assert [ln.get_label() for ln in ax_psd.lines] == ["Fz, on the isolator",
                                                      "Fz, hard-mounted"]


def test_a_couple_transmits_no_force_hard_mounted_and_the_panel_says_so():
    """The dynamic imbalance is a rotating couple: on a rigid base at O it transmits a
    moment and no force, while on the isolator the wheel's rocking gives a force too."""
    d = zhou_li_2012()
    assert d.support is not None
    dyn = design_spectra(reduced_model(d.wheel, d.support), d.wheel,
                         (Imbalance("dynamic"),), SpectrumSettings(n_frequencies=100),
                         com_height=d.support.h_AF + d.support.h_AO)
    dynamic = dyn.entry("speed_averaged", "dynamic")
    ax_psd, _ = dynamic.plot(quantity="force")
    assert [ln.get_label() for ln in ax_psd.lines] == ["Fx, on the isolator",
                                                      "Fy, on the isolator"]
    assert ax_psd.get_legend().get_title().get_text() == (
        "zero, not drawn: Fz on both mounts; Fx, Fy hard-mounted")
    ax_psd, _ = dynamic.plot(quantity="force", legend=False)  # no legend: in the panel
    assert [t.get_text() for t in ax_psd.texts] == [
        "zero, not drawn: Fz on both mounts; Fx, Fy hard-mounted"]


def test_one_quantity_is_the_two_columns_of_the_four_that_are_its(spectra):
    # the report draws the forces and the moments as two figures (spectra_force,
    # spectra_moment): each the same panels as its two columns of the figure of four
    every = spectra.plot().axes
    for k, quantity in enumerate(("force", "moment")):
        axes = plot_spectra(spectra, quantities=(quantity,)).axes
        assert len(axes) == 2 * len(spectra.entries)
        same = [ax for i, ax in enumerate(every) if i % 4 // 2 == k]
        for ax, ref in zip(axes, same, strict=True):
            assert ax.get_ylabel() == ref.get_ylabel() and ax.get_title() == ref.get_title()
            assert [ln.get_label() for ln in ax.lines] == [ln.get_label() for ln in ref.lines]
            for ln, rl in zip(ax.lines, ref.lines, strict=True):
                assert np.array_equal(ln.get_ydata(), rl.get_ydata(), equal_nan=True)
