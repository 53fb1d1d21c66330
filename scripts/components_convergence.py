"""Convergence of the base case's F_Z levels in the number of wave components N (issue 12 item 5).

    python scripts/components_convergence.py [--components 20 50 100 200 500 1000]
        [--discretisation valc106] [--order 1] [--hours 6] [--runs 6] [--out conv.csv]

For each N: the VALC106 base case (models/estonia/cases/01_head15_hs4.0_t8.0.toml: head seas,
15 kn, Hs 4 m, T0 8 s, locks that never fail), with ``[sea] components = N`` and the given
discretisation and order, ``runs`` runs of ``hours`` each on the case's seeds (the fast path),
then the F_Z level at P = 1e-3 and 1e-4 per encounter as the campaign gives it (the log-linear
tail fit of the pooled per-encounter maxima, :func:`visor_mj.stats.tail_fit_loglinear`) with its
90 % bootstrap band over the runs (:func:`visor_mj.stats.level_band`), Σa²/2 of the drawn
components and the wall time. One CSV row per N, written as soon as it is done (so a long study
can be read while it runs); the last column compares the 1e-4 level with that of the largest N.

Each N draws its own components from the same seeds, so the levels differ by the sampling of
the sea as well as by the discretisation: read a difference against the bootstrap band.
"""
from __future__ import annotations

import argparse
import csv
import sys
import time
from pathlib import Path

import numpy as np

from visor_mj import stats
from visor_mj.paths import ESTONIA_DIR
from visor_mj.scenario import load_scenario
from visor_mj.sim.simulate import Simulator

BASE = ESTONIA_DIR / "cases" / "01_head15_hs4.0_t8.0.toml"
FIELDS = ["components", "discretisation", "order", "runs", "hours_per_run", "encounters", "m0_components_m2",
          "fz_1e-3_kN", "fz_1e-4_kN", "fz_1e-4_lo_kN", "fz_1e-4_hi_kN", "fz_max_kN", "wall_s"]


def case(n: int, discretisation: str, order: int, hours: float, runs: int):
    sc = load_scenario(BASE)
    return sc.with_(sea={"components": int(n), "discretisation": discretisation, "order": int(order)},
                    run={"hours": float(hours), "runs": int(runs)})


def one(n, discretisation, order, hours, runs, n_boot=200):
    sc = case(n, discretisation, order, hours, runs)
    t0 = time.perf_counter()
    sim = Simulator(sc)
    peaks, m0 = [], []
    for r in range(runs):
        comps = sim.components(r)
        m0.append(comps.variance)
        res = sim.run(r, progress=False, components=comps)
        peaks.append(np.asarray(res.peaks["fz_kN"], float))
    pooled = np.concatenate(peaks)
    lv = np.atleast_1d(stats.tail_fit_loglinear(pooled).level_at(np.array([1e-3, 1e-4])))
    band = np.asarray(stats.level_band(peaks, np.array([1e-4]), n_boot=n_boot, seed=0)).reshape(-1, 2)[0]
    return {"components": n, "discretisation": discretisation, "order": order, "runs": runs,
            "hours_per_run": hours, "encounters": int(pooled.size), "m0_components_m2": float(np.mean(m0)),
            "fz_1e-3_kN": float(lv[0]), "fz_1e-4_kN": float(lv[1]),
            "fz_1e-4_lo_kN": float(band[0]), "fz_1e-4_hi_kN": float(band[1]),
            "fz_max_kN": float(pooled.max()), "wall_s": time.perf_counter() - t0}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--components", type=int, nargs="+", default=[20, 50, 100, 200, 500, 1000])
    ap.add_argument("--discretisation", default="valc106", choices=("valc106", "equal_energy", "fine"))
    ap.add_argument("--order", type=int, default=1, choices=(1, 2))
    ap.add_argument("--hours", type=float, default=6.0, help="hours per run (default 6: the 36 h base case)")
    ap.add_argument("--runs", type=int, default=6)
    ap.add_argument("--out", type=Path, default=None, help="CSV file (rows appended as they finish)")
    a = ap.parse_args(argv)
    rows = []
    w = None
    fh = None
    if a.out is not None:
        new = not a.out.exists()
        fh = a.out.open("a", newline="")
        w = csv.DictWriter(fh, FIELDS + ["vs_largest_N"])
        if new:
            w.writeheader()
    print(" ".join(f"{f:>14s}" for f in ["N", "1e-3 kN", "1e-4 kN", "band lo", "band hi", "m0 m2", "wall s"]))
    for n in a.components:
        row = one(n, a.discretisation, a.order, a.hours, a.runs)
        rows.append(row)
        print(" ".join(f"{v:14.4g}" for v in [n, row["fz_1e-3_kN"], row["fz_1e-4_kN"], row["fz_1e-4_lo_kN"],
                                                row["fz_1e-4_hi_kN"], row["m0_components_m2"], row["wall_s"]]),
              flush=True)
        if w is not None:
            w.writerow({**row, "vs_largest_N": ""})
            fh.flush()
    ref = max(rows, key=lambda r: r["components"])["fz_1e-4_kN"]
    print(f"1e-4 level against N = {max(a.components)} ({a.discretisation}, order {a.order}):")
    for r in rows:
        print(f"  N = {r['components']:5d}: {r['fz_1e-4_kN']:8.1f} kN  ({100 * (r['fz_1e-4_kN'] / ref - 1):+.1f} %)")
    if fh is not None:
        fh.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
