"""The VALC106 campaign: the 11 cases of Table 4.1, Table 5.1 / 4.2 tables and the figures.

Each case (``models/estonia/cases/*.toml``) is six 6 h runs on six fixed base seeds shared by every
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
"""
from __future__ import annotations

import hashlib
import io
import json
import os
import sys
import tempfile
import time
import tomllib
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Sequence

import numpy as np

from . import stats
from .errors import VisorInputError, require_positive
from .fileio import atomic_savefig, atomic_write_bytes, atomic_write_text
from .paths import ESTONIA_DIR

CASES_DIR = ESTONIA_DIR / "cases"
#: Exceedance probabilities of VALC106 Table 5.1.
PROBS = (1e-3, 1e-4)
#: Channels with levels in the Table 5.1-format table (lock channels are added as found).
LEVEL_CHANNELS = ("fz_kN", "opening_moment_kNm", "hinge_fz_kN")
#: Load components plotted in the App. 1 time histories (VALC106 §4 "lower plot").
N_BOOT = 200
FORMAT_VERSION = 1

__all__ = [
    "CaseSpec",
    "case_specs",
    "resolve_cases",
    "summarize_case",
    "run_case",
    "run_campaign",
    "check_writable",
    "atomic_write_bytes",
    "atomic_write_text",
    "split_unit",
    "PROBS",
]


# --------------------------------------------------------------------------------------------
# Files
# --------------------------------------------------------------------------------------------
def _atomic_savefig(fig, path: Path, dpi=110) -> None:
    atomic_savefig(fig, path, dpi=dpi)
    import matplotlib.pyplot as plt

    plt.close(fig)


def check_writable(folder) -> Path:
    """Create ``folder`` if needed and check that files can be written in it (one-line error)."""
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".write-test.", dir=folder)
        os.close(fd)
        os.unlink(tmp)
    except OSError as exc:
        raise VisorInputError(f"--out {folder}: output folder is not writable ({exc.strerror or exc})") from None
    return folder


def split_unit(channel: str) -> tuple[str, str]:
    """``"opening_moment_kNm"`` -> ``("opening_moment", "kNm")``."""
    base, _, unit = channel.rpartition("_")
    return (base, unit) if base else (channel, "")


# --------------------------------------------------------------------------------------------
# Cases
# --------------------------------------------------------------------------------------------
#: Figure of VALC106 Table 4.1 in which each shipped case is plotted.
FIGURE_OF_CASE = {
    "01": "5.4", "02": "5.5", "03": "5.4", "04": "5.4", "05": "5.6", "06": "5.6",
    "07": "5.6", "08": "5.7", "09": "5.8", "10": "5.8", "11": "5.8",
}


@dataclass(frozen=True)
class CaseSpec:
    """One campaign case: a scenario TOML and its Table 4.1 row."""

    name: str
    path: Path
    heading_deg: float
    speed_kn: float
    hs_m: float
    t0_s: float
    bow_wave_m: float
    trim_correction_m: float
    figure: str
    hours: float
    runs: int

    @property
    def label(self) -> str:
        sea = "head" if abs(self.heading_deg - 180) < 1e-6 else f"{self.heading_deg:g}°"
        return (f"{sea} {self.speed_kn:g} kn, Hs {self.hs_m:g} m, T0 {self.t0_s:g} s, "
                f"bow wave {self.bow_wave_m:g} m")

    def sha256(self) -> str:
        return hashlib.sha256(self.path.read_bytes()).hexdigest()


def read_case(path) -> CaseSpec:
    """Read the Table 4.1 row of a scenario TOML (validated: Hs > 0, T0 > 0, speed >= 0)."""
    path = Path(path)
    try:
        d = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise VisorInputError(f"case file not found: {path}") from None
    except tomllib.TOMLDecodeError as exc:
        raise VisorInputError(f"{path.name}: not valid TOML ({exc})") from None
    sea, ship, run = d.get("sea", {}), d.get("ship", {}), d.get("run", {})
    hs = require_positive(f"{path.name}: sea.hs", sea.get("hs"))
    t0 = require_positive(f"{path.name}: sea.t0", sea.get("t0"))
    v = require_positive(f"{path.name}: ship.speed_kn", ship.get("speed_kn", 0.0), allow_zero=True)
    mu = float(ship.get("heading_deg", 180.0))
    bw = ship.get("bow_wave_m")
    name = path.stem
    return CaseSpec(name=name, path=path, heading_deg=mu, speed_kn=v, hs_m=hs, t0_s=t0,
                    bow_wave_m=float(bw) if bw is not None else float("nan"),
                    trim_correction_m=float(ship.get("trim_correction_m", 0.0)),
                    figure=FIGURE_OF_CASE.get(name[:2], "custom"),
                    hours=float(run.get("hours", 6.0)), runs=int(run.get("runs", 6)))


def case_specs(folder=None) -> list[CaseSpec]:
    """The shipped cases of VALC106 Table 4.1, in table order."""
    folder = Path(folder) if folder else CASES_DIR
    return [read_case(p) for p in sorted(folder.glob("*.toml"))]


def resolve_cases(names: Sequence[str] | None, folder=None) -> list[CaseSpec]:
    """Cases by name (``01_head15_hs4.0_t8.0``), number (``1``, ``01``), ``base``, ``all`` or a
    path to a scenario TOML. Unknown names raise a one-line :class:`VisorInputError`."""
    specs = case_specs(folder)
    if not names or list(names) == ["all"]:
        return specs
    out = []
    for n in names:
        n = str(n).strip()
        if n == "all":
            out.extend(specs)
            continue
        if n == "base":
            n = "01"
        if n.endswith(".toml") and Path(n).exists():
            out.append(read_case(n))
            continue
        key = n.zfill(2) if n.isdigit() else n
        hit = [s for s in specs if s.name == key or s.name.split("_")[0] == key]
        if not hit:
            known = ", ".join(s.name for s in specs)
            raise VisorInputError(f"--cases: unknown case {n!r} (known: all, base, 1-{len(specs)}, {known})")
        out.extend(hit)
    seen, uniq = set(), []
    for s in out:
        if s.name not in seen:
            seen.add(s.name)
            uniq.append(s)
    return uniq


# --------------------------------------------------------------------------------------------
# Simulation interface (visor_mj.scenario + visor_mj.sim, owner "sim")
# --------------------------------------------------------------------------------------------
def _load_scenario(spec: CaseSpec, hours: float, runs: int):
    from . import scenario as scn

    sc = scn.load_scenario(spec.path)
    if runs > len(sc.sea.seeds):
        raise VisorInputError(f"--runs {runs}: the case has only {len(sc.sea.seeds)} base seeds")
    if hasattr(sc, "with_"):
        return sc.with_(run={"hours": float(hours), "runs": int(runs)})
    return _override_run(sc, hours=hours, runs=runs)


def _override_run(sc, **kw):
    """Return the scenario with ``[run] hours/runs`` replaced (nested dataclass or flat)."""
    import dataclasses

    if hasattr(sc, "run") and dataclasses.is_dataclass(sc.run):
        fields = {f.name for f in dataclasses.fields(sc.run)}
        sub = {k: v for k, v in kw.items() if k in fields}
        return dataclasses.replace(sc, run=dataclasses.replace(sc.run, **sub))
    if dataclasses.is_dataclass(sc):
        fields = {f.name for f in dataclasses.fields(sc)}
        alias = {"hours": ("hours", "hours_per_run"), "runs": ("runs", "n_runs")}
        sub = {}
        for k, v in kw.items():
            for a in alias.get(k, (k,)):
                if a in fields:
                    sub[a] = v
        return dataclasses.replace(sc, **sub)
    raise TypeError("cannot override the run length of this scenario object")


def _default_simulate():
    from .sim import simulate

    return simulate


#: the prepared Simulator and scenario that forked worker processes inherit (see simulate_runs)
_FORKED: dict = {}


def _forked_run(r):
    sim, scenario = _FORKED["sim"], _FORKED["scenario"]
    res = sim.run(r, progress=False, hours=scenario.run.hours)
    res.metadata["scenario"] = scenario.to_dict()
    return res


def simulate_runs(scenario, runs: Sequence[int], workers: int = 1, progress: bool = True,
                  simulator=None, backend: str | None = None):
    """Yield ``(run, RunResult)`` for each run index, in order, on ``workers`` workers.

    All workers use one prepared :class:`visor_mj.sim.Simulator` (its model, tables and reaction
    map are read-only during a run; each run makes its own MjData and buffers), so the results are
    the same, bit for bit, as one run after the other (a test checks it). ``workers = 1`` is the
    plain sequential loop. ``simulator``: an already prepared Simulator of this scenario (its
    set-up takes about a second).

    ``backend``: ``"process"`` (the default on Linux): worker processes forked after the
    Simulator is prepared, so they inherit it without a set-up of their own and run free of the
    GIL (the fast path is many small numpy operations, which threads do not overlap well);
    ``"thread"``: a thread pool in this process (the default elsewhere; macOS can fork, but its
    system libraries may not survive it, so ask for ``"process"`` there explicitly).
    """
    import multiprocessing as mp

    runs = list(runs)
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise VisorInputError(f"--workers must be an integer >= 1, got {workers!r}")
    can_fork = "fork" in mp.get_all_start_methods()
    if backend is None:   # fork is safe on Linux; macOS system libraries may not survive it
        backend = "process" if can_fork and sys.platform.startswith("linux") else "thread"
    if backend not in ("process", "thread"):
        raise VisorInputError(f"backend must be 'process' or 'thread', got {backend!r}")
    if backend == "process" and not can_fork:
        raise VisorInputError("backend 'process' needs a platform that can fork (Linux); use 'thread'")
    from .sim import simulate

    if workers == 1 or len(runs) < 2:
        if simulator is not None:
            for r in runs:
                res = simulator.run(r, progress=progress, hours=scenario.run.hours)
                res.metadata["scenario"] = scenario.to_dict()
                yield r, res
            return
        for r in runs:
            yield r, simulate(scenario, run=r, progress=progress)
        return
    from .sim import Simulator

    sim = simulator if simulator is not None else Simulator(scenario)
    sim.warm_up()  # the lazy set-up, once, before the workers start
    n = min(workers, len(runs))

    def counted(results):
        """Yield the results, counting the finished runs on one bar (the workers run quietly).
        The bar is made after the workers are forked; the workers never use tqdm."""
        bar = None
        if progress:
            from tqdm import tqdm
            kind = {"process": "processes", "thread": "threads"}[backend]
            bar = tqdm(total=len(runs), unit="run", desc=f"{scenario.name} runs ({n} {kind})", leave=False)
        try:
            for item in results:
                if bar is not None:
                    bar.update(1)
                yield item
        finally:
            if bar is not None:
                bar.close()

    if backend == "process":
        _FORKED.update(sim=sim, scenario=scenario)
        try:
            with mp.get_context("fork").Pool(n) as pool:
                yield from counted(zip(runs, pool.imap(_forked_run, runs)))
        finally:
            _FORKED.clear()
        return
    from concurrent.futures import ThreadPoolExecutor

    def one(r):
        res = sim.run(r, progress=False, hours=scenario.run.hours)
        res.metadata["scenario"] = scenario.to_dict()
        return res

    with ThreadPoolExecutor(max_workers=n) as ex:
        futures = [(r, ex.submit(one, r)) for r in runs]
        yield from counted((r, fut.result()) for r, fut in futures)


def _result_peaks(res) -> dict[str, np.ndarray]:
    pk = getattr(res, "peaks", None)
    if pk is None and isinstance(res, dict):
        pk = res["peaks"]
    return {k: np.asarray(v) for k, v in pk.items()}


def _result_attr(res, name, default=None):
    if isinstance(res, dict):
        return res.get(name, default)
    return getattr(res, name, default)


def _duration_s(res, hours: float) -> float:
    md = _result_attr(res, "metadata", {}) or {}
    for k in ("duration_s", "simulated_s", "t_end_s"):
        if k in md:
            return float(md[k])
    if "n_steps" in md and "dt_s" in md:
        return float(md["n_steps"]) * float(md["dt_s"])
    if "hours" in md:
        return float(md["hours"]) * 3600.0
    return hours * 3600.0


# --------------------------------------------------------------------------------------------
# Summaries
# --------------------------------------------------------------------------------------------
def _level_channels(peak_channels: Iterable[str]) -> list[str]:
    chans = [c for c in LEVEL_CHANNELS if c in peak_channels]
    chans += sorted(c for c in peak_channels if c.startswith("lock_") and c.endswith("_kN"))
    return chans


def _pkey(p: float) -> str:
    return f"p{p:.0e}".replace("e-0", "e-")         # 1e-3 -> "p1e-3"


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
    per = {}
    for c in chans:
        runs = [np.asarray(r[c], dtype=float) for r in peaks_runs]
        pooled = np.concatenate(runs)
        fit = stats.tail_fit_loglinear(pooled)
        lv = np.atleast_1d(fit.level_at(np.array(PROBS)))
        band = np.atleast_2d(stats.level_band(runs, np.array(PROBS), n_boot=n_boot, seed=seed))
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
            k = _pkey(p)
            d[k] = float(lv[j])
            d[k + "_band"] = [float(band[j, 0]), float(band[j, 1])]
            d[k + "_empirical"] = _f(emp[j])
            d[k + "_weibull"] = _f(wb[j])
            d[k + "_runs"] = [_f(v) for v in rl[:, j]]
        per[c] = d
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


def _visor_volume_fn():
    """Submerged visor volume (m3) at a draught (m above baseline), from the visor tables."""
    try:
        from .visor import load_tables

        t = load_tables()
        return t.volume
    except Exception:
        return None


# --------------------------------------------------------------------------------------------
# Running
# --------------------------------------------------------------------------------------------
def _run_config(spec: CaseSpec, hours: float) -> dict:
    from . import __version__

    return {"format": FORMAT_VERSION, "case_sha256": spec.sha256(), "hours_per_run": hours,
            "package": __version__}


def _save_run(path: Path, res, config: dict, hours: float) -> dict:
    peaks = _result_peaks(res)
    minima = _result_attr(res, "minima", None) or {}
    arrays = {f"max__{k}": np.asarray(v) for k, v in peaks.items()}
    pt = _result_attr(res, "peak_times_s", None)
    if pt is not None and "peak_time_s" not in peaks:
        arrays["max__peak_time_s"] = np.asarray(pt, dtype=float)
    arrays.update({f"min__{k}": np.asarray(v) for k, v in dict(minima).items()})
    events = _result_attr(res, "events", []) or []
    md = _result_attr(res, "metadata", {}) or {}
    info = {"config": config, "duration_s": _duration_s(res, hours),
            "events": _jsonable(list(events)), "metadata": _jsonable(dict(md))}
    arrays["info_json"] = np.frombuffer(json.dumps(info).encode(), dtype=np.uint8)
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    atomic_write_bytes(path, buf.getvalue())
    return {"peaks": peaks, "minima": dict(minima), **info}


def _load_run(path: Path) -> dict | None:
    try:
        with np.load(path) as z:
            info = json.loads(bytes(z["info_json"]).decode())
            peaks = {k[5:]: z[k] for k in z.files if k.startswith("max__")}
            minima = {k[5:]: z[k] for k in z.files if k.startswith("min__")}
    except Exception:
        return None
    return {"peaks": peaks, "minima": minima, **info}


def _save_windows(path: Path, res) -> None:
    ds = _result_attr(res, "windows", None)
    if ds is None:
        return
    data = None
    for eng in ("h5netcdf", "scipy"):       # h5netcdf needs h5py; scipy writes netCDF3
        try:
            data = ds.to_netcdf(engine=eng)
            break
        except Exception:
            continue
    if data is None:                                                    # pragma: no cover
        print(f"warning: could not write {path.name} (no netCDF engine)", file=sys.stderr)
        return
    atomic_write_bytes(path, bytes(data))


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating, np.integer, np.bool_)):
        return obj.item()
    if isinstance(obj, (str, int, float, bool)) or obj is None:
        return obj
    if isinstance(obj, Path):
        return str(obj)
    return repr(obj)


def run_case(spec: CaseSpec, out: Path, hours: float | None = None, runs: int | None = None,
             progress: bool = True, simulate: Callable | None = None, n_boot: int = N_BOOT,
             log=None, loader: Callable | None = None, levels_hours: float = 1.0,
             workers: int = 1) -> dict:
    """Run (or resume) one case: ``runs`` runs of ``hours`` each; returns its summary row.

    A finished run (``run<r>.npz`` with a matching config) is loaded instead of rerun; a
    finished case (``summary.json`` with a matching config and run count) is loaded whole.
    ``workers`` > 1 runs the missing runs on that many worker processes (threads on other systems
    than Linux; :func:`simulate_runs`; only with the default simulator).
    """
    hours = require_positive("--hours-per-run", spec.hours if hours is None else hours)
    runs = int(spec.runs if runs is None else runs)
    if runs < 1:
        raise VisorInputError(f"--runs must be >= 1, got {runs}")
    log = log or (lambda msg: print(msg, file=sys.stderr))
    cdir = Path(out) / "cases" / spec.name
    cdir.mkdir(parents=True, exist_ok=True)
    config = _run_config(spec, hours)
    sfile = cdir / "summary.json"
    if sfile.exists():
        try:
            s = json.loads(sfile.read_text())
            if s.get("config") == config and s.get("runs") == runs:
                log(f"{spec.name}: finished earlier, loaded from {sfile}")
                if levels_hours and loader is None and not (cdir / "levels.npz").exists():
                    _ensure_levels(spec, cdir, config, min(levels_hours, hours),
                                   simulate or _default_simulate(), log)
                return s
        except (OSError, json.JSONDecodeError):
            pass
    sim = simulate or _default_simulate()
    loaded: dict[int, dict] = {}
    todo = []
    for r in range(runs):
        rfile = cdir / f"run{r}.npz"
        d = _load_run(rfile) if rfile.exists() else None
        if d is not None and d.get("config") == config:
            log(f"{spec.name}: run {r} resumed from {rfile.name}")
            loaded[r] = d
        else:
            todo.append(r)
    if todo:
        scenario = (loader or _load_scenario)(spec, hours, runs)
        if simulate is None:
            results = simulate_runs(scenario, todo, workers=workers, progress=progress)
        else:
            results = ((r, sim(scenario, run=r, progress=progress)) for r in todo)
        for r, res in results:  # each run is saved as soon as it is done (resume)
            _save_windows(cdir / f"windows_run{r}.nc", res)
            loaded[r] = _save_run(cdir / f"run{r}.npz", res, config, hours)
    loaded = [loaded[r] for r in range(runs)]
    if levels_hours and loader is None:
        _ensure_levels(spec, cdir, config, min(levels_hours, hours), sim, log)
    row = summarize_case(spec, [d["peaks"] for d in loaded], [d["duration_s"] for d in loaded],
                         n_boot=n_boot, volume_fn=_visor_volume_fn())
    row["config"] = config
    row["events"] = [dict(e, run=r) for r, d in enumerate(loaded) for e in d.get("events", [])]
    atomic_write_text(sfile, json.dumps(_jsonable(row), indent=1))
    return row


LEVEL_CHANNELS_ALL = ("fz_kN", "opening_moment_kNm", "eta_m")


def _ensure_levels(spec: CaseSpec, cdir: Path, config: dict, hours: float, sim, log) -> None:
    """Level distribution of all samples ("one value taken at each time step", VALC106 §4) of
    F_Z, the opening moment and η from the first ``hours`` of run 0 (full series of three
    channels; the per-encounter statistics use the whole runs). Saved as ``levels.npz``."""
    f = cdir / "levels.npz"
    if f.exists():
        try:
            with np.load(f) as z:
                if json.loads(bytes(z["config_json"]).decode()) == config:
                    return
        except Exception:
            pass
    from . import scenario as scn

    sc = scn.load_scenario(spec.path).with_(
        run={"hours": float(hours), "runs": 1},
        output={"channels": list(LEVEL_CHANNELS_ALL), "full_series": True, "windows_per_run": 0})
    res = sim(sc, run=0, progress=False)
    ser = _result_attr(res, "series", None)
    if ser is None:
        return
    arrays = {"config_json": np.frombuffer(json.dumps(config).encode(), dtype=np.uint8),
              "hours": np.array(float(hours))}
    for c in LEVEL_CHANNELS_ALL:
        if c in ser:
            x = np.asarray(ser[c].values, dtype=float)
            x = x[np.isfinite(x)]
            e, _, _ = stats.level_distribution(x, 120)
            arrays[f"edges__{c}"] = e
            arrays[f"counts__{c}"] = np.histogram(x, e)[0]
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    atomic_write_bytes(f, buf.getvalue())


def load_case_levels(out: Path, spec: CaseSpec) -> dict:
    """{channel: {"edges", "counts"}} of the saved level distribution, or {}."""
    f = Path(out) / "cases" / spec.name / "levels.npz"
    if not f.exists():
        return {}
    try:
        with np.load(f) as z:
            return {k[len("edges__"):]: {"edges": z[k], "counts": z["counts__" + k[len("edges__"):]],
                                         "hours": float(z["hours"])}
                    for k in z.files if k.startswith("edges__")}
    except Exception:
        return {}


def load_case_runs(out: Path, spec: CaseSpec) -> list[dict]:
    """The saved runs of a case (per-encounter maxima/minima and info; ``run``: the 0-based index
    of the file ``run<r>.npz``, the index of the scenario's seeds)."""
    cdir = Path(out) / "cases" / spec.name
    loaded = ((int(p.stem[3:]), _load_run(p)) for p in sorted(cdir.glob("run*.npz"), key=lambda p: int(p.stem[3:])))
    return [dict(d, run=r) for r, d in loaded if d]


def load_case_windows(out: Path, spec: CaseSpec):
    """The saved windows of a case as a list of (run, xarray.Dataset)."""
    import xarray as xr

    cdir = Path(out) / "cases" / spec.name
    out_l = []
    for p in sorted(cdir.glob("windows_run*.nc"), key=lambda p: int(p.stem[len("windows_run"):])):
        for eng in ("h5netcdf", "scipy", None):
            try:
                with xr.open_dataset(p, engine=eng) as ds:
                    out_l.append((int(p.stem[len("windows_run"):]), ds.load()))
                break
            except Exception:
                continue
    return out_l


def versions() -> dict:
    import platform

    import scipy

    from . import __version__

    v = {"visor_mj": __version__, "python": platform.python_version(), "numpy": np.__version__,
         "scipy": scipy.__version__}
    try:
        import mujoco

        v["mujoco"] = mujoco.__version__
    except Exception:                                                   # pragma: no cover
        v["mujoco"] = None
    return v


JSON_KEYS = ("heading_deg", "speed_kn", "hs_m", "t0_s", "bow_wave_m", "fz_p1e-3_kN",
             "fz_p1e-4_kN", "fz_p1e-3_band_kN", "fz_p1e-4_band_kN", "encounters_per_24h",
             "opening_moment_p1e-4_kNm", "hinge_fz_p1e-4_kN", "locks_p1e-4_kN")


def run_campaign(cases: Sequence[CaseSpec], out, hours: float | None = None,
                 runs: int | None = None, json_path=None, progress: bool = True,
                 simulate: Callable | None = None, figures: bool = True,
                 n_boot: int = N_BOOT, log=None, loader: Callable | None = None,
                 workers: int = 1) -> dict:
    """Run (or resume) the cases, then write the tables, figures and the JSON summary.

    ``workers``: worker processes per case for its runs (:func:`simulate_runs`)."""
    from tqdm import tqdm

    t_start = time.perf_counter()
    out = check_writable(out)
    if json_path is not None:
        check_writable(Path(json_path).resolve().parent)
    rows = []
    bar = tqdm(cases, desc="cases", unit="case", disable=not progress, file=sys.stderr)
    for spec in bar:
        bar.set_postfix_str(spec.name)
        rows.append(run_case(spec, out, hours, runs, progress=progress, simulate=simulate,
                             n_boot=n_boot, log=log, loader=loader, workers=workers))
    write_tables(rows, out)
    if figures:
        write_figures(cases, rows, out)
    wall = time.perf_counter() - t_start
    doc = {"cases": [{"case": r["case"], **{k: r.get(k) for k in JSON_KEYS},
                      "fz_p1e-3_empirical_kN": r["channels"]["fz_kN"].get("p1e-3_empirical"),
                      "encounters": r["encounters"], "hours_per_run": r["hours_per_run"],
                      "runs": r["runs"], "top_events": r.get("top_events", [])}
                     for r in rows],
           "versions": versions(), "wall_s": wall,
           "method": {"level": "log-linear tail, exponential MLE on P <= 1e-2 (VALC106 §4)",
                      "band": f"90 % stratified bootstrap over encounters within runs, {n_boot} replicas",
                      "plotting_position": "Weibull i/(n+1)",
                      "encounter": "zero up-crossings of eta at the visor, moving frame"}}
    if json_path is not None:
        atomic_write_text(Path(json_path), json.dumps(_jsonable(doc), indent=1))
    atomic_write_text(out / "campaign.json", json.dumps(_jsonable(doc), indent=1))
    return doc


# --------------------------------------------------------------------------------------------
# Tables
# --------------------------------------------------------------------------------------------
def table_5_1_rows(rows: list[dict]) -> tuple[list[str], list[list]]:
    """Header and rows of the Table 5.1-format CSV (levels with 90 % bands for every channel)."""
    chans = []
    for r in rows:
        for c in r["channels"]:
            if c not in chans:
                chans.append(c)
    head = ["case", "heading_deg", "bow_wave_m", "speed_kn", "hs_m", "t0_s", "encounters"]
    for c in chans:
        base, unit = split_unit(c)
        for p in PROBS:
            k = _pkey(p)[1:]
            head += [f"{base}_p{k}_{unit}", f"{base}_p{k}_lo_{unit}", f"{base}_p{k}_hi_{unit}"]
    head += ["fz_p1e-3_empirical_kN", "fz_p1e-3_weibull_kN", "fz_p1e-4_weibull_kN"]
    body = []
    for r in rows:
        line = [r["case"], r["heading_deg"], r["bow_wave_m"], r["speed_kn"], r["hs_m"], r["t0_s"],
                r["encounters"]]
        for c in chans:
            d = r["channels"].get(c)
            for p in PROBS:
                k = _pkey(p)
                line += ([d[k], *d[k + "_band"]] if d else [None] * 3)
        fz = r["channels"]["fz_kN"]
        line += [fz.get("p1e-3_empirical"), fz.get("p1e-3_weibull"), fz.get("p1e-4_weibull")]
        body.append(line)
    return head, body


def _fmt(v, nd=0) -> str:
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return ""
    if isinstance(v, float):
        return f"{v:.{nd}f}"
    return str(v)


def write_tables(rows: list[dict], out: Path) -> None:
    """Table 5.1 and Table 4.2 formats, CSV and Markdown."""
    out = Path(out)
    head, body = table_5_1_rows(rows)
    csv = [",".join(head)] + [",".join(_fmt(v, 1) for v in line) for line in body]
    atomic_write_text(out / "table_5_1.csv", "\n".join(csv) + "\n")

    md = ["# Table 5.1 format: vertical loads on the bow visor",
          "",
          "F_Z of VALC106 eq. (7) (includes -m_v g), exceeded with probability P per wave encounter "
          "(maximum peak per encounter). Level: log-linear tail fit of the pooled runs; "
          "[band]: 90 % bootstrap.",
          "",
          "| Heading [deg] | Bow wave [m] | Speed [kn] | Hs [m] | T0 [s] | F_Z P=1e-3 [kN] | F_Z P=1e-4 [kN] | encounters |",
          "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        f = r["channels"]["fz_kN"]
        md.append(f"| {r['heading_deg']:g} | {r['bow_wave_m']:g} | {r['speed_kn']:g} | {r['hs_m']:g} | "
                  f"{r['t0_s']:g} | {f['p1e-3']:,.0f} [{f['p1e-3_band'][0]:,.0f}, {f['p1e-3_band'][1]:,.0f}] | "
                  f"{f['p1e-4']:,.0f} [{f['p1e-4_band'][0]:,.0f}, {f['p1e-4_band'][1]:,.0f}] | {r['encounters']} |")
    other = []
    for r in rows:
        for c in r["channels"]:
            if c != "fz_kN" and c not in other:
                other.append(c)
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

    # Table 4.2: encounters per 24 h (distinct heading / speed / T0; Hs does not change them)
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


# --------------------------------------------------------------------------------------------
# Figures
# --------------------------------------------------------------------------------------------
@contextmanager
def _mpl():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    figs = []
    try:
        yield plt, figs
    finally:
        for f in figs:
            plt.close(f)


def plot_exceedance(ax, peaks, label, fit=True, color=None, unit="kN"):
    """One exceedance curve: per-encounter maxima, log P vs linear load (VALC106 Figs 5.4-5.8)."""
    x, P = stats.exceedance(peaks)
    keep = P <= 0.5                                    # the upper half of the distribution
    line, = ax.semilogy(x[keep], P[keep], ".", ms=2.5, color=color, label=label)
    if fit:
        tf = stats.tail_fit_loglinear(peaks)
        pp = np.logspace(np.log10(tf.p_u), -5, 20)
        ax.semilogy(tf.level_at(pp), pp, "--", lw=1, color=line.get_color())
    return line


def write_figures(cases: Sequence[CaseSpec], rows: list[dict], out: Path) -> list[Path]:
    """All campaign figures; returns the paths written."""
    out = Path(out)
    written = []
    by_name = {r["case"]: r for r in rows}
    specs = [s for s in cases if s.name in by_name]
    runs_of = {s.name: load_case_runs(out, s) for s in specs}
    with _mpl() as (plt, figs):
        # Figs 5.4 - 5.8: exceedance per figure group
        groups: dict[str, list[CaseSpec]] = {}
        for s in specs:
            groups.setdefault(s.figure, []).append(s)
        for fig_no, members in groups.items():
            fig, axs = plt.subplots(1, 2, figsize=(11, 4.5))
            figs.append(fig)
            for s in members:
                rr = runs_of[s.name]
                if not rr:
                    continue
                for ax, ch, unit in ((axs[0], "fz_kN", "kN"), (axs[1], "opening_moment_kNm", "kNm")):
                    if ch in rr[0]["peaks"]:
                        plot_exceedance(ax, np.concatenate([d["peaks"][ch] for d in rr]),
                                        s.label, unit=unit)
            axs[0].set_xlabel("vertical visor load F_Z [kN] (eq. 7, incl. −m_v g)")
            axs[1].set_xlabel("opening moment about the hinge axis [kNm]")
            for ax in axs:
                ax.set_ylabel("exceedance probability per encounter")
                ax.set_ylim(1e-5, 1)
                ax.grid(True, which="both", alpha=0.3)
                for p in PROBS:
                    ax.axhline(p, color="0.5", lw=0.6)
            axs[0].legend(fontsize=7, loc="lower left")
            fig.suptitle(f"Exceedance per wave encounter (style of VALC106 Fig. {fig_no}); "
                         "dashed: log-linear tail fit")
            fig.tight_layout()
            p = out / f"fig_{fig_no.replace('.', '_')}.png"
            _atomic_savefig(fig, p)
            written.append(p)
        # App. 1 and App. 2 per case
        for s in specs:
            wins = load_case_windows(out, s)
            if wins:
                fig = plot_time_history(plt, wins, s)
                if fig is not None:
                    figs.append(fig)
                    p = out / f"app1_{s.name}.png"
                    _atomic_savefig(fig, p)
                    written.append(p)
                # VALC106 §4: "the highest positive load peak in every six hours long simulation
                # has been analysed more closely": one App. 1 figure per run as well
                if len(wins) > 1:
                    for run, ds in wins:
                        fig = plot_time_history(plt, [(run, ds)], s)
                        if fig is not None:
                            p = out / f"app1_{s.name}_run{run}.png"
                            _atomic_savefig(fig, p)
                            written.append(p)
                            plt.close(fig)
            if runs_of[s.name]:
                fig = plot_distributions(plt, runs_of[s.name], s, load_case_levels(out, s))
                figs.append(fig)
                p = out / f"app2_{s.name}.png"
                _atomic_savefig(fig, p)
                written.append(p)
        # Fig. 5.9 trends
        fig = plot_trends(plt, rows)
        if fig is not None:
            figs.append(fig)
            p = out / "fig_5_9.png"
            _atomic_savefig(fig, p)
            written.append(p)
    return written


def _window_arrays(ds, w):
    """Series of window ``w`` of a windows Dataset: dict channel -> 1-D array (time in s)."""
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


def highest_window(wins) -> tuple[int, dict] | None:
    """(run, series) of the window holding the largest F_Z over all runs."""
    best, best_v = None, -np.inf
    for run, ds in wins:
        nw = ds.sizes.get("window", 1)
        for w in range(nw):
            d = _window_arrays(ds, w)
            if "fz_kN" not in d:
                continue
            v = np.nanmax(d["fz_kN"])
            if v > best_v:
                best, best_v = (run, d), v
    return best


def plot_time_history(plt, wins, spec: CaseSpec):
    """VALC106 App. 1 style: wave + relative motion (upper), load components (lower)."""
    hw = highest_window(wins)
    if hw is None:
        return None
    run, d = hw
    t = d["time_s"]
    i = int(np.nanargmax(d["fz_kN"]))
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    for c, lab in (("eta_m", "wave elevation at the visor η"),
                   ("rel_motion_m", "relative motion ξr (eq. 5, without bow wave)")):
        if c in d:
            a1.plot(t, d[c], label=lab)
    a1.axhline(0, color="0.5", lw=0.6)
    a1.set_ylabel("[m]")
    a1.legend(fontsize=8, loc="upper left")
    comp = [("f_radiation_kN", "radiation: added-mass inertia + damping (eq. 9)"),
            ("f_inertia_kN", "rigid-body inertia −m_v a (eq. 8)"),
            ("buoyancy", "buoyancy: hydrostatic + Froude–Krylov (eq. 11 + 14)"),
            ("f_impact_kN", "slamming / impact (eq. 15)"),
            ("f_steady_kN", "steady flow F_st"),
            ("fz_kN", "total F_Z (eq. 7)")]
    for c, lab in comp:
        if c == "buoyancy":
            if "f_hydrostatic_kN" in d and "f_froude_krylov_kN" in d:
                a2.plot(t, d["f_hydrostatic_kN"] + d["f_froude_krylov_kN"], label=lab)
        elif c in d:
            a2.plot(t, d[c], label=lab, lw=2 if c == "fz_kN" else 1.2,
                    color="k" if c == "fz_kN" else None)
    a2.axhline(0, color="0.5", lw=0.6)
    a2.set_ylabel("vertical force [kN]")
    a2.set_xlabel("time [s]")
    a2.legend(fontsize=7, loc="upper left")
    a1.set_xlim(t[i] - 8, t[i] + 6)
    fig.suptitle(f"{spec.label}\nhighest F_Z = {d['fz_kN'][i]:,.0f} kN (run {run}, "
                 f"t = {t[i]:.2f} s), VALC106 App. 1 style", fontsize=10)
    fig.tight_layout()
    return fig


def plot_distributions(plt, runs: list[dict], spec: CaseSpec, levels: dict | None = None):
    """VALC106 App. 2 style: peak distributions (per-encounter maxima) of the wave crest and
    F_Z, with crests and troughs against Rayleigh; level distributions when the runs carry them."""
    fig, axs = plt.subplots(1, 3, figsize=(13, 4))
    pk = {k: np.concatenate([d["peaks"][k] for d in runs]) for k in runs[0]["peaks"]}
    mn = {k: np.concatenate([d["minima"][k] for d in runs if k in d.get("minima", {})])
          for k in runs[0].get("minima", {})}
    ax = axs[0]
    if "eta_m" in pk:
        x, P = stats.exceedance(pk["eta_m"])
        ax.semilogy(x, P, ".", ms=2, label="crests (max η per encounter)")
        if "eta_m" in mn and mn["eta_m"].size:
            x2, P2 = stats.exceedance(-mn["eta_m"])
            ax.semilogy(x2, P2, ".", ms=2, label="troughs (−min η)")
        a = np.linspace(0, max(x.max(), 0.1), 100)
        ax.semilogy(a, stats.rayleigh_exceedance(a, hs=spec.hs_m), "k--", label=f"Rayleigh, Hs {spec.hs_m:g} m")
        m0 = _drawn_m0(spec, len(runs))
        if m0:
            ax.semilogy(a, stats.rayleigh_exceedance(a, m0=m0), "k:",
                        label=f"Rayleigh, drawn m0 (Hs = 4 sqrt(m0) = {4 * np.sqrt(m0):.2f} m)")
        ax.set_xlabel("crest height / trough depth [m]")
        ax.set_ylim(1e-5, 1)
        ax.legend(fontsize=7)
    ax = axs[1]
    if "fz_kN" in pk:
        for d_i, d in enumerate(runs):
            x, P = stats.exceedance(d["peaks"]["fz_kN"])
            ax.semilogy(x, P, lw=0.8, label=f"run {d.get('run', d_i)}")
        ax.set_xlabel("F_Z per-encounter maximum [kN]")
        ax.set_ylim(1e-5, 1)
        ax.legend(fontsize=6, ncol=2)
    ax = axs[2]
    if "fz_kN" in pk:
        ax.hist(pk["fz_kN"], bins=80, density=True, histtype="step", label="peaks (max per encounter)")
        lv = (levels or {}).get("fz_kN")
        if lv:
            e = np.asarray(lv["edges"])
            c = np.asarray(lv["counts"], dtype=float)
            ax.stairs(c / (c.sum() * np.diff(e)), e,
                      label=f"levels (all samples, first {lv['hours']:g} h of run 0)")
        ax.set_yscale("log")
        ax.set_xlabel("F_Z [kN]")
        ax.set_ylabel("probability density [1/kN]")
        ax.legend(fontsize=7)
    for a in axs:
        a.grid(True, which="both", alpha=0.3)
    axs[0].set_ylabel("exceedance probability per encounter")
    fig.suptitle(f"{spec.label}: peak and level distributions (VALC106 App. 2 style)", fontsize=10)
    fig.tight_layout()
    return fig


def _drawn_m0(spec: CaseSpec, runs: int) -> float | None:
    """Mean variance sum(a^2)/2 of the wave components drawn for the runs (m^2)."""
    try:
        from . import seastate as ss
        from .scenario import load_scenario

        sc = load_scenario(spec.path)
        m0 = []
        for r in range(min(runs, len(sc.sea.seeds))):
            c = ss.draw_components(sc.sea.spectrum, hs=sc.sea.hs, t0=sc.sea.t0, n=sc.sea.components,
                                   seed=int(sc.sea.seeds[r]), omega_max=sc.sea.omega_max, gamma=sc.sea.gamma)
            m0.append(float(np.sum(np.asarray(c.amp) ** 2) / 2))
        return float(np.mean(m0)) if m0 else None
    except Exception:
        return None


def plot_trends(plt, rows: list[dict]):
    """VALC106 Fig. 5.9 style: F_Z at 1e-3/1e-4 against speed (head seas, T0 8 s, per Hs) and
    against Hs (15 kn, per heading), nominal bow waves of Table 4.1 (0.4/0.65/1.0 m)."""
    nominal = {10.0: 0.4, 12.0: 0.65, 15.0: 1.0}
    sel = [r for r in rows if abs(r["t0_s"] - 8.0) < 1e-9
           and abs(r["bow_wave_m"] - nominal.get(float(r["speed_kn"]), np.nan)) < 1e-9]
    if not sel:
        return None
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))

    def levels(ax, rr, xkey, label):
        """The 1e-3 and 1e-4 levels of the rows ``rr`` against ``xkey``, one colour per group."""
        rr = sorted(rr, key=lambda r: r[xkey])
        col = None
        for p, m in (("p1e-3", "o-"), ("p1e-4", "s--")):
            ln, = ax.plot([r[xkey] for r in rr], [r["channels"]["fz_kN"][p] for r in rr], m, color=col,
                          label=f"{label}, P={p[1:]}")
            col = ln.get_color()

    for hs in sorted({r["hs_m"] for r in sel if r["heading_deg"] == 180}):
        levels(a1, [r for r in sel if r["heading_deg"] == 180 and r["hs_m"] == hs], "speed_kn", f"Hs {hs:g} m")
    a1.set_xlabel("speed [kn]")
    a1.set_title("head seas, T0 8 s")
    for mu in sorted({r["heading_deg"] for r in sel}):
        levels(a2, [r for r in sel if r["heading_deg"] == mu and r["speed_kn"] == 15.0], "hs_m", f"heading {mu:g}°")
    a2.set_xlabel("Hs [m]")
    a2.set_title("15 kn, T0 8 s")
    for a in (a1, a2):
        a.set_ylabel("F_Z level [kN]")
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7)
    fig.suptitle("Speed and Hs trends of the vertical visor load (VALC106 Fig. 5.9 style)")
    fig.tight_layout()
    return fig
