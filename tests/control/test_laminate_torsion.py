"""Torsion of the laminated section: one formula for every ply (issue 22, section 2).

Independent sources: the Saint-Venant series of a solid rectangle (Timoshenko & Goodier,
"Theory of Elasticity", section 109; computed here), the exact thin-strip limit of a
laminate (``GJ = 4 b sum G_i int (z - zG)^2 dz``, docs/control.md, "Torsion of the
laminate"), and the FE strip's own section properties
(:meth:`wheeliso.fe.beam.ElementProperties.uniform`).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from wheeliso.control.piezo.layers import _layer_increments
from wheeliso.control.piezo.materials import ZHOU_LI_2012, PiezoMaterial
from wheeliso.control.piezo.section import LaminatedSection, PiezoLayer, intelligent_section
from wheeliso.errors import InputError
from wheeliso.fe.beam import ElementProperties
from wheeliso.fe.material import STEEL
from wheeliso.fe.section import RectangularSection

#: Roark's corrected rectangle formula (the FE strip's, fe/section.py) is stated to
#: within 0.5 % of the exact series for every aspect ratio.
ROARK_ACCURACY = 5e-3


def series_J(a: float, c: float, terms: int = 200) -> float:
    """Exact Saint-Venant torsion constant of an ``a x c`` rectangle (``a >= c``):
    ``J = a c^3 / 3 [1 - (192 / pi^5) (c / a) sum_{n odd} tanh(n pi a / (2 c)) / n^5]``."""
    a, c = max(a, c), min(a, c)
    s = sum(math.tanh(n * math.pi * a / (2 * c)) / n**5 for n in range(1, 2 * terms, 2))
    return a * c**3 / 3 * (1 - 192 / math.pi**5 * (c / a) * s)


def _like(G: float, name: str = "like") -> PiezoMaterial:
    """A "piezo" material with the steel strip's E, G and density and no coupling."""
    return PiezoMaterial(name=name, cp=STEEL.E, Gp=G, d31=0.0, eps33_T=1e-8,
                         density=STEEL.density)


def _section(b: float, tb: float, t_top: float, t_bottom: float, G_host: float,
             top: PiezoMaterial, bottom: PiezoMaterial) -> LaminatedSection:
    return LaminatedSection(
        width=b, host_thickness=tb, host_modulus=STEEL.E, host_density=STEEL.density,
        host_shear_modulus=G_host,
        layers=(PiezoLayer(t_top, "top", "actuator", top, "actuator"),
                PiezoLayer(t_bottom, "bottom", "sensor", bottom, "sensor")))


def test_the_series_gives_the_handbook_square_value():
    # the independent source itself: Roark / Timoshenko-Goodier J = 0.1406 a^4 (square),
    # and the thin-strip asymptote a c^3 / 3 (1 - 0.630 c / a)
    assert series_J(1.0, 1.0) == pytest.approx(0.1406, abs=5e-5)
    assert series_J(100.0, 1.0) / (100.0 / 3) == pytest.approx(1 - 0.6302 / 100, rel=1e-5)


@pytest.mark.parametrize(("b", "t_top", "t_bottom"), [
    (2.0e-3, 0.25e-3, 0.25e-3),   # square: b = tb + ta + ts = 2 mm
    (2.0e-3, 0.1e-3, 0.4e-3),     # square, layers of unequal thickness
    (20e-3, 0.25e-3, 0.25e-3),    # b / T = 10
    (0.2, 0.25e-3, 0.25e-3),      # thin strip, b / T = 100
])
def test_one_material_laminate_is_the_rectangle_of_its_whole_thickness(b, t_top, t_bottom):
    G = 3.0e10
    sec = _section(b, 1.5e-3, t_top, t_bottom, G, _like(G), _like(G))
    T = sec.total_thickness
    assert sec.GJ == pytest.approx(G * series_J(b, T), rel=ROARK_ACCURACY)
    # and exactly the strip formula of the FE (the plies telescope), stacked unevenly too
    assert sec.GJ == pytest.approx(G * RectangularSection(b, T).J, rel=1e-12)


def test_thin_laminate_of_three_materials_is_the_thin_strip_closed_form():
    # b / T = 1e4: the edge terms are about 0.63 T / b = 6e-5 of GJ; closed form of the
    # thin laminated strip about its shear-weighted centroid zG (docs/control.md). The
    # stack is lopsided so that measuring z from the host mid-plane instead of zG would
    # be 2.8e-3 off, well outside the tolerance
    b, tb, ta, ts, Gh, Ga, Gs = 25.0, 1.5e-3, 0.1e-3, 0.9e-3, 8e10, 2.6e10, 5e9
    sec = _section(b, tb, ta, ts, Gh, _like(Ga, "a"), _like(Gs, "s"))
    plies = [(-tb / 2, tb / 2, Gh), (tb / 2, tb / 2 + ta, Ga), (-tb / 2 - ts, -tb / 2, Gs)]
    zg = sum(G * (hi**2 - lo**2) / 2 for lo, hi, G in plies) / sum(
        G * (hi - lo) for lo, hi, G in plies)
    assert zg < 0  # the thick sensor side weighs more despite its lower G
    assert sec.shear_centre_height == pytest.approx(zg, rel=1e-12)
    thin = sum(4 * b * G * ((hi - zg) ** 3 - (lo - zg) ** 3) / 3 for lo, hi, G in plies)
    assert sec.GJ == pytest.approx(thin, rel=2e-4)
    assert sec.GJ < thin  # the edge correction only takes away
    about_mid_plane = sum(4 * b * G * (hi**3 - lo**3) / 3 for lo, hi, G in plies)
    assert abs(about_mid_plane / thin - 1) > 10 * 2e-4


def test_layers_with_the_strips_properties_give_the_strips_element():
    # the laminated element (host + increments) with steel layers is the FE's own element
    # of a strip of the whole thickness: torsion included
    b, tb, tp = 0.010, 0.0015, 0.00025
    sec = intelligent_section(width=b, host_thickness=tb, host_modulus=STEEL.E,
                              host_density=STEEL.density, host_shear_modulus=STEEL.G,
                              sensor_thickness=tp, actuator_thickness=tp,
                              material=_like(STEEL.G))
    host = ElementProperties.uniform(RectangularSection(b, tb), STEEL, 1)
    strip = ElementProperties.uniform(RectangularSection(b, tb + 2 * tp), STEEL, 1)
    inc = _layer_increments(sec)
    for key in ("EA", "EIy", "EIz", "GJ", "rhoA", "rhoIp"):
        assert float(getattr(host, key)[0]) + inc[key] == pytest.approx(
            float(getattr(strip, key)[0]), rel=1e-12), key


def test_the_papers_layers_add_the_corrected_rectangle_difference():
    # symmetric section (zG = 0): d GJ = Gp (J_rect(b, T) - J_rect(b, tb)), which is
    # 15 % below the uncorrected thin-strip layers 4 b Gp int z^2 dz
    b, tb, tp = 0.010, 0.0015, 0.00025
    sec = intelligent_section(width=b, host_thickness=tb, host_modulus=STEEL.E,
                              host_density=STEEL.density, host_shear_modulus=STEEL.G,
                              sensor_thickness=tp, actuator_thickness=tp,
                              material=ZHOU_LI_2012)
    Gp, T = ZHOU_LI_2012.Gp, tb + 2 * tp
    want = Gp * (RectangularSection(b, T).J - RectangularSection(b, tb).J)
    got = _layer_increments(sec)["GJ"]
    assert got == pytest.approx(want, rel=1e-12)
    thin = Gp * b * (T**3 - tb**3) / 3
    assert got / thin == pytest.approx(1 - 0.21 * (T**4 - tb**4) / (b * (T**3 - tb**3) / 3),
                                       rel=1e-4)  # the 0.21 c^4 edge term of each strip
    assert sec.GJ_host == pytest.approx(STEEL.G * RectangularSection(b, tb).J, rel=1e-15)


def test_torsion_needs_the_hosts_shear_modulus():
    sec = intelligent_section(width=0.01, host_thickness=0.0015, host_modulus=STEEL.E,
                              host_density=STEEL.density, sensor_thickness=2.5e-4,
                              actuator_thickness=2.5e-4)
    with pytest.raises(InputError, match="host_shear_modulus"):
        _ = sec.GJ
    with pytest.raises(InputError, match="host_shear_modulus"):
        intelligent_section(width=0.01, host_thickness=0.0015, host_modulus=STEEL.E,
                            host_density=STEEL.density, host_shear_modulus=-1.0,
                            sensor_thickness=2.5e-4, actuator_thickness=2.5e-4)
    # a bimorph (no host) needs none
    bimorph = LaminatedSection(width=0.01, host_thickness=0.0, host_modulus=0.0,
                               host_density=0.0,
                               layers=(PiezoLayer(5e-4, "top", "actuator", ZHOU_LI_2012),
                                       PiezoLayer(5e-4, "bottom", "sensor", ZHOU_LI_2012)))
    assert bimorph.GJ == pytest.approx(ZHOU_LI_2012.Gp * RectangularSection(0.01, 1e-3).J,
                                       rel=1e-12)
    assert np.isfinite(bimorph.GJ_host) and bimorph.GJ_host == 0.0
