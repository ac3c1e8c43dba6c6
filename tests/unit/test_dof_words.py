"""Plain words for coordinate names: each letter of each pattern mapped to its motion."""

from __future__ import annotations

import pytest

from wheeliso.models.dof_words import dof_words
from wheeliso.models.system import ROTOR_DOF_NAMES


@pytest.mark.parametrize(("name", "words"), [
    ("n1_ux", "plate centre, x translation"), ("n1_uy", "plate centre, y translation"),
    ("n1_uz", "plate centre, z translation"), ("n1_rx", "plate centre, tilt about x"),
    ("n1_ry", "plate centre, tilt about y"), ("n1_rz", "plate centre, rotation about z"),
    ("n12_uy", "node 12, y translation"), ("n10_rz", "node 10, rotation about z"),
    ("x", "wheel, x translation"), ("alpha", "wheel, tilt about x"),
    ("beta", "wheel, tilt about y"), ("gamma", "wheel, axial rotation about z"),
    ("alpha_f", "flywheel on its bearing, tilt about x"),
    ("z_f", "flywheel on its bearing, axial translation along z"),
    ("q7", "q7"), ("n1_qq", "n1_qq"), ("gamma_f",
     "flywheel on its bearing, axial rotation about z"),
])
def test_each_name_in_words(name, words):
    assert dof_words(name) == words


def test_every_rotor_coordinate_has_words():
    assert all(dof_words(n) != n for n in ROTOR_DOF_NAMES)
