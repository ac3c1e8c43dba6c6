"""Benchmark: coupling an isolated wheel to a bus of 200 and 2000 modes, and a speed sweep.

Run: ``python benchmarks/bench_coupling.py`` (``--quick``: the 200-mode bus only). The
paper's wheel (Zhou & Li 2012 Table 1) on its support with a free base
(:func:`wheeliso.models.six_dof.free_base_model`, 6 own dofs) coupled at the bus's node
``wheel`` (:func:`wheeliso.structure.coupling.couple`). The bus is synthetic, its size is
what matters: the six rigid-body modes of a 500 kg body (principal inertias 200, 250,
300 kg m^2, its centre of mass 0.5 m from the wheel), then ``N - 6`` elastic modes at
frequencies log-spaced from 20 Hz to 5 kHz, 0.5 % damping, and shapes of unit-variance
random numbers scaled by ``1 / sqrt(50 kg)`` (seeded) at two nodes, ``wheel`` and the
payload ``telescope``. The sweep is the payload's displacements under a 1 N force along
x at the spin frequency, at 201 speeds from 100 to 6000 rpm (not 0: a free bus has no
static response), three ways:

- general: :func:`wheeliso.analysis.response.harmonic_response` on the coupled system
  with its modal block removed, one complex LU of the dense ``n x n`` dynamic stiffness
  per speed. Above 500 modes it is timed on :data:`SAMPLE` speeds in batches of that
  size and scaled to 201 (one LU per speed, so linear in the speeds): a 201-speed batch
  would hold 201 complex 2006 x 2006 matrices (13 GB);
- fast: the same call on the coupled system as :func:`couple` makes it, with its
  :class:`~wheeliso.models.modal_block.ModalBlock`: ``harmonic_solve`` eliminates the
  bus's modes through their diagonal (a 12 x 12 solve per speed); its largest difference
  from the general solve on the sampled speeds, relative to the largest response, is
  printed, and the ratio of the two times;
- by hand: :func:`structured_sweep`, the same algebra written out for this one wheel (the
  bus's receptance at O), an independent check of the fast path on all 201 speeds.

Then the whole coupled analysis (the two stages of :mod:`wheeliso.pipeline.coupled`, as
the pipeline runs them: coupling, the eigen view and its check, the modes at rest, the
Campbell diagram and the critical speeds over 31 speeds 0-6600 rpm, the responses to
the imbalance) of the paper's design on a bus of :data:`STAGE_MODES` modes: six
rigid-body modes and the rest evenly spaced from 20 Hz to 5 kHz (a plate-like modal
density; the eigen view keeps those below 330 Hz, :mod:`wheeliso.structure.truncation`),
timed once. On the log-spaced bus above, half the 2000 modes are below 330 Hz: the
eigen view keeps 1000 and one state-space ``eig`` of it (one speed of the Campbell
diagram, one step of a critical speed's refinement) is timed instead, since the stage
would take tens of minutes.

Best of several repeats, wall time, one core; not part of the tests.
"""

from __future__ import annotations

import os
import sys
import timeit
from collections.abc import Callable
from dataclasses import replace

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from wheeliso import zhou_li_2012  # noqa: E402
from wheeliso.analysis import response_solve  # noqa: E402
from wheeliso.analysis.response import harmonic_response  # noqa: E402
from wheeliso.models.six_dof import FREE_BASE_DOF_NAMES, free_base_model  # noqa: E402
from wheeliso.models.system import SecondOrderSystem  # noqa: E402
from wheeliso.structure.coupling import PAYLOAD_DISPLACEMENTS, couple  # noqa: E402
from wheeliso.structure.modal_model import ModalStructure  # noqa: E402

SIZES = (200, 2000)
N_SPEEDS = 201
#: Speeds actually solved for the 2000-mode dense sweep (then scaled to N_SPEEDS).
SAMPLE = 8
#: The bus size of the coupled-stage timing.
STAGE_MODES = 2000


def synthetic_bus(n_modes: int, seed: int = 1) -> ModalStructure:
    """The synthetic bus of ``n_modes`` modes (module docstring)."""
    rng = np.random.default_rng(seed)
    mass, inertia = 500.0, np.array([200.0, 250.0, 300.0])
    pos = np.array([[0.0, 0.0, 0.0], [0.2, -0.1, 1.5]])  # wheel, telescope
    com = np.array([0.1, 0.2, 0.4])
    shapes = np.zeros((2, 6, n_modes))
    scale = np.concatenate([np.full(3, mass), inertia]) ** -0.5
    for i, p in enumerate(pos):
        r = p - com  # u_P = u_c + theta x r
        L = np.eye(6)
        L[:3, 3:] = -np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
        shapes[i, :, :6] = L * scale
    shapes[:, :, 6:] = rng.standard_normal((2, 6, n_modes - 6)) / np.sqrt(50.0)
    freqs = np.concatenate([np.zeros(6), np.geomspace(20.0, 5000.0, n_modes - 6)])
    damping = np.where(freqs > 0, 0.005, 0.0)
    return ModalStructure(
        name=f"synthetic bus, {n_modes} modes", frequencies_hz=freqs, damping_ratios=damping,
        node_names=("wheel", "telescope"), node_positions_m=pos, shapes=shapes,
        interface_nodes=("wheel",), output_nodes=("telescope",))


def structured_sweep(wheel: SecondOrderSystem, bus: ModalStructure, rpm: np.ndarray,
                     force: np.ndarray) -> np.ndarray:
    """The payload's displacement phasors (N, 6) under the wheel's input phasors ``force``
    (m,) at order 1, solved with the bus's modal block kept diagonal: with the base at O
    tied to the node (``x_O = Gamma eta``, no offset or turn here), ``D = diag(w_k^2 -
    w^2 + 2 i zeta_k w_k w)`` and the bus's receptance at O, ``H = Gamma D^-1 Gamma^T``,
    the wheel's own dofs ``a`` and ``x_O`` solve the 12 x 12 system
    ``[[Z_aa, Z_ab], [H Z_ba, I + H Z_bb]] [q_a; x_O] = [f_a; H f_b]``, then
    ``eta = D^-1 Gamma^T (f_b - Z_ba q_a - Z_bb x_O)``: O(N) per speed, not O(N^3)."""
    w = wheel.dense()
    base = np.array([w.dofs.index(d) for d in FREE_BASE_DOF_NAMES])
    own = np.setdiff1d(np.arange(w.n_dofs), base)
    gamma = bus.node_shape(bus.interface_nodes[0])  # (6, N)
    payload = bus.node_shape(bus.output_nodes[0])
    wk = 2 * np.pi * bus.frequencies_hz
    f = w.B @ force
    out = np.empty((rpm.size, 6), dtype=complex)
    for i, speed in enumerate(2 * np.pi * rpm / 60):
        om = speed  # order 1
        Z = w.K + 1j * om * (w.C + speed * w.G1) - om**2 * w.M
        d = wk**2 - om**2 + 2j * bus.damping_ratios * wk * om
        H = (gamma / d) @ gamma.T
        A = np.block([[Z[np.ix_(own, own)], Z[np.ix_(own, base)]],
                      [H @ Z[np.ix_(base, own)], np.eye(6) + H @ Z[np.ix_(base, base)]]])
        x = np.linalg.solve(A, np.concatenate([f[own], H @ f[base]]))
        r = f[base] - Z[np.ix_(base, own)] @ x[:own.size] - Z[np.ix_(base, base)] @ x[own.size:]
        out[i] = payload @ ((gamma.T @ r) / d)
    return out


def _best(fn: Callable[[], object], repeat: int) -> float:
    fn()  # warm up
    return min(timeit.repeat(fn, number=1, repeat=repeat))


RPM = np.linspace(100.0, 6000.0, N_SPEEDS)  # not 0: a free bus has no static response


def _forcing(system: SecondOrderSystem, n: int) -> np.ndarray:
    F = np.zeros((n, system.n_inputs), dtype=complex)
    F[:, system.input_index("Fx")] = 1.0
    return F


def _payload(system: SecondOrderSystem, rpm: np.ndarray) -> np.ndarray:
    y = harmonic_response(system, forcing=_forcing(system, rpm.size), speeds_rpm=rpm)
    return np.array([y.output(f"telescope_{d}") for d in PAYLOAD_DISPLACEMENTS]).T


def _general_sweep(system: SecondOrderSystem, n_modes: int,
                   rpm: np.ndarray = RPM) -> tuple[float, np.ndarray]:
    """The general (dense) sweep's time over the 201 speeds (scaled from SAMPLE speeds
    above 500 modes) and its payload response on the first SAMPLE speeds."""
    general = replace(system, modal_block=None)
    if n_modes <= 500:
        return _best(lambda: _payload(general, rpm), 3), _payload(general, rpm[:SAMPLE])
    chunk, response_solve.CHUNK = response_solve.CHUNK, SAMPLE
    try:
        t = _best(lambda: _payload(general, rpm[:SAMPLE]), 1) * rpm.size / SAMPLE
        return t, _payload(general, rpm[:SAMPLE])
    finally:
        response_solve.CHUNK = chunk


def main(sizes: tuple[int, ...] = SIZES) -> None:
    design = zhou_li_2012()
    wheel = free_base_model(design.wheel, design.support)
    force = np.zeros(wheel.n_inputs)
    force[wheel.inputs.index("Fx")] = 1.0
    print(f"wheel: {wheel.name}, {wheel.n_dofs} dofs; {N_SPEEDS} speeds, "
          f"{RPM[0]:.0f}-{RPM[-1]:.0f} rpm; one core")
    print(f"{'modes':>6} {'dofs':>5} {'couple':>10} {'general sweep':>14} {'fast sweep':>11} "
          f"{'fast/general':>13} {'vs general':>10} {'vs by hand':>10}")
    for n_modes in sizes:
        bus = synthetic_bus(n_modes)
        t_couple = _best(lambda b=bus: couple(wheel, b, at="wheel"), 3)  # type: ignore[misc]
        system = couple(wheel, bus, at="wheel")
        assert system.modal_block is not None
        t_general, ref = _general_sweep(system, n_modes)
        t_fast = _best(lambda s=system: _payload(s, RPM), 5)  # type: ignore[misc]
        fast = _payload(system, RPM)
        hand = structured_sweep(wheel, bus, RPM, force)
        d_general = np.abs(fast[:SAMPLE] - ref).max() / np.abs(ref).max()
        d_hand = np.abs(fast - hand).max() / np.abs(hand).max()
        note = "" if n_modes <= 500 else f" (general: x{N_SPEEDS / SAMPLE:.1f} from {SAMPLE})"
        print(f"{n_modes:>6} {system.n_dofs:>5} {t_couple * 1e3:7.1f} ms {t_general:12.2f} s "
              f"{t_fast * 1e3:8.1f} ms {t_fast / t_general:13.1e} {d_general:10.1e} "
              f"{d_hand:10.1e}{note}")


def even_bus(n_modes: int, seed: int = 1) -> ModalStructure:
    """:func:`synthetic_bus` with its elastic modes evenly spaced, 20 Hz to 5 kHz."""
    bus = synthetic_bus(n_modes, seed)
    f = np.concatenate([np.zeros(6), np.linspace(20.0, 5000.0, n_modes - 6)])
    return replace(bus, name=f"synthetic bus, {n_modes} modes evenly spaced", frequencies_hz=f)


def stage(n_modes: int = STAGE_MODES) -> None:
    """The coupled stage's time on :func:`even_bus` (module docstring) and one eigen-solve
    of the log-spaced bus's eigen view."""
    import tempfile
    import time
    from pathlib import Path

    from wheeliso.analysis.modal import modal
    from wheeliso.disturbance import check_disturbances
    from wheeliso.io.designfile.config import load_design
    from wheeliso.pipeline.coupled import coupled_eigen_stage
    from wheeliso.pipeline.stages import critical_orders, speed_grid
    from wheeliso.progress import Stages
    from wheeliso.structure.modal_file import save_structure
    from wheeliso.structure.truncation import truncated
    from wheeliso.study.pointing_metric import coupled_of

    example = Path(__file__).resolve().parents[1] / "examples" / "zhou_li_2012.toml"
    text = example.read_text().replace('reference = "zhou_li_2012"\n', "")
    text = text.replace("n_speeds = 1321", "n_speeds = 31")
    text += '\n[structure]\nfile = "bus.nc"\ninterface_node = "wheel"\n'
    with tempfile.TemporaryDirectory() as tmp:
        save_structure(even_bus(n_modes), Path(tmp) / "bus.nc")
        (Path(tmp) / "d.toml").write_text(text)
        design, settings = load_design(Path(tmp) / "d.toml")
        speeds = speed_grid(design, settings)
        t = time.perf_counter()
        orders = critical_orders(settings.harmonic_orders,
                                 check_disturbances(design.disturbances), design, speeds)
        c = coupled_eigen_stage(coupled_of(design, speeds, settings.harmonic_orders),
                                speeds, Stages.of(None), orders)
        seconds = time.perf_counter() - t
    assert c is not None and c.eigen_check is not None
    k = c.eigen_check
    print(f"coupled stage, {n_modes}-mode bus evenly spaced, {speeds.size} speeds: "
          f"{seconds:.1f} s (eigen view {k.n_kept} modes below {k.cut_hz:.0f} Hz, "
          f"{k.n_checked} in band agree to {k.max_error:.1e} at rest, to "
          f"{k.max_error_at_speed or 0.0:.1e} damped at the top speed; {len(c.critical)} "
          "critical speeds)")
    assert design.support is not None
    view = couple(free_base_model(design.wheel, design.support),
                  truncated(synthetic_bus(n_modes), k.cut_hz), at="wheel")
    t_one = _best(lambda: modal(view, 0.0), 1)
    print(f"log-spaced {n_modes}-mode bus: eigen view {view.n_dofs} dofs, one eigen-solve "
          f"{t_one:.1f} s (x {speeds.size} speeds for the Campbell diagram alone)")


if __name__ == "__main__":
    main(SIZES[:1] if "--quick" in sys.argv[1:] else SIZES)
    if "--quick" not in sys.argv[1:]:
        stage()
