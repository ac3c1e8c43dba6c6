"""The pipeline's sweep speeds, its model, and how it reports progress (stages, work units)."""

from __future__ import annotations

import logging

import numpy as np

from wheeliso.design.settings import AnalysisSettings
from wheeliso.errors import InputError
from wheeliso.fe.model import wheel_on_platform
from wheeliso.models.six_dof import reduced_model
from wheeliso.models.system import SecondOrderSystem
from wheeliso.progress import Progress, Stages
from wheeliso.spec import Design
from wheeliso.units import rpm, to_rpm

__all__ = ["Progress", "Stages", "damping_keys", "design_model", "run_size", "speed_grid",
           "FE_BUILD_UNITS", "BASIS_UNITS", "CONTROL_STAGES", "CONTROL_UNITS"]

log = logging.getLogger("wheeliso.pipeline")


def speed_grid(design: Design, settings: AnalysisSettings) -> np.ndarray:
    """Sweep speeds [rad/s]: ``n_speeds`` points from 0 to the sweep top."""
    top_rpm = settings.campbell_max_rpm
    top = rpm(top_rpm) if top_rpm is not None else 1.1 * design.wheel.max_abs_speed
    if top < design.wheel.max_abs_speed * (1.0 - 1e-12):
        raise InputError(
            f"analysis.campbell_max_rpm = {top_rpm:g} does not reach the top of the working "
            f"speed range ({to_rpm(design.wheel.max_abs_speed):g} rpm): the criteria and peak "
            "amplitudes need the whole range"
        )
    return np.linspace(0.0, float(top), settings.n_speeds)


#: Work units of the stages that are not speed sweeps, in multiples of ``n_speeds``
#: (rough shares of the run time on the default meshes; only the bar's pace depends on
#: them, the count always ends exactly at :func:`run_size`).
FE_BUILD_UNITS = 1
BASIS_UNITS = 2
#: the active-control study's stages (``control.study.STUDY_STAGES``, not imported here:
#: the control package loads only for a design with ``[control]``); it reports one unit
#: per stage, the pipeline counts ``n_speeds`` units for each
CONTROL_STAGES = ("piezo_platform", "critical_speeds", "damping_table_controllability",
                  "steady_and_gain_study", "harmonic_time_responses", "impulse_responses",
                  "state_space")
CONTROL_UNITS = len(CONTROL_STAGES)


def run_size(design: Design, settings: AnalysisSettings) -> int:
    """Units of work :func:`analyze_design` reports to its ``progress``, in total.

    One unit per speed of each sweep (two Campbell diagrams, one response per disturbance
    of the design: five by default; ``n_speeds`` units for a run-up); an FE design adds its
    build, its basis check, the reduced model beside it and, with ``[control]``, the
    active-control study and the control laws compared.
    """
    n = settings.n_speeds
    sweeps = n * (2 + len(design.disturbances))
    run_up_units = n if design.run_up is not None else 0  # on the headline system only
    if design.platform is None:
        return sweeps + run_up_units
    total = (FE_BUILD_UNITS + BASIS_UNITS) * n + 2 * sweeps + run_up_units
    if design.control is not None:
        total += CONTROL_UNITS * n
        if design.control.compare:  # n units per unit of compare_laws
            from wheeliso.control.study.compare import compare_size

            total += compare_size(design.control.compare) * n
    return total


def damping_keys(design: Design) -> str:
    """The design-file keys that set the damping of ``design``."""
    if design.platform is not None:
        return "platform.rayleigh_alpha_per_s / platform.rayleigh_beta_s"
    return ("support.damping_beta_s (or support.damping_N_s_per_m / "
            "rotational_damping_N_m_s_per_rad)")



def design_model(design: Design) -> SecondOrderSystem:
    """The model the analysis of ``design`` starts from: the full FE model of its
    ``platform`` (without piezo layers), else the reduced 6-DOF model on its ``support``."""
    pd = design.platform
    if pd is not None:
        return wheel_on_platform(pd.platform, design.wheel, h_AF=pd.h_AF, h_AO=pd.h_AO,
                                 rayleigh=pd.rayleigh, include_beam_mass=pd.include_beam_mass)
    if design.support is None:
        raise InputError("a design without [platform] needs a [support]")
    return reduced_model(design.wheel, design.support)
