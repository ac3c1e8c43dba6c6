"""The open-loop plant and the closed loop at a speed as named python-control systems.

For AOCS and jitter models: the piezo platform on the control study's Ritz basis
(:func:`~wheeliso.control.study.basis.control_basis`: ``n_modes`` modes plus the static
actuator and input shapes) at one spin speed ``W``:

* **open loop** ``X' = A X + B [u; Va]``, ``[y; Vs] = C X + D [u; Va]``: inputs the
  disturbances at the wheel CoM (``Fx..Tz`` [N, N m]) and the actuator voltages
  (``Va_<loop>`` [V]); outputs the force and moment at O (``Fx_out..`` [N, N m]) and the
  sensor voltages (``Vs_<loop>`` [V]); states ``q`` then ``q'`` (``<dof>``,
  ``<dof>_dot``: modal coordinates of the Ritz basis [sqrt(kg) m], per second);
* **closed loop** of the design's law (:meth:`~wheeliso.control.laws.law.ClosedLoop.state_space`):
  inputs ``Fx..Tz``, outputs ``Fx_out..``, ``Vs_*``, ``Va_*``, states the plant's then
  the law's own.

Both are ``control.StateSpace`` with names on inputs, outputs and states;
:mod:`wheeliso.io.exports.plant_mat` writes them to a ``.mat`` file.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from wheeliso.control.laws.law import ControlLaw, VelocityFeedback, plant_state_space
from wheeliso.control.piezo.layers import piezo_platform
from wheeliso.control.piezo.loops import FeedbackLoops
from wheeliso.control.study.basis import control_basis
from wheeliso.control.study.settings import ActiveControlSettings
from wheeliso.errors import check_finite
from wheeliso.models.outputs import output_unit
from wheeliso.models.system import SecondOrderSystem

if TYPE_CHECKING:
    import control

__all__ = ["PlantExport", "open_loop_plant", "plant_export", "design_plant", "signal_unit",
           "passive_state_space"]


def signal_unit(name: str) -> str:
    """Unit of an input or output signal: ``V`` for ``Vs_*``/``Va_*``, ``N`` for forces,
    ``N m`` for torques and moments."""
    if name.startswith(("Vs_", "Va_")):
        return "V"
    if name.endswith("_out"):
        return output_unit(name)
    return "N" if name.startswith("F") else "N m"


def open_loop_plant(system: SecondOrderSystem, loops: FeedbackLoops,
                    speed: float) -> control.StateSpace:
    """The plant at ``speed`` [rad/s] with ``[u; Va]`` in and ``[y; Vs]`` out (named)."""
    import control

    p = plant_state_space(system, loops, check_finite("speed", speed))
    k = loops.n_pairs
    A = p.A
    B = np.hstack([p.B, p.B_va])
    C = np.vstack([p.C, p.S_vel])
    D = np.block([[p.D, p.D_va], [np.zeros((k, p.B.shape[1] + k))]])
    return control.ss(A, B, C, D, states=list(p.states),
                      inputs=list(system.inputs) + [f"Va_{m}" for m in loops.names],
                      outputs=list(system.outputs) + [f"Vs_{m}" for m in loops.names],
                      name="open_loop_plant")


def passive_state_space(system: SecondOrderSystem, speed: float) -> control.StateSpace:
    """A model without control at ``speed`` [rad/s], first order, named (dense: a full FE
    model is bounded by ``MAX_DENSE_DOFS``)."""
    import control

    A, B, C, D = system.state_matrices(check_finite("speed", speed))
    states = list(system.dofs) + [f"{d}_dot" for d in system.dofs]
    return control.ss(A, B, C, D, states=states, inputs=list(system.inputs),
                      outputs=list(system.outputs), name="passive_model")


@dataclass(frozen=True, eq=False)
class PlantExport:
    """The plant and the closed loop at ``speed`` [rad/s] (module docstring).

    ``model`` names the reduced system they live on; ``law`` is ``law.describe()``.
    A design without control has only ``closed_loop`` (its passive model, law
    ``"none (passive)"``) and ``open_loop = None``.
    """

    speed: float
    open_loop: control.StateSpace | None
    closed_loop: control.StateSpace
    law: str
    model: str


def plant_export(system: SecondOrderSystem, loops: FeedbackLoops, law: ControlLaw,
                 speed: float) -> PlantExport:
    """:class:`PlantExport` of ``law`` on ``system`` and ``loops`` at ``speed`` [rad/s]."""
    W = check_finite("speed", speed)
    closed = law.close(system, loops, W).state_space()
    return PlantExport(speed=W, open_loop=open_loop_plant(system, loops, W),
                       closed_loop=closed, law=law.describe(), model=system.name)


def design_plant(fe_system: SecondOrderSystem, settings: ActiveControlSettings,
                 ) -> tuple[SecondOrderSystem, FeedbackLoops, ControlLaw]:
    """The laminated platform of ``settings`` on its Ritz basis, its loops and its law
    (the study's: ``VelocityFeedback(gain, groups=loops)``, or a designed law of
    ``settings.law_design`` designed as the study does, at ``settings.speed`` or the
    controlled critical speed), without running the study."""
    s = settings
    pp = piezo_platform(fe_system, segments=s.segments, beams=s.beams,
                        sensor_thickness=s.sensor_thickness,
                        actuator_thickness=s.actuator_thickness, material=s.piezo_material,
                        Rf=s.Rf, rayleigh=s.rayleigh)
    red, loops = control_basis(pp.system, pp.loops, s.n_modes)
    design = getattr(s, "law_design", None)  # [control] law (control laws, issue 13)
    if design is None:
        return red, loops, VelocityFeedback(s.gain, groups=s.loops)
    from wheeliso.control.study.damping_table import forward_critical_speed

    W = s.speed if s.speed is not None else forward_critical_speed(
        pp.system, s, "piezo platform").speed
    return red, loops, design.design(red, loops, W)
