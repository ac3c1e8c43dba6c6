"""``margins_at``: the loop margins and the disk margin at one speed on one plant and one
eigensolution of the closed loop (issue 28: the law comparison built both twice).

Sources: the closed forms of tests/control/test_laws_ppf_lqg.py (phase margin of
``L = b / (s + c)``: ``180 - atan(w_c / c)`` at ``w_c = sqrt(b^2 - c^2)``; a collocated
rate loop's disk margin is 2 (Seiler, Packard & Gahinet 2020); an unstable loop has none),
and, for the share itself, :func:`loop_margins` and :func:`disk_margin` called apart (the
comparison's calls before the share): equal to the bit, at a speed where the gyroscopic
coupling changes them (so a share made at another speed fails).
"""

from __future__ import annotations

import numpy as np
import pytest

from wheeliso.control.laws.law import VelocityFeedback
from wheeliso.control.laws.lqg import LQGDesign
from wheeliso.control.laws.margins import disk_margin, loop_margins, margins_at
from wheeliso.control.laws.ppf import PPFDesign
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.models.system import SecondOrderSystem

INPUTS = ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"]
OUTPUTS = ["Fx_out", "Fy_out", "Fz_out"]
#: Spin speed of the share checks [rad/s]: the whirl pair splits well apart there.
SPEED = 3.0


def test_closed_forms_through_margins_at():
    first = SecondOrderSystem.build(M=[[1.0]], K=[[0.0]], C=[[0.4]], dofs=["x"],
                                    B=np.zeros((1, 6)), inputs=INPUTS,
                                    Cd=np.ones((3, 1)), outputs=OUTPUTS)
    loops = FeedbackLoops(np.array([[1.0]]), np.array([[-0.5]]), ("p",))
    (m,), _ = margins_at(first, loops, VelocityFeedback(6.0), 0.0)
    wc = np.sqrt(3.0**2 - 0.4**2)  # beta = 6 * 0.5, c = 0.4
    assert m.phase_margin_deg == pytest.approx(180 - np.degrees(np.arctan(wc / 0.4)), rel=1e-9)
    rate = SecondOrderSystem.build(M=[[1.0]], K=[[25.0]], C=[[0.1]], dofs=["x"],
                                   B=np.zeros((1, 6)), inputs=INPUTS,
                                   Cd=np.ones((3, 1)), outputs=OUTPUTS)
    _, dm = margins_at(rate, loops, VelocityFeedback(4.0), 0.0)
    assert dm.alpha == pytest.approx(2.0, rel=1e-3) and dm.speed == 0.0
    _, bad = margins_at(rate, loops, VelocityFeedback(-1.0), 0.0)
    assert bad.alpha == 0.0


def _whirl():
    """Two dofs (x, y) coupled by spin, two collocated pairs, unequal stiffness."""
    system = SecondOrderSystem.build(
        M=np.diag([1.0, 1.2]), K=np.diag([25.0, 36.0]), C=0.02 * np.eye(2),
        G1=np.array([[0.0, 0.8], [-0.8, 0.0]]), dofs=["x", "y"], B=np.zeros((2, 6)),
        inputs=INPUTS, Cd=np.vstack([np.eye(2), np.zeros((1, 2))]), outputs=OUTPUTS)
    loops = FeedbackLoops(np.eye(2), -0.5 * np.array([[1.0, 0.2], [0.1, 1.0]]), ("a", "b"))
    return system, loops


@pytest.mark.parametrize(("design", "crossover"),
                         [(None, True), (PPFDesign(gain=0.2), True), (LQGDesign(), False)],
                         ids=["velocity", "ppf", "lqg"])
def test_margins_at_is_the_two_computed_apart(design, crossover):
    system, loops = _whirl()
    law = (VelocityFeedback(2.0) if design is None
           else design.design(system, loops, SPEED))
    margins, disk = margins_at(system, loops, law, SPEED)
    assert margins == loop_margins(system, loops, law, SPEED)
    assert disk == disk_margin(system, loops, law, SPEED)
    assert disk.speed == SPEED and disk.alpha > 0
    # the speed matters here: margins made at rest differ
    rest = margins_at(system, loops, law, 0.0)
    assert (rest[1].alpha, rest[1].frequency_hz) != (disk.alpha, disk.frequency_hz)
    # the LQG loops here have no gain crossover (infinite margins at both speeds)
    assert (rest[0] != margins) is crossover
