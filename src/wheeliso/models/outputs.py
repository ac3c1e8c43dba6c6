"""The outputs at the mounting-plane centre O, defined once: names, quantities, units.

Every model that reports what the wheel transmits to the spacecraft (the reduced model of
Zhou & Li 2012 Eq. 7/8, the FE platform, the piezo-controlled platform) names its outputs
from :data:`TRANSMITTED_OUTPUTS`, in its order; every consumer (the control study and its
summary, ``summary.json``/``summary.md``, the figures) reads names, units and JSON-key
suffixes from here instead of guessing them from a name's first letter.

Adding an output at O touches at most two source files: a row in
:data:`TRANSMITTED_OUTPUTS` here, and the model(s) that compute it (a row of the output
maps ``Cd``, ``Cv``, ``Ca`` in :mod:`wheeliso.models.six_dof` and/or
:mod:`wheeliso.fe.model`). Summaries, keys and axis labels follow from the table.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

from wheeliso.errors import InputError

__all__ = ["OutputChannel", "TRANSMITTED_OUTPUTS", "OUTPUT_NAMES", "output_channel",
           "outputs_words", "output_unit"]

Quantity = Literal["force", "moment"]


@dataclass(frozen=True)
class OutputChannel:
    """One output at O.

    Attributes
    ----------
    name : str
        Output name on the systems and results, e.g. ``"Fx_out"``.
    quantity : {"force", "moment"}
        What it measures.
    axis : {"x", "y", "z"}
        Global axis along (force) or about (moment) which it acts; z is the spin axis.
    unit : str
        SI unit as printed: ``"N"`` or ``"N m"``.
    key_unit : str
        The unit as a JSON-key suffix: ``"N"`` or ``"N_m"`` (``"Fx_out_N"``).
    description : str
        One line for reports.
    """

    name: str
    quantity: Quantity
    axis: str
    unit: str
    key_unit: str
    description: str

    def __post_init__(self) -> None:
        if self.quantity not in ("force", "moment"):
            raise InputError(
                f"quantity of output {self.name!r} must be 'force' or 'moment', "
                f"got {self.quantity!r}"
            )
        if self.axis not in ("x", "y", "z"):
            raise InputError(
                f"axis of output {self.name!r} must be 'x', 'y' or 'z', got {self.axis!r}"
            )

    @property
    def key(self) -> str:
        """The JSON key with its unit: ``"Fx_out_N"``, ``"My_out_N_m"``."""
        return f"{self.name}_{self.key_unit}"

    @property
    def symbol(self) -> str:
        """The component as engineers write it: ``"Fx"``, ``"Mz"``."""
        return f"{'F' if self.quantity == 'force' else 'M'}{self.axis}"

    @property
    def words(self) -> str:
        """Plain words for legends and titles: ``"force Fx at O"``, ``"moment Mz at O"``."""
        return f"{self.quantity} {self.symbol} at O"

    @property
    def label(self) -> str:
        """Axis label: ``"force Fx at O [N]"``."""
        return f"{self.words} [{self.unit}]"


def _force(axis: str) -> OutputChannel:
    return OutputChannel(f"F{axis}_out", "force", axis, "N", "N",
                         f"force along {axis} transmitted to the spacecraft at O")


def _moment(axis: str) -> OutputChannel:
    return OutputChannel(f"M{axis}_out", "moment", axis, "N m", "N_m",
                         f"moment about {axis} transmitted to the spacecraft, about O")


#: Force and moment transmitted to the spacecraft at O (Zhou & Li 2012, Eq. 8: ``f2``),
#: global axes (z the spin axis), in the order of the models' output rows.
TRANSMITTED_OUTPUTS: tuple[OutputChannel, ...] = (
    _force("x"), _force("y"), _force("z"), _moment("x"), _moment("y"), _moment("z"),
)

#: Names of :data:`TRANSMITTED_OUTPUTS`, in order (derived from the table).
OUTPUT_NAMES: tuple[str, ...] = tuple(c.name for c in TRANSMITTED_OUTPUTS)

_BY_NAME = {c.name: c for c in TRANSMITTED_OUTPUTS}


def output_channel(name: str) -> OutputChannel:
    """The channel called ``name``; raises :class:`InputError` naming the known ones."""
    try:
        return _BY_NAME[name]
    except (KeyError, TypeError):
        raise InputError(
            f"unknown output at O {name!r}; known: {', '.join(OUTPUT_NAMES)}"
        ) from None


def outputs_words(names: Sequence[str]) -> str:
    """Several outputs at O in plain words: ``"force Fx, Fy at O"`` for one quantity,
    ``"force Fx at O, moment Mx at O"`` for both (names not in the table as given)."""
    if not names or any(n not in _BY_NAME for n in names):
        return ", ".join(names)
    chans = [_BY_NAME[n] for n in names]
    if len({c.quantity for c in chans}) > 1:
        return ", ".join(c.words for c in chans)
    return f"{chans[0].quantity} {', '.join(c.symbol for c in chans)} at O"


def output_unit(name: str) -> str:
    """SI unit of output ``name`` as printed (``"N"``, ``"N m"``)."""
    return output_channel(name).unit
