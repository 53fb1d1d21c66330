"""Where the cells of a sweep run: in this process or on ``dask.distributed``; and the run itself.

This module owns the engines (a :class:`Engine`: in-process, a ``LocalCluster`` of this
machine's cores on the loopback interface, or any running scheduler by address, with the same
code and the same results bit for bit) and :func:`run_sweep`: the cells that a resumed run does
not find, their files, and the Dataset (:mod:`visor_mj.sweep.dataset`) written atomically.
"""
from __future__ import annotations

import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import VisorInputError
from ..fileio import write_netcdf
from .cells import read_cell, run_cell, write_cell
from .dataset import _write_zarr, assemble
from .spec import Sweep

__all__ = ["Engine", "SweepResult", "run_sweep", "connect", "check_workers", "MALLOC_TRIM_KEY"]

# --------------------------------------------------------------------------------------------
# Engines
# --------------------------------------------------------------------------------------------
#: Dask's nanny starts every worker process with ``MALLOC_TRIM_THRESHOLD_=65536``
#: (``distributed.nanny.pre-spawn-environ``). Setting it switches off glibc's dynamic mmap
#: threshold, so each of the fast path's many temporary arrays of more than 128 kB is mapped and
#: unmapped anew: the simulation runs about 2.5x slower (measured, docs/user/sweeps.md).
#: The local cluster leaves it unset; for remote workers, see docs/user/sweeps.md.
MALLOC_TRIM_KEY = "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_"


def _local_cluster(n: int):
    """A LocalCluster of ``n`` single-threaded worker processes, on the loopback interface only
    (no dashboard), whose workers keep glibc's default malloc tuning (:data:`MALLOC_TRIM_KEY`)."""
    import logging

    import dask
    from dask.distributed import LocalCluster

    with dask.config.set({MALLOC_TRIM_KEY: None}):
        # dashboard_address=None leaves the dashboard off, but the scheduler still serves its HTTP
        # routes (health, metrics) on port 8787 of 127.0.0.1, or on another with a warning when
        # 8787 is taken: a free loopback port instead
        return LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                            dashboard_address=None, silence_logs=logging.ERROR,
                            scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"})


def _malloc_trim_env():
    return os.environ.get("MALLOC_TRIM_THRESHOLD_")


def check_workers(client) -> None:
    """Warn when the cluster's workers run with Dask's ``MALLOC_TRIM_THRESHOLD_`` (slow, see
    :data:`MALLOC_TRIM_KEY`); the results are the same either way."""
    import warnings

    try:
        envs = client.run(_malloc_trim_env)
    except Exception:                    # pragma: no cover - a worker without visor_mj, say
        return
    slow = sorted(w for w, v in envs.items() if v is not None)
    if slow:
        warnings.warn(f"{len(slow)} of {len(envs)} Dask worker(s) run with MALLOC_TRIM_THRESHOLD_ set, which slows "
                      "the simulation about 2.5x; start them with the Dask setting "
                      "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_ = null (docs/user/sweeps.md)",
                      stacklevel=2)


def connect(scheduler: str, timeout: float = 20.0):
    """A ``dask.distributed.Client`` on a running scheduler, or a one-line error."""
    from dask.distributed import Client

    try:
        return Client(scheduler, timeout=f"{timeout:g}s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise VisorInputError(f"--scheduler {scheduler}: cannot connect to a Dask scheduler there "
                              f"({type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else exc})") from None


def _in_process(tasks):
    for t in tasks:
        yield run_cell(t)


def _on_client(client, tasks):
    from dask.distributed import as_completed

    futures = [client.submit(run_cell, t, pure=False, priority=-i) for i, t in enumerate(tasks)]
    try:
        for fut in as_completed(futures):
            try:
                rec = fut.result()
            except (ImportError, RuntimeError) as exc:
                text = " ".join(str(exc).split())
                text = text if len(text) <= 160 else text[:157] + "..."
                if isinstance(exc, ImportError) or "deserializ" in text:
                    raise VisorInputError(f"the Dask cluster cannot run visor_mj.sweep.run_cell ({type(exc).__name__}: "
                                          f"{text}): install the same visor-mj on the scheduler and every "
                                          "worker") from None
                raise
            fut.release()
            yield rec
    finally:
        for f in futures:
            f.cancel()




@dataclass
class SweepResult:
    dataset: Any
    path: Path | None
    computed: int
    reused: int


class Engine:
    """Where the cells run, started on first use and closed with the context.

    ``client``: a ``dask.distributed.Client`` (kept open); else ``scheduler``: the address of a
    running Dask scheduler; else ``workers`` > 1: a ``LocalCluster`` of that many single-threaded
    worker processes on 127.0.0.1 (no dashboard); ``workers == 1``: this process, no Dask."""

    def __init__(self, workers: int = 1, scheduler: str | None = None, client=None):
        if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
            raise VisorInputError(f"--workers must be an integer >= 1, got {workers!r}")
        self.workers, self.scheduler, self._client = int(workers), scheduler, client
        self._own_client = self._own_cluster = None

    def client(self, n_tasks: int):
        """The Dask client for ``n_tasks`` tasks, or None to run them in this process."""
        if self._client is None and self.scheduler is not None:
            self._client = self._own_client = connect(self.scheduler)
            check_workers(self._client)
        elif self._client is None and self.workers > 1 and n_tasks > 1:
            from dask.distributed import Client

            self._own_cluster = _local_cluster(min(self.workers, n_tasks))
            self._client = self._own_client = Client(self._own_cluster)
            check_workers(self._client)
        return self._client

    def run(self, tasks: list):
        """Yield the records of ``tasks`` as they finish."""
        cl = self.client(len(tasks))
        return _in_process(tasks) if cl is None else _on_client(cl, tasks)

    def close(self):
        if self._own_client is not None:
            self._own_client.close()
            self._own_client = self._client = None
        if self._own_cluster is not None:
            self._own_cluster.close()
            self._own_cluster = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def run_sweep(sweep: Sweep, out, *, workers: int = 1, scheduler: str | None = None, client=None,
              engine: Engine | None = None, progress: bool = True, zarr: bool = False,
              filename: str | None = "sweep") -> SweepResult:
    """Run the cells of ``sweep`` that ``out/cells`` does not hold yet, then assemble the Dataset and
    write it to ``out/<filename>.nc`` (``.zarr`` with ``zarr=True``; nothing with ``filename=None``).

    The cells run on ``engine``, else on ``Engine(workers, scheduler, client)`` (see :class:`Engine`):
    the same results, bit for bit, on every engine. Cell files are written as the cells finish, so
    an interrupted sweep resumes from them."""
    from tqdm import tqdm

    from ..fileio import output_folder

    cells = sweep.cells()
    out = Path(out)
    own = engine is None
    engine = Engine(workers, scheduler, client) if engine is None else engine

    def keep(folder):
        return any((folder / "cells").glob("*.json"))

    path = None
    try:
        with output_folder(out, keep=keep) as folder:
            done = {}
            for c in cells:
                rec = read_cell(folder, c)
                if rec is not None:
                    done[c.key] = rec
            reused = len(done)
            todo = [c for c in cells if c.key not in done]
            if todo:
                stream = engine.run([{"key": c.key, "scenario": c.scenario} for c in todo])
                with tqdm(total=len(cells), initial=reused, unit="cell", desc=sweep.name, disable=not progress,
                          file=sys.stderr, leave=False) as bar:
                    for rec in stream:
                        done[rec["key"]] = write_cell(folder, rec)
                        bar.update(1)
            ds = assemble(sweep, done)
            if filename is not None:
                path = folder / (f"{filename}.zarr" if zarr else f"{filename}.nc")
                (_write_zarr if zarr else write_netcdf)(ds, path)
    finally:
        if own:
            engine.close()
    return SweepResult(ds, path, len(cells) - reused, reused)
