"""Lazy re-exports of a package's public names (PEP 562), written once for the four
packages that re-export: ``wheeliso``, ``wheeliso.fe``, ``wheeliso.models`` and
``wheeliso.pipeline``. Each names its modules and their names; a name's module is
imported on first use and the value kept in the package's namespace, so ``import
wheeliso.cli`` pays for no subpackage (issue 28; tests/unit/test_import_cost.py)."""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping, Sequence
from typing import Any


def lazy_exports(
    package: str, modules: Mapping[str, tuple[str, ...]], namespace: dict[str, Any],
    public: Sequence[str],
) -> tuple[dict[str, str], Callable[[str], Any], Callable[[], list[str]]]:
    """The map name -> module of ``modules`` and the package's ``__getattr__`` and
    ``__dir__`` over ``namespace`` (its ``globals()``) and ``public`` (its ``__all__``)."""
    lazy = {name: module for module, names in modules.items() for name in names}

    def getattr_(name: str) -> Any:
        if name in lazy:
            value = getattr(importlib.import_module(lazy[name]), name)
            namespace[name] = value
            return value
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def dir_() -> list[str]:
        return sorted(set(namespace) | set(public))

    return lazy, getattr_, dir_
