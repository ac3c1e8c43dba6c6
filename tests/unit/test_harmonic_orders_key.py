"""``analysis.harmonic_orders`` takes fractional orders (> 0, <= MAX_HARMONIC_ORDER) and
refuses what no line omega = k Omega can be (tests/cli/test_hostile_inputs.py covers the
CLI's one-line errors for more values)."""

from __future__ import annotations

import tomllib

import pytest

from wheeliso import InputError
from wheeliso.io.designfile.bounds import MAX_HARMONIC_ORDER
from wheeliso.io.designfile.config import parse_design, template_text


def _with_orders(orders: list[float]) -> dict:
    data = tomllib.loads(template_text())
    data["analysis"]["harmonic_orders"] = orders
    return data


def test_fractional_and_whole_orders_are_kept_as_given():
    _, settings = parse_design(_with_orders([1, 2.5, 0.34, MAX_HARMONIC_ORDER]))
    assert settings.harmonic_orders == (1, 2.5, 0.34, MAX_HARMONIC_ORDER)


@pytest.mark.parametrize("bad", [[float("nan")], [float("inf")], [0.0], [-1.0],
                                 [MAX_HARMONIC_ORDER + 0.5], [1, 1.0]])
def test_orders_no_line_can_have_are_refused_naming_the_key(bad):
    with pytest.raises(InputError, match=r"analysis\.harmonic_orders must"):
        parse_design(_with_orders(bad))
