"""Mode tracking and whirl labels of the Campbell diagram."""

from __future__ import annotations

import numpy as np

from wheeliso import campbell, rpm


def test_tracking_keeps_branches_through_crossings(paper_system):
    # the backward branch w3 falls through the constant axial branch w5 near 2500 rpm;
    # sorting frequencies would swap them there. Tracked, the axial branch stays flat.
    diag = campbell(paper_system, rpm(np.linspace(0.0, 6000.0, 601)))
    assert sorted(diag.labels) == sorted(
        ["backward", "forward", "backward", "forward", "axial_translation", "axial_rotation"])
    f = diag.frequencies_hz
    axial = diag.labels.index("axial_translation")
    tors = diag.labels.index("axial_rotation")
    assert np.ptp(f[:, axial]) < 1e-9 * f[0, axial]
    assert np.ptp(f[:, tors]) < 1e-9 * f[0, tors]
    # every tracked whirl branch is monotonic: forward rise, backward fall
    for b, lab in enumerate(diag.labels):
        d = np.diff(f[:, b])
        if lab == "forward":
            assert np.all(d > 0)
        elif lab == "backward":
            assert np.all(d < 0)
    # the types along each branch agree with its label at every spinning speed
    assert np.all(diag.types[1:] == np.array(diag.labels)[None, :])


def test_negative_speeds_mirror_positive_ones(paper_system):
    # an RWA spinning backwards: same frequencies, whirl senses relative to the spin
    w = rpm(np.linspace(-3000.0, 3000.0, 301))
    diag = campbell(paper_system, w)
    f = diag.frequencies_hz
    np.testing.assert_allclose(np.sort(f[0]), np.sort(f[-1]), rtol=1e-10)
    assert sorted(diag.types[0]) == sorted(diag.types[-1])


def test_modal_drops_overdamped_modes():
    # Rayleigh C = bb K on two uncoupled dofs: zeta_i = bb w_i / 2 (closed form) gives
    # 0.005 for w = 1 rad/s and 5 (overdamped, no frequency) for w = 1000 rad/s
    from wheeliso import SecondOrderSystem, modal

    K = np.diag([1.0, 1.0e6])
    sys = SecondOrderSystem.build(M=np.eye(2), K=K, C=0.01 * K, dofs=("a", "b"))
    res = modal(sys, 0.0)
    assert res.eigenvalues.size == 1
    assert abs(res.damping_ratios[0] - 0.005) < 1e-12
    assert abs(res.frequencies_hz[0] - np.sqrt(1 - 0.005**2) / (2 * np.pi)) < 1e-12


def test_overdamped_modes_are_not_branches():
    # one heavily damped dof (zeta = 5, closed form bb w / 2) beside a rotor pair: the
    # Campbell diagram keeps only the vibrating branches, and no crossing appears at 0 rpm
    from wheeliso import SecondOrderSystem, critical_speeds

    K = np.diag([100.0, 100.0, 1.0e6])
    C = np.diag([0.0, 0.0, 0.01 * 1.0e6])
    G1 = np.zeros((3, 3))
    G1[0, 1], G1[1, 0] = 0.5, -0.5
    sys = SecondOrderSystem.build(M=np.eye(3), K=K, C=C, G1=G1, dofs=("a", "b", "c"))
    diag = campbell(sys, rpm(np.linspace(0.0, 3000.0, 101)))
    assert diag.n_branches == 2
    assert np.all(diag.frequencies_hz > 0)
    assert all(c.speed > 0 for c in critical_speeds(sys, diag))


def test_labels_are_the_most_common_type_and_ties_go_to_the_first_met():
    # codes index MODE_TYPES; branch 0: "backward" (1) three times, "forward" (0) once;
    # branch 1: a tie of two each, "axial_rotation" (4) met first, then "forward" (0)
    from wheeliso.analysis.campbell import _labels
    codes = np.array([[1, 4], [0, 0], [1, 4], [1, 0]])
    assert _labels(codes, np.array([1.0, 2.0, 3.0, 4.0])) == ("backward", "axial_rotation")
    # the speed at rest does not count when others spin: branch 1 is then "forward" (2 of 3)
    assert _labels(codes, np.array([0.0, 2.0, 3.0, 4.0]))[1] == "forward"


def test_kept_order_is_the_assignment_the_general_solver_finds():
    # the fast path (each mode's own column beats every other by the margin) must agree
    # with _assign (row-wise best matches or linear_sum_assignment) on every speed pair
    from wheeliso.analysis.campbell_tracking import UNIQUE_MARGIN, _assign, _kept
    rng = np.random.default_rng(7)
    cost = rng.uniform(-1.0, 0.0, (400, 5, 5))
    cost[:200] -= 2.0 * np.eye(5)  # clearly diagonal: the order is kept
    cost[200:300, 0, 1] = cost[200:300, 0, 0] - 0.5  # mode 0 prefers column 1
    cost[300:310] = -np.eye(5)  # the margin decides: just above it kept, at it not
    cost[300:305, 1, 2] = -1.0 + 2 * UNIQUE_MARGIN
    cost[305:310, 1, 2] = -1.0 + UNIQUE_MARGIN / 2
    keep = _kept(cost)
    cols = _assign(cost)
    assert keep[:200].all() and not keep[200:300].any()
    assert keep[300:305].all() and not keep[305:310].any()
    assert np.all(cols[keep] == np.arange(5))
