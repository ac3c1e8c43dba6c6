"""A mount set's 6x6 stiffness by rigid-body transformation, against closed forms and the
strut Jacobian (an axial-only mount is a strut: a different derivation of the same sum)."""

from __future__ import annotations

import numpy as np
import pytest

from wheeliso.errors import InputError
from wheeliso.fe.mount_set import Mount, axial_shear, mount_set_stiffness
from wheeliso.fe.strut_geometry import cubic, strut_stiffness


def _frame_with_z(n: np.ndarray) -> np.ndarray:
    z = n / np.linalg.norm(n)
    x = np.cross([0.3, 0.9, 0.1], z)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def test_four_corner_mounts_give_the_hand_derived_stiffness():
    a, b, h, ka, ks = 0.08, 0.05, 0.03, 3e5, 1e5
    mounts = tuple(Mount(position=np.array([sx * a, sy * b, -h]), frame=np.eye(3),
                         stiffness=axial_shear(ka, ks))
                   for sx in (1, -1) for sy in (1, -1))
    K = mount_set_stiffness(mounts, (0.0, 0.0, 0.0)).real
    # by hand, plate motion about P, mounts a height h below it: a rotation theta_y moves
    # each mount top by -h theta_y in x (shear), theta_x by +h theta_x in y
    expected = np.zeros((6, 6))
    expected[0, 0] = expected[1, 1] = 4 * ks
    expected[2, 2] = 4 * ka
    expected[3, 3] = 4 * (ka * b**2 + ks * h**2)
    expected[4, 4] = 4 * (ka * a**2 + ks * h**2)
    expected[5, 5] = 4 * ks * (a**2 + b**2)
    expected[0, 4] = expected[4, 0] = -4 * ks * h
    expected[1, 3] = expected[3, 1] = 4 * ks * h
    np.testing.assert_allclose(K, expected, rtol=1e-12, atol=1e-9)


def test_axial_mounts_on_the_struts_lines_equal_the_strut_jacobian():
    struts = cubic(edge_m=0.2, strut_length_m=0.1, centre_m=(0.0, 0.0, 0.05))
    p = np.array([0.01, 0.02, 0.12])
    mounts = tuple(Mount(position=t, frame=_frame_with_z(n), stiffness=axial_shear(4e5, 0))
                   for t, n in zip(struts.top, struts.directions, strict=True))
    np.testing.assert_allclose(mount_set_stiffness(mounts, p).real,
                               strut_stiffness(struts, 4e5, p), rtol=1e-10, atol=1e-6)


def test_a_loss_factor_scales_the_whole_stiffness():
    eta = 0.15
    ms = [Mount(position=np.array([0.1 * np.cos(t), 0.1 * np.sin(t), -0.02]),
                frame=_frame_with_z(np.array([np.cos(t), np.sin(t), 1.0])),
                stiffness=axial_shear(3e5, 1e5)) for t in (0.0, 2.1, 4.2)]
    lossy = [Mount(position=m.position, frame=m.frame, stiffness=m.stiffness * (1 + 1j * eta))
             for m in ms]
    np.testing.assert_allclose(mount_set_stiffness(tuple(lossy), (0, 0, 0)),
                               (1 + 1j * eta) * mount_set_stiffness(tuple(ms), (0, 0, 0)),
                               rtol=1e-12, atol=1e-9)  # entries zero by round-off: 1e-11 N


def test_bad_mounts_are_refused():
    with pytest.raises(InputError, match="rotation"):
        Mount(position=np.zeros(3), frame=np.diag([1.0, 1.0, -1.0]),
              stiffness=axial_shear(1e5, 1e5))
    with pytest.raises(InputError, match="dissipate"):
        Mount(position=np.zeros(3), frame=np.eye(3), stiffness=axial_shear(1e5 - 1e4j, 1e5))
