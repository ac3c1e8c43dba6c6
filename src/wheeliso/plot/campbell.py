"""Campbell diagram figure."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from wheeliso.plot.style import MODE_STYLE, new_axes
from wheeliso.units import to_rpm

if TYPE_CHECKING:
    from wheeliso.analysis.campbell import CampbellResult
    from wheeliso.analysis.critical import CriticalSpeed


def plot_campbell(
    result: CampbellResult,
    ax: Any = None,
    *,
    critical: Sequence[CriticalSpeed] = (),
    speed_range: tuple[float, float] | None = None,
    orders: Sequence[int] = (1,),
    title: str | None = None,
    speed_max: float | None = None,
    frequency_max_hz: float | None = None,
) -> Any:
    """Draw natural frequency [Hz] versus spin speed [rpm].

    Branches are styled by whirl direction / mode type, the lines
    ``omega = k Omega`` are drawn for ``orders``, critical speeds are marked (filled:
    excited by imbalance; open: not), and the working range ``speed_range`` [rad/s]
    of |Omega| is shaded. ``speed_max`` [rad/s] and ``frequency_max_hz`` crop the view
    (default: the whole grid, and every branch's range).
    """
    ax = new_axes(ax)
    x = np.asarray(to_rpm(result.speeds))
    f = result.frequencies_hz
    seen: set[str] = set()
    for b, label in enumerate(result.labels):
        colour, style, text = MODE_STYLE.get(label, ("black", "-", label))
        ax.plot(x, f[:, b], color=colour, linestyle=style, linewidth=1.6,
                label=None if label in seen else text)
        seen.add(label)
    for k in orders:
        lbl = r"$\omega = \Omega$" if k == 1 else rf"$\omega = {k}\,\Omega$"
        ax.plot(x, k * np.abs(x) / 60.0, color="black", linewidth=1.0, label=lbl)
    if speed_range is not None:
        lo, hi = (float(to_rpm(v)) for v in speed_range)
        ax.axvspan(lo, hi, color="tab:orange", alpha=0.12, label="working speed range")
    for i, c in enumerate(critical):
        filled = c.excited_by_imbalance
        ax.plot(float(to_rpm(c.speed)), c.frequency_hz, marker="o", markersize=7,
                markerfacecolor="black" if filled else "none", markeredgecolor="black",
                linestyle="none",
                label=("critical speed (imbalance-excited)" if filled else
                       "crossing, not imbalance-excited") if i == _first(critical, filled)
                else None)
        if filled:
            ax.annotate(f"{to_rpm(c.speed):.0f} rpm", (float(to_rpm(c.speed)), c.frequency_hz),
                        textcoords="offset points", xytext=(6, -12), fontsize=8)
    x_max = float(x[-1]) if speed_max is None else float(to_rpm(speed_max))
    ax.set_xlim(float(x[0]), x_max)
    f_max = 1.05 * float(np.nanmax(f)) if frequency_max_hz is None else frequency_max_hz
    ax.set_ylim(0.0, f_max)
    ax.set_xlabel("spin speed [rpm]")
    ax.set_ylabel("natural frequency [Hz]")
    ax.set_title(title or f"Campbell diagram: {result.system_name}")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    return ax


def _first(critical: Sequence[CriticalSpeed], filled: bool) -> int:
    for i, c in enumerate(critical):
        if c.excited_by_imbalance == filled:
            return i
    return -1
