"""The damping table's eigenvalues, refined on the second-order pencil
(:mod:`wheeliso.control.study.refine`): stable under one-ulp changes of the data, and
equal to the dense first-order eigenvalues to the dense solution's own accuracy."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import scipy.linalg
import scipy.sparse as sp

from wheeliso.control.laws.closed_loop import damping_ratios
from wheeliso.control.study.damping_table import damping_table
from wheeliso.control.study.run import MODE_LABELS

EPS = np.finfo(float).eps


def _ulp(a, rng):
    """Every stored entry of ``a`` moved by one relative ulp, up or down at random."""
    if sp.issparse(a):
        out = a.copy()
        out.data = out.data * (1 + EPS * rng.choice([-1.0, 1.0], out.data.shape))
        return out
    return a * (1 + EPS * rng.choice([-1.0, 1.0], a.shape))


def test_table_is_stable_under_a_one_ulp_change_of_m_c_k(paper_control_study):
    # Every entry of the piezo platform's M, C and K moved by one ulp, the loop closed
    # again and the table solved again. A dense solution of the 2n-state first-order
    # matrix moves by up to 1e-6 relative under such a change (its error is eps ||B||,
    # ||B|| >= the spectral radius, ~1e10 1/s from the overdamped stiff beam modes:
    # damping ratios to ~5 digits, 4.5e-4 relative for w2 at 4 elements per segment).
    # Refined on the pencil, the eigenvalues moved by <= 9e-11 relative and the damping
    # ratios by <= 4e-12 absolute (measured at 4 elements per segment, two draws): the
    # Newton steps' own round-off (1e-12 to 8e-11, refine.SETTLED) plus the data's
    # conditioning. Bound: 5e-10 on both, 5x above what was seen, 2000x below the dense
    # solution's movement.
    res = paper_control_study
    system, loops, law, W = res.platform.system, res.platform.loops, res.law, res.speed
    rng = np.random.default_rng(28)
    moved = replace(system, M=_ulp(system.M, rng), C=_ulp(system.C, rng),
                    K=_ulp(system.K, rng))
    again = damping_table(moved, law.close(moved, loops, W), labels=MODE_LABELS)
    for old, new in zip(res.damping, again, strict=True):
        assert (old.label, old.mode_type) == (new.label, new.mode_type)
        for a, b in ((old.eigenvalue_before_hz, new.eigenvalue_before_hz),
                     (old.eigenvalue_after_hz, new.eigenvalue_after_hz)):
            assert abs(b - a) <= 5e-10 * abs(a), old.label
        assert abs(new.damping_before - old.damping_before) <= 5e-10, old.label
        assert abs(new.damping_after - old.damping_after) <= 5e-10, old.label


def test_uncontrollable_mode_keeps_its_eigenvalue(paper_control_study):
    # w6, the axial rotation, is uncontrollable (Eq. 32: the actuators' B_a has no
    # component on it, test_study), so control leaves its eigenvalue where it was, in
    # exact arithmetic exactly. Refined, before and after agree to 2e-13 relative here
    # (2 elements per segment) and 3e-11 at 4 elements per segment; the dense solutions
    # differed by 2e-9 and 3e-7 relative. Bound 1e-10: the round-off of two refined
    # values (1e-12 to 8e-11 each, refine.SETTLED), and 20x below the old values here.
    w6 = next(r for r in paper_control_study.damping if r.mode_type == "axial_rotation")
    a, b = w6.eigenvalue_before_hz, w6.eigenvalue_after_hz
    assert abs(b - a) <= 1e-10 * abs(a)


def test_before_column_agrees_with_the_dense_eigenvalues(paper_control_study):
    # The old values: the open loop's eigenvalues by LAPACK geev on the balanced first-
    # order matrix B, each accurate to about s_i eps ||B||_2 (s_i the condition number of
    # eigenvalue i of B; the same bound as test_study's test of the "after" column). The
    # refined value must lie within twice that of the dense one; a wrong mode is > 1 rad/s
    # away.
    res = paper_control_study
    system, W = res.platform.system, res.speed
    md = damping_ratios(system.dense(), W)
    B = scipy.linalg.matrix_balance(system.dense().state_matrices(W)[0])[0]
    lam_b, left, right = scipy.linalg.eig(B, left=True, right=True)
    cond = (np.linalg.norm(left, axis=0) * np.linalg.norm(right, axis=0)
            / np.abs(np.einsum("ij,ij->j", left.conj(), right)))
    eps_b = EPS * np.linalg.norm(B, 2)
    for row in res.damping:
        target = 2 * np.pi * row.eigenvalue_before_hz
        s_i = cond[np.argmin(np.abs(lam_b - target))]
        assert np.abs(md.eigenvalues - target).min() < 2 * s_i * eps_b, row.label
