"""Cost of the wave synthesis against the number of components N, first and second order (issue 12).

    OMP_NUM_THREADS=1 python scripts/bench_second_order.py [--components 20 100 200 500 1000]

For each N (JONSWAP Hs 4 m, T0 8 s, head seas at 15 kn, η at the visor, dt = 0.01 s), one run
side by side: the linear channels (η, heave, pitch with two derivatives each:
`seastate.synthesize`), the long-crested bound waves by the O(N) factorisation
(`second_order.SecondOrderPoint`), the short-crested full kernel (O(N²), N <= DIRECT_MAX) and the
direct double sum (`second_order.second_order_elevation`, O(N²), a short record extrapolated).
Prints ns per sample and the time of a 36 h record (the base case's 6 x 6 h); the linear
synthesis without its one-off phasor table (built once per record).
"""
from __future__ import annotations

import argparse
import math
import time

import numpy as np

from visor_mj import seastate as ss
from visor_mj import second_order as so

X_B = 77.14


def rate(f, n):
    t = time.perf_counter()
    f()
    return (time.perf_counter() - t) / n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--components", type=int, nargs="+", default=[20, 100, 200, 500, 1000])
    ap.add_argument("--samples", type=int, default=60000)
    a = ap.parse_args()
    V, mu, dt = 15 * ss.KNOT, math.pi, 0.01
    n36 = int(36 * 3600 / dt)
    print(f"ns per sample (36 h at dt {dt} s = {n36:,} samples: seconds in brackets)")
    print(f"{'N':>5s} {'linear 3 ch.':>18s} {'2nd order O(N)':>18s} {'2nd short-crested':>18s} {'double sum':>18s}")
    for n in a.components:
        c = ss.draw_components("jonswap", 4.0, 8.0, n=n, seed=1)
        we = c.encounter(V, mu)
        A = c.complex_amplitude
        co = {"eta": A * np.exp(1j * c.k * X_B * math.cos(mu)), "heave": 0.5 * A, "pitch": 0.01 * A}
        m = a.samples
        g = ss.synthesize(we, co, dt, 9 * 16384, chunk=16384)
        next(g)                                  # the phasor table, once per record
        lin = rate(lambda: [None for _ in g], 8 * 16384)
        p = so.point(c, X_B, 0.0, V, mu)
        fac = rate(lambda: p.evaluate(0.0, m, dt), m)
        if n <= so.DIRECT_MAX:
            cs = ss.draw_components("jonswap", 4.0, 8.0, n=n, seed=1, spreading="cos2s")
            ps = so.point(cs, X_B, 0.0, V, mu)
            ms = max(2000, m // max(1, n // 20))
            sc = rate(lambda: ps.evaluate(0.0, ms, dt), ms)
        else:
            sc = float("nan")
        md = max(64, 20000 // n)
        ds = rate(lambda: so.second_order_elevation(c, np.arange(md) * dt, X_B, 0.0, V, mu), md)

        def cell(r):
            return f"{'-':>18s}" if not np.isfinite(r) else f"{1e9 * r:9.0f} ({r * n36:6.0f})"
        print(f"{n:5d} {cell(lin)} {cell(fac)} {cell(sc)} {cell(ds)}", flush=True)


if __name__ == "__main__":
    main()
