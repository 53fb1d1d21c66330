#!/usr/bin/env python
"""Strip-theory formulations compared: STF (1970) vs ordinary strip theory (Gerritsma & Beukelman 1967).

    OMP_NUM_THREADS=1 python scripts/compare_strip_formulations.py            # all tables
    OMP_NUM_THREADS=1 python scripts/compare_strip_formulations.py --hours 1  # shorter records

Prints
1. Wigley III (Journée 1992, tests/data/wigley_journee1992.json) at Fn 0.3: heave,
   X3, X5 of both formulations against the experiments (issue 3 gates: heave 15 % for
   lambda/L >= 1.25, X3/X5 15 %).
2. MV Estonia (models/estonia/estonia.toml), head seas (mu = pi), V = 15 kn: heave, pitch and the
   relative-motion RAO at the visor |exp(i k x_b cos mu) - R3 - x_b R5| (VALC106 eq. 5,
   x_b = 77.14 m, docs/conventions.md) at omega = 0.5 ... 1.2 rad/s.
3. The relative motion xi_r (VALC106 eq. 5) in JONSWAP Hs 4 m, T0 8 s, 20 components
   (visor_mj.seastate.draw_components, VALC106 §3.1), seeds 11..16, dt 0.05 s: rms and maximum per
   record and over all records.
"""
from __future__ import annotations

import argparse
import math
import sys
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from visor_mj.validation import wigley as W  # noqa: E402

G = 9.80665
KN = 1852.0 / 3600.0
X_B = 77.14  # m, visor reference point in the moving frame (docs/conventions.md)
FORMULATIONS = ("stf", "ordinary")
WIGLEY_DATA = ROOT / "tests" / "data" / "wigley_journee1992.json"


def wigley_fn03(formulation: str = "stf", hull=None) -> dict:
    """Wigley III at Fn 0.3, head seas: name -> list of (lambda/L, experiment, strip theory), for
    one formulation (visor_mj.validation.wigley.wigley_fn03 on tests/data/wigley_journee1992.json)."""
    return W.wigley_fn03(WIGLEY_DATA, formulation, hull)


GATES = {name: W.GATES[name] for name in W.FN03_QUANTITIES}  # heave (lambda/L >= 1.25), X3, X5: 15 %


def estonia_hull():
    from visor_mj.hull import load_offsets
    from visor_mj.paths import ESTONIA_DIR

    return load_offsets(ESTONIA_DIR / "estonia.toml")


def relative_motion_rao(hull, omega, speed_mps, heading_rad=math.pi, formulation="stf", x_b=X_B):
    """(RAOResult, complex relative-motion RAO exp(i k x_b cos mu) - R3 - x_b R5 in m/m)."""
    from visor_mj.strip import LewisWarning, raos

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LewisWarning)
        r = raos(hull, omega, speed_mps, heading_rad, formulation=formulation)
    k = np.asarray(omega) ** 2 / G
    return r, np.exp(1j * k * x_b * math.cos(heading_rad)) - r.heave - x_b * r.pitch


def relative_motion_records(hull, seeds, hours=6.0, dt=0.05, speed_mps=15 * KN, heading_rad=math.pi,
                            formulation="stf", hs=4.0, t0=8.0, n=20, x_b=X_B):
    """rms and maximum (m) of xi_r(t) (VALC106 eq. 5) per seed: list of (seed, rms_m, max_m, var_m2)."""
    from visor_mj import seastate

    rows = []
    nsamp = int(round(hours * 3600 / dt))
    for s in seeds:
        comps = seastate.draw_components("jonswap", hs, t0, n, seed=s)
        _, rr = relative_motion_rao(hull, comps.omega, speed_mps, heading_rad, formulation, x_b)
        we = comps.encounter(speed_mps, heading_rad)
        acc2 = 0.0
        mx = -np.inf
        for _, ch in seastate.synthesize(we, {"xi_r": rr * comps.complex_amplitude}, dt, nsamp, chunk=20000):
            v = ch["xi_r"][0]
            acc2 += float(np.sum(v * v))
            mx = max(mx, float(v.max()))
        rows.append((s, math.sqrt(acc2 / nsamp), mx, float(np.sum(np.abs(rr * comps.amp) ** 2) / 2)))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(
        description="STF vs ordinary strip theory: Wigley III gates and Estonia relative motion")
    ap.add_argument("--hours", type=float, default=6.0, help="record length per seed, h (default 6)")
    ap.add_argument("--seeds", type=int, nargs="+", default=list(range(11, 17)), help="seeds (default 11..16)")
    ap.add_argument("--speed-kn", type=float, default=15.0, help="ship speed, kn (default 15)")
    args = ap.parse_args(argv)

    print("1. Wigley III, Fn 0.3, head seas: strip theory vs Journee (1992)")
    print(f"{'quantity':24s} {'lam/L':>6s} {'exp':>7s} {'stf':>7s} {'err_%':>7s} {'ordin':>7s} {'err_%':>7s} "
          f"{'gate':>5s}")
    res = {f: wigley_fn03(f) for f in FORMULATIONS}
    for name, rows in res["stf"].items():
        kmin, tol = GATES[name]
        for (key, e, s1), (_, _, s2) in zip(rows, res["ordinary"][name]):
            gate = f"{100 * tol:.0f}%" if key >= kmin else "-"
            print(f"{name:24s} {key:6.3f} {e:7.3f} {s1:7.3f} {100 * (s1 / e - 1):+7.1f} {s2:7.3f} "
                  f"{100 * (s2 / e - 1):+7.1f} {gate:>5s}")

    hull = estonia_hull()
    V = args.speed_kn * KN
    om = np.round(np.arange(0.5, 1.2001, 0.05), 3)
    print(f"\n2. MV Estonia, head seas, V = {args.speed_kn:g} kn = {V:.3f} m/s, x_b = {X_B} m: "
          "relative-motion RAO |exp(i k x_b cos mu) - R3 - x_b R5|")
    r_s, rr_s = relative_motion_rao(hull, om, V, math.pi, "stf")
    r_o, rr_o = relative_motion_rao(hull, om, V, math.pi, "ordinary")
    print(f"{'omega_rad_s':>11s} {'omega_e':>8s} {'lam/Lpp':>7s} {'R3_stf':>7s} {'R3_ord':>7s} "
          f"{'R5L_stf':>7s} {'R5L_ord':>7s} {'ph5_stf':>7s} {'ph5_ord':>7s} {'Rr_stf':>7s} {'Rr_ord':>7s} "
          f"{'ord/stf':>7s}")
    for i, w in enumerate(om):
        lam = 2 * np.pi * G / w**2 / hull.lpp
        print(f"{w:11.2f} {r_s.omega_e[i]:8.3f} {lam:7.3f} {abs(r_s.heave[i]):7.3f} {abs(r_o.heave[i]):7.3f} "
              f"{abs(r_s.pitch[i]) * hull.lpp:7.3f} {abs(r_o.pitch[i]) * hull.lpp:7.3f} "
              f"{np.degrees(np.angle(r_s.pitch[i])):7.1f} {np.degrees(np.angle(r_o.pitch[i])):7.1f} "
              f"{abs(rr_s[i]):7.3f} {abs(rr_o[i]):7.3f} {abs(rr_o[i]) / abs(rr_s[i]):7.3f}")
    print("R3 heave m/m, R5L = |pitch| * Lpp (m/m), ph5 pitch phase deg, Rr relative motion m/m")

    print(f"\n3. xi_r at the visor, JONSWAP Hs 4 m T0 8 s, 20 components, head seas, {args.speed_kn:g} kn, "
          f"{args.hours:g} h per seed, dt 0.05 s")
    print(f"{'seed':>4s} {'rms_stf_m':>9s} {'max_stf_m':>9s} {'rms_ord_m':>9s} {'max_ord_m':>9s} {'max_ratio':>9s}")
    rs = relative_motion_records(hull, args.seeds, args.hours, speed_mps=V, formulation="stf")
    ro = relative_motion_records(hull, args.seeds, args.hours, speed_mps=V, formulation="ordinary")
    for a, b in zip(rs, ro):
        print(f"{a[0]:4d} {a[1]:9.3f} {a[2]:9.3f} {b[1]:9.3f} {b[2]:9.3f} {b[2] / a[2]:9.3f}")
    rms_s = math.sqrt(np.mean([a[1] ** 2 for a in rs]))
    rms_o = math.sqrt(np.mean([b[1] ** 2 for b in ro]))
    mx_s = max(a[2] for a in rs)
    mx_o = max(b[2] for b in ro)
    print(f"{'all':>4s} {rms_s:9.3f} {mx_s:9.3f} {rms_o:9.3f} {mx_o:9.3f} {mx_o / mx_s:9.3f}"
          f"   ({len(rs) * args.hours:g} h in all; rms pooled, max over all records)")
    print("sigma from the components, sqrt(sum |Rr a|^2 / 2): stf "
          f"{math.sqrt(np.mean([a[3] for a in rs])):.3f} m, ordinary {math.sqrt(np.mean([b[3] for b in ro])):.3f} m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
