"""Per-encounter statistics (VALC106 §4): encounters, peaks, exceedance, the log-linear tail.

    python docs/examples/statistics.py
"""
import math

import numpy as np

from visor_mj import stats
from visor_mj.seastate import draw_components, synthesize

# 1. encounters: zero up-crossings of eta at the visor, in a 6 h record seen from the ship
comps = draw_components("jonswap", hs=4.0, t0=8.0, n=200, seed=1)   # 200 components: near Gaussian
V, mu, x_visor, dt = 15 * 1852 / 3600, math.pi, 77.14, 0.05
coeff = {"eta": comps.complex_amplitude * np.exp(1j * comps.k * x_visor * math.cos(mu))}
eta = np.concatenate([ch["eta"][0] for _, ch in synthesize(comps.encounter(V, mu), coeff, dt, int(6 * 3600 / dt))])
starts = stats.encounter_starts(eta)                 # sample i starts one when eta[i-1] < 0 <= eta[i]
crests = stats.encounter_maxima(eta, starts)         # one maximum per complete encounter
print(f"{crests.size} encounters in 6 h, {stats.encounters_per_24h(crests.size, 6 * 3600):,.0f} per 24 h")
assert crests.size == starts.size - 1

# crests of a Gaussian sea are close to Rayleigh: P(crest > a) = exp(-8 a^2 / Hs^2)
hs = 4 * eta.std()
for a in (0.5 * hs, 0.75 * hs):
    p = np.mean(crests > a)
    print(f"P(crest > {a:.2f} m) = {p:.4f}, Rayleigh {float(stats.rayleigh_exceedance(a, hs)):.4f}")
    assert abs(p / float(stats.rayleigh_exceedance(a, hs)) - 1.0) < 0.25

# 2. the tail fit on per-encounter maxima whose tail is exactly log-linear (exponential):
# six "runs" of 5,000 encounters, level at P exactly 1,000 + 300 ln(1/P) kN
rng = np.random.default_rng(0)
runs = [1000.0 + 300.0 * rng.exponential(size=5000) for _ in range(6)]
peaks = np.concatenate(runs)
x, P = stats.exceedance(peaks)                       # ascending, P_i = 1 - i/(n+1)
fit = stats.tail_fit_loglinear(peaks)                # straight line of ln P vs load, P <= 1e-2
exact = 1000.0 + 300.0 * np.log([1e3, 1e4])
lv = fit.level_at([1e-3, 1e-4])
band = stats.level_band(runs, [1e-3, 1e-4])          # 90 % stratified bootstrap, 200 replicas
print(f"levels at 1e-3, 1e-4: fit {np.round(lv)}, exact {np.round(exact)}, 90 % band {np.round(band).tolist()}")
assert np.all(abs(lv / exact - 1.0) < 0.05)
assert np.all(band[:, 0] <= lv) and np.all(lv <= band[:, 1])
print("weibull, empirical at 1e-3:", round(float(stats.level_at(peaks, 1e-3, method="weibull"))),
      round(float(stats.level_at(peaks, 1e-3, method="empirical"))))
