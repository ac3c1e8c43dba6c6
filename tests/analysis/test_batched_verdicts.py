"""The batched step verdicts of the Campbell tracking (campbell_tracking._unresolved_steps,
where the rule is written once) against the single step the finer paths judge
(campbell_tracking._unresolved, the same rule on one step, whose cases
tests/unit/test_campbell_tracking.py checks in closed form): the same verdict on every
step of grids that hold each of the rule's cases, and the rule's thresholds by their
words."""

from __future__ import annotations

import numpy as np
import pytest

from wheeliso.analysis import campbell_tracking as ct


def _grid(kind: str, speeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues ``(N, 4)`` and unit shape rows ``(N, 4, 4)`` of four modes over
    ``speeds`` in [0, 1]: ``veer`` turns modes 2 and 3 into each other (angle 3 s: MACs
    cos^2 of the step's angle); ``cross`` has modes 1 and 2 change order at s = 0.5 with
    fixed shapes; ``alone`` swaps mode 4's shape for a fifth direction at s = 0.5 (no
    counterpart across that step); ``enter`` makes mode 4's new shape hold 0.09 of the old
    while mode 3's holds 0.05 of it (mode 4 has a counterpart looking forward, its match
    none looking back); ``pair`` makes modes 1 and 2 degenerate at rest, their
    shapes turning into each other (angle 20 s); ``late`` the same degenerate at s = 1."""
    N = speeds.size
    f = np.tile([10.0, 20.0, 30.0, 40.0], (N, 1))
    rows = np.tile(np.eye(4, 5), (N, 1, 1)).astype(complex)
    if kind == "veer":
        c, t = np.cos(3 * speeds), np.sin(3 * speeds)
        rows[:, 1, 1], rows[:, 1, 2], rows[:, 2, 1], rows[:, 2, 2] = c, t, -t, c
        f[:, 1] = 20.0 + 5 * speeds
    elif kind == "cross":
        f[:, 0] = 10.0 + 20 * speeds
    elif kind == "alone":
        rows[speeds >= 0.5, 3] = np.eye(5)[4]
    elif kind == "enter":  # mode 4's match across s = 0.5 loads it, not the other way
        late = speeds >= 0.5
        rows[late, 3] = 0.3 * np.eye(5)[3] + np.sqrt(0.91) * np.eye(5)[4]
        rows[late, 2] = np.sqrt(0.95) * np.eye(5)[2] + np.sqrt(0.05) * np.eye(5)[3]
    elif kind == "pair":
        f[:, 1] = 10.0 + 3 * speeds
        c, t = np.cos(20 * speeds), np.sin(20 * speeds)
        rows[:, 0, :2] = np.stack([c, t], axis=1)
        rows[:, 1, :2] = np.stack([-t, c], axis=1)
    elif kind == "late":
        f[:, 1] = 10.0 + 3 * (1.0 - speeds)
        c, t = np.cos(20 * speeds), np.sin(20 * speeds)
        rows[:, 0, :2] = np.stack([c, t], axis=1)
        rows[:, 1, :2] = np.stack([-t, c], axis=1)
    lam = -0.01 * f + 1j * f
    return lam, rows


KINDS = ("veer", "cross", "alone", "enter", "pair", "late")


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("n_speeds", [5, 40, 700])
def test_the_batched_verdicts_are_the_single_step_rule(kind: str, n_speeds: int) -> None:
    w = np.linspace(0.0, 1.0, n_speeds)
    lam, wt = _grid(kind, w)
    _, mac, cost = ct._cost(lam[:-1], wt[:-1], lam[1:], wt[1:])
    cols = ct._assign(cost)
    for width in (1.0 / ct.RESOLUTION, 10.0):  # steps wide (but at 700 speeds), narrow
        got = ct._unresolved_steps(lam[:-1], lam[1:], mac, cols, np.diff(w), width)
        want = [ct._unresolved((w[i], lam[i], wt[i], wt[i]),
                               (w[i + 1], lam[i + 1], wt[i + 1], wt[i + 1]), width)
                for i in range(n_speeds - 1)]
        assert got.tolist() == want


def test_the_cases_hold_both_verdicts() -> None:
    # the comparison above is not vacuous: across its cases some steps are unresolved
    # and some resolved, wide and narrow
    seen = set()
    for kind in KINDS:
        for n_speeds in (5, 40, 700):
            w = np.linspace(0.0, 1.0, n_speeds)
            lam, wt = _grid(kind, w)
            _, mac, cost = ct._cost(lam[:-1], wt[:-1], lam[1:], wt[1:])
            cols = ct._assign(cost)
            for width in (1.0 / ct.RESOLUTION, 10.0):
                seen.update((bool(v), width < 1) for v in ct._unresolved_steps(
                    lam[:-1], lam[1:], mac, cols, np.diff(w), width))
    assert seen == {(True, True), (True, False), (False, True), (False, False)}


def test_degenerate_rows_on_the_threshold() -> None:
    # frequencies in exact binary fractions: 15625.015625 - 15625 = 0.015625 = 1e-6 * 15625
    # (the lower mode's own threshold: degenerate, <=) and 15625 - 15624.984375 = 0.015625
    # = 1e-6 * 15625 (the higher mode's: degenerate; the lower one's threshold is smaller:
    # not); the third mode is far from both
    lam = 1j * np.array([[15625.0, 15625.015625, 3.0], [15624.984375, 15625.0, 3.0]])
    want = [[True, True, False], [False, True, False]]
    assert ct.degenerate(lam).tolist() == want  # the stack at once
    assert [ct.degenerate(row).tolist() for row in lam] == want


def test_a_step_as_wide_as_the_width_is_not_wide() -> None:
    # 513 integer speeds: every step is exactly (w[-1] - w[0]) / 512; modes 1 and 2 cross
    # between speeds 255 and 256 keeping their shapes while modes 3 and 4 turn by an angle
    # of MAC 0.95 per step. The rule: a crossing of modes that keep their shapes needs no
    # finer path unless the step is wider than the width, so no step is unresolved; with
    # a width just under the step, the crossing step is (the change of order is judged)
    w = np.arange(513.0)
    f = np.tile([10.0, 20.0, 30.0, 40.0], (w.size, 1))
    f[:, 0] = 15.0 + 10.0 * (w + 0.5) / 512  # 20 at 255.5, under 30 throughout
    a = np.arccos(np.sqrt(0.95)) * w
    rows = np.tile(np.eye(4), (w.size, 1, 1)).astype(complex)
    rows[:, 2, 2], rows[:, 2, 3], rows[:, 3, 2], rows[:, 3, 3] = (
        np.cos(a), np.sin(a), -np.sin(a), np.cos(a))
    lam = -0.01 * f + 1j * f
    _, mac, cost = ct._cost(lam[:-1], rows[:-1], lam[1:], rows[1:])
    cols = ct._assign(cost)
    width = (w[-1] - w[0]) / ct.RESOLUTION
    assert width == 1.0 and np.all(np.diff(w) == width)
    got = ct._unresolved_steps(lam[:-1], lam[1:], mac, cols, np.diff(w), width)
    assert not got.any()
    narrower = ct._unresolved_steps(lam[:-1], lam[1:], mac, cols, np.diff(w), 0.999)
    assert np.flatnonzero(narrower).tolist() == [255]
    for width_ in (width, 0.999):
        assert ct._unresolved_steps(lam[:-1], lam[1:], mac, cols, np.diff(w), width_)[
            250:260].tolist() == [ct._unresolved((w[i], lam[i], rows[i], rows[i]),
                                                 (w[i + 1], lam[i + 1], rows[i + 1],
                                                  rows[i + 1]), width_)
                                  for i in range(250, 260)]


def _one_step(rows0: np.ndarray, rows1: np.ndarray, f0: list[float], f1: list[float]
              ) -> tuple[bool, bool]:
    """The batched and the single-step verdict of one narrow step between unit shape rows
    ``rows0`` and ``rows1`` of modes of frequencies ``f0`` and ``f1``."""
    lam = [-0.01 * np.array(f) + 1j * np.array(f) for f in (f0, f1)]
    _, mac, cost = ct._cost(lam[0][None], rows0[None], lam[1][None], rows1[None])
    cols = ct._assign(cost)
    got = ct._unresolved_steps(lam[0][None], lam[1][None], mac, cols, np.array([1.0]), 10.0)
    return bool(got[0]), ct._unresolved((0.0, lam[0], rows0, rows0),
                                        (1.0, lam[1], rows1, rows1), 10.0)


def test_a_mode_whose_macs_sum_to_exactly_one_minus_mac_clear_is_followed() -> None:
    # x^2 + y^2 == 1 - MAC_CLEAR in doubles (found by search; checked below): mode 4's
    # MACs with the modes at the other end sum to exactly 1 - MAC_CLEAR both ways, which
    # is not "less than": it has a counterpart, so its own MAC x^2 (under MAC_CLEAR)
    # leaves the step unresolved
    x, y = 0.17795540617506417, 0.2614036599075612
    assert abs(complex(x)) ** 2 + abs(complex(y)) ** 2 == 1.0 - ct.MAC_CLEAR
    rows0 = np.eye(4, 5, dtype=complex)
    rows1 = rows0.copy()
    rows1[2, 2:4] = np.sqrt(1 - y * y), y
    rows1[3] = [0.0, 0.0, y, x, np.sqrt(1 - x * x - y * y)]
    f = [10.0, 20.0, 30.0, 40.0]
    assert _one_step(rows0, rows1, f, f) == (True, True)


def test_a_crossing_pair_matched_at_exactly_mac_sure_is_sure() -> None:
    # mode 1's MAC is x^2 == MAC_SURE exactly (not below it: sure), mode 2's is 1; they
    # change order over a narrow step while mode 3 matches at 0.95 (the step is looked
    # at): a crossing of two sure modes needs no finer path
    x = 0.99498743710662
    assert abs(complex(x)) ** 2 == ct.MAC_SURE
    rows0 = np.eye(3, 5, dtype=complex)
    rows1 = rows0.copy()
    rows1[0, [0, 3]] = x, np.sqrt(1 - x * x)
    rows1[2, [2, 4]] = np.sqrt(0.95), np.sqrt(0.05)
    assert _one_step(rows0, rows1, [10.0, 20.0, 30.0], [25.0, 20.0, 30.0]) == (False, False)
    # and the same crossing with mode 1 just below MAC_SURE is unresolved
    rows1[0, [0, 3]] = np.nextafter(x, 0), np.sqrt(1 - x * x)
    assert _one_step(rows0, rows1, [10.0, 20.0, 30.0], [25.0, 20.0, 30.0]) == (True, True)


def test_modes_degenerate_at_the_steps_end_are_left_out() -> None:
    # modes 1 and 2 turn into each other by 1 rad over the step (MACs cos^2 1 = 0.29) and
    # are degenerate at its end (20 and 20 + 1e-7: within DEGENERATE): no finer path
    # tells them apart, so the step is resolved; 1e-3 apart at the end, it is not
    c, s = np.cos(1.0), np.sin(1.0)
    rows0 = np.eye(3, dtype=complex)
    rows1 = rows0.copy()
    rows1[:2, :2] = [[c, s], [-s, c]]
    for gap, want in ((1e-7, False), (1e-3, True)):
        assert _one_step(rows0, rows1, [10.0, 20.0, 30.0], [20.0, 20.0 + gap, 30.0]) == (
            want, want)


def test_a_partner_left_out_does_not_unresolve_a_change_of_order() -> None:
    # mode 1 (MAC 0.95: looked at) passes mode 2 (shape kept), which is degenerate with
    # mode 3 at the step's start: left out, as a mode and as a partner in a change of
    # order, so the step is resolved; with mode 3 away from it, the change of order counts
    c = np.sqrt(0.95)
    rows0 = np.eye(4, 5, dtype=complex)
    rows1 = rows0.copy()
    rows1[0, [0, 4]] = c, np.sqrt(0.05)
    for f3, want in ((20.0 + 1e-7, False), (21.0, True)):
        assert _one_step(rows0, rows1, [10.0, 20.0, f3, 40.0], [25.0, 20.0, 21.0, 40.0]) == (
            want, want)


def test_track_follows_finer_paths_over_the_steps_the_single_step_rule_opens(
        monkeypatch: pytest.MonkeyPatch) -> None:
    # track on the grids above (modes solved between grid speeds from the same closed
    # forms) sends to a finer path exactly the steps _unresolved opens (some on 5 speeds)
    opened: list[float] = []
    through = ct._through

    def recorded(solve_, n, start, end, width):  # noqa: ANN001, ANN202
        opened.append(start[0])
        return through(solve_, n, start, end, width)

    monkeypatch.setattr(ct, "_through", recorded)
    total = 0
    for kind in KINDS:
        for n_speeds in (5, 40):
            def solve(speeds, kind=kind):  # noqa: ANN001, ANN202
                s = np.atleast_1d(np.asarray(speeds, dtype=float))
                lam_s, wt_s = _grid(kind, s)
                return lam_s, wt_s, wt_s, np.full(s.size, 4)

            w = np.linspace(0.0, 1.0, n_speeds)
            lam, wt = _grid(kind, w)
            opened.clear()
            ct.track(lam, wt, w, solve)
            width = (w[-1] - w[0]) / ct.RESOLUTION
            want = [w[i] for i in range(w.size - 1) if ct._unresolved(
                (w[i], lam[i], wt[i], wt[i]), (w[i + 1], lam[i + 1], wt[i + 1], wt[i + 1]),
                width)]
            assert opened == want, (kind, n_speeds)
            total += len(want)
    assert total >= 3


def test_counterparts_are_looked_for_forward_from_the_start_and_back_from_the_end() -> None:
    # mode 4 at the start holds 0.09 of its match (mode 4 at the end, which also holds
    # 0.05 of mode 3): its MACs forward sum to 0.09, under 1 - MAC_CLEAR, so it has no
    # counterpart and its low MAC leaves the step resolved (mode 3: MAC 0.95, no change
    # of order); the end's sums back (0.14) are not the start's
    rows0 = np.eye(4, 5, dtype=complex)
    rows1 = rows0.copy()
    rows1[3] = [0.0, 0.0, np.sqrt(0.05), 0.3, np.sqrt(1 - 0.05 - 0.09)]
    rows1[2, [2, 4]] = np.sqrt(0.95), np.sqrt(0.05)
    f = [10.0, 20.0, 30.0, 40.0]
    assert _one_step(rows0, rows1, f, f) == (False, False)


def test_the_ends_degeneracy_is_taken_through_the_match() -> None:
    # modes 1 and 2 exchange raw places over the step (mode 1 is raw mode 2 at the end,
    # MAC 0.8; mode 2 is raw mode 1, MAC 1); at the end raw modes 1 and 3 are degenerate
    # (30 and 30 + 1e-7): mode 1's match is not, so its low MAC leaves the step unresolved
    rows0 = np.eye(3, 4, dtype=complex)
    rows1 = np.zeros((3, 4), dtype=complex)
    rows1[0, 1] = 1.0
    rows1[1, [0, 3]] = np.sqrt(0.8), np.sqrt(0.2)
    rows1[2, 2] = 1.0
    assert _one_step(rows0, rows1, [10.0, 20.0, 30.0], [30.0, 10.0, 30.0 + 1e-7]) == (
        True, True)
