"""One pool of worker processes for every simulation of a campaign.

This module owns :func:`run_cases`: the runs, the level-distribution runs and the ensemble's
member runs of all the cases of a campaign (their :class:`visor_mj.campaign.plan.CasePlan`) as
one queue of jobs on ``workers`` processes forked once. Each worker prepares the
:class:`visor_mj.sim.Simulator` of the case it is on (once; the level and member runs use it
through :meth:`~visor_mj.sim.Simulator.for_scenario`), saves each run the moment it is done
(windows and record, :meth:`CasePlan.store_run`) and sends back only the small per-encounter
record. This process finishes a case (its bootstrap summary,
:func:`visor_mj.campaign.plan.finish_case`) as soon as its last job is in, while the workers go
on with the next cases: no worker waits for a case's summary, its set-up or its files.

Every run is the one that the case-after-case path (:func:`visor_mj.campaign.runner.run_case`)
makes, bit for bit (a test compares the two), and each job's files are written atomically, so an
interrupted campaign resumes from its finished runs either way.
"""
from __future__ import annotations

from collections.abc import Callable, Sequence

from ..parallel import counted, fork_pool
from .plan import CasePlan, finish_case, run_one
from .summary import N_BOOT

__all__ = ["run_cases"]

#: what the forked workers inherit: the plans, and each worker's prepared Simulator of its case
_FORKED: dict = {}


def _simulator(ci: int):
    """The prepared Simulator of case ``ci`` in this worker (the previous case's is dropped)."""
    cache = _FORKED["sims"]
    if ci not in cache:
        from ..sim import Simulator

        cache.clear()
        cache[ci] = Simulator.from_scenario(_FORKED["plans"][ci].scenario)
    return cache[ci]


def _job(job):
    """Simulate and store one job ``(kind, case, index)``; returns ``(job, record)``."""
    kind, ci, i = job
    plan: CasePlan = _FORKED["plans"][ci]
    sim = _simulator(ci)
    if kind == "run":
        return job, plan.store_run(i, run_one(sim, plan.scenario, i, False))
    if kind == "levels":
        plan.run_levels(sim)
        return job, None
    msc = plan.members.scenario
    return job, plan.store_member(i, run_one(sim.for_scenario(msc), msc, i, False))


def _jobs(plans: Sequence[CasePlan]) -> list[tuple[str, int, int]]:
    """The jobs of every case, case after case: its runs, its member runs, then its (shorter)
    level-distribution run."""
    jobs = []
    for ci, p in enumerate(plans):
        jobs += [("run", ci, r) for r in p.todo]
        if p.members is not None:
            jobs += [("member", ci, i) for i in p.members.todo]
        if p.levels is not None:
            jobs.append(("levels", ci, 0))
    return jobs


def run_cases(plans: Sequence[CasePlan], workers: int, progress: bool = True, n_boot: int = N_BOOT,
              volume_fn: Callable | None = None) -> list[dict]:
    """Simulate what the ``plans`` still need on ``workers`` forked processes and return the rows
    of the cases (:func:`~visor_mj.campaign.plan.finish_case`), in the order of ``plans``.

    One progress bar counts the simulations of the whole campaign. An error in a job (a bad
    scenario) stops the campaign with that error; the runs finished until then are saved."""
    plans = list(plans)
    jobs = _jobs(plans)
    left = [p.jobs for p in plans]
    rows: list = [None] * len(plans)

    def finish_ready():      # the cases with nothing to run: summarised while the workers run
        for ci, p in enumerate(plans):
            if left[ci] == 0 and rows[ci] is None:
                rows[ci] = finish_case(p, n_boot, volume_fn)

    if not jobs:
        finish_ready()
        return rows
    _FORKED.update(plans=plans, sims={})
    try:
        with fork_pool(min(workers, len(jobs))) as pool:
            done = pool.imap_unordered(_job, jobs)
            finish_ready()
            for (kind, ci, i), rec in counted(done, len(jobs), f"campaign ({workers} processes)", progress):
                p = plans[ci]
                if kind == "run":
                    p.records[i] = rec
                elif kind == "member":
                    p.members.records[i] = rec
                left[ci] -= 1
                if left[ci] == 0:
                    rows[ci] = finish_case(p, n_boot, volume_fn)
    finally:
        _FORKED.clear()
    return rows
