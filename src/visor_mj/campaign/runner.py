"""Running the campaign: the run loop with resume, the workers, and the order of the outputs.

This module owns how the cases are run: :func:`simulate_runs` (the runs of one scenario on one
prepared :class:`visor_mj.sim.Simulator`, sequentially or on forked worker processes or threads),
:func:`run_case` (run or resume one case in this process: what is finished and what is to be run
comes from :mod:`visor_mj.campaign.plan`) and :func:`run_campaign` (every case, case after case
or on one pool of workers for the whole campaign, :mod:`visor_mj.campaign.pool`; then the
tables, the figures and the campaign JSON). The numbers come from
:mod:`visor_mj.campaign.summary`, the files from :mod:`visor_mj.campaign.io` and the figures
from :mod:`visor_mj.campaign.plots`.
"""
from __future__ import annotations

import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from ..errors import VisorInputError
from ..fileio import check_writable
from ..parallel import counted, fork_pool, single_blas_thread
from ..provenance import versions
from .cases import CaseSpec
from .io import write_json, write_tables
from .plan import FORMAT_VERSION, CasePlan, finish_case, plan_case, run_one
from .plots import write_figures
from .summary import N_BOOT, campaign_document

__all__ = ["FORMAT_VERSION", "simulate_runs", "run_case", "run_campaign"]


# --------------------------------------------------------------------------------------------
# Simulation interface (visor_mj.scenario + visor_mj.sim)
# --------------------------------------------------------------------------------------------
def _default_simulate():
    from ..sim import simulate

    return simulate


#: the prepared Simulator and scenario that forked worker processes inherit (see simulate_runs)
_FORKED: dict = {}


def _forked_run(r):
    return run_one(_FORKED["sim"], _FORKED["scenario"], r, False)


def _check_backend(workers, backend: str | None) -> str:
    """The backend to use (``None``: the platform's default), after checking ``workers`` and ``backend``."""
    import multiprocessing as mp

    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise VisorInputError(f"--workers must be an integer >= 1, got {workers!r}")
    can_fork = "fork" in mp.get_all_start_methods()
    if backend is None:   # fork is safe on Linux; macOS system libraries may not survive it
        backend = "process" if can_fork and sys.platform.startswith("linux") else "thread"
    if backend not in ("process", "thread"):
        raise VisorInputError(f"backend must be 'process' or 'thread', got {backend!r}")
    if backend == "process" and not can_fork:
        raise VisorInputError("backend 'process' needs a platform that can fork (Linux); use 'thread'")
    return backend


def simulate_runs(scenario, runs: Sequence[int], workers: int = 1, progress: bool = True,
                  simulator=None, backend: str | None = None):
    """Yield ``(run, RunResult)`` for each run index, in order, on ``workers`` workers.

    All workers use one prepared :class:`visor_mj.sim.Simulator` (its model, tables and reaction
    map are read-only during a run; each run makes its own MjData and buffers), so the results are
    the same, bit for bit, as one run after the other (a test checks it). ``workers = 1`` is the
    plain sequential loop. ``simulator``: an already prepared Simulator of this scenario (its
    set-up takes about a second).

    ``backend``: ``"process"`` (the default on Linux): worker processes forked after the
    Simulator is prepared, so they inherit it without a set-up of their own and run free of the
    GIL (the fast path is many small numpy operations, which threads do not overlap well);
    ``"thread"``: a thread pool in this process (the default elsewhere; macOS can fork, but its
    system libraries may not survive it, so ask for ``"process"`` there explicitly).
    """

    runs = list(runs)
    backend = _check_backend(workers, backend)
    if workers == 1 or len(runs) < 2:
        if simulator is not None:
            for r in runs:
                yield r, run_one(simulator, scenario, r, progress)
            return
        simulate = _default_simulate()
        for r in runs:
            yield r, simulate(scenario, run=r, progress=progress)
        return
    from ..sim import Simulator

    sim = simulator if simulator is not None else Simulator(scenario)
    sim.warm_up()  # the lazy set-up, once, before the workers start
    n = min(workers, len(runs))
    kind = {"process": "processes", "thread": "threads"}[backend]
    desc = f"{scenario.name} runs ({n} {kind})"
    if backend == "process":
        _FORKED.update(sim=sim, scenario=scenario)
        try:
            with fork_pool(n) as pool:
                yield from counted(zip(runs, pool.imap(_forked_run, runs)), len(runs), desc, progress)
        finally:
            _FORKED.clear()
        return
    from concurrent.futures import ThreadPoolExecutor

    # one BLAS thread from this thread, for as long as any run goes on (the runs' own limits
    # nest in it: parallel.single_blas_thread); the caller's code between results shares it
    with single_blas_thread(), ThreadPoolExecutor(max_workers=n) as ex:
        futures = [(r, ex.submit(run_one, sim, scenario, r, False)) for r in runs]
        yield from counted(((r, fut.result()) for r, fut in futures), len(runs), desc, progress)


# --------------------------------------------------------------------------------------------
# One case
# --------------------------------------------------------------------------------------------
def _visor_volume_fn():
    """Submerged visor volume (m3) at a draught (m above baseline), from the visor tables."""
    try:
        from ..visor import load_tables

        t = load_tables()
        return t.volume
    except Exception:
        return None


def _simulate_plan(plan: CasePlan, simulate: Callable | None, workers: int, progress: bool) -> None:
    """Simulate and store what ``plan`` still needs, in this process (``workers`` > 1: the runs on
    that many workers, :func:`simulate_runs`). With the default simulator the runs, the
    level-distribution run and the member runs share one prepared Simulator
    (:meth:`~visor_mj.sim.Simulator.for_scenario`), as on the campaign's pool."""
    if simulate is not None:         # a given simulator (no ensemble: run_case refuses it)
        for r in plan.todo:          # each run is saved as soon as it is done (resume)
            plan.store_run(r, simulate(plan.scenario, run=r, progress=progress))
        if plan.levels is not None:
            plan.store_levels(simulate(plan.levels, run=0, progress=False))
        return
    if not plan.jobs:
        return
    from ..sim import Simulator

    sim = Simulator.from_scenario(plan.scenario)
    for r, res in simulate_runs(plan.scenario, plan.todo, workers=workers, progress=progress, simulator=sim):
        plan.store_run(r, res)
    if plan.levels is not None:
        plan.run_levels(sim)
    if plan.members is not None and plan.members.todo:
        msc = plan.members.scenario
        for i, res in simulate_runs(msc, plan.members.todo, workers=workers, progress=progress,
                                    simulator=sim.for_scenario(msc)):
            plan.store_member(i, res)


def run_case(spec: CaseSpec, out: Path, hours: float | None = None, runs: int | None = None,
             progress: bool = True, simulate: Callable | None = None, n_boot: int = N_BOOT,
             log=None, loader: Callable | None = None, levels_hours: float = 1.0,
             workers: int = 1, physics: dict | None = None, ensemble: int = 1) -> dict:
    """Run (or resume) one case: ``runs`` runs of ``hours`` each; returns its summary row.

    The level distribution of all samples ("one value taken at each time step", VALC106 §4) of
    F_Z, the opening moment and η comes from the first ``levels_hours`` of run 0 (a run of its
    own that keeps the full series of these channels; ``levels.npz``).

    ``ensemble`` = K > 1 also runs (or resumes) K − 1 further seed sets and adds the row's
    ``"ensemble"`` entry, the 5–95 % spread of the levels over the K sets
    (:mod:`visor_mj.campaign.ensemble`; only with the default simulator).

    ``physics``: ``{"preset": ..., "load_model": ...}`` from the command line (None: the case files').

    A finished run (``run<r>.npz`` with a matching config) is loaded instead of rerun; a
    finished case (``summary.json`` with a matching config and run count) is loaded whole
    (:func:`visor_mj.campaign.plan.plan_case`). ``workers`` > 1 runs the missing runs on that
    many worker processes (threads on other systems than Linux; :func:`simulate_runs`; only with
    the default simulator).
    """
    if ensemble > 1 and simulate is not None:
        raise VisorInputError("--ensemble runs the members on the package's simulator, not on a given one")
    log = log or (lambda msg: print(msg, file=sys.stderr))
    plan = plan_case(spec, out, hours, runs, physics=physics, ensemble=ensemble, levels_hours=levels_hours,
                     loader=loader, log=log)
    _simulate_plan(plan, simulate, workers, progress)
    return finish_case(plan, n_boot, _visor_volume_fn())


# --------------------------------------------------------------------------------------------
# The campaign
# --------------------------------------------------------------------------------------------
def run_campaign(cases: Sequence[CaseSpec], out, hours: float | None = None,
                 runs: int | None = None, json_path=None, progress: bool = True,
                 simulate: Callable | None = None, figures: bool = True,
                 n_boot: int = N_BOOT, log=None, loader: Callable | None = None,
                 workers: int = 1, physics: dict | None = None, ensemble: int = 1) -> dict:
    """Run (or resume) the cases, then write the tables, figures and the JSON summary.

    ``ensemble`` = K > 1: every case also on K − 1 further seed sets, and the 5–95 % spread of its
    levels over the K sets in the tables and the trend figure (:func:`run_case`).

    ``workers`` > 1 with the default simulator on Linux: every simulation of every case (runs,
    level-distribution runs, ensemble members) on one pool of that many worker processes
    (:mod:`visor_mj.campaign.pool`), the cases summarised here as they finish; otherwise case
    after case (:func:`run_case`, its runs on ``workers`` workers). The files and the rows are
    the same either way. ``physics``: ``{"preset", "load_model"}`` of the command line for every
    case (:func:`run_case`)."""
    from tqdm import tqdm

    from .ensemble import check_ensemble

    t_start = time.perf_counter()
    backend = _check_backend(workers, None)             # bad input before any folder is made
    ensemble = check_ensemble(ensemble)
    out = check_writable(out)
    if json_path is not None:
        check_writable(Path(json_path).resolve().parent)
    if simulate is None and loader is None and workers > 1 and backend == "process":
        from .pool import run_cases

        log = log or (lambda msg: print(msg, file=sys.stderr))
        plans = [plan_case(spec, out, hours, runs, physics=physics, ensemble=ensemble, log=log) for spec in cases]
        rows = run_cases(plans, workers, progress=progress, n_boot=n_boot, volume_fn=_visor_volume_fn())
    else:
        rows = []
        bar = tqdm(cases, desc="cases", unit="case", disable=not progress, file=sys.stderr)
        for spec in bar:
            bar.set_postfix_str(spec.name)
            rows.append(run_case(spec, out, hours, runs, progress=progress, simulate=simulate,
                                 n_boot=n_boot, log=log, loader=loader, workers=workers, physics=physics,
                                 ensemble=ensemble))
    write_tables(rows, out)
    if figures:
        write_figures(cases, rows, out, workers=workers)
    doc = campaign_document(rows, n_boot, time.perf_counter() - t_start, versions())
    if json_path is not None:
        write_json(json_path, doc)
    write_json(out / "campaign.json", doc)
    return doc
