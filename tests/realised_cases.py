"""Random viscoelastic designs of the realisation sweeps, written once for the tests of
tests/verification (the critical speeds' types, the coarse tracking, the conjugate root):
a case row made into a realised system and its 9-speed grid, and the first-order
eigensolution of every coordinate that the tests take as the independent reference."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from wheeliso import ElasticSupport, RigidBody, Wheel
from wheeliso import reduced_model as reduced
from wheeliso.fe.viscoelastic import FractionalDerivative
from wheeliso.models.moduli import Modulus, ModulusTerm
from wheeliso.models.realisation import realise
from wheeliso.pipeline.time_domain import realisation_band


def realised(case):
    """``case`` (flywheel mass, It, Ip; base mass, inertias; support stiffnesses (3 N/m,
    3 N m/rad); h_AS, h_AF, h_AO [m]; the material's share of the stiffness; its
    E_inf / E_0, tau [s], alpha; top speed W [rad/s]) realised, and its grid of 9 speeds
    from -W to W."""
    mf, it, ip, mb, bx, by, bz, *k = case[:13]
    h_as, h_af, h_ao, share, ratio, tau, alpha, top = case[13:]
    wheel = Wheel(flywheel=RigidBody(mf, (it, it, ip), name="flywheel"),
                  base=RigidBody(mb, (bx, by, bz), name="base"))
    s = reduced(wheel, ElasticSupport.proportional(k, h_AS=h_as, h_AF=h_af, h_AO=h_ao,
                                                   beta=0.0))
    K = np.asarray(s.K, dtype=float)
    material = FractionalDerivative(E_0=1.0e6, E_inf=ratio * 1.0e6, tau=tau, alpha=alpha)
    term = ModulusTerm(K=share * K, modulus=Modulus(material,
                                                    float(material.modulus(10.0).real), "pad"))
    s = replace(s, K=(1 - share) * K, moduli=(term,))
    grid = np.linspace(-top, top, 9)
    lo, hi = realisation_band(s, grid, (1.0,))
    return realise(s, f_min_hz=lo, f_max_hz=hi)[0], grid


def first_order_eig(system, speed):
    """numpy's ``eig`` of the first-order form of every coordinate at ``speed``: the
    eigenvalues and the displacement rows of their vectors."""
    M, C, K, G = (np.asarray(a, dtype=float) for a in (system.M, system.C, system.K,
                                                        system.G1))
    n = M.shape[0]
    Mi = np.linalg.inv(M)
    lam, vec = np.linalg.eig(np.block([[np.zeros((n, n)), np.eye(n)],
                                       [-Mi @ K, -Mi @ (C + speed * G)]]))
    return lam, vec[:n]
