"""Section properties and material validation."""

from __future__ import annotations

import pytest

from wheeliso.errors import InputError
from wheeliso.fe import STEEL, Material, RectangularSection


def test_strip_properties_closed_form() -> None:
    s = RectangularSection(width=0.010, thickness=0.0015)
    # A = b t, Iy = b t^3/12, Iz = t b^3/12 (elementary)
    assert s.area == pytest.approx(1.5e-5, rel=1e-14)
    assert s.Iy == pytest.approx(0.010 * 0.0015**3 / 12, rel=1e-14)
    assert s.Iz == pytest.approx(0.0015 * 0.010**3 / 12, rel=1e-14)
    # Roark series formula, t/b = 0.15: b t^3 [1/3 - 0.21*0.15*(1 - 0.15^4/12)]
    r = 0.15
    assert s.J == pytest.approx(0.010 * 0.0015**3 * (1 / 3 - 0.21 * r * (1 - r**4 / 12)))


def test_torsion_constant_limits() -> None:
    # Square: J = 0.1406 a^4 (Timoshenko & Goodier, Theory of Elasticity, Table 10, k1 = 0.141)
    assert RectangularSection(0.01, 0.01).J == pytest.approx(0.1406e-8, rel=2e-3)
    # Thin strip: J -> b t^3 / 3 (membrane analogy)
    thin = RectangularSection(1.0, 1e-4)
    assert thin.J == pytest.approx(1e-12 / 3, rel=1e-3)
    # Symmetric in the two sides (the formula takes long and short sides)
    assert RectangularSection(0.003, 0.01).J == pytest.approx(RectangularSection(0.01, 0.003).J)


def test_steel_default() -> None:
    # Zhou & Li (2012) Table 1: E = 2.1e11 Pa, G = 8.0e10 Pa; density: documented default
    assert (STEEL.E, STEEL.G, STEEL.density) == (2.1e11, 8.0e10, 7850.0)
    assert STEEL.poisson == pytest.approx(0.3125)  # E/(2G) - 1


@pytest.mark.parametrize(
    ("kwargs", "word"),
    [
        ({"width": 0.0, "thickness": 1e-3}, "width"),
        ({"width": 1e-2, "thickness": -1}, "thickness"),
    ],
)
def test_section_rejects_bad_sides(kwargs: dict[str, float], word: str) -> None:
    with pytest.raises(InputError, match=word):
        RectangularSection(**kwargs)


def test_material_rejects_non_isotropic() -> None:
    with pytest.raises(InputError, match="Poisson"):
        Material(E=2.1e11, G=5.0e10, density=7850.0)  # nu = 1.1
    with pytest.raises(InputError, match="density"):
        Material(E=2.1e11, G=8e10, density=0.0)
