"""ModalStructure: every field checked when the object is made, one-line errors."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from wheeliso.errors import InputError
from wheeliso.structure.modal_model import (
    MASS_NORMALISATION_TOL,
    MAX_MODES,
    MAX_NODES,
    ModalStructure,
)


def _fields(**over: Any) -> dict[str, Any]:
    n, nn = 3, 2
    rng = np.random.default_rng(1)
    base: dict[str, Any] = dict(
        name="toy", frequencies_hz=np.array([0.0, 12.0, 40.0]),
        damping_ratios=np.array([0.0, 0.01, 0.02]), node_names=("101", "payload"),
        node_positions_m=np.zeros((nn, 3)), shapes=rng.normal(size=(nn, 6, n)),
        interface_nodes=("101",), output_nodes=("payload",))
    base.update(over)
    return base


def test_valid_structure_is_read_only_and_indexed() -> None:
    s = ModalStructure(**_fields(generalised_masses=np.ones(3)))
    assert s.n_modes == 3 and s.n_nodes == 2
    np.testing.assert_array_equal(s.node_shape("payload"), s.shapes[1])
    with pytest.raises(ValueError):
        s.shapes[0, 0, 0] = 1.0  # frozen arrays


# (field overrides, words the one-line error must hold)
BAD = [
    (dict(name=""), "name"),
    # the label rule (wheeliso.user_text.check_text): it labels CSV rows and reports
    (dict(name="=SUM(A1)"), "ModalStructure name = '=SUM(A1)' starts with '='"),
    (dict(name="@bus"), "ModalStructure name = '@bus' starts with '@'"),
    (dict(name="bus\x1b[31m"), "ModalStructure name must be one printable line"),
    (dict(frequencies_hz=np.array([0.0, -1.0, 40.0])), "frequencies_hz[1] = -1.0"),
    (dict(frequencies_hz=np.array([0.0, 40.0, 12.0])), "ascending"),
    (dict(frequencies_hz=np.array([0.0, np.nan, 40.0])), "frequencies_hz[1] = nan"),
    (dict(frequencies_hz=np.zeros(MAX_MODES + 1)), "MAX_MODES"),
    (dict(damping_ratios=np.array([0.0, 1.0, 0.1])), "damping_ratios[1] = 1.0"),
    (dict(damping_ratios=np.array([0.0, -0.1, 0.1])), "damping_ratios[1] = -0.1"),
    (dict(damping_ratios=np.zeros(2)), "damping_ratios must have shape (3,)"),
    (dict(node_names=("101", "101")), "given twice"),
    (dict(node_names=("101", "a b")), "no node name"),
    (dict(node_names=tuple(str(i) for i in range(MAX_NODES + 1))), "MAX_NODES"),
    (dict(node_positions_m=np.zeros((2, 2))), "node_positions_m must have shape (2, 3)"),
    (dict(shapes=np.zeros((2, 6, 2))), "shapes must have shape (2, 6, 3)"),
    (dict(shapes=np.full((2, 6, 3), np.inf)), "shapes[0,0,0] = inf"),
    (dict(interface_nodes=("999",)), "interface_nodes: node '999' is not in node_names"),
    (dict(interface_nodes=()), "interface_nodes is empty"),
    (dict(output_nodes=("x",)), "output_nodes: node 'x' is not in node_names"),
    (dict(generalised_masses=np.array([1.0, 1.0, 1000.0])), "generalised_masses[2] = 1000.0"),
    (dict(generalised_masses=np.ones(2)), "generalised_masses must have shape (3,)"),
    (dict(residual_flexibility=np.zeros((5, 5))), "residual_flexibility must have shape"),
    (dict(residual_flexibility=np.diag([1.0, -1, 1, 1, 1, 1])), "positive semi-definite"),
    (dict(residual_flexibility=np.triu(np.ones((6, 6)))), "not symmetric"),
]


@pytest.mark.parametrize(("over", "words"), BAD, ids=[w for _, w in BAD])
def test_bad_field_is_a_one_line_error(over: dict[str, Any], words: str) -> None:
    with pytest.raises(InputError) as e:
        ModalStructure(**_fields(**over))
    assert words in str(e.value) and "\n" not in str(e.value)


def test_mass_normalisation_tolerance_edge() -> None:
    """Inside the tolerance is accepted (single-precision round-off), outside refused."""
    ok = 1.0 + 0.5 * MASS_NORMALISATION_TOL
    ModalStructure(**_fields(generalised_masses=np.array([1.0, ok, 1.0])))
    with pytest.raises(InputError, match="not mass-normalised"):
        ModalStructure(**_fields(
            generalised_masses=np.array([1.0, 1.0 + 2 * MASS_NORMALISATION_TOL, 1.0])))


def test_unknown_node_is_named() -> None:
    s = ModalStructure(**_fields())
    with pytest.raises(InputError, match="no node 'nope'"):
        s.node_shape("nope")
