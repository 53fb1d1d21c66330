"""Parameter sweeps: a grid of scenarios × an ensemble of seed sets, run on Dask, one Dataset out.

Sweep file (TOML)::

    name = "hs-speed"            # optional; default: the file's name without .toml
    base = "default"             # the base scenario: "default" (VALC106 base case) or a scenario
                                 # TOML file, relative to this file
    ensemble = 2                 # K independent seed sets ("members"), default 1

    [set]                        # optional: fixed changes to the base, "section.key" = value
    "run.hours" = 1.0
    "run.runs" = 2
    "visor.lock_failure" = false

    [axes]                       # one dimension per key, in this order; each a non-empty list
    "sea.hs" = [3.0, 4.0, 5.5]
    "ship.speed_kn" = [10.0, 15.0]

Keys are any scenario key written ``section.key`` (quoted, or as TOML dotted keys / sub-tables),
and ``visor.lock_capacity_kN.<lock>`` for one lock of a per-lock table. Every cell's scenario is
built and checked by the scenario validator (:func:`visor_mj.scenario.parse_scenario`) before
any cell runs: an unknown key, an empty axis, a repeated value or a value the scenario refuses is
a one-line :class:`visor_mj.errors.VisorInputError`.

Members and seeds
-----------------
A cell is one point of the grid and one member ``m`` (0 ≤ m < K). Run ``r`` of member ``m`` uses
the wave seed

* ``m = 0``: ``s_r``, the base seed of run ``r`` (``sea.seeds[r]`` of the cell's scenario), so
  member 0 is the scenario itself and reproduces ``visor-mj run``;
* ``m ≥ 1``: ``numpy.random.SeedSequence(entropy=s_r, spawn_key=(m,)).generate_state(1,
  numpy.uint32)[0]`` (:func:`member_seeds`): a hash-free, platform-independent function of
  ``(s_r, m)``, so the same sweep gives the same seeds, and the same bytes, everywhere.

Every point of the grid shares the seeds of a member, so records of the same T0 scale linearly
with Hs across the grid (VALC106 §5), and the members are independent samples of the levels.

What a cell gives
-----------------
From the pooled per-encounter maxima of the cell's runs (:func:`summarize_cell`):

* the levels of F_Z, the opening moment, the hinge force (vertical, as Table 5.1), each lock and
  the seat at P = 1e-3 and 1e-4 per encounter, by the estimator of the campaign's Table 5.1: the
  log-linear tail fit :func:`visor_mj.stats.tail_fit_loglinear` (MLE, points at P ≤ 1e-2); a
  channel that the runs did not record (``output.channels``) is left out;
* the encounters per 24 h;
* per lock, the probability per hour that it exceeds its capacity, ``P_hour = 1 − (1 −
  p)^n_h`` with ``n_h`` the encounters per hour and ``p`` the probability per encounter read off
  the **fitted exceedance curve** (the log-linear tail above its threshold, the empirical
  fraction below it, where the sample resolves it); the purely empirical version (``p`` = the
  fraction of the simulated encounters that exceed the capacity) is written beside it. "Any
  lock" is the same for ``max_i(f_i / capacity_i)`` against 1.

Output folder (``run_sweep(..., out)``)::

    out/cells/<key>.json   one cell's results, written atomically as the cell finishes; a rerun
                           skips the cells whose file is there (key: a hash of the cell's scenario)
    out/sweep.nc           the Dataset (NetCDF4, fileio.write_netcdf), assembled from the cell files
    out/sweep.zarr         the same as Zarr, with ``zarr=True``

The Dataset is assembled from the cell files alone, so the in-process, Dask and resumed runs
give identical files (a test checks it bit for bit).

Modules
-------
- :mod:`~visor_mj.sweep.spec`: sweep files, axes, cells and the members' seeds;
- :mod:`~visor_mj.sweep.cells`: one cell simulated and summarised, and its file;
- :mod:`~visor_mj.sweep.dataset`: the Dataset and the ensemble spread;
- :mod:`~visor_mj.sweep.engine`: in this process or on Dask, and :func:`run_sweep`.
"""
from __future__ import annotations

from ..parallel import default_workers
from .cells import (
                    CELL_FORMAT,
                    LEVEL_CHANNELS,
                    PROBS,
                    exceedance_per_hour,
                    exceedance_probability,
                    read_cell,
                    run_cell,
                    summarize_cell,
                    write_cell,
)
from .dataset import SPREAD_QUANTILES, _write_zarr, assemble, ensemble_spread
from .engine import (
                    MALLOC_TRIM_KEY,
                    Engine,
                    SweepResult,
                    _local_cluster,
                    _malloc_trim_env,
                    check_workers,
                    connect,
                    run_sweep,
)
from .spec import PATH_KEYS, SECTIONS, Axis, Cell, Sweep, cell_key, load_sweep, make_sweep, member_seeds, parse_sweep

__all__ = ["Axis", "Sweep", "Cell", "load_sweep", "parse_sweep", "make_sweep", "member_seeds", "run_cell",
           "summarize_cell", "run_sweep", "assemble", "ensemble_spread", "exceedance_per_hour",
           "exceedance_probability", "LEVEL_CHANNELS", "PROBS", "CELL_FORMAT", "SPREAD_QUANTILES",
           "default_workers", "Engine", "SweepResult", "read_cell", "write_cell", "cell_key", "connect",
           "check_workers", "MALLOC_TRIM_KEY", "PATH_KEYS", "SECTIONS", "_local_cluster", "_malloc_trim_env",
           "_write_zarr"]
