"""The paper's wheel as design-file presets: ``wheel.preset = "zhou_li_2012_mwa"``.

Each preset is a mapping in the schema of the preset data files
(``src/wheeliso/data/presets/*.toml``, read by :mod:`wheeliso.io.designfile.presets`): ``name``,
``title``, ``[wheel]`` (design-file keys in their units) and ``[source]``. The numbers
come from :mod:`.printed` only; nothing here copies them.
"""

from __future__ import annotations

from typing import Any

from wheeliso.papers.zhou_li_2012 import printed as p

__all__ = ["WHEEL_PRESETS"]

_CITATION = ("Zhou & Li (2012), J. Sound Vib. 331, 2984-3005: Table 1 (mass properties, "
             "speed ranges) and section 3.3.4 (imbalances)")


def _preset(kind: str, speed_range_rpm: tuple[float, float], what: str) -> dict[str, Any]:
    return {
        "name": f"zhou_li_2012_{kind.lower()}",
        "title": f"Zhou & Li (2012) wheel as {what}",
        "wheel": {
            "kind": kind,
            "flywheel_mass_kg": p.FLYWHEEL_MASS_KG,
            "flywheel_inertia_kg_m2": list(p.FLYWHEEL_INERTIA_KG_M2),
            "base_mass_kg": p.BASE_MASS_KG,
            "base_inertia_kg_m2": list(p.BASE_INERTIA_KG_M2),
            "static_imbalance_g_cm": p.STATIC_IMBALANCE_G_CM,
            "dynamic_imbalance_g_cm2": p.DYNAMIC_IMBALANCE_G_CM2,
            "speed_range_rpm": list(speed_range_rpm),
        },
        "source": {
            "citation": _CITATION,
            "where": (f"wheeliso.papers.zhou_li_2012.printed: FLYWHEEL_MASS_KG, "
                      f"FLYWHEEL_INERTIA_KG_M2, BASE_MASS_KG, BASE_INERTIA_KG_M2, "
                      f"{kind}_SPEED_RANGE_RPM, STATIC_IMBALANCE_G_CM, "
                      f"DYNAMIC_IMBALANCE_G_CM2"),
            "licence": "numbers (facts) from a journal paper; no text copied",
            "transcription": "as printed in the paper (Table 1, section 3.3.4), same units",
            "derived": "nothing",
            "not_given": "nothing the design file needs",
            "caveats": ("the paper gives one Us, Ud (section 3.3.4, Figs. 7-8) and uses them "
                        "again for the RWA on the intelligent platform (section 4.3, Figs. "
                        "11-12); it calls them parameters representing the flywheel's "
                        "manufacturing imperfection, without saying whether they are measured "
                        "or specified"),
        },
    }


#: The paper's wheel as an MWA and as an RWA (Table 1 gives both speed ranges).
WHEEL_PRESETS: tuple[dict[str, Any], ...] = (
    _preset("MWA", p.MWA_SPEED_RANGE_RPM, "a momentum wheel (MWA)"),
    _preset("RWA", p.RWA_SPEED_RANGE_RPM, "a reaction wheel (RWA)"),
)
