"""The damping table solves the modes before control once per reduced system and speed
(control.study.damping_table._before): a Table 4 fit closes one Ritz system with many
gains at one speed, and the modes before control do not depend on the gain."""

from __future__ import annotations

from dataclasses import replace

import wheeliso.control.study.damping_table as dt
from wheeliso.control.study.run import MODE_LABELS


def test_modes_before_control_solved_once_per_system_and_speed(paper_control_study,
                                                                monkeypatch):
    res = paper_control_study
    red, loops, W = res.modal_system, res.modal_loops, res.speed
    solved = []
    real_modal = dt.modal

    def counting(system, speed):
        solved.append((system, speed))
        return real_modal(system, speed)

    monkeypatch.setattr(dt, "modal", counting)
    tables = [dt.damping_table(red, res.law.with_gain(g).close(red, loops, W),
                               labels=MODE_LABELS) for g in (50.0, 200.0, 400.0)]
    def count(system):
        return sum(1 for s, w in solved if s is system and w == W)

    assert count(red) <= 1  # none when another test's table of red filled it
    # the reference: the same tables on a copy of the system, which nothing has seen
    # (a new object: its modes before control solved afresh), to the bit
    fresh = replace(red)
    again = [dt.damping_table(fresh, res.law.with_gain(g).close(fresh, loops, W),
                              labels=MODE_LABELS) for g in (50.0, 200.0, 400.0)]
    assert count(fresh) == 1
    assert tables == again
    assert tables[0][0].eigenvalue_before_hz == tables[2][0].eigenvalue_before_hz
    assert tables[0][0].damping_after != tables[2][0].damping_after  # the gain acts
