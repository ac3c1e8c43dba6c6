"""A design of many long folds, shared by the tests of the mesh cap
(tests/unit/test_mesh_cap.py) and of the nearly overdamped modes
(tests/fe/test_overdamped_beyond.py): the three-fold example with ``n_beams`` beams of
``n_segments``-segment folds."""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

EXAMPLE = Path(__file__).parents[1] / "examples" / "three_fold_platform.toml"


def long_folds(n_beams: int, n_segments: int, eps: int) -> dict[str, Any]:
    """The three-fold example with ``n_beams`` beams on a 200 mm hub, each a fold of
    ``n_segments`` segments (out 5 mm, down 10, out 5, up 10, ...), meshed ``eps``."""
    data = tomllib.loads(EXAMPLE.read_text(encoding="utf-8"))
    cycle = (("out", 5.0), ("down", 10.0), ("out", 5.0), ("up", 10.0))
    data["platform"].update(
        beam_angles_deg=[360.0 * k / n_beams for k in range(n_beams)], hub_radius_mm=200.0,
        elements_per_segment=eps,
        fold={"name": "long", "segment": [
            {"direction": cycle[i % 4][0], "length_mm": cycle[i % 4][1]}
            for i in range(n_segments)]})
    return data
