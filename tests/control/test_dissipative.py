"""``dissipative``: a closed loop whose M, K and symmetric damping are positive definite is
stable at every speed (energy argument in its docstring), so the study skips the
eigensolution of its stability check at the impulse speed. Checked against the
eigenvalues themselves."""

from __future__ import annotations

import numpy as np

from wheeliso.control.laws.closed_loop import check_stability, dissipative
from wheeliso.control.laws.law import VelocityFeedback
from wheeliso.control.laws.ppf import PPFDesign
from wheeliso.units import rpm


def test_dissipative_loops_have_stable_eigenvalues_at_every_speed(paper_control_study):
    res = paper_control_study
    system, loops, law = res.platform.system, res.platform.loops, res.law
    for W in rpm(np.array([0.0, 681.0, 3000.0, 20000.0])):
        closed = law.close(system, loops, float(W))
        assert dissipative(closed)
        lam = closed.eigenvalues()
        assert lam.real.max() < 0  # what the proof says, seen by LAPACK


def test_a_destabilising_gain_is_not_dissipative(paper_control_study):
    # a large negative gain is positive velocity feedback: the symmetric damping becomes
    # indefinite, and the eigenvalues say unstable (the study then takes the eigenvalues)
    res = paper_control_study
    system, loops = res.platform.system, res.platform.loops
    bad = VelocityFeedback(-2000.0)
    W = float(rpm(3000.0))
    assert not dissipative(bad.close(system, loops, W))
    st = check_stability(system, loops, [bad.gain], W, law=bad, action="ignore")
    assert not st.stable[0]


def test_a_law_with_states_is_not_judged(paper_control_study):
    res = paper_control_study
    ppf = PPFDesign().design(res.modal_system, res.modal_loops, res.speed)
    assert not dissipative(ppf.close(res.modal_system, res.modal_loops, res.speed))
