"""Quickstart: simulate three minutes of the VALC106 base case and look at the result.

    python docs/examples/quickstart.py

The base case (head seas, 15 kn, JONSWAP Hs 4 m, T0 8 s, bow wave 1.0 + 0.33 m) is the default
scenario. A run is one seed; here the first of the six (seed 11), shortened to 0.05 h.
"""
import numpy as np

from visor_mj import stats
from visor_mj.scenario import default_scenario
from visor_mj.sim import Simulator

sc = default_scenario().with_(run={"hours": 0.05, "runs": 1})
print(sc.name, sc.sea.hs, "m", sc.sea.t0, "s", sc.ship.speed_kn, "kn", sc.ship.heading_deg, "deg")

sim = Simulator(sc)                       # visor tables, strip-theory RAOs, MuJoCo model
res = sim.run(0, progress=False)          # fast path (scenario run.method)

fz = res.peaks["fz_kN"]                   # the maximum of F_Z (eq. 7) in each wave encounter
n = fz.size
print(f"{n} encounters in {res.metadata['simulated_s']:.0f} s, "
      f"{stats.encounters_per_24h(n, res.metadata['simulated_s']):,.0f} per 24 h")
print(f"largest F_Z {fz.max():,.0f} kN, largest opening moment "
      f"{res.peaks['opening_moment_kNm'].max():,.0f} kNm")

# the load terms of eq. (7) at the F_Z maximum of each encounter add up to F_Z
at = res.at_fz_peak
terms = ["f_inertia_kN", "f_radiation_kN", "f_hydrostatic_kN", "f_froude_krylov_kN",
         "f_impact_kN", "f_steady_kN", "f_weight_kN"]
total = sum(at[t] for t in terms)
assert np.allclose(total, at["fz_kN"], rtol=1e-9, atol=1e-6), "eq. (7) is the sum of its terms"

# F_Z includes the visor's weight, -m_v g = -588 kN for the 60 t visor
assert np.allclose(at["f_weight_kN"], -60e3 * 9.80665 / 1e3, rtol=1e-6)

# the mean encounter period of the base case is about 3.8 s (22,629 encounters per 24 h, 36 h)
assert 2.5 < res.metadata["simulated_s"] / n < 6.0

# per-encounter exceedance probabilities, Weibull plotting position P_i = 1 - i/(n+1)
x, P = stats.exceedance(fz)
assert x[-1] == fz.max() and np.isclose(P[-1], 1.0 / (n + 1))
print(f"F_Z exceeded in 10 % of the encounters: {float(stats.level_at(fz, 0.1, method='empirical')):,.0f} kN")

# the windows around the largest peaks are an xarray Dataset (window, sample)
print(dict(res.windows.sizes), "window peaks at", res.windows["peak_time_s"].values, "s")
assert "fz_kN" in res.windows and "window" in res.windows.dims
