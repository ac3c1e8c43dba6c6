"""``spectra.csv`` and the spectra figures (forces, moments): the spectra at O as computed
by the pipeline.

``spectra.csv`` is tidy: one row per (source, disturbance, mount, frequency). The sources
have their own frequency grids (a speed-averaged spectrum spans its harmonics' speeds,
a broadband one its table's band, refined at the resonances), so a wide table would
need interpolation; filtered by ``source``, ``disturbance`` and ``mount`` each group is
one curve.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso.io.reports.figure_data import _write_table
from wheeliso.models.outputs import TRANSMITTED_OUTPUTS

if TYPE_CHECKING:
    from wheeliso.analysis.spectra import Spectra
    from wheeliso.pipeline import DesignAnalysis

__all__ = ["SPECTRA_COLUMNS", "spectra_figure", "write_spectra_csv"]


def _squared(key_unit: str) -> str:
    """``"N"`` -> ``"N2"``, ``"N_m"`` -> ``"N2_m2"`` (the unit of a square)."""
    return "_".join(f"{u}2" for u in key_unit.split("_"))


_PSD = tuple(f"{c.name}_{_squared(c.key_unit)}_per_Hz" for c in TRANSMITTED_OUTPUTS)
_CUM = tuple(f"{c.name}_cumulative_rms_{c.key_unit}" for c in TRANSMITTED_OUTPUTS)
#: Columns of ``spectra.csv``: the key columns, the one-sided PSD of each output at O
#: (``Fx_out_N2_per_Hz`` ... ``Mz_out_N2_m2_per_Hz``) and its cumulative RMS from 0 Hz
#: (``Fx_out_cumulative_rms_N`` ...).
SPECTRA_COLUMNS = ("source", "disturbance", "mount", "frequency_hz", *_PSD, *_CUM)


def write_spectra_csv(spectra: Spectra, path: Path) -> None:
    """Write every entry of ``spectra``, isolator rows then hard-mounted rows."""
    names = [c.name for c in TRANSMITTED_OUTPUTS]
    parts = []
    for e in spectra.entries:
        for mount, sp in (("isolator", e.isolator), ("hard_mounted", e.hard_mounted)):
            cols = [sp.index(n) for n in names]
            psd, cum = np.asarray(sp.psd, dtype=float), np.asarray(sp.cumulative_rms, dtype=float)
            n = np.size(sp.frequencies_hz)
            parts.append([[e.source] * n, [e.name] * n, [mount] * n,
                          np.asarray(sp.frequencies_hz, dtype=float),
                          *(psd[:, j] for j in cols), *(cum[:, j] for j in cols)])
    columns: list[Any] = ([np.concatenate(c) for c in zip(*parts, strict=True)] if parts
                          else [[] for _ in SPECTRA_COLUMNS])
    _write_table(path, SPECTRA_COLUMNS, columns)


def spectra_figure(analysis: DesignAnalysis, quantity: str) -> Any:
    """The figure of ``analysis.spectra`` of the forces or the moments at O
    (``quantity``): PSD and cumulative RMS, isolator vs hard mount, one row per source
    (the report draws the two, so that two processes share them)."""
    from wheeliso.plot.spectra import plot_spectra
    from wheeliso.plot.style import fixed_suptitle

    assert analysis.spectra is not None
    fig = plot_spectra(analysis.spectra, quantities=(quantity,))
    fixed_suptitle(fig, f"Spectra of the {quantity}s at O, on the isolator and "
                   f"hard-mounted ({analysis.design.name})", 64)
    return fig
