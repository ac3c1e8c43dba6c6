"""Benchmark: four control laws over 500 speeds with margins (issue 13, "Speed").

Run: ``PYTHONPATH=src python benchmarks/bench_control_laws.py [--speeds 500] [--limit 30]
[--no-anti-windup]``.
Builds the paper's intelligent platform (examples/zhou_li_2012_control_laws.toml: 4
elements per segment, the study's Ritz basis of 24 modes + 9 static shapes), runs the
active-control study once (not timed), then times
:func:`wheeliso.control.study.compare.compare_laws` for velocity feedback, PPF, LQG and H2
(H2 skipped without slycot) over ``--speeds`` speeds from 0 to 4000 rpm: the design of
each law, its closed-loop eigenvalues and steady imbalance response at every speed, the
per-loop margins and the disk margins at two speeds; then, for each law, the clipped
run-up of ``control.limits`` (:func:`wheeliso.control.limits.clipped.clipped_run_up`: the
study's default ramp over 0.9 to 1.1 x the design speed in ``clipped_duration_s``, the
actuators clipped at ``--limit``, by default 30 V: below every law's peak demand in the
run, so the clipping engages, which the script prints law by law; the design's own
125 V limit is never reached; with anti-windup unless ``--no-anti-windup``). Prints the
wall and CPU time of each part; the target is on the CPU time of both together (a shared
machine stretches the wall time, hardly the CPU). Then, in the same process, the parts
issue 28 made faster against the way they ran before (``--no-paths`` skips it): each
law's closed-loop sweep and steady imbalance response closed and solved speed by speed
against the batched line in speed (:mod:`wheeliso.control.laws.speed_sweep`), and the
per-loop margins by python-control's ``stability_margins`` on an FRD (its spline) against
:func:`~wheeliso.control.laws.margins.loop_margins` (exact crossovers): CPU of each and
the ratio, with the largest difference of the results; and the sixth round's (issue 28,
docs/performance.md): the clipped run-up's right-hand side per evaluation, the free march
of a time record, the disk margin's plant response; and the seventh's: the clipped run of
each law integrated by ``solve_ivp``'s LSODA (before) and by ODEPACK's through ``odeint``
(now); and the eighth's: a Campbell's tracking with its step verdicts one by one and
batched, and a Campbell without gyroscopic term solved at every speed and once per
distinct matrix. Target: under 30 s. One BLAS thread
(set before numpy loads: with several threads on a shared machine OpenBLAS thrashes,
15x slower on 132 x 132 eigenproblems). ``--record`` writes the CPU rows to
benchmarks/performance.json (benchmarks/perf_record.py). Not a test.

``--floor [DESIGN ...]`` (default: the three control examples) prints instead, per design,
what a ``wheeliso analyze --no-figures`` run cannot do without (docs/performance.md, the
control examples' floor): the CPU of importing every module such a run imports, in a fresh
process (minimum of three; the libraries numpy, scipy.linalg, scipy.sparse.linalg,
scipy.optimize, orjson, slycot alone beside it), and, in a second fresh process, the CPU
of the run's LAPACK-level calls (numpy.linalg, scipy.linalg, scipy.sparse.linalg, slycot's
sb10hd) where they are made, each dense eigensolution with eigenvectors also timed as
``eigvals`` on the same matrix: the LAPACK floor counts it at that cost. matplotlib's
floor for the figures is ``benchmarks/drawing_floor.py DESIGN.toml``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import json  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402
from perf_record import Row, add_record_flag, record  # noqa: E402
from perf_record import best_cpu as _cpu  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "zhou_li_2012_control_laws.toml"
TARGET_S = 30.0
#: Default clipping limit [V]: below every law's peak demand in the run-up (52-88 V).
LIMIT_V = 30.0


def main() -> int:
    if sys.argv[1:2] == ["--floor"]:
        return floor(sys.argv[2:])
    if sys.argv[1:2] == ["--lapack-child"]:
        return lapack_child(sys.argv[2], sys.argv[3])
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--speeds", type=int, default=500)
    p.add_argument("--limit", type=float, default=LIMIT_V, metavar="VOLTS",
                   help=f"clip the run-ups here (default {LIMIT_V:g} V: below every law's "
                   "demand, so the clipping engages; 0: the design's voltage_limit_V)")
    p.add_argument("--no-anti-windup", action="store_true",
                   help="drive the laws' own states with the commanded voltage")
    p.add_argument("--no-paths", action="store_true",
                   help="skip timing the per-speed and FRD reference paths")
    add_record_flag(p)
    args = p.parse_args()

    from wheeliso.control.study.compare import compare_laws
    from wheeliso.control.study.run import active_control_study
    from wheeliso.io.designfile.config import load_design
    from wheeliso.pipeline import design_model
    from wheeliso.units import rpm

    design, _ = load_design(EXAMPLE)
    assert design.control is not None
    bare = design_model(design)
    study_cpu = time.process_time()
    result = active_control_study(bare, design.wheel, design.control)
    study_cpu = time.process_time() - study_cpu
    print(f"active-control study: {study_cpu:.1f} s CPU (stages, wall: "
          + ", ".join(f"{k} {v:.2f}" for k, v in result.timings.items()) + ")")
    speeds = rpm(np.linspace(0.0, 4000.0, args.speeds))
    wall, cpu = time.perf_counter(), time.process_time()
    cmp = compare_laws(result, design.control.compare, speeds, design.wheel)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    print(f"{len(cmp.laws)} laws ({', '.join(r.name for r in cmp.laws)}) over "
          f"{speeds.size} speeds on {result.modal_system.n_dofs} Ritz dofs: "
          f"{wall:.1f} s wall, {cpu:.1f} s CPU (target {TARGET_S:g} s)")
    for r in cmp.laws:
        print(f"  {r.name:9s} stable={r.stable_over_speed_range} "
              f"min zeta={r.min_damping_ratio:.2g} peak Fx_out={r.peak_Fx_out_N:.3g} N")
    for name, why in cmp.skipped:
        print(f"  {name}: {why}")
    if not args.no_paths:
        paths(result, [r.law for r in cmp.laws], [r.name for r in cmp.laws], speeds,
              design.wheel)
        study_paths(result, design)
        round6_paths(result, design, [r.law for r in cmp.laws], [r.name for r in cmp.laws],
                     args.limit or None)
        integrator_paths(result, design, [r.law for r in cmp.laws],
                         [r.name for r in cmp.laws], args.limit or None)
        campbell_paths(result, speeds)
    clipped_cpu = clipped_runs(design, result, [r.law for r in cmp.laws],
                               [r.name for r in cmp.laws], args.limit or None,
                               not args.no_anti_windup)
    total = cpu + clipped_cpu
    print(f"comparison + clipped run-ups: {total:.1f} s CPU (target {TARGET_S:g} s)")
    if args.record:
        record("bench_control_laws", [
            Row(f"{len(cmp.laws)} laws over {speeds.size} speeds with margins, CPU", round(cpu, 2),
                "s"),
            Row(f"clipped run-ups of the {len(cmp.laws)} laws, CPU", round(clipped_cpu, 2), "s"),
            Row("comparison + clipped run-ups, CPU", round(total, 2), "s", TARGET_S)], sys.argv)
    return 0 if total < TARGET_S else 1  # CPU: a busy machine stretches the wall time


def _per_speed(system: object, loops: object, law: object, speeds: np.ndarray,
               wheel: object) -> tuple[list[np.ndarray], np.ndarray]:
    """The sweep as it ran before issue 28: closed, solved and eigen-solved speed by speed."""
    from wheeliso.control.study.responses import input_amplitudes
    from wheeliso.disturbance import imbalance_phasor

    ph = imbalance_phasor(wheel, speeds, case="static")  # type: ignore[arg-type]
    lams, fx = [], np.empty(speeds.size)
    for i, W in enumerate(speeds):
        closed = law.close(system, loops, float(W))  # type: ignore[attr-defined]
        lams.append(closed.eigenvalues())
        Y = closed.steady_state(float(W), input_amplitudes(system, ph[i]))  # type: ignore[arg-type]
        fx[i] = abs(Y[closed.output_index("Fx_out")])
    return lams, fx


def _frd_margins(system: object, loops: object, law: object, speed: float) -> list[float]:
    """Phase margins [deg] of every loop by python-control's ``stability_margins`` on an
    FRD of the loop's response (the path of loop_margins before issue 28)."""
    from dataclasses import replace

    import control

    from wheeliso.control.laws import margins as mg
    from wheeliso.control.laws.law import plant_state_space
    from wheeliso.control.laws.output_feedback import closed_matrices

    of = mg.as_output_feedback(law, loops)  # type: ignore[arg-type]
    p = plant_state_space(system, loops, speed)  # type: ignore[arg-type]
    w = mg.frequency_grid(np.linalg.eigvals(closed_matrices(p, of)[0]))
    Z = of.sensor_rows(p)
    out = []
    for i in range(of.n_loops):
        keep = np.ones(of.n_loops)
        keep[i] = 0.0
        A = closed_matrices(p, replace(of, C_k=keep[:, None] * of.C_k,
                                       D_k=keep[:, None] * of.D_k))[0]
        r = A.shape[0] - p.A.shape[0]
        B = np.concatenate([p.B_va[:, i], np.zeros(r)])[:, None]
        C = of.gain * np.concatenate([of.D_k[i] @ Z, of.C_k[i]])[None, :]
        resp = mg._negative_siso(A, B, C, w)[0]
        _, pm, *_ = control.stability_margins(control.frd(resp, w), method="frd")
        out.append(mg._phase_margin(pm))
    return out


def _voltage_per_speed(system: object, loops: object, law: object, wheel: object,
                       disturbances: object, speeds: np.ndarray) -> np.ndarray:
    """voltage_demand's voltages as computed before issue 28: closed at every speed."""
    out = np.zeros((speeds.size, loops.n_pairs))  # type: ignore[attr-defined]
    for i, W in enumerate(speeds):
        cl = law.close(system, loops, float(W))  # type: ignore[attr-defined]
        idx = [cl.output_index(f"Va_{m}") for m in loops.names]  # type: ignore[attr-defined]
        for d in disturbances:  # type: ignore[attr-defined]
            one = np.zeros(len(idx))
            for h in d.harmonics(wheel, [W]):
                amps = {n: complex(p[0]) for n, p in h.phasors.items() if p[0] != 0}
                if amps:
                    one += np.abs(cl.steady_state(h.order * float(W), amps)[idx])
            out[i] = np.maximum(out[i], one)
    return out


def study_paths(result: object, design: object) -> None:
    """The study's law: voltage_demand over the working range closed per speed against
    the batched line; the 924-state eigensolution no longer made twice."""
    from wheeliso.control.limits.voltage import voltage_demand
    from wheeliso.disturbance import IMBALANCES

    system, loops, law = (result.modal_system, result.modal_loops,  # type: ignore[attr-defined]
                          result.law)  # type: ignore[attr-defined]
    wheel = design.wheel  # type: ignore[attr-defined]
    lo, hi = wheel.abs_speed_range
    w = np.linspace(lo, hi, 402)
    t0 = time.process_time()
    old = _voltage_per_speed(system, loops, law, wheel, IMBALANCES, w)
    t1 = time.process_time()
    new = voltage_demand(system, loops, law, wheel, IMBALANCES, w, 125.0).voltages
    t2 = time.process_time()
    d = float(np.max(np.abs(new - old)) / np.max(np.abs(old)))
    print(f"  voltage demand, {w.size} speeds x 3 imbalances: {t1 - t0:5.2f} / {t2 - t1:5.2f} s"
          f" = {(t1 - t0) / (t2 - t1):4.1f}x (within {d:.1e} of the peak)")
    full = law.close(result.platform.system, result.platform.loops,  # type: ignore[attr-defined]
                     float(result.speed))  # type: ignore[attr-defined]
    t0 = time.process_time()
    np.linalg.eigvals(full.A)
    print(f"  the study's duplicate eigensolution ({full.n_states} states) no longer made: "
          f"{time.process_time() - t0:.2f} s")


def _old_rhs(mod: Any, u: Any, limit: float) -> Any:
    """The clipped run-up's right-hand side as it was before issue 28's sixth round."""
    ns, k = mod.A0.shape[0], mod.V0.shape[0]
    r1, ra = (np.flatnonzero(np.any(m != 0, axis=1)) for m in (mod.A1, mod.Aa))
    rv = np.flatnonzero(np.any(mod.V1 != 0, axis=1))
    stack = np.vstack([mod.A0, mod.V0, mod.A1[r1], mod.Aa[ra], mod.V1[rv]])
    c1, c2, c3, c4 = (int(c) for c in np.cumsum([ns, k, r1.size, ra.size]))
    vu = bool(np.any(mod.Vu != 0))
    last: list[Any] = [None, None]  # u at the last time, as the library keeps it

    def rhs(tk: float, x: np.ndarray) -> np.ndarray:
        if last[0] != tk:
            last[0], last[1] = tk, u.one(tk)
        W, a, uk = last[1]
        y = stack @ x
        dx = y[:c1] + mod.B @ uk
        dx[r1] += W * y[c2:c3]
        if a != 0.0:
            dx[ra] += a * y[c3:c4]
        va = y[c1:c2]
        if vu:
            va = va + mod.Vu @ uk
        if rv.size:
            va[rv] += W * y[c4:]
        dx += mod.Bva @ (np.minimum(np.maximum(va, -limit), limit) - va)
        return dx

    return rhs


def _old_free_march(X: np.ndarray, Phi: np.ndarray, b: int = 32) -> None:
    """The free march before issue 28's sixth round: one matrix-vector product per block."""
    steps, n = X.shape[0] - 1, Phi.shape[0]
    powers = [Phi]
    for _ in range(1, b):
        powers.append(Phi @ powers[-1])
    stack = np.concatenate(powers)
    for k in range(0, steps, b):
        m = min(b, steps - k)
        X[k + 1:k + 1 + m] = (stack[:m * n] @ X[k]).reshape(m, n)


def round6_paths(result: object, design: object, laws: list[object], names: list[str],
                 limit: float | None) -> None:
    """Issue 28's sixth round in one process, old / new (minimum of three): the clipped
    run-up's right-hand side per evaluation (the same values bit for bit), the free march
    of a 30 000-step record and the disk margin's modal response (round-off apart)."""
    from wheeliso.analysis.run_up import run_up_disturbances
    from wheeliso.control.laws import margins as mg
    from wheeliso.control.laws.law import plant_state_space
    from wheeliso.control.laws.output_feedback import closed_matrices
    from wheeliso.control.laws.time_response import _free_march, discretise
    from wheeliso.control.limits.clipped import _start
    from wheeliso.control.limits.clipped_inputs import RunUpInputs
    from wheeliso.control.limits.clipped_model import clipped_model
    from wheeliso.control.limits.clipped_rhs import dynamics
    from wheeliso.disturbance.speed_profile import SpeedProfile

    system, loops = result.modal_system, result.modal_loops  # type: ignore[attr-defined]
    s, W = result.settings, float(result.speed)  # type: ignore[attr-defined]
    lim = s.actuator_limit if limit is None else limit
    profile = SpeedProfile.ramp(0.9 * W, 1.1 * W, s.clipped_duration)
    dists = run_up_disturbances(design.disturbances)  # type: ignore[attr-defined]
    u = RunUpInputs.build(system, design.wheel, dists, profile)  # type: ignore[attr-defined]
    print("issue 28, sixth round (CPU, old / new = ratio):")
    mods = []
    for name, law in zip(names, laws, strict=True):
        mod = clipped_model(system, loops, law, profile.max_abs_speed, True)  # type: ignore[arg-type]
        mods.append(mod)
        x0 = _start(law, system, loops, design.wheel, dists, 0.9 * W,  # type: ignore[arg-type, attr-defined]
                    mod.A0.shape[0], "steady")
        xs = [f * x0 for f in np.linspace(0.2, 3.0, 200)]  # unclipped to clipped
        old, new = _old_rhs(mod, u, lim), dynamics(mod, u, lim, 10**9)[0]
        same = all(old(0.3, x).tobytes() == new(0.3, x).tobytes() for x in xs)
        a, b = (_cpu(lambda f=f, xs=xs: [f(0.3, x) for x in xs], 9) / len(xs) * 1e6
                for f in (old, new))
        print(f"  {name:9s} clipped run-up right-hand side: {a:5.1f} / {b:5.1f} us per "
              f"evaluation = {a / b:4.2f}x (the same values bit for bit: {same})")
    mod = mods[0]
    Phi = discretise(mod.A0 + W * mod.A1, mod.B, 1e-4)[0]
    X0, X1 = np.zeros((30001, Phi.shape[0])), np.zeros((30001, Phi.shape[0]))
    X0[0] = X1[0] = np.random.default_rng(0).standard_normal(Phi.shape[0])
    a, b = _cpu(lambda: _old_free_march(X0, Phi)), _cpu(lambda: _free_march(X1, Phi))
    d = float(np.abs(X1 - X0).max() / np.abs(X0).max())
    print(f"  free march of 30 000 steps, {Phi.shape[0]} states: {a:.3f} / {b:.3f} s = "
          f"{a / b:4.2f}x (within {d:.1e} of the largest state)")
    for name, law in zip(names, laws, strict=True):
        of = mg.as_output_feedback(law, loops)  # type: ignore[arg-type]
        p = plant_state_space(system, loops, W)  # type: ignore[arg-type]
        w = mg.frequency_grid(np.linalg.eigvals(closed_matrices(p, of)[0]))
        lam, left, right = mg._modal_form(p.A, p.B_va, of.sensor_rows(p))
        inv = 1.0 / (1j * w[:, None] - lam[None, :])
        r_old = np.einsum("pk,wk,km->wpm", left, inv, right)
        r_new = mg._response(p.A, p.B_va, of.sensor_rows(p), w)
        a = _cpu(lambda le=left, iv=inv, ri=right: np.einsum("pk,wk,km->wpm", le, iv, ri))
        b = _cpu(lambda le=left, iv=inv, ri=right: (le[None] * iv[:, None]).reshape(
            -1, ri.shape[0]) @ ri)
        d = float(np.abs(r_new - r_old).max() / np.abs(r_old).max())
        print(f"  {name:9s} disk margin's plant response on {w.size} frequencies: "
              f"{a:.4f} / {b:.4f} s = {a / b:4.1f}x (within {d:.1e} of its largest)")


def paths(result: object, laws: list[object], names: list[str], speeds: np.ndarray,
          wheel: object) -> None:
    """CPU of the reference paths against the library's, law by law (module docstring)."""
    from wheeliso.control.laws.margins import loop_margins
    from wheeliso.control.study.compare import closed_loop_sweep, steady_sweep

    system, loops = result.modal_system, result.modal_loops  # type: ignore[attr-defined]
    W = float(result.speed)  # type: ignore[attr-defined]
    print("paths made faster by issue 28 (CPU, before / now = ratio; largest difference):")
    for name, law in zip(names, laws, strict=True):
        t0 = time.process_time()
        lams, fx0 = _per_speed(system, loops, law, speeds, wheel)
        t1 = time.process_time()
        sweep = closed_loop_sweep(system, loops, law, speeds)
        fx, _ = steady_sweep(system, loops, law, speeds, wheel)
        t2 = time.process_time()
        dre = max(abs(float(a.real.max()) - float(b)) / float(np.abs(a).max())
                  for a, b in zip(lams, sweep.max_real, strict=True))
        dfx = float(np.max(np.abs(fx - fx0)) / np.max(np.abs(fx0)))
        print(f"  {name:9s} sweep of {speeds.size} speeds: {t1 - t0:5.2f} / {t2 - t1:5.2f} s "
              f"= {(t1 - t0) / (t2 - t1):4.1f}x (Fx_out within {dfx:.1e} of its peak, "
              f"max Re(lambda) {dre:.1e} of |lambda|)")
        t0 = time.process_time()
        old = _frd_margins(system, loops, law, W)
        t1 = time.process_time()
        new = [m.phase_margin_deg for m in loop_margins(system, loops, law, W)]
        t2 = time.process_time()
        dpm = max(abs(a - b) for a, b in zip(old, new, strict=True))
        print(f"  {name:9s} loop margins: {t1 - t0:5.2f} / {t2 - t1:5.2f} s "
              f"= {(t1 - t0) / (t2 - t1):4.1f}x (phase margins within {dpm:.2g} deg)")


def _old_integrate(mod: Any, u: Any, t: np.ndarray, x0: np.ndarray, limit: float,
                   rtol: float, atol: np.ndarray) -> np.ndarray:
    """The clipped run-up's integration before issue 28's seventh round: ``solve_ivp``'s
    LSODA with ``t_eval`` (the same ODEPACK code, the same right-hand side, Jacobian and
    tolerances)."""
    from scipy.integrate import solve_ivp

    from wheeliso.control.limits.clipped_rhs import dynamics

    rhs, jac, _ = dynamics(mod, u, limit, 10**9)
    sol = solve_ivp(rhs, (float(t[0]), float(t[-1])), x0, method="LSODA", t_eval=t,
                    rtol=rtol, atol=atol, jac=jac)
    assert sol.success, sol.message
    return np.asarray(sol.y.T, dtype=float)


def integrator_paths(result: object, design: object, laws: list[object], names: list[str],
                     limit: float | None) -> None:
    """Issue 28's seventh round, old / new alternately (minimum of two each): the clipped
    run of each law's run-up integrated by ``solve_ivp``'s LSODA against ODEPACK's LSODA
    through ``odeint`` (:func:`wheeliso.control.limits.clipped._integrate`), with the
    largest difference of the states over their group's steady amplitude (the scale of
    the per-state ``atol``)."""
    from wheeliso.analysis.run_up import run_up_disturbances, run_up_samples
    from wheeliso.control.limits import clipped as cl
    from wheeliso.control.limits.clipped_inputs import RunUpInputs
    from wheeliso.control.limits.clipped_model import clipped_model
    from wheeliso.disturbance.speed_profile import SpeedProfile

    system, loops = result.modal_system, result.modal_loops  # type: ignore[attr-defined]
    s, W = result.settings, float(result.speed)  # type: ignore[attr-defined]
    lim = s.actuator_limit if limit is None else limit
    lo, hi = s.clipped_speeds or (0.9 * W, 1.1 * W)
    profile = SpeedProfile.ramp(lo, hi, s.clipped_duration)
    dists = run_up_disturbances(design.disturbances)  # type: ignore[attr-defined]
    u = RunUpInputs.build(system, design.wheel, dists, profile)  # type: ignore[attr-defined]
    t = np.linspace(profile.start, profile.times[-1],
                    run_up_samples(profile, dists, design.wheel, 32))  # type: ignore[attr-defined]
    print(f"issue 28, seventh round (CPU of the clipped run at {lim:.3g} V, old solve_ivp "
          "LSODA / new odeint LSODA = ratio):")
    for name, law in zip(names, laws, strict=True):
        mod = clipped_model(system, loops, law, profile.max_abs_speed, s.anti_windup)  # type: ignore[arg-type]
        x0 = cl._start(law, system, loops, design.wheel, dists, float(profile.speeds[0]),  # type: ignore[arg-type, attr-defined]
                       mod.A0.shape[0], "steady")
        tol = cl._state_scale(mod, u, system.n_dofs) * cl.ATOL_RELATIVE
        got: dict[str, list[float]] = {"old": [], "new": []}
        out: dict[str, np.ndarray] = {}
        for which in ("old", "new", "new", "old"):
            c = time.process_time()
            out[which] = (_old_integrate(mod, u, t, x0, lim, cl.DEFAULT_RTOL, tol)
                          if which == "old" else
                          cl._integrate(mod, u, t, x0, lim, "LSODA", cl.DEFAULT_RTOL, tol)[0])
            got[which].append(time.process_time() - c)
        a, b = min(got["old"]), min(got["new"])
        d = float((np.abs(out["new"] - out["old"]).max(axis=0)
                   / (tol / cl.ATOL_RELATIVE)).max())  # over its group's steady amplitude
        print(f"  {name:9s} clipped run: {a:5.2f} / {b:5.2f} s = {a / b:4.2f}x "
              f"(states within {d:.1e} of their scale)", flush=True)


def campbell_paths(result: object, speeds: np.ndarray) -> None:
    """Issue 28's eighth round, old / new alternately (minimum of three each), on the
    study's Ritz system over ``speeds`` (500 by default: every step wider than the span
    over ``RESOLUTION``, as in ``zhou_li_2012_control_laws``' Campbells): the tracking
    with each step looked at judged by :func:`~wheeliso.analysis.campbell_tracking._through`
    one by one (old: ``_unresolved_steps`` made to open every step, which is what the loop
    did) against the batched verdicts, and the Campbell without gyroscopic term with
    ``np.linalg.eig`` at every speed (old) against each distinct matrix solved once; the
    diagrams compared bit for bit."""
    from wheeliso.analysis import campbell_tracking as ct
    from wheeliso.analysis import modal as md
    from wheeliso.analysis.campbell import campbell

    system = result.modal_system  # type: ignore[attr-defined]
    plain = system.without_gyroscopics()
    batched, distinct = ct._unresolved_steps, md._eig_distinct

    def every_step(*a: Any) -> np.ndarray:
        return np.ones(len(a[4]), dtype=bool)

    print(f"issue 28, eighth round (CPU of a Campbell of {system.n_dofs} dofs at "
          f"{speeds.size} speeds, old / new = ratio):")
    for what, sysm, attr, old_f, new_f in (
            ("tracking's step verdicts", system, "_unresolved_steps", every_step, batched),
            ("no gyroscopic term, eig", plain, "_eig_distinct", np.linalg.eig, distinct)):
        mod = ct if attr == "_unresolved_steps" else md
        got: dict[str, list[float]] = {"old": [], "new": []}
        out: dict[str, Any] = {}
        for which in ("old", "new", "new", "old", "old", "new"):
            setattr(mod, attr, old_f if which == "old" else new_f)
            try:
                c = time.process_time()
                out[which] = campbell(sysm, speeds)
                got[which].append(time.process_time() - c)
            finally:
                setattr(mod, attr, new_f)
        a, b = min(got["old"]), min(got["new"])
        same = all(np.array_equal(getattr(out["old"], k), getattr(out["new"], k))
                   for k in ("eigenvalues", "shapes", "types"))
        print(f"  {what:26s} {a:5.3f} / {b:5.3f} s = {a / b:5.1f}x "
              f"(the same diagram bit for bit: {same})", flush=True)


def clipped_runs(design: object, result: object, laws: list[object], names: list[str],
                 limit: float | None, anti_windup: bool) -> float:
    """CPU seconds of the clipped run-up of every law (a law whose clipped run fails,
    e.g. chatters past the solver bound, is reported with its message)."""
    from wheeliso.analysis.run_up import run_up_disturbances
    from wheeliso.control.limits.clipped import clipped_run_up
    from wheeliso.disturbance.speed_profile import SpeedProfile
    from wheeliso.errors import InputError

    s = result.settings  # type: ignore[attr-defined]
    lo, hi = s.clipped_speeds or (0.9 * result.speed, 1.1 * result.speed)  # type: ignore[attr-defined]
    profile = SpeedProfile.ramp(lo, hi, s.clipped_duration)
    dists = run_up_disturbances(design.disturbances)  # type: ignore[attr-defined]
    limit = s.actuator_limit if limit is None else limit
    print(f"clipped run-ups at {limit:.3g} V, anti-windup {'on' if anti_windup else 'off'}:")
    total = 0.0
    for name, law in zip(names, laws, strict=True):
        cpu = time.process_time()
        try:
            sim = clipped_run_up(result.modal_system, result.modal_loops, law,  # type: ignore[attr-defined]
                                 design.wheel, dists, profile, limit,  # type: ignore[attr-defined]
                                 anti_windup=anti_windup)
            demand = float(np.max(np.abs(sim.va_linear)))
            peak = float(np.max(np.abs(sim.va_commanded)))
            state = "ENGAGED" if demand > limit else "not reached"
            what = (f"{sim.times.size} samples, {sim.evaluations} evaluations; peak demand "
                    f"{demand:.3g} V (linear run) vs limit {limit:.3g} V: {state}, "
                    f"saturated {100 * sim.saturated_fraction:.0f} % of the time, peak "
                    f"command {peak:.3g} V; peak Fx_out {sim.peak('Fx_out', clipped=False):.4g}"
                    f" -> {sim.peak('Fx_out'):.4g} N")
        except (InputError, RuntimeError) as exc:
            what = f"failed: {exc}"
        cpu = time.process_time() - cpu
        total += cpu
        print(f"  clipped run-up {name:9s} {cpu:6.1f} s CPU ({what})", flush=True)
    return total


FLOOR_EXAMPLES = ("zhou_li_2012_control_laws", "zhou_li_2012_actuator_limits",
                  "zhou_li_2012_intelligent")
_LIBS = ("numpy", "scipy.linalg", "scipy.sparse.linalg", "scipy.optimize", "orjson", "slycot")
_MODULES_OF_RUN = """
import json, sys
from wheeliso.cli import main
main(["analyze", sys.argv[1], "--out", sys.argv[2], "--quiet", "--no-figures"])
print(json.dumps(sorted(m for m in sys.modules if not m.startswith("_"))))
"""


def _import_cpu(names: list[str]) -> float:
    code = ("import importlib, time\nt = time.process_time()\n"
            + "".join(f"try: importlib.import_module({n!r})\nexcept Exception: pass\n"
                      for n in names)
            + "print(time.process_time() - t)")
    return min(float(subprocess.run([sys.executable, "-c", code], capture_output=True,
                                    text=True, check=True).stdout) for _ in range(3))


def floor(designs: list[str]) -> int:
    """``--floor``: the imports and the LAPACK floor of each design (module docstring)."""
    paths_ = [Path(d) for d in designs] or [ROOT / "examples" / f"{e}.toml"
                                            for e in FLOOR_EXAMPLES]
    for design in paths_:
        with tempfile.TemporaryDirectory() as tmp:
            run = subprocess.run([sys.executable, "-c", _MODULES_OF_RUN, str(design),
                                  f"{tmp}/out"], capture_output=True, text=True, check=True)
            mods = json.loads(run.stdout.strip().splitlines()[-1])
            libs = [m for m in _LIBS if m in mods]
            print(f"{design.stem}: imports {_import_cpu(mods):.2f} s CPU ({len(mods)} "
                  f"modules; the libraries alone {_import_cpu(libs):.2f} s)", flush=True)
            subprocess.run([sys.executable, __file__, "--lapack-child", str(design),
                            f"{tmp}/out2"], check=True)
    return 0


def lapack_child(design: str, out: str) -> int:
    """``--lapack-child``: time the LAPACK-level calls of one run (a fresh process)."""
    import scipy.linalg
    import scipy.sparse.linalg

    calls: dict[tuple[str, str], list[float]] = {}
    eigvals_of_eig = [0.0, 0.0]  # eig's own CPU, and eigvals' on the same matrices
    busy = [False]
    eigvals = np.linalg.eigvals

    def wrap(module: Any, name: str) -> None:
        f = getattr(module, name)

        def timed(*a: Any, **k: Any) -> Any:
            if busy[0]:
                return f(*a, **k)
            busy[0] = True
            t = time.process_time()
            try:
                return f(*a, **k)
            finally:
                dt = time.process_time() - t
                shape = getattr(a[0], "shape", ()) if a else ()
                row = calls.setdefault((f"{module.__name__}.{name}", str(shape[-2:])),
                                       [0, 0.0])
                row[0] += 1
                row[1] += dt
                if module is np.linalg and name == "eig":
                    t = time.process_time()
                    eigvals(*a)
                    eigvals_of_eig[0] += time.process_time() - t
                    eigvals_of_eig[1] += dt
                busy[0] = False

        setattr(module, name, timed)

    for name in ("eig", "eigvals", "solve", "cholesky", "svd", "lstsq", "inv", "qr", "eigh",
                 "eigvalsh"):
        wrap(np.linalg, name)
    for name in ("expm", "solve_continuous_are", "solve_continuous_lyapunov", "lu_factor",
                 "lu_solve", "eigh", "schur", "eig", "eigvals", "solve", "cho_factor",
                 "svd", "qr", "matrix_balance", "hessenberg"):
        wrap(scipy.linalg, name)
    for name in ("splu", "spsolve", "eigsh", "eigs"):
        wrap(scipy.sparse.linalg, name)
    try:
        import slycot
        wrap(slycot, "sb10hd")
    except ImportError:
        pass
    from wheeliso.cli import main as cli

    cli(["analyze", design, "--out", out, "--quiet", "--no-figures"])
    lapack = sum(v[1] for v in calls.values())
    eig, as_eigvals = eigvals_of_eig[1], eigvals_of_eig[0]
    print(f"  LAPACK-level calls {lapack:.2f} s CPU, of which eig with vectors {eig:.2f} s "
          f"({as_eigvals:.2f} s as eigvals): LAPACK floor {lapack - eig + as_eigvals:.2f} s")
    for (name, shape), (n, cpu) in sorted(calls.items(), key=lambda kv: -kv[1][1])[:8]:
        print(f"  {cpu:7.3f} s {n:6d} x {name} {shape}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
