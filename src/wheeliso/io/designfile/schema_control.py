"""The rows of ``[control]`` (docs/input.md, "Keys"): the active-control study's keys,
the actuator limits and the placement keys; the law tables (``[control.<law>]``,
``[[control.compare]]``) and the placement candidates are rows whose own parsers read
them (:mod:`~wheeliso.io.designfile.control_laws`,
:mod:`~wheeliso.io.designfile.placement`).

Read by :func:`wheeliso.io.designfile.sections.parse_control` and
:mod:`wheeliso.io.designfile.limits`, written back by
:mod:`wheeliso.io.designfile.provenance`, listed by docs/make_input.py. The defaults are
:class:`~wheeliso.control.settings.ActiveControlSettings`' (in the keys' units).
"""

from __future__ import annotations

from typing import Any

from wheeliso.control.limits.placement import MAX_PLACEMENTS
from wheeliso.control.piezo.patches import MAX_PATCHES_PER_SEGMENT, MAX_PLACEMENT_PATCHES
from wheeliso.control.study.settings import ActiveControlSettings
from wheeliso.io.designfile import bounds
from wheeliso.io.designfile.schema import OMIT, Key, Limit, Table, in_unit, limit
from wheeliso.io.designfile.schema_laws import LAWS
from wheeliso.units import to_rpm

__all__ = ["CONTROL", "CANDIDATE"]

_D = ActiveControlSettings()
_GAIN_WHY = "1000x the paper's knee of Fig. 16"
_LAYER: dict[str, Any] = {
    "unit": "m", "lo": limit("MIN_LENGTH_M"), "also": (limit("MAX_LAYER_TO_STRIP"),),
    "why": f"{bounds.MAX_LAYER_TO_STRIP:g}x platform.strip_thickness_m: thin bonded layers",
    "allowed": "1e-6 .. 2 x `platform.strip_thickness_m`",
    "reason": "the laminated-beam model assumes thin bonded layers (paper: 0.25 mm on "
              "1.5 mm)"}
_RECORD: dict[str, Any] = {"unit": "s", "lo": 0.0, "lo_open": True, "hi": limit("MAX_RECORD_S"),
                           "why": "2e6 samples of 1 ms",
                           "reason": "2e6 samples of the 1 ms step"}
_FORCE: dict[str, Any] = {"unit": "N", "lo": 0.0, "lo_open": True, "hi": limit("MAX_FORCE_N"),
                          "why": "a linear model",
                          "reason": "the model is linear: larger inputs only scale"}
_OPT_IN = "opt-in: each adds seconds to the run (docs/control.md)"


def _optional(value: Any, convert: Any = float) -> Any:
    return OMIT if value is None else convert(value)


def _placement(key: str) -> Any:
    def write(c: Any) -> Any:
        from wheeliso.io.designfile.placement import placement_record

        return placement_record(c).get(key, OMIT)
    return write


def _law(key: str) -> Any:
    def write(c: Any) -> Any:
        from wheeliso.io.designfile.control_laws import laws_record

        return laws_record(c.law_design, c.compare).get(key, OMIT)
    return write


def _law_table(law: str) -> Key:
    return Key(law, kind="other", default=None, allowed=f"a `[control.{law}]` table (below)",
               doc=f"the {law} law's own keys, with `law = \"{law}\"`", write=_law(law))


def _patches(p: Any) -> list[list[Any]]:
    return [[q.beam, q.segment] if q.whole else [q.beam, q.segment, q.start, q.end]
            for q in p.patches]


#: One entry of ``[[control.placement_candidates]]`` (read by
#: :mod:`wheeliso.io.designfile.placement`).
CANDIDATE = Table("control.placement_candidates", (
    Key("name", kind="other", default=None, default_doc="`candidate <i>`",
        allowed="a non-empty string, unique among the candidates",
        doc="the candidate's name in the ranking", write=lambda p: p.name),
    Key("patches", kind="other",
        size=Limit("MAX_PLACEMENT_PATCHES", MAX_PLACEMENT_PATCHES, "control/piezo/patches.py"),
        allowed="1 .. 160 entries `[beam, segment]` or `[beam, segment, start, end]` on a "
                "beam and segment that exist (beams 0 .. `n_beams` - 1, segments 1 .. 5 on "
                "the template, 1 .. the fold's segments on a general platform; checked "
                "whether `control.placement` is on or off) (0 <= start < end <= 1 from the "
                "segment's plate-side end, on nodes of the mesh: multiples of "
                "`1 / elements_per_segment`, checked on reading)",
        rule="with the defaults and the patch candidates at most 64 candidates "
             "(`MAX_PLACEMENTS`)", also=(Limit("MAX_PLACEMENTS", MAX_PLACEMENTS,
                                                  "control/limits/placement.py"),),
        reason="each candidate builds a laminated FE platform; an end between nodes is "
               "refused, naming the key and the two nearest allowed ends",
        doc="the layers' patches", write=_patches),
), doc="a layer placement of your own for the ranking (`control.placement`)", array=True)


CONTROL = Table("control", (
    Key("gain", default=_D.gain, lo=-bounds.MAX_GAIN, hi=limit("MAX_GAIN"), why=_GAIN_WHY,
        reason="1000x the knee of Fig. 16; a negative gain is allowed and checked for "
               "stability", doc="the velocity feedback gain Gc", write=lambda c: float(c.gain)),
    Key("amplifier_constant_ohm", unit="Ohm", default=_D.Rf, lo=limit("MIN_AMPLIFIER_OHM"),
        hi=limit("MAX_AMPLIFIER_OHM"), why="a short circuit .. a 1 GOhm electrometer resistor",
        reason="below 1 Ohm the amplifier is a short circuit; a 1 GOhm electrometer resistor",
        doc="the charge amplifier's Rf", write=lambda c: float(c.Rf)),
    Key("material", kind="other", default=_D.material, allowed="a piezo material preset",
        doc="the layers' material", write=lambda c: c.material),
    Key("sensor_thickness_m", default=_D.sensor_thickness, doc="the sensor layer",
        write=lambda c: float(c.sensor_thickness), **_LAYER),
    Key("actuator_thickness_m", default=_D.actuator_thickness, doc="the actuator layer",
        write=lambda c: float(c.actuator_thickness), **_LAYER),
    Key("laminated_segments", kind="other", default=list(_D.segments),
        default_doc="the vertical segments (2, 4; on a general platform those vertical in "
                    "every fold)", allowed="distinct segment numbers 1 .. 5",
        reason="existing segments", doc="the segments that carry layers",
        write=lambda c: list(c.segments)),
    Key("loops", kind="choice", default=_D.loops, choices=("independent", "common"),
        doc="one loop per beam, or one common loop", write=lambda c: c.loops),
    Key("n_modes", kind="whole", default=_D.n_modes, lo=6, hi=limit("MAX_CONTROL_MODES"),
        why="the six platform modes at least; the state space grows with it",
        reason="the six platform modes at least; the state space has twice as many states "
               "and is stepped up to 2e6 times", doc="modes of the control Ritz basis",
        write=lambda c: c.n_modes),
    Key("gain_study_max", default=float(_D.gains[-1]), lo=0.0, lo_open=True,
        hi=limit("MAX_GAIN"), why=_GAIN_WHY, default_doc="500 (a law's design: 1)",
        doc="the gain study's top gain", write=lambda c: float(c.gains[-1])),
    Key("gain_study_points", kind="whole", default=len(_D.gains), lo=2,
        hi=limit("MAX_GAIN_STUDY_POINTS"), why="one full FE solve per point",
        default_doc="26 (LQG, H2: 2)", reason="one complex solve of the full FE model per "
        "point (Fig. 16 has 26); 1e7 points hang", doc="points of the gain study",
        write=lambda c: len(c.gains)),
    Key("imbalance_duration_s", default=_D.imbalance_duration, doc="the imbalance record",
        write=lambda c: float(c.imbalance_duration), **_RECORD),
    Key("harmonic_duration_s", default=_D.harmonic_duration, doc="the harmonic record",
        write=lambda c: float(c.harmonic_duration), **_RECORD),
    Key("harmonic_amplitude_N", default=_D.harmonic_amplitude, doc="the harmonic force",
        write=lambda c: float(c.harmonic_amplitude), **_FORCE),
    Key("impulse_speed_rpm", unit="rpm", default=float(to_rpm(_D.impulse_speed)),
        allowed="abs <= 100 000 rpm (`MAX_SPEED_RPM`), >= 0 for an MWA",
        doc="the impulse response's spin speed",
        write=lambda c: in_unit(to_rpm(c.impulse_speed))),
    Key("impulse_amplitude_N", default=_D.impulse_amplitude, doc="the impulse's force",
        write=lambda c: float(c.impulse_amplitude), **_FORCE),
    Key("impulse_width_s", unit="s", default=_D.impulse_width, lo=0.0, lo_open=True,
        why="shorter than control.impulse_duration_s", also=(limit("IMPULSE_STEP_S"),),
        allowed="a whole number of 0.25 ms steps, < `impulse_duration_s`",
        reason="the zoh impulse response is exact only then", doc="the impulse's width",
        write=lambda c: float(c.impulse_width)),
    Key("impulse_duration_s", unit="s", default=_D.impulse_duration, lo=0.0, lo_open=True,
        hi=limit("MAX_IMPULSE_RECORD_S"), why="2e6 samples of 0.25 ms",
        reason="2e6 samples of the 0.25 ms impulse step", doc="the impulse record",
        write=lambda c: float(c.impulse_duration)),
    Key("laminated_beams", kind="other", default=None, default_doc="every beam",
        allowed="distinct beam indices 0 .. `platform.n_beams` - 1", reason="existing beams",
        doc="the beams that carry layers",
        write=lambda c: _optional(c.beams, list)),
    Key("speed_rpm", unit="rpm", default=None, default_doc="the controlled critical speed",
        allowed="non-zero, abs <= 100 000 rpm (`MAX_SPEED_RPM`), >= 0 for an MWA",
        doc="the time responses' spin speed",
        write=lambda c: _optional(c.speed, lambda s: in_unit(to_rpm(s)))),
    Key("clipped_simulation", kind="flag", default=_D.clipped_simulation, reason=_OPT_IN,
        doc="the clipped run-up (actuator limits)", write=lambda c: c.clipped_simulation),
    Key("clipped_duration_s", unit="s", default=_D.clipped_duration, lo=0.0, lo_open=True,
        hi=limit("MAX_CLIPPED_DURATION_S"),
        why="the nonlinear integration costs seconds per second of run",
        reason="the clipped run-up's nonlinear integration costs seconds per second of run "
               "on the paper's platform", doc="the clipped run-up's length",
        write=lambda c: float(c.clipped_duration)),
    Key("placement", kind="flag", default=_D.placement, reason=_OPT_IN,
        doc="rank layer placements", write=lambda c: c.placement),
    Key("anti_windup", kind="flag", default=_D.anti_windup,
        reason="in the clipped run-up, a law's own states (the LQG/H2 observer) see the "
               "applied, clipped voltage; false: the commanded one, as a controller unaware "
               "of its amplifier (such a run may chatter to `MAX_SOLVER_EVALUATIONS`; "
               "docs/control.md \"Actuator limits\")", doc="the observer sees the clipped "
        "voltage", write=lambda c: c.anti_windup),
    Key("voltage_limit_V", unit="V", default=None, lo=0.0, lo_open=True,
        hi=limit("MAX_VOLTAGE_V"), why="above any piezo amplifier",
        default_doc="the material's working field x `actuator_thickness_m` (125 V for the "
                    "default material on 0.25 mm)",
        reason="above any piezo amplifier for bonded layers", doc="the actuators' limit",
        write=lambda c: _optional(c.voltage_limit)),
    Key("clipped_speeds_rpm", kind="vector", size=2, unit="rpm", default=None,
        default_doc="0.9 and 1.1 x the evaluation speed",
        allowed="two different non-zero speeds, each abs <= 100 000 rpm (`MAX_SPEED_RPM`), "
                ">= 0 for an MWA", reason="a ramp through the critical speed",
        doc="the clipped run-up's start and end",
        write=lambda c: _optional(c.clipped_speeds, lambda v: [in_unit(to_rpm(x)) for x in v])),
    Key("placement_patches_per_segment", kind="whole", default=_D.placement_patches,
        hi=Limit("MAX_PATCHES_PER_SEGMENT", MAX_PATCHES_PER_SEGMENT, "control/piezo/patches.py"),
        why="MAX_PATCHES_PER_SEGMENT: each patch is one more electrode of every candidate",
        rule="dividing `platform.elements_per_segment` (checked on reading)",
        reason="each patch is one more electrode of every patch candidate; a patch covers "
               "whole elements", doc="patches per segment of the ranking (1: whole segments)",
        write=_placement("placement_patches_per_segment")),
    Key("placement_top", kind="whole", default=_D.placement_top,
        hi=Limit("MAX_PLACEMENTS", MAX_PLACEMENTS, "control/limits/placement.py"),
        why="MAX_PLACEMENTS", reason="each is closed with the law on its Ritz basis (about "
        "0.5 s on the paper's platform)", doc="placements closed with the law",
        write=_placement("placement_top")),
    Key("placement_candidates", kind="other", default=None, default_doc="none",
        allowed="`[[control.placement_candidates]]` tables (below)",
        doc="placements of your own to rank", write=_placement("placement_candidates")),
    Key("law", kind="choice", default="velocity", choices=LAWS,
        doc="the study's law", write=_law("law")),
    Key("velocity", kind="other", default=None, allowed="refused: the velocity law takes "
        "`control.gain` and `control.loops`", doc="the velocity law's table",
        unwritten="the velocity law's keys are control.gain and control.loops"),
    _law_table("ppf"), _law_table("lqg"), _law_table("h2"),
    Key("compare", kind="other", default=None, default_doc="none",
        allowed="`[[control.compare]]` tables (below)", doc="laws compared over every speed",
        write=_law("compare")),
), doc="the active-control study (docs/control.md); needs a `[platform]`")
