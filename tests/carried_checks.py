"""The study's per-design count (``study.fe_basis._carried``) against ``carrying``, on
either side of the bound they share (``overdamped.carried_limit``): used by
tests/fe/test_per_design_count.py and tests/fe/test_carried_dofs_limit.py."""

from __future__ import annotations

from typing import Any

import pytest

import wheeliso.models.modal_basis as modal_basis
from wheeliso.errors import InputError
from wheeliso.models.overdamped import carrying
from wheeliso.study import fe_basis


def counting(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """The sizes of the sets ``carrying`` grows (made by ``modal_basis.mode_set``, imported
    when it grows), from now on."""
    grown: list[int] = []
    solve = modal_basis.mode_set

    def counted(system: Any, n_modes: int, **kw: Any) -> Any:
        grown.append(n_modes)
        return solve(system, n_modes, **kw)

    monkeypatch.setattr(modal_basis, "mode_set", counted)
    return grown


def grows_as_carrying(monkeypatch: pytest.MonkeyPatch, modes: Any, k: int,
                      pair: tuple[float, float]) -> tuple[int, ...]:
    """Where ``carrying`` grows ``modes``: the count says so solving no set, ``carrying``
    solves its one grown set; that set's size (``carrying``'s candidates)."""
    grown = counting(monkeypatch)
    assert fe_basis._carried(modes, k, pair) and grown == []
    candidates = carrying(modes, k, pair, ()).candidates
    assert grown == list(candidates)
    return candidates


def refuses_as_carrying(modes: Any, k: int, pair: tuple[float, float]) -> str:
    """Where ``carrying`` refuses: the count refuses with the same one line; that line."""
    with pytest.raises(InputError) as theirs:
        carrying(modes, k, pair, ())
    with pytest.raises(InputError) as ours:
        fe_basis._carried(modes, k, pair)
    assert str(ours.value) == str(theirs.value)
    return str(ours.value)
