"""One pool of worker processes for every simulation of a campaign.

This module owns :func:`run_cases`: the runs, the level-distribution runs and the ensemble's
member runs of all the cases of a campaign (their :class:`visor_mj.campaign.plan.CasePlan`) as
one queue of jobs on ``workers`` processes forked once. The jobs go in bundles, those of one
seed of the cases that share a ship, speed, heading and sea but for its Hs (:func:`_jobs`), so
that one worker computes the strip theory of that seed once (the per-process cache of
:func:`visor_mj.sim.inputs.shipped_hull_raos`), the longest bundles first. Each worker prepares
the :class:`visor_mj.sim.Simulator` of each case it is on (kept for the case's next bundle; the
level and member runs use it through :meth:`~visor_mj.sim.Simulator.for_scenario`), saves each
run the moment it is done (windows and record, :meth:`CasePlan.store_run`) and sends back only
the small per-encounter record. This process finishes a case (its bootstrap summary,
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

#: what the forked workers inherit: the plans, and each worker's prepared Simulators of its cases
_FORKED: dict = {}
#: the prepared Simulators a worker keeps (its most recent cases: a bundle holds up to a group's)
_SIMULATORS_KEPT = 4


def _simulator(ci: int):
    """The prepared Simulator of case ``ci`` in this worker (the least recently used of
    :data:`_SIMULATORS_KEPT` dropped to make room)."""
    cache = _FORKED["sims"]
    if ci in cache:
        cache[ci] = cache.pop(ci)                   # the most recently used last
    else:
        from ..sim import Simulator

        while len(cache) >= _SIMULATORS_KEPT:
            cache.pop(next(iter(cache)))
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


def _bundle(jobs):
    """Simulate and store the jobs of one bundle, one after the other; returns their ``(job, record)``."""
    return [_job(j) for j in jobs]


def _rao_key(scenario, r: int) -> tuple:
    """What the strip-theory RAOs of run ``r`` of ``scenario`` are likely to be the same for: the
    ship but for its bow wave and trim correction (speed, heading, the strip-theory options), the
    sea but for its Hs (VALC106 §3.1's draws do not depend on Hs, :func:`~visor_mj.seastate.draw_components`)
    and the run's seed. Runs of one key call :func:`~visor_mj.sim.inputs.shipped_hull_raos` with the
    same frequencies; a key that groups runs of other frequencies costs nothing but the grouping
    (each call is cached on its own arguments)."""
    sh, sea = scenario.ship, scenario.sea
    ship = (sh.speed_kn, sh.heading_deg, sh.strip_formulation, sh.sections, sh.unified, sh.swell_up)
    others = repr([(f, getattr(sea, f)) for f in sea.__dataclass_fields__ if f not in ("hs", "seeds")])
    return repr(ship), others, scenario.seed(r)                # (as text: a field may be a list)


def _jobs(plans: Sequence[CasePlan]) -> list[list[tuple[str, int, int]]]:
    """The jobs ``(kind, case, index)`` of every case (its runs, its member runs, its
    level-distribution run) in bundles of one :func:`_rao_key` each, in the order their keys first
    appear, then the longest bundles (in simulated hours) first: the shortest are left for the end,
    when a worker that is done waits for the others."""
    bundles: dict = {}
    for ci, p in enumerate(plans):
        jobs = [("run", ci, r, p.scenario, r) for r in p.todo]
        if p.members is not None:
            jobs += [("member", ci, i, p.members.scenario, i) for i in p.members.todo]
        if p.levels is not None:
            jobs.append(("levels", ci, 0, p.levels, 0))
        for kind, c, i, sc, r in jobs:
            b = bundles.setdefault(_rao_key(sc, r), [[], 0.0])
            b[0].append((kind, c, i))
            b[1] += sc.run.hours
    return [b[0] for b in sorted(bundles.values(), key=lambda b: -b[1])]


def run_cases(plans: Sequence[CasePlan], workers: int, progress: bool = True, n_boot: int = N_BOOT,
              volume_fn: Callable | None = None) -> list[dict]:
    """Simulate what the ``plans`` still need on ``workers`` forked processes and return the rows
    of the cases (:func:`~visor_mj.campaign.plan.finish_case`), in the order of ``plans``.

    One progress bar counts the simulations of the whole campaign. An error in a job (a bad
    scenario) stops the campaign with that error; the runs finished until then are saved."""
    plans = list(plans)
    bundles = _jobs(plans)
    n_jobs = sum(len(b) for b in bundles)
    left = [p.jobs for p in plans]
    rows: list = [None] * len(plans)

    def finish_ready():      # the cases with nothing to run: summarised while the workers run
        for ci, p in enumerate(plans):
            if left[ci] == 0 and rows[ci] is None:
                rows[ci] = finish_case(p, n_boot, volume_fn)

    if not bundles:
        finish_ready()
        return rows
    _FORKED.update(plans=plans, sims={})
    try:
        with fork_pool(min(workers, len(bundles))) as pool:
            done = (jr for b in pool.imap_unordered(_bundle, bundles) for jr in b)
            finish_ready()
            for (kind, ci, i), rec in counted(done, n_jobs, f"campaign ({workers} processes)", progress):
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
