"""The campaign's files: run records (npz), windows (NetCDF), level distributions, JSON, tables.

This module owns the formats of the output folder (layout in :mod:`visor_mj.campaign`):

* ``cases/<case>/run<r>.npz``: the per-encounter maxima (``max__<channel>``) and minima
  (``min__<channel>``) of run r and its ``info_json`` (config, duration, events, metadata);
  :func:`save_run`, :func:`load_run`, :func:`load_case_runs`;
* ``cases/<case>/windows_run<r>.nc``: the time series around the largest F_Z peaks
  (:func:`save_windows`, :func:`load_case_windows`, :func:`open_case_windows`, :func:`window_arrays`);
* ``cases/<case>/levels.npz``: the level distributions (:func:`save_levels`, :func:`load_case_levels`);
* JSON documents (:func:`jsonable`, :func:`write_json`);
* ``table_5_1.csv/.md`` and ``table_4_2.csv/.md`` (:func:`table_5_1_rows`, :func:`write_tables`).

Every file goes through the atomic writers of :mod:`visor_mj.fileio`.
"""
from __future__ import annotations

import io
import json
import sys
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from ..errors import VisorInputError
from ..fileio import NETCDF_ENGINES, atomic_write_bytes, atomic_write_text, write_netcdf
from .cases import CaseSpec
from .summary import PROBS, TRAILING_CHANNELS, pkey, split_unit

__all__ = ["case_dir", "jsonable", "write_json", "save_run", "load_run", "load_case_runs", "save_windows",
           "load_case_windows", "open_case_windows", "window_arrays", "levels_config", "save_levels",
           "load_case_levels", "table_5_1_rows", "write_tables"]


def case_dir(out, spec: CaseSpec) -> Path:
    """The folder of a case's files, ``<out>/cases/<case>``."""
    return Path(out) / "cases" / spec.name


# --------------------------------------------------------------------------------------------
# JSON
# --------------------------------------------------------------------------------------------
def jsonable(obj):
    """``obj`` with numpy arrays and scalars, tuples and paths made JSON types (anything else: its repr)."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating, np.integer, np.bool_)):
        return obj.item()
    if isinstance(obj, (str, int, float, bool)) or obj is None:
        return obj
    if isinstance(obj, Path):
        return str(obj)
    return repr(obj)


def write_json(path, doc) -> None:
    """``doc`` (:func:`jsonable`) as indented JSON at ``path``, atomically."""
    atomic_write_text(Path(path), json.dumps(jsonable(doc), indent=1))


# --------------------------------------------------------------------------------------------
# npz records
# --------------------------------------------------------------------------------------------
def _json_array(obj) -> np.ndarray:
    return np.frombuffer(json.dumps(obj).encode(), dtype=np.uint8)


def _write_npz(path: Path, arrays: dict) -> None:
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    atomic_write_bytes(path, buf.getvalue())


def save_run(path: Path, res, config: dict) -> dict:
    """Write the per-encounter records of ``res`` (a :class:`visor_mj.sim.RunResult`) to ``path``.

    Returns the record as :func:`load_run` reads it back (``peak_time_s`` among the peaks, so
    that a case summarised from fresh runs and one resumed from their files are the same).
    The duration is ``res.metadata["simulated_s"]`` (shorter than the run after a lock failure).
    """
    peaks = {k: np.asarray(v) for k, v in res.peaks.items()}
    if res.peak_times_s is not None:
        peaks["peak_time_s"] = np.asarray(res.peak_times_s, dtype=float)
    arrays = {f"max__{k}": v for k, v in peaks.items()}
    minima = dict(res.minima)
    arrays.update({f"min__{k}": np.asarray(v) for k, v in minima.items()})
    info = {"config": config, "duration_s": float(res.metadata["simulated_s"]),
            "events": jsonable(list(res.events)), "metadata": jsonable(dict(res.metadata))}
    arrays["info_json"] = _json_array(info)
    _write_npz(path, arrays)
    return {"peaks": peaks, "minima": minima, **info}


def load_run(path: Path, channels=None) -> dict | None:
    """``{"peaks", "minima", "config", "duration_s", "events", "metadata"}`` of a run file, or None
    if it cannot be read (an older format or a damaged file: the run is simulated again).
    ``channels``: only the maxima and minima of these channels (those the file has), the others
    not read (a figure needs two or three of the 33: a twelfth of the time); None: all."""
    def wanted(k, prefix):
        return k.startswith(prefix) and (channels is None or k[len(prefix):] in channels)

    try:
        with np.load(path) as z:
            info = json.loads(bytes(z["info_json"]).decode())
            peaks = {k[5:]: z[k] for k in z.files if wanted(k, "max__")}
            minima = {k[5:]: z[k] for k in z.files if wanted(k, "min__")}
    except Exception:
        return None
    return {"peaks": peaks, "minima": minima, **info}


def _run_index(path: Path, prefix: str) -> int:
    return int(path.stem[len(prefix):])


def load_case_runs(out: Path, spec: CaseSpec, channels=None) -> list[dict]:
    """The saved runs of a case (per-encounter maxima/minima and info; ``run``: the 0-based index
    of the file ``run<r>.npz``, the index of the scenario's seeds; ``channels``: only these, as in
    :func:`load_run`)."""
    files = sorted(case_dir(out, spec).glob("run*.npz"), key=lambda p: _run_index(p, "run"))
    loaded = ((_run_index(p, "run"), load_run(p, channels)) for p in files)
    return [dict(d, run=r) for r, d in loaded if d]


def levels_config(path: Path) -> dict | None:
    """The config a saved level-distribution file was made with, or None (missing or unreadable)."""
    if not path.exists():
        return None
    try:
        with np.load(path) as z:
            return json.loads(bytes(z["config_json"]).decode())
    except Exception:
        return None


def save_levels(path: Path, config: dict, hours: float, histograms: dict) -> None:
    """Write the level distributions ``{channel: (edges, counts)}`` of the first ``hours`` of a run."""
    arrays = {"config_json": _json_array(config), "hours": np.array(float(hours))}
    for c, (edges, counts) in histograms.items():
        arrays[f"edges__{c}"] = edges
        arrays[f"counts__{c}"] = counts
    _write_npz(path, arrays)


def load_case_levels(out: Path, spec: CaseSpec) -> dict:
    """{channel: {"edges", "counts", "hours"}} of the saved level distribution, or {}."""
    f = case_dir(out, spec) / "levels.npz"
    if not f.exists():
        return {}
    try:
        with np.load(f) as z:
            return {k[len("edges__"):]: {"edges": z[k], "counts": z["counts__" + k[len("edges__"):]],
                                         "hours": float(z["hours"])}
                    for k in z.files if k.startswith("edges__")}
    except Exception:
        return {}


# --------------------------------------------------------------------------------------------
# NetCDF windows
# --------------------------------------------------------------------------------------------
def save_windows(path: Path, res) -> None:
    """Write the windows Dataset of ``res`` (``res.windows``; nothing when it is None) as NetCDF
    (:func:`visor_mj.fileio.write_netcdf`: on disk, atomically; netCDF4 writes a windows file in
    half the time it takes in memory), a warning instead if no engine writes it."""
    ds = res.windows
    if ds is None:
        return
    try:
        write_netcdf(ds, path)
    except VisorInputError as exc:                                      # pragma: no cover
        print(f"warning: could not write {path.name}: {exc}", file=sys.stderr)


def _open_windows(path: Path, load: bool):
    """The windows Dataset of ``path`` (the first netCDF engine that reads it), or None if none
    does; ``load``: read into memory and the file closed, else opened lazily (the caller closes it)."""
    import xarray as xr

    for eng in (*NETCDF_ENGINES, None):
        try:
            ds = xr.open_dataset(path, engine=eng)
        except Exception:
            continue
        if not load:
            return ds
        try:
            with ds:
                return ds.load()
        except Exception:
            continue
    return None


def _case_windows(out: Path, spec: CaseSpec, load: bool) -> list:
    """(run, Dataset) of every readable ``windows_run<r>.nc`` of a case, in run order (:func:`_open_windows`)."""
    files = sorted(case_dir(out, spec).glob("windows_run*.nc"), key=lambda p: _run_index(p, "windows_run"))
    opened = ((_run_index(p, "windows_run"), _open_windows(p, load)) for p in files)
    return [(r, ds) for r, ds in opened if ds is not None]


def load_case_windows(out: Path, spec: CaseSpec):
    """The saved windows of a case as a list of (run, xarray.Dataset), read into memory."""
    return _case_windows(out, spec, load=True)


@contextmanager
def open_case_windows(out: Path, spec: CaseSpec):
    """The saved windows of a case as a list of (run, xarray.Dataset) opened lazily: a value is
    read from its file when it is used (a figure needs a few series of one window of each run).
    The files are closed on leaving the context."""
    wins = _case_windows(out, spec, load=False)
    try:
        yield wins
    finally:
        for _, ds in wins:
            ds.close()


def window_arrays(ds, w, names=None):
    """Series of window ``w`` of a windows Dataset: dict channel -> 1-D array (time in s).

    ``names``: only these of its data variables (and the coordinates they have), the others not
    read from a lazily opened file (:func:`open_case_windows`); None: all."""
    if names is not None:
        ds = ds[[k for k in names if k in ds.data_vars]]
    dw = ds.isel(window=w) if "window" in ds.dims else ds
    d = {k: np.asarray(dw[k].values, dtype=float) for k in dw.data_vars if dw[k].ndim == 1}
    for c in dw.coords:
        if dw[c].ndim == 1 and c not in d:
            try:
                d[c] = np.asarray(dw[c].values, dtype=float)
            except (TypeError, ValueError):
                pass
    if "time_s" not in d:
        dims = [x for x in dw.dims]
        if dims:
            d["time_s"] = np.asarray(dw[dims[0]].values, dtype=float)
    return d


# --------------------------------------------------------------------------------------------
# Tables
# --------------------------------------------------------------------------------------------
def _channels_of(rows: list[dict]) -> list[str]:
    """The level channels of all the rows, in the order they first appear."""
    chans = []
    for r in rows:
        for c in r["channels"]:
            if c not in chans:
                chans.append(c)
    return chans


def table_5_1_rows(rows: list[dict]) -> tuple[list[str], list[list]]:
    """Header and rows of the Table 5.1-format CSV (levels with 90 % bands for every channel)."""
    chans = _channels_of(rows)
    lead = [c for c in chans if c not in TRAILING_CHANNELS]
    trail = [c for c in chans if c in TRAILING_CHANNELS]

    def heads(cs):
        h = []
        for c in cs:
            base, unit = split_unit(c)
            for p in PROBS:
                k = pkey(p)[1:]
                h += [f"{base}_p{k}_{unit}", f"{base}_p{k}_lo_{unit}", f"{base}_p{k}_hi_{unit}"]
        return h

    def cells(r, cs):
        line = []
        for c in cs:
            d = r["channels"].get(c)
            for p in PROBS:
                k = pkey(p)
                line += ([d[k], *d[k + "_band"]] if d else [None] * 3)
        return line

    head = ["case", "heading_deg", "bow_wave_m", "speed_kn", "hs_m", "t0_s", "encounters"] + heads(lead)
    head += ["fz_p1e-3_empirical_kN", "fz_p1e-3_weibull_kN", "fz_p1e-4_weibull_kN"] + heads(trail)
    body = []
    for r in rows:
        line = [r["case"], r["heading_deg"], r["bow_wave_m"], r["speed_kn"], r["hs_m"], r["t0_s"],
                r["encounters"]] + cells(r, lead)
        fz = r["channels"]["fz_kN"]
        line += [fz.get("p1e-3_empirical"), fz.get("p1e-3_weibull"), fz.get("p1e-4_weibull")] + cells(r, trail)
        body.append(line)
    if any("ensemble" in r for r in rows):      # --ensemble K: the spread over the seed sets, last
        head += ["ensemble_members"] + [f"fz_p{pkey(p)[1:]}_{q}_kN" for p in PROBS for q in ENSEMBLE_COLUMNS]
        for r, line in zip(rows, body):
            e = r.get("ensemble") or {}
            line += [e.get("members")] + [_ensemble_cell(e, pkey(p), q) for p in PROBS for q in ENSEMBLE_COLUMNS]
    return head, body


#: The ensemble columns of table_5_1.csv, per probability: the 5 and 95 % quantiles and the median
#: of the level over the seed sets.
ENSEMBLE_COLUMNS = ("ens05", "ens95", "ens_median")


def _ensemble_cell(e: dict, k: str, q: str):
    d = e.get("fz_kN")
    if not d:
        return None
    return {"ens05": d[k + "_spread"][0], "ens95": d[k + "_spread"][1], "ens_median": d[k + "_median"]}[q]


def _fmt(v, nd=0) -> str:
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return ""
    if isinstance(v, float):
        return f"{v:.{nd}f}"
    return str(v)

def write_tables(rows: list[dict], out: Path) -> None:
    """Table 5.1 and Table 4.2 formats, CSV and Markdown."""
    out = Path(out)
    _write_table_5_1(rows, out)
    _write_table_4_2(rows, out)


def _write_table_5_1(rows: list[dict], out: Path) -> None:
    """``table_5_1.csv`` (every channel, with bands) and ``table_5_1.md`` (F_Z; the others at 1e-4)."""
    head, body = table_5_1_rows(rows)
    csv = [",".join(head)] + [",".join(_fmt(v, 1) for v in line) for line in body]
    atomic_write_text(out / "table_5_1.csv", "\n".join(csv) + "\n")

    members = max(((r.get("ensemble") or {}).get("members") or 0 for r in rows), default=0)
    ens = any("ensemble" in r for r in rows)
    spread_note = (f" {{ spread }}: 5-95 % of the level over {members} independent seed sets (member 0: the "
                   "fixed seeds), the uncertainty of the draw of the sea." if ens else "")
    spread_head = "| F_Z P=1e-3 spread | F_Z P=1e-4 spread " if ens else ""
    md = ["# Table 5.1 format: vertical loads on the bow visor",
          "",
          "F_Z of VALC106 eq. (7) (includes -m_v g), exceeded with probability P per wave encounter "
          "(maximum peak per encounter). Level: log-linear tail fit of the pooled runs; "
          "[band]: 90 % bootstrap." + spread_note,
          "",
          "| Heading [deg] | Bow wave [m] | Speed [kn] | Hs [m] | T0 [s] | F_Z P=1e-3 [kN] | F_Z P=1e-4 [kN] "
          + spread_head + "| encounters |",
          "|---|---|---|---|---|---|---|" + ("---|---|" if ens else "") + "---|"]
    for r in rows:
        f = r["channels"]["fz_kN"]
        spread = ""
        if ens:
            e = (r.get("ensemble") or {}).get("fz_kN")
            spread = "".join(f"{{{e[p + '_spread'][0]:,.0f}, {e[p + '_spread'][1]:,.0f}}} | " if e else " | "
                             for p in ("p1e-3", "p1e-4"))
        md.append(f"| {r['heading_deg']:g} | {r['bow_wave_m']:g} | {r['speed_kn']:g} | {r['hs_m']:g} | "
                  f"{r['t0_s']:g} | {f['p1e-3']:,.0f} [{f['p1e-3_band'][0]:,.0f}, {f['p1e-3_band'][1]:,.0f}] | "
                  f"{f['p1e-4']:,.0f} [{f['p1e-4_band'][0]:,.0f}, {f['p1e-4_band'][1]:,.0f}] | {spread}"
                  f"{r['encounters']} |")
    other = [c for c in _channels_of(rows) if c != "fz_kN"]
    if other:
        md += ["", "## Reactions and opening moment at P = 1e-4 (1e-3 in brackets)", "",
               "| Case | " + " | ".join(other) + " |", "|---|" + "---|" * len(other)]
        for r in rows:
            cells = []
            for c in other:
                d = r["channels"].get(c)
                cells.append(f"{d['p1e-4']:,.0f} ({d['p1e-3']:,.0f})" if d else "")
            md.append(f"| {r['case']} | " + " | ".join(cells) + " |")
    atomic_write_text(out / "table_5_1.md", "\n".join(md) + "\n")


def _write_table_4_2(rows: list[dict], out: Path) -> None:
    """``table_4_2.csv/.md``: encounters per 24 h (distinct heading / speed / T0; Hs does not change them)."""
    seen, t42 = set(), []
    for r in rows:
        key = (r["heading_deg"], r["speed_kn"], r["t0_s"])
        if key in seen:
            continue
        seen.add(key)
        t42.append((r["heading_deg"], r["speed_kn"], r["t0_s"], r["encounters_per_24h"], r["case"]))
    csv = ["heading_deg,speed_kn,t0_s,encounters_per_24h,case"] + [
        f"{a:g},{b:g},{c:g},{d:.0f},{e}" for a, b, c, d, e in t42]
    atomic_write_text(out / "table_4_2.csv", "\n".join(csv) + "\n")
    md = ["# Table 4.2 format: number of wave encounters in 24 hours", "",
          "| Heading [deg] | Speed [kn] | T0 [s] | Encounters in 24 h |", "|---|---|---|---|"]
    md += [f"| {a:g} | {b:g} | {c:g} | {d:,.0f} |" for a, b, c, d, _ in t42]
    atomic_write_text(out / "table_4_2.md", "\n".join(md) + "\n")
