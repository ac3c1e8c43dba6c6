"""The vectorised segment distances of the clearance check (fe/folded_beam.segment_distances)
against closed forms and against the scalar routine (Ericson 2005, 5.1.9) pair by pair."""

import numpy as np
import pytest

from wheeliso.fe.folded_beam import _segment_distance, segment_distances


def test_closed_forms() -> None:
    # perpendicular skew segments crossing over each other at 2 apart (z): distance 2;
    # parallel segments 3 apart, overlapping: 3; collinear ones 1 apart end to end: 1;
    # a segment whose nearest point is the other's end: sqrt(1 + 1) (end (1,0,0) to (2,1,0))
    p1 = np.array([[-1.0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0]])
    q1 = np.array([[1.0, 0, 0], [5, 0, 0], [1, 0, 0], [1, 0, 0]])
    p2 = np.array([[0.0, -1, 2], [1, 3, 0], [2, 0, 0], [2, 1, 0]])
    q2 = np.array([[0.0, 1, 2], [4, 3, 0], [3, 0, 0], [2, 5, 0]])
    np.testing.assert_allclose(segment_distances(p1, q1, p2, q2), [2.0, 3.0, 1.0, np.sqrt(2)],
                               rtol=1e-15)


@pytest.mark.parametrize("seed", [0, 1])
def test_matches_scalar_routine(seed: int) -> None:
    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(4, 500, 3))
    pts[2, :100] = pts[0, :100] + 0.3  # parallel (denominator zero) cases
    pts[3, :100] = pts[1, :100] + 0.3
    got = segment_distances(*pts)
    want = [_segment_distance(*(pts[k, i] for k in range(4))) for i in range(500)]
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-15)
