"""A disturbance defined here, outside wheeliso, run through the whole pipeline.

``AxialHarmonic`` is a pure axial force ``Fz(t) = Re(F0 e^{i h W t})`` at the wheel CoM.
It touches no wheeliso source file: it only satisfies the ``Disturbance`` protocol.

Closed form of its transmitted force (reduced model, Zhou & Li 2012 Eq. 7). The dofs
are ``x1 = [x, y, z, alpha, beta, gamma]`` at the wheel CoM P1. The support point S lies
on the spin axis at ``h1 = h_AS + h_AF`` below P1, so its displacement is
``u_S = u_P1 + theta x (0, 0, -h1)``, whose z component is ``z`` alone (a cross product
with a vector along z has no z component): the axial spring ``kz`` and damper ``cz`` at
S see only ``z``. ``M1 = diag(m, m, m, Ix, Iy, Iz)`` with ``m = mf + mb`` (the whole
wheel, flywheel and base, rides on the support; models/six_dof.py builds
``M1 = diag([wheel.mass] * 3 + ...)``), and the gyroscopic matrix couples only
alpha and beta. So z obeys the single-dof oscillator

    m z'' + cz z' + kz z = Fz,    Z = F0 / (kz - m w^2 + i w cz),   w = h W,

and the force through the support, moved from S to O without changing a force
component, is ``Fz_out = kz z + cz z'``:

    |Fz_out| = |F0 (kz + i w cz) / (kz - m w^2 + i w cz)|.

Its undamped natural frequency is ``wn = sqrt(kz / m)``; the damped one
``wd = wn sqrt(1 - zeta^2)``, ``zeta = cz / (2 sqrt(kz m))``. The line ``omega = h W``
crosses it at ``W = wd / h``.

Numbers: the paper's MWA and support (Table 1 and section 3.3.1; wheeliso's
``zhou_li_2012``): ``m = 4 + 2 = 6 kg``, ``kz = 46056 N/m``, ``cz = 1e-4 s * kz`` (the
built-in design's stiffness-proportional damping).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pytest
from numpy.typing import ArrayLike

from wheeliso import (
    AnalysisSettings,
    Disturbance,
    Harmonic,
    Imbalance,
    Wheel,
    analyze_design,
    disturbance_response,
    zhou_li_2012,
)
from wheeliso.analysis.critical import XTOL

M, KZ = 6.0, 46056.0
CZ = 1e-4 * KZ
F0 = 0.5  # N (the paper's Fig. 13 axial harmonic amplitude)


@dataclass(frozen=True)
class AxialHarmonic:
    """``Fz = F0`` at harmonic ``order`` of the spin speed (a test-only disturbance)."""

    amplitude: float = F0
    order: float = 2.0
    name: str = "axial_2x"
    description: str = "axial force at 2 x spin"

    def harmonics(self, wheel: Wheel, speeds: ArrayLike) -> tuple[Harmonic, ...]:
        n = np.atleast_1d(np.asarray(speeds, dtype=float)).size
        return (Harmonic(order=self.order, phasors={"Fz": np.full(n, self.amplitude + 0j)}),)


def _fz_out(w: np.ndarray, f0: float = F0) -> np.ndarray:
    """|Fz_out| of the single-dof oscillator at excitation frequency w (module docstring)."""
    return np.abs(f0 * (KZ + 1j * w * CZ) / (KZ - M * w**2 + 1j * w * CZ))


@pytest.fixture(scope="module")
def analysis():
    design = replace(zhou_li_2012(), disturbances=(Imbalance("static"), Imbalance("dynamic"),
                                                   Imbalance("combined"), AxialHarmonic()))
    return analyze_design(design, AnalysisSettings(n_speeds=601))


def test_the_test_disturbance_satisfies_the_protocol():
    assert isinstance(AxialHarmonic(), Disturbance)


def test_pipeline_response_matches_the_axial_closed_form(analysis):
    resp = analysis.responses["axial_2x"]
    assert resp.orders == (2.0,) and resp.description == "axial force at 2 x spin"
    W = resp.speeds
    h = resp.harmonic(2.0)
    np.testing.assert_allclose(h.frequencies, 2.0 * W, rtol=0, atol=0)
    np.testing.assert_allclose(resp.amplitude("Fz_out"), _fz_out(2.0 * W), rtol=1e-9)
    # decoupled: no radial force, no moment at O (Fz acts on the spin axis)
    for name in ("Fx_out", "Fy_out", "Mx_out", "My_out", "Mz_out"):
        assert resp.amplitude(name).max() < 1e-12 * F0, name
    # the imbalance responses are still there, under their case names
    assert set(analysis.responses) == {"static", "dynamic", "combined", "axial_2x"}


def test_axial_crossing_on_the_twice_spin_line_is_excited(analysis):
    wn = np.sqrt(KZ / M)
    zeta = CZ / (2 * np.sqrt(KZ * M))
    wd = wn * np.sqrt(1 - zeta**2)
    axial2 = [c for c in analysis.critical if c.order == 2 and c.mode_type == "axial_translation"]
    assert len(axial2) == 1  # the pipeline searched omega = 2 W though settings ask k = 1
    c = axial2[0]
    assert c.speed == pytest.approx(wd / 2, abs=10 * XTOL)  # W = wd / h (docstring)
    assert c.excitations == ("axial_2x",)
    # the resonance speed was added to the response grid: the peak is resolved
    assert c.speed in analysis.responses["axial_2x"].speeds
    # the axial crossing of order 1 (W = wd) is on no line of this disturbance
    axial1 = [c for c in analysis.critical if c.order == 1 and c.mode_type == "axial_translation"]
    assert len(axial1) == 1 and axial1[0].excitations == ()


def test_imbalance_rule_is_unchanged(analysis):
    # imbalance: forward-whirl crossings of order 1 (radial ones without gyroscopic term)
    for crit in (analysis.critical, analysis.critical_no_gyro):
        for c in crit:
            assert ("combined" in c.excitations) == c.excited_by_imbalance, c
            assert ("static" in c.excitations) == c.excited_by_imbalance, c
    assert [c.mode_type for c in analysis.critical if c.excited_by_imbalance] == ["forward"]
    assert {c.mode_type for c in analysis.critical_no_gyro if c.excited_by_imbalance} == {
        "radial"}


def test_harmonics_of_one_frequency_superpose_and_others_add_magnitudes(paper_design,
                                                                        paper_system):
    # Re(F0 e^{2iWt}) + Re(F0 e^{-2iWt}) = 2 F0 cos(2Wt): one frequency, twice the force;
    # a third harmonic at 3W adds its own closed-form magnitude to the peak bound
    @dataclass(frozen=True)
    class Mixed:
        name: str = "mixed"
        description: str = "axial at +-2 and 3 x spin"

        def harmonics(self, wheel: Wheel, speeds: ArrayLike) -> tuple[Harmonic, ...]:
            n = np.atleast_1d(np.asarray(speeds)).size
            fz = {"Fz": np.full(n, F0 + 0j)}
            return (Harmonic(2.0, fz), Harmonic(-2.0, fz), Harmonic(3.0, fz))

    W = np.array([10.0, 20.0, 40.0, 300.0])
    resp = disturbance_response(paper_system, paper_design.wheel, Mixed(), W)
    assert resp.orders == (2.0, 3.0)
    np.testing.assert_allclose(resp.amplitudes("Fz_out"),
                               [_fz_out(2 * W, 2 * F0), _fz_out(3 * W)], rtol=1e-9)
    np.testing.assert_allclose(resp.amplitude("Fz_out"),
                               _fz_out(2 * W, 2 * F0) + _fz_out(3 * W), rtol=1e-9)
