"""The VALC106 campaign: the 11 cases of Table 4.1, Table 5.1 / 4.2 tables and the figures.

Each case (``models/estonia/cases/NN_*.toml``) is six 6 h runs on six fixed base seeds shared by every
case, so that the records of the same T0 scale linearly with Hs (VALC106 §5). For every run the
simulation (:func:`visor_mj.sim.simulate`) returns the maximum of every channel in each wave
encounter (:mod:`visor_mj.stats`); the runs are pooled for the exceedance probabilities per
encounter and the levels at P = 1e-3 and 1e-4 (Table 5.1).

Levels and bands
----------------
* The level at P is read off the **log-linear tail** fitted to the pooled per-encounter maxima
  (:func:`visor_mj.stats.tail_fit_loglinear`, exponential MLE on the points plotted at
  P <= 1e-2): the straight line of log P against load of VALC106 §4. The empirical level
  (interpolated between plotted points, 1e-3 only; 1e-4 needs > 10 000 encounters) and the tail
  Weibull level are written alongside it.
* The 90 % band is a stratified bootstrap of the pooled estimate (encounters resampled within each
  run, 200 replicas, seed 0): :func:`visor_mj.stats.level_band`. The run-to-run spread (min and
  max of the six 6 h levels) is in the per-case summary too.

Output folder layout (``--out DIR``)::

    DIR/cases/<case>/run<r>.npz        per-encounter maxima/minima of run r (resume unit)
    DIR/cases/<case>/windows_run<r>.nc time series around the largest F_Z peaks of run r
    DIR/cases/<case>/summary.json      levels, bands, encounter rate; written last (case done)
    DIR/table_5_1.csv / .md            Table 5.1 format, + opening moment, hinge and locks
    DIR/table_4_2.csv / .md            encounters per 24 h
    DIR/fig_5_4.png ... fig_5_8.png    exceedance curves per figure group of Table 4.1
    DIR/app1_<case>.png                time history of the highest peak with its load components
    DIR/app2_<case>.png                peak distributions (and level distributions when present)
    DIR/fig_5_9.png                    the speed and Hs trends

Every file is written to a temporary name in the same folder and moved into place with
``os.replace``, so an interrupted campaign never leaves a half-written file; a rerun resumes
from the finished runs and cases (matched on the case file's hash, hours per run and method).

Modules
-------
* :mod:`~visor_mj.campaign.cases`   -- the case files and ``--cases`` names (Table 4.1 rows)
* :mod:`~visor_mj.campaign.runner`  -- the run loop and workers; :func:`run_case`, :func:`run_campaign`
* :mod:`~visor_mj.campaign.plan`    -- what a case still needs (resume) and its summary row
* :mod:`~visor_mj.campaign.pool`    -- every simulation of a campaign on one pool of worker processes
* :mod:`~visor_mj.campaign.ensemble` -- the members of ``--ensemble K`` and their spread
* :mod:`~visor_mj.campaign.summary` -- the statistics of a case from its runs (pure)
* :mod:`~visor_mj.campaign.io`      -- the files: run records, windows, level distributions, JSON, tables
* :mod:`~visor_mj.campaign.plots`   -- the figures of VALC106 §5 and the appendices

This package re-exports their public names (and the few private ones that the command line and
the tests use), so ``from visor_mj import campaign; campaign.run_campaign(...)`` works as before.
"""
from __future__ import annotations

from ..fileio import atomic_write_bytes, atomic_write_text, check_writable
from ..provenance import versions
from .cases import CASES_DIR, FIGURE_OF_CASE, CaseSpec, case_specs, read_case, resolve_cases
from .io import (
    case_dir,
    jsonable,
    levels_config,
    load_case_levels,
    load_case_runs,
    load_case_windows,
    load_run,
    open_case_windows,
    save_levels,
    save_run,
    save_windows,
    table_5_1_rows,
    window_arrays,
    write_json,
    write_tables,
)
from .plots import highest_window, plot_distributions, plot_exceedance, plot_time_history, plot_trends, write_figures
from .runner import FORMAT_VERSION, run_campaign, run_case, simulate_runs
from .summary import (
    JSON_KEYS,
    LEVEL_CHANNELS,
    LEVEL_CHANNELS_ALL,
    N_BOOT,
    PROBS,
    campaign_document,
    channel_levels,
    level_histograms,
    pkey,
    split_unit,
    summarize_case,
)

#: the former private names, still used by the command line and the tests
_jsonable = jsonable
_save_windows = save_windows
_window_arrays = window_arrays

__all__ = [
    "CASES_DIR", "FIGURE_OF_CASE", "CaseSpec", "case_specs", "read_case", "resolve_cases",
    "case_dir", "jsonable", "levels_config", "load_case_levels", "load_case_runs", "load_case_windows", "load_run",
    "open_case_windows", "save_levels", "save_run", "save_windows", "table_5_1_rows", "window_arrays", "write_json",
    "write_tables",
    "highest_window", "plot_distributions", "plot_exceedance", "plot_time_history", "plot_trends", "write_figures",
    "FORMAT_VERSION", "run_campaign", "run_case", "simulate_runs",
    "JSON_KEYS", "LEVEL_CHANNELS", "LEVEL_CHANNELS_ALL", "N_BOOT", "PROBS", "campaign_document", "channel_levels",
    "level_histograms", "pkey", "split_unit", "summarize_case",
    "atomic_write_bytes", "atomic_write_text", "check_writable", "versions",
]
