"""Layer placement: modal Hankel singular values, PBH flags and the paper's placement.

Sources: Gawronski (1998), "Dynamics and Control of Structures", ch. 4: the Hankel
singular value of a lightly damped mode with actuator row b and velocity-sensor column c
is ||b|| ||c|| / (4 zeta w) to first order in zeta; Zhou & Li (2012) Eq. (32): the
paper's placement does not reach the axial rotation mode (tests/control/test_platform.py).
"""

from __future__ import annotations

import numpy as np
import pytest

from wheeliso import zhou_li_2012
from wheeliso.control.laws.law import VelocityFeedback
from wheeliso.control.limits.candidates import default_placements
from wheeliso.control.limits.placement import MAX_PLACEMENTS, modal_hankel, rank_placements
from wheeliso.control.piezo.patches import Placement
from wheeliso.control.study.settings import ActiveControlSettings
from wheeliso.disturbance import Imbalance
from wheeliso.errors import InputError
from wheeliso.fe import FoldedBeamPlatform
from wheeliso.fe.model import wheel_on_platform
from wheeliso.units import rpm

PAPER = "paper: segments 2+4, all beams"


def test_modal_hankel_of_one_mode_is_gawronskis_closed_form():
    w, zeta = 2 * np.pi * 10.0, 0.002
    b = np.array([[0.3, -0.4]])  # ||b|| = 0.5
    c = np.array([[1.2], [0.5]])  # ||c|| = 1.3
    got = modal_hankel(np.array([w]), np.array([2 * zeta * w]), b, c)
    want = 0.5 * 1.3 / (4 * zeta * w)
    assert got[0] == pytest.approx(want, rel=2 * zeta)
    # factors: doubling the actuator authority doubles it, so does halving the damping
    assert modal_hankel(np.array([w]), np.array([zeta * w]), b, c)[0] == pytest.approx(
        2 * got[0], rel=2 * zeta)


def test_a_single_actuator_reaches_one_direction_of_a_symmetric_pair_only():
    w = np.array([50.0, 50.0])
    tzw = 2 * 0.01 * w
    b = np.array([[1.0], [0.0]])  # one input, on the first of two equal modes
    c = np.array([[1.0, 0.0]])
    hsv = modal_hankel(w, tzw, b, c)
    assert hsv[0] > 0 and hsv[1] == pytest.approx(0.0, abs=1e-12 * hsv[0])
    # a rotated basis of the same pair does not hide it: cluster measure
    r = np.array([[np.cos(0.3), -np.sin(0.3)], [np.sin(0.3), np.cos(0.3)]])
    hsv_r = modal_hankel(w, tzw, r.T @ b, c @ r)
    np.testing.assert_allclose(np.sort(hsv_r), np.sort(hsv), atol=1e-8 * hsv[0])  # sqrt(round-off)


@pytest.fixture(scope="module")
def ranking():
    wheel = zhou_li_2012().wheel
    fe = wheel_on_platform(FoldedBeamPlatform(elements_per_segment=2), wheel)
    return rank_placements(fe, wheel, ActiveControlSettings(n_modes=12),
                           VelocityFeedback(200.0), [Imbalance("combined")], rpm(681.0))


def test_the_papers_placement_is_good_and_misses_no_mode_that_matters(ranking):
    paper = ranking.row(PAPER)
    assert ranking.rank(PAPER) <= 3 and not paper.missed
    # the imbalance loads the four lateral/rocking modes, not the axial ones
    assert len(paper.modes) == 4
    assert not any("rz" in m or "uz" in m for m in paper.modes)
    # Eq. (32): the axial rotation is uncontrollable (and unobservable), yet it does not
    # count: the imbalance does not drive it
    assert len(paper.uncontrollable) == 1
    assert paper.uncontrollable[0].endswith("plate centre, rotation about z)")
    # its damping with Gc = 200 at 681 rpm: the forward whirls, well above the passive
    # Rayleigh damping (about 0.003, Table 4)
    assert paper.damping is not None and np.all(paper.damping > 0.02)
    assert all("forward" in m for m in paper.damped_modes)


def test_placements_that_miss_a_mode_are_flagged_and_ranked_last(ranking):
    names = [r.name for r in ranking.rows]
    for name in ("segments 2+4, beam 0", "segment 2, beam 0", "segments 2+4, beams 0,2"):
        r = ranking.row(name)
        assert r.missed, name  # beams on one axis cannot rock the platform about it
        assert names.index(name) > names.index(PAPER)
    ok = [r for r in ranking.rows if not r.missed]
    assert all(a.score >= b.score for a, b in zip(ok, ok[1:], strict=False))
    first_missed = min(names.index(r.name) for r in ranking.rows if r.missed)
    assert first_missed == len(ok)
    # more layer area, more authority: all four inner segments beat the paper's two
    assert ranking.row("segments 1-4, all beams").score > ranking.row(PAPER).score


def test_candidates_are_bounded_and_checked():
    wheel = zhou_li_2012().wheel
    fe = wheel_on_platform(FoldedBeamPlatform(elements_per_segment=2), wheel)
    many = [Placement(f"p{i}", ((0, 2),)) for i in range(MAX_PLACEMENTS + 1)]
    with pytest.raises(InputError, match="MAX_PLACEMENTS"):
        rank_placements(fe, wheel, ActiveControlSettings(), VelocityFeedback(1.0),
                        [Imbalance("combined")], rpm(681.0), candidates=many)
    with pytest.raises(InputError, match="beam 9"):
        rank_placements(fe, wheel, ActiveControlSettings(), VelocityFeedback(1.0),
                        [Imbalance("combined")], rpm(681.0),
                        candidates=[Placement("bad", ((9, 2),))])
    assert len(default_placements(4)) == 9


def test_ranking_plot_delegates(ranking):
    """A bar per score; a score that is round-off of zero (a placement missing a mode
    by symmetry) is a "0" at the foot of the axis instead, and the axis spans one decade
    below the smallest other score."""
    from wheeliso.plot.limits import PLACEMENT_DECADES, PLACEMENT_ZERO_RTOL

    ax = ranking.plot()
    scores = np.array([r.score for r in ranking.rows])
    zero = np.array([bool(r.missed) for r in ranking.rows]) & (
        scores <= PLACEMENT_ZERO_RTOL * scores.max())
    assert len(ax.patches) == int(np.sum(~zero))
    assert sorted(p.get_height() for p in ax.patches) == sorted(scores[~zero])
    assert [t.get_text() for t in ax.texts] == ["0"] * int(np.sum(zero))
    assert ax.get_ylim()[0] == pytest.approx(scores[~zero].min()
                                             * 10.0 ** -PLACEMENT_DECADES)


def test_ranking_plot_shows_a_zero_by_symmetry_as_zero(ranking):
    """The one-beam placements miss a whirl pair by symmetry (their score ~1e-25, the
    figure the reviewer saw): drawn as "0", not as a bar 25 decades down."""
    from dataclasses import replace

    from wheeliso.plot.limits import PLACEMENT_ZERO_RTOL

    rows = list(ranking.rows)
    good = rows[0]
    # a row whose modal measure is round-off of zero: weakest Hankel value 1e-25
    nil = replace(good, name="one beam", hankel=np.full_like(good.hankel, 1e-25),
                  missed=good.modes[:1])
    assert nil.score <= PLACEMENT_ZERO_RTOL * good.score
    ax = replace(ranking, rows=(good, nil)).plot()
    assert len(ax.patches) == 1 and ax.patches[0].get_height() == good.score
    (mark,) = ax.texts
    assert mark.get_text() == "0" and mark.xy[0] == 1.0
    assert mark.get_color() == "C3"  # red: it misses a mode that matters
    assert ax.get_ylim()[0] == pytest.approx(good.score / 10.0)
    assert ax.get_xlim()[1] > 1.0  # the mark inside the frame
    assert "0: zero by symmetry" in ax.get_title()
    # a tiny score that misses nothing is a real (bad) score: it keeps its bar
    tiny = replace(nil, missed=())
    ax = replace(ranking, rows=(good, tiny)).plot()
    assert len(ax.patches) == 2 and not ax.texts
