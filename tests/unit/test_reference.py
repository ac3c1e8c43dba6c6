"""Design files name a reproduced paper with ``reference``; reading one solves nothing."""

from __future__ import annotations

import tomllib
import warnings
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
import scipy.sparse.linalg

from wheeliso import InputError, load_design, zhou_li_2012, zhou_li_2012_platform
from wheeliso.io.designfile.config import parse_design, template_text
from wheeliso.papers import REFERENCES, reference

ROOT = Path(__file__).resolve().parents[2]


def _default() -> dict:
    return tomllib.loads(template_text())


def test_the_template_names_the_paper_and_reads_without_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        design, _ = parse_design(_default())
    assert design.reference == "zhou_li_2012"
    assert design == zhou_li_2012()


def test_the_old_key_still_works_with_a_warning_naming_the_new_one():
    data = _default()
    data.pop("reference")
    data["compare_with_paper"] = True
    with pytest.warns(FutureWarning, match=r'compare_with_paper is deprecated.*'
                      r'reference = .zhou_li_2012.'):
        design, _ = parse_design(data)
    assert design.reference == "zhou_li_2012"
    data["compare_with_paper"] = False
    with pytest.warns(FutureWarning, match="compare_with_paper"):
        assert parse_design(data)[0].reference is None


def test_both_keys_are_an_error():
    data = _default()
    data["compare_with_paper"] = True
    with pytest.raises(InputError, match="not also the deprecated compare_with_paper"):
        parse_design(data)


@pytest.mark.parametrize("bad", ["zhou_li_2013", "", 1, True])
def test_an_unknown_reference_lists_the_known_ones(bad):
    data = _default()
    data["reference"] = bad
    with pytest.raises(InputError, match=r"reference must be .*one of 'zhou_li_2012', got"):
        parse_design(data)


def test_the_registry_refuses_unknown_papers_by_name():
    assert set(REFERENCES) == {"zhou_li_2012"}
    with pytest.raises(InputError, match=r"Design.reference = 'x' .* known: 'zhou_li_2012'"):
        reference("x", key="Design.reference")


def test_reading_a_platform_design_file_solves_nothing(monkeypatch):
    """Designs are data: no eigen-solve, linear solve or factorisation while reading."""
    def refuse(*args, **kwargs):
        raise AssertionError("a solver ran while a design file was read")

    import sys

    solvers = [getattr(mod, name) for mod in (np.linalg, scipy.linalg)
               for name in ("solve", "eig", "eigh", "eigvals", "eigvalsh", "inv", "lstsq",
                            "svd", "lu_factor", "cho_factor", "lu", "qr")
               if hasattr(mod, name)]
    solvers += [getattr(scipy.sparse.linalg, n)
                for n in ("spsolve", "eigsh", "eigs", "splu", "factorized")]
    originals = {id(f) for f in solvers}
    for mod in (np.linalg, scipy.linalg, scipy.sparse.linalg):
        for name in dir(mod):
            if id(getattr(mod, name)) in originals:
                monkeypatch.setattr(mod, name, refuse)
    for modname, mod in list(sys.modules.items()):  # names bound by `from ... import`
        if modname.startswith("wheeliso") and mod is not None:
            for name, value in list(vars(mod).items()):
                if id(value) in originals:
                    monkeypatch.setattr(mod, name, refuse)
    with pytest.raises(AssertionError, match="a solver ran"):  # the trap works
        np.linalg.solve(np.eye(2), np.ones(2))
    design, _ = load_design(ROOT / "examples" / "zhou_li_2012_intelligent.toml")
    assert design.platform is not None and design.control is not None
    assert design.support is None  # derived by the pipeline, once


def test_the_built_in_platform_design_is_data_only():
    d = zhou_li_2012_platform()
    assert d.support is None and d.platform is not None and d.reference == "zhou_li_2012"
