"""Hostile design files and arguments: one line naming the key, exit 2, nothing written.

Each case is a small mutation of a shipped design (the built-in default, the platform
example, the intelligent-platform example), a raw file, a path that is not a design file
or a bad command-line argument. Every case pins: exit status 2; stderr is exactly one line
``wheeliso: error: ...`` holding the case's expected substring (the design-file key, or
``--speed``); no traceback (an uncaught exception fails the test); the ``--out`` folder,
which holds a user's file, is untouched. The bounds are documented in docs/input.md.
"""

from __future__ import annotations

import json
import math
import os
import tomllib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest

from wheeliso.cli import main

ROOT = Path(__file__).resolve().parents[2]
BASES = {
    "default": ROOT / "src" / "wheeliso" / "data" / "zhou_li_2012.toml",
    "platform": ROOT / "examples" / "zhou_li_2012_platform.toml",
    "intelligent": ROOT / "examples" / "zhou_li_2012_intelligent.toml",
    "general": ROOT / "examples" / "three_fold_platform.toml",
}
NAN, INF = math.nan, math.inf


# ---------------------------------------------------------------------------- TOML writer
def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)  # a TOML basic string (\uXXXX escapes are TOML too)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


def to_toml(data: dict[str, Any]) -> str:
    """A TOML document: top-level values, then one [table] per dict (nested as inline)."""
    lines = [f"{k} = {_value(v)}" for k, v in data.items() if not isinstance(v, dict)]
    for k, v in data.items():
        if isinstance(v, dict):
            lines += ["", f"[{k}]"] + [f"{kk} = {_value(x)}" for kk, x in v.items()]
    return "\n".join(lines) + "\n"


def test_writer_round_trips_the_shipped_designs():
    for path in BASES.values():
        data = tomllib.loads(path.read_text())
        assert tomllib.loads(to_toml(data)) == data


# ---------------------------------------------------------------------------- cases
@dataclass(frozen=True)
class Case:
    """One hostile input: how to make the design path, the extra arguments, the key."""

    id: str
    expect: str
    make: Callable[[Path], Path]
    args: tuple[str, ...] = ()
    skip_as_root: bool = field(default=False)


def _design(base: str, edit: Callable[[dict[str, Any]], None]) -> Callable[[Path], Path]:
    def make(tmp: Path) -> Path:
        data = tomllib.loads(BASES[base].read_text())
        edit(data)
        p = tmp / "design.toml"
        p.write_text(to_toml(data), encoding="utf-8")
        return p
    return make


def _set(dotted: str, value: Any) -> Callable[[dict[str, Any]], None]:
    def edit(data: dict[str, Any]) -> None:
        *tables, key = dotted.split(".")
        t = data
        for name in tables:
            t = t.setdefault(name, {})
        t[key] = value
    return edit


def _del(dotted: str) -> Callable[[dict[str, Any]], None]:
    def edit(data: dict[str, Any]) -> None:
        *tables, key = dotted.split(".")
        t = data
        for name in tables:
            t = t[name]
        del t[key]
    return edit


def _all(*edits: Callable[[dict[str, Any]], None]) -> Callable[[dict[str, Any]], None]:
    def edit(data: dict[str, Any]) -> None:
        for e in edits:
            e(data)
    return edit


def _raw(content: bytes) -> Callable[[Path], Path]:
    def make(tmp: Path) -> Path:
        p = tmp / "design.toml"
        p.write_bytes(content)
        return p
    return make


def _text(base: str, old: str, new: str) -> Callable[[Path], Path]:
    def make(tmp: Path) -> Path:
        text = BASES[base].read_text()
        assert old in text
        p = tmp / "design.toml"
        p.write_text(text.replace(old, new, 1), encoding="utf-8")
        return p
    return make


def _folder(tmp: Path) -> Path:
    (tmp / "a_folder.toml").mkdir()
    return tmp / "a_folder.toml"


def _dangling(tmp: Path) -> Path:
    (tmp / "link.toml").symlink_to(tmp / "gone.toml")
    return tmp / "link.toml"


def _loop(tmp: Path) -> Path:
    (tmp / "a.toml").symlink_to(tmp / "b.toml")
    (tmp / "b.toml").symlink_to(tmp / "a.toml")
    return tmp / "a.toml"


def _unreadable(tmp: Path) -> Path:
    p = tmp / "secret.toml"
    p.write_text(BASES["default"].read_text())
    p.chmod(0)
    return p


def _missing(tmp: Path) -> Path:
    return tmp / "no_such_design.toml"


CASES: list[Case] = []


def case(id: str, expect: str, make: Callable[[Path], Path], *args: str,
         skip_as_root: bool = False) -> None:
    CASES.append(Case(id, expect, make, tuple(args), skip_as_root))


def cset(base: str, dotted: str, value: Any, expect: str | None = None, tag: str = "") -> None:
    """A case that sets one key; the expected substring defaults to the key itself."""
    case(f"{base}:{dotted}={tag or value!r}", expect or dotted, _design(base, _set(dotted, value)))


# --- non-finite numbers anywhere (TOML has nan and inf) -----------------------------------
DEFAULT_NUMBERS = [
    "wheel.flywheel_mass_kg", "wheel.base_mass_kg", "wheel.static_imbalance_g_cm",
    "wheel.static_imbalance_phase_deg", "wheel.dynamic_imbalance_g_cm2",
    "wheel.dynamic_imbalance_phase_deg", "support.h_AS_m", "support.h_AF_m",
    "support.h_AO_m", "support.damping_beta_s", "criteria.first_six_max_hz",
    "criteria.seventh_min_hz", "criteria.axial_rotation_min_hz", "analysis.campbell_max_rpm",
]
for key in DEFAULT_NUMBERS:
    for bad in (NAN, INF, -INF):
        cset("default", key, bad)
for key, n in (("wheel.flywheel_inertia_kg_m2", 3), ("wheel.base_inertia_kg_m2", 3),
               ("wheel.speed_range_rpm", 2), ("support.stiffness_N_per_m", 3),
               ("support.rotational_stiffness_N_m_per_rad", 3)):
    cset("default", key, [NAN] * n, tag="[nan...]")
    cset("default", key, [1.0] * (n - 1) + [INF], tag="[..., inf]")
PLATFORM_NUMBERS = [
    "platform.lh1_m", "platform.lv1_m", "platform.lh2_m", "platform.lv2_m", "platform.lh3_m",
    "platform.lh4_m", "platform.strip_width_m", "platform.strip_thickness_m",
    "platform.youngs_modulus_Pa", "platform.shear_modulus_Pa", "platform.density_kg_m3",
    "platform.h_AF_m", "platform.h_AO_m", "platform.rayleigh_alpha_per_s",
    "platform.rayleigh_beta_s", "platform.modal_basis_tolerance",
]
for key in PLATFORM_NUMBERS:
    cset("platform", key, NAN)
for key in PLATFORM_NUMBERS[::3]:
    cset("platform", key, INF)
CONTROL_NUMBERS = [
    "control.gain", "control.amplifier_constant_ohm", "control.sensor_thickness_m",
    "control.actuator_thickness_m", "control.speed_rpm", "control.gain_study_max",
    "control.imbalance_duration_s", "control.harmonic_duration_s",
    "control.harmonic_amplitude_N", "control.impulse_speed_rpm", "control.impulse_amplitude_N",
    "control.impulse_width_s", "control.impulse_duration_s",
]
for key in CONTROL_NUMBERS:
    cset("intelligent", key, NAN)
cset("intelligent", "control.gain", -INF)

# --- zero, negative and out-of-range physical values --------------------------------------
for key, bad in (("wheel.flywheel_mass_kg", 0.0), ("wheel.flywheel_mass_kg", -4.0),
                 ("wheel.base_mass_kg", -2.0), ("wheel.static_imbalance_g_cm", -1.8),
                 ("wheel.dynamic_imbalance_g_cm2", -3.6), ("support.h_AF_m", -1.0),
                 ("support.h_AO_m", 0.0), ("support.h_AO_m", -0.055),
                 ("support.damping_beta_s", -1e-4), ("criteria.first_six_max_hz", -25.0),
                 ("criteria.first_six_max_hz", 0.0), ("criteria.seventh_min_hz", 0.0),
                 ("criteria.seventh_min_hz", -100.0), ("criteria.axial_rotation_min_hz", -8.0),
                 ("analysis.campbell_max_rpm", 0.0), ("analysis.campbell_max_rpm", -6600.0),
                 ("wheel.flywheel_inertia_kg_m2", [0.0, 0.021, 0.04]),
                 ("wheel.base_inertia_kg_m2", [0.014, -0.014, 0.02]),
                 ("support.stiffness_N_per_m", [42816.0, 42816.0, 0.0]),
                 ("support.rotational_stiffness_N_m_per_rad", [-112.0, 112.0, 208.0])):
    cset("default", key, bad)
case("default:explicit damping < 0", "support.damping_N_s_per_m",
     _design("default", _all(_del("support.damping_beta_s"),
                             _set("support.damping_N_s_per_m", [-1.0, 1.0, 1.0]),
                             _set("support.rotational_damping_N_m_s_per_rad",
                                  [0.0, 0.0, 0.0]))))
for name in ("lh1", "lv1", "lh2", "lv2", "lh3", "lh4"):
    cset("platform", f"platform.{name}_m", 0.0)
for key, bad in (("platform.strip_width_m", -0.01), ("platform.strip_thickness_m", 0.0),
                 ("platform.youngs_modulus_Pa", -2.1e11), ("platform.shear_modulus_Pa", 0.0),
                 ("platform.density_kg_m3", 0.0), ("platform.density_kg_m3", -7850.0),
                 ("platform.h_AO_m", 0.0), ("platform.h_AF_m", -0.02),
                 ("platform.rayleigh_alpha_per_s", -1e-4), ("platform.rayleigh_beta_s", -1e-4),
                 ("platform.modal_basis_tolerance", 0.0), ("platform.modal_basis_tolerance", 0.5),
                 ("platform.strip_thickness_m", 1e-9)):
    cset("platform", key, bad)
for key, bad in (("control.amplifier_constant_ohm", 0.0), ("control.sensor_thickness_m", -2.5e-4),
                 ("control.actuator_thickness_m", 0.0), ("control.imbalance_duration_s", 0.0),
                 ("control.harmonic_duration_s", -30.0), ("control.harmonic_amplitude_N", -0.5),
                 ("control.impulse_amplitude_N", 0.0), ("control.impulse_width_s", 0.0),
                 ("control.impulse_duration_s", -5.0), ("control.gain_study_max", 0.0),
                 ("control.speed_rpm", 0.0)):
    cset("intelligent", key, bad)

# --- resource and physical upper bounds ----------------------------------------------------
for key, bad in (("wheel.static_imbalance_g_cm", 1e300), ("wheel.static_imbalance_g_cm", 1e5),
                 ("wheel.dynamic_imbalance_g_cm2", 1e300),
                 ("wheel.static_imbalance_phase_deg", 1e300),
                 ("wheel.dynamic_imbalance_phase_deg", -720.0),
                 ("analysis.campbell_max_rpm", 1e12), ("wheel.speed_range_rpm", [0.0, 1e7]),
                 ("wheel.flywheel_mass_kg", 1e300), ("wheel.base_mass_kg", 10**400),
                 ("wheel.flywheel_inertia_kg_m2", [1e300, 1e300, 1e300]),
                 ("support.stiffness_N_per_m", [1e300, 1e300, 1e300]),
                 ("support.rotational_stiffness_N_m_per_rad", [1e11, 112.0, 208.0]),
                 ("support.h_AO_m", 1e300), ("support.h_AF_m", 55.0),
                 ("support.damping_beta_s", 1e3), ("analysis.n_speeds", 10**30),
                 ("analysis.n_speeds", 9), ("analysis.harmonic_orders", list(range(1, 12))),
                 ("analysis.harmonic_orders", [21]), ("analysis.harmonic_orders", [0]),
                 ("analysis.harmonic_orders", [1, 1]), ("analysis.harmonic_orders", []),
                 ("analysis.harmonic_orders", [-0.5]), ("analysis.harmonic_orders", [20.5])):
    cset("default", key, bad)
case("default:explicit damping 1e300", "support.rotational_damping_N_m_s_per_rad",
     _design("default", _all(_del("support.damping_beta_s"),
                             _set("support.damping_N_s_per_m", [1.0, 1.0, 1.0]),
                             _set("support.rotational_damping_N_m_s_per_rad",
                                  [1e300, 0.0, 0.0]))))
for key, bad in (("platform.elements_per_segment", 5000),
                 ("platform.elements_per_segment", 65), ("platform.n_beams", 2),
                 ("platform.n_beams", 1), ("platform.n_beams", 1000),
                 ("platform.lh1_m", 1e300), ("platform.lv1_m", 50.0),
                 ("platform.youngs_modulus_Pa", 1e300), ("platform.density_kg_m3", 1e300),
                 ("platform.rayleigh_alpha_per_s", 1e6), ("platform.rayleigh_beta_s", 10.0)):
    cset("platform", key, bad)
# past MAX_FE_ELEMENTS = 16384 (the template reaches 32 x 5 x 64 = 10240 at most): 13
# beams of 20 segments at 64 elements each, 16640
case("general:13 beams x 20 segments x 64 elements", "platform.elements_per_segment",
     _design("general", _all(
         _set("platform.beam_angles_deg", [360.0 * k / 13 for k in range(13)]),
         _set("platform.hub_radius_mm", 200.0), _set("platform.elements_per_segment", 64),
         _set("platform.fold.segment", [{"direction": d, "length_mm": 5.0}
                                        for d in ("out", "down", "out", "up") * 5]))))
case("platform:every mode overdamped", "platform.rayleigh_alpha_per_s",
     _design("platform", _all(_set("platform.rayleigh_alpha_per_s", 100.0),
                              _set("platform.rayleigh_beta_s", 0.02))))
for key, bad in (("control.gain_study_points", 10_000_000), ("control.gain_study_points", 1),
                 ("control.n_modes", 5), ("control.n_modes", 100_000),
                 ("control.sensor_thickness_m", 1.0), ("control.actuator_thickness_m", 0.01),
                 ("control.impulse_duration_s", 1e6), ("control.imbalance_duration_s", 1e9),
                 ("control.harmonic_amplitude_N", 1e300),
                 ("control.amplifier_constant_ohm", 1e300),
                 ("control.gain", 1e300), ("control.gain_study_max", 1e300),
                 ("control.speed_rpm", 1e12), ("control.impulse_speed_rpm", -1e9),
                 ("control.impulse_width_s", 3e-4), ("control.impulse_width_s", 5.0),
                 ("control.laminated_segments", [6]), ("control.laminated_segments", [2, 2]),
                 ("control.laminated_beams", [4]), ("control.laminated_beams", [0, 0]),
                 ("control.laminated_beams", [])):
    cset("intelligent", key, bad)

# --- physics that cannot be --------------------------------------------------------------
cset("default", "support.h_AS_m", 0.06, "S below the mounting plane O")  # h_AO = 0.055
cset("default", "support.h_AS_m", -0.03, "support.h_AS_m")  # above the wheel CoM
cset("default", "wheel.speed_range_rpm", [-3600.0, 3600.0], "an MWA spins in one direction")
cset("default", "wheel.speed_range_rpm", [6000.0, 3600.0], "wheel.speed_range_rpm")
cset("default", "wheel.speed_range_rpm", [3600.0, 3600.0], "wheel.speed_range_rpm", "empty")
cset("default", "wheel.base_inertia_kg_m2", [0.01, 0.01, 0.05], "wheel.base_inertia_kg_m2",
     "triangle")
cset("default", "analysis.campbell_max_rpm", 100.0, "analysis.campbell_max_rpm", "below R2")
cset("platform", "platform.shear_modulus_Pa", 6.0e10, "platform.shear_modulus_Pa", "nu=0.75")
cset("platform", "platform.strip_thickness_m", 0.02, "platform.strip_width_m")
cset("platform", "platform.h_AO_m", 0.03, "platform.h_AO_m", "O above the folds")
cset("platform", "platform.n_beams", 16, "platform.n_beams", "clash")
case("default:every mode overdamped (stiff, damped support)", "support.damping_beta_s",
     _design("default", _all(_set("support.damping_beta_s", 0.9),
                             _set("support.stiffness_N_per_m", [1e12, 1e12, 1e12]),
                             _set("support.rotational_stiffness_N_m_per_rad",
                                  [1e10, 1e10, 1e10]))))
case("platform:MWA control speed < 0", "control.speed_rpm",
     _design("platform", _set("control", {"speed_rpm": -681.0})))

# --- wrong types and shapes --------------------------------------------------------------
for key, bad in (("wheel.flywheel_mass_kg", "4.0"), ("wheel.flywheel_mass_kg", True),
                 ("wheel.flywheel_mass_kg", [4.0]), ("wheel.flywheel_mass_kg", {"kg": 4.0}),
                 ("wheel.flywheel_inertia_kg_m2", "0.021"),
                 ("wheel.flywheel_inertia_kg_m2", {"x": 0.021}),
                 ("wheel.flywheel_inertia_kg_m2", [[0.021, 0.021, 0.04]]),
                 ("wheel.flywheel_inertia_kg_m2", [0.021, 0.021]),
                 ("wheel.base_inertia_kg_m2", [0.014, "0.014", 0.02]),
                 ("wheel.speed_range_rpm", 3600.0), ("wheel.speed_range_rpm", [3600.0]),
                 ("wheel.speed_range_rpm", [True, 6000]), ("wheel.kind", "mwa"),
                 ("wheel.kind", 1), ("wheel.kind", ["MWA"]), ("support.h_AS_m", "0.0223"),
                 ("support.stiffness_N_per_m", {"kx": 1.0}), ("support.damping_beta_s", False),
                 ("criteria.first_six_max_hz", "25 Hz"), ("analysis.n_speeds", 1321.0),
                 ("analysis.n_speeds", True), ("analysis.harmonic_orders", 1),
                 ("analysis.harmonic_orders", {"k": 1}), ("analysis.harmonic_orders", ["1.5"]),
                 ("analysis.harmonic_orders", [True]),
                 ("analysis.harmonic_orders", [[1]]), ("analysis.campbell_max_rpm", "max"),
                 ("criteria.apply_to", "rigid_wheel"), ("criteria.apply_to", ["rigid"]),
                 ("criteria.apply_to", ["rigid_wheel", "rigid_wheel"]),
                 ("criteria.apply_to", [1]), ("criteria.apply_to", {"rigid_wheel": True})):
    cset("default", key, bad)
# a model the run does not evaluate the criteria on: refused, naming the key, not an empty
# verdict that passes
cset("default", "criteria.apply_to", ["fe_platform"])
for key, bad, expect in (("schema_version", True, "schema_version"),
                         ("schema_version", 1.0, "schema_version"),
                         ("schema_version", "1", "schema_version"),
                         ("schema_version", 2, "schema_version"),
                         ("name", 5, "name"), ("name", "", "name"),
                         ("name", "x" * 500, "name"), ("name", "two\nlines", "name"),
                         ("compare_with_paper", "yes", "compare_with_paper"),
                         ("wheel", 5, "[wheel]"), ("wheel", [1, 2], "[wheel]"),
                         ("support", "soft", "[support]"), ("criteria", [], "[criteria]"),
                         ("analysis", 1, "[analysis]"), ("colour", "blue", "colour"),
                         ("wheel.colour", "blue", "wheel.colour"),
                         ("wheel.static_imbalance_kg_m", 1.8e-5, "static_imbalance_g_cm"),
                         ("control", {"gain": 1.0}, "[control] needs a [platform]")):
    cset("default", key, bad, expect)
for dotted, expect in (("schema_version", "missing key schema_version"),
                       ("wheel", "missing table [wheel]"), ("support", "missing table [support]"),
                       ("wheel.flywheel_mass_kg", "missing key wheel.flywheel_mass_kg"),
                       ("wheel.speed_range_rpm", "missing key wheel.speed_range_rpm"),
                       ("support.h_AS_m", "missing key support.h_AS_m")):
    case(f"default:missing {dotted}", expect, _design("default", _del(dotted)))
case("default:support and beta and explicit damping", "support.damping_beta_s",
     _design("default", _set("support.damping_N_s_per_m", [1.0, 1.0, 1.0])))
case("platform:support and platform", "[support]",
     _design("platform", _set("support", {"h_AS_m": 0.02})))
for key, bad in (("platform.layout", "zigzag"), ("platform.layout", 3),
                 ("platform.width_orientation", "diagonal"),
                 ("platform.shear_deformation", "no"), ("platform.include_beam_mass", 1),
                 ("platform.elements_per_segment", 4.0), ("platform.elements_per_segment", 0),
                 ("platform.n_beams", True), ("platform.lh1_m", "20 mm"),
                 ("platform.youngs_modulus_Pa", [2.1e11])):
    cset("platform", key, bad)
for key, bad in (("control.laminated_segments", "2, 4"), ("control.laminated_segments", [[2]]),
                 ("control.laminated_segments", [2.0]), ("control.loops", 1),
                 ("control.loops", "star"), ("control.material", 7),
                 ("control.material", "unobtainium"), ("control.n_modes", 24.5),
                 ("control.gain", "high"), ("control.gain_study_points", [26])):
    cset("intelligent", key, bad)

# --- files that are not UTF-8 TOML, and paths that are not design files --------------------
DEFAULT_TEXT = BASES["default"].read_text()
case("file:binary", "must be UTF-8 TOML", _raw(bytes(range(256)) * 4))
case("file:latin-1", "must be UTF-8 TOML",
     _raw(DEFAULT_TEXT.replace('name = "Zhou', 'name = "Zhöu').encode("latin-1")))
case("file:utf-16", "must be UTF-8 TOML", _raw(DEFAULT_TEXT.encode("utf-16")))
case("file:utf-16-le", "must be UTF-8 TOML", _raw(DEFAULT_TEXT.encode("utf-16-le")))
case("file:empty", "missing key schema_version", _raw(b""))
case("file:invalid toml", "not valid TOML", _raw(b"schema_version = = 1\n"))
case("file:duplicate key", "not valid TOML", _raw(DEFAULT_TEXT.encode() + b"\nn_speeds = 5\n"))
case("file:unterminated string", "not valid TOML",
     _text("default", 'kind = "MWA"', 'kind = "MWA'))
case("file:raw nan in text", "wheel.flywheel_mass_kg",
     _text("default", "flywheel_mass_kg = 4.0", "flywheel_mass_kg = -nan"))
case("file:folder", "is a folder, not a design file", _folder)
case("file:dangling symlink", "is a symbolic link; wheeliso reads no link", _dangling)
case("file:symlink loop", "is a symbolic link; wheeliso reads no link", _loop)
case("file:missing", "does not exist", _missing)
case("file:unreadable", "permission denied", _unreadable, skip_as_root=True)

# --- command-line arguments --------------------------------------------------------------
_default = _design("default", lambda d: None)
case("cli:--speed -681 (MWA)", "--speed", _default, "--speed", "-681")
case("cli:--speed 1e30", "--speed", _default, "--speed", "1e30")
case("cli:--speed nan", "--speed", _default, "--speed", "nan")
case("cli:--speed inf", "--speed", _default, "--speed", "inf")
case("cli:--speed=-inf", "--speed", _default, "--speed=-inf")
case("cli:--speed 0 (control)", "--speed", _design("intelligent", lambda d: None),
     "--speed", "0")


def test_there_are_enough_distinct_cases():
    ids = [c.id for c in CASES]
    assert len(set(ids)) == len(ids)
    assert len(ids) >= 170


@pytest.mark.parametrize("c", CASES, ids=[c.id for c in CASES])
def test_hostile_input_is_one_line_naming_the_key(c: Case, tmp_path: Path, capsys):
    if c.skip_as_root and hasattr(os, "geteuid") and os.geteuid() == 0:
        pytest.skip("root reads any file")
    src = tmp_path / "in"
    src.mkdir()
    cfg = c.make(src)
    out = tmp_path / "out"
    out.mkdir()
    (out / "mine.txt").write_bytes(b"the user's own file\n")
    capsys.readouterr()
    status = main(["analyze", str(cfg), "--out", str(out), "--quiet", *c.args])
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert status == 2, captured
    assert len(lines) == 1, lines
    assert lines[0].startswith("wheeliso: error: ")
    assert c.expect in lines[0]
    assert "Traceback" not in captured.err + captured.out
    assert sorted(p.name for p in out.iterdir()) == ["mine.txt"]
    assert (out / "mine.txt").read_bytes() == b"the user's own file\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["in", "out"]  # no staging left
