#!/usr/bin/env python
"""Regenerate the visor-as-part-of-the-bow tables (visor-mj issue 18, deliverable 1).

    OMP_NUM_THREADS=2 python scripts/make_bow_tables.py             # table + checks (~20 min, 2 cores)
    OMP_NUM_THREADS=2 python scripts/make_bow_tables.py --no-checks # the table only (~5 min)
    OMP_NUM_THREADS=2 python scripts/make_bow_tables.py --coarse --out /tmp/bow   # quick coarse table

Writes models/estonia/visor_bow_hydro.csv and visor_bow_hydro_provenance.json (see
visor_mj.bow_bem). The checks recorded in the provenance:

- ``convergence``: the visor coefficients at d = 8, 11, 14 m with bow panel sizes 1.2, 0.85, 0.6
  (the table) and 0.45 m;
- ``lid``: d = 12 m without a lid, with the table's lid and with a lid of half its panel size;
- ``frequency_sweep``: d = 12 m, 0.15-0.30 Hz (h = 0.85 m), smoothness across the first
  irregular frequency of the ship (~0.23 Hz);
- ``trim``: d = 12 m with the pitch pivot at the AP instead of the CG station;
- ``deck_vs_walls``: the real deck and visor top (green water) against the walls of the table
  at the top levels, infinite frequency;
- ``strip_check``: 2-D strips (close-fit conformal, Lewis, von Karman plate) against the table's
  infinite-frequency A_z3.
The hull lines come from visor_mj.validation.estonia_hull (shipped_lines()), as for hull.stl.
"""
from __future__ import annotations

import argparse
import shlex
import sys
import time
from pathlib import Path

import numpy as np

from visor_mj import bow_bem as bb
from visor_mj.paths import ESTONIA_DIR
from visor_mj.validation import estonia_hull as M

CONV_LEVELS = (8.0, 11.0, 14.0)
CONV_H = (1.2, 0.85, 0.6, 0.45)
CHECK_LEVEL = 12.0


def _r(x, nd=6):
    x = np.asarray(x, float)
    return [None if not np.isfinite(v) else float(f"{v:.{nd}g}") for v in x.ravel()]


def _freq_keys(ds):
    return [f"{f:g}Hz" if np.isfinite(f) else "inf" for f in ds.freq.values]


def _summary(ds, keys=("a_z3", "a_x3", "a_theta3", "b_z3", "b_x3", "b_theta3")):
    fk = _freq_keys(ds)
    out = {"levels_m": _r(ds.d.values), "hull_panels": [int(v) for v in ds.hull_panels.values],
           "visor_panels": [int(v) for v in ds.visor_panels.values],
           "lid_panels": [int(v) for v in ds.lid_panels.values]}
    for k in keys:
        out[k] = {f: _r(ds[k].values[:, j]) for j, f in enumerate(fk)}
    return out


def convergence(lines, table_ds, h_table, log):
    res = {"levels_m": list(CONV_LEVELS), "h_m": list(CONV_H), "runs": {}}
    for h in CONV_H:
        t0 = time.time()
        if abs(h - h_table) < 1e-12:
            ds = table_ds.sel(d=list(CONV_LEVELS))
        else:
            ds = bb.bow_visor_coefficients(lines, CONV_LEVELS, h)
        res["runs"][f"{h:g}"] = _summary(ds)
        res["runs"][f"{h:g}"]["recip_open_rel"] = {f: _r(ds.recip_open_rel.values[:, j], 4)
                                                  for j, f in enumerate(_freq_keys(ds))}
        log(f"convergence h = {h} m: {time.time() - t0:.0f} s, panels {[int(n) for n in ds.hull_panels.values]}")
        if h == CONV_H[-1]:
            fine = ds
        if abs(h - h_table) < 1e-12:
            tab = ds
    # relative change table -> finest, the estimate of the table's panel error
    rel = {}
    for k in ("a_z3", "a_x3", "a_theta3", "b_z3", "b_theta3"):
        with np.errstate(invalid="ignore", divide="ignore"):
            r = tab[k].values / fine[k].values - 1.0
        rel[k] = {f: _r(r[:, j], 3) for j, f in enumerate(_freq_keys(tab))}
    res["table_vs_finest_rel"] = rel
    return res


def lid_check(lines, h, log):
    out = {"level_m": CHECK_LEVEL, "h_m": h}
    for name, kw in (("no_lid", {"lid": False}), (f"radius_{bb.LID_RADIUS_M:g}m", {}),
                     (f"radius_{bb.LID_RADIUS_M / 2:g}m", {"lid_radius": bb.LID_RADIUS_M / 2})):
        t0 = time.time()
        ds = bb.bow_visor_coefficients(lines, [CHECK_LEVEL], h, reciprocity=False, **kw)
        out[name] = _summary(ds, ("a_z3", "a_x3", "a_theta3", "b_z3"))
        log(f"lid {name}: {time.time() - t0:.0f} s")
    return out


def frequency_sweep(lines, log, h=0.85):
    t0 = time.time()
    f = np.round(np.arange(0.15, 0.3001, 0.01), 3)
    ds = bb.bow_visor_coefficients(lines, [CHECK_LEVEL], h, freqs_hz=f, reciprocity=False)
    fin = np.isfinite(ds.freq.values)
    az = ds.a_z3.values[0, fin]
    # smoothness: largest deviation of a point from the mean of its neighbours, relative
    dev = np.abs(az[1:-1] - 0.5 * (az[:-2] + az[2:])) / np.abs(az[1:-1])
    log(f"frequency sweep: {time.time() - t0:.0f} s")
    return {"level_m": CHECK_LEVEL, "h_m": h, "freq_hz": _r(f),
            "a_z3_kg": _r(az), "b_z3_kg_s": _r(ds.b_z3.values[0, fin]),
            "a_theta3_kg_m": _r(ds.a_theta3.values[0, fin]), "a33_ship_kg": _r(ds.a33_body.values[0, fin]),
            "max_rel_deviation_from_neighbour_mean": float(np.max(dev)),
            "note": "the first irregular frequency of the ship (box L x B x T estimate) is about 0.23 Hz; "
                    "without a lid, or with a 2.4 m lid, spikes appear near 0.22-0.24 and 0.29 Hz"}


def trim_check(lines, h, table_ds, log):
    t0 = time.time()
    ds = bb.bow_visor_coefficients(lines, [CHECK_LEVEL], h, pivot_x=0.0, reciprocity=False)
    ref = table_ds.sel(d=[CHECK_LEVEL])
    log(f"trim check: {time.time() - t0:.0f} s")
    return {"level_m": CHECK_LEVEL, "pivot_x_m": 0.0, "trim_deg": _r(ds.trim_deg.values),
            "table_trim_deg": _r(ref.trim_deg.values),
            "pivot_at_AP": _summary(ds, ("a_z3", "a_x3", "a_theta3", "b_z3")),
            "table": _summary(ref, ("a_z3", "a_x3", "a_theta3", "b_z3"))}


def deck_check(lines, h, table_ds, log, levels=(14.3, 15.0, 15.4)):
    """Infinite frequency with the real deck and visor top against the walls of the table."""
    from visor_mj.bow_bem import bow_body, bow_half_mesh, hull_particulars, level_coefficients

    t0 = time.time()
    P = hull_particulars()
    mesh = bow_half_mesh(lines, h, particulars=P, top="deck")
    out = {"levels_m": list(levels), "h_m": h, "deck": {}, "walls_table": {}}
    for d in levels:
        body, info = bow_body(lines, d, h, particulars=P, mesh=mesh)
        c = level_coefficients(body, info, [np.inf, 2 * np.pi * 0.172], reciprocity=True)
        out["deck"][str(d)] = {"inf_a_z3_kg": _r(c["a_z3"][0]), "inf_a_x3_kg": _r(c["a_x3"][0]),
                               "inf_a_theta3_kg_m": _r(c["a_theta3"][0]),
                               "a_z3_0.172Hz_kg": _r(c["a_z3"][1]),
                               "recip_open_rel_0.172Hz": _r(c["a_3open"][1] / c["a_open_cpt"][1] - 1, 3)}
        ref = table_ds.sel(d=d)
        out["walls_table"][str(d)] = {"inf_a_z3_kg": _r(ref.a_z3.values[0]), "inf_a_x3_kg": _r(ref.a_x3.values[0]),
                                      "inf_a_theta3_kg_m": _r(ref.a_theta3.values[0])}
    out["note"] = ("with the real deck (14.3 m) and visor top (15.4 m) the pitched waterline wets the visor top "
                   "from d ~ 14.25 m and the deck behind the visor from ~14.8 m; at finite frequency the thin water "
                   "layers spoil the linear solution (reciprocity errors of tens of %), so the table uses walls; "
                   "the infinite-frequency difference is the effect of the water on the visor top")
    log(f"deck check: {time.time() - t0:.0f} s")
    return out


def strip_check(tab):
    out = {"levels_m": _r(tab["d_m"]), "panel_inf_a_z3_kg": _r(tab["inf_a_z3_kg"])}
    for k in ("closefit", "lewis", "plate"):
        out[f"strip_{k}_kg"] = []
    lever = []
    for d in tab["d_m"]:
        s = bb.strip_visor_added_mass(float(d))
        for k in ("closefit", "lewis", "plate"):
            out[f"strip_{k}_kg"].append(_r(s[f"a_z3_{k}"])[0])
        lever.append(_r(s["lever_closefit_m"], 4)[0])
    with np.errstate(invalid="ignore", divide="ignore"):
        out["closefit_over_panel"] = _r(np.array(out["strip_closefit_kg"], float) / np.asarray(tab["inf_a_z3_kg"]), 4)
        x_lever = np.asarray(tab["inf_a_theta3_kg_m"]) / np.asarray(tab["inf_a_z3_kg"])
    out["strip_vertical_force_lever_about_hinge_m"] = lever
    out["panel_a_theta3_over_a_z3_m"] = _r(x_lever, 4)
    out["method"] = ("transverse sections of the visor from the bulkhead to where the pitched water surface meets the "
                     "stem, each from the local water level down to the visor's lower edge; 2-D infinite-frequency "
                     "heave added mass (close-fit conformal map 6 terms; Lewis; von Karman plate rho pi c^2 / 2); "
                     "the hull below the visor and aft of the bulkhead are not in the sections")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=ESTONIA_DIR, help="output folder (default models/estonia)")
    ap.add_argument("--coarse", action="store_true", help=f"coarse panels (h = {bb.COARSE_H} m), no checks")
    ap.add_argument("--h", type=float, default=None, help=f"bow panel size, m (default {bb.DEFAULT_H})")
    ap.add_argument("--no-checks", action="store_true", help="the table only")
    args = ap.parse_args(argv)
    cmd = "python scripts/make_bow_tables.py " + " ".join(shlex.quote(a) for a in (argv or sys.argv[1:]))
    h = args.h or (bb.COARSE_H if args.coarse else bb.DEFAULT_H)
    lines = M.shipped_lines()
    t0 = time.time()

    def log(msg):
        print(f"[{time.time() - t0:6.0f} s] {msg}", file=sys.stderr, flush=True)

    tab, prov, ds = bb.build_bow_tables(lines, args.out, h=h, command=cmd.strip(), progress=True, write=False)
    log(f"table (h = {h} m): {prov['elapsed_s']} s")
    checks = {"strip_check": strip_check(tab)}
    if not (args.no_checks or args.coarse):
        checks["convergence"] = convergence(lines, ds, h, log)
        checks["lid_sensitivity"] = lid_check(lines, h, log)
        checks["frequency_sweep"] = frequency_sweep(lines, log)
        checks["trim_sensitivity"] = trim_check(lines, h, ds, log)
        checks["deck_vs_walls"] = deck_check(lines, h, ds, log)
    prov.update(checks)
    prov["elapsed_total_s"] = round(time.time() - t0, 1)
    bb.write_bow_tables(args.out, tab, prov)
    log(f"written to {args.out}")
    print(f"{'d_m':>6} {'trim':>5} {'inf A_z3 t':>10} {'x/z':>6} {'A_th3 tm':>9} | {'A_z3 t':>8} {'x/z':>6} "
          f"{'A_th3 tm':>9} {'B_z3 t/s':>9} | {'strip/panel':>11}")
    for i, d in enumerate(tab["d_m"]):
        az, ai = tab["a_z3_kg"][i], tab["inf_a_z3_kg"][i]
        rz = tab["inf_a_x3_kg"][i] / ai if ai > 0 else float("nan")
        rv = tab["a_x3_kg"][i] / az if az != 0 else float("nan")
        sp = checks["strip_check"]["closefit_over_panel"][i]
        at3 = tab['inf_a_theta3_kg_m'][i] / 1e3
        print(f"{d:6.2f} {tab['trim_deg'][i]:5.2f} {ai / 1e3:10.2f} {rz:6.3f} {at3:9.1f} | "
              f"{az / 1e3:8.2f} {rv:6.3f} {tab['a_theta3_kg_m'][i] / 1e3:9.1f} {tab['b_z3_kg_s'][i] / 1e3:9.2f} | "
              f"{sp if sp is not None else float('nan'):11.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
