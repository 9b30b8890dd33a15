"""Thread pools of a run: the BLAS libraries (numpy's and scipy's own OpenBLAS copies, each with its
own pool) and numba's pool for the parallel vortex-lattice and transfer kernels.

Policy, and why
- BLAS: one thread while a model is built and solved. The dense factorisations and solves of a
  run are of the influence matrix (n_boxes up to a few thousand) and of small Schur blocks: a
  second BLAS thread saves little on them, but when its pool competes with numba's pool, another
  BLAS pool or any other busy process for the cores, its threads wait for one another and one
  factorisation takes tens to hundreds of times longer (``benchmarks/bench_coupled.py`` prints
  the LU time of a fixed matrix after a run, with and without a busy neighbour process).
- numba: one thread below ``NUMBA_PARALLEL_MIN_BOXES`` aerodynamic boxes, where a parallel region
  lasts less than a scheduler time slice, so that waiting for a second thread costs more than it
  saves; above, numba's own default (``numba.config.NUMBA_NUM_THREADS``, the cores).

The user wins: an explicit count (``run_static(blas_threads=..., numba_threads=...)``, the CLI's
``--blas-threads`` / ``--numba-threads``, ``build_problem(threads=...)``) is used as given; without
one, a pool whose usual environment variable is set (``OPENBLAS_NUM_THREADS``, ``OMP_NUM_THREADS``,
``MKL_NUM_THREADS`` for BLAS; ``NUMBA_NUM_THREADS`` for numba) is left as the user configured it.
"""
import os
from contextlib import contextmanager
from dataclasses import dataclass

BLAS_ENV = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
NUMBA_ENV = ("NUMBA_NUM_THREADS",)
NUMBA_PARALLEL_MIN_BOXES = 1000
MAX_THREADS = 1024


@dataclass(frozen=True)
class ThreadPolicy:
    """Thread counts to apply: ``blas`` for every BLAS pool, ``numba`` for numba's parallel
    kernels; None leaves that pool as it is."""
    blas: int | None = 1
    numba: int | None = None


def _count(name, value):
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= MAX_THREADS:
        raise ValueError(f"{name} must be an integer in [1, {MAX_THREADS}] or None, got {value!r}")
    return value


def _user_set(names, env):
    return any(str(env.get(n, "")).strip() for n in names)


def choose(n_boxes, blas=None, numba=None, env=None):
    """The policy for a model of ``n_boxes`` aerodynamic boxes (see the module docstring).

    blas, numba : explicit thread counts (int >= 1) that override the policy and the environment
    env         : the environment to read the user's variables from (default ``os.environ``)
    """
    env = os.environ if env is None else env
    blas, numba = _count("blas_threads", blas), _count("numba_threads", numba)
    if isinstance(n_boxes, bool) or not isinstance(n_boxes, int) or n_boxes < 0:
        raise ValueError(f"n_boxes must be a non-negative integer, got {n_boxes!r}")
    if blas is None and not _user_set(BLAS_ENV, env):
        blas = 1
    if numba is None and not _user_set(NUMBA_ENV, env):
        numba = 1 if n_boxes < NUMBA_PARALLEL_MIN_BOXES else _numba_default()
    return ThreadPolicy(blas=blas, numba=numba)


def _numba_default():
    from numba import config
    return int(config.NUMBA_NUM_THREADS)


def _set_numba(n):
    """Set numba's thread count for kernels launched from this thread (capped at its pool size);
    returns the previous count."""
    import numba
    previous = numba.get_num_threads()
    numba.set_num_threads(min(n, _numba_default()))
    return previous


def _apply(policy):
    """Apply ``policy``; returns (the threadpoolctl limiter or None, numba's previous count or None)."""
    limiter = previous = None
    if policy.blas is not None:
        from threadpoolctl import threadpool_limits
        limiter = threadpool_limits(limits=policy.blas, user_api="blas")
    if policy.numba is not None:
        previous = _set_numba(policy.numba)
    return limiter, previous


def apply(policy):
    """Apply ``policy`` to this process until changed again (what ``build_problem`` does, for
    a Problem whose runs start in the user's code). Returns the threadpoolctl limiter (its
    ``restore_original_limits()`` undoes the BLAS part) or None."""
    return _apply(policy)[0]


@contextmanager
def limited(policy):
    """Apply ``policy`` inside the ``with`` block and restore the previous counts after it."""
    limiter, previous = _apply(policy)
    try:
        yield policy
    finally:
        if previous is not None:
            _set_numba(previous)
        if limiter is not None:
            limiter.restore_original_limits()
