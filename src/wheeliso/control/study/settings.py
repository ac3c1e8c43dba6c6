"""Settings of the active-control study (:func:`wheeliso.control.study.run.active_control_study`).

Defaults reproduce the set-up of Zhou & Li (2012) section 4.3; SI units (speeds in rad/s).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from wheeliso.control.piezo.layers import VERTICAL_SEGMENTS
from wheeliso.control.piezo.materials import PiezoMaterial, default_voltage_limit, get_material
from wheeliso.control.piezo.patches import MAX_PATCHES_PER_SEGMENT, Placement
from wheeliso.errors import InputError, check_finite, check_positive
from wheeliso.units import rpm, spin_speeds

__all__ = ["ActiveControlSettings"]


@dataclass(frozen=True)
class ActiveControlSettings:
    """Inputs of :func:`active_control_study`; SI units (speeds in rad/s; in rpm through
    :meth:`from_rpm`).

    Parameters
    ----------
    gain : float
        Signal gain ``Gc`` of the velocity feedback ``V_a = Gc V_s`` (Eq. 21) [-]; the
        paper's Table 4 / Figs. 11-15 value is not printed, 200 sits at the knee of Fig. 16.
    Rf : float
        Current-amplifier constant [Ohm] (not given in the paper; ``C_c ~ Gc Rf``).
    material : str
        Piezo preset name (:func:`~wheeliso.control.piezo.materials.get_material`).
    sensor_thickness, actuator_thickness : float
        Layer thicknesses ``ts``, ``ta`` [m] (paper Table 1: 0.25 mm).
    segments : tuple of int
        Laminated segments of every laminated folded beam (2, 4: the vertical beams).
    beams : tuple of int or None
        Folded beams ``0 .. n_beams - 1`` that carry layers; ``None``: all (the paper).
    loops : {"independent", "common"}
        One loop per laminated segment, or one common loop over all of them. ``gain``
        and ``loops`` make the study's default law,
        :class:`~wheeliso.control.laws.law.VelocityFeedback` ``(gain, groups=loops)``; a
        ``law=`` given to the study replaces both.
    rayleigh : (aa, bb)
        Rayleigh damping [1/s, s]; must be the FE system's (paper 1e-4, 1e-4).
    speed : float or None
        Evaluation speed [rad/s]; ``None``: the piezo platform's own forward-whirl
        critical speed (the paper's 681 rpm).
    n_modes : int
        Modes of the Ritz basis of the time responses and the state space (plus the
        static actuator and input shapes, :func:`control_basis`) and of the modal
        reduction searched for critical speeds (24: the six platform modes and the
        lowest local ones; the six damped eigenvalues agree with the full model to
        < 1e-6).
    imbalance_duration, harmonic_duration : float
        Length of the imbalance (Figs. 11-12) and axial-force (Fig. 13) records [s].
    harmonic_amplitude : float
        Amplitude of ``Fz = F sin(2 pi w5 t)`` [N] (Fig. 13: 0.5 N).
    impulse_speed : float
        Spin speed of the impulse responses [rad/s] (Figs. 14-15: 3000 rpm).
    impulse_amplitude, impulse_width, impulse_duration : float
        Rectangular impulse [N], its width [s] and the record length [s] (1 N, 1 ms, 5 s).
    dt : float
        Sampling step of the harmonic records [s] (exact at any step, see the module
        docstring; 1 ms).
    impulse_dt : float
        Step of the impulse records [s]; ``impulse_width`` must be a whole number of steps
        (exact zoh; 0.25 ms).
    gains : tuple of float
        Gains of the gain study (Fig. 16: 0 to 500), strictly increasing.
    critical_search_max : float
        Upper end of the Campbell grid searched for the critical speed [rad/s].
    campbell_points : int
        Points of that grid.
    detuning_hz : float or None
        Also evaluate the static imbalance and the gain study at the speed where the
        excitation lies ``detuning_hz`` above the forward whirl ``w2``
        (:func:`~wheeliso.control.study.detuned.detuned_case`) [Hz]; ``None``: only at the
        evaluation speed (the exact resonance by default).
    voltage_limit : float or None
        Actuator voltage limit [V]; ``None``: the material's working field times
        ``actuator_thickness`` (:func:`~wheeliso.control.piezo.materials.default_voltage_limit`).
    clipped_simulation : bool
        Also run the run-up with the actuators clipped at the limit
        (:mod:`wheeliso.control.limits.clipped`).
    clipped_speeds : (float, float) or None
        Its ramp [rad/s]; ``None``: 0.9 to 1.1 times the evaluation speed.
    clipped_duration : float
        Its length [s].
    anti_windup : bool
        In that run, drive the law's own states (an LQG/H2 observer) with the applied,
        clipped voltage (:mod:`wheeliso.control.laws.anti_windup`); ``False``: with the
        commanded one.
    placement : bool
        Also rank the candidate layer placements (:mod:`wheeliso.control.limits.placement`).
    placement_patches : int
        With ``n > 1`` the ranking adds candidates made of ``n`` equal patches per
        laminated segment (:func:`~wheeliso.control.limits.candidates.patch_placements`).
    placement_candidates : tuple of Placement
        The design's own candidates, ranked with the built-in ones.
    placement_top : int
        How many of the best placements are closed with the law for their damping.
    law_design : LawDesign or None
        The study's law when it is not the paper's velocity feedback (``[control] law``):
        a :class:`~wheeliso.control.study.compare.LawDesign` designed on the Ritz basis at the
        evaluation speed (PPF, LQG, H2); its gain study scales the designed controller
        (``gains`` are then multipliers, 1 = as designed). ``None``: ``gain``/``loops``.
    compare : tuple of LawDesign
        The laws of ``[[control.compare]]``, compared over the speed range
        (:func:`~wheeliso.control.study.compare.compare_laws`); empty: no comparison.
    """

    gain: float = 200.0
    Rf: float = 1.0e5
    material: str = "zhou_li_2012"
    sensor_thickness: float = 2.5e-4
    actuator_thickness: float = 2.5e-4
    segments: tuple[int, ...] = VERTICAL_SEGMENTS
    beams: tuple[int, ...] | None = None
    loops: str = "independent"
    rayleigh: tuple[float, float] = (1e-4, 1e-4)
    speed: float | None = None
    n_modes: int = 24
    imbalance_duration: float = 30.0
    harmonic_duration: float = 30.0
    harmonic_amplitude: float = 0.5
    impulse_speed: float = field(default_factory=lambda: rpm(3000.0))
    impulse_amplitude: float = 1.0
    impulse_width: float = 1.0e-3
    impulse_duration: float = 5.0
    dt: float = 1.0e-3
    impulse_dt: float = 2.5e-4
    gains: tuple[float, ...] = tuple(float(g) for g in range(0, 501, 20))
    critical_search_max: float = field(default_factory=lambda: rpm(1500.0))
    campbell_points: int = 301
    detuning_hz: float | None = None
    voltage_limit: float | None = None
    clipped_simulation: bool = False
    clipped_speeds: tuple[float, float] | None = None
    clipped_duration: float = 2.0
    placement: bool = False
    anti_windup: bool = True
    placement_patches: int = 1
    placement_candidates: tuple[Placement, ...] = ()
    placement_top: int = 3
    law_design: Any = None
    compare: tuple[Any, ...] = ()

    def __post_init__(self) -> None:
        check_finite("gain", self.gain)
        check_positive("Rf", self.Rf)
        get_material(self.material)  # an unknown name raises, listing the presets
        check_positive("sensor_thickness", self.sensor_thickness)
        check_positive("actuator_thickness", self.actuator_thickness)
        if not self.segments:
            raise InputError("segments must name at least one segment (1..5)")
        if self.loops not in ("independent", "common"):
            raise InputError(f"loops must be 'independent' or 'common', got {self.loops!r}")
        if len(self.rayleigh) != 2:
            raise InputError(f"rayleigh must be a pair (aa, bb), got {self.rayleigh!r}")
        check_positive("rayleigh aa", self.rayleigh[0], allow_zero=True)
        check_positive("rayleigh bb", self.rayleigh[1], allow_zero=True)
        if self.speed is not None and check_finite("speed", self.speed) == 0.0:
            raise InputError("speed must be a non-zero spin speed [rad/s] or None, got 0")
        if isinstance(self.n_modes, bool) or not isinstance(self.n_modes, int) or (
            self.n_modes < 6
        ):
            raise InputError(f"n_modes must be an integer >= 6, got {self.n_modes!r}")
        for name in ("imbalance_duration", "harmonic_duration", "harmonic_amplitude",
                     "impulse_amplitude", "impulse_width", "impulse_duration", "dt",
                     "impulse_dt", "critical_search_max"):
            check_positive(name, getattr(self, name))
        check_finite("impulse_speed", self.impulse_speed)
        if self.detuning_hz is not None:
            check_finite("detuning_hz", self.detuning_hz)
        steps = self.impulse_width / self.impulse_dt
        if abs(steps - round(steps)) > 1e-6 * steps or round(steps) < 1:
            raise InputError(
                f"impulse_width = {self.impulse_width:g} s must be a whole number of "
                f"impulse_dt = {self.impulse_dt:g} s steps (exact zoh), got {steps:.6g}"
            )
        if self.impulse_width >= self.impulse_duration:
            raise InputError("impulse_width must be shorter than impulse_duration")
        for name, dur, step in (("imbalance_duration", self.imbalance_duration, self.dt),
                                ("harmonic_duration", self.harmonic_duration, self.dt),
                                ("impulse_duration", self.impulse_duration, self.impulse_dt)):
            if dur / step > 2e6:
                raise InputError(f"{name} / step = {dur / step:.3g} samples; at most 2e6")
        g = np.asarray(self.gains, dtype=float)
        if g.ndim != 1 or g.size < 2 or not np.all(np.isfinite(g)) or np.any(np.diff(g) <= 0):
            raise InputError(
                f"gains must be at least two finite, strictly increasing values, got "
                f"{self.gains!r}"
            )
        if isinstance(self.campbell_points, bool) or not isinstance(self.campbell_points, int) or (
            self.campbell_points < 10
        ):
            raise InputError(f"campbell_points must be an integer >= 10, got "
                             f"{self.campbell_points!r}")
        _check_limit_settings(self)

    @classmethod
    def from_rpm(cls, *, speed_rpm: float | None = None, impulse_speed_rpm: float | None = None,
                 critical_search_max_rpm: float | None = None,
                 clipped_speeds_rpm: tuple[float, float] | None = None,
                 **settings: Any) -> ActiveControlSettings:
        """The settings with any of the speeds ``speed``, ``impulse_speed``,
        ``critical_search_max`` and ``clipped_speeds`` given in rpm (``speed_rpm=``, ...;
        not beside the same speed in rad/s); every other setting as for the constructor."""
        for name, value in (("speed", speed_rpm), ("impulse_speed", impulse_speed_rpm),
                            ("critical_search_max", critical_search_max_rpm),
                            ("clipped_speeds", clipped_speeds_rpm)):
            if value is None:
                continue
            w = spin_speeds(settings.get(name), value, where="ActiveControlSettings.from_rpm",
                            name=name)
            settings[name] = float(w) if np.ndim(w) == 0 else tuple(float(v) for v in w)
        return cls(**settings)

    @property
    def actuator_limit(self) -> float:
        """The actuator voltage limit [V]: :attr:`voltage_limit` or the material's default."""
        if self.voltage_limit is not None:
            return float(self.voltage_limit)
        return default_voltage_limit(self.piezo_material, self.actuator_thickness)

    @property
    def piezo_material(self) -> PiezoMaterial:
        """The :class:`PiezoMaterial` called :attr:`material`."""
        return get_material(self.material)



def _check_limit_settings(s: ActiveControlSettings) -> None:
    """The actuator-limit, clipped-run and placement settings (issue 13)."""
    if s.voltage_limit is not None:
        check_positive("voltage_limit", s.voltage_limit)
    check_positive("clipped_duration", s.clipped_duration)
    if s.clipped_speeds is not None:
        if len(s.clipped_speeds) != 2 or not all(
                check_finite("clipped_speeds", v) != 0 for v in s.clipped_speeds):
            raise InputError(f"clipped_speeds must be two non-zero speeds [rad/s], got "
                             f"{s.clipped_speeds!r}")
    for name in ("clipped_simulation", "placement", "anti_windup"):
        if not isinstance(getattr(s, name), bool):
            raise InputError(f"{name} must be true or false, got {getattr(s, name)!r}")
    for name, hi in (("placement_patches", MAX_PATCHES_PER_SEGMENT),
                     ("placement_top", None)):  # top <= MAX_PLACEMENTS: rank_placements
        v = getattr(s, name)
        if isinstance(v, bool) or not isinstance(v, int) or v < 1 or (hi and v > hi):
            raise InputError(f"{name} must be a whole number in 1..{hi or 'inf'}, got {v!r}")
