"""The OP2 converter: tables of known modes written by pyNastran, read back and mapped.

pyNastran lives in its own venv (tests/fe/test_nastran.py says why and where); without it
these tests skip loudly, unless WHEELISO_REQUIRE_NASTRAN=1. pyNastran 1.4.1 writes an
OP2's geometry and eigenvector table but not its eigenvalue table (LAMA: its writer skips
it), so the file round trip checks the eigenvector and geometry mapping and the
eigenvalues the eigenvector table carries; the LAMA mapping (eigenvalues and generalised
masses by mode number) is checked on pyNastran objects built in the venv, handed to the
converter's reader function directly. The source modes are the example bus's, at four of
its nodes; every expected value is the source's, to single precision (the OP2's float32:
rtol 1e-6 over its 6e-8 round-off).
"""

from __future__ import annotations

import copy
import json
import os
import subprocess
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from wheeliso.cli import main
from wheeliso.errors import InputError
from wheeliso.structure.example_bus import example_bus
from wheeliso.structure.modal_file import load_structure
from wheeliso.structure.op2 import _READER, convert_op2, structure_from_tables

pytest.importorskip("xarray")
MAKER = Path(__file__).parent / "nastran" / "make_op2.py"
GRIDS = [101, 102, 201, 202]
NODES = ["wheel", "wheel_1", "telescope", "bench_1"]


def _python() -> str:
    from wheeliso.structure.op2 import nastran_python

    try:
        return nastran_python()
    except InputError as exc:
        message = f"PYNASTRAN TEST SKIPPED: {exc}"
        if os.environ.get("WHEELISO_REQUIRE_NASTRAN") == "1":
            pytest.fail(message)
        warnings.warn(message, stacklevel=2)
        pytest.skip(message)


def _spec(gen: float = 1.0, cd: int = 0) -> dict[str, Any]:
    bus = example_bus()
    lam = (2 * np.pi * bus.frequencies_hz) ** 2
    lam[:6] = [-3e-7, 1e-7, 2e-7, -1e-8, 5e-7, 8e-7]  # rigid modes at round-off
    shapes = np.stack([bus.node_shape(n) for n in NODES])  # grids x 6 x N
    return {"grids": GRIDS, "cd": [cd] + [0] * 3,
            "positions": [bus.node_positions_m[bus.node_index(n)].tolist() for n in NODES],
            "shapes": shapes.transpose(2, 0, 1).tolist(), "eigenvalues": lam.tolist(),
            "generalised_masses": [gen] * bus.n_modes, "ask": GRIDS}


def _run(args: list[str], spec: dict[str, Any]) -> str:
    out = subprocess.run([_python(), str(MAKER), *args], input=json.dumps(spec),
                         capture_output=True, text=True, timeout=300, check=False)
    assert out.returncode == 0, out.stderr[-3000:]
    return out.stdout


def _check_against_source(s: Any) -> None:
    bus = example_bus()
    assert s.node_names == tuple(str(g) for g in GRIDS)
    np.testing.assert_array_equal(s.frequencies_hz[:6], 0.0)
    np.testing.assert_allclose(s.frequencies_hz[6:], bus.frequencies_hz[6:], rtol=1e-6)
    for g, n in zip(GRIDS, NODES, strict=True):
        np.testing.assert_allclose(s.node_shape(str(g)), bus.node_shape(n), rtol=1e-6,
                                   atol=1e-6 * np.abs(bus.node_shape(n)).max())
        np.testing.assert_allclose(s.node_positions_m[s.node_index(str(g))],
                                   bus.node_positions_m[bus.node_index(n)], atol=1e-6)


@pytest.fixture(scope="module")
def lama_tables() -> dict[str, Any]:
    """The reader's tables of pyNastran objects (one venv run for the mapping tests)."""
    return json.loads(_run(["tables", str(_READER)], _spec()))


@pytest.fixture(scope="module")
def op2_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("op2") / "bus.op2"
    _run(["write", str(path)], _spec())
    return path


@pytest.mark.slow  # each OP2 read starts pyNastran in its venv: 3-6 s
def test_op2_file_round_trip(op2_file: Path, tmp_path: Path) -> None:
    s = convert_op2(op2_file, tmp_path / "bus.nc", interface=[101, 102], outputs=[201, 202],
                    damping=0.01, python=_python())
    _check_against_source(s)
    assert s.generalised_masses is None  # no LAMA in this file
    assert s.interface_nodes == ("101", "102") and s.output_nodes == ("201", "202")
    np.testing.assert_array_equal(s.damping_ratios[:6], 0.0)
    np.testing.assert_array_equal(s.damping_ratios[6:], 0.01)
    back = load_structure(tmp_path / "bus.nc")
    np.testing.assert_array_equal(back.shapes, s.shapes)


def test_lama_mapping_on_pynastran_objects(lama_tables: dict[str, Any]) -> None:
    s = structure_from_tables(lama_tables, interface=["101"], outputs=["201"], damping=0.005)
    _check_against_source(s)
    np.testing.assert_array_equal(s.generalised_masses, 1.0)


def test_not_mass_normalised_modes_refused(lama_tables: dict[str, Any]) -> None:
    """NORM=MAX modes: generalised masses far from 1, refused naming the OP2's field."""
    tables = copy.deepcopy(lama_tables)
    tables["lama"]["generalised_masses"] = [1.2] * len(tables["modes"])
    with pytest.raises(InputError, match=r"generalised_mass\[0\] = 1.2\d*: the shapes are "
                                         "not mass-normalised"):
        structure_from_tables(tables, interface=["101"], outputs=[], damping=0.0)


def test_output_frame_other_than_basic_refused(lama_tables: dict[str, Any]) -> None:
    tables = copy.deepcopy(lama_tables)
    tables["grids"]["101"]["cd"] = 5
    with pytest.raises(InputError, match="grid 101 gives its motion in coordinate system 5"):
        structure_from_tables(tables, interface=["101"], outputs=[], damping=0.0)


def test_negative_eigenvalue_above_rigid_bound_refused(lama_tables: dict[str, Any]) -> None:
    tables = copy.deepcopy(lama_tables)
    tables["lama"]["eigenvalues"][0] = -100.0
    with pytest.raises(InputError, match="mode 1 has eigenvalue -100 < 0"):
        structure_from_tables(tables, interface=["101"], outputs=[], damping=0.0)


@pytest.mark.slow
def test_missing_grid_and_bad_files_are_one_line(op2_file: Path, tmp_path: Path) -> None:
    with pytest.raises(InputError, match="has no eigenvector at grid 999"):
        convert_op2(op2_file, tmp_path / "x.nc", interface=[999], outputs=[], damping=0.0,
                    python=_python())
    text = tmp_path / "deck.op2"
    text.write_text("root:x:0:0:secret\n")
    with pytest.raises(InputError) as e:
        convert_op2(text, tmp_path / "x.nc", interface=[101], outputs=[], damping=0.0,
                    python=_python())
    assert "not an OP2 file" in str(e.value) and "secret" not in str(e.value)
    link = tmp_path / "link.op2"
    link.symlink_to(op2_file)
    with pytest.raises(InputError, match="symbolic link"):
        convert_op2(link, tmp_path / "x.nc", interface=[101], outputs=[], damping=0.0,
                    python=_python())
    cut = tmp_path / "cut.op2"
    cut.write_bytes(op2_file.read_bytes()[:300])
    with pytest.raises(InputError, match="cut.op2"):
        convert_op2(cut, tmp_path / "x.nc", interface=[101], outputs=[], damping=0.0,
                    python=_python())


@pytest.mark.slow
def test_cli_convert(op2_file: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                     capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setenv("WHEELISO_NASTRAN_PYTHON", _python())
    out = tmp_path / "bus.nc"
    rc = main(["structure", "convert", str(op2_file), "--interface", "101,102",
               "--outputs", "201,202", "--damping", "0.01", "--out", str(out)])
    assert rc == 0
    _check_against_source(load_structure(out))
    assert "30 modes" in capsys.readouterr().out
    rc = main(["structure", "convert", str(op2_file), "--interface", "999",
               "--damping", "0.01", "--out", str(tmp_path / "y.nc")])
    assert rc == 2 and "grid 999" in capsys.readouterr().err


@pytest.mark.parametrize(("options", "words"), [
    (["--damping", "1.5"], "--damping must be a ratio in [0, 1), got 1.5"),
    (["--damping", "0.01", "--name", "=cmd|' /C calc'!A0"],
     "--name = '=cmd|\\' /C calc\\'!A0' starts with '='"),
    (["--damping", "0.01", "--name", "-10 C bus"], "--name = '-10 C bus' starts with '-'"),
    (["--damping", "0.01", "--name", "bus\x1b[31m"], "--name must be one printable line"),
])
def test_cli_convert_checks_its_options_before_the_op2_is_read(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
        options: list[str], words: str) -> None:
    # the OP2 is not one and no pyNastran venv is named: reading it would be refused
    # otherwise, so the option's own line shows that nothing was read
    op2 = tmp_path / "bus.op2"
    op2.write_bytes(b"not an OP2")
    monkeypatch.setenv("WHEELISO_NASTRAN_PYTHON", str(tmp_path / "no-python"))
    rc = main(["structure", "convert", str(op2), "--interface", "101", *options,
               "--out", str(tmp_path / "bus.nc")])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and words in err[0], err
    assert "\x1b" not in err[0] and not (tmp_path / "bus.nc").exists()


def test_convert_op2_checks_the_damping_before_the_op2_is_read(tmp_path: Path) -> None:
    with pytest.raises(InputError, match=r"^damping must be a ratio in \[0, 1\), got 1.5$"):
        convert_op2(tmp_path / "missing.op2", tmp_path / "x.nc", interface=[101], outputs=[],
                    damping=1.5, python=str(tmp_path / "no-python"))
