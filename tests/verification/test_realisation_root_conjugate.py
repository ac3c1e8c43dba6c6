"""A realisation's refined crossing where Newton reaches the conjugate eigenvalue
(analysis/critical_refine._root_between): the shape returned is the mode's of the
eigenvalue in the upper half-plane, not its conjugate's, whose whirl is the other way.

The branch is started at the conjugate of its mode at both ends of a bracket, so that
Newton lands in the lower half-plane; the reference is numpy's ``eig`` of the first-order
form of every coordinate (physical and internal) at the root, built here from the
matrices: its eigenvector of the eigenvalue nearest ``i k |W|``, physical rows."""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np

from wheeliso import ElasticSupport, RigidBody, Wheel, campbell, critical_speeds
from wheeliso import reduced_model as reduced
from wheeliso.analysis.critical_refine import _root_between
from wheeliso.analysis.nonlinear_modes import pencil
from wheeliso.fe.viscoelastic import FractionalDerivative
from wheeliso.models.moduli import Modulus, ModulusTerm
from wheeliso.models.realisation import realise
from wheeliso.pipeline.time_domain import realisation_band


def _realised():
    # tests/verification/test_realisation_critical_types.py's CASES[2] (a random design)
    wheel = Wheel(flywheel=RigidBody(3.148, (0.08786, 0.08786, 0.01644), name="flywheel"),
                  base=RigidBody(0.7904, (0.0456, 0.01301, 0.0409), name="base"))
    k = [7.704e+04, 2.313e+04, 3.864e+05, 14.85, 1074, 348.9]
    s = reduced(wheel, ElasticSupport.proportional(k, h_AS=0.06106, h_AF=0.03783,
                                                   h_AO=0.1477, beta=0.0))
    K = np.asarray(s.K, dtype=float)
    material = FractionalDerivative(E_0=1.0e6, E_inf=1.814e6, tau=0.00012, alpha=0.8777)
    term = ModulusTerm(K=0.6191 * K, modulus=Modulus(
        material, float(material.modulus(10.0).real), "pad"))
    s = replace(s, K=(1 - 0.6191) * K, moduli=(term,))
    grid = np.linspace(-799.5, 799.5, 9)
    lo, hi = realisation_band(s, grid, (1.0,))
    return realise(s, f_min_hz=lo, f_max_hz=hi)[0], grid


def _mode(system, speed, f):
    """Eigenvalue nearest ``i f`` of the full first-order form at ``speed`` and its
    physical rows."""
    M, C, K, G = (np.asarray(a, dtype=float) for a in (system.M, system.C, system.K,
                                                        system.G1))
    n = M.shape[0]
    Mi = np.linalg.inv(M)
    lam, vec = np.linalg.eig(np.block([[np.zeros((n, n)), np.eye(n)],
                                       [-Mi @ K, -Mi @ (C + speed * G)]]))
    j = int(np.argmin(np.abs(lam - 1j * f)))
    phys = np.setdiff1d(np.arange(n), np.asarray(system.internal_dofs))
    return complex(lam[j]), vec[:n, j][phys]


def test_a_root_reached_at_the_conjugate_has_the_upper_half_plane_shape():
    system, grid = _realised()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        found = [c for c in critical_speeds(system, campbell(system, grid))
                 if c.refined and c.speed > 0 and c.mode_type in ("forward", "backward")]
    assert found
    p = pencil(system)
    assert p is not None
    for c in found:
        lo, hi, f = 0.995 * c.speed, 1.005 * c.speed, c.order * c.speed
        ends = [_mode(system, s, c.order * s) for s in (lo, hi)]
        start, end = ((lam.conjugate(), x.conj()) for lam, x in ends)
        got = _root_between(p, lo, hi, start, end, c.order)
        assert got is not None
        root, x = got
        assert abs(root - c.speed) <= 1e-5
        lam, v = _mode(system, root, f)
        assert abs(lam.imag - f) < 1e-4
        mac = abs(np.vdot(v, x)) ** 2 / (np.vdot(v, v).real * np.vdot(x, x).real)
        assert mac > 1 - 1e-8, (c, mac)
