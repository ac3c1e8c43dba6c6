"""A steady control figure says it is linear where its own record's steady actuator
voltage is over the actuators' limit (io.report_figures._limit_note)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from wheeliso.control.study.results import ControlledResponse
from wheeliso.io.reports.figure_draws import _limit_note

T = np.linspace(0.0, 10.0, 1001)


def _analysis(amplitude: float, *, clipped: bool = True, limit: float = 30.0):
    """One record whose loop b0_s2 grows to ``amplitude`` [V] (the other loop stays at
    5 V); the start, above the limit, is a transient outside the last tenth."""
    va = amplitude * np.sin(2 * np.pi * 3.0 * T)
    va[:100] = 99.0  # a start-up spike: not the steady voltage
    record = ControlledResponse(
        name="static", description="test", t=T, speed=0.0, input={}, open_loop={},
        closed_loop={"Va_b0_s2": va, "Va_b0_s4": 5.0 * np.cos(T),
                     "Fx_out": 1e3 * np.ones_like(T)})
    return SimpleNamespace(control=SimpleNamespace(responses={"static": record}),
                           actuator_limits=SimpleNamespace(
                               demand=SimpleNamespace(limit=limit),
                               clipped=object() if clipped else None))


def test_over_the_limit_in_its_own_record_says_linear():
    note = _limit_note(_analysis(52.4), "static")  # type: ignore[arg-type]
    assert note is not None and note.startswith(
        "linear: the actuators' 30 V limit is not applied (steady |Va| here 52.")
    assert note.endswith("; the clipped run: figure clipped_run_up)")
    assert _limit_note(_analysis(52.4, clipped=False), "static").endswith(" V)")  # type: ignore[arg-type,union-attr]


def test_within_the_limit_no_note_whatever_the_start_up_spike():
    assert _limit_note(_analysis(29.0), "static") is None  # type: ignore[arg-type]
    assert _limit_note(SimpleNamespace(control=None, actuator_limits=None), "static") is None  # type: ignore[arg-type]
