"""``visor-mj failure SCENARIO --seeds N --out DIR``: the failure sequence over seeds (issue 17)."""
from __future__ import annotations

import csv
import io
import json
import sys
from pathlib import Path

from ..errors import VisorInputError
from ..fileio import atomic_write_text, output_folder
from .helpfmt import RawDescriptionDefaultsHelpFormatter
from .physics import add_physics_options, apply_load_model

DESCRIPTION = """\
Simulate SCENARIO.toml with the failure model ([visor] lock_model = "compliant", set by this
command) on N seeds: the rigid lock model far from the lock capacities, and around every failure
event the compliant MuJoCo model at a small time step: each lock a tension-only spring that fails
at its capacity, the dynamic redistribution to the others, the load on the opening visor from its
own pose, the hinges (hinge_capacity_each_kN), contact with the hull and the bow ramp. The load
model is the scenario's ([visor] load_model, or its [physics] preset; --preset and --load-model
override them): the accident condition models/estonia/cases/failure_bow15_hs4.toml uses the bow
model with its corrections (preset "physical").

Writes to DIR: events.csv (every seed's event log in time order: lock, hinge, ramp lock and the
visor's loss, with time, force and state), failure_seed<S>.nc (each seed's failure windows at
1 ms: lock, hinge, ramp-lock, seat and contact forces, opening and ramp angles), summary.json (the
distribution over the seeds of the time to the first lock failure, of the order of the failures
and of the time from the first failure to the visor's loss; each seed's metadata), and prints the
summary. The seeds are S, S+1, ..., S+N-1.
"""


def register(subparsers) -> None:
    p = subparsers.add_parser("failure", help="the failure sequence over seeds (compliant locks, hinges, ramp)",
                              description=DESCRIPTION, formatter_class=RawDescriptionDefaultsHelpFormatter)
    p.add_argument("scenario", type=Path, metavar="SCENARIO.toml", help="scenario TOML file")
    p.add_argument("--seeds", type=int, default=4, metavar="N", help="number of seeds")
    p.add_argument("--first-seed", type=int, default=None, metavar="S",
                   help="the first seed (default: the scenario's first sea.seeds)")
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder (created if missing)")
    p.add_argument("--hours", type=float, default=None,
                   help="hours per seed to look for a failure (default: the scenario's run.hours)")
    p.add_argument("--method", choices=("fast", "exact"), default=None,
                   help="the rigid path far from failure (default: the scenario's run.method)")
    p.add_argument("--post-s", type=float, default=60.0, metavar="S",
                   help="seconds simulated after the last lock has failed, unless the visor is lost first")
    add_physics_options(p)
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=main)


EVENT_COLUMNS = ("seed", "time_s", "element", "kind", "state", "force_kN")


def _fmt(x, unit="s"):
    return "-" if x is None else f"{x:.2f} {unit}"


def summary_text(summ: dict) -> str:
    """The printed summary (one line per seed, then the distributions)."""
    lines = [f"{'seed':>6}  {'first lock failure':>18}  {'first lock':<15} {'first failure':<16} "
             f"{'lost after':>11}  order (+: the same step)"]
    for r in summ["runs"]:
        lines.append(f"{r['seed']:>6}  {_fmt(r['first_failure_s']):>18}  {str(r['first_lock'] or '-'):<15} "
                     f"{str(r.get('first_element') or '-'):<16} {_fmt(r['lost_after_s']):>11}  {r['order']}")
    a = summ["time_to_first_failure_s"]
    b = summ["first_to_loss_s"]
    lines.append(f"time to the first lock failure: {a['n']} of {summ['n_runs']} seed(s) failed"
                 + (f"; median {a['median']:.1f} s, range {a['min']:.1f}-{a['max']:.1f} s" if a["n"] else ""))
    lines.append(f"first failure (any element) to the visor's loss: {b['n']} seed(s) lost the visor"
                 + (f"; median {b['median']:.2f} s, range {b['min']:.2f}-{b['max']:.2f} s" if b["n"] else ""))
    if summ.get("first_elements"):
        lines.append("first to fail: " + "; ".join(f"{k} ({v})" for k, v in summ["first_elements"].items()))
    lines.append("order of the failures: " + "; ".join(f"{k} ({v})" for k, v in summ["orders"].items()))
    if summ.get("load_model"):
        lines.append(f"load model: {summ['load_model']}")
    return "\n".join(lines)


def main(args) -> int:
    from tqdm import tqdm

    from ..errors import require_positive
    from ..scenario import load_scenario
    from ..sim import Simulator
    from ..sim.failure import failure_summary

    if isinstance(args.seeds, bool) or args.seeds < 1:
        raise VisorInputError(f"--seeds must be an integer >= 1, got {args.seeds}")
    require_positive("--post-s", args.post_s)
    sc = apply_load_model(load_scenario(args.scenario, preset=getattr(args, "preset", None)), args)
    if not sc.visor.lock_failure:
        raise VisorInputError(f"{args.scenario.name}: [visor] lock_failure = false, so nothing can fail; "
                              "set lock_failure = true")
    s0 = sc.sea.seeds[0] if args.first_seed is None else int(args.first_seed)
    seeds = tuple(s0 + i for i in range(args.seeds))
    run = {"runs": len(seeds)}
    if args.hours is not None:
        run["hours"] = require_positive("--hours", args.hours)
    if args.method is not None:
        run["method"] = args.method
    sc = sc.with_(sea={"seeds": seeds}, run=run, visor={"lock_model": "compliant"})
    sim = Simulator(sc, post_failure_s=args.post_s)
    results = []
    with output_folder(args.out) as out:
        for i in tqdm(range(len(seeds)), desc=f"{sc.name} failure", unit="seed", disable=args.quiet,
                      file=sys.stderr):
            res = sim.run(i, progress=False)
            results.append(res)
            if res.failure is not None:
                from ..fileio import write_netcdf
                write_netcdf(res.failure, out / f"failure_seed{seeds[i]}.nc")
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(EVENT_COLUMNS)
        for s, res in zip(seeds, results):
            for e in res.events:
                w.writerow([s, f"{e['time_s']:.4f}", e["lock"], e.get("kind", "lock"), e.get("state", "failed"),
                            f"{e['force_kN']:.1f}"])
        atomic_write_text(out / "events.csv", buf.getvalue())
        summ = failure_summary(results)
        v = sc.visor
        summ["load_model"] = (f"{v.load_model} (impact {v.impact}, froude_krylov {v.froude_krylov}; preset "
                              f"{sc.physics.preset}; sea: {sc.sea.components} components, order {sc.sea.order}; "
                              f"swell-up {sc.ship.swell_up})")
        keep = ("seed", "hours", "first_failure_s", "failed_at_s", "visor_lost_at_s", "simulated_s", "failure_windows",
                "failure_dt_s", "failure_load_dt_s", "lock_damping_ratio", "lock_mode_rad_s", "failure_wall_s",
                "failure_simulated_s", "wall_s", "versions")
        doc = {"scenario": sc.to_dict(), "seeds": list(seeds), "summary": summ,
               "runs": [{"events": r.events, "metadata": {k: r.metadata.get(k) for k in keep}} for r in results]}
        atomic_write_text(out / "summary.json", json.dumps(doc, indent=2, default=float) + "\n")
    print(summary_text(summ))
    print(f"wrote {len(results)} seed(s) to {out}", file=sys.stderr)
    return 0
