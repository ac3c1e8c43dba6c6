"""Numbers in text files are plain ASCII decimal (issue 21, section 4): Python's float()
and int() also take digit separators and any Unicode digit, so each reader of a number
cell (CSV tables, speed profiles, Nastran fields) refuses them. The expected values are
the numbers the strings write."""

from __future__ import annotations

import math

import pytest

from wheeliso.disturbance.csv_rows import decimal_number
from wheeliso.errors import InputError
from wheeliso.io.designfile.nastran_deck import _int, _real, parse_cards


@pytest.mark.parametrize(("text", "value"), [
    ("1", 1.0), ("-2.5", -2.5), ("+.5", 0.5), ("3.", 3.0), ("1e-6", 1e-6), ("1.5E+3", 1500.0),
    (" 7 ", 7.0), ("0", 0.0),
])
def test_ascii_decimals_are_numbers(text, value):
    assert decimal_number(text) == value


def test_nan_and_inf_are_read_for_the_finiteness_check_to_name():
    assert math.isnan(decimal_number("nan") or 0.0)
    assert decimal_number("-inf") == -math.inf


@pytest.mark.parametrize("text", [
    "1_0", "1_000.5", "1e1_0",              # digit separators: float() reads 10, 1000.5, 1e10
    "\uff11", "\uff11\uff10",               # full-width 1, 10
    "\u0663", "\u0968", "\u00b2",           # Arabic-Indic 3, Devanagari 2, superscript 2
    "0x10", "1,5", "", "-", "e5", "1e", ".", "1..2", "one",
])
def test_other_texts_are_not(text):
    assert decimal_number(text) is None


def _card(fields: str) -> tuple[str, list[str], int]:
    (card,) = parse_cards(f"BEGIN BULK\nGRID,{fields}\nENDDATA\n")
    return card


@pytest.mark.parametrize("field", ["1_0", "\uff11.0", "2\u0663"])
def test_a_deck_field_with_such_digits_is_no_real(field):
    with pytest.raises(InputError, match=r"bdf line 2: GRID field 6 is not a number, got "
                       r"\d characters that are not a number \(not quoted\)"):
        _real(_card(f"1,,0.0,0.0,{field}"), 4)


@pytest.mark.parametrize("field", ["1_0", "\uff11", "\u0663"])
def test_a_deck_field_with_such_digits_is_no_integer(field):
    with pytest.raises(InputError,
                       match=r"bdf line 2: GRID field 2 must be an integer, got \d characters"):
        _int(_card(f"{field},,0.0,0.0,0.0"), 0)


def test_nastran_notations_still_read():
    card = _card("12,,1.5-3,2.0D+1,-3.+2")
    assert [_real(card, i) for i in (2, 3, 4)] == [1.5e-3, 20.0, -300.0]
    assert _int(card, 0) == 12


def test_every_finite_float_as_python_writes_it_reads_back():
    from hypothesis import given, settings
    from hypothesis import strategies as st

    @settings(derandomize=True, database=None)  # the same draws on every run
    @given(st.floats(allow_nan=False, allow_infinity=False))
    def check(x: float) -> None:
        assert decimal_number(repr(x)) == x
        assert decimal_number(f"{x:.17e}") == float(f"{x:.17e}")

    check()


def test_no_text_with_a_non_ascii_character_is_a_number():
    from hypothesis import given, settings
    from hypothesis import strategies as st

    @settings(derandomize=True, database=None)  # the same draws on every run
    @given(st.text(min_size=1, max_size=12).filter(lambda t: not t.strip().isascii()))
    def check(text: str) -> None:
        assert decimal_number(text) is None

    check()
