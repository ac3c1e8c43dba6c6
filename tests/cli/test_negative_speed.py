"""A negative ``--speed`` (an RWA spinning the other way) in any decimal form: argparse
takes ``-3000`` and ``-3.5`` as numbers but ``-3e3`` as an unknown option ("expected one
argument"), so :func:`wheeliso.cli.parser.signed_values` joins such a value to its
option before parsing."""

from __future__ import annotations

import pytest

from wheeliso.cli.parser import _parser, signed_values


@pytest.mark.parametrize("text, rpm", [("-3e3", -3000.0), ("-3E+3", -3000.0),
                                       ("-.5e4", -5000.0), ("-3000", -3000.0),
                                       ("-2.5", -2.5), ("3e3", 3000.0)])
def test_a_negative_speed_in_any_decimal_form_is_the_options_value(text, rpm):
    for head in (["analyze"], ["export", "design.toml"]):
        args, unknown = _parser().parse_known_args(signed_values([*head, "--speed", text]))
        assert not unknown and args.speed == rpm


def test_only_a_number_after_a_signed_option_is_joined():
    argv = ["analyze", "--speed", "-v", "--out", "-3e3"]  # -v is an option; --out a path
    assert signed_values(argv) == argv
    assert signed_values(["analyze", "--speed", "-3e3", "-v"]) == [
        "analyze", "--speed=-3e3", "-v"]


def test_without_the_join_argparse_refuses_the_exponent_form(capsys):
    with pytest.raises(SystemExit):
        _parser().parse_known_args(["analyze", "--speed", "-3e3"])
    assert "expected one argument" in capsys.readouterr().err
