"""Ensembles in the campaign: the levels of a case over K independent seed sets (issue 13).

What this module owns
---------------------
The bootstrap band of Table 5.1 resamples the encounters of *one* drawn sea; it leaves out the
draw of the sea itself, the largest uncertainty of a 36 h estimate. ``visor-mj reproduce
--ensemble K`` runs every case again on ``K − 1`` further seed sets and reports, beside the
fixed-seed level and its bootstrap band, the 5–95 % spread of the 1e-3 and 1e-4 levels over the
K sets:

- member 0 is the case itself (its fixed base seeds, the Table 5.1 value);
- member ``m ≥ 1`` has the seeds :func:`visor_mj.sweep.member_seeds` (the same ones that a sweep
  with ``ensemble = K`` uses, so a sweep and the campaign agree member by member);
- each member's level is the same estimator as the table's: the log-linear tail fit of its pooled
  runs (:func:`visor_mj.stats.tail_fit_loglinear`), and the spread is
  :func:`visor_mj.sweep.ensemble_spread` (numpy's linear quantiles, 5 and 95 %).

The member runs of all members go through one prepared simulator, as runs ``0 … (K−1)·R − 1``
of one scenario whose seeds are the members' seeds one after the other
(:func:`member_scenario`), on the campaign's worker processes. They observe only the
per-encounter maxima of the channels whose levels the ensemble reports (no other channel, no time
windows, no full series): none of these changes the maxima.
Each member run is saved as ``<case>/ensemble/m<m>_run<r>.npz`` with its config and resumes like
the case's own runs.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import stats
from ..errors import VisorInputError
from ..sweep import LEVEL_CHANNELS
from .io import load_run, save_run
from .summary import PROBS, pkey

__all__ = ["ENSEMBLE_CHANNELS", "member_scenario", "member_levels", "ensemble_summary", "MemberPlan", "plan_members"]

#: The channels whose levels the ensemble reports (present ones only): those of a sweep.
ENSEMBLE_CHANNELS = LEVEL_CHANNELS


def check_ensemble(k) -> int:
    """``k`` as the number of seed sets (an integer >= 1), or a one-line error."""
    if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k < 1:
        raise VisorInputError(f"--ensemble must be an integer >= 1, got {k!r}")
    return int(k)


def member_scenario(scenario, members: int):
    """The scenario whose runs are those of members ``1 … members − 1`` of ``scenario``.

    Run ``(m − 1)·R + r`` of the result is run ``r`` of member ``m`` (R = ``scenario.run.runs``):
    seed :func:`visor_mj.sweep.member_seeds` ``(base, m)[r]``. It keeps the per-encounter maxima
    of the :data:`ENSEMBLE_CHANNELS` only (no other channel, no windows, no full series: none of
    them changes the maxima)."""
    from ..scenario import CHANNELS
    from ..sweep import member_seeds

    runs = int(scenario.run.runs)
    base = tuple(scenario.sea.seeds[:runs])
    seeds = [s for m in range(1, members) for s in member_seeds(base, m)]
    return scenario.with_(sea={"seeds": seeds}, run={"runs": len(seeds)},
                          output={"windows_per_run": 0, "full_series": False,
                                  "channels": [c for c in ENSEMBLE_CHANNELS if c in CHANNELS]})


def member_levels(peaks_runs: Sequence[dict], channels: Sequence[str] = ENSEMBLE_CHANNELS) -> dict:
    """``{channel: {"p1e-3": level, "p1e-4": level}}`` of one member from its runs' per-encounter
    maxima: the table's estimator (log-linear tail fit of the pooled runs); None where the tail
    cannot be fitted (too few encounters)."""
    out = {}
    for c in channels:
        if not all(c in p for p in peaks_runs):
            continue
        pooled = np.concatenate([np.asarray(p[c], float) for p in peaks_runs])
        try:
            lv = np.atleast_1d(stats.tail_fit_loglinear(pooled).level_at(np.array(PROBS)))
        except VisorInputError:
            lv = np.full(len(PROBS), np.nan)
        out[c] = {pkey(p): (float(v) if np.isfinite(v) else None) for p, v in zip(PROBS, lv)}
    return out


def ensemble_summary(members: Sequence[dict]) -> dict:
    """The spread over the members (each a :func:`member_levels` dict; member 0 first).

    ``{"members": K, "quantiles": [0.05, 0.95], channel: {"p1e-4": [levels of each member],
    "p1e-4_spread": [q05, q95], "p1e-4_median": ...}}``."""
    from ..sweep import SPREAD_QUANTILES, ensemble_spread

    doc: dict = {"members": len(members), "quantiles": list(SPREAD_QUANTILES)}
    chans = [c for c in members[0] if all(c in m for m in members)] if members else []
    for c in chans:
        d = {}
        for p in PROBS:
            k = pkey(p)
            v = np.array([np.nan if m[c][k] is None else m[c][k] for m in members], float)
            lo, hi = ensemble_spread(v)
            d[k] = [None if not np.isfinite(x) else float(x) for x in v]
            d[k + "_spread"] = [float(lo), float(hi)]
            d[k + "_median"] = float(np.nanmedian(v)) if np.isfinite(v).any() else None
        doc[c] = d
    return doc


@dataclass
class MemberPlan:
    """Members ``1 … K − 1`` of a case (:func:`plan_members`): the scenario whose run ``i`` is
    run ``i mod R`` of member ``i // R + 1`` (:func:`member_scenario`), each run's file and
    config, the records found finished and the runs still to simulate (``todo``)."""

    scenario: object
    members: int
    paths: list
    configs: list
    records: dict
    todo: list

    def store(self, i: int, res) -> dict:
        """Save member run ``i`` and keep its record."""
        self.records[i] = save_run(self.paths[i], res, self.configs[i])
        return self.records[i]

    def summary(self, member0: dict) -> dict:
        """:func:`ensemble_summary` of ``member0`` (the case's own :func:`member_levels`) and the
        members, all of whose runs are stored."""
        runs = self.scenario.run.runs // (self.members - 1)
        per = [member0] + [member_levels([self.records[(m - 1) * runs + r]["peaks"] for r in range(runs)])
                           for m in range(1, self.members)]
        return ensemble_summary(per)


def plan_members(scenario, members: int, folder: Path, config: dict, log=None) -> MemberPlan | None:
    """The :class:`MemberPlan` of members ``1 … members − 1`` of a case (None for one member).

    ``scenario``: the case's scenario (its hours and runs); ``folder``: the case's ``ensemble/``
    folder; ``config``: the case's run config (a stored member run is reused only when its config
    and seed match)."""
    members = check_ensemble(members)
    if members == 1:
        return None
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    sc = member_scenario(scenario, members)
    runs = int(scenario.run.runs)
    paths = [folder / f"m{i // runs + 1}_run{i % runs}.npz" for i in range(sc.run.runs)]
    confs = [dict(config, seed=int(sc.sea.seeds[i])) for i in range(sc.run.runs)]
    loaded: dict[int, dict] = {}
    todo = []
    for i, (path, conf) in enumerate(zip(paths, confs)):
        d = load_run(path) if path.exists() else None
        if d is not None and d.get("config") == conf:
            loaded[i] = d
        else:
            todo.append(i)
    if todo and log is not None and len(todo) < sc.run.runs:
        log(f"{scenario.name}: {sc.run.runs - len(todo)} ensemble runs resumed")
    return MemberPlan(sc, members, paths, confs, loaded, todo)
