"""What one case of the campaign still needs, and how its finished parts become its row.

This module owns the resume logic of a case: :func:`plan_case` looks at the case folder (a
finished ``summary.json``, the finished ``run<r>.npz``, ``levels.npz`` and the ensemble's member
runs, each matched on its config) and returns a :class:`CasePlan`: the runs still to simulate,
whether the level-distribution run is needed, and the ensemble's missing member runs.
:meth:`CasePlan.store_run`, :meth:`CasePlan.store_levels` (:meth:`CasePlan.run_levels` also
simulates it) and :meth:`CasePlan.store_member` save
a simulated run the moment it is done (in whichever process simulated it), and
:func:`finish_case` turns the records into the case's summary row. Whoever simulates, in this
process (:func:`visor_mj.campaign.runner.run_case`) or on the campaign's pool of workers
(:mod:`visor_mj.campaign.pool`), the files and the row are the same.
"""
from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import VisorInputError, require_positive
from .cases import CaseSpec
from .io import case_dir, levels_config, load_run, save_levels, save_run, save_windows, write_json
from .summary import LEVEL_CHANNELS_ALL, N_BOOT, level_histograms, summarize_case

__all__ = ["FORMAT_VERSION", "CasePlan", "plan_case", "finish_case", "case_scenario", "runs_scenario",
           "levels_scenario", "run_config", "run_one"]

#: Version of the run files' layout; part of the config that a resumed run must match.
FORMAT_VERSION = 1


def case_scenario(spec: CaseSpec, physics: dict | None = None):
    """The scenario of a case file, with the ``physics`` choices of the command line (``preset``,
    ``load_model``; None or absent: the file's)."""
    from ..scenario import load_scenario

    physics = physics or {}
    sc = load_scenario(spec.path, preset=physics.get("preset"))
    if physics.get("load_model") is not None:
        sc = sc.with_(visor={"load_model": physics["load_model"]})
    return sc


def runs_scenario(spec: CaseSpec, hours: float, runs: int, physics: dict | None = None):
    """The scenario of a case with ``[run] hours/runs`` replaced (the default ``loader``)."""
    sc = case_scenario(spec, physics)
    if runs > len(sc.sea.seeds):
        raise VisorInputError(f"--runs {runs}: the case has only {len(sc.sea.seeds)} base seeds")
    return sc.with_(run={"hours": float(hours), "runs": int(runs)})


def levels_scenario(scenario, hours: float):
    """The level-distribution run of a case: run 0 of ``scenario`` for ``hours``, recording the
    full series of :data:`~visor_mj.campaign.summary.LEVEL_CHANNELS_ALL` and no windows."""
    return scenario.with_(run={"hours": float(hours), "runs": 1},
                          output={"channels": list(LEVEL_CHANNELS_ALL), "full_series": True, "windows_per_run": 0})


def run_config(spec: CaseSpec, hours: float, physics: dict | None = None) -> dict:
    """What a stored run was made with (resume only reuses a run with the same config). The physics
    choices enter only when given, so that the valc106 outputs keep their config."""
    from .. import __version__

    config = {"format": FORMAT_VERSION, "case_sha256": spec.sha256(), "hours_per_run": hours,
              "package": __version__}
    physics = {k: v for k, v in (physics or {}).items() if v is not None}
    if physics:
        config["physics"] = physics
    return config


def _finished_summary(sfile: Path, config: dict, runs: int) -> dict | None:
    """The saved summary of a case if it was made with ``config`` and ``runs`` runs, else None."""
    if not sfile.exists():
        return None
    try:
        s = json.loads(sfile.read_text())
    except (OSError, json.JSONDecodeError):
        return None
    return s if s.get("config") == config and s.get("runs") == runs else None


def run_one(sim, scenario, r: int, progress: bool):
    """Run ``r`` of ``scenario`` on the prepared Simulator ``sim``, its metadata naming the scenario."""
    res = sim.run(r, progress=progress, hours=scenario.run.hours)
    res.metadata["scenario"] = scenario.to_dict()
    return res


@dataclass
class CasePlan:
    """What one case still needs (:func:`plan_case`), and its records as they come in.

    ``todo``: the runs to simulate (of ``scenario``); ``levels``: the scenario of the
    level-distribution run when ``levels.npz`` is to be made, else None; ``members``: the
    ensemble's member runs (:class:`visor_mj.campaign.ensemble.MemberPlan`) when the ensemble is
    to be run or resumed, else None; ``done``: the finished summary when the case itself needs no
    run (its row is then ``done``, with the ensemble's entry added when ``members`` is set)."""

    spec: CaseSpec
    cdir: Path
    config: dict
    hours: float
    runs: int
    ensemble: int = 1
    done: dict | None = None
    records: dict = field(default_factory=dict)
    todo: list = field(default_factory=list)
    scenario: object = None
    levels: object = None
    members: object = None

    @property
    def jobs(self) -> int:
        """Number of simulations the case still needs."""
        return len(self.todo) + (self.levels is not None) + (len(self.members.todo) if self.members else 0)

    def store_run(self, r: int, res) -> dict:
        """Save run ``r`` (its windows and its record) and keep its record."""
        save_windows(self.cdir / f"windows_run{r}.nc", res)
        self.records[r] = save_run(self.cdir / f"run{r}.npz", res, self.config)
        return self.records[r]

    def store_levels(self, res) -> None:
        """Save the level distributions of the level-distribution run ``res`` (``levels.npz``)."""
        if res.series is not None:
            save_levels(self.cdir / "levels.npz", self.config, self.levels.run.hours,
                        level_histograms(res.series, LEVEL_CHANNELS_ALL))

    def run_levels(self, sim) -> None:
        """Simulate the level-distribution run on the case's prepared Simulator ``sim``
        (:meth:`~visor_mj.sim.Simulator.for_scenario`) and store it (:meth:`store_levels`)."""
        self.store_levels(run_one(sim.for_scenario(self.levels), self.levels, 0, False))

    def store_member(self, i: int, res) -> dict:
        """Save member run ``i`` of the ensemble and keep its record."""
        return self.members.store(i, res)


def plan_case(spec: CaseSpec, out: Path, hours: float | None = None, runs: int | None = None, *,
              physics: dict | None = None, ensemble: int = 1, levels_hours: float = 1.0,
              loader: Callable | None = None, log=None) -> CasePlan:
    """The :class:`CasePlan` of a case in ``out``: what is finished (matched on the case file's
    hash, the hours per run, the package version and the physics choices) and what is to be run.

    ``levels_hours``: the length of the level-distribution run (0: none; none either with a
    ``loader``, whose scenarios are not the case file's). ``loader(spec, hours, runs)``: the
    scenario of the runs (default: the case file's)."""
    hours = require_positive("--hours-per-run", spec.hours if hours is None else hours)
    runs = int(spec.runs if runs is None else runs)
    if runs < 1:
        raise VisorInputError(f"--runs must be >= 1, got {runs}")
    log = log or (lambda msg: None)
    cdir = case_dir(out, spec)
    cdir.mkdir(parents=True, exist_ok=True)
    config = run_config(spec, hours, physics)
    plan = CasePlan(spec, cdir, config, hours, runs, ensemble)

    def scenario():                  # read once, when something is to be run
        if plan.scenario is None:
            plan.scenario = loader(spec, hours, runs) if loader else runs_scenario(spec, hours, runs, physics)
        return plan.scenario

    want_levels = bool(levels_hours) and loader is None
    sfile = cdir / "summary.json"
    done = _finished_summary(sfile, config, runs)
    if done is not None:
        log(f"{spec.name}: finished earlier, loaded from {sfile}")
        if want_levels and not (cdir / "levels.npz").exists():
            plan.levels = levels_scenario(scenario(), min(levels_hours, hours))
        if ensemble == 1:
            done.pop("ensemble", None)      # the tables show what was asked for
            plan.done = done
            return plan
        if (done.get("ensemble") or {}).get("members") == ensemble:
            plan.done = done
            return plan
        records = [load_run(cdir / f"run{r}.npz") for r in range(runs)]
        if all(d is not None for d in records):
            plan.done = done
            plan.records = dict(enumerate(records))
            scenario()
            plan.members = _members(plan, log)
            return plan
        log(f"{spec.name}: a run file is missing or unreadable; its runs are made again for the ensemble")
    for r in range(runs):
        rfile = cdir / f"run{r}.npz"
        d = load_run(rfile) if rfile.exists() else None
        if d is not None and d.get("config") == config:
            log(f"{spec.name}: run {r} resumed from {rfile.name}")
            plan.records[r] = d
        else:
            plan.todo.append(r)
    need_levels = want_levels and levels_config(cdir / "levels.npz") != config
    if plan.todo or ensemble > 1:
        scenario()
    if need_levels:
        plan.levels = levels_scenario(scenario(), min(levels_hours, hours))
    if ensemble > 1:
        plan.members = _members(plan, log)
    return plan


def _members(plan: CasePlan, log):
    from .ensemble import plan_members

    return plan_members(plan.scenario, plan.ensemble, plan.cdir / "ensemble", plan.config, log=log)


def finish_case(plan: CasePlan, n_boot: int = N_BOOT, volume_fn: Callable | None = None) -> dict:
    """The summary row of a case whose runs are all stored (written to its ``summary.json``
    unless it was finished earlier and nothing was added)."""
    if plan.done is not None and plan.members is None:
        return plan.done
    records = [plan.records[r] for r in range(plan.runs)]
    if plan.done is not None:
        row = plan.done
    else:
        row = summarize_case(plan.spec, [d["peaks"] for d in records], [d["duration_s"] for d in records],
                             n_boot=n_boot, volume_fn=volume_fn)
        row["config"] = plan.config
        row["events"] = [dict(e, run=r) for r, d in enumerate(records) for e in d.get("events", [])]
    if plan.members is not None:
        from .ensemble import member_levels

        row = dict(row, ensemble=plan.members.summary(member_levels([d["peaks"] for d in records])))
    write_json(plan.cdir / "summary.json", row)
    return row
