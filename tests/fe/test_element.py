"""The 3-D Euler-Bernoulli frame element against closed forms."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla

from wheeliso.errors import InputError
from wheeliso.fe import STEEL, ElementProperties, FrameMesh, RectangularSection
from wheeliso.fe.assembly import assemble, constrain

SEC = RectangularSection(width=0.010, thickness=0.0015)
L = 0.2


def cantilever(n: int, section: RectangularSection = SEC, length: float = L,
               direction: tuple[float, float, float] = (1.0, 0.0, 0.0),
               reference: tuple[float, float, float] = (0.0, 1.0, 0.0)) -> FrameMesh:
    """n elements from the origin along ``direction``, node 0 clamped."""
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    nodes = np.outer(np.linspace(0.0, length, n + 1), d)
    elems = np.column_stack([np.arange(n), np.arange(1, n + 1)])
    return FrameMesh(nodes=nodes, elements=elems, reference=np.tile(reference, (n, 1)),
                     props=ElementProperties.uniform(section, STEEL, n), clamped=(0,))


def tip_response(mesh: FrameMesh, load: np.ndarray) -> np.ndarray:
    K, _ = assemble(mesh)
    cf = constrain(mesh)
    Kq = (cf.T.T @ K @ cf.T).toarray()
    f = np.zeros(Kq.shape[0])
    f[-6:] = load
    return np.linalg.solve(Kq, f)[-6:]


E, G = STEEL.E, STEEL.G
EIy, EIz = E * SEC.Iy, E * SEC.Iz


@pytest.mark.parametrize("n", [1, 3])
def test_cantilever_statics_closed_forms(n: int) -> None:
    m = cantilever(n)
    P, Mo = 2.0, 0.3
    # Tip force along local y (width): v = PL^3/(3 EIz), rz = PL^2/(2 EIz) (beam tables)
    u = tip_response(m, np.array([0, P, 0, 0, 0, 0]))
    assert u[1] == pytest.approx(P * L**3 / (3 * EIz), rel=1e-10)
    assert u[5] == pytest.approx(P * L**2 / (2 * EIz), rel=1e-10)
    # Tip force along local z (thickness): w = PL^3/(3 EIy), ry = -PL^2/(2 EIy) (ry = -dw/dx)
    u = tip_response(m, np.array([0, 0, P, 0, 0, 0]))
    assert u[2] == pytest.approx(P * L**3 / (3 * EIy), rel=1e-10)
    assert u[4] == pytest.approx(-P * L**2 / (2 * EIy), rel=1e-10)
    # Tip moment about z: v = ML^2/(2 EIz), rz = ML/EIz
    u = tip_response(m, np.array([0, 0, 0, 0, 0, Mo]))
    assert u[1] == pytest.approx(Mo * L**2 / (2 * EIz), rel=1e-10)
    assert u[5] == pytest.approx(Mo * L / EIz, rel=1e-10)
    # Tip moment about y: ry = ML/EIy, w = -ML^2/(2 EIy)
    u = tip_response(m, np.array([0, 0, 0, 0, Mo, 0]))
    assert u[4] == pytest.approx(Mo * L / EIy, rel=1e-10)
    assert u[2] == pytest.approx(-Mo * L**2 / (2 * EIy), rel=1e-10)
    # Axial EA/L and torsion GJ/L
    u = tip_response(m, np.array([P, 0, 0, Mo, 0, 0]))
    assert u[0] == pytest.approx(P * L / (E * SEC.area), rel=1e-10)
    assert u[3] == pytest.approx(Mo * L / (G * SEC.J), rel=1e-10)


def test_oblique_element_same_flexibility() -> None:
    # An element along (1, 2, 2)/3 with its width along the horizontal normal has the same
    # axial and bending flexibility as the x-aligned one (rotation of the closed form).
    d = np.array([1.0, 2.0, 2.0]) / 3.0
    ref = np.cross([0.0, 0.0, 1.0], d)
    ey = ref / np.linalg.norm(ref)
    m = cantilever(2, direction=tuple(d), reference=tuple(ey))
    P = 1.0
    u = tip_response(m, np.r_[P * ey, 0, 0, 0])
    assert u[:3] @ ey == pytest.approx(P * L**3 / (3 * EIz), rel=1e-10)
    u = tip_response(m, np.r_[P * d, 0, 0, 0])
    assert u[:3] @ d == pytest.approx(P * L / (E * SEC.area), rel=1e-10)


def _cantilever_frequencies(n: int) -> np.ndarray:
    sq = RectangularSection(0.004, 0.004)  # square: both planes alike, L/b = 50
    m = cantilever(n, section=sq)
    K, M = assemble(m)
    cf = constrain(m)
    Kq = (cf.T.T @ K @ cf.T).toarray()
    Mq = (cf.T.T @ M @ cf.T).toarray()
    w2 = sla.eigh(Kq, Mq, eigvals_only=True, subset_by_index=(0, 5))
    return np.sqrt(w2[::2])  # degenerate pairs: one per bending mode


def test_cantilever_frequencies_converge_at_rate_h4() -> None:
    sq = RectangularSection(0.004, 0.004)
    # omega_i = (beta_i L)^2 sqrt(EI / (rho A L^4)), beta_i L = 1.8751, 4.6941, 7.8548
    # (Blevins, Formulas for natural frequency and mode shape, Table 8-1)
    beta_l = np.array([1.87510407, 4.69409113, 7.85475744])
    exact = beta_l**2 * np.sqrt(E * sq.Iy / (STEEL.density * sq.area * L**4))
    ns = np.array([4, 8, 16])
    err = np.array([np.abs(_cantilever_frequencies(n) - exact) / exact for n in ns])
    assert np.all(err[-1] < 1e-4)
    assert np.all(err[0] > 0)  # consistent mass: upper bounds (Rayleigh-Ritz)
    for i in range(3):
        slope = np.polyfit(np.log(L / ns), np.log(err[:, i]), 1)[0]
        # consistent-mass cubic Hermite: frequency error O(h^4) (Strang & Fix, 1973, ch. 6)
        assert slope == pytest.approx(4.0, abs=0.25), (i, slope, err[:, i])


def test_reference_vector_parallel_to_axis_is_rejected() -> None:
    m = cantilever(1, reference=(1.0, 0.0, 0.0))
    with pytest.raises(InputError, match="reference vector"):
        assemble(m)
