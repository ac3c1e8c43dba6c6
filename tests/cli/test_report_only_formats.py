"""The report only formats: with every solver trapped, the intelligent example's whole
report (summaries and every figure) is written from results computed beforehand."""

from __future__ import annotations

import inspect
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
import scipy.sparse.linalg

from wheeliso import analyze_design
from wheeliso.io.designfile.config import parse_design
from wheeliso.io.reports.write import report_files, write_report

ROOT = Path(__file__).resolve().parents[2]
SOLVERS = ("solve", "eig", "eigh", "eigvals", "eigvalsh", "inv", "lstsq", "svd", "pinv",
           "lu_factor", "lu_solve", "cho_factor", "cho_solve", "lu", "qr", "expm",
           "solve_continuous_lyapunov", "spsolve", "eigsh", "eigs", "splu", "factorized")


def _small_intelligent() -> dict:
    """The shipped intelligent example on a coarser mesh, with shorter records and fewer
    speeds (what is checked is that writing computes nothing, not the numbers)."""
    data = tomllib.loads((ROOT / "examples" / "zhou_li_2012_intelligent.toml").read_text())
    data["analysis"]["n_speeds"] = 41
    data["platform"]["elements_per_segment"] = 2
    data["control"].update(imbalance_duration_s=1.0, harmonic_duration_s=1.0,
                           impulse_duration_s=0.5, gain_study_points=3)
    return data


def _trap(monkeypatch, calls: list[str]) -> None:
    """Replace every solver, wherever wheeliso bound it, by one that records a call made
    from wheeliso code and refuses it (matplotlib's own use of numpy stays free)."""
    mods = (np.linalg, scipy.linalg, scipy.sparse.linalg)
    originals = {id(getattr(m, n)): (m, n) for m in mods for n in SOLVERS if hasattr(m, n)}

    def wrap(fn, label):
        def trapped(*args, **kwargs):
            caller = inspect.currentframe().f_back  # type: ignore[union-attr]
            if caller is not None and caller.f_globals.get("__name__", "").startswith(
                    "wheeliso"):
                calls.append(f"{label} from {caller.f_globals['__name__']}")
                raise AssertionError(f"{label} called while writing the report")
            return fn(*args, **kwargs)
        return trapped

    for m in mods:
        for name in dir(m):
            value = getattr(m, name)
            if id(value) in originals:
                monkeypatch.setattr(m, name, wrap(value, f"{m.__name__}.{name}"))
    for modname, mod in list(sys.modules.items()):  # names bound by `from ... import`
        if modname.startswith("wheeliso") and mod is not None:
            for name, value in list(vars(mod).items()):
                if id(value) in originals:
                    monkeypatch.setattr(mod, name, wrap(value, f"{modname}.{name}"))


@pytest.mark.slow
def test_writing_the_report_calls_no_solver(tmp_path, monkeypatch):
    design, settings = parse_design(_small_intelligent())
    analysis = analyze_design(design, settings)
    calls: list[str] = []
    _trap(monkeypatch, calls)
    try:  # the trap works: a solver called from wheeliso code is refused
        analysis.system.state_matrices(0.0)
    except AssertionError:
        pass
    assert calls == ["numpy.linalg.solve from wheeliso.models.system"]
    calls.clear()
    written, summary = write_report(analysis, tmp_path)
    assert calls == []
    assert written == report_files(design)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(written)
    as_json = summary.to_json()
    assert "active_control" in as_json and "reference" in as_json
