"""Built-in designs. The default is the paper's MWA on the paper's platform."""

from __future__ import annotations

from dataclasses import dataclass, field

from wheeliso.models.support import ElasticSupport
from wheeliso.units import g_cm, g_cm2, rpm
from wheeliso.wheel import RigidBody, Wheel

__all__ = ["Design", "CriteriaSettings", "zhou_li_2012"]


@dataclass(frozen=True)
class CriteriaSettings:
    """Thresholds of the design criteria (Zhou & Li 2012, section 3.1).

    Parameters
    ----------
    first_six_max_hz : float or None
        Upper limit for the first six natural frequencies [Hz]; ``None`` uses the
        paper's rule ``sqrt(2)/120 * R1`` with ``R1`` the lowest working |speed| in rpm.
    seventh_min_hz : float or None
        Lower limit for the seventh natural frequency [Hz]; ``None`` uses ``R2/60``.
    axial_rotation_min_hz : float
        Lower limit for the axial rotation (torsional) frequency [Hz] so attitude
        control torques pass (paper: 8 Hz).
    """

    first_six_max_hz: float | None = None
    seventh_min_hz: float | None = None
    axial_rotation_min_hz: float = 8.0


@dataclass(frozen=True)
class Design:
    """A wheel on its elastic support, with the criteria it must meet."""

    name: str
    wheel: Wheel
    support: ElasticSupport
    criteria: CriteriaSettings = field(default_factory=CriteriaSettings)
    compare_with_paper: bool = False


def zhou_li_2012() -> Design:
    """The paper's MWA (Table 1) on the paper's platform (Ks, hAS of section 3.3.1).

    Damping at S is not given by the paper: stiffness-proportional ``Cs = 1e-4 s * Ks``
    (the paper's Rayleigh ``bb`` of its FE model). The isolation limit is the paper's
    25 Hz design value (section 3.1) rather than ``sqrt(2)/120 R1 = 42.4 Hz``.
    """
    wheel = Wheel(
        flywheel=RigidBody(4.0, (0.021, 0.021, 0.040), name="flywheel"),
        base=RigidBody(2.0, (0.014, 0.014, 0.020), name="base"),
        static_imbalance=g_cm(1.8),
        dynamic_imbalance=g_cm2(3.6),
        speed_range=(rpm(3600.0), rpm(6000.0)),
        kind="MWA",
    )
    support = ElasticSupport.proportional(
        (42816.0, 42816.0, 46056.0, 112.0, 112.0, 208.0),
        h_AS=0.0223, h_AF=0.02, h_AO=0.055, beta=1e-4,
    )
    return Design(
        name="Zhou & Li (2012) MWA on folded-beam platform",
        wheel=wheel, support=support,
        criteria=CriteriaSettings(first_six_max_hz=25.0, axial_rotation_min_hz=8.0),
        compare_with_paper=True,
    )
