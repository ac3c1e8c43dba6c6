"""Controllability rank and PBH test (Zhou & Li 2012, Eqs. 30-33) on textbook cases."""

from __future__ import annotations

import control
import numpy as np
import pytest

from wheeliso.control.study.controllability import controllability, controllability_rank
from wheeliso.errors import InputError
from wheeliso.models.system import SecondOrderSystem


def _chain(n_mass: int, B) -> SecondOrderSystem:
    """Fixed-fixed chain of equal masses m = 1 and springs k = 100 (n_mass + 1 springs)."""
    K = 100.0 * (2 * np.eye(n_mass) - np.eye(n_mass, k=1) - np.eye(n_mass, k=-1))
    B = np.asarray(B, dtype=float).reshape(n_mass, -1)
    return SecondOrderSystem.build(
        M=np.eye(n_mass), K=K, C=0.01 * K, dofs=[f"m{i + 1}" for i in range(n_mass)],
        B=B, inputs=[f"u{j}" for j in range(B.shape[1])],
    )


def test_two_mass_chain_symmetric_actuator_misses_antisymmetric_mode():
    # ground-k-m-k-m-k-ground, modes [1, 1]/sqrt2 (10 rad/s) and [1, -1]/sqrt2
    # (sqrt(300) rad/s); equal forces on both masses are orthogonal to [1, -1]:
    # rank 2 of 4, mode 2 uncontrollable (textbook, e.g. Preumont 2011, ch. on PBH).
    rep = controllability(_chain(2, [1.0, 1.0]), 0.0, n_modes=2)
    assert (rep.rank, rep.n_states) == (2, 4)
    assert rep.uncontrollable_modes == (rep.modes[1].name,)
    assert rep.modes[1].name.startswith("mode 2 (2.757 Hz")  # sqrt(300)/(2 pi) = 2.7566 Hz
    # one force on one mass reaches both modes
    assert controllability(_chain(2, [1.0, 0.0]), 0.0, n_modes=2).full_rank


def test_three_mass_chain_actuator_at_the_node_of_mode_2():
    # fixed-fixed 3-mass chain: mode 2 = [1, 0, -1]/sqrt2 has its node at the middle mass,
    # so a force on the middle mass cannot excite it: rank 4 of 6.
    rep = controllability(_chain(3, [0.0, 1.0, 0.0]), 0.0, n_modes=3)
    assert rep.rank == 4 and rep.n_states == 6
    assert [m.name.split(" (")[0] for m in rep.modes if not m.controllable] == ["mode 2"]
    assert rep.summary().startswith("rank 4 of 6; uncontrollable: mode 2")


def _six_dof(speed_dependent: bool = True):
    # Decoupled 6-dof rigid body on springs, like the paper's reduced model: x, y, z,
    # alpha, beta, gamma with distinct frequencies, gyroscopic alpha-beta coupling
    # (G1[3,4] = Ifz, Zhou & Li Eq. 7). Actuators reach x, y, z, alpha, beta, never gamma
    # (the paper's axial rotation, which no bending actuator touches).
    m = np.diag([3.0, 3.0, 3.0, 0.035, 0.035, 0.04])
    k = np.diag([9e3, 9e3, 1.1e4, 250.0, 250.0, 140.0])
    G1 = np.zeros((6, 6))
    G1[3, 4], G1[4, 3] = 0.04, -0.04
    B = np.zeros((6, 5))
    B[:5, :5] = np.eye(5)
    B[0, 4] = 0.5  # some cross-coupling does not matter
    return SecondOrderSystem.build(
        M=m, K=k, C=1e-4 * m + 1e-4 * k, G1=G1 if speed_dependent else None,
        dofs=["x", "y", "z", "alpha", "beta", "gamma"], B=B,
        inputs=[f"a{i}" for i in range(5)],
    )


@pytest.mark.parametrize("speed", [0.0, 681 * 2 * np.pi / 60])
def test_decoupled_axial_rotation_gives_rank_10_of_12(speed):
    # Zhou & Li (2012) Eq. (32): rank 10 < 12, the axial rotation mode is not controllable.
    rep = controllability(_six_dof(), speed)
    assert (rep.rank, rep.n_states) == (10, 12)
    assert len(rep.uncontrollable_modes) == 1
    assert rep.uncontrollable_modes[0].endswith("wheel, axial rotation about z)")
    # singular-value gap: the 2 lost directions are round-off, the 10 kept are not
    assert rep.singular_values[9] > 1e3 * rep.tol > 1e3 * rep.singular_values[10]


def test_rank_agrees_with_python_control_on_a_well_scaled_case():
    # python-control's ctrb + numpy matrix_rank on a unit-scaled random system (peer code).
    rng = np.random.default_rng(4)
    A = rng.standard_normal((6, 6))
    B = rng.standard_normal((6, 1))
    r, _, _ = controllability_rank(A, B)
    assert r == np.linalg.matrix_rank(control.ctrb(A, B)) == 6
    B2 = np.zeros((6, 1))
    A2 = np.diag([-1.0, -2, -3, -4, -5, -6])
    B2[:4, 0] = 1.0
    assert controllability_rank(A2, B2)[0] == 4


def test_bad_mode_count():
    with pytest.raises(InputError, match="n_modes"):
        controllability(_six_dof(), 0.0, n_modes=7)
