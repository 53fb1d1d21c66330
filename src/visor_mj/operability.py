"""Operability of the visor in one sea state: a polar diagram over heading and speed, and the time to
the first lock failure at one condition.

In the style of the polar diagrams of IMO MSC.1/Circ.1228 (heading around, speed outwards), for
Hs and T0 given, every cell of a heading × speed grid is a cell of a sweep
(:mod:`visor_mj.sweep`): ``runs`` runs of ``hours`` each with ``visor.lock_failure = false`` (the
statistics of the shut visor, as the campaign). Two panels:

* the Atlantic-lock force at P = 1e-4 per encounter (log-linear tail fit) divided by its
  capacity (colour; 1 = the capacity);
* the probability per hour that any lock exceeds its capacity, ``1 − (1 − p)^n_h``, with ``p``
  read off the fitted exceedance curve of ``max_i(f_i / capacity_i)`` per encounter
  (:func:`visor_mj.sweep.summarize_cell`).

The model has heave and pitch only in long-crested seas, so port and starboard are alike: the
diagram is mirrored about the ship's centreline.

A third panel: ``failure_runs`` runs with ``visor.lock_failure = true`` at one condition (by
default the grid cell with the highest per-hour failure probability), each on its own seed (the
members of a one-run sweep, :func:`visor_mj.sweep.member_seeds`). The time to the first lock
failure is the time of the first lock event of the run; a run in which no lock fails is
**censored** at its length. The curve is the Kaplan-Meier estimate of the probability that a lock
has failed by time t (:func:`kaplan_meier`; with every censored run as long as the others, it is
the empirical CDF of the failure times up to that length).
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .errors import VisorInputError, require_positive
from .scenario import Scenario, default_scenario

if TYPE_CHECKING:
    from .sweep import Sweep

__all__ = ["kaplan_meier", "grid_sweep", "failure_sweep", "worst_condition", "failure_data", "operability",
           "plot_operability", "DEFAULT_HEADINGS", "DEFAULT_SPEEDS"]

DEFAULT_HEADINGS = (90.0, 105.0, 120.0, 135.0, 150.0, 165.0, 180.0)
DEFAULT_SPEEDS = (5.0, 10.0, 15.0, 20.0)


def kaplan_meier(times, observed) -> tuple[np.ndarray, np.ndarray]:
    """Kaplan-Meier estimate of the failure probability ``F(t) = 1 − S(t)`` from right-censored times.

    ``times``: the failure time of each run, or its censoring time (its length) where it did not
    fail; ``observed``: True where the run failed. A run censored at a failure time counts as at
    risk at that time (the usual convention). Returns ``(t, F)``: ``t[0] = 0, F[0] = 0``, then one
    step at each distinct observed failure time, ``F`` just after it:
    ``S(t) = Π_{t_j ≤ t} (1 − d_j / n_j)``, ``d_j`` failures at ``t_j``, ``n_j`` runs at risk."""
    t = np.asarray(times, float).ravel()
    d = np.asarray(observed, bool).ravel()
    if t.shape != d.shape:
        raise VisorInputError("times and observed must have the same length")
    if np.any(~np.isfinite(t)) or np.any(t < 0):
        raise VisorInputError("times must be finite and >= 0")
    steps = np.unique(t[d])
    s = 1.0
    out_t, out_f = [0.0], [0.0]
    for tj in steps:
        n_j = int(np.count_nonzero(t >= tj))
        d_j = int(np.count_nonzero((t == tj) & d))
        s *= 1.0 - d_j / n_j
        out_t.append(float(tj))
        out_f.append(1.0 - s)
    return np.array(out_t), np.array(out_f)


def _check_list(name, values, lo, hi, unit):
    vals = [float(v) for v in values]
    if not vals:
        raise VisorInputError(f"{name}: give at least one value")
    for v in vals:
        if not (math.isfinite(v) and lo <= v <= hi):
            raise VisorInputError(f"{name}: {v:g} {unit} is outside [{lo:g}, {hi:g}]")
    if len(set(vals)) != len(vals):
        raise VisorInputError(f"{name}: a value is given twice")
    return sorted(vals)


def _fixed(hs, t0, hours, runs, lock_failure):
    require_positive("--hs", hs)
    require_positive("--t0", t0)
    require_positive("--hours-per-run", hours)
    if isinstance(runs, bool) or not isinstance(runs, int) or runs < 1:
        raise VisorInputError(f"--runs must be an integer >= 1, got {runs!r}")
    return {"sea.hs": float(hs), "sea.t0": float(t0), "run.hours": float(hours), "run.runs": int(runs),
            "visor.lock_failure": bool(lock_failure)}


def grid_sweep(hs: float, t0: float, headings: Sequence[float] = DEFAULT_HEADINGS,
               speeds: Sequence[float] = DEFAULT_SPEEDS, hours: float = 1.0, runs: int = 6, ensemble: int = 1,
               base: Scenario | None = None) -> Sweep:
    """The heading × speed sweep of the polar diagram (locks never fail: the shut visor's statistics)."""
    headings = _check_list("--headings", headings, 0.0, 180.0, "deg")
    speeds = _check_list("--speeds", speeds, 0.0, 60.0, "kn")
    from .sweep import make_sweep  # the sweep machinery (dask) is imported when a grid is made

    base = default_scenario() if base is None else base
    return make_sweep(base, {"ship.heading_deg": headings, "ship.speed_kn": speeds}, ensemble,
                      _fixed(hs, t0, hours, runs, False), name="operability", where="operability")


def failure_sweep(hs: float, t0: float, heading: float, speed: float, hours: float, n: int,
                  base: Scenario | None = None) -> Sweep:
    """``n`` one-run members with ``visor.lock_failure = true`` at one heading and speed."""
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise VisorInputError(f"--failure-runs must be an integer >= 0, got {n!r}")
    from .sweep import make_sweep

    base = default_scenario() if base is None else base
    fixed = _fixed(hs, t0, hours, 1, True)
    fixed.update({"ship.heading_deg": float(heading), "ship.speed_kn": float(speed)})
    return make_sweep(base, {}, n, fixed, name="operability-failures", where="operability failure runs")


def worst_condition(grid) -> tuple[float, float]:
    """(heading, speed) of the grid cell with the highest per-hour probability that a lock fails
    (ties: the highest Atlantic-lock utilisation at 1e-4)."""
    p = np.nan_to_num(np.asarray(grid["any_lock_failure_per_hour"].values, float), nan=-1.0)
    u = np.nan_to_num(np.asarray(grid["atlantic_lock_utilisation"].values, float), nan=-1.0)
    order = np.lexsort((u.ravel(), p.ravel()))
    i, j = np.unravel_index(order[-1], p.shape)
    return float(grid["ship_heading_deg"].values[i]), float(grid["ship_speed_kn"].values[j])


def failure_data(fds) -> dict:
    """Failure times (censored at the run length) and the Kaplan-Meier curve from a failure sweep's Dataset."""
    tf = np.asarray(fds["first_lock_failure_s"].isel(run=0).values, float)
    length = np.asarray(fds["run_length_s"].isel(run=0).values, float)
    obs = np.isfinite(tf)
    t = np.where(obs, tf, length)
    km_t, km_f = kaplan_meier(t, obs)
    return {"time_s": t, "observed": obs, "length_s": length, "seed": np.asarray(fds["seed"].isel(run=0).values),
            "km_time_s": km_t, "km_failure_probability": km_f}


def _summary_vars(ds):
    ut = ds["lock_utilisation"].sel(probability=1e-4, lock="atlantic").median("member")
    ph = ds["any_lock_exceedance_per_hour"].median("member")
    return ut, ph


def operability(hs: float, t0: float, out, *, headings=DEFAULT_HEADINGS, speeds=DEFAULT_SPEEDS,
                hours: float = 1.0, runs: int = 6, ensemble: int = 1, failure_runs: int = 20,
                failure_hours: float | None = None, failure_heading: float | None = None,
                failure_speed: float | None = None, base: Scenario | None = None, workers: int = 1,
                scheduler: str | None = None, client=None, progress: bool = True, figure: bool = True):
    """Run the grid (and the failure runs), write ``out/operability.nc`` and ``out/operability.png``.

    Returns ``(dataset, paths)``. Every input is checked, and both sweeps are built and validated,
    before any cell runs."""
    import xarray as xr

    from .attributes import sweep_attrs_of
    from .fileio import write_netcdf
    from .sweep import Engine, run_sweep

    grid = grid_sweep(hs, t0, headings, speeds, hours, runs, ensemble, base)
    if isinstance(failure_runs, bool) or not isinstance(failure_runs, int) or failure_runs < 0:
        raise VisorInputError(f"--failure-runs must be an integer >= 0, got {failure_runs!r}")
    fh = hours if failure_hours is None else require_positive("--failure-hours", failure_hours)
    if (failure_heading is None) != (failure_speed is None):
        raise VisorInputError("--failure-heading and --failure-speed go together (or leave both out: the worst cell)")
    fsweep = None
    if failure_runs and failure_heading is not None:
        _check_list("--failure-heading", [failure_heading], 0.0, 180.0, "deg")
        _check_list("--failure-speed", [failure_speed], 0.0, 60.0, "kn")
        fsweep = failure_sweep(hs, t0, failure_heading, failure_speed, fh, failure_runs, base)
    elif failure_runs:     # validate one condition of the grid now; the worst is chosen after the grid
        failure_sweep(hs, t0, grid.axes[0].values[0], grid.axes[1].values[0], fh, failure_runs, base)
    out = Path(out)
    with Engine(workers, scheduler, client) as eng:
        g = run_sweep(grid, out, engine=eng, progress=progress, filename=None)
        ds = g.dataset
        ut, ph = _summary_vars(ds)
        ds["atlantic_lock_utilisation"] = ut
        ds["any_lock_failure_per_hour"] = ph
        for v in ("atlantic_lock_utilisation", "any_lock_failure_per_hour"):
            ds[v].attrs = sweep_attrs_of(v)
        ds.attrs["title"] = f"visor-mj operability, Hs {hs:g} m, T0 {t0:g} s"
        ds.attrs.update({"hs_m": float(hs), "t0_s": float(t0), "hours_per_run": float(hours), "runs": int(runs)})
        fail = None
        if failure_runs:
            if fsweep is None:
                failure_heading, failure_speed = worst_condition(ds)
                fsweep = failure_sweep(hs, t0, failure_heading, failure_speed, fh, failure_runs, base)
            f = run_sweep(fsweep, out, engine=eng, progress=progress, filename=None)
            fail = failure_data(f.dataset)
            fail.update(heading_deg=float(failure_heading), speed_kn=float(failure_speed), hours=float(fh))
            fv = xr.Dataset({
                "failure_time_s": ("failure_run", fail["time_s"]),
                "failure_observed": ("failure_run", fail["observed"].astype(np.int8)),
                "failure_seed": ("failure_run", fail["seed"].astype(np.int64)),
                "km_time_s": ("km_step", fail["km_time_s"]),
                "km_failure_probability": ("km_step", fail["km_failure_probability"]),
            }, coords={"failure_run": ("failure_run", np.arange(failure_runs))})
            for name in list(fv.data_vars) + ["failure_run"]:
                fv[name].attrs = sweep_attrs_of(name)
            ds = xr.merge([ds, fv], combine_attrs="override")
            ds.attrs.update({"failure_heading_deg": fail["heading_deg"], "failure_speed_kn": fail["speed_kn"],
                             "failure_hours_per_run": fail["hours"], "failure_runs": int(failure_runs),
                             "failure_censoring": "runs without a lock failure are censored at their length; "
                                                  "km_failure_probability is the Kaplan-Meier estimate"})
        paths = [out / "operability.nc"]
        write_netcdf(ds, paths[0])
        if figure:
            paths.append(out / "operability.png")
            plot_operability(ds, fail, paths[1])
    return ds, paths


# --------------------------------------------------------------------------------------------
# Figure
# --------------------------------------------------------------------------------------------
def _edges(c, lo=None, hi=None, pad=None):
    c = np.asarray(c, float)
    if c.size == 1:
        e = np.array([c[0] - pad, c[0] + pad])
    else:
        mid = 0.5 * (c[1:] + c[:-1])
        e = np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])
    if lo is not None:
        e = np.maximum(e, lo)
    if hi is not None:
        e = np.minimum(e, hi)
    return e


def _polar(ax, heads, speeds, values, norm, cmap, title, fmt, label):
    """Pcolormesh of ``values[heading, speed]`` at angle 180° − heading, mirrored to port."""
    import matplotlib

    th_e = np.radians(_edges(180.0 - np.asarray(heads)[::-1], lo=0.0, hi=180.0, pad=7.5))
    r_e = _edges(speeds, lo=0.0, pad=2.5)
    C = np.asarray(values, float)[::-1].T          # (speed, theta ascending)
    m = None
    for sgn in (1.0, -1.0):
        th = sgn * th_e
        m = ax.pcolormesh(th if sgn > 0 else th[::-1], r_e, C if sgn > 0 else C[:, ::-1], norm=norm, cmap=cmap,
                          shading="flat")
    ax.set_theta_zero_location("N")
    ax.set_theta_direction(-1)
    ax.set_thetagrids([0, 45, 90, 135, 180, 225, 270, 315],
                      ["180° head", "135°", "90° beam", "45°", "0° following", "45°", "90°", "135°"])
    ax.set_rlim(0, r_e[-1])
    ax.set_rticks(list(speeds))
    ax.set_yticklabels([f"{v:g} kn" for v in speeds], fontsize=7)
    ax.set_rlabel_position(180)
    ax.set_title(title, fontsize=10, pad=22)
    if C.size <= 60:
        cmap_ = matplotlib.colormaps[cmap]
        for i, h in enumerate(heads):
            for j, v in enumerate(speeds):
                val = float(np.asarray(values)[i, j])
                r, g, b, _ = cmap_(norm(val)) if np.isfinite(val) else (1, 1, 1, 1)
                ink = "white" if 0.299 * r + 0.587 * g + 0.114 * b < 0.45 else "black"
                ax.text(math.radians(180.0 - h), v, fmt(val), ha="center", va="center", fontsize=7, color=ink)
    cb = ax.figure.colorbar(m, ax=ax, pad=0.16, shrink=0.8)
    cb.set_label(label)
    return m


def plot_operability(ds, fail, path) -> Path:
    """The polar panels (and the failure-time panel when ``fail`` is given), written atomically."""
    from matplotlib import colors
    from matplotlib.figure import Figure

    from .fileio import atomic_savefig, tight_layout

    heads = ds["ship_heading_deg"].values
    speeds = ds["ship_speed_kn"].values
    ut = ds["atlantic_lock_utilisation"].values
    ph = ds["any_lock_failure_per_hour"].values
    n = 3 if fail is not None else 2
    fig = Figure(figsize=(5.4 * n, 5.2))              # no pyplot: no GUI backend, nothing to close
    ax1 = fig.add_subplot(1, n, 1, projection="polar")
    vmax = max(2.0, float(np.nanmax(ut)) if np.isfinite(ut).any() else 2.0)
    _polar(ax1, heads, speeds, ut, colors.TwoSlopeNorm(vmin=0.0, vcenter=1.0, vmax=vmax), "RdYlGn_r",
           "Atlantic lock at P = 1e-4 per encounter / capacity", lambda v: f"{v:.2f}", "force / capacity")
    ax2 = fig.add_subplot(1, n, 2, projection="polar")
    floor = 1e-8
    _polar(ax2, heads, speeds, np.clip(np.nan_to_num(ph, nan=floor), floor, 1.0),
           colors.LogNorm(vmin=floor, vmax=1.0), "magma_r", "P(any lock exceeds its capacity) per hour",
           lambda v: f"{v:.0e}" if v > floor else f"<{floor:.0e}", f"probability per hour (floor {floor:.0e})")
    hs, t0 = ds.attrs.get("hs_m"), ds.attrs.get("t0_s")
    fig.suptitle(f"Visor operability, Hs {hs:g} m, T0 {t0:g} s, {ds.attrs.get('runs')} x "
                 f"{ds.attrs.get('hours_per_run'):g} h per cell, speed (kn) outwards; mirrored to port "
                 "(heave-pitch model)", fontsize=10)
    if fail is not None:
        ax3 = fig.add_subplot(1, n, 3)
        t_h = fail["km_time_s"] / 3600.0
        T = fail["hours"]
        ax3.step(np.append(t_h, T), np.append(fail["km_failure_probability"], fail["km_failure_probability"][-1]),
                 where="post", color="C3", label="Kaplan-Meier")
        cens = ~fail["observed"]
        if cens.any():
            ct = fail["time_s"][cens] / 3600.0
            fk = np.interp(ct, t_h, fail["km_failure_probability"], right=fail["km_failure_probability"][-1])
            ax3.plot(ct, fk, "k+", ms=10, label=f"censored ({int(cens.sum())} runs without a failure)")
        ax3.set_xlim(0, T * 1.02)
        ax3.set_ylim(0, 1)
        ax3.set_xlabel("time since the start of the run, h")
        ax3.set_ylabel("probability that a lock has failed")
        ax3.set_title(f"time to the first lock failure, {len(fail['time_s'])} runs at "
                      f"{fail['heading_deg']:g}°, {fail['speed_kn']:g} kn", fontsize=10)
        ax3.grid(alpha=0.3)
        ax3.legend(loc="upper left", fontsize=8)
    tight_layout(fig)
    atomic_savefig(fig, path, dpi=110)
    return Path(path)
