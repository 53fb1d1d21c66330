"""The irregular sea of VALC106 §3.1: 20 random components of a JONSWAP spectrum.

    python docs/examples/sea_state.py
"""
import math

import numpy as np

from visor_mj.seastate import draw_components, jonswap, spectral_moment, synthesize, wave_record_summary

hs, t0 = 4.0, 8.0
comps = draw_components("jonswap", hs=hs, t0=t0, n=20, seed=11)   # the base case's first seed
print("omega [rad/s]:", np.round(comps.omega, 3))
print("a [m]:        ", np.round(comps.amp, 3))

# the spectrum has m0 = Hs^2/16 exactly
m0 = spectral_moment(lambda w: jonswap(w, hs, t0), 0)
assert abs(m0 / (hs**2 / 16) - 1.0) < 1e-3

# 20 components are a random sample of it: their variance sum(a^2)/2 is the m0 between the
# cut-offs (m0_fraction: 0.1 % lies below the lower one, 3.5 % above 1.72 rad/s) only on average
# over seeds; seed 11 carries 0.89 m0, the six base seeds 11-16 0.94 m0 on average
seeds = [draw_components("jonswap", hs=hs, t0=t0, seed=s) for s in range(11, 17)]
mean = np.mean([c.variance for c in seeds]) / m0
print(f"m0 between the cut-offs {comps.m0_fraction:.3f} m0; seed 11 carries {comps.variance / m0:.3f} m0, "
      f"seeds 11-16 {mean:.3f} m0 on average")
assert abs(mean / comps.m0_fraction - 1.0) < 0.05

# frequencies and phases do not depend on Hs: the record scales linearly
big = draw_components("jonswap", hs=5.5, t0=t0, n=20, seed=11)
assert np.array_equal(big.omega, comps.omega) and np.array_equal(big.phase, comps.phase)
assert np.allclose(big.amp, comps.scaled(5.5).amp)

# eta at the visor (77.14 m forward of the CG) seen from the ship at 15 kn in head seas
V, mu, x_visor = 15 * 1852 / 3600, math.pi, 77.14
s = wave_record_summary(comps, hours=3.0, speed_mps=V, heading_rad=mu, x=x_visor, dt=0.1)
print({k: round(float(s[k]), 3) for k in ("hs_measured_m", "encounters_per_24h", "mean_encounter_period_s",
                                         "max_crest_m", "max_trough_m")})
# 4 std of a 3 h record: the components' own Hs, and within 10 % of the one asked for
assert abs(s["hs_measured_m"] / (4 * math.sqrt(comps.variance)) - 1.0) < 0.02
assert abs(s["hs_measured_m"] / hs - 1.0) < 0.10
assert 2.5 < s["mean_encounter_period_s"] < 6.0              # short: the ship meets the waves

# the same channel with its two time derivatives, chunk by chunk (what the simulation uses)
we = comps.encounter(V, mu)
coeff = {"eta": comps.complex_amplitude * np.exp(1j * comps.k * x_visor * math.cos(mu))}
n = 0
for t, ch in synthesize(we, coeff, dt=0.05, n=36000):        # 30 min at 0.05 s
    eta, eta_t, eta_tt = ch["eta"]
    n += t.size
assert n == 36000 and eta.shape == t.shape
