"""``visor-mj run SCENARIO.toml --out DIR``: simulate every run of a scenario and write the results."""
from __future__ import annotations

import json
import re
import sys
from pathlib import Path

from ..errors import VisorInputError
from ..fileio import atomic_path, atomic_write_text, output_folder, write_netcdf
from .helpfmt import RawDescriptionDefaultsHelpFormatter
from .physics import add_physics_options, apply_load_model

DESCRIPTION = """\
Simulate a scenario (TOML, schema in visor_mj.scenario) with the MuJoCo hull-visor-lock model:
the eq. (7) visor load of VALC106 plus the hinge, lock and seat reactions and the opening moment.
Writes to DIR, per run i: peaks_run<i>.npz (per-encounter maxima and minima of every channel),
windows_run<i>.nc (NetCDF, ±window_s around the largest F_Z peaks), series_run<i>.nc (whole run,
only with output.full_series = true); and summary.json (events, metadata, versions), rewritten
after each run. Run again into the same folder to resume: the runs already there are kept. A folder
that holds another scenario's output is refused.
"""


def register(subparsers):
    from ..scenario import scenario_schema

    p = subparsers.add_parser("run", help="simulate a scenario file (visor loads, hinge and lock forces)",
                              description=DESCRIPTION, formatter_class=RawDescriptionDefaultsHelpFormatter,
                              epilog="Scenario file schema (every key optional; the defaults shown):\n\n"
                                     + scenario_schema())
    p.add_argument("scenario", help="scenario TOML file")
    p.add_argument("--out", required=True, help="output folder (created if missing)")
    p.add_argument("--method", choices=("fast", "exact"), default=None,
                   help="override run.method (default: the scenario's)")
    p.add_argument("--runs", type=int, default=None,
                   help="simulate only the first N runs (default: all the scenario's runs)")
    p.add_argument("--hours", type=float, default=None,
                   help="override run.hours, hours per run (default: the scenario's)")
    p.add_argument("--workers", type=int, default=1, metavar="N",
                   help="simulate the runs on N worker processes forked from one prepared simulator "
                        "(threads on other systems than Linux); same results bit for bit (default 1)")
    add_physics_options(p)
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=main)
    return p


#: File names that ``run`` writes into its folder (``{i}`` = the 0-based run index).
RUN_FILES = ("peaks_run{i}.npz", "windows_run{i}.nc", "series_run{i}.nc")
SUMMARY = "summary.json"


def _comparable(scenario_dict: dict) -> dict:
    """The scenario as recorded in summary.json, less where it was read from."""
    d = json.loads(json.dumps(scenario_dict, default=float))
    d.pop("source", None)
    return d


def _existing_runs(out: Path, scenario_dict: dict) -> dict:
    """Runs of this scenario already in ``out`` (resume), {index: summary entry}.

    A folder that holds the output of another scenario, or run files without a summary.json (an
    output not written by this version, or a folder edited by hand), is refused with a one-line
    error, so that no stale file ends up beside a new summary.
    """
    pattern = re.compile(r"(peaks|windows|series)_run\d+\.(npz|nc)")
    files = sorted(p.name for p in out.glob("*_run*.*") if pattern.fullmatch(p.name))
    sfile = out / SUMMARY
    if not sfile.exists():
        if files:
            raise VisorInputError(f"--out {out} holds run files ({files[0]}, ...) but no {SUMMARY}: "
                                  "choose an empty folder or remove them")
        return {}
    try:
        old = json.loads(sfile.read_text())
        old_sc, old_runs = old["scenario"], old["runs"]
    except (OSError, ValueError, KeyError, TypeError):
        raise VisorInputError(f"--out {out}: {SUMMARY} is not a visor-mj run summary; choose another folder") from None
    if _comparable(old_sc) != _comparable(scenario_dict):
        raise VisorInputError(f"--out {out} holds the output of another scenario ({old_sc.get('name')!r}, "
                              "or other settings); choose another folder or remove it")
    done = {}
    for entry in old_runs:
        i = int(entry["run"])
        have = [(out / f.format(i=i)).exists() for f in RUN_FILES[:2]]
        if all(have):
            done[i] = entry
    return done


def _write_run(out: Path, i: int, res) -> dict:
    """Write the files of run ``i``; return its summary entry."""
    import numpy as np

    with atomic_path(out / f"peaks_run{i}.npz") as tmp:
        with open(tmp, "wb") as f:
            np.savez_compressed(f, peak_times_s=res.peak_times_s,
                                **{f"max_{k}": v for k, v in res.peaks.items()},
                                **{f"min_{k}": v for k, v in res.minima.items()})
    win = res.windows.assign_attrs(mujoco=res.metadata["versions"]["mujoco"],      # seed, run: set by the simulation
                                   visor_mj=res.metadata["versions"]["visor_mj"])
    write_netcdf(win, out / f"windows_run{i}.nc")
    if res.series is not None:
        write_netcdf(res.series, out / f"series_run{i}.nc")
    meta = {k: v for k, v in res.metadata.items() if k != "scenario"}
    fz = res.peaks["fz_kN"]
    meta["fz_max_kN"] = float(fz.max()) if fz.size else None
    return {"run": i, "events": res.events, "metadata": meta}


def _write_summary(out: Path, scenario_dict: dict, entries: dict) -> None:
    summary = {"scenario": scenario_dict, "runs": [entries[i] for i in sorted(entries)]}
    atomic_write_text(out / SUMMARY, json.dumps(summary, indent=2, default=float) + "\n")


def main(args) -> int:
    from tqdm import tqdm

    from ..scenario import load_scenario
    from ..sim import Simulator

    sc = apply_load_model(load_scenario(args.scenario, preset=args.preset), args)
    if args.hours is not None:
        sc = sc.with_(run={"hours": args.hours})
    if args.method is not None:
        sc = sc.with_(run={"method": args.method})
    nruns = sc.run.runs if args.runs is None else args.runs
    if not 1 <= nruns <= sc.run.runs:
        raise VisorInputError(f"--runs must be between 1 and {sc.run.runs}, got {nruns}")
    if isinstance(args.workers, bool) or args.workers < 1:
        raise VisorInputError(f"--workers must be an integer >= 1, got {args.workers}")
    sdict = sc.to_dict()
    out_path = Path(args.out)
    done = _existing_runs(out_path, sdict) if out_path.is_dir() else {}
    todo = [i for i in range(nruns) if i not in done]
    sim = Simulator(sc) if todo else None        # every input is checked before a file is written
    progress = not args.no_progress
    with output_folder(out_path, keep=lambda f: (f / SUMMARY).exists()) as out:
        if done:
            print(f"{out}: {len(done)} run(s) of this scenario already there; "
                  f"{len(todo)} to simulate", file=sys.stderr)
        if args.workers == 1 or len(todo) <= 1:
            results = ((i, sim.run(i, progress=progress))
                       for i in tqdm(todo, desc=f"{sc.name}", unit="run", disable=not progress, file=sys.stderr))
        else:
            from ..campaign import simulate_runs
            results = simulate_runs(sc, todo, workers=args.workers, progress=progress, simulator=sim)
        entries = dict(done)
        for i, res in results:
            entries[i] = entry = _write_run(out, i, res)
            _write_summary(out, sdict, entries)
            meta = entry["metadata"]
            fz = "no encounter" if meta["fz_max_kN"] is None else f"max F_Z {meta['fz_max_kN']:.0f} kN"
            print(f"run {i}: seed {meta['seed']}, {meta['n_encounters']} encounters, {fz}, "
                  f"{len(res.events)} event(s), {meta['wall_s']:.1f} s", file=sys.stderr)
        if not todo:
            _write_summary(out, sdict, entries)
    print(f"wrote {len(entries)} run(s) to {out}")
    return 0
