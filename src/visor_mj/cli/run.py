"""``visor-mj run SCENARIO.toml --out DIR``: simulate every run of a scenario and write the results."""
from __future__ import annotations

import json
import os
import sys
from pathlib import Path

from ..errors import VisorInputError
from ..fileio import atomic_path, atomic_write_text
from .helpfmt import RawDescriptionDefaultsHelpFormatter

DESCRIPTION = """\
Simulate a scenario (TOML, schema in visor_mj.scenario) with the MuJoCo hull-visor-lock model:
the eq. (7) visor load of VALC106 plus the hinge, lock and seat reactions and the opening moment.
Writes to DIR, per run i: peaks_run<i>.npz (per-encounter maxima and minima of every channel),
windows_run<i>.nc (NetCDF, ±window_s around the largest F_Z peaks), series_run<i>.nc (whole run,
only with output.full_series = true); and summary.json (events, metadata, versions).
"""


def register(subparsers):
    p = subparsers.add_parser("run", help="simulate a scenario file (visor loads, hinge and lock forces)",
                              description=DESCRIPTION, formatter_class=RawDescriptionDefaultsHelpFormatter)
    p.add_argument("scenario", help="scenario TOML file")
    p.add_argument("--out", required=True, help="output folder (created if missing)")
    p.add_argument("--method", choices=("fast", "exact"), default=None, help="override run.method (default: the scenario's)")
    p.add_argument("--runs", type=int, default=None, help="simulate only the first N runs (default: all the scenario's runs)")
    p.add_argument("--hours", type=float, default=None, help="override run.hours, hours per run (default: the scenario's)")
    p.add_argument("--workers", type=int, default=1, metavar="N",
                   help="simulate the runs on N worker processes forked from one prepared simulator "
                        "(threads on other systems than Linux); same results bit for bit (default 1)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=main)
    return p


def _prepare_out(path) -> Path:
    out = Path(path)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise VisorInputError(f"--out: cannot create folder {out} ({exc.strerror})") from None
    if not os.access(out, os.W_OK):
        raise VisorInputError(f"--out: folder {out} is not writable")
    return out


def _write_nc(ds, path: Path):
    """NetCDF via h5netcdf (needs h5py); netCDF3 via scipy if h5py is missing. Atomic (fileio)."""
    with atomic_path(path) as tmp:
        try:
            ds.to_netcdf(tmp, engine="h5netcdf")
        except ImportError:
            print("visor-mj: h5py not installed; writing NetCDF3 with scipy (pip install h5py for NetCDF4)",
                  file=sys.stderr)
            ds.to_netcdf(tmp, engine="scipy")


def main(args) -> int:
    import numpy as np
    from tqdm import tqdm

    from ..scenario import load_scenario
    from ..sim import Simulator

    sc = load_scenario(args.scenario)
    if args.hours is not None:
        sc = sc.with_(run={"hours": args.hours})
    if args.method is not None:
        sc = sc.with_(run={"method": args.method})
    nruns = sc.run.runs if args.runs is None else args.runs
    if not 1 <= nruns <= sc.run.runs:
        raise VisorInputError(f"--runs must be between 1 and {sc.run.runs}, got {nruns}")
    if isinstance(args.workers, bool) or args.workers < 1:
        raise VisorInputError(f"--workers must be an integer >= 1, got {args.workers}")
    out = _prepare_out(args.out)
    sim = Simulator(sc)
    summary = {"scenario": sc.to_dict(), "runs": []}
    progress = not args.no_progress
    if args.workers == 1 or nruns == 1:
        results = ((i, sim.run(i, progress=progress))
                   for i in tqdm(range(nruns), desc=f"{sc.name}", unit="run", disable=not progress, file=sys.stderr))
    else:
        from ..campaign import simulate_runs
        results = simulate_runs(sc, range(nruns), workers=args.workers, progress=progress, simulator=sim)
    for i, res in results:
        with atomic_path(out / f"peaks_run{i}.npz") as tmp:
            np.savez_compressed(tmp, peak_times_s=res.peak_times_s,
                                **{f"max_{k}": v for k, v in res.peaks.items()},
                                **{f"min_{k}": v for k, v in res.minima.items()})
        win = res.windows.assign_attrs(mujoco=res.metadata["versions"]["mujoco"],      # seed, run: set by the simulation
                                       visor_mj=res.metadata["versions"]["visor_mj"])
        _write_nc(win, out / f"windows_run{i}.nc")
        if res.series is not None:
            _write_nc(res.series, out / f"series_run{i}.nc")
        meta = {k: v for k, v in res.metadata.items() if k != "scenario"}
        fz = res.peaks["fz_kN"]
        meta["fz_max_kN"] = float(fz.max()) if fz.size else None
        summary["runs"].append({"run": i, "events": res.events, "metadata": meta})
        print(f"run {i}: seed {meta['seed']}, {meta['n_encounters']} encounters, max F_Z "
              f"{meta['fz_max_kN']:.0f} kN, {len(res.events)} event(s), {meta['wall_s']:.1f} s", file=sys.stderr)
    atomic_write_text(out / "summary.json", json.dumps(summary, indent=2, default=float) + "\n")
    print(f"wrote {nruns} run(s) to {out}")
    return 0
