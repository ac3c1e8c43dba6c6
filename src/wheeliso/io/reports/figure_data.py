"""The data behind the figures: one CSV of each figure's curves, beside it.

Units are in the column names; every value is written as the shortest text that reads back
as the same double (all the digits it carries): orjson's (:func:`_float_lines`) in the
long tables, ``repr`` in the short ones (``platform_3d``, ``mode_shapes``, the gain study
and the waterfall). The tables hold the results the
figures draw, on the same speeds, so their numbers equal the summary's at the marked points
(the peak amplitudes are taken over the same response speeds). Nothing is computed here
beyond choosing what to write.

==================================  ==============================================================
``campbell.csv``                    ``speed_rpm, branch, label, mode_type, frequency_hz,
                                    damping_ratio``: every tracked branch at every sweep speed
``transmission_<case>.csv``         ``speed_rpm`` and the amplitude of every input at the wheel
                                    CoM (``Fx_in_N`` ... ``Tz_in_N_m``) and output at O
                                    (``Fx_out_N`` ... ``Mz_out_N_m``), then the phase of each
                                    (``Fx_in_N_phase_deg`` ... ``Mz_out_N_m_phase_deg``:
                                    ``y(t) = amplitude cos(w t + phase)``, ``t = 0`` the
                                    wheel's reference angle), then each output's
                                    transmissibility (``Fx_out_N_transmissibility`` ...: its
                                    amplitude over that of the same load on a rigid mount;
                                    ``nan`` where the rigid mount transmits none)
``transmission_fe_vs_reduced.csv``  ``speed_rpm, case, model``, the outputs at O and their
                                    phases, for the FE model and the reduced model from its
                                    equivalent support
``platform_3d.csv``                 ``element, beam, segment`` and the end points ``x1_m`` ...
                                    ``z2_m`` of every beam element
``mode_shapes.csv``                 ``mode, frequency_hz, node`` with the node's position
                                    ``x_m, y_m, z_m`` and the mode's translations ``ux, uy, uz``
                                    (mode scaled to a largest translation of 1)
``control_<case>.csv``              ``time_s``, the disturbance inputs (``Fx_in_N`` ...) and
                                    every signal without and with control
                                    (``Fx_out_N_open_loop``, ``Fx_out_N_closed_loop``, ...;
                                    ``x_m``, ``alpha_rad``, ``Vs_<loop>_V``, ``Va_<loop>_V``)
``control_gain_study.csv``          ``gain``, ``Fx_out_N`` and each actuator's voltage
                                    amplitude ``Va_<loop>_V``
``run_up.csv``                      ``time_s, speed_rpm`` and the outputs at O, instantaneous:
                                    the record the run-up figure's envelope is taken from
                                    (:mod:`wheeliso.io.reports.run_up_files`)
==================================  ==============================================================
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import orjson

from wheeliso.models.outputs import output_channel
from wheeliso.units import to_rpm

if TYPE_CHECKING:
    from wheeliso.analysis.campbell import CampbellResult
    from wheeliso.analysis.response import DisturbanceResponse
    from wheeliso.control.study.results import ControlledResponse, GainStudy
    from wheeliso.fe.modes import NodalModes

__all__ = ["write_campbell_csv", "write_transmission_csv", "write_comparison_csv",
           "write_mesh_csv", "write_mode_shapes_csv", "write_controlled_csv",
           "write_gain_study_csv", "write_waterfall_csv", "WATERFALL_COLUMNS"]

#: Columns of ``waterfall.csv``: the outputs at O with their units.
WATERFALL_COLUMNS = ("speed_rpm", "harmonic", "frequency_hz", "Fx_out_N", "Fy_out_N",
                     "Fz_out_N", "Mx_out_N_m", "My_out_N_m", "Mz_out_N_m")


def _write(path: Path, header: Sequence[str], rows: Iterable[Sequence[Any]]) -> None:
    with path.open("w", encoding="utf-8", newline="") as fh:
        out = csv.writer(fh, lineterminator="\n")
        out.writerow(header)
        for row in rows:
            out.writerow([repr(v) if isinstance(v, float) else v for v in row])


#: How :func:`_float_lines` spells the values JSON has no number for (``repr``'s words).
_NOT_FINITE = (b"nan", b"inf", b"-inf")


def _float_lines(data: np.ndarray) -> bytes | bytearray:
    """The rows of a 2-D array of doubles as CSV lines, each value as its shortest text that
    reads back as the same double (``-0.0`` kept, ``nan``, ``inf`` and ``-inf`` spelt as
    ``repr`` spells them).

    orjson writes the numbers (compiled Rust): the digits ``repr`` writes, spelt as JSON
    spells them (``1e-7`` for ``1e-07``, ``0.00001`` for ``1e-05``, and before orjson 3.11.7
    ``1e30`` for ``1e+30``; Python's ``float``, numpy, pandas and spreadsheets read each
    spelling), and ``null`` for a value that is not finite, in the
    array's order, so each ``null`` is replaced by the word of the value in its place. The
    five control CSVs of ``zhou_li_2012_actuator_limits`` (130 005 rows x 58-59 columns)
    take 0.15 times the CPU to write that the ``%r`` of 512 rows at a time it replaced did
    (0.85 s against 5.5 s, in one process), itself as fast as ``repr`` of each value
    alone; numpy's ``astype(str)``, ``pandas.DataFrame.to_csv`` and ``%.17g`` (17 digits)
    were at most 20 % faster than that (issue 28, measured on the 2-core machine).

    The array goes to orjson flat (``[v,v,...]``: C order, row after row) and the comma
    after each row's last value becomes the line end, found among the commas by count
    (a number's text holds none): the bytes the rows' ``[[..],[..]]`` with ``],[``
    replaced gave, in 0.6 times the CPU (that replace and its copies cost what orjson's
    formatting did)."""
    data = np.ascontiguousarray(data, dtype=np.float64)
    if data.size == 0:
        return b""
    text = bytearray(orjson.dumps(data.reshape(-1), option=orjson.OPT_SERIALIZE_NUMPY))
    chars = np.frombuffer(text, dtype=np.uint8)
    width = data.shape[1]
    chars[np.flatnonzero(chars == ord(","))[width - 1::width]] = ord("\n")
    chars[-1] = ord("\n")  # the closing ``]``: the last line's end
    del chars
    del text[0]  # the opening ``[``
    bad = ~np.isfinite(data)
    if bad.any():
        v = data[bad]  # in C order, the order of the nulls in ``text``
        pieces = text.split(b"null")
        if len(pieces) != v.size + 1:
            raise RuntimeError(f"orjson wrote {len(pieces) - 1} nulls for {v.size} values "
                               "that are not finite")
        word = np.where(np.isnan(v), 0, np.where(v > 0, 1, 2)).tolist()
        parts: list[bytes | bytearray] = [b""] * (2 * v.size + 1)
        parts[0::2] = pieces
        parts[1::2] = [_NOT_FINITE[k] for k in word]
        return b"".join(parts)
    return text


def _write_columns(path: Path, header: Sequence[str], columns: Sequence[Any]) -> None:
    """All-float columns as :func:`_write` writes them, the values as
    :func:`_float_lines` spells them (the same doubles read back)."""
    data = np.column_stack([np.asarray(c, dtype=float) for c in columns])
    with path.open("wb") as fh:
        fh.write(_header_line(header))
        fh.write(_float_lines(data))


def _header_line(header: Sequence[str]) -> bytes:
    head = io.StringIO()
    csv.writer(head, lineterminator="\n").writerow(header)
    return head.getvalue().encode("utf-8")


def _cells(column: Any) -> list[bytes]:
    """One column's cells as :func:`_write` writes them: a float column's values as
    :func:`_float_lines` spells them, integers in decimal, text as the csv module quotes it
    (each distinct text once)."""
    a = np.asarray(column)
    if a.dtype.kind == "f":
        return bytes(_float_lines(a.reshape(-1, 1))).split(b"\n")[:-1]
    if a.dtype.kind in "iu":
        return [b"%d" % v for v in a.tolist()]
    quoted: dict[str, bytes] = {}
    for text in set(a.tolist()):
        line = io.StringIO()
        csv.writer(line, lineterminator="").writerow([text, ""])  # a cell among others
        quoted[text] = line.getvalue()[:-1].encode("utf-8")
    return [quoted[t] for t in a.tolist()]


def _write_table(path: Path, header: Sequence[str], columns: Sequence[Any]) -> None:
    """Columns of floats, integers or text (each column of one kind) as :func:`_write`
    writes their rows, a column at a time: the floats as :func:`_write_columns` spells
    them."""
    lines = [b",".join(row) for row in zip(*map(_cells, columns), strict=True)]
    with path.open("wb") as fh:
        fh.write(_header_line(header))
        fh.write(b"\n".join(lines) + b"\n" if lines else b"")


def _out_col(name: str) -> str:
    return f"{name}_{output_channel(name).key_unit}"


def _in_col(name: str) -> str:
    return f"{name}_in_{'N' if name.startswith('F') else 'N_m'}"


def write_campbell_csv(diagram: CampbellResult, path: Path) -> None:
    """``campbell.csv``: every branch at every speed of the diagram."""
    rpm, nb = np.asarray(to_rpm(diagram.speeds), dtype=float), diagram.n_branches
    _write_table(path, ("speed_rpm", "branch", "label", "mode_type", "frequency_hz",
                        "damping_ratio"),
                 (np.repeat(rpm, nb), np.tile(np.arange(nb), rpm.size),
                  np.tile(np.asarray(diagram.labels, dtype=str), rpm.size),
                  np.asarray(diagram.types, dtype=str).ravel(),
                  np.asarray(diagram.frequencies_hz, dtype=float).ravel(),
                  np.asarray(diagram.damping_ratios, dtype=float).ravel()))


def write_transmission_csv(resp: DisturbanceResponse, path: Path,
                           rigid: DisturbanceResponse | None = None) -> None:
    """``transmission_<case>.csv``: input and output amplitudes and phases per speed
    (:meth:`~wheeliso.analysis.response.DisturbanceResponse.columns`), and with ``rigid``
    (the same load on a rigid mount) each output's transmissibility."""
    from wheeliso.analysis.response import transmissibility

    cols = resp.columns()
    if rigid is not None:
        cols |= {f"{_out_col(n)}_transmissibility": transmissibility(resp, rigid, n)
                 for n in resp.output_names}
    _write_columns(path, tuple(cols), tuple(cols.values()))


def write_comparison_csv(pairs: Sequence[tuple[str, str, DisturbanceResponse]],
                         path: Path) -> None:
    """``transmission_fe_vs_reduced.csv``: ``(case, model, response)`` in long form, the
    outputs' amplitudes then their phases."""
    names = pairs[0][2].output_names
    header = [_out_col(n) for n in names]
    header += [f"{c}_phase_deg" for c in header]
    parts = []
    for case, model, resp in pairs:
        cols = resp.columns()
        n = np.size(cols["speed_rpm"])
        parts.append([cols["speed_rpm"], [case] * n, [model] * n, *(cols[c] for c in header)])
    _write_table(path, ("speed_rpm", "case", "model", *header),
                 [np.concatenate(c) for c in zip(*parts, strict=True)])


def write_mesh_csv(modes: NodalModes, path: Path) -> None:
    """``platform_3d.csv``: the beam elements drawn, with their end points [m]."""
    mesh = modes.mesh
    tags = {k: mesh.element_tags.get(k) for k in ("beam", "segment")}
    rows = []
    for e, (a, b) in enumerate(mesh.elements):
        p, q = mesh.nodes[a], mesh.nodes[b]
        rows.append((e, *(int(t[e]) if t is not None else "" for t in tags.values()),
                     *(float(v) for v in p), *(float(v) for v in q)))
    _write(path, ("element", "beam", "segment", "x1_m", "y1_m", "z1_m", "x2_m", "y2_m",
                  "z2_m"), rows)


def write_mode_shapes_csv(modes: NodalModes, path: Path) -> None:
    """``mode_shapes.csv``: the translations of each mode drawn, at every node."""
    mesh = modes.mesh
    rows = []
    for k, f in enumerate(modes.frequencies_hz):
        u = np.real(modes.shapes[k])[:, :3]
        u = u / (np.abs(u).max() or 1.0)
        rows += [(k + 1, float(f), int(mesh.node_ids[i]), *(float(v) for v in mesh.nodes[i]),
                  *(float(v) for v in u[i])) for i in range(mesh.n_nodes)]
    _write(path, ("mode", "frequency_hz", "node", "x_m", "y_m", "z_m", "ux", "uy", "uz"), rows)


def _signal_unit(name: str) -> str:
    """The unit suffix of a control-study signal (module docstring)."""
    if name.endswith("_out"):
        return output_channel(name).key_unit
    if name.startswith(("Vs_", "Va_")):
        return "V"
    return {"x": "m", "y": "m", "z": "m"}.get(name, "rad")


def write_controlled_csv(resp: ControlledResponse, path: Path) -> None:
    """``control_<case>.csv``: the disturbance and every signal without and with control."""
    cols = {**{_in_col(n): v for n, v in resp.input.items()},
            **{f"{n}_{_signal_unit(n)}_open_loop": v for n, v in resp.open_loop.items()},
            **{f"{n}_{_signal_unit(n)}_closed_loop": v for n, v in resp.closed_loop.items()}}
    _write_columns(path, ("time_s", *cols), (resp.t, *cols.values()))


def write_gain_study_csv(study: GainStudy, path: Path) -> None:
    """``control_gain_study.csv``: the steady amplitudes against the gain."""
    _write(path, ("gain", "Fx_out_N", *(f"Va_{n}_V" for n in study.loop_names)),
           ((float(g), float(study.Fx_out[i]), *(float(v) for v in study.actuator_voltages[i]))
            for i, g in enumerate(study.gains)))


def write_waterfall_csv(resp: DisturbanceResponse, path: Path) -> None:
    """``waterfall.csv``: one row per (speed, harmonic), the peak amplitude ``|Y_h|`` of each
    output at O.

    Harmonics ``h`` and ``-h`` share the frequency ``|h| W`` and are one sinusoid there
    (:class:`~wheeliso.analysis.response.DisturbanceResponse`): one row, ``harmonic = |h|``.
    """
    names = ["Fx_out", "Fy_out", "Fz_out", "Mx_out", "My_out", "Mz_out"]  # columns 4-9
    amps = {n: resp.amplitudes(n) for n in names}  # (n_harmonics, N) each
    rpm = to_rpm(resp.speeds)
    with path.open("w", encoding="utf-8", newline="") as fh:
        out = csv.writer(fh, lineterminator="\n")
        out.writerow(WATERFALL_COLUMNS)
        for j, r in enumerate(rpm):
            for i, h in enumerate(resp.orders):
                f_hz = h * abs(float(resp.speeds[j])) / (2 * np.pi)
                out.writerow([repr(float(r)), repr(h), repr(f_hz),
                              *(repr(float(amps[n][i, j])) for n in names)])
