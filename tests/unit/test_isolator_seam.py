"""The isolator seam (issue 24 section 1): one protocol, one registry row per isolator.

* the registry lists the three built-in isolators, each row named by its class's ``kind``;
* no module outside an isolator's own tests ``isinstance`` on an isolator class (a scan
  of ``src/``, itself checked on planted text so it cannot pass by finding nothing);
* each of the three example design files reads, writes back as resolved and reads back
  to the same platform design (parse -> write back -> parse, equal), by the same row.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from wheeliso.errors import InputError
from wheeliso.fe.fold import GeneralPlatform
from wheeliso.fe.folded_beam import FoldedBeamPlatform
from wheeliso.fe.mesh_platform import MeshPlatform
from wheeliso.io.designfile.config import load_design, parse_design
from wheeliso.io.designfile.isolators import ISOLATORS, format_of, parse_isolator
from wheeliso.io.designfile.provenance import resolved_design

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "src" / "wheeliso"
EXAMPLES = ROOT / "examples"

#: Each isolator class and the one module allowed to test for it (its own).
OWN_MODULE = {
    "FoldedBeamPlatform": "fe/folded_beam.py",
    "GeneralPlatform": "fe/fold.py",
    "MeshPlatform": "fe/mesh_platform.py",
}

#: The example design file of each built-in isolator.
EXAMPLE_OF = {
    "folded_beam": "zhou_li_2012_platform.toml",
    "general": "three_fold_platform.toml",
    "mesh": "zhou_li_2012_from_bdf.toml",
}

_ISINSTANCE = re.compile(r"isinstance\(([^()]*(?:\([^()]*\)[^()]*)*)\)", re.S)


def isinstance_tests(text: str) -> list[str]:
    """The isolator class names tested by ``isinstance(...)`` calls in ``text``."""
    names = "|".join(OWN_MODULE)
    return [m for call in _ISINSTANCE.findall(text)
            for m in re.findall(rf"\b({names})\b", call)]


def test_the_registry_lists_the_three_built_in_isolators_by_their_kind() -> None:
    assert list(ISOLATORS)[:3] == ["folded_beam", "general", "mesh"]
    for cls in (FoldedBeamPlatform, GeneralPlatform, MeshPlatform):
        assert ISOLATORS[cls.kind].name == cls.kind


def test_the_scan_finds_a_planted_isinstance() -> None:
    planted = ("x = 1\nif isinstance(p, FoldedBeamPlatform | GeneralPlatform):\n"
               "    pass\nok = isinstance(\n    q, (int, MeshPlatform))\n"
               "isinstance(m, FrameMesh)\n")
    assert isinstance_tests(planted) == ["FoldedBeamPlatform", "GeneralPlatform",
                                         "MeshPlatform"]


def test_no_isinstance_on_isolator_classes_outside_their_own_modules() -> None:
    found = []
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).as_posix()
        for name in isinstance_tests(path.read_text("utf-8")):
            if OWN_MODULE[name] != rel:
                found.append(f"{rel}: isinstance on {name}")
    assert found == []


@pytest.mark.parametrize("kind", sorted(EXAMPLE_OF))
def test_each_example_platform_reads_writes_back_and_reads_back_equal(kind: str) -> None:
    design, settings = load_design(EXAMPLES / EXAMPLE_OF[kind])
    pd = design.platform
    assert pd is not None and pd.platform.kind == kind
    record = resolved_design(design, settings)["platform"]
    again = parse_isolator(record)  # the mesh row records the deck's absolute path
    assert again.platform.kind == kind and format_of(again.platform) is ISOLATORS[kind]
    assert again == pd
    # the whole resolved design reads back too, to the same platform design
    design2, _ = parse_design(resolved_design(design, settings))
    assert design2.platform == pd


def test_an_explicit_isolator_key_selects_the_same_row_as_the_keys() -> None:
    design, settings = load_design(EXAMPLES / EXAMPLE_OF["general"])
    record = resolved_design(design, settings)["platform"]
    assert parse_isolator({**record, "isolator": "general"}) == design.platform
    with pytest.raises(InputError, match=r"platform\.isolator = 'folded_beam', but .* "
                                         r"'general' isolator"):
        parse_isolator({**record, "isolator": "folded_beam"})
    with pytest.raises(InputError, match=r"platform\.isolator = 'spring' is not a known "
                                         r"isolator; known: 'folded_beam', 'general', 'mesh'"):
        parse_isolator({**record, "isolator": "spring"})


def test_an_unregistered_isolator_is_neither_a_mesh_nor_written_back_as_a_folded_beam(
) -> None:
    from dataclasses import dataclass, replace

    from wheeliso.fe.stiffness import effective_stiffness

    @dataclass(frozen=True)
    class Unknown:
        kind = "unknown"

        def mesh(self, *, master_height: float = 0.0) -> object:
            raise RuntimeError("meshed")  # effective_stiffness asks the isolator itself

        def describe(self) -> str:
            return "unknown isolator"

        def unsupported(self, feature: str) -> None:
            return None

    with pytest.raises(RuntimeError, match="meshed"):
        effective_stiffness(Unknown())  # type: ignore[arg-type]
    design, settings = load_design(EXAMPLES / EXAMPLE_OF["folded_beam"])
    assert design.platform is not None
    odd = replace(design, platform=replace(design.platform, platform=Unknown()))
    with pytest.raises(InputError, match=r"isolator 'unknown' \(unknown isolator\) has no "
                                         r"design-file form"):
        resolved_design(odd, settings)
