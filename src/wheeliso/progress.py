"""How a long call reports how far it got: the one progress seam of wheeliso.

Every long call of the API (:func:`~wheeliso.pipeline.analyze_design`,
:func:`~wheeliso.control.study.run.active_control_study`,
:func:`~wheeliso.control.study.compare.compare_laws`, :func:`~wheeliso.analysis.run_up.run_up`,
:func:`~wheeliso.study.evaluate.evaluate`, :func:`~wheeliso.study.run.run_study`) takes
``progress=``, any of:

- a :class:`Progress` (``stage(name)`` when a named stage starts, ``advance(n)`` when
  ``n`` more work units are done);
- a tqdm bar (anything with ``update(n)``): it advances by the units, shows the stage as
  its description, and gets the call's total if it has none (``tqdm()`` without a total);
- a plain callable, called with each number of units done.

The units of one call sum exactly to the total its size function states (``run_size``,
``control_study_size``, ...). Each stage also goes to :mod:`logging` (INFO, with its
duration when it ends) on the calling module's logger, as the CLI shows with ``-v``.
This module sits in the lowest layer, so every layer can report through it.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from typing import Any, Protocol, cast, runtime_checkable

__all__ = ["Progress", "ProgressLike", "Stages"]


@runtime_checkable
class Progress(Protocol):
    """Where a long call reports how far it got (a progress bar, a log)."""

    def stage(self, name: str) -> None:
        """A named stage of the run starts."""

    def advance(self, n: int) -> None:
        """``n`` more units of the run's stated total are done."""


#: What ``progress=`` accepts: a :class:`Progress`, a tqdm bar, a callable or None.
ProgressLike = Progress | Callable[[int], None] | Any | None


class Stages:
    """Adapts ``progress`` (a :class:`Progress`, a tqdm bar, a plain ``advance`` callable
    or None) and logs each stage with its duration to ``logger``.

    ``total``: the call's stated total of units, given to a tqdm bar that has none.
    A ``Stages`` passed on as ``progress`` is used as it is (a call inside a call reports
    into the outer count): see :meth:`of`.
    """

    def __init__(self, progress: ProgressLike, *, total: int | None = None,
                 logger: logging.Logger | None = None) -> None:
        self._p: Any = cast(Any, progress)  # duck-typed: see the module docstring
        self._log = logger or logging.getLogger("wheeliso")
        self._name: str | None = None
        self._t0 = 0.0
        p = self._p
        if total is not None and hasattr(p, "update") and getattr(p, "total", 0) is None:
            p.total = total  # a tqdm bar made without a total
            if hasattr(p, "refresh"):
                p.refresh()

    @classmethod
    def of(cls, progress: ProgressLike, *, total: int | None = None,
           logger: logging.Logger | None = None) -> Stages:
        """``progress`` itself if it is a ``Stages``, else a new one around it."""
        if isinstance(progress, Stages):
            return progress
        return cls(progress, total=total, logger=logger)

    def stage(self, name: str) -> None:
        """End the current stage (logging its duration) and start ``name``."""
        self.done()
        self._name, self._t0 = name, time.perf_counter()
        self._log.info("%s ...", name)
        self._show(name)

    def _show(self, name: str) -> None:
        p = self._p
        if p is None:
            return
        if hasattr(p, "stage"):
            p.stage(name)
        elif hasattr(p, "set_description_str"):  # tqdm
            p.set_description_str(name[:40], refresh=True)

    def done(self) -> None:
        """End the current stage, logging its duration."""
        if self._name is not None:
            self._log.info("%s done in %.2f s", self._name, time.perf_counter() - self._t0)
            self._name = None

    def advance(self, n: int) -> None:
        """``n`` more units done."""
        p = self._p
        if p is None or n == 0:
            return
        if hasattr(p, "advance"):
            p.advance(n)
        elif hasattr(p, "update"):  # tqdm
            p.update(n)
        else:
            p(n)

    def scaled(self, factor: int, logger: logging.Logger | None = None) -> Stages:
        """A ``Stages`` for a call inside this run whose each unit counts ``factor`` of
        this run's units; its stages show on this run's bar and go to ``logger``."""
        return Stages(_Scaled(self, factor), logger=logger or self._log)


class _Scaled:
    """The outer run seen by an inner call: units times ``factor``, stages shown only."""

    def __init__(self, outer: Stages, factor: int) -> None:
        self._outer, self._factor = outer, factor

    def stage(self, name: str) -> None:
        self._outer._show(name)

    def advance(self, n: int) -> None:
        self._outer.advance(n * self._factor)
