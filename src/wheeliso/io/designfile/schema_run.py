"""The rows of ``[criteria]``, ``[analysis]``, ``[disturbance]``, ``[spectrum]`` and
``[run_up]`` (docs/input.md, "Keys").

Read by :mod:`wheeliso.io.designfile.config`, :mod:`~wheeliso.io.designfile.sections`,
:mod:`~wheeliso.io.designfile.disturbance`, :mod:`~wheeliso.io.designfile.spectrum` and
:mod:`~wheeliso.io.designfile.run_up`; written back by
:mod:`wheeliso.io.designfile.provenance`; listed by docs/make_input.py.
"""

from __future__ import annotations

from typing import Any

from wheeliso.analysis import run_up as _run_up
from wheeliso.analysis.spectrum_settings import DEFAULT_N_FREQUENCIES, SpeedDistribution
from wheeliso.design.settings import AnalysisSettings
from wheeliso.disturbance.broadband import psd_column
from wheeliso.io.designfile.schema import (
    OMIT,
    Key,
    Limit,
    Table,
    default_of,
    floats,
    in_unit,
    limit,
)
from wheeliso.spec import CRITERIA_MODELS, CriteriaSettings
from wheeliso.units import to_deg, to_rpm

__all__ = ["CRITERIA", "ANALYSIS", "DISTURBANCE", "SPECTRUM", "RUN_UP"]

_HZ: dict[str, Any] = {"unit": "Hz", "hi": limit("MAX_CRITERION_FREQUENCY_HZ"),
                       "why": "a structural mode's limit, far below ultrasound",
                       "reason": "a frequency limit; 100 kHz is ultrasound, above every "
                                 "structural mode a micro-vibration model holds"}


def _optional(value: Any) -> Any:
    return OMIT if value is None else float(value)


CRITERIA = Table("criteria", (
    Key("axial_rotation_min_hz", default=default_of(CriteriaSettings, "axial_rotation_min_hz"),
        lo=0.0, doc="the axial rotation mode's lowest frequency (the control torques pass); "
        "0: no limit",
        write=lambda c: float(c.axial_rotation_min_hz), **_HZ),
    Key("first_six_max_hz", default=None, lo=0.0, lo_open=True,
        default_doc="sqrt(2)/120 x R1", doc="the six isolation modes' highest frequency",
        write=lambda c: _optional(c.first_six_max_hz), **_HZ),
    Key("seventh_min_hz", default=None, lo=0.0, lo_open=True, default_doc="R2/60",
        doc="the seventh mode's lowest frequency (a model with more than six dofs)",
        write=lambda c: _optional(c.seventh_min_hz), **_HZ),
    Key("apply_to", kind="other", default=(), default_doc="every model evaluated",
        allowed="a list of distinct names out of " + ", ".join(f"`{m}`" for m in
                                                               CRITERIA_MODELS),
        rule="it must select a model the run evaluated, else the run ends with one line "
             "naming the key and the models it has",
        doc="the models whose criteria the verdict counts (below)",
        write=lambda c: list(c.apply_to) if c.apply_to else OMIT),
), doc="the design criteria (section 3.1)")

ANALYSIS = Table("analysis", (
    Key("n_speeds", kind="whole", default=default_of(AnalysisSettings, "n_speeds"), lo=10,
        hi=limit("MAX_SPEEDS"), reason="the tracked Campbell diagram holds every "
        "eigenvector at every speed", doc="speeds of the sweeps",
        write=lambda s: s.n_speeds),
    Key("harmonic_orders", kind="orders", default=default_of(AnalysisSettings,
                                                             "harmonic_orders"),
        lo=limit("MIN_HARMONIC_ORDER"), hi=limit("MAX_HARMONIC_ORDER"),
        size=limit("MAX_HARMONIC_ORDERS"),
        allowed="1 .. 10 orders (`MAX_HARMONIC_ORDERS`), each 0.01 .. 20, whole or "
                "fractional (`[1, 2.9]`), no repeats",
        reason="each order is one crossing search over the Campbell diagram; the orders "
               "of a harmonic table are added to these (bounded by its `MAX_HARMONICS` "
               "rows, [disturbances.md](disturbances.md))",
        doc="orders k of the lines omega = k Omega searched for critical speeds",
        write=lambda s: list(s.harmonic_orders)),
    Key("campbell_max_rpm", unit="rpm", default=None, lo=0.0, lo_open=True,
        hi=limit("MAX_SPEED_RPM"), why="above any built flywheel",
        rule=">= the top of the working range", reason="the criteria need the whole range",
        default_doc="1.1 x the largest working speed", doc="the sweeps' top speed",
        write=lambda s: _optional(s.campbell_max_rpm)),
), doc="the speed sweeps")


def _harmonic_rows(design: Any) -> Any:
    """The design's harmonic table in the inline form, coefficients in kg m, kg m^2."""
    from wheeliso.disturbance import HarmonicTable

    tables = [d for d in design.disturbances if isinstance(d, HarmonicTable)]
    if not tables:  # a design file holds one table ([disturbance]); CSV rows come inline
        return OMIT
    table = tables[0]
    unit = {"radial_force": "kg_m", "axial_force": "kg_m", "radial_torque": "kg_m2"}
    rows = []
    for i, h in enumerate(table.orders):
        row: dict[str, Any] = {"harmonic": float(h)}
        for q in table.loads:
            row[f"{q}_{unit[q]}"] = float(getattr(table, q)[i])
            row[f"{q}_phase_deg"] = in_unit(to_deg(getattr(table, f"{q}_phase")[i]))
        rows.append(row)
    return rows


def _psd_rows(design: Any) -> Any:
    """The broadband PSD rows inline (SI units), from the design's spectrum settings."""
    psd = None if design.spectrum is None else design.spectrum.broadband
    if psd is None:
        return OMIT
    cols = [psd_column(c) for c in psd.components]
    return [{"frequency_hz": f, **{c: col[i] for c, col in zip(cols, psd.psd, strict=True)}}
            for i, f in enumerate(psd.frequencies_hz)]


def _psd_speed(design: Any) -> Any:
    s = design.spectrum
    if s is None or s.broadband is None or s.broadband_speed is None:
        return OMIT
    return in_unit(to_rpm(s.broadband_speed))


DISTURBANCE = Table("disturbance", (
    Key("harmonics_csv", kind="other", default=None, allowed="a CSV file, relative to the "
        "design file (docs/disturbances.md)", doc="a harmonic table beside the imbalance",
        unwritten="written as `[[disturbance.harmonics]]` rows"),
    Key("harmonics", kind="other", default=None, allowed="`[[disturbance.harmonics]]` rows, "
        "the CSV's columns", doc="the harmonic table inline", write=_harmonic_rows),
    Key("broadband_psd_csv", kind="other", default=None, allowed="a CSV file, relative to "
        "the design file", doc="a broadband PSD (asks for the spectra)",
        unwritten="written as `[[disturbance.broadband_psd]]` rows"),
    Key("broadband_psd", kind="other", default=None, allowed="`[[disturbance.broadband_psd]]`"
        " rows, the CSV's columns", doc="the broadband PSD inline", write=_psd_rows),
    Key("broadband_speed_rpm", unit="rpm", default=None, allowed="within "
        "`wheel.speed_range_rpm`; needs a broadband PSD",
        reason="the spin speed at which the PSD applies (gyroscopic term)",
        default_doc="the working speed of largest abs speed",
        doc="the speed the PSD was measured at (needs a PSD)", write=_psd_speed),
), doc="disturbances beside the imbalance (docs/disturbances.md)")


def _histogram(source: Any) -> Any:
    """The speed distribution when it is not the default (uniform over the working range;
    a uniform one over another range is written as a histogram)."""
    settings, wheel = source
    dist = settings.distribution
    if dist is None or dist == SpeedDistribution.uniform(wheel.speed_range):
        return None
    return dist


SPECTRUM = Table("spectrum", (
    Key("n_frequencies", kind="whole", default=DEFAULT_N_FREQUENCIES, lo=10,
        hi=limit("MAX_SPECTRUM_FREQUENCIES"), why="rows of spectra.csv; broadband solves",
        reason="`spectra.csv` has a row per frequency, source and mount; each broadband "
               "frequency is one solve per input", doc="points of the frequency grid",
        write=lambda src: src[0].n_frequencies),
    Key("speed_distribution", kind="choice", default="uniform",
        choices=("uniform", "histogram"), doc="the wheel's time at each speed: uniform over "
        "the working range, or a histogram",
        write=lambda src: "uniform" if _histogram(src) is None else "histogram"),
    Key("speed_bin_edges_rpm", kind="other", unit="rpm", default=None,
        size=limit("MAX_SPEED_BINS"), allowed="2 .. 1001 strictly increasing edges (<= 1000 "
        "bins) within `wheel.speed_range_rpm`; only with `\"histogram\"`",
        reason="every edge is a node of each disturbance's speed grid; a speed profile "
               "needs tens of bins", doc="the histogram's bins",
        write=lambda src: (OMIT if (d := _histogram(src)) is None
                           else [in_unit(to_rpm(e)) for e in d.edges])),
    Key("speed_bin_weights", kind="other", default=None, hi=limit("MAX_SPEED_BIN_WEIGHT"),
        allowed="one per bin, each 0 .. 1e15, not all zero; only with `\"histogram\"`",
        reason="relative time (1e15 s is 30 million years); keeps the sum of 1000 weights "
               "finite (1e308 overflowed it)",
        doc="relative time in each bin (normalised)",
        write=lambda src: OMIT if (d := _histogram(src)) is None else list(d.weights)),
), doc="the spectra at O (docs/disturbances.md)")

_RUN_UP_FILE = "analysis/run_up.py"
_SPEED: dict[str, Any] = {"unit": "rpm", "allowed": "abs <= 100 000 rpm (`MAX_SPEED_RPM`), "
                          ">= 0 for an MWA", "doc": "a linear ramp: all three keys",
                          "default_doc": "required in a ramp"}


def _ramp(i: int, convert: Any) -> Any:
    def write(ru: Any) -> Any:
        p = ru.profile
        return convert(p.speeds[i] if i < 2 else p.times[1]) if p.is_ramp else OMIT
    return write


def _inline(values: Any) -> Any:
    return lambda ru: OMIT if ru.profile.is_ramp else values(ru.profile)


RUN_UP = Table("run_up", (
    Key("from_rpm", write=_ramp(0, lambda w: in_unit(to_rpm(w))), **_SPEED),
    Key("to_rpm", write=_ramp(1, lambda w: in_unit(to_rpm(w))), **_SPEED),
    Key("duration_s", unit="s", lo=0.0, lo_open=True, doc="the ramp's duration",
        default_doc="required in a ramp",
        reason="a ramp takes time",
        write=_ramp(2, float)),
    Key("profile_time_s", kind="other", default=None, unit="s",
        allowed="2 .. 10 000 strictly increasing times (`MAX_PROFILE_ROWS`)",
        reason="a profile is a function of time",
        doc="a piecewise-linear profile inline: both keys",
        write=_inline(lambda p: floats(p.times))),
    Key("profile_speed_rpm", kind="other", default=None, unit="rpm",
        allowed="one speed per time, as `from_rpm`",
        doc="a piecewise-linear profile inline: both keys",
        write=_inline(lambda p: [in_unit(to_rpm(w)) for w in p.speeds])),
    Key("profile_csv", kind="other", default=None, allowed="a CSV file `time_s, speed_rpm`, "
        "relative to the design file", doc="a piecewise-linear profile from a file",
        unwritten="written inline (profile_time_s, profile_speed_rpm)"),
    Key("samples_per_period", kind="whole", default=_run_up.DEFAULT_SAMPLES_PER_PERIOD,
        lo=Limit("MIN_SAMPLES_PER_PERIOD", _run_up.MIN_SAMPLES_PER_PERIOD, _RUN_UP_FILE),
        hi=Limit("MAX_SAMPLES_PER_PERIOD", _run_up.MAX_SAMPLES_PER_PERIOD, _RUN_UP_FILE),
        why="samples per period of the highest excitation frequency",
        reason="8 still draws a sinusoid; the step error falls 4-fold per doubling",
        doc="time steps per period of the highest excitation frequency",
        write=lambda ru: ru.samples_per_period),
    Key("initial_state", kind="choice", default="steady", choices=_run_up.INITIAL_STATES,
        doc="steady: the wheel ran at the first speed before; rest",
        write=lambda ru: ru.initial),
), doc="a run-up or run-down transient (docs/disturbances.md)")
