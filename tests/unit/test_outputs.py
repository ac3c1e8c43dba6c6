"""The one table of outputs at O (wheeliso.models.outputs) and its consumers.

Source of the expected names, order and units: Zhou & Li (2012) Eq. (8), the force and
moment ``f2 = [Fx, Fy, Fz, Mx, My, Mz]`` transmitted to the spacecraft at O, in SI units
(N for forces, N m for moments); the JSON-key suffix rule (``_N``, ``_N_m``) is the one
stated in ``wheeliso.io.reports.summary`` and
``wheeliso.io.reports.control_summary``: unit in the key.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from wheeliso import Design, DesignAnalysis, SecondOrderSystem
from wheeliso.analysis.modal import MODE_TYPE_NAMES, MODE_TYPES, mode_type_name
from wheeliso.analysis.response import imbalance_response
from wheeliso.errors import InputError
from wheeliso.models import OUTPUT_NAMES as PUBLIC_OUTPUT_NAMES
from wheeliso.models.modal_basis import modal_reduction
from wheeliso.models.outputs import (
    OUTPUT_NAMES,
    TRANSMITTED_OUTPUTS,
    output_channel,
    output_unit,
)
from wheeliso.units import rpm

#: Eq. (8) in the paper's order, written out by hand: (name, quantity, axis, unit, key).
EXPECTED = [
    ("Fx_out", "force", "x", "N", "Fx_out_N"),
    ("Fy_out", "force", "y", "N", "Fy_out_N"),
    ("Fz_out", "force", "z", "N", "Fz_out_N"),
    ("Mx_out", "moment", "x", "N m", "Mx_out_N_m"),
    ("My_out", "moment", "y", "N m", "My_out_N_m"),
    ("Mz_out", "moment", "z", "N m", "Mz_out_N_m"),
]


def test_table_holds_eq8_in_order_with_si_units() -> None:
    got = [(c.name, c.quantity, c.axis, c.unit, c.key) for c in TRANSMITTED_OUTPUTS]
    assert got == EXPECTED
    assert OUTPUT_NAMES == tuple(e[0] for e in EXPECTED)
    # the public re-export is the table's names, not a list of its own
    assert PUBLIC_OUTPUT_NAMES is OUTPUT_NAMES
    assert [c.label for c in TRANSMITTED_OUTPUTS][3] == "moment Mx at O [N m]"


def test_channels_are_frozen() -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        TRANSMITTED_OUTPUTS[0].unit = "kN"  # type: ignore[misc]


def test_lookups_and_unknown_output() -> None:
    assert output_channel("My_out").quantity == "moment"
    assert output_unit("Fz_out") == "N" and output_unit("Mz_out") == "N m"
    with pytest.raises(InputError, match=r"'Fq_out'.*Fx_out, Fy_out, Fz_out, Mx_out"):
        output_channel("Fq_out")
    with pytest.raises(InputError, match="unknown output at O"):
        output_unit("Vs_b0_s2")


def test_reduced_model_and_its_reduction_name_the_table(
    paper_system: SecondOrderSystem,
) -> None:
    assert paper_system.outputs == OUTPUT_NAMES
    assert modal_reduction(paper_system, 6).outputs == OUTPUT_NAMES


def test_summary_json_keys_take_their_unit_from_the_table(
    paper_analysis: DesignAnalysis,
) -> None:
    from wheeliso.io.reports.summary import peak_table

    # paper_analysis: analyze_design(paper_design), shared (tests/conftest.py)
    table = peak_table(paper_analysis, in_range=False)
    for row in table.values():
        # the six channels' keys, then the two radial resultants the summary adds
        assert list(row)[:6] == [e[4] for e in EXPECTED]
        assert list(row)[:6] == [c.key for c in TRANSMITTED_OUTPUTS]


def test_control_summary_amplitude_keys_come_from_the_table() -> None:
    from wheeliso.io.reports.control_summary import _amplitudes

    values = {name: float(i + 1) for i, name in enumerate(OUTPUT_NAMES)}
    values.update({"Va_b0_s2": 7.0, "Vs_b0_s2": 8.0})
    out = _amplitudes(values, ["Va_b0_s2"])
    assert out == {"Fx_out_N": 1.0, "Fy_out_N": 2.0, "Fz_out_N": 3.0, "Mx_out_N_m": 4.0,
                   "My_out_N_m": 5.0, "Mz_out_N_m": 6.0, "Va_max_V": 7.0, "Vs_max_V": 8.0}


def test_comparison_plot_labels_units_from_the_table(
    paper_design: Design, paper_system: SecondOrderSystem
) -> None:
    from wheeliso.plot.response import plot_transmission, plot_transmission_comparison

    resp = imbalance_response(paper_system, paper_design.wheel, rpm(np.array([1000.0, 2000.0])),
                              case="dynamic")
    ax = plot_transmission_comparison({"reduced": resp}, output="My_out")
    assert ax.get_ylabel() == "peak amplitude of moment My at O [N m]"
    ax = plot_transmission_comparison({"reduced": resp}, output="Fz_out")
    assert ax.get_ylabel() == "peak amplitude of force Fz at O [N]"
    ax = plot_transmission(resp, quantity="moment")
    assert ax.get_ylabel() == "moment: peak amplitude [N m]"
    labels = [ln.get_label() for ln in ax.get_lines()]
    # Mz_out is not drawn: the imbalance has no torque about the spin axis (Eqs. 1-5) and
    # the torsion gamma is decoupled in Eq. (7), so its amplitude is zero
    assert labels == ["input Tx (at wheel CoM)", "moment Mx at O", "moment My at O"]


def test_mode_type_names_cover_every_type_once() -> None:
    # the paper's words (section 3.3.2): "axial translation", "axial rotation"
    assert tuple(MODE_TYPE_NAMES) == MODE_TYPES
    assert mode_type_name("axial_rotation") == "axial rotation"
    assert mode_type_name("axial_translation") == "axial translation"
    assert mode_type_name("overdamped when damped") == "overdamped when damped"
    from wheeliso.plot.style import MODE_STYLE

    for t in MODE_TYPES:
        assert MODE_STYLE[t][2].startswith(MODE_TYPE_NAMES[t])


def test_several_outputs_in_plain_words():
    from wheeliso.models.outputs import outputs_words

    assert outputs_words(["Fx_out", "Fy_out", "Fz_out"]) == "force Fx, Fy, Fz at O"
    assert outputs_words(["Mz_out"]) == "moment Mz at O"
    assert outputs_words(["Fx_out", "Mx_out"]) == "force Fx at O, moment Mx at O"
    assert outputs_words(["Va_b0_s2"]) == "Va_b0_s2"  # not an output at O: as given


def test_one_vocabulary_for_the_axial_modes_in_the_api_and_the_reports(paper_system) -> None:
    # the type a result carries is the report's words, snake-cased; the names of 0.1.0
    # are read as aliases; the wheel's coordinates z and gamma carry the same words
    from wheeliso import modal
    from wheeliso.analysis.modal import MODE_TYPE_ALIASES, mode_type
    from wheeliso.models.dof_words import dof_words

    types = modal(paper_system).types
    assert "axial_translation" in types and "axial_rotation" in types
    assert not {"axial", "torsional"} & set(types)
    for t in ("axial_translation", "axial_rotation"):
        assert MODE_TYPE_NAMES[t] == t.replace("_", " ")
    assert MODE_TYPE_ALIASES == {"axial": "axial_translation", "torsional": "axial_rotation"}
    assert (mode_type("torsional"), mode_type("axial"), mode_type("forward")) == (
        "axial_rotation", "axial_translation", "forward")
    assert mode_type_name("torsional") == "axial rotation"  # an old name still reads
    assert dof_words("z") == "wheel, axial translation along z"
    assert dof_words("gamma") == "wheel, axial rotation about z"
