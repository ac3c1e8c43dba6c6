"""Complex moduli against closed forms and an independent transform (docs/isolators.md).

Sources: the standard linear solid is both the fractional model at alpha = 1 and a
one-arm Prony series (algebra); the fractional model's loss peak is Pritz's closed form
(J. Sound Vib. 195 (1996) 531-544, Eqs. for the four-parameter model); a Prony series'
complex modulus is i w times the Fourier transform of its relaxation modulus (linear
viscoelasticity), computed here by quadrature, independently of ``Prony.modulus``.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from wheeliso.errors import InputError
from wheeliso.fe.viscoelastic import (
    ConstantLoss,
    FractionalDerivative,
    Prony,
    fit_prony,
)


def test_fractional_model_at_alpha_one_is_the_one_arm_prony_series():
    fd = FractionalDerivative(E_0=2e6, E_inf=5e7, tau=3e-4, alpha=1.0)
    # (E_0 + E_inf s)/(1 + s) = E_0 + (E_inf - E_0) s/(1 + s), s = i w tau
    one_arm = Prony(E_inf=2e6, E_k=(4.8e7,), tau_k=(3e-4,))
    f = np.geomspace(0.01, 1e5, 50)
    np.testing.assert_allclose(fd.modulus(f), one_arm.modulus(f), rtol=1e-13)


def test_fractional_model_limits_and_its_loss_peak():
    E0, Ei, tau, a = 1e6, 1e8, 1e-3, 0.5
    fd = FractionalDerivative(E_0=E0, E_inf=Ei, tau=tau, alpha=a)
    assert fd.modulus(1e-9).real == pytest.approx(E0, rel=1e-3)  # (w tau)^0.5 = 1e-5.6
    assert fd.modulus(1e12).real == pytest.approx(Ei, rel=1e-3)
    f = np.geomspace(1e-2, 1e5, 400_001)
    e = fd.modulus(f)
    eta = e.imag / e.real
    # Pritz (1996): the peak loss factor and where it sits
    eta_max = (Ei - E0) * np.sin(a * np.pi / 2) / (
        2 * np.sqrt(E0 * Ei) + (E0 + Ei) * np.cos(a * np.pi / 2))
    w_peak = (E0 / Ei) ** (1 / (2 * a)) / tau
    assert eta.max() == pytest.approx(eta_max, rel=1e-9)  # flat at its maximum
    assert 2 * np.pi * f[np.argmax(eta)] == pytest.approx(w_peak, rel=1e-3)  # grid 4e-5


def test_prony_modulus_is_the_transform_of_its_relaxation():
    p = Prony(E_inf=1e6, E_k=(3e6, 5e5), tau_k=(2e-3, 5e-2))
    for f in (0.5, 8.0, 120.0):
        w = 2 * np.pi * f
        # E*(w) = E_inf + i w int_0^inf (E(t) - E_inf) e^{-i w t} dt
        re = quad(lambda t, w=w: (p.relaxation(np.array(t)) - 1e6) * np.cos(w * t), 0, 2.0,
                  limit=400)[0]
        im = quad(lambda t, w=w: (p.relaxation(np.array(t)) - 1e6) * -np.sin(w * t), 0, 2.0,
                  limit=400)[0]
        expected = 1e6 + 1j * w * (re + 1j * im)
        assert p.modulus(f) == pytest.approx(expected, rel=1e-6)


def test_passive_arms_dissipate_at_every_frequency():
    p = Prony(E_inf=1e6, E_k=(3e6, 0.0, 5e5), tau_k=(2e-3, 1e-2, 5e-2))
    assert np.all(p.modulus(np.geomspace(1e-3, 1e5, 200)).imag > 0)
    with pytest.raises(InputError, match=r"E_k\[1\]"):
        Prony(E_inf=1e6, E_k=(3e6, -1.0), tau_k=(2e-3, 1e-2))


@pytest.mark.parametrize("band", [(1.0, 1e3), (0.1, 1e4), (10.0, 100.0)])
def test_a_fitted_prony_series_holds_its_stated_error_off_its_grid(band):
    fd = FractionalDerivative(E_0=1e6, E_inf=1e8, tau=1e-3, alpha=0.5)
    fit = fit_prony(fd, f_min_hz=band[0], f_max_hz=band[1])
    f = np.exp(np.random.default_rng(3).uniform(*np.log(band), 2000))  # points it never saw
    err = np.abs(fit.prony.modulus(f) - fd.modulus(f)) / np.abs(fd.modulus(f))
    # the stated error is a maximum over a grid 4x finer than the fit's: between its
    # points the error curve is smooth, so a random point exceeds it by little
    assert err.max() <= 1.05 * fit.max_relative_error
    # two arms per decade fit a smooth fractional model to better than 1 % (docs)
    assert fit.max_relative_error < 0.01


def test_constant_loss_is_frequency_domain_only():
    with pytest.raises(InputError, match="no causal time-domain realisation.*fit_prony"):
        ConstantLoss(E=1e7, eta=0.2).prony()
    with pytest.raises(InputError, match="eta"):
        ConstantLoss(E=1e7, eta=-0.1)


def test_a_constant_loss_fit_reports_how_far_causality_keeps_it():
    """Kramers-Kronig: a loss eta > 0 forces E' to rise with frequency, by about
    (f_max/f_min)^(2 eta/pi); a fit to a constant E' and eta cannot match both, and says
    so with an error of the order of eta (it is never hidden)."""
    fit = fit_prony(ConstantLoss(E=1e7, eta=0.2), f_min_hz=1.0, f_max_hz=1e3)
    assert 0.05 < fit.max_relative_error < 0.5
    assert fit.prony.E_inf > 0  # a static stiffness stays
