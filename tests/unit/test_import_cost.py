"""What a command imports (issue 28, section 4): ``import wheeliso.cli`` loads none of the
heavy dependencies, and analysing the built-in reduced design without figures loads
neither python-control nor matplotlib nor the FE package; the lazy re-exports of the
package ``__init__`` files (PEP 562) name the same modules as their ``TYPE_CHECKING``
imports, which is what mypy sees.

Each check runs in a fresh interpreter: ``sys.modules`` of the test process already holds
whatever other tests imported.
"""

from __future__ import annotations

import ast
import importlib
import json
import pkgutil
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[2] / "src" / "wheeliso"

#: Imported only where used: an optimiser or a refined crossing (scipy.optimize), the
#: control path (python-control), drawing (matplotlib), studies (dask, pandas) and
#: NetCDF (xarray); the FE and control packages only for designs that have them.
HEAVY = ("scipy.optimize", "control", "matplotlib", "dask", "pandas", "xarray",
         "wheeliso.control", "wheeliso.fe")

#: The packages whose ``__init__`` re-exports its modules' names on first use.
LAZY_PACKAGES = ("wheeliso", "wheeliso.control", "wheeliso.fe", "wheeliso.models",
                 "wheeliso.pipeline")


def _loaded(code: str, names: tuple[str, ...], tmp_path: Path) -> list[str]:
    """Which of ``names`` are in ``sys.modules`` after ``code`` ran in a fresh process."""
    probe = (f"{code}\nimport json, sys\n"
             f"print(json.dumps(sorted(m for m in {names!r} if m in sys.modules)))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True, cwd=tmp_path).stdout
    return list(json.loads(out.splitlines()[-1]))


def test_the_module_probe_sees_a_module_imported(tmp_path):
    """The probe itself can fail: a module the code imports is reported."""
    assert _loaded("import json, tomllib", ("tomllib", "xarray"), tmp_path) == ["tomllib"]


def test_importing_the_command_line_loads_no_heavy_dependency(tmp_path):
    assert _loaded("import wheeliso.cli", HEAVY, tmp_path) == []


def test_the_built_in_reduced_design_without_figures_loads_neither_control_nor_fe_nor_drawing(
        tmp_path):
    code = ("import wheeliso.cli\n"
            "assert wheeliso.cli.main(['analyze', '--out', 'out', '--no-figures', "
            "'--quiet']) == 0")
    fe_stages = ("wheeliso.fe.model", "wheeliso.fe.stiffness", "wheeliso.pipeline.platform",
                 "wheeliso.analysis.basis_check")  # the FE path (the spec names its template)
    assert _loaded(code, ("control", "matplotlib", "dask", "pandas", "xarray",
                          "wheeliso.control", *fe_stages), tmp_path) == []


def _type_checking_imports(package: str) -> dict[str, str]:
    """``name -> module`` of the imports under ``if TYPE_CHECKING:`` in ``package``'s
    ``__init__.py``."""
    path = SRC.joinpath(*package.split(".")[1:], "__init__.py")
    found: dict[str, str] = {}
    for node in ast.parse(path.read_text(encoding="utf-8")).body:
        if isinstance(node, ast.If) and getattr(node.test, "id", None) == "TYPE_CHECKING":
            for imp in node.body:
                assert isinstance(imp, ast.ImportFrom) and imp.module
                found.update({a.name: imp.module for a in imp.names})
    return found


@pytest.mark.parametrize("package", LAZY_PACKAGES)
def test_lazy_names_are_the_type_checked_ones_and_resolve(package):
    """The run-time map (``_LAZY``) and the names mypy sees agree, each resolves to the
    object of the module it names, and no name is shadowed by a submodule (importing
    ``package.<name>`` would replace the attribute)."""
    module = importlib.import_module(package)
    lazy = module._LAZY
    assert lazy == _type_checking_imports(package)
    eager = {"__version__", "InputError"} if package == "wheeliso" else set()
    assert set(lazy) | eager == set(module.__all__)
    for name, source in lazy.items():
        assert getattr(module, name) is getattr(importlib.import_module(source), name), name
    submodules = {m.name for m in pkgutil.iter_modules(module.__path__)}
    assert not set(lazy) & submodules
    with pytest.raises(AttributeError, match="no attribute 'not_a_name'"):
        module.not_a_name  # noqa: B018
