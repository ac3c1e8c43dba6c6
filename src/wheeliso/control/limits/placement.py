"""Where to put the piezo layers: candidate placements ranked by modal Hankel singular values.

A placement is a set of (beam, segment) pairs, each one sensor/actuator pair (one
electrode per segment, :func:`~wheeliso.control.piezo.layers.piezo_platform` with
``pairs=``). For each candidate the laminated platform is built (the layers' own mass and
stiffness included) and measured on its modes at rest (mass-normalised ``U``, damping
``2 zeta_i w_i = u_i^T C u_i``):

* **Which modes matter.** Those below ``1.2 x`` the highest excitation frequency of the
  design's disturbances over the working range (``max |h| |W|``) that the disturbances
  load: ``|u_i^T B F_h(W)| > 1e-6`` of the largest modal load over the range. For the
  imbalance these are the lateral and rocking modes; the axial translation and rotation
  are not loaded (Zhou & Li 2012 Eq. 5: no ``Fz``, no ``Tz``).
* **Modal measure (Gawronski, "Dynamics and Control of Structures", 1998, ch. 4).** Each
  mode with its actuators ``b_i = u_i^T B_a`` and velocity sensors ``c_i = S_v u_i`` is a
  two-state system; its Hankel singular value from the exact controllability and
  observability Gramians (``scipy.linalg.solve_continuous_lyapunov``) is close to
  ``||b_i|| ||c_i|| / (4 zeta_i w_i)`` for light damping. Modes of (nearly) equal
  frequency (``1e-3`` relative: the symmetric pairs of an axisymmetric platform) are
  measured together and mode ``j`` of a cluster gets its ``2 j``-th largest value, so
  a single actuator that reaches only one direction of a pair scores zero for the other.
  The score of a placement is its weakest mode that matters.
* **Flags (PBH).** Every mode of the first ``n_modes`` is tested for controllability
  (:func:`~wheeliso.control.study.controllability.controllability`, actuators ``B_a``) and
  observability (the dual test on the velocity sensors) at rest, at the evaluation
  speed and at the top of the range; a mode that matters and fails either test is
  *missed* (so is a mode whose Hankel singular value is below ``1e-8`` of the
  placement's largest: a zero by symmetry, up to round-off, passes PBH), and the
  placement ranks after every placement that misses none.
* **Damping.** The ``top`` best placements are closed with the design's law on their
  control Ritz basis at the evaluation speed; the six platform modes are matched
  before/after control as in Table 4 (:func:`~wheeliso.control.study.damping_table.damping_table`)
  and the damping of those whose type the disturbances drive there
  (:data:`~wheeliso.analysis.critical.EXCITING_LOADS`: the forward whirls for the
  imbalance) is reported.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from wheeliso.analysis.critical import EXCITING_LOADS
from wheeliso.analysis.modal import mode_type_name
from wheeliso.as_data import AsData
from wheeliso.control.laws.law import ControlLaw
from wheeliso.control.limits.candidates import placement_candidates
from wheeliso.control.piezo.layers import PiezoPlatform, piezo_platform
from wheeliso.control.piezo.patches import Patch, Placement
from wheeliso.control.study.basis import control_basis
from wheeliso.control.study.controllability import controllability, modal_model
from wheeliso.control.study.damping_table import damping_table
from wheeliso.control.study.run import MODE_LABELS
from wheeliso.control.study.settings import ActiveControlSettings
from wheeliso.disturbance import Disturbance
from wheeliso.errors import InputError
from wheeliso.models.system import SecondOrderSystem
from wheeliso.wheel import Wheel

FloatArray = NDArray[np.float64]

__all__ = ["PlacementRow", "PlacementRanking", "modal_hankel", "rank_placements",
           "MAX_PLACEMENTS"]

#: Most candidate placements of one ranking (each builds a laminated FE platform).
MAX_PLACEMENTS = 64
#: Modes of (nearly) equal frequency are measured together within this relative gap.
_CLUSTER_RTOL = 1e-3
_PBH_RTOL = 1e-8
#: A mode whose Hankel singular value is below this share of the placement's largest is
#: reached in name only (a symmetry zero up to round-off passes PBH): it counts as missed.
_WEAK_RTOL = 1e-8


@dataclass(frozen=True, eq=False)
class PlacementRow:
    """One candidate: its modal measure, PBH flags and (top few) closed-loop damping.

    ``modes`` names the modes that matter on this placement's platform and ``hankel``
    holds one value per mode that matters;
    ``uncontrollable``/``unobservable`` name the modes of the first ``n_modes`` that
    fail PBH at some checked speed; ``missed`` those of them that matter;
    ``damping`` the closed-loop damping ratios at the evaluation speed of the platform
    modes the disturbances drive there (``damped_modes``: e.g. the forward whirls for
    the imbalance; ``None`` outside the top few); ``patches`` the candidate's patches
    (empty: whole segments).
    """

    name: str
    pairs: tuple[tuple[int, int], ...]
    modes: tuple[str, ...]
    frequencies_hz: FloatArray
    hankel: FloatArray
    uncontrollable: tuple[str, ...]
    unobservable: tuple[str, ...]
    missed: tuple[str, ...]
    damping: FloatArray | None = None
    damped_modes: tuple[str, ...] = ()
    patches: tuple[Patch, ...] = ()

    @property
    def labels(self) -> tuple[str, ...]:
        """One label per electrode (:attr:`Placement.labels`)."""
        return Placement(self.name, self.pairs, self.patches).labels

    @property
    def score(self) -> float:
        """The weakest mode that matters: ``min(hankel)``."""
        return float(self.hankel.min()) if self.hankel.size else 0.0

    @property
    def min_damping(self) -> float | None:
        """Smallest closed-loop damping ratio of ``damped_modes`` (top few only)."""
        return None if self.damping is None else float(self.damping.min())


@dataclass(frozen=True, eq=False, repr=False)
class PlacementRanking(AsData):
    """Candidates best first (those that miss a mode that matters last).

    ``speeds`` are the PBH speeds [rad/s], ``evaluation_speed`` that of the damping
    column [rad/s], ``law`` its law; ``criterion`` one line on which modes matter.
    """

    rows: tuple[PlacementRow, ...]
    speeds: FloatArray
    evaluation_speed: float
    n_modes: int
    law: str
    criterion: str

    def row(self, name: str) -> PlacementRow:
        """The candidate called ``name``."""
        for r in self.rows:
            if r.name == name:
                return r
        raise InputError(f"unknown placement {name!r}; available: "
                         f"{', '.join(r.name for r in self.rows)}")

    def rank(self, name: str) -> int:
        """1-based rank of the candidate called ``name``."""
        return [r.name for r in self.rows].index(self.row(name).name) + 1

    def plot(self, *, ax: Any = None) -> Any:
        """Scores as bars, best first, missed placements marked; returns the axes."""
        from wheeliso.plot.limits import plot_placements

        return plot_placements(self, ax=ax)


def modal_hankel(w: FloatArray, two_zeta_w: FloatArray, b: FloatArray,
                 c: FloatArray) -> FloatArray:
    """Hankel singular value of each mode (module docstring): ``w`` [rad/s], ``2 zeta w``
    [1/s], actuator rows ``b`` (N, m) and velocity-sensor columns ``c`` (p, N)."""
    N = w.size
    out = np.zeros(N)
    i = 0
    while i < N:
        j = i + 1
        while j < N and w[j] - w[i] <= _CLUSTER_RTOL * max(w[i], 1e-300):
            j += 1
        k = j - i
        A = np.block([[np.zeros((k, k)), np.eye(k)],
                      [-np.diag(w[i:j] ** 2), -np.diag(two_zeta_w[i:j])]])
        B = np.vstack([np.zeros((k, b.shape[1])), b[i:j]])
        C = np.hstack([np.zeros((c.shape[0], k)), c[:, i:j]])
        Wc = scipy.linalg.solve_continuous_lyapunov(A, -B @ B.T)
        Wo = scipy.linalg.solve_continuous_lyapunov(A.T, -C.T @ C)
        hsv = np.sort(np.sqrt(np.abs(np.linalg.eigvals(Wc @ Wo))))[::-1]
        out[i:j] = hsv[0:2 * k:2]
        i = j
    return out


def _matters(system: SecondOrderSystem, U: FloatArray, freqs: FloatArray, wheel: Wheel,
             disturbances: Sequence[Disturbance], speeds: FloatArray) -> NDArray[np.bool_]:
    """Modes below 1.2 x the top excitation frequency that the disturbances load."""
    top, load = 0.0, np.zeros(U.shape[1])
    for d in disturbances:
        for h in d.harmonics(wheel, speeds):
            F = np.zeros((speeds.size, system.n_inputs), dtype=complex)
            for name, p in h.phasors.items():
                F[:, system.input_index(name)] = p
            if np.any(F != 0):
                top = max(top, abs(h.order) * float(np.abs(speeds).max()))
                load = np.maximum(load, np.abs(U.T @ (system.B @ F.T)).max(axis=1))
    return (freqs <= 1.2 * top / (2 * np.pi)) & (load > 1e-6 * max(load.max(), 1e-300))


def _unobservable(system: SecondOrderSystem, pp: PiezoPlatform, speed: float,
                  n_modes: int) -> tuple[str, ...]:
    """PBH of the velocity sensors on the modal model (dual test, balanced and scaled)."""
    mm = modal_model(system, speed, n_modes=n_modes, B_c=pp.loops.B_a)
    N = mm.U.shape[1]
    Cm = np.hstack([np.zeros((pp.loops.n_pairs, N)), pp.loops.S_v @ mm.U])
    Ab, T = scipy.linalg.matrix_balance(mm.Am, permute=False)
    Cb = Cm @ T
    rho = max(np.abs(np.linalg.eigvals(Ab)).max(), 1e-300)
    As, Cs = Ab / rho, Cb / max(np.linalg.norm(Cb, 2), 1e-300)
    lam, vec = np.linalg.eig(As)
    bad = []
    for j in np.flatnonzero(lam.imag >= 0):
        P = np.vstack([lam[j] * np.eye(2 * N) - As, Cs.astype(complex)])
        if np.linalg.svd(P, compute_uv=False)[-1] <= _PBH_RTOL:
            k = int(np.argmax(np.abs(vec[:N, j]) + np.abs(vec[N:, j])))
            bad.append(mm.mode_names[k])
    return tuple(sorted(set(bad)))


def _row(cand: Placement, pp: PiezoPlatform, n_modes: int, speeds: FloatArray,
         wheel: Wheel, disturbances: Sequence[Disturbance],
         working: FloatArray) -> PlacementRow:
    sysm, loops = pp.system, pp.loops
    mm = modal_model(sysm, 0.0, n_modes=n_modes, B_c=loops.B_a)
    U = mm.U
    w = 2 * np.pi * mm.frequencies_hz
    keep = _matters(sysm, U, mm.frequencies_hz, wheel, disturbances, working)
    tzw = np.einsum("ij,ij->j", U, np.asarray(sysm.C @ U))
    hsv = modal_hankel(w, tzw, U.T @ loops.B_a, loops.S_v @ U)
    unc: set[str] = set()
    uno: set[str] = set()
    for W in speeds:
        unc.update(controllability(sysm, float(W), n_modes=n_modes,
                                   B_c=loops.B_a).uncontrollable_modes)
        uno.update(_unobservable(sysm, pp, float(W), n_modes))
    names = mm.mode_names
    # mode names carry frequencies of this placement: compare by index
    idx = {n: i for i, n in enumerate(names)}
    weak = {names[i] for i in np.flatnonzero(hsv < _WEAK_RTOL * max(hsv.max(), 1e-300))}
    missed = tuple(n for n in sorted(unc | uno | weak, key=lambda n: idx[n])
                   if keep[idx[n]])
    return PlacementRow(cand.name, cand.pairs, tuple(n for n, k in zip(names, keep,
                                                                         strict=True) if k),
                        mm.frequencies_hz[keep], hsv[keep],
                        tuple(sorted(unc, key=lambda n: idx[n])),
                        tuple(sorted(uno, key=lambda n: idx[n])), missed,
                        patches=cand.patches)


def _excited_types(wheel: Wheel, disturbances: Sequence[Disturbance],
                   speed: float) -> set[str]:
    """Mode types the disturbances drive at ``speed`` (:data:`EXCITING_LOADS`)."""
    parts: set[str] = set()
    for d in disturbances:
        for h in d.harmonics(wheel, [speed]):
            parts.update(k for k, on in h.components(0).items() if on)
    return {t for t, loads in EXCITING_LOADS.items() if parts & set(loads)}


def _damping(pp: PiezoPlatform, law: ControlLaw, n_basis: int, speed: float,
             types: set[str]) -> tuple[FloatArray, tuple[str, ...]]:
    """Closed-loop damping of the six platform modes (Table 4 matching, on the control
    Ritz basis) whose type the disturbances drive, and their labels."""
    red, loops = control_basis(pp.system, pp.loops, n_basis)
    rows = damping_table(red, law.close(red, loops, speed), labels=MODE_LABELS)
    keep = [r for r in rows if r.mode_type in types] or list(rows)
    return (np.array([r.damping_after for r in keep]),
            tuple(f"{r.label} ({mode_type_name(r.mode_type)})" for r in keep))


def _platform(fe_system: SecondOrderSystem, s: ActiveControlSettings,
              cand: Placement) -> PiezoPlatform:
    where = (dict(patches=cand.patches) if cand.patches else dict(pairs=cand.pairs))
    return piezo_platform(fe_system, **where, sensor_thickness=s.sensor_thickness,
                          actuator_thickness=s.actuator_thickness, material=s.piezo_material,
                          Rf=s.Rf, rayleigh=s.rayleigh)


def rank_placements(fe_system: SecondOrderSystem, wheel: Wheel,
                    settings: ActiveControlSettings, law: ControlLaw,
                    disturbances: Sequence[Disturbance], speed: float, *,
                    candidates: Sequence[Placement] | None = None, n_modes: int = 6,
                    top: int | None = None) -> PlacementRanking:
    """Rank ``candidates`` (default :func:`placement_candidates` of ``settings``: without
    patches or candidates of the design, :func:`default_placements`) on ``fe_system``
    (the bare FE platform, module docstring); ``speed`` [rad/s] is the evaluation speed;
    the best ``top`` (default ``settings.placement_top``) get their damping."""
    fe = fe_system.fe
    strips = None if fe is None else fe.platform.strips()
    if fe is None or strips is None or fe.platform.unsupported("placement") is not None:
        raise InputError("layer placement needs the FE system of a folded-beam platform")
    top = settings.placement_top if top is None else top
    if not 0 <= top <= MAX_PLACEMENTS:
        raise InputError(f"placement top = {top}; allowed 0..{MAX_PLACEMENTS} (MAX_PLACEMENTS)")
    cands = tuple(placement_candidates(strips.n_beams, strips.elements_per_segment,
                                       settings) if candidates is None else candidates)
    if len({c.name for c in cands}) != len(cands):
        raise InputError("candidate placements must have different names")
    if not 1 <= len(cands) <= MAX_PLACEMENTS:
        raise InputError(f"{len(cands)} candidate placements; allowed 1..{MAX_PLACEMENTS} "
                         "(MAX_PLACEMENTS: the defaults, the patch candidates of "
                         "control.placement_patches_per_segment and "
                         "control.placement_candidates together)")
    lo, hi = (abs(v) for v in wheel.speed_range)
    lo, hi = (0.0, max(lo, hi)) if wheel.speed_range[0] * wheel.speed_range[1] <= 0 else (
        min(lo, hi), max(lo, hi))
    working = np.linspace(lo, hi, 64)
    pbh = np.unique(np.array([lo, float(abs(speed)), hi]))
    rows, pps = [], {}
    for c in cands:
        pp = _platform(fe_system, settings, c)
        rows.append(_row(c, pp, n_modes, pbh, wheel, disturbances, working))
        pps[c.name] = pp
    rows.sort(key=lambda r: (bool(r.missed), -r.score))
    types = _excited_types(wheel, disturbances, speed)
    done = []
    for i, r in enumerate(rows):
        if i < top:
            z, labels = _damping(pps[r.name], law, settings.n_modes, speed, types)
            r = replace(r, damping=z, damped_modes=labels)
        done.append(r)
    crit = ("modes below 1.2 x the top excitation frequency "
            f"({1.2 * hi / (2 * np.pi):.4g} Hz for order 1) loaded by "
            f"{', '.join(d.name for d in disturbances)}")
    return PlacementRanking(rows=tuple(done), speeds=pbh, evaluation_speed=float(speed),
                            n_modes=n_modes, law=law.describe(), criterion=crit)
