"""Linear elastic isotropic beam materials."""

from __future__ import annotations

from dataclasses import dataclass

from wheeliso.errors import InputError, check_positive

__all__ = ["Material", "STEEL"]


@dataclass(frozen=True)
class Material:
    """Isotropic linear elastic material.

    Parameters
    ----------
    E : float
        Young's modulus [Pa].
    G : float
        Shear modulus [Pa].
    density : float
        Mass density [kg/m^3].
    name : str
        Label used in reports.
    """

    E: float
    G: float
    density: float
    name: str = "material"

    def __post_init__(self) -> None:
        object.__setattr__(self, "E", check_positive(f"{self.name} E [Pa]", self.E))
        object.__setattr__(self, "G", check_positive(f"{self.name} G [Pa]", self.G))
        object.__setattr__(
            self, "density", check_positive(f"{self.name} density [kg/m^3]", self.density)
        )
        # Isotropy: nu = E/(2G) - 1 must lie in (-1, 0.5].
        nu = self.E / (2.0 * self.G) - 1.0
        if not -1.0 < nu <= 0.5:
            raise InputError(
                f"{self.name}: E = {self.E:g} Pa and G = {self.G:g} Pa give Poisson's ratio "
                f"{nu:.3f}; an isotropic material needs -1 < nu <= 0.5"
            )

    @property
    def poisson(self) -> float:
        """Poisson's ratio ``E / (2 G) - 1`` [-]."""
        return self.E / (2.0 * self.G) - 1.0


#: Beam steel of Zhou & Li (2012) Table 1 (E = 2.1e11 Pa, G = 8.0e10 Pa). The paper gives
#: no density; 7850 kg/m^3 is the usual value for carbon/spring steel (documented default).
STEEL = Material(E=2.1e11, G=8.0e10, density=7850.0, name="steel")
