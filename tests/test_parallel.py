"""The forked worker pool (visor_mj.parallel.fork_pool): how it ends.

A pool that has done its work is closed and joined: its workers take the end-of-work sentinel
and exit with status 0, no signal is sent. A pool left by an exception is terminated, and a
worker that slept through its first SIGTERM is still stopped: one that took the signal just
before it blocked on the task queue's lock would otherwise hang the pool (that happened about
once in 30 pools, before the signal was repeated).
"""
from __future__ import annotations

import multiprocessing as mp
import subprocess
import sys
import textwrap

import pytest

from visor_mj.parallel import fork_pool, single_blas_thread

pytestmark = pytest.mark.skipif("fork" not in mp.get_all_start_methods(), reason="needs fork")


def _square(x):
    return x * x


def test_a_pool_that_finished_its_work_exits_without_a_signal():
    before = set(mp.active_children())                  # other children of this process, if any
    with fork_pool(2) as pool:
        workers = [p for p in mp.active_children() if p not in before]
        assert sorted(pool.map(_square, range(8))) == [x * x for x in range(8)]
    assert len(workers) == 2
    assert [p.exitcode for p in workers] == [0, 0]       # terminate() would give 143 (SIGTERM)


_DEAF_WORKERS = textwrap.dedent("""
    import signal, sys, time
    import visor_mj.parallel as par
    from visor_mj.parallel import fork_pool

    mode = sys.argv[1]
    par.TERMINATE_GRACE_S = 20.0 if mode == "second" else 1.0

    def job(i):
        heard = []
        def on_term(signum, frame):
            heard.append(signum)
            if mode == "second" and len(heard) >= 2:
                raise SystemExit(143)
        signal.signal(signal.SIGTERM, on_term)      # "once": deaf to every SIGTERM
        time.sleep(60)

    t0 = time.monotonic()
    try:
        with fork_pool(2) as pool:
            pool.map_async(job, range(2))
            time.sleep(0.5)
            raise KeyError("stop")
    except KeyError:
        pass
    print(f"stopped in {time.monotonic() - t0:.1f} s")
""")


@pytest.mark.parametrize("mode", ["second", "deaf"])
def test_a_pool_left_by_an_exception_stops_workers_that_miss_the_first_sigterm(tmp_path, mode):
    script = tmp_path / "deaf.py"
    script.write_text(_DEAF_WORKERS)
    p = subprocess.run([sys.executable, str(script), mode], capture_output=True, text=True, timeout=30)
    assert p.returncode == 0, p.stderr
    took = float(p.stdout.split()[2])
    # a worker that unwinds on its second SIGTERM is stopped by the repeated signal, long before
    # the grace time (20 s there); one deaf to all of them is killed after it (1 s there)
    assert took < (10.0 if mode == "second" else 15.0), p.stdout


def test_one_blas_thread_holds_until_the_last_concurrent_body_has_ended():
    """Two bodies of single_blas_thread that overlap without nesting, as the runs of the thread
    backend do (the first to start ends first): while the second still runs, BLAS keeps one
    thread, and the last exit restores the limit set before. threadpoolctl's limit is one for the
    whole process: restored at the first exit, it gave the second run two BLAS threads, and its
    windows other last bits. (The overlap is made in one thread, where threadpoolctl reads the
    limit reliably.)"""
    from threadpoolctl import threadpool_info, threadpool_limits

    def blas_threads():
        return {i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"}

    import numpy  # noqa: F401  (loads the BLAS library)

    if not blas_threads():
        pytest.skip("threadpoolctl finds no BLAS library")
    with threadpool_limits(limits=2, user_api="blas"):
        first, second = single_blas_thread(), single_blas_thread()
        first.__enter__()
        second.__enter__()
        assert blas_threads() == {1}
        first.__exit__(None, None, None)
        assert blas_threads() == {1}                   # the second body runs on
        second.__exit__(None, None, None)
        assert blas_threads() == {2}


_FIRST_DATASET = textwrap.dedent("""
    import sys
    from visor_mj.parallel import fork_pool

    def first_dataset(_):
        import numpy as np
        import xarray as xr
        before = set(sys.modules)
        xr.Dataset({"fz_kN": ("sample", np.arange(3.0))})
        xr.Dataset({"fz_kN": ("window", np.arange(3.0))}, coords={"window": np.arange(3)})   # an index
        xr.backends.list_engines()
        return sorted(set(sys.modules) - before)

    assert "xarray" not in sys.modules
    with fork_pool(1) as pool:
        print(len(pool.map(first_dataset, [0])[0]), "modules imported by a worker's first Dataset")
""")


def test_forked_workers_inherit_xarrays_first_use_work():
    """xarray imports its optional array modules (dask.array: about 0.5 s) at its first Dataset,
    pint at its first index coordinate (0.13 s: a run's windows have one) and lists its backends at
    its first file; fork_pool does all before it forks, so that a worker's first Dataset imports
    nothing."""
    out = subprocess.run([sys.executable, "-c", _FIRST_DATASET], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split()[0] == "0", out.stdout


_WORKER_THREADS = textwrap.dedent("""
    import os
    import numpy as np
    import scipy.linalg
    from threadpoolctl import threadpool_limits
    from visor_mj.parallel import fork_pool, single_blas_thread

    a, b = np.random.default_rng(0).random((600, 40)), np.random.default_rng(1).random((40, 60))

    def threads_after_a_run(_):
        with single_blas_thread():                        # as Simulator.run does
            a @ b
            scipy.linalg.blas.dgemm(1.0, a, b)
        return len(os.listdir("/proc/self/task"))

    with threadpool_limits(limits=2, user_api="blas"):    # OpenBLAS with its thread pool running
        a @ b
        scipy.linalg.blas.dgemm(1.0, a, b)
        with fork_pool(1) as pool:
            print(pool.map(threads_after_a_run, [0, 1]))
""")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="counts the threads in /proc")
def test_forked_workers_start_no_blas_threads():
    """A worker's run holds one BLAS thread. Had the worker set that limit itself, OpenBLAS would
    have started its thread pool anew in the child (one for numpy's library and one for scipy's),
    and those threads spin for about 0.1 s on the cores the other workers need; fork_pool forks
    its workers with the limit already held, so a worker stays one thread."""
    import numpy  # noqa: F401
    import scipy.linalg  # noqa: F401
    from threadpoolctl import threadpool_info

    if not [i for i in threadpool_info() if i["internal_api"] == "openblas"]:
        pytest.skip("the BLAS is not OpenBLAS")
    out = subprocess.run([sys.executable, "-c", _WORKER_THREADS], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[1, 1]", out.stdout
