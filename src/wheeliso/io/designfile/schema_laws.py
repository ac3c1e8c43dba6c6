"""The rows of the control laws' tables: ``[control.<law>]`` and each
``[[control.compare]]`` entry (besides its ``law`` and ``name``), docs/input.md, "Keys".

Read by :mod:`wheeliso.io.designfile.control_laws`, written back by it
(:func:`~wheeliso.io.designfile.control_laws.law_record`), listed by docs/make_input.py.
The defaults are the law designs' (:class:`~wheeliso.control.ppf.PPFDesign`,
:class:`~wheeliso.control.lqg.LQGDesign`); a velocity entry's are ``control.gain`` and
``control.loops``.
"""

from __future__ import annotations

from typing import Any

from wheeliso.control.laws.lqg import LQGDesign
from wheeliso.control.laws.ppf import PPFDesign
from wheeliso.io.designfile.schema import OMIT, Key, Limit, Table, default_of, limit

__all__ = ["LAWS", "MAX_DESIGN_MODES", "LAW_TABLES", "VELOCITY", "PPF", "LQG", "H2"]

#: The laws a design file can name.
LAWS = ("velocity", "ppf", "lqg", "h2")
#: The design model of LQG / H2 has at most this many modal coordinates.
MAX_DESIGN_MODES = 200

_HERE = "io/designfile/schema_laws.py"


def _given(attr: str) -> Any:
    """A law design's optional value as written: ``OMIT`` when the rule applies."""
    return lambda d: OMIT if getattr(d, attr) is None else getattr(d, attr)


VELOCITY = Table("control.velocity", (
    Key("gain", lo=-1e5, hi=1e5, why="1000x the paper's knee of Fig. 16",
        default_doc="`control.gain`", doc="the entry's velocity feedback gain",
        write=lambda d: float(d.gain)),
    Key("loops", kind="choice", choices=("independent", "common"),
        default_doc="`control.loops`", doc="one loop per beam, or one common loop",
        write=lambda d: d.loops),
), doc="a velocity entry of `[[control.compare]]` (a `[control.velocity]` table is refused: "
       "the study's velocity law takes `control.gain` and `control.loops`)")

PPF = Table("control.ppf", (
    Key("gain", default=default_of(PPFDesign, "gain"), lo=0.0, lo_open=True, hi=1.0,
        why="g in (0, 1): g >= 1 is unstable", rule="below the static stability limit of "
        "`K - G P` (computed and named in the error)",
        reason="g >= 1 is unstable on the target mode", doc="the filter's gain g",
        write=lambda d: float(d.gain)),
    Key("mode", kind="whole", default=None, lo=1, hi=10_000, why="a mode number",
        default_doc="the mode nearest the spin frequency at the design speed",
        rule="<= the plant's modes", doc="the target mode, in frequency order",
        write=_given("mode")),
    Key("frequency_hz", unit="Hz", default=None, lo=0.0, lo_open=True, hi=1e5,
        default_doc="the target mode's", doc="the filter's frequency",
        write=_given("frequency_hz")),
    Key("damping_ratio", default=None, lo=0.0, lo_open=True, hi=1.0,
        default_doc="the design's", doc="the filter's damping ratio",
        write=_given("damping")),
), doc="positive position feedback on one mode (docs/control.md)")

_WEIGHT: dict[str, Any] = {
    "lo": limit("MIN_LQG_WEIGHT"), "hi": limit("MAX_LQG_WEIGHT"),
    "why": "only ratios count; 24 decades is the Riccati solvers' round-off",
    "reason": "positive definite cost and noise intensities; only their ratios shape the "
              "law, and the Riccati solvers lose a weight 24 decades below another to "
              "round-off (1e-300 is a zero: a singular cost)"}


def _weights(name: str, doc: str) -> Table:
    return Table(f"control.{name}", (
        Key("force_weight_per_N2", unit="1/N^2", default=default_of(LQGDesign, "force_weight"),
            doc="the cost on Fx_out, Fy_out, Fz_out", write=lambda d: float(d.force_weight),
            **_WEIGHT),
        Key("voltage_weight_per_V2", unit="1/V^2",
            default=default_of(LQGDesign, "voltage_weight"),
            doc="the cost on every actuator voltage", write=lambda d: float(d.voltage_weight),
            **_WEIGHT),
        Key("process_noise_N2_s", unit="N^2 s", default=default_of(LQGDesign, "process_noise"),
            doc="white forces at the wheel CoM (intensity)",
            write=lambda d: float(d.process_noise), **_WEIGHT),
        Key("sensor_noise_V2_s", unit="V^2 s", default=default_of(LQGDesign, "sensor_noise"),
            doc="white noise on every sensor voltage (intensity)",
            write=lambda d: float(d.sensor_noise), **_WEIGHT),
        Key("n_modes", kind="whole", default=None, lo=1,
            hi=Limit("MAX_DESIGN_MODES", MAX_DESIGN_MODES, _HERE),
            why="the design model's size; Riccati equations grow with it",
            reason="the design model's size; the Riccati equations grow as its cube",
            default_doc="the control basis's", doc="modal coordinates of the design model",
            write=_given("n_modes")),
    ), doc=doc)


LQG = _weights("lqg", "the LQG law: an LQR on a Kalman filter (docs/control.md)")
H2 = _weights("h2", "the H2 law: the same weights, synthesised by h2syn (docs/control.md)")

#: Each law's table (a compare entry of that law reads the same rows).
LAW_TABLES: dict[str, Table] = {"velocity": VELOCITY, "ppf": PPF, "lqg": LQG, "h2": H2}
