"""Batch evaluation: many designs, a lean row of metrics each.

:func:`evaluate` computes, for each design, only what its metrics need, with the
pipeline's stages (:mod:`wheeliso.pipeline.stages`): the model (for a platform, its
modal basis: the pipeline's convergence check, or a nominal design's size checked per
design, :mod:`wheeliso.study.fe_basis`), the modes at rest, the imbalance critical speeds
(without a Campbell sweep, systems of one size stacked:
:func:`~wheeliso.pipeline.stages.imbalance_critical_batch`; the pipeline's sweep where
that cannot solve a system), the
steady response to the combined imbalance on the pipeline's grid, the design criteria
(``passes_all``: on every model the pipeline's verdict counts, the reduced model beside an
FE platform and a paper's two-body wheel included; the other columns: the design's
model's). It keeps no mode shapes, draws nothing and runs no paper comparison (only the
criteria of the paper's verdict wheels), no control study, no spectra and no run-up. The
metrics and their columns are :data:`wheeliso.study.metrics.METRICS`; a row does not
depend on the rest of the batch.

A design that cannot be analysed (an :class:`~wheeliso.errors.InputError`, a singular
matrix) gives an :class:`Evaluation` with its one-line ``error`` and NaN values; it never
stops the batch.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, TypeVar

import numpy as np

from wheeliso.analysis.basis_sweep import SweptResponses
from wheeliso.analysis.campbell import campbell
from wheeliso.analysis.critical import CriticalSpeed, imbalance_critical_rpm
from wheeliso.analysis.modal import ModalResult, modal
from wheeliso.design.criteria import (
    Criterion,
    check_criteria,
    design_verdict,
    model_criteria,
)
from wheeliso.design.settings import AnalysisSettings
from wheeliso.disturbance import check_disturbances
from wheeliso.errors import InputError
from wheeliso.fe.stiffness import EffectiveStiffness, model_effective_stiffness
from wheeliso.models.six_dof import reduced_model
from wheeliso.models.system import SecondOrderSystem
from wheeliso.papers import reference
from wheeliso.pipeline import (
    critical_orders,
    critical_stage,
    design_model,
    equivalent_support,
    imbalance_critical_batch,
    speed_grid,
)
from wheeliso.pipeline.time_domain import time_domain_view
from wheeliso.progress import ProgressLike, Stages
from wheeliso.spec import Design
from wheeliso.study.fe_basis import NominalBasis, nominal_basis, reduce_fe
from wheeliso.study.metrics import (
    DEFAULT_METRICS,
    METRICS,
    N_FREQUENCIES,
    Metric,
    check_metrics,
    criteria_values,
    mass_values,
    metric_columns,
    model_pass_values,
)
from wheeliso.study.peak_metric import PEAK_LOAD, peak_values
from wheeliso.study.pointing_metric import coupled_of, pointing_model, pointing_values
from wheeliso.units import speeds_from_design, to_rpm

_T = TypeVar("_T")

__all__ = ["DEFAULT_METRICS", "METRICS", "Evaluation", "Metric", "evaluate",
           "evaluate_size", "metric_columns"]

log = logging.getLogger("wheeliso.study")

@dataclass(frozen=True)
class Evaluation:
    """The metrics of one design.

    Attributes
    ----------
    values : mapping of str to float
        Column -> value (:func:`metric_columns` of the metrics asked for), NaN where a
        metric does not apply; ``passes_all`` is 1.0 or 0.0.
    error : str or None
        Why the design could not be evaluated (one line); every value is then NaN.
    """

    values: Mapping[str, float]
    error: str | None = None

    @property
    def ok(self) -> bool:
        """Whether the design was evaluated."""
        return self.error is None


def evaluate_size(designs: Sequence[Design]) -> int:
    """Units :func:`evaluate` reports to its ``progress``: two per design (its model
    and sweeps, then its metrics)."""
    return 2 * len(designs)


@speeds_from_design
def evaluate(designs: Sequence[Design], metrics: Sequence[str] | None = None, *,
             settings: AnalysisSettings | None = None,
             nominal: Design | NominalBasis | None = None,
             progress: ProgressLike = None) -> list[Evaluation]:
    """Evaluate ``metrics`` (default :data:`DEFAULT_METRICS`) for each of ``designs``.

    Parameters
    ----------
    designs : sequence of Design
        Reduced-model (``support``) or FE (``platform``) designs; designs with
        ``[control]`` are refused row by row (the batch has no active-control study).
    metrics : sequence of str, optional
        Names from :data:`METRICS`; the columns follow :func:`metric_columns`.
    settings : AnalysisSettings, optional
        The sweeps (speeds, top of the sweep) as for :func:`~wheeliso.pipeline.analyze_design`.
    nominal : Design or NominalBasis, optional
        An FE design whose basis size (the pipeline's convergence check, run once) every
        FE design reuses, checked per design against the next candidate size
        (:mod:`wheeliso.study.fe_basis`), or that check's result
        (:func:`~wheeliso.study.fe_basis.nominal_basis`, to run it once for many batches);
        without it each FE design gets the pipeline's full check. A nominal that cannot
        be analysed raises its :class:`~wheeliso.errors.InputError` (it is no row).
    progress : wheeliso.progress.Progress, tqdm bar or callable, optional
        Told of the stages and of the units done, :func:`evaluate_size` in all
        (:mod:`wheeliso.progress`); the stages also go to the ``wheeliso.study`` log.

    Returns
    -------
    list of Evaluation
        One per design, in order; a row does not depend on the other designs of the batch.
    """
    names = check_metrics(metrics)
    settings = settings or AnalysisSettings()
    columns = metric_columns(names)
    basis = nominal if isinstance(nominal, NominalBasis) or nominal is None else (
        None if nominal.platform is None or names == ("mass",)
        else nominal_basis(nominal, settings))
    stages = Stages.of(progress, total=evaluate_size(designs), logger=log)
    stages.stage(f"evaluate: models and sweeps of {len(designs)} designs")
    jobs = []
    for d in designs:
        jobs.append(_guarded(columns, _prepare, d, names, settings, basis))
        stages.advance(1)
    if set(names) & _NEEDS_CRITICAL:
        stages.stage("evaluate: critical speeds")
        _solve_critical([x for j in jobs if isinstance(j, _Job)
                         for x in (j, *(e for _, e in j.extras))])
    stages.stage("evaluate: metrics")
    rows = []
    for j in jobs:
        rows.append(j if isinstance(j, Evaluation) else _guarded(columns, _finish, j, names))
        stages.advance(1)
    stages.done()
    return [r if isinstance(r, Evaluation) else Evaluation(
        values={c: r.get(c, math.nan) for c in columns}) for r in rows]


#: Metrics that need the imbalance critical speeds.
_NEEDS_CRITICAL = {"critical_speed", "peaks", "criteria"}


@dataclass
class _Job:
    """One design on its way through a batch."""

    design: Design
    values: dict[str, float]
    speeds: np.ndarray | None = None
    system: SecondOrderSystem | None = None
    critical: list[CriticalSpeed] | None = None
    #: What the eigen stages take: ``system``, or its realisation if viscoelastic.
    view: SecondOrderSystem | None = None
    #: The other models the verdict counts (source, job of the reduced model), for
    #: ``passes_all``: :func:`_verdict_jobs`.
    extras: list[tuple[str, _Job]] = field(default_factory=list)
    #: The settings' harmonic orders (the coupled stage's, :mod:`~wheeliso.study.pointing_metric`).
    orders: tuple[float, ...] = (1.0,)
    #: The basis check's sweep of ``system`` (an FE design's), read by the peaks metric.
    swept: SweptResponses | None = None


def _failed(columns: Sequence[str], message: str) -> Evaluation:
    return Evaluation(values=dict.fromkeys(columns, math.nan),
                      error=" ".join(message.split()) or "failed")


def _guarded(columns: tuple[str, ...], step: Callable[..., _T], *args: Any
             ) -> _T | Evaluation:
    """``step(*args)``, or the row of its error."""
    try:
        return step(*args)
    except InputError as exc:
        return _failed(columns, str(exc))
    except np.linalg.LinAlgError as exc:
        return _failed(columns, f"singular or ill-conditioned model: {exc}")


def _prepare(design: Design, names: tuple[str, ...], settings: AnalysisSettings,
             basis: NominalBasis | None) -> _Job:
    """The design's model: the reduced model, or the FE model's modal basis."""
    job = _Job(design=design, values=mass_values(design) if "mass" in names else {})
    if not set(names) - {"mass"}:
        return job
    if design.control is not None:
        raise InputError("control: a design with [control] is not evaluated in a batch "
                         "(the active-control study); use wheeliso analyze")
    job.speeds = speed_grid(design, settings)
    sys = design_model(design)
    # K_A from the model's own K, while its factorisation is the last kept (for the
    # reduced model beside: the verdict's)
    effective = (model_effective_stiffness(sys)
                 if design.platform is not None and "criteria" in names else None)
    if design.platform is not None:
        red = reduce_fe(design, sys, job.speeds, basis)
        sys = red.system
        if "peaks" in names and red.swept is not None:  # what the peaks metric reads
            job.swept = red.swept.only(PEAK_LOAD)
        job.values.update(basis_modes=float(red.n_modes), basis_rel_error=red.error)
    job.system, job.view = sys, _view(design, sys, job.speeds)
    job.orders = tuple(settings.harmonic_orders)
    if "criteria" in names:
        job.extras = _verdict_jobs(design, job.speeds, effective)
    return job


def _verdict_jobs(design: Design, speeds: np.ndarray,
                  effective: EffectiveStiffness | None = None) -> list[tuple[str, _Job]]:
    """The other models the pipeline's verdict counts (:func:`wheeliso.pipeline.
    analyze_design`), as jobs with their source: the reduced model beside an FE platform
    (on its equivalent support), and the reduced models of the wheels the design's paper
    counts (:attr:`wheeliso.papers.Reference.verdict_wheels`, e.g. the Table 2 two-body
    wheel) on the design's support; ``effective``: the platform's K_A if known."""
    wheels = [] if design.platform is None else [("", design.wheel)]
    if design.reference is not None:
        wheels += reference(design.reference, key="reference").verdict_wheels(design)
    if not wheels:
        return []
    support = design.support
    if support is None:
        assert design.platform is not None  # a design has a support or a platform
        support = equivalent_support(design.platform, effective)
    jobs = [(source, _Job(design=replace(design, wheel=wheel), values={}, speeds=speeds,
                          system=reduced_model(wheel, support))) for source, wheel in wheels]
    for _, j in jobs:
        j.view = _view(design, j.system, speeds)  # type: ignore[arg-type]
    return jobs


def _view(design: Design, sys: SecondOrderSystem, speeds: np.ndarray) -> SecondOrderSystem:
    """The system the eigen stages take, as the pipeline's (the realisation of a
    viscoelastic ``sys``, the frequency-domain stages keeping ``sys`` and its ``K(f)``)."""
    orders = critical_orders((1.0,), check_disturbances(design.disturbances), design, speeds)
    return time_domain_view(sys, speeds, orders, run_up=False)[0]


def _solve_critical(jobs: Sequence[_Job]) -> None:
    """The imbalance critical speeds of every job, by the pipeline's batched stage."""
    systems = [j.system for j in jobs]
    tops = [float(j.speeds[-1]) for j in jobs]  # type: ignore[index]
    found = imbalance_critical_batch(systems, tops)  # type: ignore[arg-type]
    for j, f in zip(jobs, found, strict=True):
        j.critical = f


def _swept(job: _Job) -> list[CriticalSpeed]:
    """The imbalance-order critical speeds of a job the batch could not solve: the
    pipeline's stage on its Campbell sweep."""
    assert job.view is not None and job.speeds is not None
    return critical_stage(job.view, campbell(job.view, job.speeds), (1.0,), (), job.design)


def _finish(job: _Job, names: tuple[str, ...]) -> dict[str, float]:
    out = job.values
    if job.system is None:
        return out
    design, sys, speeds, view = job.design, job.system, job.speeds, job.view
    assert speeds is not None and view is not None
    at_rest = modal(view, 0.0)
    if at_rest.eigenvalues.size == 0:
        raise InputError(f"every mode of the {sys.name} is overdamped at rest: nothing "
                         "vibrates to analyse")
    crit = job.critical
    if crit is None and set(names) & _NEEDS_CRITICAL:  # the pipeline's sweep
        crit = _swept(job)
    if "frequencies" in names:
        out.update(frequency_values(at_rest))
    if "excited_critical_speed" in names:
        out.update(excited_critical_values(design, view, speeds))
    coupled = None
    if "pointing" in names or ("criteria" in names and design.pointing is not None):
        coupled = coupled_of(design, speeds, job.orders)  # the wheel on the structure
        if "pointing" in names:
            out.update(pointing_values(coupled))
    if crit is None:
        return out
    if "critical_speed" in names:
        rpms = imbalance_critical_rpm(crit)
        out["critical_speed_rpm"] = min(rpms) if rpms else math.nan
    if "peaks" in names:
        out.update(peak_values(design, sys, speeds, crit, job.swept))
    if "criteria" in names:
        criteria = check_criteria(design.wheel, at_rest, crit, design.criteria)
        models = [model_criteria(sys, criteria)]
        models += [model_criteria(x.system, _criteria(x), source)  # type: ignore[arg-type]
                   for source, x in job.extras]
        budget = pointing_model(coupled, models[0])
        models += [] if budget is None else [budget]
        verdict = design_verdict(models, design.criteria.apply_to)
        out.update(criteria_values(criteria, float(to_rpm(design.wheel.abs_speed_range[1])),
                                   passes=verdict.passes))
        out.update(model_pass_values(verdict))
    return out


def _criteria(job: _Job) -> list[Criterion]:
    """The criteria of a verdict wheel's job (:func:`_verdict_jobs`)."""
    assert job.view is not None and job.speeds is not None
    at_rest = modal(job.view, 0.0)
    crit = job.critical if job.critical is not None else _swept(job)
    return check_criteria(job.design.wheel, at_rest, crit, job.design.criteria)


def excited_critical_values(design: Design, sys: SecondOrderSystem, speeds: np.ndarray
                            ) -> dict[str, float]:
    """The lowest ``|speed|`` [rpm] of a critical speed some disturbance of ``design``
    excites, at any order the pipeline searches (:func:`~wheeliso.pipeline.critical_orders`),
    and that order; the pipeline's sweep, crossings and marking."""
    disturbances = check_disturbances(design.disturbances)
    orders = critical_orders((1.0,), disturbances, design, speeds)
    found = critical_stage(sys, campbell(sys, speeds), orders, disturbances, design)
    excited = [c for c in found if c.excitations]
    if not excited:
        return {"excited_critical_speed_rpm": math.nan,
                "excited_critical_speed_order": math.nan}
    low = min(excited, key=lambda c: (abs(float(c.speed)), c.order))
    return {"excited_critical_speed_rpm": abs(float(to_rpm(low.speed))),
            "excited_critical_speed_order": float(low.order)}


def frequency_values(at_rest: ModalResult) -> dict[str, float]:
    """``f1_Hz`` .. ``fN_Hz``: the lowest damped frequencies at rest, NaN past the model's."""
    f = np.sort(at_rest.frequencies_hz)
    return {f"f{i + 1}_Hz": float(f[i]) if i < f.size else math.nan
            for i in range(N_FREQUENCIES)}
