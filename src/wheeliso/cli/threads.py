"""The command line's BLAS thread policy: one thread unless the user says otherwise.

wheeliso's dense problems are small (a reduced model of 12 states, a modal basis of tens
of modes, a control loop of a few hundred states, at most a few thousand dofs made dense);
the FE model's large solves are sparse (SuperLU, ARPACK), where BLAS threads do not help.
On such matrices a second OpenBLAS thread costs more in synchronisation than it saves, and
on a busy machine much more (README, "Performance"). So every ``wheeliso`` command runs
with one BLAS thread, set once here (:func:`blas_policy`, entered by
:func:`wheeliso.cli.main`) with threadpoolctl, for every BLAS library loaded (numpy's and
scipy's OpenBLAS are two), and restored when the command returns. A BLAS library loaded
later in the command (slycot's own OpenBLAS, loaded by an H2 design) reads its count from
``OPENBLAS_NUM_THREADS`` as it loads, so the policy sets that variable for the command's
duration too (and restores it): such a library stays at that count after the command.

The override is the environment variable ``WHEELISO_BLAS_THREADS``: a whole number of
threads (1 to 1024), or ``auto`` for BLAS's own choice. Without it, a user who set
``OPENBLAS_NUM_THREADS``, ``OMP_NUM_THREADS`` or ``MKL_NUM_THREADS`` keeps that setting.
The Python API sets nothing (a library does not change its caller's threads); Dask
workers of a study's own cluster run one thread each (:mod:`wheeliso.study.executors`).
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Mapping
from contextlib import contextmanager

from wheeliso.errors import InputError

__all__ = ["BLAS_THREADS_ENV", "blas_threads", "blas_policy"]

#: The environment variable that overrides the policy.
BLAS_THREADS_ENV = "WHEELISO_BLAS_THREADS"
#: BLAS's own variables: set by the user, they are kept when the override is unset.
_BLAS_ENV = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
_MAX_THREADS = 1024
#: What an OpenBLAS loaded inside a command reads its thread count from.
_LATE_ENV = "OPENBLAS_NUM_THREADS"


def blas_threads(environ: Mapping[str, str] | None = None) -> int | None:
    """The BLAS thread count a command runs with, or None to leave BLAS's own.

    ``WHEELISO_BLAS_THREADS`` when set (``auto``: None); else None when one of BLAS's own
    variables is set; else 1. Raises :class:`InputError` for any other value."""
    env = os.environ if environ is None else environ
    text = env.get(BLAS_THREADS_ENV)
    if text is None:
        return None if any(env.get(k) for k in _BLAS_ENV) else 1
    word = text.strip().lower()
    if word == "auto":
        return None
    if word.isdigit() and 1 <= int(word) <= _MAX_THREADS:
        return int(word)
    shown = text if len(text) <= 40 else text[:40] + "..."
    raise InputError(f"{BLAS_THREADS_ENV} = {shown!r}: allowed a whole number of threads "
                     f"from 1 to {_MAX_THREADS}, or 'auto' (BLAS's own choice)")


@contextmanager
def blas_policy(environ: Mapping[str, str] | None = None) -> Iterator[int | None]:
    """Run the body with :func:`blas_threads` BLAS threads (yielded; None: unchanged)."""
    n = blas_threads(environ)
    if n is None:
        yield None
        return
    # threadpoolctl limits the libraries loaded when it is called: load both OpenBLAS
    # builds first (numpy's, and scipy's own, which scipy.linalg brings)
    import numpy  # noqa: F401
    import scipy.linalg  # noqa: F401
    from threadpoolctl import threadpool_limits

    before = os.environ.get(_LATE_ENV)
    os.environ[_LATE_ENV] = str(n)  # for a BLAS library the command loads later
    try:
        with threadpool_limits(limits=n, user_api="blas"):
            yield n
    finally:
        if before is None:
            os.environ.pop(_LATE_ENV, None)
        else:
            os.environ[_LATE_ENV] = before
