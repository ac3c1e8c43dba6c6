"""The lowest accepted critical speed by the eigenvalue scan (analysis/critical_lowest.py).

Independent sources: the whole Campbell diagram and ``critical_speeds`` on the same grid
(the path the scan replaces: every crossing it finds must be found, with its speed, type
and refinement); closed forms of undamped gyroscopic systems, where ``omega = k W`` at the
``W > 0`` with ``(K - W^2 (k^2 M - i k G1)) x = 0``, i.e. ``1 / W^2`` the positive
eigenvalues of the Hermitian pencil ``(k^2 M - i k G1, K)`` (scipy's ``eigh``; as in
tests/unit/test_critical_refine.py), and the forward whirl's quadratic in ``W^2`` of a
rigid rotor on an isotropic support; hand-made eigenvalues for the step test.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable

import numpy as np
import pytest
import scipy.linalg

from wheeliso import ElasticSupport, SecondOrderSystem, campbell, critical_speeds, reduced_model
from wheeliso.analysis.critical import XTOL, CriticalSpeed
from wheeliso.analysis.critical_lowest import (
    candidate_steps,
    lowest_critical_speed,
    slope_bound,
)
from wheeliso.control.study.damping_table import forward_critical_speed
from wheeliso.control.study.settings import ActiveControlSettings
from wheeliso.errors import InputError
from wheeliso.models.modal_basis import modal_reduction
from wheeliso.units import rpm

# Paper data (Table 1, section 3.3.1), as in tests/verification/test_reduced_closed_forms.py
M_TOT, IT, IP = 6.0, 0.035, 0.040
KX, KZ, KA, KG = 42816.0, 46056.0, 112.0, 208.0


def _support(h_AS: float, beta: float, scale: float = 1.0) -> ElasticSupport:
    return ElasticSupport.proportional(
        (scale * KX, scale * KX, KZ, KA, KA, KG), h_AS=h_AS, h_AF=0.02, h_AO=0.055, beta=beta)


def _imbalance_forward(c: CriticalSpeed) -> bool:  # the control study's test
    return c.excited_by_imbalance and c.mode_type == "forward" and c.speed > 0


def _one_by_one(system: SecondOrderSystem, grid: np.ndarray) -> list[CriticalSpeed]:
    """Every crossing, each the lowest one above the one before (at most 50)."""
    got: list[CriticalSpeed] = []
    for _ in range(50):
        last = got[-1].speed if got else -np.inf
        nxt = lowest_critical_speed(system, grid, lambda c, last=last: c.speed > last)
        if nxt is None:
            return got
        assert nxt.speed > last  # what was asked for
        got.append(nxt)
    raise AssertionError("more than 50 crossings")


def _all_seen(system: SecondOrderSystem, grid: np.ndarray) -> list[CriticalSpeed]:
    """Every crossing the scan looks at, in order: an ``accept`` that takes none."""
    seen: list[CriticalSpeed] = []
    assert lowest_critical_speed(system, grid, lambda c: seen.append(c) is not None) is None
    return seen


def _same(got: list[CriticalSpeed], want: list[CriticalSpeed], atol: float) -> None:
    assert [(c.mode_type, c.order, c.refined) for c in got] == [
        (c.mode_type, c.order, c.refined) for c in want]
    np.testing.assert_allclose([c.speed for c in got], [c.speed for c in want], rtol=0,
                               atol=atol)


def _pencil_roots(system: SecondOrderSystem, k: float = 1.0) -> np.ndarray:
    """Every W > 0 [rad/s] where a mode of the undamped ``system`` has omega = k W."""
    mu = scipy.linalg.eigh(k**2 * system.M - 1j * k * system.G1, system.K, eigvals_only=True)
    return np.sort(1.0 / np.sqrt(mu[mu > 0]))


@pytest.fixture(scope="module")
def study_systems(paper_control_fe) -> dict[str, SecondOrderSystem]:
    # the control study's two searches: the bare FE platform and the piezo platform, each
    # on its 24-mode modal reduction (settings.n_modes)
    from wheeliso.control.piezo.layers import piezo_platform

    s = ActiveControlSettings()
    pp = piezo_platform(paper_control_fe, segments=s.segments, beams=s.beams,
                        sensor_thickness=s.sensor_thickness,
                        actuator_thickness=s.actuator_thickness, material=s.piezo_material,
                        Rf=s.Rf, rayleigh=s.rayleigh)
    return {name: modal_reduction(sys, s.n_modes)
            for name, sys in (("bare", paper_control_fe), ("piezo", pp.system))}


@pytest.mark.parametrize("name", ["bare", "piezo"])
def test_every_crossing_of_the_study_systems_is_found_as_the_whole_path_finds_it(
        study_systems, name):
    red = study_systems[name]
    s = ActiveControlSettings()
    grid = np.linspace(0.0, s.critical_search_max, s.campbell_points)
    want = critical_speeds(red, campbell(red, grid))
    # backward, axial rotation, forward, axial translation, backward (642 / 681 rpm forward)
    assert [c.mode_type for c in want][:3] == ["backward", "axial_rotation", "forward"]
    # the same grid steps, modes and refinement: the same roots, bit for bit here
    _same(_all_seen(red, grid), want, atol=0.0)
    first = next(c for c in want if _imbalance_forward(c))
    _same([lowest_critical_speed(red, grid, _imbalance_forward)], [first], atol=0.0)
    got = forward_critical_speed(red, s, name, reduced=red)
    assert (got.speed, got.mode_type, got.refined) == (first.speed, "forward", True)


def test_no_forward_critical_speed_in_range_is_refused(study_systems):
    red = study_systems["piezo"]
    s = ActiveControlSettings(critical_search_max=rpm(600.0))  # its forward: 681 rpm
    with pytest.raises(InputError, match="no forward-whirl critical speed of the piezo "
                                         "platform below critical_search_max = 600 rpm"):
        forward_critical_speed(red, s, "piezo platform", reduced=red)


def _forward_critical(h1: float, ip: float) -> np.ndarray:
    # forward circular whirl r = x + i y, phi = beta - i alpha, at omega = W (undamped):
    # (kx - m W^2)(kb + kx h1^2 - (It - Ip) W^2) - kx^2 h1^2 = 0, a quadratic in W^2
    roots = np.roots([M_TOT * (IT - ip), -(M_TOT * (KA + KX * h1**2) + KX * (IT - ip)),
                      KX * KA])
    return np.sqrt(np.sort(roots[(roots.real > 0) & (np.abs(roots.imag) < 1e-9)].real))


@pytest.mark.parametrize("ratio", [1.143, 0.98])
def test_the_lowest_forward_critical_speeds_are_the_closed_forms(paper_design, ratio):
    wheel = paper_design.wheel.with_spin_inertia(ratio * IT)
    system = reduced_model(wheel, _support(0.0223, beta=0.0))
    grid = rpm(np.linspace(0, 8000, 401))
    want = _forward_critical(0.0423, ratio * IT)  # one forward crossing for Ip > It, else 2
    got = [lowest_critical_speed(system, grid, _imbalance_forward)]
    if ratio < 1:
        got.append(lowest_critical_speed(
            system, grid, lambda c: _imbalance_forward(c) and c.speed > got[0].speed + 1.0))
    # Brent's XTOL; np.roots of the quadratic ~1e-13 relative
    np.testing.assert_allclose([c.speed for c in got], want, rtol=0, atol=2 * XTOL)
    assert lowest_critical_speed(  # nothing beyond them
        system, grid, lambda c: _imbalance_forward(c) and c.speed > want[-1] + 1.0) is None


def _perturbed(rng: np.random.Generator, paper_design) -> tuple[SecondOrderSystem, float]:  # type: ignore[no-untyped-def]
    # spin inertia 0.6-1.19 It (a rigid flywheel has Ip <= Ix + Iy = 0.042 kg m^2)
    wheel = paper_design.wheel.with_spin_inertia(rng.uniform(0.6, 1.19) * IT)
    beta = float(rng.choice([0.0, 1e-4, 1e-3]))
    support = _support(rng.uniform(-0.04, 0.04), beta, scale=rng.uniform(0.5, 2.0))
    return reduced_model(wheel, support), beta


def test_perturbed_rotors_on_coarse_grids_match_the_whole_path_and_the_closed_form(
        paper_design):
    # coarse grids (5 to 60 speeds up to 2000-8000 rpm) put several crossings, of either
    # whirl, in one step (one here: a forward and a backward whirl 3.7e-4 rad/s apart in
    # a step of 53 rad/s); the scan must find each crossing the whole path finds
    rng = np.random.default_rng(20261225)
    checked = 0
    for case in range(30):
        system, beta = _perturbed(rng, paper_design)
        grid = rpm(np.linspace(0.0, rng.uniform(2000.0, 8000.0), int(rng.integers(5, 61))))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # a coarse step's crossing may stay unrefined
            want = critical_speeds(system, campbell(system, grid))
            got = _all_seen(system, grid)
            # each the lowest above the one before, asked one by one (a few systems)
            one_by_one = _one_by_one(system, grid) if case < 5 else got
        # a run's tracking may bisect a step finer than the whole grid's: XTOL apart
        _same(got, want, atol=2 * XTOL)
        _same(one_by_one, want, atol=2 * XTOL)
        if beta == 0.0:  # every root below the grid's end is found, each within XTOL
            roots = _pencil_roots(system)
            roots = np.unique(np.round(roots[roots < grid[-1]], 6))
            found = np.array([c.speed for c in got if c.refined])
            assert all(np.abs(roots - s).min() <= 2 * XTOL for s in found)
            if all(c.refined for c in got):
                assert found.size == roots.size
                checked += 1
    assert checked >= 5  # the closed-form check ran on enough undamped systems


def test_a_step_where_one_branch_crosses_down_and_another_up_is_looked_at():
    # line omega = W on speeds 1, 2, 3; conjugates and an overdamped pair in every row
    def row(*f: float) -> list[complex]:
        return [*(-0.01 + 1j * x for x in f), *(-0.01 - 1j * x for x in f), -50.0, -60.0]

    speeds = np.array([1.0, 2.0, 3.0])
    # step 1-2: A 0.9 -> 2.1 crosses up, B 1.1 -> 1.9 down (one below the line at both
    # ends); step 2-3: A and B 2.5 and 6 from the line, nothing crosses
    lam = np.array([row(0.9, 1.1), row(2.1, 1.9), row(0.5, 9.0)])
    assert candidate_steps(lam, speeds, 1.0, slope=1.0).tolist() == [True, False]
    # a steep net crossing (slope 9.5 > the bound): found by the count
    lam = np.array([row(10.0), row(0.5), row(0.4)])
    assert candidate_steps(lam, speeds, 1.0, slope=1.0).tolist() == [True, False]


def test_a_step_where_a_mode_turns_overdamped_is_looked_at():
    # line omega = W on speeds 1, 2, 3; step 1-2: a mode far above the line (9 -> 8) and
    # one far from it turning overdamped (5 -> a real pair): no count below the line
    # changes and every distance is large, but no slope bound holds beside such a mode
    # (review1); step 2-3: nothing changes
    def row(*f: float, real: int = 0) -> list[complex]:
        pairs = [*(-0.01 + 1j * x for x in f), *(-0.01 - 1j * x for x in f)]
        return [*pairs, *([-40.0, -45.0] * real), -50.0, -60.0]

    speeds = np.array([1.0, 2.0, 3.0])
    lam = np.array([row(9.0, 5.0), row(8.0, real=1), row(9.5, real=1)])
    assert candidate_steps(lam, speeds, 1.0, slope=1.0).tolist() == [True, False]


def test_the_slope_bound_is_the_spin_to_tilt_inertia_ratio(paper_design):
    # h1 = 0 decouples tilt from translation: the tilt whirls' slopes tend to Ip / It
    # (w = [+/- Ip W + sqrt(Ip^2 W^2 + 4 It k)] / (2 It)), the largest M^-1 G1 eigenvalue
    system = reduced_model(paper_design.wheel, _support(-0.02, beta=1e-4))
    assert slope_bound(system) == pytest.approx(2.0 * IP / IT, rel=1e-12)  # SLOPE_MARGIN 2
    assert slope_bound(system.without_gyroscopics()) == 0.0


def test_a_bad_grid_or_order_is_refused_as_the_whole_path_refuses_it(paper_system):
    accept: Callable[[CriticalSpeed], bool] = lambda c: True  # noqa: E731
    with pytest.raises(InputError, match="strictly increasing"):
        lowest_critical_speed(paper_system, np.array([0.0, 2.0, 1.0]), accept)
    with pytest.raises(InputError, match="orders must be finite numbers > 0"):
        lowest_critical_speed(paper_system, np.array([0.0, 1.0]), accept, order=0.0)


def test_the_distance_test_scales_with_the_step_width():
    # line omega = W on speeds 2, 4, 6 (steps of 2, bound L = 1: a step is looked at when
    # d(Wa) + d(Wb) <= 2); one frequency above the line at each speed, no count change
    def row(x: float) -> list[complex]:
        return [-0.01 + 1j * x, -0.01 - 1j * x, -50.0, -60.0]

    speeds = np.array([2.0, 4.0, 6.0])
    # step 2-4: distances 0.9 and 0.9, sum 1.8 <= 2 (not <= 1: the width counts);
    # step 4-6: 0.9 and 3.0, sum 3.9 > 2
    lam = np.array([row(2.9), row(4.9), row(9.0)])
    assert candidate_steps(lam, speeds, 1.0, slope=1.0).tolist() == [True, False]
    # order 2 (line 4, 8, 12): distances 1.1, 3.1, 3.0, both sums above 2
    assert candidate_steps(lam, speeds, 2.0, slope=1.0).tolist() == [False, False]


@pytest.mark.parametrize("order", [0.4, 2.9])
def test_crossings_of_another_order_are_the_pencils_roots(paper_design, order):
    # the undamped rotor of the closed-form test: every W > 0 where a branch meets
    # omega = order W is a positive eigenvalue's 1 / sqrt of the pencil (module docstring);
    # the scan finds each one (refined, Brent's XTOL) as the whole path finds it
    system = reduced_model(paper_design.wheel, _support(0.0223, beta=0.0))
    grid = rpm(np.linspace(0, 8000, 401))
    want = critical_speeds(system, campbell(system, grid), orders=(order,))
    seen: list[CriticalSpeed] = []
    assert lowest_critical_speed(system, grid, lambda c: seen.append(c) is not None,
                                 order=order) is None
    _same(seen, want, atol=2 * XTOL)
    roots = _pencil_roots(system, order)
    roots = np.unique(np.round(roots[roots < grid[-1]], 6))
    assert roots.size >= 2 and all(c.refined and c.order == order for c in seen)
    np.testing.assert_allclose(sorted({round(c.speed, 6) for c in seen}), roots, rtol=0,
                               atol=2e-6)
    first = lowest_critical_speed(system, grid, lambda c: True, order=order)
    assert first is not None and abs(first.speed - roots[0]) <= 2 * XTOL


@pytest.mark.parametrize("step", [14, 15, 16, 31])
def test_a_run_across_two_scan_batches_is_looked_at_whole(paper_design, step):
    # the forward crossing of the closed-form test (Ip = 1.143 It) put inside grid step
    # `step` of a grid from above rest (speeds `step` and `step` + 1 straddle it, at the
    # middle): on this fine grid the steps about it are looked at too (their ends near the
    # line), a run across the batches of SCAN_CHUNK = 16 speeds (steps 15, 31 join them)
    wheel = paper_design.wheel.with_spin_inertia(1.143 * IT)
    system = reduced_model(wheel, _support(0.0223, beta=0.0))
    root = float(_forward_critical(0.0423, 1.143 * IT)[0])
    h = root / 40.0
    grid = root + (np.arange(48) - step - 0.5) * h
    assert grid[0] > 0 and grid[step] < root < grid[step + 1]
    got = lowest_critical_speed(system, grid, _imbalance_forward)
    assert got is not None and got.refined
    assert abs(got.speed - root) <= 2 * XTOL  # Brent's XTOL; np.roots ~1e-13 relative


@pytest.mark.parametrize("step", [15, 31])
def test_a_crossing_alone_in_the_step_joining_two_scan_batches_is_found(paper_design,
                                                                       step):
    # order 2.9, steeper than any branch (slopes 0 .. Ip / It = 1.14): on a grid of
    # spacing root / (step + 1) the steps beside the crossing's are not looked at, so the
    # step joining two batches (15: speeds 15 and 16) is the only one, and must be; the
    # lowest root (the pencil's) put in its middle, the grid from above rest
    system = reduced_model(paper_design.wheel, _support(0.0223, beta=0.0))
    root = float(_pencil_roots(system, 2.9)[0])
    h = root / (step + 1)
    grid = root + (np.arange(48) - step - 0.5) * h
    assert grid[0] > 0 and grid[step] < root < grid[step + 1]
    got = lowest_critical_speed(system, grid, lambda c: True, order=2.9)
    assert got is not None and got.refined and abs(got.speed - root) <= 2 * XTOL
    want = critical_speeds(system, campbell(system, grid), orders=(2.9,))[0]
    _same([got], [want], atol=2 * XTOL)


def test_a_heavily_damped_rotor_needs_the_slope_bound_and_matches_the_whole_path(
        paper_design):
    # the undamped rotor above with a heavy non-proportional damping (a random positive
    # C, norm 0.41 sqrt(max K max M)): modes turn oscillatory along the grid (3 to 5) and
    # two forward crossings at 138 and 139 rad/s share a step with no change of the count
    # below the line, found by the distance test only (with L = k alone they are missed);
    # the scan finds what the whole path finds on the same grid, the same 5 crossings
    base = reduced_model(paper_design.wheel, _support(0.0223, beta=0.0))
    rng = np.random.default_rng(179)
    A = rng.normal(size=(6, 6))
    C = A @ A.T
    c = rng.uniform(0.1, 1.0) * np.sqrt(np.asarray(base.K).max() * np.asarray(base.M).max())
    system = base.with_damping(c * C / np.linalg.norm(C))
    grid = np.linspace(0.0, 308.6076929501267, 33)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # crossings of modes turning oscillatory: unrefined
        want = critical_speeds(system, campbell(system, grid), orders=(0.5,))
        seen: list[CriticalSpeed] = []
        assert lowest_critical_speed(system, grid, lambda c: seen.append(c) is not None,
                                     order=0.5) is None
    assert len(want) == 5 and sum(c.mode_type == "forward" for c in want) == 4
    _same(seen, want, atol=2 * XTOL)
