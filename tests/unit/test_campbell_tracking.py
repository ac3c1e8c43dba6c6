"""The finer path of a grid step (analysis.campbell_tracking.finer_path) on modes given in
closed form: which steps it bisects, and how many speeds it solves."""

from __future__ import annotations

import numpy as np

from wheeliso.analysis import campbell_tracking as ct

#: Modes at 10, 20 and 30 rad/s (apart: none degenerate or changing order), their shapes
#: unit vectors of 3 coordinates (the energy-weighted rows are the rows themselves).
LAM = np.array([10j, 20j, 30j])


def _point(speed: float, rows) -> ct.PathPoint:
    rows = np.asarray(rows, dtype=complex)
    return speed, LAM[:len(rows)], rows, rows


def _solver(shapes):
    """A row solver of the modes ``shapes(speed)`` (rows), counting the speeds solved."""
    solved: list[float] = []

    def solve(speeds):
        solved.extend(speeds)
        rows = np.array([shapes(s) for s in speeds], dtype=complex)
        n = rows.shape[1]
        return (np.tile(LAM[:n], (len(speeds), 1)), rows, rows,
                np.full(len(speeds), n, dtype=np.intp))

    return solve, solved


def test_a_mode_leaving_as_another_enters_is_not_bisected():
    # the second mode is e2 below 0.5 rad/s and e3 from there (one mode leaves the kept
    # ones as another enters): its MAC is 0 across the switch at every scale, and it has
    # no counterpart at the other end (MACs summing to 0), so no finer path follows it
    # (before, the step was bisected until MAX_SOLVES speeds were solved)
    def shapes(s):
        return [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0] if s < 0.5 else [0.0, 0.0, 1.0]]

    solve, solved = _solver(shapes)
    path = ct.finer_path(solve, 2, _point(0.0, shapes(0.0)), _point(1.0, shapes(1.0)),
                         width=10.0)
    assert len(path) == 2 and solved == []


def test_modes_mixing_their_shapes_within_the_step_are_bisected_until_clear():
    # the second and third modes mix their shapes e2 and e3 (a veering), turned by an
    # angle pi/4 * speed: their MAC over a step h is cos^2(pi h / 4), unclear (< 0.9)
    # while h > 4 acos(sqrt(0.9)) / pi = 0.41, so the unit step is halved twice:
    # 1 + 2 = 3 speeds solved
    def shapes(s):
        c, t = np.cos(np.pi / 4 * s), np.sin(np.pi / 4 * s)
        return [[1.0, 0.0, 0.0], [0.0, c, t], [0.0, -t, c]]

    solve, solved = _solver(shapes)
    path = ct.finer_path(solve, 3, _point(0.0, shapes(0.0)), _point(1.0, shapes(1.0)),
                         width=10.0)
    assert sorted(solved) == [0.25, 0.5, 0.75]
    assert [p[0] for p in path] == [0.0, 0.25, 0.5, 0.75, 1.0]


def test_a_step_followed_through_two_different_swaps_composes_them_in_order(monkeypatch):
    # a path of three speeds whose raw modes are reordered twice, differently: each mode's
    # shape (a unit vector) and frequency stay its own, so where each branch ends is read
    # off the shapes. Step 1 swaps raw modes 0 and 1, step 2 swaps 1 and 2; the branch
    # of shape e0 ends as raw mode 2, e1 as 0, e2 as 1: [2, 0, 1] (applying the swaps in
    # the other order would give [1, 2, 0])
    eye = np.eye(3)

    def point(speed, order):
        rows = eye[order].astype(complex)
        return speed, np.array([10j, 20j, 30j])[order], rows, rows

    path = [point(0.0, [0, 1, 2]), point(0.5, [1, 0, 2]), point(1.0, [1, 2, 0])]
    assert [c.tolist() for c in ct.path_matches(path)] == [[1, 0, 2], [0, 2, 1]]
    # every point's order (what critical_refine reads): e0 e1 e2 are raw 0 1 2, then 1 0 2
    assert [o.tolist() for o in ct.path_orders(path)] == [[0, 1, 2], [1, 0, 2], [2, 0, 1]]
    monkeypatch.setattr(ct, "finer_path", lambda *args, **kw: path)
    through = ct._through(None, 3, path[0], path[-1], width=1.0)  # type: ignore[arg-type]
    assert through.tolist() == [2, 0, 1]
