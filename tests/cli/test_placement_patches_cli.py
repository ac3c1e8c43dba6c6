"""Design-file keys of placements made of patches, and their spans in the outputs.

Sources: the keys and their bounds as documented in docs/input.md; the spans printed are
the fractions given (control/piezo/patches.py: from each segment's plate-side end).
"""

from __future__ import annotations

import csv
import tomllib
from pathlib import Path

import pytest

from wheeliso import InputError, zhou_li_2012
from wheeliso.control.laws.law import VelocityFeedback
from wheeliso.control.limits.placement import rank_placements
from wheeliso.control.piezo.patches import Patch, Placement
from wheeliso.control.study.settings import ActiveControlSettings
from wheeliso.disturbance import Imbalance
from wheeliso.fe import FoldedBeamPlatform
from wheeliso.fe.model import wheel_on_platform
from wheeliso.io.designfile.config import parse_design
from wheeliso.io.designfile.placement import placement_record
from wheeliso.io.reports.limits_files import write_placements_csv
from wheeliso.io.reports.limits_summary import PlacementSummary
from wheeliso.units import rpm

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "zhou_li_2012_intelligent.toml"
ROOTS = {"name": "root halves", "patches": [[b, 2, 0.0, 0.5] for b in range(4)] + [[0, 4]]}


def _data(**control) -> dict:
    data = tomllib.loads(EXAMPLE.read_text())
    data["control"].update(placement=True, **control)
    return data


def test_patch_keys_parse_and_survive_the_resolved_design():
    design, _ = parse_design(_data(placement_patches_per_segment=2, placement_top=5,
                                   placement_candidates=[ROOTS]))
    c = design.control
    assert c is not None and c.placement_patches == 2 and c.placement_top == 5
    (p,) = c.placement_candidates
    assert p.name == "root halves" and p.patches[0] == Patch(0, 2, 0.0, 0.5)
    assert p.patches[-1].whole and p.pairs[-1] == (0, 4)
    again, _ = parse_design(_data(**placement_record(c)))
    assert again.control is not None
    assert again.control.placement_candidates == c.placement_candidates
    assert placement_record(parse_design(_data())[0].control) == {
        "placement_patches_per_segment": 1, "placement_top": 3}  # the defaults


def test_the_resolved_design_reads_back_with_patch_candidates():
    from wheeliso.io.designfile.provenance import resolved_design

    design, settings = parse_design(_data(placement_patches_per_segment=2,
                                          placement_candidates=[ROOTS]))
    assert parse_design(resolved_design(design, settings)) == (design, settings)


@pytest.mark.parametrize(("key", "value", "message"), [
    ("placement_patches_per_segment", 17, r"control.placement_patches_per_segment.*\[1, 16\]"
                                          r".*MAX_PATCHES_PER_SEGMENT"),
    ("placement_patches_per_segment", 1.5, r"control.placement_patches_per_segment"),
    ("placement_top", 65, r"control.placement_top.*\[1, 64\].*MAX_PLACEMENTS"),
    ("placement_candidates", {"name": "x"}, r"array of tables"),
    ("placement_candidates", [{"name": "x", "patches": [[0, 2, 0.5]]}],
     r"control.placement_candidates\[0\].patches\[0\] = \[0, 2, 0.5\]"),
    ("placement_candidates", [{"name": "x", "patches": [[0, 2, 0.6, 0.2]]}],
     r"control.placement_candidates\[0\].patches\[0\].*0 <= start < end <= 1"),
    ("placement_candidates", [{"name": "x", "patches": [[0, 2]] * 161}],
     r"1..160 patches \(MAX_PLACEMENT_PATCHES\)"),
    ("placement_candidates", [{"name": "x", "patch": [[0, 2]]}], r"unknown key.*patch"),
    ("placement_candidates", [ROOTS, {"name": "x", "patches": [[0, 2]]}, ROOTS],
     r"^control\.placement_candidates\[2\]\.name = 'root halves' repeats the name of "
     r"control\.placement_candidates\[0\]; allowed: a label no other candidate has$"),
    ("placement_candidates", [{"name": f"c{i}", "patches": [[0, 2]]} for i in range(56)],
     r"65 candidate placements .*at most 64 \(MAX_PLACEMENTS"),
])
def test_bad_values_name_the_key(key, value, message):
    with pytest.raises(InputError, match=message):
        parse_design(_data(**{key: value}))


def test_a_patch_end_off_the_mesh_names_its_key_and_the_nearest_ends():
    msg = (r"control.placement_candidates\[0\].patches\[0\]: patch end 0.3 .*nearest "
           r"allowed ends 0.25 and 0.5")
    bad = _data(placement_candidates=[{"name": "x", "patches": [[0, 2, 0.0, 0.3]]}])
    with pytest.raises(InputError, match=msg):  # on reading: the template's equal elements
        parse_design(bad)
    with pytest.raises(InputError, match=r"placement_patches_per_segment = 3.*allowed: 1, 2, 4"):
        parse_design(_data(placement_patches_per_segment=3))
    taken = [{"name": "segment 2 [0-0.5], all beams", "patches": [[0, 2]]}]
    with pytest.raises(InputError, match=r"candidates\[0\].name = 'segment 2 \[0-0.5\].*taken"):
        parse_design(_data(placement_patches_per_segment=2, placement_candidates=taken))
    parse_design(_data(placement_candidates=taken))  # without patch candidates it is free
    # the same check on the mesh itself, when the platform is built
    wheel = zhou_li_2012().wheel
    fe = wheel_on_platform(FoldedBeamPlatform(elements_per_segment=4), wheel)
    p = Placement("x", patches=(Patch(0, 2, 0.0, 0.3, key="control.placement_candidates[0]"
                                                          ".patches[0]"),))
    with pytest.raises(InputError, match=msg):
        rank_placements(fe, wheel, ActiveControlSettings(), VelocityFeedback(1.0),
                        [Imbalance("combined")], rpm(681.0), candidates=[p])


def test_spans_reach_the_table_the_json_and_the_csv(tmp_path):
    wheel = zhou_li_2012().wheel
    fe = wheel_on_platform(FoldedBeamPlatform(elements_per_segment=2), wheel)
    cands = [Placement("paper", tuple((b, s) for b in range(4) for s in (2, 4))),
             Placement("halves", patches=tuple(Patch(b, 2, 0.0, 0.5) for b in range(4)))]
    r = rank_placements(fe, wheel, ActiveControlSettings(n_modes=12), VelocityFeedback(200.0),
                        [Imbalance("combined")], rpm(681.0), candidates=cands, top=0)
    summary = PlacementSummary.of(r)
    s = summary.to_json()
    assert PlacementSummary.from_json(s) == summary  # the patches read back too
    rows = {x["placement"]: x for x in s["rows"]}
    assert "patches" not in rows["paper"]  # whole segments: as before
    assert rows["halves"]["patches"][0] == [0, 2, 0.0, 0.5]
    md = "\n".join(summary.markdown())
    assert "| spans |" in md and "| halves | 4 | 0-0.5 |" in md and "| 8 | whole |" in md
    write_placements_csv(r, tmp_path / "p.csv")
    with (tmp_path / "p.csv").open() as fh:
        got = {x["placement"]: x["pairs"] for x in csv.DictReader(fh)}
    assert got["halves"] == "b0_s2[0-0.5];b1_s2[0-0.5];b2_s2[0-0.5];b3_s2[0-0.5]"
    assert got["paper"].split(";")[:2] == ["b0_s2", "b0_s4"]


def test_placement_on_a_general_platform_is_refused_on_reading():
    # the candidates are the template's (beam, segment) pairs: a general fold layout has
    # none of that numbering, so the key is refused before the control study runs
    data = tomllib.loads((ROOT / "examples" / "three_fold_platform.toml").read_text())
    data["control"] = {"placement": True}
    with pytest.raises(InputError, match=r"control\.placement = true .* GeneralPlatform"):
        parse_design(data)
    data["control"] = {"placement": False}
    assert parse_design(data)[0].control is not None  # [control] itself stays allowed


def test_taken_names_are_those_of_the_design_s_laminated_beams():
    # with laminated_beams = [0, 2] the built-in patch candidates are named "..., beams 0,2"
    # (control.placement.patch_placements): that name is refused on reading, and the
    # "all beams" name, which no built-in candidate of this design has, is free
    clash = [{"name": "segment 2 [0-0.5], beams 0,2", "patches": [[0, 2]]}]
    with pytest.raises(InputError, match=r"candidates\[0\].name = 'segment 2 \[0-0.5\], beams "
                                         r"0,2' is taken"):
        parse_design(_data(placement_patches_per_segment=2, laminated_beams=[0, 2],
                           placement_candidates=clash))
    free = [{"name": "segment 2 [0-0.5], all beams", "patches": [[0, 2]]}]
    parse_design(_data(placement_patches_per_segment=2, laminated_beams=[0, 2],
                       placement_candidates=free))
