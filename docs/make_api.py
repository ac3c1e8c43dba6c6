"""Regenerate docs/api.md: one autodoc section per module of wheeliso.

Run ``python docs/make_api.py`` after adding a module (a test checks that api.md lists
every module).
"""

import pkgutil
import sys
from pathlib import Path

# the modules of this source tree, not of whatever wheeliso is installed
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))
import wheeliso  # noqa: E402

HEAD = """# API reference

Generated from the docstrings by autodoc (regenerate this page with
`python docs/make_api.py`). The curated API is the package `wheeliso` itself; every module
below can be imported.

```{eval-rst}
.. automodule:: wheeliso
   :no-members:
```
"""


def modules() -> list[tuple[str, bool]]:
    """Every module of wheeliso but ``__main__``, sorted, with whether it is a package
    (a package's members are documented in its modules, not twice)."""
    return sorted((m.name, m.ispkg) for m in pkgutil.walk_packages(wheeliso.__path__,
                                                                   "wheeliso.")
                  if not m.name.endswith("__main__"))


def text() -> str:
    # A module documents only what it defines (``:ignore-module-all:``): a name its
    # ``__all__`` re-exports from another module (kept there for compatibility) is
    # documented once, where it is defined, so every cross-reference has one target.
    parts = [HEAD]
    for name, package in modules():
        options = ":no-members:" if package else ":members:\n   :ignore-module-all:"
        parts.append(f"\n## `{name}`\n\n```{{eval-rst}}\n.. automodule:: {name}\n"
                     f"   {options}\n```\n")
    return "".join(parts)


if __name__ == "__main__":
    (Path(__file__).resolve().parent / "api.md").write_text(text(), encoding="utf-8")
