"""Regenerate docs/api.md: one autodoc section per module of wheeliso.

Run ``python docs/make_api.py`` after adding a module (a test checks that api.md lists
every module).
"""

import importlib
import inspect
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


def reexported(name: str) -> list[str]:
    """The names a module's ``__all__`` re-exports from another wheeliso module (kept
    there for compatibility): they are documented once, where they are defined, so every
    cross-reference to them has one target."""
    module = importlib.import_module(name)
    return sorted(n for n in getattr(module, "__all__", ())
                  if (inspect.isclass(obj := getattr(module, n)) or inspect.isfunction(obj))
                  and obj.__module__.startswith("wheeliso.") and obj.__module__ != name)


def text() -> str:
    parts = [HEAD]
    for name, package in modules():
        options = ":no-members:" if package else ":members:"
        if not package and (names := reexported(name)):
            options += f"\n   :exclude-members: {', '.join(names)}"
        parts.append(f"\n## `{name}`\n\n```{{eval-rst}}\n.. automodule:: {name}\n"
                     f"   {options}\n```\n")
    return "".join(parts)

if __name__ == "__main__":
    (Path(__file__).resolve().parent / "api.md").write_text(text(), encoding="utf-8")
