"""How the work uses the cores: the worker count and one BLAS thread per process.

This module owns four execution choices, not physics:

- :func:`default_workers`: the number of cores this process may use (the default ``--workers``
  of ``reproduce`` and ``sweep``);
- :func:`single_blas_thread`: a context in which BLAS (OpenBLAS, MKL) uses one thread. The
  simulation's matrix products are small, (16,384 × 2N) by (2N × 3M) per chunk of the wave
  synthesis, and a threaded BLAS spends more on waking its threads than it gains; beside worker
  processes it oversubscribes the cores. On the 2-core development machine one such product took
  about 20 ms with the default threads and 2-7 ms with one (load average 7). It also keeps the
  bits: the threads split the rows of the product, and OpenBLAS computes the rows where their
  blocks meet with other kernels, so with two threads a 6,001-sample window differed in the last
  bit at its samples 1,500 and 6,000. The limit therefore holds from the first concurrent body's
  start to the last one's end (the thread backend runs several runs at once);
- :func:`counted`: the one progress bar of results coming back from worker processes;
- :func:`fork_pool`: the pool of forked worker processes, which leave a Ctrl-C to the parent and
  are stopped without a signal when their work is done; before it forks, :func:`warm_xarray`
  does xarray's lazy first-use work once, which the workers then inherit.
"""
from __future__ import annotations

import os
import threading
from contextlib import contextmanager

__all__ = ["default_workers", "single_blas_thread", "counted", "fork_pool", "warm_xarray"]


def default_workers() -> int:
    """The number of cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):        # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


#: the bodies of single_blas_thread now running in this process, and the limiter of the first
_BLAS = {"lock": threading.Lock(), "depth": 0, "limiter": None}
if hasattr(os, "register_at_fork"):   # a child forked while another thread held the lock gets a free one
    os.register_at_fork(after_in_child=lambda: _BLAS.update(lock=threading.Lock()))


@contextmanager
def single_blas_thread():
    """Run the body with one BLAS thread (threadpoolctl), then restore the previous limits.

    Safe in threads and nested: the first body to enter sets the limit and the last to leave
    restores it, so that no body runs on after another one's exit has restored several threads
    (threadpoolctl's limit is one for the whole process)."""
    from threadpoolctl import threadpool_limits

    with _BLAS["lock"]:
        if _BLAS["depth"] == 0:
            _BLAS["limiter"] = threadpool_limits(limits=1, user_api="blas")
        _BLAS["depth"] += 1
    try:
        yield
    finally:
        with _BLAS["lock"]:
            _BLAS["depth"] -= 1
            if _BLAS["depth"] == 0:
                _BLAS["limiter"].restore_original_limits()
                _BLAS["limiter"] = None


def counted(results, total: int, desc: str, progress: bool, unit: str = "run"):
    """Yield the ``results``, counting them on one progress bar (the workers run quietly).

    Iterate it only after the workers are forked: the bar is made at the first result."""
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=total, unit=unit, desc=desc, leave=False)
    try:
        for item in results:
            if bar is not None:
                bar.update(1)
            yield item
    finally:
        if bar is not None:
            bar.close()


def _exit_on_terminate(signum, frame):      # pragma: no cover - runs in a worker process
    import signal

    # once: the SIGTERMs that fork_pool repeats must not cut short the unwinding they started
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    raise SystemExit(143)


def _worker_init():                         # pragma: no cover - runs in a worker process
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)           # the parent stops the pool
    signal.signal(signal.SIGTERM, _exit_on_terminate)      # and its terminate() unwinds each worker


def warm_xarray() -> None:
    """Do in this process what xarray does lazily on first use: its import, the import of the
    optional array modules it looks for when it makes its first variable (dask.array among them:
    0.3-0.6 s on the development machine) and its first index coordinate (pint: 0.13 s), and the
    listing of its I/O backends. Worker processes forked afterwards inherit them; without this,
    each worker did them at its first run (a run's windows have an index) or file."""
    import numpy as np
    import xarray as xr

    xr.Dataset({"x": ("t", np.zeros(1))}, coords={"t": np.arange(1)})
    xr.backends.list_engines()


@contextmanager
def fork_pool(processes: int):
    """A ``multiprocessing`` pool of ``processes`` workers forked from this process (Linux), as a
    context: on a normal exit the pool is closed and joined (each worker takes the end-of-work
    sentinel and exits; no signal is sent), on an exception or a Ctrl-C it is terminated.

    A Ctrl-C reaches the whole process group. The workers ignore it: this process gets the
    interrupt, reports it, and terminates the pool, whose SIGTERM makes each worker unwind (the
    temporary names of its files are removed, no traceback). A worker that takes its SIGTERM just
    before it blocks on the task queue's lock sleeps through it (Python runs the handler only when
    the worker wakes, and the lock is never released), so the signal is repeated until the pool is
    down, and a worker still alive after :data:`TERMINATE_GRACE_S` is killed. A worker that died of
    the Ctrl-C itself would be replaced by the pool while it is being stopped, which can hang it.
    xarray's first-use work is done before the fork (:func:`warm_xarray`).

    The workers are forked inside :func:`single_blas_thread`, so they start with one BLAS thread
    and the limit already held: their own :func:`single_blas_thread` bodies nest in it and never
    call threadpoolctl. A forked child that sets a BLAS thread count itself makes OpenBLAS start
    its thread pool anew (its re-initialisation after a fork), one pool per OpenBLAS library
    (numpy's and scipy's), and those threads spin for about 0.1 s before they sleep: on the
    2-core development machine a pool of 2 workers that each ran one such body took 0.28-0.30 s
    of CPU, against 0.017 s now (``tests/test_parallel.py`` checks that a worker stays one
    thread)."""
    import multiprocessing as mp

    warm_xarray()
    before = set(mp.active_children())
    with single_blas_thread():
        pool = mp.get_context("fork").Pool(processes, initializer=_worker_init)
    workers = [p.pid for p in mp.active_children() if p not in before]
    try:
        yield pool
    except BaseException:
        _terminate(pool, workers)
        raise
    pool.close()
    pool.join()


#: Seconds a terminated worker has to unwind before it is killed (its temporary file may stay).
TERMINATE_GRACE_S = 5.0


def _terminate(pool, pids) -> None:
    """``pool.terminate()``, with SIGTERM repeated to ``pids`` every 0.2 s until it returns."""
    import signal
    import threading
    import time

    done = threading.Event()

    def nudge():
        t_end = time.monotonic() + TERMINATE_GRACE_S
        while not done.wait(0.2):
            sig = signal.SIGTERM if time.monotonic() < t_end else signal.SIGKILL
            for pid in pids:
                try:
                    os.kill(pid, sig)
                except (ProcessLookupError, PermissionError):
                    pass

    t = threading.Thread(target=nudge, daemon=True)
    t.start()
    try:
        pool.terminate()
    finally:
        done.set()
        t.join()
