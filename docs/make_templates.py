"""Regenerate the templates ``wheeliso init-config`` writes (src/wheeliso/data/) from their
examples and the rows of the design-file schema.

A template is its example (examples/, the table ``TEMPLATES`` of
wheeliso/io/designfile/config.py) with one generated comment line above each key the
schema has a row for: ``# schema: <unit>; default <d>; <allowed>``, from the same rows the
parser reads and docs/input.md lists. The example's own comments (the paper's tables and
equations, the design's reasons) stay as they are. Run ``python docs/make_templates.py``
after changing a row or an example; a test checks that the shipped templates are what this
writes.
"""

import re
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))  # this source tree, not an installed wheeliso
sys.path.insert(0, str(ROOT / "docs"))
from make_input import _allowed, _default, platform_tables  # noqa: E402

from wheeliso.io.designfile.config import TEMPLATES  # noqa: E402
from wheeliso.io.designfile.schema import Key, Table  # noqa: E402
from wheeliso.io.designfile.schema_tables import TABLES  # noqa: E402

MARK = "# schema: "
_HEADER = re.compile(r"^\s*\[\[?([A-Za-z0-9_.]+)\]\]?\s*(#.*)?$")
_KEY = re.compile(r"^\s*([A-Za-z0-9_]+)\s*=")


def _plain(text: str) -> str:
    return text.replace("`", "")


def _comment(k: Key) -> str:
    unit = f"{k.unit}; " if k.unit else ""
    return f"{MARK}{unit}default {_plain(_default(k))}; {_plain(_allowed(k))}"


def _tables(text: str) -> dict[str, Table]:
    """The schema table of each table name of this file: ``[platform]`` by its isolator
    (``platform.isolator``, else the keys' isolator: the general keys or the template)."""
    by_name = {t.name: t for t in TABLES}
    data = tomllib.loads(text)
    plat = data.get("platform", {})
    kinds = dict(platform_tables())
    kind = plat.get("isolator") or ("mesh" if "bdf" in plat else "general" if any(
        k in plat for k in ("fold", "beam_angles_deg", "beam", "hub_radius_mm"))
        else "folded_beam")
    by_name["platform"] = kinds[kind]
    return by_name


def annotated(text: str) -> str:
    """``text`` with a generated comment line above each key a schema row describes."""
    tables = _tables(text)
    out: list[str] = []
    table: Table | None = None
    for line in text.splitlines(keepends=True):
        if line.startswith(MARK):
            continue  # an earlier run's line: written afresh below
        header = _HEADER.match(line)
        if header:
            table = tables.get(header.group(1))
        key = _KEY.match(line)
        if key and table is not None and key.group(1) in table.names:
            out.append(_comment(table[key.group(1)]) + "\n")
        out.append(line)
    return "".join(out)


def expected() -> dict[Path, str]:
    """Each design-file template's path and the text it must hold."""
    out = {}
    for file, example, _ in TEMPLATES.values():
        text = (ROOT / "examples" / example).read_text(encoding="utf-8")
        if "[study]" in text:  # a study file: its keys are not design-file rows
            out[ROOT / "src" / "wheeliso" / "data" / file] = text
            continue
        out[ROOT / "src" / "wheeliso" / "data" / file] = annotated(text)
    return out


if __name__ == "__main__":
    for path, text in expected().items():
        path.write_text(text, encoding="utf-8")
