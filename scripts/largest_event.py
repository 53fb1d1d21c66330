#!/usr/bin/env python
"""The load history of the largest F_Z event of a scenario (VALC106 §5 pattern, issue 5).

Runs every run of the scenario on the fast path (the base case: 6 x 6 h, about 10 s), takes the
largest F_Z peak over the stored windows and prints its rise times (10 % to 90 %, from the last
dry-visor sample before the peak) for F_Z and for the impact term, and the terms at the maximum.

    python scripts/largest_event.py [SCENARIO.toml]
"""
from __future__ import annotations

import argparse
import sys

import numpy as np

from visor_mj.stats import rise_time


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario", nargs="?", help="scenario TOML (default: the VALC106 base case)")
    args = ap.parse_args(argv)
    from visor_mj.scenario import default_scenario, load_scenario
    from visor_mj.sim.simulate import Simulator

    sc = load_scenario(args.scenario) if args.scenario else default_scenario()
    sim = Simulator(sc)
    best = None
    for run in range(sc.run.runs):
        r = sim.run(run, "fast", progress=False)
        for k in range(r.windows.sizes["window"]):
            w = r.windows.isel(window=k)
            m = float(np.nanmax(w.fz_kN.values))
            if best is None or m > best[0]:
                best = (m, run, w)
    m, run, w = best
    t, fz, imp = w.time_s.values, w.fz_kN.values, w.f_impact_kN.values
    i = int(np.nanargmax(fz))
    j0 = int(np.flatnonzero(w.f_hydrostatic_kN.values[:i] == 0)[-1])   # last dry-visor sample
    k = j0 + int(np.argmax(imp[j0:i + 1]))
    buoy = w.f_hydrostatic_kN.values[i] + w.f_froude_krylov_kN.values[i]
    print(f"{sc.name}: largest F_Z {m:.0f} kN in run {run} at t = {t[i]:.2f} s (first wetting {t[j0]:.2f} s)")
    print(f"  rise 10-90 %: F_Z {rise_time(t, fz, j0, i):.2f} s, impact term {rise_time(t, imp, j0, k):.2f} s "
          f"(impact peak {imp[k]:.0f} kN)")
    print(f"  at the maximum: impact {imp[i]:.0f} kN, buoyancy (hydrostatic + Froude-Krylov) {buoy:.0f} kN, "
          f"radiation {w.f_radiation_kN.values[i]:.0f} kN")
    return 0


if __name__ == "__main__":
    sys.exit(main())
