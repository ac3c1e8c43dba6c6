"""Speed-averaged spectrum of a harmonic disturbance: the jitter-budget PSD of a wheel.

Derivation
----------
At a fixed spin speed ``W`` a harmonic of order ``h`` gives the output
``y_h(t) = Re(Y_h(W) e^{i |h| W t})`` (:mod:`wheeliso.analysis.response`): a sinusoid of
time-averaged power ``|Y_h|^2 / 2`` at the frequency ``f = |h| |W| / 2 pi``. Its
one-sided power spectrum is the line ``(|Y_h|^2 / 2) delta(f - |h| |W| / 2 pi)``;
harmonics of different ``|h|`` are sinusoids of different frequencies, so their powers
add (harmonics ``h`` and ``-h`` share one frequency and are superposed first, as in the
response).

Let the speed be a random variable of density ``p(W)`` (:class:`SpeedDistribution`:
the wheel spends the fraction ``p(W) dW`` of its life near ``W``). The expected power
spectrum is the average of the lines over ``W``::

    S(f) = sum_h integral (|Y_h(W)|^2 / 2) p(W) delta(f - |h| |W| / 2 pi) dW
         = sum_h sum_{W = +-2 pi f / |h|} (|Y_h(W)|^2 / 2) p(W) (2 pi / |h|)

since ``delta(f - |h| |W| / 2 pi) = (2 pi / |h|) delta(|W| - 2 pi f / |h|)``; the
factor ``2 pi / |h| = |dW / df|`` is the Jacobian that spreads the sinusoid's power
over the frequencies its speed visits. Integrating over ``f`` undoes the change of
variables, so the mean square is the speed average of the harmonics' powers::

    RMS^2 = integral_0^inf S(f) df = sum_h E_W[|Y_h(W)|^2 / 2].

Closed forms: one harmonic of constant amplitude ``A`` and ``W`` uniform on ``[W1, W2]``
(``0 <= W1``) give ``S = A^2 / (2 (f2 - f1))`` on ``[f1, f2] = |h| [W1, W2] / 2 pi``
and ``RMS = A / sqrt(2)``; an imbalance ``Us W^2`` hard-mounted gives
``S(f) = Us^2 (2 pi f / h)^4 / 2 * (2 pi / h) / (W2 - W1)`` and
``RMS^2 = Us^2 E[W^4] / 2 = Us^2 (W2^5 - W1^5) / (10 (W2 - W1))``.

Signed speeds and zero speed: the response is solved at the signed speed (the
gyroscopic term ``W G1`` changes sign with it), and both signs map onto the same
frequency ``|h| |W| / 2 pi``: a reaction wheel's range ``[-R, R]`` is two branches.
``W = 0`` (where a harmonic is a static load) has probability zero under a density; the
spectrum there is finite and enters the integrals like any other point.

Numerics
--------
For each disturbance and each sign of the speed the response is solved on a speed grid
refined adaptively (batched solves, :func:`~wheeliso.analysis.response.disturbance_response`):
a uniform start, plus the distribution's bin edges and the speeds where a harmonic line
``|h| |W|`` crosses a Campbell branch (resonances), each interval split while its
midpoint departs from the linear interpolant by more than the tolerance. On that grid
``|Y_h|^2 / 2`` is linear between nodes and ``p`` constant, so the mean square and its
cumulative against frequency, ``MS(f) = sum_h integral_{|W| <= 2 pi f / |h|} (|Y_h|^2 / 2)
p dW``, are exact (piecewise quadratic in ``|W|``). The PSD is reported on a log-spaced
frequency grid as the average over each grid cell, ``(MS(b_{i+1}) - MS(b_i)) / (b_{i+1} -
b_i)`` (the derivative ``dMS/df`` is the formula above, Jacobian included): the cells add
up to the mean square, and a resonance narrower than a cell keeps its area (the usual
reading of a measured, bin-averaged PSD). The response grid of the pipeline's sweeps is
not reused: it has one or two speeds across a lightly damped resonance, and a crossing
inside the speed range dominates an isolator's mean square.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from wheeliso.analysis.campbell import CampbellResult
from wheeliso.analysis.response import disturbance_response
from wheeliso.analysis.spectrum_settings import SpeedDistribution
from wheeliso.disturbance import Disturbance
from wheeliso.errors import InputError
from wheeliso.models.system import SecondOrderSystem
from wheeliso.wheel import Wheel

__all__ = ["DECADES", "MAX_EVALUATIONS", "MAX_SPEED_NODES", "RTOL", "UndampedResonance",
           "crossing_speeds", "frequency_grid", "harmonic_powers", "node_budget", "speed_average"]

FloatArray = NDArray[np.float64]
#: The frequency grid reaches at most this many decades below its top (a range from 0
#: rpm has no lowest frequency; the cumulative includes what lies below the grid).
DECADES = 3
#: Target relative error of the mean square (estimated from the midpoint test).
RTOL = 1e-5
#: Speeds of the uniform start of each branch of the refinement.
INITIAL_NODES = 201
#: Most speeds of one branch: refining beyond them means the mean square diverges
#: (an undamped resonance inside the speed range).
MAX_SPEED_NODES = 50_000
#: Most (speed, harmonic) pairs of one branch; the speeds allowed shrink for a table of
#: many harmonics (``|Y_h|^2`` of 12 outputs is held for each pair), never below 4 starts.
MAX_EVALUATIONS = 2_000_000
#: Pairs solved per batch (each holds the dofs' phasors).
CHUNK_EVALUATIONS = 200_000
#: Relative offsets of the seeds around a resonance crossing (fine to coarse).
_SEED_OFFSETS = 10.0 ** np.linspace(-6.0, -1.0, 11)

Evaluate = Callable[[FloatArray], FloatArray]


class UndampedResonance(InputError):
    """A resonance with (almost) no damping makes a spectrum's mean square infinite; the
    pipeline adds the design's damping keys to the message."""


def crossing_speeds(campbell: CampbellResult, order: float) -> FloatArray:
    """``|W| >= 0`` [rad/s] where the line ``f = |order| |W| / 2 pi`` crosses a branch.

    Linear interpolation between the diagram's speeds; the natural frequencies at
    ``-W`` equal those at ``W`` (``M, C, K`` symmetric and ``G1`` skew-symmetric: the
    transposed eigenproblem at ``-W`` is the one at ``W``), so they hold for both signs.
    """
    w = np.abs(campbell.speeds)
    d = campbell.frequencies_hz - abs(order) * w[:, None] / (2 * math.pi)  # (N, b)
    i, b = np.nonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0)
    t = d[i, b] / (d[i, b] - d[i + 1, b])
    return np.asarray(w[i] + t * (w[i + 1] - w[i]), dtype=float)


def _integral(nodes: FloatArray, g: FloatArray, dist: SpeedDistribution) -> FloatArray:
    """``sum_h integral g_h p dW`` per column of ``g`` (n_h, N, q): trapezoids."""
    mid = 0.5 * (nodes[1:] + nodes[:-1])
    wts = dist.density(mid) * np.diff(nodes)
    return np.asarray(np.einsum("hiq,i->q", 0.5 * (g[:, 1:] + g[:, :-1]), wts), dtype=float)


def node_budget(n_harmonics: int) -> int:
    """Most speeds of one branch for ``n_harmonics`` harmonics."""
    return int(min(MAX_SPEED_NODES, max(4 * INITIAL_NODES, MAX_EVALUATIONS // n_harmonics)))


def _seeds(centres: FloatArray, lo: float, hi: float, room: int) -> FloatArray:
    """Speeds around each resonance centre inside ``(lo, hi)``, fine to coarse; only the
    centres if the offsets would take more than ``room`` speeds, none if those would."""
    c = centres[(centres > lo) & (centres < hi)]
    around = np.concatenate([1.0 - _SEED_OFFSETS, 1.0 + _SEED_OFFSETS])
    full = np.concatenate([c, (around[:, None] * c[None, :]).ravel()])
    out = full if full.size <= room else (c if c.size <= room else np.zeros(0))
    return out[(out > lo) & (out < hi)]


def _refine(evaluate: Evaluate, dist: SpeedDistribution, lo: float, hi: float,
            seeds: FloatArray, rtol: float, what: str, budget: int
            ) -> tuple[FloatArray, FloatArray]:
    """Speeds in ``[lo, hi]`` and ``g`` (n_h, N, q) there, refined until the trapezoid's
    midpoint error estimate is below ``rtol`` of each column's mean square."""
    edges = np.asarray(dist.edges, dtype=float)
    nodes = np.unique(np.concatenate([np.linspace(lo, hi, INITIAL_NODES),
                                      edges[(edges > lo) & (edges < hi)]]))
    nodes = np.unique(np.concatenate([nodes, _seeds(seeds, lo, hi, budget // 4)]))
    g = evaluate(nodes)
    ca, cb = nodes[:-1], nodes[1:]
    est = np.inf
    while ca.size:
        if nodes.size + ca.size > budget:
            raise UndampedResonance(
                f"the speed-averaged spectrum of {what} does not converge within "
                f"{budget} speeds (MAX_SPEED_NODES, or MAX_EVALUATIONS = {MAX_EVALUATIONS} "
                f"over the harmonics; estimated relative error {est:.2g}): an undamped or "
                "nearly undamped resonance in the speed range; add damping")
        m = 0.5 * (ca + cb)
        gm = evaluate(m)
        ga, gb = g[:, np.searchsorted(nodes, ca)], g[:, np.searchsorted(nodes, cb)]
        # trapezoid on [a, b] minus the two trapezoids on its halves
        err = np.abs(0.5 * (ga + gb) - gm).sum(axis=0) * (0.5 * (cb - ca)
                                                          * dist.density(m))[:, None]
        order = np.argsort(np.concatenate([nodes, m]), kind="stable")
        nodes = np.concatenate([nodes, m])[order]
        g = np.concatenate([g, gm], axis=1)[:, order]
        total = _integral(nodes, g, dist)
        scale = np.maximum(total, 1e-12 * max(float(total.max()), 1e-300))
        rel = (err / scale).max(axis=1)
        est = float(rel.sum())
        flag = rel > rtol / (nodes.size - 1)
        ca, cb = np.concatenate([ca[flag], m[flag]]), np.concatenate([m[flag], cb[flag]])
    return nodes, g


def _branches(dist: SpeedDistribution) -> list[tuple[float, float]]:
    """The signed sub-ranges of the support on which ``|W|`` is monotone."""
    lo, hi = dist.support
    out = []
    if lo < 0.0:
        out.append((lo, min(hi, 0.0)))
    if hi > 0.0:
        out.append((max(lo, 0.0), hi))
    return out


def frequency_grid(orders: tuple[float, ...], dist: SpeedDistribution, n: int
                   ) -> FloatArray:
    """``n`` log-spaced frequencies [Hz] over the harmonics' range (at most
    :data:`DECADES` decades)."""
    lo, hi = dist.support
    top = max(abs(lo), abs(hi))
    bottom = 0.0 if lo <= 0.0 <= hi else min(abs(lo), abs(hi))
    f_hi = max(orders) * top / (2 * math.pi)
    f_lo = max(min(orders) * bottom / (2 * math.pi), f_hi * 10.0 ** -DECADES)
    return np.geomspace(f_lo, f_hi, n)


def _cumulative(x: FloatArray, nodes: FloatArray, g: FloatArray, wdens: FloatArray
                ) -> FloatArray:
    """``integral_{nodes[0]}^{x} g p dW`` (len(x), q) of ``g`` linear between ``nodes``
    (ascending) and ``p`` constant (``wdens``) on each interval: exact, piecewise
    quadratic; 0 below the nodes, the total above."""
    h = np.diff(nodes)
    c = np.concatenate([np.zeros((1, g.shape[1])), np.cumsum(
        0.5 * (g[1:] + g[:-1]) * (wdens * h)[:, None], axis=0)])
    xc = np.clip(x, nodes[0], nodes[-1])
    i = np.clip(np.searchsorted(nodes, xc, side="right") - 1, 0, h.size - 1)
    t = (xc - nodes[i])[:, None]
    slope = (g[i + 1] - g[i]) / h[i][:, None]
    return np.asarray(c[i] + wdens[i][:, None] * (g[i] * t + 0.5 * slope * t**2), dtype=float)


def speed_average(
    evaluate: Evaluate, orders: tuple[float, ...], dist: SpeedDistribution,
    frequencies_hz: FloatArray, *, seeds: FloatArray, rtol: float = RTOL, what: str = "",
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """PSD (F, q), cumulative mean square (F, q) at ``frequencies_hz`` and mean square (q,).

    ``evaluate(speeds)`` gives ``|Y_h(W)|^2 / 2`` as (n_h, len(speeds), q) for the
    harmonics ``|h| = orders``; ``seeds`` are ``|W|`` of resonances (both signs used).
    The PSD at ``f_i`` is the average over its cell ``[b_i, b_{i+1}]`` (``b`` the
    geometric midpoints between the frequencies, the ends at the first and last), from
    the exact cumulative: the cells add up to the mean square above ``f_0``, and a
    resonance narrower than a cell keeps its area.
    """
    f = np.asarray(frequencies_hz, dtype=float)
    b = np.concatenate([f[:1], np.sqrt(f[1:] * f[:-1]), f[-1:]])
    x = np.concatenate([f, b])
    cum: FloatArray | float = 0.0
    total: FloatArray | float = 0.0
    for lo, hi in _branches(dist):
        sign = -1.0 if hi <= 0.0 else 1.0
        nodes, g = _refine(evaluate, dist, lo, hi, sign * np.asarray(seeds), rtol, what,
                           node_budget(len(orders)))
        wdens = dist.density(0.5 * (nodes[1:] + nodes[:-1]))
        if sign < 0:  # |W| ascending
            nodes, g, wdens = -nodes[::-1], g[:, ::-1], wdens[::-1]
        for k, h in enumerate(orders):
            cum = cum + _cumulative(2 * math.pi * x / h, nodes, g[k], wdens)
            total = total + _cumulative(nodes[-1:], nodes, g[k], wdens)[0]
    c = np.asarray(cum, dtype=float)
    cb = c[f.size:]
    psd = np.diff(cb, axis=0) / np.diff(b)[:, None]
    return psd, c[:f.size], np.asarray(total, dtype=float)


def harmonic_powers(
    system: SecondOrderSystem, wheel: Wheel, disturbance: Disturbance, transfer: FloatArray,
) -> tuple[tuple[float, ...], Evaluate]:
    """The orders ``|h|`` of ``disturbance`` and ``evaluate(speeds)``: ``|Y_h|^2 / 2`` of
    the system's outputs and of ``transfer @ F_h`` (the hard mount), (n_h, N, 2 p)."""
    orders = disturbance_response(system, wheel, disturbance, [wheel.max_abs_speed]).orders
    chunk = max(1, CHUNK_EVALUATIONS // len(orders))

    def powers(speeds: FloatArray) -> FloatArray:
        resp = disturbance_response(system, wheel, disturbance, speeds)
        return np.stack([np.concatenate([np.abs(r.outputs) ** 2,
                                         np.abs(r.inputs @ transfer.T) ** 2], axis=1) / 2
                         for r in resp.harmonics])

    def evaluate(speeds: FloatArray) -> FloatArray:
        return np.concatenate([powers(speeds[i:i + chunk])
                               for i in range(0, speeds.size, chunk)], axis=1)

    return orders, evaluate
