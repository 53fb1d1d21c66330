#!/usr/bin/env python
"""The VALC106 and bow load models side by side (issue 18, deliverables 3, 5, 6, 7; acceptance).

For the base case (head seas, 15 kn, Hs 4 m, T0 8 s) and the bow-seas case (150 deg, 15 kn, Hs 4 m:
the accident estimate), 6 x 6 h on the fast path, seeds 11-16, each load model:

- F_Z at P = 1e-3 and 1e-4 per encounter (the Table 5.1 estimator: log-linear tail of the pooled
  per-encounter maxima), the opening moment, the hinge force, each lock and the seat at 1e-4;
- F_x/F_z (horizontal over vertical hydrodynamic force, at the time of the F_Z maximum) at the ten
  largest events, with and without the orbital velocity in the relative flow;
- the 10-90 % rise time of F_Z and of the impact term at the largest event;
- (``--hinge``) the sensitivity of the 1e-4 opening moment and lock forces to the hinge position,
  +-1 m in x and in z, for the bow model.

    python scripts/compare_load_models.py [--hours 6] [--runs 6] [--hinge] [--json FILE]

Prints Markdown tables. Nothing is calibrated here: the models are as shipped.
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

from visor_mj.stats import rise_time

CASES = {
    "base 180 deg": {"ship": {"heading_deg": 180.0}},
    "bow seas 150 deg": {"ship": {"heading_deg": 150.0}},
}
#: (label, [visor] keys) of each model compared
MODELS = [
    ("valc106", {}),
    ("bow, valc106 hinges", {"load_model": "bow", "attachments": "valc106"}),
    ("bow, calm-water flow", {"load_model": "bow", "orbital_flow": False}),
    ("bow", {"load_model": "bow"}),
    ("bow + impact on entry", {"load_model": "bow", "impact": "entry"}),
    ("bow + incident wave once", {"load_model": "bow", "froude_krylov": "consistent"}),
    ("physical (bow + both)", {"load_model": "bow", "impact": "entry", "froude_krylov": "consistent"}),
]
P = (1e-3, 1e-4)



def levels(pooled):
    from visor_mj import stats

    return [float(v) for v in np.atleast_1d(stats.tail_fit_loglinear(pooled).level_at(np.array(P)))]


def run_case(sc, hours, runs):
    """Levels, the ten largest events and the rise times of one scenario."""
    from visor_mj.sim import Simulator

    sim = Simulator(sc)
    peaks, at_peak, best = [], [], None
    for r in range(runs):
        res = sim.run(r, "fast", progress=False, hours=hours)
        peaks.append(res.peaks)
        at_peak.append(res.at_fz_peak)
        for k in range(res.windows.sizes["window"]):
            w = res.windows.isel(window=k)
            m = float(np.nanmax(w.fz_kN.values))
            if best is None or m > best[0]:
                best = (m, w)
    chans = ["fz_kN", "opening_moment_kNm", "hinge_fx_kN", "hinge_fz_kN", "lock_atlantic_kN",
             "lock_side_port_kN", "seat_kN", "fx_kN"]
    out = {"levels": {c: levels(np.concatenate([p[c] for p in peaks])) for c in chans}}
    ap = {c: np.concatenate([a[c] for a in at_peak]) for c in ("fz_kN", "fx_kN", "hydro_fz_kN", "rel_motion_m",
                                                                 "draught_m", "opening_moment_kNm")}
    top = np.argsort(ap["fz_kN"])[::-1][:10]
    ratio = ap["fx_kN"][top] / ap["hydro_fz_kN"][top]
    out["top10"] = {"fz_kN": ap["fz_kN"][top].tolist(), "fx_over_fz": ratio.tolist(),
                    "rel_motion_m": ap["rel_motion_m"][top].tolist(), "draught_m": ap["draught_m"][top].tolist(),
                    "opening_moment_kNm": ap["opening_moment_kNm"][top].tolist()}
    m, w = best
    t, fz, imp = w.time_s.values, w.fz_kN.values, w.f_impact_kN.values
    i = int(np.nanargmax(fz))
    j0 = int(np.flatnonzero(w.f_hydrostatic_kN.values[:i] == 0)[-1])
    k = j0 + int(np.argmax(imp[j0:i + 1]))
    out["largest"] = {"fz_kN": m, "rise_fz_s": rise_time(t, fz, j0, i), "rise_impact_s": rise_time(t, imp, j0, k),
                      "fx_over_fz": float(w.fx_kN.values[i] / w.hydro_fz_kN.values[i]),
                      "impact_kN": float(imp[k])}
    return out


def hinge_file(dx, dz, folder):
    """The shipped attachment data with the hinge moved by (dx, dz) m."""
    import tomllib

    from visor_mj.visor import ATTACHMENTS_TOML

    text = ATTACHMENTS_TOML.read_text()
    raw = tomllib.loads(text)
    x, z = raw["hinges"]["x_m"]["value"], raw["hinges"]["z_m"]["value"]
    text = text.replace(f"x_m = {{ value = {x!r},", f"x_m = {{ value = {x + dx!r},", 1)
    text = text.replace(f"z_m = {{ value = {z!r},", f"z_m = {{ value = {z + dz!r},", 1)
    p = Path(folder) / f"hinge_{dx:+g}_{dz:+g}.toml"
    p.write_text(text)
    return str(p)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--hours", type=float, default=6.0, help="hours per run (default 6)")
    ap.add_argument("--runs", type=int, default=6, help="runs per case (default 6, seeds 11-16)")
    ap.add_argument("--hinge", action="store_true", help="also the hinge-position sensitivity (bow model)")
    ap.add_argument("--json", type=Path, default=None, help="write every number to this JSON file")
    ap.add_argument("--hinge-scan", action="store_true",
                    help="also the bow model's base case with the hinge at x = 134.65 .. 140.25 m (the sign change)")
    ap.add_argument("--only", nargs="+", default=None, metavar="MODEL",
                    help="only these models (labels as in the tables; default: all)")
    args = ap.parse_args(argv)
    from visor_mj.scenario import default_scenario

    # the locked statistics, as the campaign cases: locks report their forces and never fail
    base = default_scenario().with_(run={"hours": args.hours}, visor={"lock_failure": False})
    res = {}
    for case, upd in CASES.items():
        for label, visor in MODELS:
            if args.only and label not in args.only:
                continue
            sc = base.with_(name=case, ship=upd["ship"], visor=visor)
            print(f"{case}: {label} ...", file=sys.stderr)
            res[(case, label)] = run_case(sc, args.hours, args.runs)
    print(f"\n## Levels ({args.runs} x {args.hours:g} h per case, fast path)\n")
    print("| case | model | F_Z 1e-3 [kN] | F_Z 1e-4 [kN] | opening moment 1e-4 [kNm] | hinge F_x 1e-4 [kN] | "
          "hinge F_z 1e-4 [kN] | Atlantic lock 1e-4 [kN] | side lock 1e-4 [kN] | seat 1e-4 [kN] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for (case, label), r in res.items():
        lv = r["levels"]
        print(f"| {case} | {label} | {lv['fz_kN'][0]:,.0f} | {lv['fz_kN'][1]:,.0f} | "
              f"{lv['opening_moment_kNm'][1]:,.0f} | {lv['hinge_fx_kN'][1]:,.0f} | {lv['hinge_fz_kN'][1]:,.0f} | "
              f"{lv['lock_atlantic_kN'][1]:,.0f} | {lv['lock_side_port_kN'][1]:,.0f} | {lv['seat_kN'][1]:,.0f} |")
    print("\n## The ten largest events and the largest one\n")
    print("| case | model | F_x/F_z (10 largest: median, range) | relative motion [m] | water level [m] | "
          "largest F_Z [kN] | rise F_Z [s] | rise impact [s] | F_x/F_z at the peak |")
    print("|---|---|---|---|---|---|---|---|---|")
    for (case, label), r in res.items():
        t, big = r["top10"], r["largest"]
        q = np.asarray(t["fx_over_fz"])
        print(f"| {case} | {label} | {np.median(q):.2f} ({q.min():.2f} .. {q.max():.2f}) | "
              f"{min(t['rel_motion_m']):.2f} .. {max(t['rel_motion_m']):.2f} | "
              f"{min(t['draught_m']):.2f} .. {max(t['draught_m']):.2f} | {big['fz_kN']:,.0f} | "
              f"{big['rise_fz_s']:.2f} | {big['rise_impact_s']:.2f} | {big['fx_over_fz']:.2f} |")
    print("\n## Why F_x/F_z: the direction of the wetted visor surface\n")
    print("The pressure forces act along the area-weighted inward normal of the wetted panels, "
          "∫(−n)dS (the Froude-Krylov integral of PressureTable):\n")
    print("| water level d [m] | ∫(−n_x)dS [m²] | ∫(−n_z)dS [m²] | ratio x/z |")
    print("|---|---|---|---|")
    from visor_mj.loads import PressureTable
    from visor_mj.visor import load_tables, visor_mesh

    t = load_tables()
    pt = PressureTable.from_mesh(visor_mesh(), t.z_low, t.z_top)
    for d in (9.0, 10.0, 11.0, 12.0, 13.0, 14.0):
        f = pt.at(np.array([d]))["fk_force"][0]
        print(f"| {d:g} | {f[0]:.1f} | {f[2]:.1f} | {f[0] / f[2]:.2f} |")
    if args.hinge:
        print("\n## Hinge position (bow model, base case and bow seas): levels at P = 1e-4\n")
        print("| case | hinge moved | opening moment [kNm] | Atlantic lock [kN] | side lock [kN] | seat [kN] |")
        print("|---|---|---|---|---|---|")
        with tempfile.TemporaryDirectory() as tmp:
            for case, upd in CASES.items():
                for dx, dz in ((0, 0), (-1, 0), (1, 0), (0, -1), (0, 1)):
                    sc = base.with_(name=case, ship=upd["ship"],
                                    visor={"load_model": "bow", "attachments": hinge_file(dx, dz, tmp),
                                           "lock_failure": False})
                    print(f"{case}: hinge {dx:+d}, {dz:+d} ...", file=sys.stderr)
                    r = run_case(sc, args.hours, args.runs)
                    res[(case, f"hinge {dx:+d} {dz:+d}")] = r
                    lv = r["levels"]
                    print(f"| {case} | x {dx:+d} m, z {dz:+d} m | {lv['opening_moment_kNm'][1]:,.0f} | "
                          f"{lv['lock_atlantic_kN'][1]:,.0f} | {lv['lock_side_port_kN'][1]:,.0f} | "
                          f"{lv['seat_kN'][1]:,.0f} |", flush=True)
    if args.hinge_scan:
        print("\n## Hinge station (bow model, base case, hinges at z = 14.3 m)\n")
        print("| hinge x [m] | opening moment 1e-4 [kNm] | Atlantic lock 1e-4 [kN] | side lock 1e-4 [kN] | "
              "moment at the 10 largest F_Z [kNm] |")
        print("|---|---|---|---|---|")
        with tempfile.TemporaryDirectory() as tmp:
            for dx in (-5.6, -4.0, -3.0, -2.0, 0.0):
                sc = base.with_(name="base", visor={"load_model": "bow", "attachments": hinge_file(dx, 0, tmp)})
                print(f"hinge x {140.25 + dx:.2f} ...", file=sys.stderr)
                r = run_case(sc, args.hours, args.runs)
                res[("base 180 deg", f"hinge scan {dx:+g}")] = r
                lv, mo = r["levels"], np.asarray(r["top10"]["opening_moment_kNm"])
                print(f"| {140.25 + dx:.2f} | {lv['opening_moment_kNm'][1]:,.0f} | {lv['lock_atlantic_kN'][1]:,.0f} | "
                      f"{lv['lock_side_port_kN'][1]:,.0f} | {mo.min():,.0f} .. {mo.max():,.0f} |", flush=True)
    if args.json:
        args.json.write_text(json.dumps({f"{c} | {m}": v for (c, m), v in res.items()}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
