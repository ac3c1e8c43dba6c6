"""Dask: a study on a 2-worker LocalCluster gives the serial run's table to the last bit
(real batch evaluation of a small reduced-model grid); a chunk whose worker dies runs
again on another and the table is unchanged."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import cloudpickle
import pandas as pd
import pytest
import study_fakes
from study_fakes import COLUMNS, dying_evaluate, fake_evaluate

from wheeliso.study.executors import dask_executor
from wheeliso.study.run import run_study
from wheeliso.study.study_file import load_study

distributed = pytest.importorskip("distributed")

REDUCED = """kind = "grid"
chunk_size = 2
metrics = ["critical_speed", "peaks", "criteria"]
[[study.parameters]]
key = "support.stiffness_N_per_m[2]"
values = [30000.0, 46056.0, 60000.0]
[[study.parameters]]
key = "wheel.static_imbalance_g_cm"
values = [1.0, 2.5]
[study.grid]
metric = "peak_Fx_out_N"
"""

PLATFORM = """kind = "grid"
chunk_size = 2
[[study.parameters]]
key = "platform.strip_thickness_m"
values = [0.0012, 0.0013, 0.0014, 0.0015]
[study.grid]
metric = "peak"
"""


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    marker = tmp_path_factory.mktemp("die") / "died"
    mp = pytest.MonkeyPatch()
    mp.setenv("WHEELISO_TEST_DIE_MARKER", str(marker))  # the workers inherit it
    cloudpickle.register_pickle_by_value(study_fakes)  # workers need not import tests/
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1,
                                  dashboard_address=None) as c:
        yield c, marker
    cloudpickle.unregister_pickle_by_value(study_fakes)
    mp.undo()


def _dask(c):
    return dask_executor(scheduler=c.scheduler_address, workers=None, retries=2)


@pytest.mark.slow  # runs with --full (the fast run stays under 2 min)
def test_dask_table_equals_the_serial_table(cluster, study_file, tmp_path):
    c, _ = cluster
    path = study_file(REDUCED, design="zhou_li_2012.toml")
    serial = run_study(load_study(path), tmp_path / "serial", figures=False)
    dask = run_study(load_study(path), tmp_path / "dask", executor=_dask(c), figures=False)
    a, b = serial.outcome.table, dask.outcome.table
    assert len(a) == 6 and (a.error == "").all()
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    pd.testing.assert_frame_equal(pd.read_parquet(tmp_path / "serial" / "table.parquet"),
                                  pd.read_parquet(tmp_path / "dask" / "table.parquet"),
                                  check_exact=True)
    assert dask.evaluated == 6


@pytest.mark.slow  # runs with --full (the fast run stays under 2 min)
def test_a_dead_workers_chunk_runs_again(cluster, study_file, tmp_path):
    c, marker = cluster
    path = study_file(PLATFORM)
    serial = run_study(load_study(path), tmp_path / "serial", evaluate=fake_evaluate,
                       metric_columns=COLUMNS, figures=False)
    assert not marker.exists()
    dask = run_study(load_study(path), tmp_path / "dask", executor=_dask(c),
                     evaluate=dying_evaluate, metric_columns=COLUMNS, figures=False)
    assert marker.exists()  # one worker process did die
    pd.testing.assert_frame_equal(serial.outcome.table, dask.outcome.table, check_exact=True)


_SLOW_EXIT_STUDY = """
import sys
from pathlib import Path

import os
import subprocess
import sys
from pathlib import Path

import cloudpickle
import study_fakes

from wheeliso.study.executors import dask_executor
from wheeliso.study.run import run_study
from wheeliso.study.study_file import load_study


def slow_to_exit(designs, metrics=None, *, settings=None, nominal=None):
    # the worker process then takes 6 s to exit, past the 4 s its nanny waits before
    # killing it: what a loaded machine does to an interpreter's teardown
    import multiprocessing.util
    import time

    multiprocessing.util.Finalize(None, time.sleep, args=(6.0,), exitpriority=100)
    return study_fakes.fake_evaluate(designs, metrics, settings=settings)


if __name__ == "__main__":
    cloudpickle.register_pickle_by_value(study_fakes)
    run = run_study(load_study(Path(sys.argv[1])), Path(sys.argv[2]),
                    executor=dask_executor(scheduler=None, workers=1, retries=0),
                    evaluate=slow_to_exit, metric_columns=study_fakes.COLUMNS, figures=False)
    print("evaluated", run.evaluated)
"""


@pytest.mark.slow
def test_a_local_cluster_study_ends_without_a_warning(study_file, tmp_path):
    # the study's own LocalCluster closes the client, then the cluster: a worker process
    # slow to exit is killed without the nanny's "... killing" WARNING on stderr (in a
    # fresh process: stderr as a user sees it, logging configured by distributed alone)
    script = tmp_path / "slow_exit_study.py"
    script.write_text(_SLOW_EXIT_STUDY, encoding="utf-8")
    here = Path(__file__).resolve().parent
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(here.parents[1] / "src"), str(here), os.environ.get("PYTHONPATH", "")])}
    done = subprocess.run([sys.executable, str(script), str(study_file(PLATFORM.replace(
        "0.0013, ", ""))), str(tmp_path / "out")], capture_output=True, text=True, env=env,
        timeout=120, check=False)
    assert done.returncode == 0, done.stderr
    assert "evaluated 3" in done.stdout
    assert "WARNING" not in done.stderr, done.stderr
