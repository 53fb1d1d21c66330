#!/usr/bin/env python
"""2-D heave coefficients of a section: Lewis and close-fit maps against capytaine (3-D BEM).

An independent check of visor_mj.strip's section hydrodynamics on a shape that a Lewis form does
not follow exactly: the Wigley midship section y = b (1 - (z/d)^2), b = 0.15 m, d = 0.1875 m.
capytaine solves two long prisms of that section (lengths L1 < L2, flat end caps); the difference
(A(L2) - A(L1)) / (L2 - L1) removes the end effects and estimates the 2-D added mass and damping
per unit length. Prints a table at K b = omega^2 b / g = 0.25, 0.5, 1.0 (30 s on 2 cores with the
defaults; about 3 min with --dx 0.035 --nz 14, the mesh of tests/data/wigley_midship_section_capytaine.json):

    OMP_NUM_THREADS=2 python scripts/section_2d_check.py [--lengths 4 8] [--dx 0.05] [--nz 8]
"""
from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from visor_mj.constants import G

# the prisms and their capytaine solve (this docstring is the --help text)
from visor_mj.validation.sections2d import B2, RHO, D, bem_heave


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lengths", type=float, nargs=2, default=(4.0, 8.0), metavar=("L1", "L2"),
                    help="prism lengths, m (default 4 8)")
    ap.add_argument("--dx", type=float, default=0.05, help="panel length along the prism, m (default 0.05)")
    ap.add_argument("--nz", type=int, default=8, help="panels down each side (default 8)")
    args = ap.parse_args(argv)
    if not args.lengths[1] > args.lengths[0] > 0:
        ap.error("--lengths needs 0 < L1 < L2")
    from visor_mj.strip import closefit_map, conformal_heave_coefficients, lewis_coefficients, lewis_heave_coefficients

    kb = np.array([0.25, 0.5, 1.0])
    om = np.sqrt(kb * G / B2)
    t0 = time.perf_counter()
    a1_, b1_, n1 = bem_heave(args.lengths[0], om, args.dx, args.nz)
    a2_, b2_, n2 = bem_heave(args.lengths[1], om, args.dx, args.nz)
    dl = args.lengths[1] - args.lengths[0]
    a_bem, b_bem = (a2_ - a1_) / dl, (b2_ - b1_) / dl
    a1, a3, ms, _ = lewis_coefficients(B2, D, 2 * B2 * D * 2 / 3)
    a_l, b_l = lewis_heave_coefficients(a1, a3, ms, om, rho=RHO)
    z = np.linspace(0.0, D, 60)
    c, m, rms = closefit_map(B2 * (1 - (z / D) ** 2), z, 8)
    a_c, b_c = conformal_heave_coefficients(c, m, om, rho=RHO)
    area = 4 / 3 * B2 * D
    print(f"Wigley midship section b = {B2} m, d = {D} m: heave a33 / (rho A), b33 / (rho A) sqrt(b/g)")
    print(f"capytaine prisms {args.lengths[0]:g} and {args.lengths[1]:g} m ({n1} and {n2} panels), "
          f"difference per metre; close-fit 8 terms, rms {rms / B2:.1e} b ({time.perf_counter() - t0:.0f} s)")
    print(f"{'Kb':>5s} {'a_bem':>7s} {'a_lewis':>8s} {'err%':>6s} {'a_cfit':>7s} {'err%':>6s} | "
          f"{'b_bem':>7s} {'b_lewis':>8s} {'err%':>6s} {'b_cfit':>7s} {'err%':>6s}")
    s = np.sqrt(B2 / G)
    for i in range(kb.size):
        ab, al, ac = (v[i] / (RHO * area) for v in (a_bem, a_l, a_c))
        bb, bl, bc = (v[i] / (RHO * area) * s for v in (b_bem, b_l, b_c))
        print(f"{kb[i]:5.2f} {ab:7.4f} {al:8.4f} {100 * (al / ab - 1):+6.1f} {ac:7.4f} {100 * (ac / ab - 1):+6.1f} | "
              f"{bb:7.4f} {bl:8.4f} {100 * (bl / bb - 1):+6.1f} {bc:7.4f} {100 * (bc / bb - 1):+6.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
