"""Statistics of a case from its runs: levels at P = 1e-3 and 1e-4, bands, encounter rate.

This module owns the pure summaries of the campaign (numbers in, a JSON-ready dict out; no files):
:func:`summarize_case` pools the per-encounter maxima of a case's runs and reads the levels off the
log-linear tail (:func:`visor_mj.stats.tail_fit_loglinear`) with their 90 % bootstrap bands, the
empirical and Weibull levels and the run-to-run levels, and lists the largest F_Z encounters.
It also owns the names of the levels (:data:`PROBS`, :func:`pkey`, :func:`split_unit`) that the
tables of :mod:`visor_mj.campaign.io` are written with.
"""
from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

import numpy as np

from .. import stats
from ..errors import VisorInputError
from .cases import CaseSpec

__all__ = ["PROBS", "LEVEL_CHANNELS", "LEVEL_CHANNELS_ALL", "N_BOOT", "JSON_KEYS", "split_unit", "pkey",
           "summarize_case", "level_histograms", "campaign_document"]

#: Exceedance probabilities of VALC106 Table 5.1.
PROBS = (1e-3, 1e-4)
#: Channels with levels in the Table 5.1-format table (lock channels are added as found).
LEVEL_CHANNELS = ("fz_kN", "opening_moment_kNm", "hinge_fz_kN")
#: Channels tabulated after the locks, and in table_5_1.csv after every earlier column (so that the
#: columns of the tables before the seat channel existed keep their places): the seat (issue 18).
TRAILING_CHANNELS = ("seat_kN",)
#: Channels whose level distribution (all samples, VALC106 §4) is kept for the App. 2 figures.
LEVEL_CHANNELS_ALL = ("fz_kN", "opening_moment_kNm", "eta_m")
#: Bootstrap replicas of the 90 % bands.
N_BOOT = 200
#: The keys of each case's row in the campaign JSON (besides its name and counts).
JSON_KEYS = ("heading_deg", "speed_kn", "hs_m", "t0_s", "bow_wave_m", "fz_p1e-3_kN",
             "fz_p1e-4_kN", "fz_p1e-3_band_kN", "fz_p1e-4_band_kN", "encounters_per_24h",
             "opening_moment_p1e-4_kNm", "hinge_fz_p1e-4_kN", "locks_p1e-4_kN")


def split_unit(channel: str) -> tuple[str, str]:
    """``"opening_moment_kNm"`` -> ``("opening_moment", "kNm")``."""
    base, _, unit = channel.rpartition("_")
    return (base, unit) if base else (channel, "")


def _level_channels(peak_channels: Iterable[str]) -> list[str]:
    chans = [c for c in LEVEL_CHANNELS if c in peak_channels]
    chans += sorted(c for c in peak_channels if c.startswith("lock_") and c.endswith("_kN"))
    chans += [c for c in TRAILING_CHANNELS if c in peak_channels]
    return chans


def pkey(p: float) -> str:
    """The key of the level at probability ``p``: 1e-3 -> ``"p1e-3"``."""
    return f"p{p:.0e}".replace("e-0", "e-")


def channel_levels(runs: list[np.ndarray], n_boot: int = N_BOOT, seed: int = 0, band=None) -> dict:
    """Levels of one channel at :data:`PROBS` from its runs' per-encounter maxima (one array a run).

    ``{"p1e-3": level, "p1e-3_band": [lo, hi], "p1e-3_empirical", "p1e-3_weibull", "p1e-3_runs",
    ..., "tail_u", "tail_p_u", "tail_sigma", "tail_points", "max"}``: the log-linear tail level of
    the pooled runs with its 90 % bootstrap band, the empirical and Weibull levels (None where not
    defined) and the level of each run alone. ``band``: that bootstrap band, already computed
    (:func:`visor_mj.stats.level_bands` of several channels at once), else None.
    """
    pooled = np.concatenate(runs)
    fit = stats.tail_fit_loglinear(pooled)
    lv = np.atleast_1d(fit.level_at(np.array(PROBS)))
    if band is None:
        band = stats.level_band(runs, np.array(PROBS), n_boot=n_boot, seed=seed)
    band = np.atleast_2d(band)
    emp = np.atleast_1d(stats.empirical_level(pooled, np.array(PROBS)))
    try:
        wb = np.atleast_1d(stats.weibull_fit(pooled).level_at(np.array(PROBS)))
    except Exception:                                           # pragma: no cover
        wb = np.full(len(PROBS), np.nan)
    try:
        rl = stats.run_levels(runs, np.array(PROBS))
    except VisorInputError:
        rl = np.full((len(runs), len(PROBS)), np.nan)
    d = {"tail_u": fit.u, "tail_p_u": fit.p_u, "tail_sigma": fit.sigma, "tail_points": fit.k,
         "max": float(pooled.max())}
    for j, p in enumerate(PROBS):
        k = pkey(p)
        d[k] = float(lv[j])
        d[k + "_band"] = [float(band[j, 0]), float(band[j, 1])]
        d[k + "_empirical"] = _f(emp[j])
        d[k + "_weibull"] = _f(wb[j])
        d[k + "_runs"] = [_f(v) for v in rl[:, j]]
    return d


def summarize_case(spec: CaseSpec | dict, peaks_runs: list[dict], durations_s: list[float],
                   n_boot: int = N_BOOT, seed: int = 0, volume_fn: Callable | None = None) -> dict:
    """Levels, bands and encounter rate of one case from its runs' per-encounter maxima.

    Returns the JSON row of the issue (``fz_p1e-3_kN`` ...) plus ``channels`` (every level
    channel: level, band, empirical and Weibull levels, per-run levels), ``top_events`` (the ten
    largest F_Z encounters with relative motion, draught and submerged volume) and counts.
    """
    meta = spec if isinstance(spec, dict) else {
        "case": spec.name, "heading_deg": spec.heading_deg, "speed_kn": spec.speed_kn,
        "hs_m": spec.hs_m, "t0_s": spec.t0_s, "bow_wave_m": spec.bow_wave_m,
        "trim_correction_m": spec.trim_correction_m, "figure": spec.figure}
    n_enc = [int(np.asarray(r["fz_kN"]).size) for r in peaks_runs]
    total_s = float(np.sum(durations_s))
    row: dict[str, Any] = dict(meta)
    row["runs"] = len(peaks_runs)
    row["hours_per_run"] = float(np.mean(durations_s)) / 3600.0 if durations_s else 0.0
    row["encounters"] = int(np.sum(n_enc))
    row["encounters_per_run"] = n_enc
    row["encounters_per_24h"] = stats.encounters_per_24h(int(np.sum(n_enc)), total_s)
    chans = _level_channels(peaks_runs[0].keys())
    runs = {c: [np.asarray(r[c], dtype=float) for r in peaks_runs] for c in chans}
    # the bands of all the channels together: one draw of the bootstrap's resamples for them all
    bands = stats.level_bands(list(runs.values()), np.array(PROBS), n_boot=n_boot, seed=seed)
    per = {c: channel_levels(runs[c], n_boot=n_boot, seed=seed, band=b) for c, b in zip(chans, bands)}
    row["channels"] = per
    f = per["fz_kN"]
    row["fz_p1e-3_kN"] = f["p1e-3"]
    row["fz_p1e-4_kN"] = f["p1e-4"]
    row["fz_p1e-3_band_kN"] = f["p1e-3_band"]
    row["fz_p1e-4_band_kN"] = f["p1e-4_band"]
    row["opening_moment_p1e-4_kNm"] = per.get("opening_moment_kNm", {}).get("p1e-4")
    row["hinge_fz_p1e-4_kN"] = per.get("hinge_fz_kN", {}).get("p1e-4")
    row["locks_p1e-4_kN"] = {split_unit(c)[0][len("lock_"):]: per[c]["p1e-4"]
                             for c in chans if c.startswith("lock_")}
    row["top_events"] = _top_events(peaks_runs, volume_fn)
    return row


def _f(v) -> float | None:
    v = float(v)
    return v if np.isfinite(v) else None


def _top_events(peaks_runs, volume_fn, n=10) -> list[dict]:
    rows = []
    for r, pk in enumerate(peaks_runs):
        fz = np.asarray(pk["fz_kN"])
        for i in np.argsort(fz)[::-1][:n]:
            e = {"run": r, "encounter": int(i), "fz_kN": float(fz[i])}
            for c in ("rel_motion_m", "draught_m", "opening_moment_kNm", "hinge_fz_kN"):
                if c in pk:
                    e[c] = float(np.asarray(pk[c])[i])
            if "peak_time_s" in pk:
                e["time_s"] = float(np.asarray(pk["peak_time_s"])[i])
            rows.append(e)
    rows.sort(key=lambda e: -e["fz_kN"])
    rows = rows[:n]
    if volume_fn is not None and rows and "draught_m" in rows[0]:
        vol = np.atleast_1d(volume_fn(np.array([e["draught_m"] for e in rows])))
        for e, v in zip(rows, vol):
            e["volume_m3"] = float(v)
    return rows


def level_histograms(series, channels=LEVEL_CHANNELS_ALL, bins: int = 120) -> dict:
    """``{channel: (edges, counts)}``: the level distribution of every sample ("one value taken at
    each time step", VALC106 §4) of the ``channels`` found in ``series`` (a Dataset or a mapping of
    arrays), NaN samples left out."""
    out = {}
    for c in channels:
        if c in series:
            x = np.asarray(series[c].values, dtype=float)
            x = x[np.isfinite(x)]
            e, _, _ = stats.level_distribution(x, bins)
            out[c] = (e, np.histogram(x, e)[0])
    return out


def campaign_document(rows: list[dict], n_boot: int, wall_s: float, versions: dict) -> dict:
    """The campaign JSON: one entry per case (:data:`JSON_KEYS` and the counts), versions, wall
    time and the method's description."""
    return {"cases": [{"case": r["case"], **{k: r.get(k) for k in JSON_KEYS},
                       "fz_p1e-3_empirical_kN": r["channels"]["fz_kN"].get("p1e-3_empirical"),
                       "encounters": r["encounters"], "hours_per_run": r["hours_per_run"],
                       "runs": r["runs"], "top_events": r.get("top_events", []),
                       **({"ensemble": r["ensemble"]} if "ensemble" in r else {})}
                      for r in rows],
            "versions": versions, "wall_s": wall_s,
            "method": {"level": "log-linear tail, exponential MLE on P <= 1e-2 (VALC106 §4)",
                       "band": f"90 % stratified bootstrap over encounters within runs, {n_boot} replicas",
                       "plotting_position": "Weibull i/(n+1)",
                       "encounter": "zero up-crossings of eta at the visor, moving frame",
                       **({"ensemble": "5-95 % quantiles over independent seed sets (member 0: the "
                                       "fixed seeds), same level estimator"}
                          if any("ensemble" in r for r in rows) else {})}}
