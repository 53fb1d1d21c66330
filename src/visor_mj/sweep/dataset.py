"""The Dataset of a sweep: one dimension per axis plus ``member``, from the cell records alone.

This module owns :func:`assemble` (so that the in-process, Dask and resumed runs give identical
files), :func:`ensemble_spread` (the 5-95 % spread over the members) and the atomic NetCDF and
Zarr writers.
"""
from __future__ import annotations

import json
import math
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..errors import VisorInputError
from ..scenario import LOCK_NAMES
from .cells import LEVEL_CHANNELS, PROBS
from .spec import Sweep

__all__ = ["SPREAD_QUANTILES", "ensemble_spread", "assemble"]

#: The ensemble spread: these quantiles over the members.
SPREAD_QUANTILES = (0.05, 0.95)


# --------------------------------------------------------------------------------------------
# The Dataset
# --------------------------------------------------------------------------------------------
def ensemble_spread(levels, q: Sequence[float] = SPREAD_QUANTILES, axis: int = -1) -> np.ndarray:
    """The spread of levels over the members: the ``q`` quantiles (default 5 and 95 %) along
    ``axis`` (NaNs ignored; numpy's linear interpolation between order statistics). The quantile
    axis comes first, like :func:`numpy.quantile`."""
    x = np.asarray(levels, float)
    q = np.asarray(q, float)
    if np.any(q < 0) or np.any(q > 1):
        raise VisorInputError(f"quantiles must be in [0, 1], got {q}")
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)       # an all-NaN slice gives NaN
        return np.nanquantile(x, q, axis=axis)


def _nan(v):
    return math.nan if v is None else float(v)


def assemble(sweep: Sweep, records: dict):
    """The sweep Dataset from the cell records ``{key: record}`` (every cell of ``sweep``)."""
    import xarray as xr

    from .. import __version__
    from ..attributes import CONVENTIONS, scenario_key_attrs, sweep_attrs_of

    cells = sweep.cells()
    shape = sweep.shape
    dims = tuple(a.name for a in sweep.axes) + ("member",)
    recs = [records[c.key] for c in cells]
    npr = len(PROBS)
    nl = len(LOCK_NAMES)
    chans = [c for c in LEVEL_CHANNELS if any(c in r["levels"] for r in recs)]
    lv = {c: np.full(shape + (npr,), np.nan) for c in chans}
    enc = np.zeros(shape, np.int64)
    sim_s = np.full(shape, np.nan)
    e24 = np.full(shape, np.nan)
    plock = np.full(shape + (nl,), np.nan)
    plock_e = np.full(shape + (nl,), np.nan)
    pany = np.full(shape, np.nan)
    pany_e = np.full(shape, np.nan)
    nfail = np.zeros(shape, np.int64)
    caps = np.full(shape[:-1] + (nl,), np.nan)
    nrun = max(len(r["runs"]) for r in recs)
    seed = np.full(shape + (nrun,), -1, np.int64)
    rlen = np.full(shape + (nrun,), np.nan)
    tfail = np.full(shape + (nrun,), np.nan)
    scen = np.empty(shape, object)
    keys = np.empty(shape, object)
    for c, r in zip(cells, recs):
        i = c.index + (c.member,)
        for ch in chans:
            if ch in r["levels"]:
                lv[ch][i] = [_nan(v) for v in r["levels"][ch]]
        enc[i] = r["encounters"]
        sim_s[i] = r["simulated_s"]
        e24[i] = _nan(r["encounters_per_24h"])
        for j, name in enumerate(LOCK_NAMES):
            caps[c.index + (j,)] = r["lock_capacity_kN"][name]
            if name in r["locks"]:
                plock[i + (j,)] = _nan(r["locks"][name]["p_hour"])
                plock_e[i + (j,)] = _nan(r["locks"][name]["p_hour_empirical"])
        if r["any_lock"] is not None:
            pany[i] = _nan(r["any_lock"]["p_hour"])
            pany_e[i] = _nan(r["any_lock"]["p_hour_empirical"])
        nfail[i] = r["runs_with_lock_failure"]
        for k, run in enumerate(r["runs"]):
            seed[i + (k,)] = -1 if run["seed"] is None else run["seed"]
            rlen[i + (k,)] = run["simulated_s"]
            tfail[i + (k,)] = _nan(run["first_lock_failure_s"])
        scen[i] = json.dumps(c.scenario, sort_keys=True)      # this sweep's (its name), same physics as the file
        keys[i] = c.key
    data = {ch: (dims + ("probability",), lv[ch]) for ch in chans}
    ratio = None
    locks_present = [j for j, n in enumerate(LOCK_NAMES) if f"lock_{n}_kN" in chans]
    if locks_present:
        ratio = np.full(shape + (npr, nl), np.nan)
        for j in locks_present:
            ratio[..., j] = lv[f"lock_{LOCK_NAMES[j]}_kN"] / caps[..., None, None, j]
        data["lock_utilisation"] = (dims + ("probability", "lock"), ratio)
    data.update({
        "encounters": (dims, enc), "simulated_s": (dims, sim_s), "encounters_per_24h": (dims, e24),
        "lock_capacity_kN": (dims[:-1] + ("lock",), caps),
        "lock_exceedance_per_hour": (dims + ("lock",), plock),
        "lock_exceedance_per_hour_empirical": (dims + ("lock",), plock_e),
        "any_lock_exceedance_per_hour": (dims, pany),
        "any_lock_exceedance_per_hour_empirical": (dims, pany_e),
        "runs_with_lock_failure": (dims, nfail),
        "seed": (dims + ("run",), seed), "run_length_s": (dims + ("run",), rlen),
        "first_lock_failure_s": (dims + ("run",), tfail),
        "scenario": (dims, scen.astype(str)), "cell_key": (dims, keys.astype(str)),
    })
    if sweep.ensemble >= 2:
        for ch in chans:
            sp = np.moveaxis(ensemble_spread(lv[ch], axis=len(shape) - 1), 0, -1)   # (axes..., prob, quantile)
            data[f"{ch}_spread"] = (dims[:-1] + ("probability", "quantile"), sp)
    coords = {a.name: (a.name, np.asarray(a.coord())) for a in sweep.axes}
    coords.update({"member": ("member", np.arange(sweep.ensemble)), "probability": ("probability", np.array(PROBS)),
                   "lock": ("lock", np.array(LOCK_NAMES)), "run": ("run", np.arange(nrun))})
    if sweep.ensemble >= 2:
        coords["quantile"] = ("quantile", np.array(SPREAD_QUANTILES))
    ds = xr.Dataset(data, coords=coords)
    for name in list(ds.data_vars) + list(ds.coords):
        if name in coords and name not in ("member", "probability", "lock", "run", "quantile"):
            ds[name].attrs.update(scenario_key_attrs(next(a.key for a in sweep.axes if a.name == name)))
        else:
            ds[name].attrs.update(sweep_attrs_of(name))
    vers = sorted({r.get("versions", {}).get("visor_mj", "?") for r in recs})
    ds.attrs.update({
        "Conventions": CONVENTIONS,
        "title": f"visor-mj sweep {sweep.name}",
        "sweep": json.dumps(sweep.spec(), sort_keys=True),
        "ensemble": int(sweep.ensemble),
        "seed_rule": "member 0: the base seeds sea.seeds[r]; member m >= 1: "
                     "numpy.random.SeedSequence(entropy=sea.seeds[r], spawn_key=(m,)).generate_state(1, uint32)[0]",
        "level_estimator": "log-linear tail fit (visor_mj.stats.tail_fit_loglinear, MLE, points at P <= 1e-2) "
                           "of the pooled per-encounter maxima of the cell's runs (as VALC106 Table 5.1)",
        "exceedance_per_hour": "1 - (1 - p)**n, n encounters per hour; p per encounter from the fitted "
                               "exceedance curve (lock_exceedance_per_hour) or the empirical fraction (_empirical)",
        "visor_mj_cells": ", ".join(vers),
        "visor_mj": __version__,
    })
    return ds


# --------------------------------------------------------------------------------------------
# Running a sweep
# --------------------------------------------------------------------------------------------
def _write_zarr(ds, path: Path) -> None:
    """A Zarr store (a folder), written beside its place and moved in (the old one removed after)."""
    import shutil
    import tempfile
    import warnings

    from ..fileio import new_file_mode

    tmp = Path(tempfile.mkdtemp(prefix=f".{path.stem}.", suffix=".zarr", dir=path.parent))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")          # zarr v3 string-dtype notices
            ds.to_zarr(tmp, mode="w", consolidated=True, zarr_format=2)
        os.chmod(tmp, new_file_mode() | ((new_file_mode() & 0o444) >> 2))     # folders: r -> x
        old = None
        if path.exists():
            old = path.with_name(f".{path.name}.old")
            shutil.rmtree(old, ignore_errors=True)
            os.replace(path, old)
        os.replace(tmp, path)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


