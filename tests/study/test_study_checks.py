"""A study file is checked completely before the first design, and cannot send work to
someone else's machine (issue 21, sections 4, 5 and 6).

Through ``wheeliso study`` (the user's path): every refusal is exit 2 with one line naming
the key or option, before the output folder exists (so before any design is evaluated,
a cluster started or a scheduler contacted). The scheduler tests use no real cluster:
addresses that cannot connect, and in-process peers that are no Dask scheduler, each with
a short ``--scheduler-timeout`` (the connection to a real scheduler is
tests/study/test_study_dask.py's).
"""

from __future__ import annotations

import socket
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from wheeliso.cli import main
from wheeliso.errors import InputError
from wheeliso.study.study_file import load_study

ROOT = Path(__file__).resolve().parents[2]
REDUCED = ROOT / "src" / "wheeliso" / "data" / "zhou_li_2012.toml"  # the reduced model


def _study(tmp_path: Path, body: str) -> Path:
    p = tmp_path / "study.toml"
    p.write_text(f'[study]\ndesign = "{REDUCED}"\n{body}', "utf-8")
    return p


def _run(tmp_path: Path, body: str, *args: str, capsys: pytest.CaptureFixture[str]
         ) -> tuple[int, list[str], float]:
    out = tmp_path / "out"
    capsys.readouterr()
    start = time.monotonic()
    status = main(["study", str(_study(tmp_path, body)), "--out", str(out), "--quiet",
                   "--no-figures", *args])
    took = time.monotonic() - start
    lines = capsys.readouterr().err.splitlines()
    assert not out.exists(), "the refusal came after the output folder was made"
    return status, lines, took


GRID_H = ('kind = "grid"\n[[study.parameters]]\nkey = "support.h_AF_m"\n')
SAMPLE_H = ('kind = "sample"\n[study.sample]\nsamples = 2\n[[study.parameters]]\n'
            'key = "support.h_AF_m"\n')
OPTIMISE_H = ('kind = "optimise"\n[study.optimise]\nmaxiter = 1\npopsize = 5\n'
              '[[study.parameters]]\nkey = "support.h_AF_m"\n')
TOLERANCE_H = ('kind = "tolerance"\n[study.tolerance]\nsamples = 2\n[[study.parameters]]\n'
               'key = "support.h_AF_m"\n')
RANGE = "lower = 0.015\nupper = 0.025\n"
OK_TABLE = {"grid": "[study.grid]\n", "sample": "", "optimise": "", "tolerance": ""}


# ---------------------------------------------------------------- parameters (section 4)
@pytest.mark.parametrize(("body", "expect"), [
    # the range was silently ignored beside values
    (GRID_H + "values = [0.02, 0.021]\n" + RANGE + "n = 5\n",
     "study.parameters support.h_AF_m: give values = [...] or lower, upper and n, not both "
     "(values replace the range; got values and lower, upper, n)"),
    (GRID_H + "values = [0.02, 0.021]\nn = 5\n", "got values and n)"),
    (GRID_H + "values = [0.02, 0.021]\nupper = 0.03\n", "got values and upper)"),
    # keys the kind does not read
    (SAMPLE_H + RANGE + "n = 5\n",
     "study.parameters support.h_AF_m: n is not read by a study of kind = \"sample\" (it "
     "reads lower, upper)"),
    (SAMPLE_H + RANGE + "tolerance = 1e-3\n", 'tolerance is not read by a study of kind = "'),
    (OPTIMISE_H + RANGE + "n = 3\n", 'n is not read by a study of kind = "optimise"'),
    (TOLERANCE_H + "tolerance = 1e-3\n" + RANGE,
     'lower, upper are not read by a study of kind = "tolerance" (it reads distribution, '
     "sigmas, tolerance, tolerance_percent)"),
    (GRID_H + "values = [0.02, 0.021]\ntolerance_percent = 5.0\n[study.grid]\n",
     'tolerance_percent is not read by a study of kind = "grid"'),
])
def test_parameter_keys_a_kind_does_not_read_are_refused(tmp_path, capsys, body, expect):
    status, lines, _ = _run(tmp_path, body, "--serial", capsys=capsys)
    assert status == 2 and len(lines) == 1, lines
    assert expect in lines[0], lines[0]


# ------------------------------------------- the ends of a range, by the key's rules (4)
@pytest.mark.parametrize(("body", "expect"), [
    # support.h_AF_m: 0 .. 10 m (docs/input.md); the base design's is 0.02 m
    (GRID_H + "lower = -0.01\nupper = 0.03\nn = 3\n[study.grid]\n",
     "study.parameters support.h_AF_m: lower = -0.01 m is outside the key's range: "
     "support.h_AF_m must be >= 0 m and <= 10 m"),
    (GRID_H + "values = [0.02, 20.0]\n[study.grid]\n", "max(values) = 20 m is outside"),
    (SAMPLE_H + "lower = 0.01\nupper = 1e300\n", "upper = 1e+300 m is outside"),
    (TOLERANCE_H + "tolerance = 0.05\n", "nominal - tolerance = -0.03 m is outside"),
    # a mass of 1e-300 kg (>= 1 g) and a list item (each stiffness >= 1 N/m)
    ('kind = "grid"\n[[study.parameters]]\nkey = "wheel.base_mass_kg"\n'
     "values = [2.0, 1e-300]\n[study.grid]\n",
     "min(values) = 1e-300 kg is outside the key's range: wheel.base_mass_kg must be >= "
     "0.001 kg"),
    ('kind = "grid"\n[[study.parameters]]\nkey = "support.stiffness_N_per_m[2]"\n'
     "values = [46056.0, 1e-9]\n[study.grid]\n",
     "support.stiffness_N_per_m[2] (kz) must be >= 1 N/m"),
])
def test_a_range_outside_its_keys_bounds_is_refused(tmp_path, capsys, body, expect):
    status, lines, _ = _run(tmp_path, body, "--serial", capsys=capsys)
    assert status == 2 and len(lines) == 1, lines
    assert expect in lines[0], lines[0]


def test_a_check_coupling_two_parameters_leaves_the_point_to_its_row(tmp_path):
    # a strip 12 mm thick is refused beside the base's 10 mm width but not beside 14 mm:
    # such a point is a row with its error (docs/studies.md), the study is not refused
    p = tmp_path / "study.toml"
    p.write_text(f'[study]\ndesign = "{ROOT / "examples" / "zhou_li_2012_platform.toml"}"\n'
                 'kind = "grid"\n[[study.parameters]]\nkey = "platform.strip_thickness_m"\n'
                 "values = [0.0015, 0.012]\n[[study.parameters]]\n"
                 'key = "platform.strip_width_m"\nvalues = [0.010, 0.014]\n', "utf-8")
    assert load_study(p).parameters[0].values == (0.0015, 0.012)


# ------------------------------------------------ metrics, objective, constraints (4)
@pytest.mark.parametrize(("body", "expect"), [
    (GRID_H + 'values = [0.02, 0.021]\n[study.grid]\nmetric = "peak_Fx_out"\n',
     "study.grid.metric = 'peak_Fx_out' is not a column of the study's table; did you mean "
     "'peak_Fx_out_N'?"),
    # a real column of a metric the study does not compute
    ('metrics = ["peaks"]\n' + GRID_H
     + 'values = [0.02, 0.021]\n[study.grid]\nmetric = "critical_speed_rpm"\n',
     "study.grid.metric = 'critical_speed_rpm' is not a column"),
    (SAMPLE_H.replace("samples = 2\n", 'samples = 2\nmetric = "mass"\n') + RANGE,
     "study.sample.metric = 'mass' is not a column"),
    (OPTIMISE_H.replace("popsize = 5\n", 'popsize = 5\nobjective = "peek_Fx_out_N"\n')
     + RANGE, "study.optimise.objective = 'peek_Fx_out_N' is not a column"),
    (OPTIMISE_H.replace("popsize = 5\n", 'popsize = 5\npareto = "wheel_mass"\n') + RANGE,
     "study.optimise.pareto = 'wheel_mass' is not a column"),
    (OPTIMISE_H.replace("popsize = 5\n", 'popsize = 5\nconstraints = '
                        '["margin_first_six_below_limit", "margin_seventh"]\n') + RANGE,
     "study.optimise.constraints[1] = 'margin_seventh' is not a column"),
])
def test_a_wrong_column_is_refused_before_any_design(tmp_path, capsys, body, expect):
    status, lines, _ = _run(tmp_path, body, "--serial", capsys=capsys)
    assert status == 2 and len(lines) == 1, lines
    assert expect in lines[0], lines[0]


def test_a_wrong_metric_is_refused_before_the_scheduler_is_contacted(tmp_path, capsys):
    # port 1 refuses; distributed would retry it for the whole timeout of 60 s
    body = GRID_H + 'values = [0.02, 0.021]\n[study.grid]\nmetric = "nope"\n'
    status, lines, took = _run(tmp_path, body, "--scheduler", "tcp://127.0.0.1:1",
                               "--scheduler-timeout", "60", capsys=capsys)
    assert status == 2 and len(lines) == 1 and "study.grid.metric = 'nope'" in lines[0]
    assert took < 30.0


# ------------------------------------------------------------------- addresses (5, 6)
@pytest.mark.parametrize(("address", "why"), [
    ("inproc://x", "(the scheme 'inproc'; tcp or tls only)"),
    ("file://", "(the scheme 'file'; tcp or tls only)"),
    ("file:///etc/passwd", "(the scheme 'file'"),
    ("ucx://host:8786", "(the scheme 'ucx'"),
    ("localhost:8786", "(the scheme 'localhost'"),
    ("scheduler-host", "(no scheme"),
    ("", "(no scheme"),
    ("tcp://host", "(no port)"),
    ("tcp://:8786", "(no host)"),
    ("tcp://host:0", "(port 0)"),
    ("tcp://host:65536", "(the port is no number in 1..65535"),
    ("tcp://host:port", "(the port is no number in 1..65535"),
    ("tcp://[::1:8786", "(the port is no number in 1..65535, or the host is malformed)"),
    ("tcp://me@host:8786", "no user may precede the host"),
    ("tcp://host:8786/run", "nothing may follow the port"),
    ("tcp://host:8786?x=1", "nothing may follow the port"),
])
def test_a_bad_scheduler_address_is_one_line_before_anything(tmp_path, capsys, address, why):
    body = GRID_H + "values = [0.02, 0.021]\n[study.grid]\n"
    status, lines, took = _run(tmp_path, body, "--scheduler", address, capsys=capsys)
    assert status == 2 and len(lines) == 1, lines
    assert lines[0].startswith("wheeliso: error: --scheduler must be a Dask scheduler "
                               "address tcp://HOST:PORT or tls://HOST:PORT (port 1..65535)")
    assert why in lines[0]


@pytest.mark.parametrize("address", ["tcp://127.0.0.1:8786", "tls://scheduler.example:443",
                                     "tcp://[::1]:8786", "tcp://host:1", "tcp://host:65535",
                                     "tcp://host:8786/"])
def test_good_addresses_pass(address):
    from wheeliso.study.executors import check_scheduler_address

    assert check_scheduler_address(address, "--scheduler") == address


@pytest.mark.parametrize("timeout", ["0", "-1", "nan", "601"])
def test_the_timeout_is_bounded(tmp_path, capsys, timeout):
    body = GRID_H + "values = [0.02, 0.021]\n[study.grid]\n"
    status, lines, _ = _run(tmp_path, body, "--scheduler", "tcp://127.0.0.1:1",
                            "--scheduler-timeout", timeout, capsys=capsys)
    assert status == 2 and len(lines) == 1
    assert "--scheduler-timeout must be > 0 and <= 600 s" in lines[0]


# ---------------------------------------------------- a scheduler that does not answer (5)
@pytest.fixture
def peer(request) -> Iterator[str]:
    """A TCP server on 127.0.0.1 that is no Dask scheduler: ``garbage`` sends bytes Dask
    reads as a frame of exabytes, ``http`` answers like a web server, ``silent`` accepts
    and says nothing."""
    mode = request.param
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen()
    server.settimeout(0.2)
    stop = threading.Event()
    held: list[socket.socket] = []

    def serve() -> None:
        while not stop.is_set():
            try:
                conn, _ = server.accept()
            except OSError:
                continue
            held.append(conn)
            try:
                if mode == "garbage":
                    conn.sendall(b"\xff" * 64 + b"SSH-2.0-OpenSSH_9.0\r\n" * 10)
                elif mode == "http":
                    conn.sendall(b"HTTP/1.1 200 OK\r\nContent-Length: 2\r\n\r\nok")
            except OSError:
                pass

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    yield f"tcp://127.0.0.1:{server.getsockname()[1]}"
    stop.set()
    thread.join()
    for c in held:
        c.close()
    server.close()


@pytest.mark.parametrize("peer", ["garbage", "http", "silent"], indirect=True)
def test_a_peer_that_is_no_scheduler_is_exit_2_within_the_timeout(tmp_path, capsys, peer):
    body = GRID_H + "values = [0.02, 0.021]\n[study.grid]\n"
    status, lines, took = _run(tmp_path, body, "--scheduler", peer, "--scheduler-timeout",
                               "1.5", capsys=capsys)
    assert status == 2 and len(lines) == 1, lines
    assert f"--scheduler '{peer}': no Dask scheduler answered within 1.5 s" in lines[0]
    assert took < 10.0  # the timeout and the import of distributed


def test_a_refused_port_is_exit_2_within_the_timeout(tmp_path, capsys):
    body = GRID_H + "values = [0.02, 0.021]\n[study.grid]\n"
    status, lines, took = _run(tmp_path, body, "--scheduler", "tcp://127.0.0.1:1",
                               "--scheduler-timeout", "0.5", capsys=capsys)
    assert status == 2 and len(lines) == 1, lines
    assert "no Dask scheduler answered within 0.5 s (--scheduler-timeout" in lines[0]
    assert took < 10.0


# ---------------------------------------------------- [study] scheduler needs trust (6)
def test_a_study_files_scheduler_is_refused_without_trust(tmp_path, capsys):
    body = ('scheduler = "tcp://127.0.0.1:1"\n' + GRID_H
            + "values = [0.02, 0.021]\n[study.grid]\n")
    status, lines, took = _run(tmp_path, body, capsys=capsys)
    assert status == 2 and len(lines) == 1, lines
    assert "study.scheduler = 'tcp://127.0.0.1:1': a study file does not choose where its " \
           "designs run" in lines[0]
    assert "--trust-study-scheduler" in lines[0]
    assert took < 10.0  # nothing contacted, no cluster started


def test_a_trusted_study_scheduler_is_checked_and_timed(tmp_path, capsys):
    body = ('scheduler = "tcp://127.0.0.1:1"\n' + GRID_H
            + "values = [0.02, 0.021]\n[study.grid]\n")
    status, lines, took = _run(tmp_path, body, "--trust-study-scheduler",
                               "--scheduler-timeout", "0.5", capsys=capsys)
    assert status == 2 and len(lines) == 1, lines
    assert "'tcp://127.0.0.1:1': no Dask scheduler answered within 0.5 s" in lines[0]
    assert took < 10.0


@pytest.mark.parametrize("address", ["inproc://x", "tcp://host", "file:///tmp/s"])
def test_a_study_files_address_is_checked_on_reading(tmp_path, address):
    path = _study(tmp_path, f'scheduler = "{address}"\n' + GRID_H
                  + "values = [0.02, 0.021]\n[study.grid]\n")
    with pytest.raises(InputError, match=r"study\.scheduler must be a Dask scheduler "
                                         r"address tcp://HOST:PORT"):
        load_study(path)
