"""Cross-sections of beam elements."""

from __future__ import annotations

from dataclasses import dataclass

from wheeliso.errors import check_positive

__all__ = ["RectangularSection"]


@dataclass(frozen=True)
class RectangularSection:
    """Solid rectangular cross-section (a strip).

    The section's local axes follow the element: ``width`` runs along the element's local
    ``y`` axis (given by the element's reference vector), ``thickness`` along local ``z``.

    Parameters
    ----------
    width : float
        Side ``b`` along local y [m].
    thickness : float
        Side ``t`` along local z [m].
    """

    width: float
    thickness: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "width", check_positive("section width b [m]", self.width))
        object.__setattr__(
            self, "thickness", check_positive("section thickness t [m]", self.thickness)
        )

    @property
    def area(self) -> float:
        """Area ``A = b t`` [m^2]."""
        return self.width * self.thickness

    @property
    def Iy(self) -> float:
        """Second moment about local y (bending that deflects along z): ``b t^3 / 12`` [m^4]."""
        return self.width * self.thickness**3 / 12.0

    @property
    def Iz(self) -> float:
        """Second moment about local z (bending that deflects along y): ``t b^3 / 12`` [m^4]."""
        return self.thickness * self.width**3 / 12.0

    @property
    def polar(self) -> float:
        """Polar second moment ``Iy + Iz`` [m^4] (torsional rotary inertia per density)."""
        return self.Iy + self.Iz

    @property
    def J(self) -> float:
        """Saint-Venant torsion constant [m^4].

        Roark's series approximation for a solid rectangle with long side ``a`` and short
        side ``c``: ``J = a c^3 [1/3 - 0.21 (c/a) (1 - (c/a)^4 / 12)]`` (error < 0.5 % for
        every aspect ratio; exact limit ``a c^3 / 3`` for a thin strip).
        """
        a = max(self.width, self.thickness)
        c = min(self.width, self.thickness)
        r = c / a
        return a * c**3 * (1.0 / 3.0 - 0.21 * r * (1.0 - r**4 / 12.0))
