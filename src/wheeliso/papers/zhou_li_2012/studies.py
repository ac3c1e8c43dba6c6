"""The paper's own studies, run by the pipeline before anything is reported.

- section 3.3.3's what-if: the wheel with ``Ifz / (Ifx + Ibx) = 0.98`` gets a second
  critical speed; the paper does not say which inertia it changed, so both readings are
  run: Ifz lowered (Ifx kept), and Ifx = Ify raised (the paper's Ifz = 0.040 kept);
- the fold layouts the paper's text leaves open (digest section 4, docs/fe.md), each
  turned into ``Ks`` and ``h_AS`` by the effective-stiffness method;
- Table 3's FEM column against mesh density and beam mass;
- Table 2's wheel modes, which the paper's models leave out: the MWA as a two-body wheel
  (the flywheel on the bearing fitted to Table 2) on the design's support, its own modes
  and the design criteria (:func:`table2_study`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from wheeliso.analysis.campbell import campbell
from wheeliso.analysis.critical import critical_speeds, imbalance_critical_rpm
from wheeliso.analysis.modal import modal
from wheeliso.analysis.wheel_modes import WheelModes, wheel_mode_list, wheel_mode_study
from wheeliso.design.criteria import Criterion, check_criteria
from wheeliso.errors import InputError
from wheeliso.fe.folded_beam import LAYOUTS, FoldedBeamPlatform
from wheeliso.models.modal_basis import undamped_modes
from wheeliso.models.six_dof import reduced_model
from wheeliso.models.support import ElasticSupport
from wheeliso.models.two_body import rigid_mount_model
from wheeliso.papers.zhou_li_2012 import printed as p
from wheeliso.papers.zhou_li_2012.designs import paper_bearing
from wheeliso.spec import Design, PlatformDesign
from wheeliso.units import rpm, to_rpm
from wheeliso.wheel import Wheel

if TYPE_CHECKING:
    from wheeliso.fe.modes import NodalModes
    from wheeliso.fe.stiffness import EffectiveStiffness
    from wheeliso.papers.zhou_li_2012.control_fit import ZhouLi2012Control
    from wheeliso.pipeline import DesignAnalysis

__all__ = ["LayoutRow", "MeshRow", "ZhouLi2012Studies", "ratio_098_critical_speeds",
           "ratio_098_transverse_critical_speeds", "ratio_098_wheels", "layout_study",
           "mesh_study", "run_studies", "TABLE2_SOURCE", "Table2Study", "table2_study",
           "table2_wheel", "verdict_wheels"]

#: Sweep of the 0.98 what-if [rpm]: past the paper's 4600 rpm and our 4984 rpm.
RATIO_098_SWEEP_RPM = (0.0, 8000.0, 1601)
#: Speeds per 1000 rpm of the Table 2 study's sweep (to 1.1 x the top working speed).
TABLE2_SPEEDS_PER_KRPM = 100


@dataclass(frozen=True)
class Table2Study:
    """The paper's wheel with its Table 2 modes: the two-body wheel on the design's support.

    Attributes
    ----------
    rigid_mount_undamped_hz : (float, float, float)
        ``(radial, axial, rocking)`` of the rigid-mount model's undamped eigen-solution at
        rest [Hz] (Table 2's values if the fitted bearing is right).
    wheel_modes : WheelModes
        The wheel's own modes on a rigid mount and on the support, at rest and at R2.
    criteria : tuple of Criterion
        The design criteria of the two-body model (section 3.1), the seventh frequency
        including the wheel's own modes.
    critical_rpm : tuple of float
        Its imbalance-excited critical speeds [rpm] on the sweep.
    """

    rigid_mount_undamped_hz: tuple[float, float, float]
    wheel_modes: WheelModes
    criteria: tuple[Criterion, ...]
    critical_rpm: tuple[float, ...]

    def criterion(self, key: str) -> Criterion:
        """The criterion called ``key`` (e.g. ``"seventh_above_max_speed"``)."""
        return next(c for c in self.criteria if c.key == key)


@dataclass(frozen=True)
class LayoutRow:
    """``Ks`` [N/m, N m/rad], ``h_AS`` [m] and the diagonal-fit residual of one layout;
    ``relative_difference``: (ours - paper) / paper of the six ``Ks`` and ``h_AS``."""

    layout: str
    Ks: tuple[float, ...]
    h_AS: float
    residual: float
    relative_difference: tuple[float, ...]


@dataclass(frozen=True)
class MeshRow:
    """Undamped frequencies at rest [Hz] of the FE model at one mesh density."""

    elements_per_segment: int
    beam_mass: bool
    frequencies_hz: tuple[float, ...]


@dataclass(frozen=True)
class ZhouLi2012Studies:
    """Results of the paper's studies for one design (platform studies empty without one).

    ``ratio_098_critical_rpm``: imbalance-excited critical speeds [rpm] of the what-if
    wheel on the design's (or equivalent) support, reading (a): Ifz lowered;
    ``ratio_098_transverse_critical_rpm``: the same with reading (b): Ifx = Ify raised.
    """

    ratio_098_critical_rpm: tuple[float, ...]
    layouts: tuple[LayoutRow, ...] = ()
    mesh: tuple[MeshRow, ...] = ()
    ratio_098_transverse_critical_rpm: tuple[float, ...] = ()
    control: ZhouLi2012Control | None = None
    table2: Table2Study | None = None


def ratio_098_wheels(wheel: Wheel) -> tuple[Wheel, Wheel]:
    """The two readings of section 3.3.3's wheel with ``Ifz / (Ifx + Ibx) = 0.98``.

    Reading (a) lowers only the flywheel's polar inertia, ``Ifz = 0.98 (Ifx + Ibx)``;
    reading (b) raises the flywheel's transverse inertias, ``Ifx = Ify = Ifz / 0.98 - Ibx``,
    with ``Ifz`` kept (the paper quotes the other ratio, 1.143, with ``Ifz = 0.040`` and
    the transverse inertias, so (b) is the more consistent reading).
    """
    lowered = wheel.with_spin_inertia(p.RATIO_098 * float(wheel.inertia[0]))
    ifz = wheel.spin_inertia
    ifx = ifz / p.RATIO_098 - float(wheel.base.inertia[0])
    raised = replace(wheel, flywheel=replace(wheel.flywheel, inertia=(ifx, ifx, ifz)))
    return lowered, raised


def _imbalance_critical_rpm(wheel: Wheel, support: ElasticSupport) -> tuple[float, ...]:
    sys = reduced_model(wheel, support)
    speeds = rpm(np.linspace(*RATIO_098_SWEEP_RPM[:2], RATIO_098_SWEEP_RPM[2]))
    return tuple(imbalance_critical_rpm(critical_speeds(sys, campbell(sys, speeds))))


def ratio_098_critical_speeds(wheel: Wheel, support: ElasticSupport) -> tuple[float, ...]:
    """Imbalance-excited critical speeds [rpm] of ``wheel`` with Ifz = 0.98 (Ifx + Ibx).

    Reading (a) of :func:`ratio_098_wheels`: only the flywheel's polar inertia changes
    (``inertia[0]`` is the assembly's transverse inertia Ifx + Ibx).
    """
    return _imbalance_critical_rpm(ratio_098_wheels(wheel)[0], support)


def ratio_098_transverse_critical_speeds(wheel: Wheel, support: ElasticSupport
                                         ) -> tuple[float, ...]:
    """Imbalance-excited critical speeds [rpm] of ``wheel`` with Ifx = Ify = Ifz/0.98 - Ibx.

    Reading (b) of :func:`ratio_098_wheels`: ``Ifz`` kept, the transverse inertia raised.
    """
    return _imbalance_critical_rpm(ratio_098_wheels(wheel)[1], support)


def layout_study(platform: PlatformDesign, *, effective: EffectiveStiffness | None = None
                 ) -> tuple[LayoutRow, ...]:
    """``Ks`` and ``h_AS`` of every fold layout of ``platform`` beside the paper's.

    Each reading is computed from the same stated inputs, nothing tuned. ``effective``:
    ``effective_stiffness(platform.platform)`` if already computed (the pipeline's), the
    row of the platform's own layout.
    """
    from wheeliso.fe.stiffness import effective_stiffness  # platform designs only

    paper = (*p.KS_PAPER, p.H_AS_PAPER_M)
    rows = []
    template = FoldedBeamPlatform.of(platform.platform, "the paper's layout study")
    for name in LAYOUTS:
        eff = (effective if effective is not None and name == template.layout
               else effective_stiffness(template.with_layout(name)))
        ours = (*(float(k) for k in eff.Ks), float(eff.h_AS))
        rows.append(LayoutRow(
            layout=name, Ks=ours[:6], h_AS=ours[6], residual=float(eff.residual),
            relative_difference=tuple((o - q) / q for o, q in zip(ours, paper, strict=True)),
        ))
    return tuple(rows)


def mesh_study(design: Design, *, refinements: tuple[int, ...] = (1, 2, 4, 8, 16, 32, 64),
               design_modes: NodalModes | None = None) -> tuple[MeshRow, ...]:
    """Undamped frequencies at rest (Table 3 FEM column) vs mesh density and beam mass.

    One FE model per entry of ``refinements`` (with beam mass) and one at the design's
    mesh without beam mass. Up to 64 elements per segment (7662 dofs, the design-file
    bound): the sparse path solves each in well under a second. ``design_modes``: the
    undamped modes at rest of the design's own FE model (``design_model(design)``, as the
    pipeline's :func:`~wheeliso.pipeline.platform.platform_modes` solves them), the row of
    its mesh and beam mass when they hold as many modes as the study asks for.
    """
    pd = design.platform
    if pd is None:
        return ()
    from wheeliso.fe.model import wheel_on_platform

    rows = []
    template = FoldedBeamPlatform.of(pd.platform, "the paper's mesh study")
    cases = [(n, True) for n in refinements] + [(template.elements_per_segment, False)]
    for n, mass in cases:
        if (design_modes is not None and n == template.elements_per_segment
                and mass == pd.include_beam_mass):
            rows.append(_design_row(n, mass, design_modes))
            continue
        fe = wheel_on_platform(template.with_elements_per_segment(n), design.wheel,
                               h_AF=pd.h_AF, h_AO=pd.h_AO, rayleigh=pd.rayleigh,
                               include_beam_mass=mass)
        w2, _ = undamped_modes(fe, min(len(p.TABLE3_FEM_HZ), fe.n_dofs))
        rows.append(MeshRow(n, mass, tuple(float(f) for f in np.sqrt(w2) / (2 * np.pi))))
    return tuple(rows)


def _design_row(n: int, mass: bool, modes: NodalModes) -> MeshRow:
    """The mesh study's row of the design's model from its modes at rest (``frequencies_hz``
    is ``sqrt(omega^2) / 2 pi``, the same floats as the study's own solve)."""
    if len(modes.frequencies_hz) != len(p.TABLE3_FEM_HZ) or np.any(modes.eigenvalues.real):
        raise InputError(f"design_modes: {len(p.TABLE3_FEM_HZ)} undamped modes at rest "
                         f"needed, got {len(modes.frequencies_hz)}")
    return MeshRow(n, mass, tuple(float(f) for f in modes.frequencies_hz))


#: Where the Table 2 study's model comes from, as the design's verdict names it.
TABLE2_SOURCE = "Table 2 bearing, paper study"


def table2_wheel(wheel: Wheel) -> Wheel:
    """``wheel`` with its flywheel on the Table 2 bearing (:func:`~wheeliso.papers.
    zhou_li_2012.designs.paper_bearing`): the two-body wheel of :func:`table2_study`."""
    return wheel.with_bearing(paper_bearing(wheel.flywheel))


def verdict_wheels(design: Design) -> tuple[tuple[str, Wheel], ...]:
    """The wheels besides ``design``'s whose criteria (reduced model on the design's
    support) the design's verdict counts, each with its source: the Table 2 two-body wheel
    when the design's wheel is rigid (a design whose wheel has a bearing is analysed with
    the wheel's own modes already)."""
    if design.wheel.bearing is not None:
        return ()
    return ((TABLE2_SOURCE, table2_wheel(design.wheel)),)


def table2_study(design: Design, support: ElasticSupport) -> Table2Study:
    """``design``'s wheel on the Table 2 bearing (:func:`table2_wheel`), reduced model on
    ``support``: its own modes, critical speeds (order 1, sweep to 1.1 R2) and criteria."""
    wheel = table2_wheel(design.wheel)
    sys = reduced_model(wheel, support)
    top = 1.1 * float(to_rpm(wheel.max_abs_speed))
    speeds = rpm(np.linspace(0.0, top, int(np.ceil(top / 1000 * TABLE2_SPEEDS_PER_KRPM)) + 1))
    crit = critical_speeds(sys, campbell(sys, speeds))
    at_rest = modal(sys, 0.0)
    rigid = wheel_mode_list(modal(rigid_mount_model(wheel).without_gyroscopics()
                                  .with_damping(np.zeros((5, 5))), 0.0))
    by_type = dict(zip(rigid.types, rigid.frequencies_hz, strict=True))
    return Table2Study(
        rigid_mount_undamped_hz=(by_type["wheel_radial"], by_type["wheel_axial"],
                                 by_type["wheel_rocking"]),
        wheel_modes=wheel_mode_study(sys, wheel, at_rest=at_rest, criticals=crit),
        criteria=tuple(check_criteria(wheel, at_rest, crit, design.criteria)),
        critical_rpm=tuple(imbalance_critical_rpm(crit)),
    )


def run_studies(design: Design, support: ElasticSupport,
                analysis: DesignAnalysis | None = None) -> ZhouLi2012Studies:
    """Every study of the paper that applies to ``design``; ``support`` is its support
    at S (for a platform design, the equivalent support the pipeline derived). With the
    ``analysis`` of a design with ``[control]``, also section 4.3's detuned case and the
    Table 4 fit (:func:`~wheeliso.papers.zhou_li_2012.control_fit.control_studies`)."""
    ratio = ratio_098_critical_speeds(design.wheel, support)
    raised = ratio_098_transverse_critical_speeds(design.wheel, support)
    control = None
    if analysis is not None and analysis.control is not None:
        from wheeliso.papers.zhou_li_2012.control_fit import control_studies

        control = control_studies(analysis.control, design.wheel)
    table2 = table2_study(design, support)
    if design.platform is None:
        return ZhouLi2012Studies(ratio, ratio_098_transverse_critical_rpm=raised,
                                 control=control, table2=table2)
    pa = None if analysis is None else analysis.platform
    effective = None if pa is None else pa.effective
    modes = None if pa is None else (pa.modes if pa.bare is None else pa.bare.modes)
    return ZhouLi2012Studies(ratio, layout_study(design.platform, effective=effective),
                             mesh_study(design, design_modes=modes),
                             ratio_098_transverse_critical_rpm=raised, control=control,
                             table2=table2)
