#!/usr/bin/env python
"""Wigley hull III: strip theory (visor_mj.strip) against Journee (1992) experiments.

    python scripts/wigley_comparison.py                      # prints the full comparison table
    python scripts/wigley_comparison.py --write-offsets tests/data/wigley3.toml
    python scripts/wigley_comparison.py --bem [--bem-panels 100 18]   # + capytaine zero-speed A33, B33
    python scripts/wigley_comparison.py --sections closefit [--bem]   # close-fit instead of Lewis sections
    python scripts/wigley_comparison.py --unified [--bem]   # zero-speed rows with the unified 3-D interaction

Source of the data: tests/data/wigley_journee1992.json (J.M.J. Journee, "Experiments and
calculations on four Wigley hullforms", Delft University of Technology, Ship Hydromechanics
Laboratory, Report 0909, 1992), tables 2, 6, 8 and 10 for hull III, with the normalisations given
there. The offsets are generated from the analytic form y = B/2 (1 - zeta^2)(1 - xi^2)(1 + 0.2 xi^2),
wall-sided above the waterline. The hull, the comparison and the capytaine checks live in
visor_mj.validation.wigley; this script prints them.
"""
from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from visor_mj.constants import G  # noqa: E402
from visor_mj.validation.wigley import (  # noqa: E402
    GATES,
    compare,
    load_data,
    wigley_bem_heave,
    wigley_bem_wave_loads,
    wigley_hull,
    write_wigley_offsets,
)

DATA = ROOT / "tests" / "data" / "wigley_journee1992.json"


def bem_table(panels=(60, 12), sections="lewis", unified=False):
    """Print strip theory, capytaine and experiment A33, B33 at Journee's forced-heave frequencies."""
    from visor_mj.strip import raos

    J = load_data(DATA)
    tab = np.array(J["table_2_III_forced_heave_Fn0.3"])
    wp, a_exp, b_exp = tab[:, 0], tab[:, 1], tab[:, 2]
    hull = wigley_hull()
    L, vol = hull.lpp, J["hull"]["displacement_m3"]
    r = raos(hull, wp * np.sqrt(G / L), 0.0, np.pi, warn=False, sections=sections, unified=unified)
    a_s = r.a33 / (hull.rho * vol)
    b_s = r.b33 / (hull.rho * vol) * np.sqrt(L / G)
    a_b, b_b, npan = wigley_bem_heave(wp, *panels, data=J)
    m = "uni" if unified else "strip"   # the columns of our model: strip theory, or with the unified interaction
    print(f"\nHeave A33, B33 of Wigley III at omega': {'unified theory' if unified else 'strip theory'} and "
          f"capytaine at zero speed ({npan} panels), experiment at Fn 0.3")
    print(f"{'omega_p':>7s} {'A_' + m:>8s} {'A_bem':>7s} {'A_exp':>7s} {m + '/bem':>9s} {'exp/bem':>8s} | "
          f"{'B_' + m:>8s} {'B_bem':>7s} {'B_exp':>7s}")
    for k in range(wp.size):
        print(f"{wp[k]:7.2f} {a_s[k]:8.3f} {a_b[k]:7.3f} {a_exp[k]:7.3f} {a_s[k] / a_b[k]:9.3f} "
              f"{a_exp[k] / a_b[k]:8.3f} | {b_s[k]:8.3f} {b_b[k]:7.3f} {b_exp[k]:7.3f}")
    lol = np.array([1.0, 1.25, 1.5, 1.75, 2.0])
    Xb = wigley_bem_wave_loads(lol, *panels)
    rw = raos(hull, np.sqrt(2 * np.pi * G / (lol * L)), 0.0, np.pi, warn=False, sections=sections, unified=unified)
    print(f"\nZero-speed head-sea wave loads on the restrained hull: |X3| (N/m), |X5| (N m/m), {m} / BEM")
    print(f"{'lam/L':>6s} {'X3_' + m:>9s} {'X3_bem':>8s} {'ratio':>6s} | {'X5_' + m:>9s} {'X5_bem':>8s} {'ratio':>6s}")
    for k in range(lol.size):
        x3, x5 = abs(rw.x3[k]), abs(rw.x5[k])
        b3, b5 = abs(Xb[k, 0]), abs(Xb[k, 1])
        print(f"{lol[k]:6.2f} {x3:9.1f} {b3:8.1f} {x3 / b3:6.3f} | {x5:9.1f} {b5:8.1f} {x5 / b5:6.3f}")


def main(argv=None):
    ap = argparse.ArgumentParser(description="Wigley III: strip theory vs Journee (1992)")
    ap.add_argument("--write-offsets", type=Path, help="write the Wigley III offsets TOML here and exit")
    ap.add_argument("--bem", action="store_true",
                    help="also compare the heave A33, B33 with capytaine at zero speed (needs the bem extra)")
    ap.add_argument("--bem-panels", type=int, nargs=2, default=(60, 12), metavar=("NX", "NZ"),
                    help="capytaine panels along the length and down each side (default 60 12)")
    ap.add_argument("--sections", choices=("lewis", "closefit"), default="lewis",
                    help="2-D section shapes of strip theory: Lewis forms (default) or close-fit conformal maps")
    ap.add_argument("--unified", action="store_true",
                    help="zero-speed rows (and the --bem table) with the 3-D interaction of unified theory "
                         "(Newman 1978); the Fn 0.3 rows keep strip theory")
    args = ap.parse_args(argv)
    if args.write_offsets:
        write_wigley_offsets(args.write_offsets)
        print(f"wrote {args.write_offsets}")
        return 0
    warnings.simplefilter("ignore")
    res = compare(DATA, sections=args.sections, unified=args.unified)
    label = "Lewis" if args.sections == "lewis" else "close-fit (8 terms)"
    print(f"Wigley III, strip theory (STF 1970, {label} sections + Ursell-Tasai) vs Journee (1992) experiments"
          + ("; zero-speed rows with the unified 3-D interaction (Newman 1978)" if args.unified else ""))
    print(f"{'quantity':38s} {'key':>6s} {'exp':>7s} {'strip':>7s} {'err_%':>7s} {'gate':>6s} {'ok':>4s}")
    fails = 0
    for name, rows in res.items():
        kmin, tol = GATES[name]
        for key, e, s in rows:
            err = (s - e) / e
            gated = key >= kmin
            ok = bool(abs(err) <= tol) if gated else None
            fails += ok is False
            flag = "-" if ok is None else ("yes" if ok else "NO")
            gate = f"{100 * tol:.0f}%" if gated else "-"
            print(f"{name:38s} {key:6.3f} {e:7.3f} {s:7.3f} {100 * err:+7.1f} {gate:>6s} {flag:>4s}")
    print(f"key: lambda/L for motions and wave loads, omega' = omega_e sqrt(L/g) for A33, B33. Gated points "
          f"outside tolerance: {fails}")
    if args.bem:
        bem_table(tuple(args.bem_panels), sections=args.sections, unified=args.unified)
    return 0


if __name__ == "__main__":
    sys.exit(main())
