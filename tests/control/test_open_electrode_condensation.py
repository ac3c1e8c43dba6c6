"""The open electrodes' stiffening of the laminated FE platform against the closed-form
static condensation of each electrode's charge (Zhou & Li 2012, Eq. 16).

With open electrodes (Q = 0) the electrical equation ``k^T q + kff V = 0`` of a layer
condenses to ``K_open = K_short + k k^T / kff``, one rank-one term per layer of every
electrode. Here ``k`` and ``kff`` come from the constitutive data alone, not from the
code's element loop: for a layer of width ``b``, thickness ``tp`` at signed arm ``z`` from
the laminate's neutral axis, on an electrode of total length ``Le``,

* charge per unit curvature: ``Q = e31 b z (theta_start - theta_end)`` (``D3 = e31 eps1``
  integrated over the electrode with ``eps1 = -z w''``), so ``k`` is ``e31 b z`` times the
  difference of the bending-plane slopes at the electrode's two ends (interior nodes
  cancel: Crawley & de Luis, AIAA J. 25(10), 1987); ``e31 = d31 cp`` (Eq. 12);
* ``kff = eps33_S b Le / tp`` with the permittivity at constant axial strain
  ``eps33_S = eps33_T - d31^2 cp`` (Eq. 12: the capacitance of a blocked layer).

The slope about the local width axis ``y`` (``theta = -r . e_y``, ``e_y`` the reference
vector of the element made normal to its axis: the documented convention of
wheeliso.fe.beam.rotation_matrices) is read from the nodal rotations ``u = X q``.
Unequal actuator and sensor thicknesses make every term distinct: ``kff_a != kff_s`` and
``z_a^2 != z_s^2`` (the neutral axis moves off the host mid-plane), so an electrode term
dropped or paired with the other layer's ``kff`` changes the difference.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from wheeliso.control.piezo import layers
from wheeliso.control.piezo.materials import DEFAULT_MATERIAL
from wheeliso.control.piezo.patches import Patch

TA, TS = 0.0004, 0.00015  # actuator (top) and sensor (bottom) thickness [m]


def _arms(tb: float, E: float) -> tuple[float, float]:
    """Signed arms of the actuator (top) and sensor (bottom) mid-planes from the
    modulus-weighted neutral axis: ``zn = sum E_i A_i z_i / sum E_i A_i``."""
    cp = DEFAULT_MATERIAL.cp
    za0, zs0 = (tb + TA) / 2, -(tb + TS) / 2
    zn = cp * (TA * za0 + TS * zs0) / (E * tb + cp * (TA + TS))
    return za0 - zn, zs0 - zn


def _slope_difference(mesh, X, elems) -> np.ndarray:  # noqa: ANN001
    """Row ``g`` with ``g @ q = theta_start - theta_end`` of the chain ``elems``."""
    n0, n1 = mesh.elements[elems[0], 0], mesh.elements[elems[-1], 1]
    ex = mesh.nodes[n1] - mesh.nodes[n0]
    ex /= np.linalg.norm(ex)
    ref = np.asarray(mesh.reference[elems[0]], dtype=float)
    ey = ref - (ref @ ex) * ex
    ey /= np.linalg.norm(ey)
    Xd = sp.csr_array(X)
    rot = [Xd[6 * int(n) + 3: 6 * int(n) + 6].toarray() for n in (n0, n1)]  # (3, nq)
    return np.asarray(ey @ rot[1] - ey @ rot[0])  # -(r0.ey) + (r1.ey)


def test_open_minus_short_is_the_condensed_charge_per_electrode(paper_control_fe) -> None:  # noqa: ANN001
    fe = paper_control_fe
    strip = fe.fe.platform
    tb, b, E = strip.thickness, strip.width, strip.material.E
    mat = DEFAULT_MATERIAL
    e31, eps_s = mat.d31 * mat.cp, mat.eps33_T - mat.d31**2 * mat.cp
    # one element each (2 elements per segment): a vertical beam lv1 and lv2
    patches = [Patch(0, 2, 0.0, 0.5), Patch(1, 4, 0.5, 1.0)]
    kw = dict(patches=patches, actuator_thickness=TA, sensor_thickness=TS)
    layers._TERMS.clear()
    K_open = sp.csr_array(layers.piezo_platform(fe, electrodes="open", **kw).system.K)
    K_short = sp.csr_array(layers.piezo_platform(fe, electrodes="short", **kw).system.K)
    got = (K_open - K_short).toarray()
    za, zs = _arms(tb, E)
    mesh = strip.mesh(master_height=fe.fe.h_AF)  # tagged mesh, nodes of fe.fe.mesh
    assert np.allclose(mesh.nodes, fe.fe.mesh.nodes)
    want = np.zeros_like(got)
    for p in patches:
        elems = np.flatnonzero((np.asarray(mesh.tags["beam"]) == p.beam)
                               & (np.asarray(mesh.tags["segment"]) == p.segment))
        elems = elems[:1] if p.start == 0.0 else elems[1:]  # the patch's one element
        assert elems.size == 1
        a, e = mesh.nodes[mesh.elements[elems[0]]]
        Le = float(np.linalg.norm(e - a))
        g = _slope_difference(mesh, X=fe.fe.expansion, elems=elems)
        for z, tp in ((za, TA), (zs, TS)):
            k = e31 * b * z * g
            want += np.outer(k, k) / (eps_s * b * Le / tp)
    # The entries of K on these dofs are ~9e3 and the terms ~2 (k31^2-sized against the
    # layers' share of EI): the difference of K_open and K_short keeps a round-off of
    # ~1e-16 * 9e3 ~ 1e-12, ~1e-12 of the terms; 1e-9 of the terms is ample (seen: 1.5e-14).
    scale = abs(want).max()
    K_here = abs(K_open.toarray()[want != 0]).max()
    assert 1e-5 * K_here < scale < 1e-2 * K_here  # a real term, not lost in round-off
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-9 * scale)
    # not vacuous: the two layers' terms differ (unequal kff and unequal arms squared)
    assert abs(za**2 / TA - zs**2 / TS) > 0.1 * za**2 / TA
    assert abs(TS / TA - 1.0) > 0.5 and abs(za**2 - zs**2) > 0.01 * za**2
