"""The README's Python examples run as written (in order, sharing one namespace)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[2] / "README.md"


@pytest.mark.slow
def test_readme_python_blocks_run(capsys):
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert len(blocks) >= 3
    namespace: dict = {}
    for block in blocks:
        exec(compile(block, str(README), "exec"), namespace)  # noqa: S102
    out = capsys.readouterr().out
    assert "644.1 rpm" in out  # the forward critical speed printed by the first example
    assert "3.10 N at 695 rpm; steady 13.1 N at 644 rpm" in out  # the run-up example
    ss = namespace["ss"]
    assert list(ss.input_labels[:6]) == ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"]
    assert list(ss.output_labels[:6]) == ["Fx_out", "Fy_out", "Fz_out", "Mx_out", "My_out",
                                          "Mz_out"]
