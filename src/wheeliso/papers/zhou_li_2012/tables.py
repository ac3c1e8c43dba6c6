"""Tables of the docs generated from the code: Table 4 in docs/control.md.

``python -m wheeliso.papers.zhou_li_2012.tables [docs/control.md]`` runs the study with
:data:`TABLE_SETTINGS` and rewrites the markdown between :data:`BEGIN` and :data:`END`;
tests/papers/test_zhou_li_2012_control_fit.py checks that the file holds what the code
produces now.
"""

from __future__ import annotations

import sys
from pathlib import Path

from wheeliso.control.study.results import ActiveControlResult
from wheeliso.errors import InputError
from wheeliso.papers.zhou_li_2012 import printed as p
from wheeliso.papers.zhou_li_2012.control_fit import (
    Table4Fit,
    assumed_rf_case,
    fit_table4,
    fitted_settings,
)
from wheeliso.papers.zhou_li_2012.designs import paper_wheel
from wheeliso.units import to_rpm

__all__ = ["BEGIN", "END", "ELEMENTS_PER_SEGMENT", "TABLE_SETTINGS", "table4_study",
           "table4_markdown", "replace_between", "main"]

BEGIN = "<!-- table4:begin (generated: python -m wheeliso.papers.zhou_li_2012.tables) -->"
END = "<!-- table4:end -->"

#: Mesh of the table's platform (the six damped eigenvalues agree with 4 elements per
#: segment to < 1e-6 relative) and short records: Table 4 needs no time response. The
#: loop is the paper preset (the fitted Gc Rf d31^2).
ELEMENTS_PER_SEGMENT = 2
TABLE_SETTINGS = fitted_settings(n_modes=12, imbalance_duration=2.0, harmonic_duration=2.0,
                                 impulse_duration=1.0, gains=(0.0, 200.0))


def table4_study() -> ActiveControlResult:
    """The study the table is made from (the paper's wheel on its FE platform)."""
    from wheeliso.control.study.run import active_control_study
    from wheeliso.fe import FoldedBeamPlatform
    from wheeliso.fe.model import wheel_on_platform

    wheel = paper_wheel()
    fe = wheel_on_platform(FoldedBeamPlatform(elements_per_segment=ELEMENTS_PER_SEGMENT),
                           wheel, rayleigh=TABLE_SETTINGS.rayleigh)
    return active_control_study(fe, wheel, TABLE_SETTINGS)


def table4_markdown(result: ActiveControlResult, fit: Table4Fit) -> str:
    """Table 4 before / after control (the study's loop, the paper preset, and the
    assumed ``Rf``) beside the paper's, with the refit in the caption."""
    s = result.settings
    assumed = assumed_rf_case(result)
    lines = [
        f"Table 4 at {to_rpm(result.speed):.1f} rpm (our critical speed; paper "
        f"{p.TABLE4_SPEED_RPM:g} rpm), eigenvalues `s/2pi + i wd/2pi` [Hz]; after control "
        f"with the paper preset Gc = {result.law.gain:g}, Rf = {s.Rf:.4g} Ohm, d31 = "
        f"{s.piezo_material.d31:.3g} m/V (Gc Rf d31^2 = "
        f"{result.law.gain * s.Rf * s.piezo_material.d31**2:.4g} Ohm m^2/V^2, a fit), and "
        f"with the assumed Rf = {assumed.Rf:.3g} Ohm. Refit on this study: Gc Rf d31^2 = "
        f"{fit.product:.4g} Ohm m^2/V^2 (least squares on w1-w5, rms {fit.rms:.2g}, "
        f"+-{100 * fit.relative_std:.1f} %; Rf = {fit.rf_at_default_gain:.4g} Ohm at "
        "Gc = 200). Full FE model (the assumed case on its Ritz basis), 'paper' layout, "
        f"{ELEMENTS_PER_SEGMENT} elements per segment, n_modes = {s.n_modes}.",
        "",
        "| mode | wheeliso before | z before | z after (fitted preset) "
        f"| z after (Rf = {assumed.Rf:.3g}) | paper before | paper z before / after |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in result.damping:
        kind, re_, im_, z0, z1 = p.TABLE4[r.label]
        ev = r.eigenvalue_before_hz
        lines.append(f"| {r.label} {kind} | {ev.real:.4f} + {ev.imag:.3f}i | "
                     f"{r.damping_before:.4f} | {r.damping_after:.4f} | "
                     f"{assumed.damping_after[r.label]:.4f} | {re_} + {im_}i | {z0} / {z1} |")
    return "\n".join(lines) + "\n"


def replace_between(text: str, block: str) -> str:
    """``text`` with everything between :data:`BEGIN` and :data:`END` set to ``block``."""
    if text.count(BEGIN) != 1 or text.count(END) != 1 or text.index(BEGIN) > text.index(END):
        raise InputError(f"the file must hold one {BEGIN!r} before one {END!r}")
    head, rest = text.split(BEGIN)
    _, tail = rest.split(END)
    return f"{head}{BEGIN}\n{block}{END}{tail}"


def main(argv: list[str] | None = None) -> int:
    """Regenerate the table in ``argv[0]`` (default docs/control.md); print the fit."""
    path = Path((argv or ["docs/control.md"])[0])
    result = table4_study()
    fit = fit_table4(result)
    path.write_text(replace_between(path.read_text(encoding="utf-8"),
                                    table4_markdown(result, fit)), encoding="utf-8")
    print(f"wrote Table 4 into {path}; fit: {fit}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
