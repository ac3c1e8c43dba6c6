"""Which of a design's inputs differ from the paper's, and the note that names them beside
the paper's printed values (:mod:`wheeliso.papers.zhou_li_2012.comparison` re-exports
these)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from wheeliso.papers.types import input_differences
from wheeliso.papers.zhou_li_2012.designs import (
    paper_wheel,
    zhou_li_2012,
    zhou_li_2012_platform,
)

if TYPE_CHECKING:  # the pipeline calls this module; papers sit below it
    from wheeliso.spec import Design

__all__ = ["design_differences", "differences_note"]


#: Inputs the printed values do not depend on, or that the paper's own variants change:
#: names, the speed range and kind (section 4 runs the wheel as an RWA), the wheel's
#: bearing (noted on its own), the mesh and the modal-basis tolerance.
_NOT_INPUTS = frozenset({"name", "speed_range", "kind", "bearing", "elements_per_segment",
                         "modal_tolerance"})


#: How many differing inputs the note names before "and N more".
_NAMED_DIFFERENCES = 4


#: The ``[control]`` inputs of the paper's section 4 (those of the paper preset,
#: :func:`~wheeliso.papers.zhou_li_2012.control_fit.fitted_settings`), compared when a
#: design has ``[control]``; the others set the evaluation (speeds, durations, sweeps,
#: numerics).
_CONTROL_INPUTS = ("gain", "Rf", "material", "sensor_thickness", "actuator_thickness",
                   "segments", "beams", "loops", "rayleigh", "harmonic_amplitude",
                   "impulse_speed", "impulse_amplitude", "impulse_width")


#: Inputs whose reference value is not printed by the paper: how the note names it.
_REFERENCE_WORDS = {"control.Rf": "the paper preset, a fit to Table 4:"}


def design_differences(design: Design) -> list[tuple[str, object, object]]:
    """``(input, this design's, the paper's)`` for each input of ``design`` that differs
    from the paper's design it builds on: the wheel, the support at S (a design by
    ``Ks``) or the platform (a design by geometry), and the ``[control]`` inputs of
    section 4 (:data:`_CONTROL_INPUTS`, against the paper preset: ``Rf`` is the Table 4
    fit). (A platform read from a mesh cannot name the paper: the design file refuses
    ``reference`` with ``[platform] bdf``.)"""
    out = input_differences(design.wheel, paper_wheel(), "wheel", ignore=_NOT_INPUTS)
    if design.platform is None:
        paper_support = zhou_li_2012().support
        out += input_differences(design.support, paper_support, "support",
                                 ignore=_NOT_INPUTS)
    else:
        paper_platform = zhou_li_2012_platform().platform
        assert paper_platform is not None
        out += input_differences(design.platform, paper_platform, "platform",
                                 ignore=_NOT_INPUTS)
    if design.control is not None:
        from wheeliso.papers.zhou_li_2012.control_fit import fitted_settings

        paper_control = fitted_settings()
        for name in _CONTROL_INPUTS:
            out += input_differences(getattr(design.control, name),
                                     getattr(paper_control, name), f"control.{name}")
    return out


def _value_text(x: object) -> str:
    """A differing input as the note prints it: numbers to 6 digits, else as text."""
    if x is None or isinstance(x, str | bool):
        return "none" if x is None else str(x).lower() if isinstance(x, bool) else x
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        return str(x)
    return f"{float(a):.6g}" if a.ndim == 0 else "[" + ", ".join(f"{v:.6g}" for v in
                                                              a.ravel()) + "]"


def differences_note(differences: list[tuple[str, object, object]]) -> str:
    """The note that replaces "Reproduced from the paper's stated inputs" when the design
    is not the paper's: which inputs differ (SI units), the first few by value."""
    named = "; ".join(f"{k} = {_value_text(a)} ({_REFERENCE_WORDS.get(k, 'paper')} "
                      f"{_value_text(b)})" for k, a, b in differences[:_NAMED_DIFFERENCES])
    more = len(differences) - _NAMED_DIFFERENCES
    return ("Not a reproduction: this design's inputs differ from the paper's (" + named
            + (f"; and {more} more" if more > 0 else "") + ", SI units). The paper's "
            "printed values are those of its own design, shown for reference; a difference "
            "below is the effect of the changes, not an error.")
