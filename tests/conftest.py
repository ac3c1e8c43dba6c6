"""Shared fixtures: the paper's design, its reduced model and its analysis, and the
expensive runs several test files only read (two CLI runs, one control study), each
run once per session."""

from __future__ import annotations

import os

# One BLAS thread per test process, set before numpy is first imported (pytest imports
# this file before any test module). The suite's matrices are small to moderate (the
# laminated platform's state matrices are ~10^3 wide), where a second OpenBLAS thread
# gains little and, on a machine shared with other jobs, its spinning threads made the
# control tests 3-5x slower in wall time (tests/control/test_study.py: 5 s with one
# thread, 19-25 s with the default, on 2 cores at load 4). Only the threads change, not
# a number a test checks; set the variable beforehand to run with more.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import contextlib  # noqa: E402
import io  # noqa: E402
from collections.abc import Callable  # noqa: E402
from dataclasses import dataclass  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from wheeliso import (  # noqa: E402
    Design,
    DesignAnalysis,
    ElasticSupport,
    SecondOrderSystem,
    Wheel,
    analyze_design,
    reduced_model,
    zhou_li_2012,
)
from wheeliso.cli import main  # noqa: E402
from wheeliso.control.study.results import ActiveControlResult  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def paper_design() -> Design:
    """Zhou & Li (2012) Table 1 wheel on the section 3.3.1 support."""
    return zhou_li_2012()


@pytest.fixture(scope="session")
def paper_system(paper_design: Design) -> SecondOrderSystem:
    """Reduced 6-DOF model of the paper's design (Eq. 7)."""
    return reduced_model(paper_design.wheel, paper_design.support)


@pytest.fixture(scope="session")
def paper_analysis(paper_design: Design) -> DesignAnalysis:
    """``analyze_design(paper_design)`` with the default settings, run once for the tests
    that only read it (the result is frozen)."""
    return analyze_design(paper_design)


def _reduced_closed_forms(design: Design) -> tuple[np.ndarray, np.ndarray]:
    """Radial (x, beta) frequencies at rest [rad/s], m It w^4 - (m (ka + kx h1^2) + It kx)
    w^2 + kx ka = 0, and forward critical speeds [rad/s],
    (kx - m W^2)(ka + kx h1^2 - (It - Ip) W^2) - kx^2 h1^2 = 0, of an undamped design
    (Eq. 7; the damping 1e-4 s Ks of the built-in design moves both by < 1e-5 relative)."""
    kx, _, _, ka, _, _ = design.support.stiffness
    h1, m, it, ip = (design.support.h1, design.wheel.mass, design.wheel.inertia[0],
                     design.wheel.spin_inertia)
    b = m * (ka + kx * h1**2) + it * kx
    disc = np.sqrt(b**2 - 4 * m * it * kx * ka)
    radial = np.sqrt(np.array([b - disc, b + disc]) / (2 * m * it))
    r = np.roots([m * (it - ip), -(m * (ka + kx * h1**2) + kx * (it - ip)), kx * ka])
    forward = np.sort(np.sqrt(r[(r.real > 0) & (np.abs(r.imag) < 1e-9)].real))
    return radial, forward


@pytest.fixture(scope="session")
def reduced_closed_forms() -> Callable[[Design], tuple[np.ndarray, np.ndarray]]:
    """Closed forms of the reduced model: radial frequencies at rest and forward critical
    speeds [rad/s] of a design (see :func:`_reduced_closed_forms`)."""
    return _reduced_closed_forms


def _forward_synchronous_det(W: float, wheel: Wheel, support: ElasticSupport) -> float:
    """det of the two-body wheel's forward synchronous whirl (omega = W) equations in
    complex coordinates u = x + i y, theta = beta - i alpha of base (b) and flywheel (f),
    written by hand (support Eq. 7 on the base, bearing springs between the bodies); the
    gyroscopic stiffening of a forward whirl is + Ifz W omega (Eq. 7's sign), so the
    flywheel's tilt row carries -(Ifx - Ifz) W^2."""
    b = wheel.bearing
    assert b is not None
    kx, ka, h = support.stiffness[0], support.stiffness[3], support.h1
    kr, kt = b.radial_stiffness, b.rocking_stiffness
    K = np.array([[kx + kr, -kx * h, -kr, 0.0],
                  [-kx * h, ka + kx * h**2 + kt, 0.0, -kt],
                  [-kr, 0.0, kr, 0.0],
                  [0.0, -kt, 0.0, kt]])
    mb, ibx = wheel.base.mass, wheel.base.inertia[0]
    mf, ifx, ifz = wheel.flywheel.mass, wheel.flywheel.inertia[0], wheel.flywheel.inertia[2]
    return float(np.linalg.det(K - W**2 * np.diag([mb, ibx, mf, ifx - ifz])))


@pytest.fixture(scope="session")
def forward_whirl_det() -> Callable[[float, Wheel, ElasticSupport], float]:
    """The two-body wheel's forward synchronous whirl determinant (see
    :func:`_forward_synchronous_det`); its roots in W are the forward critical speeds of
    the undamped model."""
    return _forward_synchronous_det


@dataclass(frozen=True)
class CliRun:
    """One finished ``wheeliso analyze ... --out <out> --quiet`` run (exit status 0):
    its output folder and what it printed."""

    out: Path
    stdout: str
    stderr: str


def _analyze_quietly(out: Path, *args: str) -> CliRun:
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        status = main(["analyze", *args, "--out", str(out), "--quiet"])
    assert status == 0, stderr.getvalue()
    return CliRun(out, stdout.getvalue(), stderr.getvalue())


# The two CLI runs several test files only read. Each is the same command those files
# ran on their own (one run instead of three, or two); a test that writes into, removes
# or replaces files of an output folder makes its own run and must not use these.
@pytest.fixture(scope="session")
def builtin_run(tmp_path_factory: pytest.TempPathFactory) -> CliRun:
    """``wheeliso analyze --out <out> --quiet``: the built-in design (no design file)."""
    return _analyze_quietly(tmp_path_factory.mktemp("builtin") / "out")


@pytest.fixture(scope="session")
def example_run(tmp_path_factory: pytest.TempPathFactory) -> CliRun:
    """``wheeliso analyze examples/zhou_li_2012.toml --out <out> --quiet``."""
    return _analyze_quietly(tmp_path_factory.mktemp("example") / "out",
                            str(ROOT / "examples" / "zhou_li_2012.toml"))


@pytest.fixture(scope="session")
def paper_control_fe() -> SecondOrderSystem:
    """The paper's platform (2 elements per segment) under the Table 1 wheel: the study's
    numbers are mesh-independent to < 1e-5 between 1, 2 and 4 (docs/control.md)."""
    from wheeliso.fe import FoldedBeamPlatform
    from wheeliso.fe.model import wheel_on_platform

    return wheel_on_platform(FoldedBeamPlatform(elements_per_segment=2), zhou_li_2012().wheel)


@pytest.fixture(scope="session")
def paper_control_study(paper_control_fe: SecondOrderSystem) -> ActiveControlResult:
    """The active-control study of ``paper_control_fe``, run once for tests/control/
    test_study.py and tests/papers/test_zhou_li_2012_control.py, which only read it.
    Short records keep it fast; the controlled loop settles in < 3 s (z w of the slowest
    controlled whirl mode ~ 0.027 * 72 rad/s ~ 1.9 1/s)."""
    from wheeliso.control import active_control_study
    from wheeliso.control.study.run import ActiveControlSettings

    fast = ActiveControlSettings(n_modes=12, imbalance_duration=8.0, harmonic_duration=4.0,
                                 impulse_duration=2.0)
    return active_control_study(paper_control_fe, zhou_li_2012().wheel, fast)


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--full", action="store_true", default=False,
        help="run the whole suite, the tests marked slow included (the README's Quick start "
             "and .ci/run do); without it those are deselected, for a fast developer run")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if config.getoption("--full"):
        return
    slow = [item for item in items if item.get_closest_marker("slow") is not None]
    if slow:
        config.hook.pytest_deselected(items=slow)
        items[:] = [item for item in items if item.get_closest_marker("slow") is None]


@pytest.fixture
def count_solves(monkeypatch: pytest.MonkeyPatch) -> Callable[[object], list[int]]:
    """``count_solves(module)`` replaces ``module.disturbance_response`` by a wrapper that
    records the number of speeds of each call (its fourth argument) in the list returned,
    then solves as before: which stage solves what, read by the tests of work not done
    twice (tests/unit/test_swept_response.py, tests/study/test_peaks_from_check.py)."""

    def patch(module: object) -> list[int]:
        solved: list[int] = []
        real = module.disturbance_response  # type: ignore[attr-defined]

        def counted(*args, **kw):  # type: ignore[no-untyped-def]
            solved.append(int(np.size(args[3])))
            return real(*args, **kw)

        monkeypatch.setattr(module, "disturbance_response", counted)
        return solved

    return patch
