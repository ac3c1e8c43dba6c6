"""The command line's BLAS thread policy (wheeliso/cli/threads.py): one thread inside every
command, ``WHEELISO_BLAS_THREADS`` overrides it, BLAS's own variables are kept, and the
caller's setting is back when the command returns. Seen with threadpoolctl from inside a
command: the process starts here at 3 threads (more than the policy's 1 and the
override's 2), so each case reads a count only that case gives."""

from __future__ import annotations

import pytest
from threadpoolctl import threadpool_info, threadpool_limits

import wheeliso.cli as cli
from wheeliso.cli import EXIT_INPUT, EXIT_OK

_BLAS_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS",
              "WHEELISO_BLAS_THREADS")


def _counts() -> list[int]:
    return [int(i["num_threads"]) for i in threadpool_info() if i["user_api"] == "blas"]


@pytest.fixture
def inside(monkeypatch):
    """Runs ``wheeliso presets`` with ``env`` and returns (exit status, the BLAS thread
    counts the command saw, the counts after it returned)."""
    import scipy.linalg  # noqa: F401  (both OpenBLAS builds loaded, as in a command)

    seen: list[list[int]] = []

    def presets(name):
        seen.append(_counts())
        return EXIT_OK

    monkeypatch.setattr(cli, "_presets", presets)

    def run(env: dict[str, str]) -> tuple[int, list[int], list[int]]:
        for k in _BLAS_VARS:
            monkeypatch.delenv(k, raising=False)
        for k, v in env.items():
            monkeypatch.setenv(k, v)
        seen.clear()
        with threadpool_limits(limits=3, user_api="blas"):
            status = cli.main(["presets"])
            after = _counts()
        return status, (seen[0] if seen else []), after

    return run


def test_a_command_runs_one_blas_thread_and_restores_the_callers(inside):
    status, during, after = inside({})
    assert status == EXIT_OK
    assert len(during) >= 2  # numpy's and scipy's OpenBLAS: both limited
    assert during == [1] * len(during)
    assert after == [3] * len(after)


def _all(counts: list[int], n: int) -> bool:
    """Every BLAS library loaded (numpy's, scipy's and whichever others an environment's
    packages bring: a fresh CI venv had three) at ``n`` threads."""
    return len(counts) >= 2 and counts == [n] * len(counts)


def test_the_override_sets_the_count(inside):
    _, during, after = inside({"WHEELISO_BLAS_THREADS": "2"})
    assert _all(during, 2) and _all(after, 3)
    assert _all(inside({"WHEELISO_BLAS_THREADS": " auto "})[1], 3)  # BLAS's own


def test_blas_own_variable_is_kept_without_the_override(inside):
    assert _all(inside({"OPENBLAS_NUM_THREADS": "3"})[1], 3)
    # the override wins over BLAS's own variable
    assert _all(inside({"OPENBLAS_NUM_THREADS": "3", "WHEELISO_BLAS_THREADS": "1"})[1], 1)


@pytest.mark.parametrize("value", ["0", "-1", "two", "1.5", "", "2000", "9" * 80])
def test_a_bad_override_is_one_line_naming_the_variable(inside, value, capsys):
    status, during, _ = inside({"WHEELISO_BLAS_THREADS": value})
    assert status == EXIT_INPUT and during == []  # the command never ran
    errors = capsys.readouterr().err.splitlines()
    assert len(errors) == 1
    assert errors[0].startswith("wheeliso: error: WHEELISO_BLAS_THREADS = ")
    assert "from 1 to 1024, or 'auto'" in errors[0]
    assert len(errors[0]) < 200  # a long value is cut, not echoed whole


_LATE_LOAD = """
import json, os, sys
import scipy.linalg
from threadpoolctl import threadpool_info
from wheeliso.cli.threads import blas_policy
loaded = {i["filepath"] for i in threadpool_info()}
with blas_policy():
    import slycot  # its own OpenBLAS build, loaded only now
    late = [i for i in threadpool_info() if i["filepath"] not in loaded]
print(json.dumps([[i["num_threads"] for i in late], "OPENBLAS_NUM_THREADS" in os.environ]))
"""


def test_a_blas_library_loaded_inside_a_command_runs_one_thread_too():
    """slycot brings its own OpenBLAS, loaded when an H2 design imports it, after the
    policy's threadpoolctl call: it reads OPENBLAS_NUM_THREADS as it loads (a fresh
    process with 2 threads of BLAS's own; without the variable it came up at 2)."""
    import json
    import os
    import subprocess
    import sys

    pytest.importorskip("slycot")
    env = {k: v for k, v in os.environ.items() if k not in _BLAS_VARS}
    out = subprocess.run([sys.executable, "-c", _LATE_LOAD], env=env, check=True,
                         capture_output=True, text=True).stdout
    late, left = json.loads(out)
    if not late:
        pytest.skip("slycot shares a BLAS library already loaded here")
    assert late == [1] * len(late)
    assert not left  # the variable is gone once the command returns
