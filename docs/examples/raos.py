"""Heave and pitch RAOs of the shipped MV Estonia hull by strip theory, and what their phase means.

    python docs/examples/raos.py

Time dependence is exp(-i omega_e t): a response is xi(t) = Re[R A exp(-i omega_e t)], so a
positive arg R is a phase LAG of the response behind the wave elevation at the CG's station, and
a negative arg R is a lead (docs/developer/conventions.md).
"""
import math
import warnings

import numpy as np

from visor_mj.hull import hydrostatics, load_offsets
from visor_mj.paths import ESTONIA_DIR
from visor_mj.seastate import encounter_frequency
from visor_mj.strip import LewisWarning, raos

G = 9.80665
hull = load_offsets(ESTONIA_DIR / "estonia.toml")
hs = hydrostatics(hull)
print(f"volume {hs.volume_m3:,.0f} m3, LCB {hs.lcb_m:.2f} m, Awp {hs.awp_m2:,.0f} m2")
assert abs(hs.volume_m3 - 12243.0) < 1.0 and abs(hs.lcb_m - 63.70) < 0.01

lpp = 137.4
lam = np.array([0.75, 1.0, 1.25, 1.5, 2.0, 30.0]) * lpp        # wave lengths, m
omega = np.sqrt(2 * math.pi * G / lam)                          # deep water, rad/s
V = 15 * 1852 / 3600                                            # 15 kn
with warnings.catch_warnings():
    warnings.simplefilter("ignore", LewisWarning)   # 18 clamped bulb/transom sections, documented
    r = raos(hull, omega, speed_mps=V, heading_rad=math.pi)     # head seas, Lewis sections, STF

k = omega**2 / G
print(" lambda/L  omega_e   |heave|  arg(heave)  |pitch|/k  arg(pitch)")
for i in range(omega.size):
    print(f"{lam[i] / lpp:9.2f} {r.omega_e[i]:8.3f} {abs(r.heave[i]):9.3f} "
          f"{np.degrees(np.angle(r.heave[i])):10.1f} {abs(r.pitch[i]) / k[i]:10.3f} "
          f"{np.degrees(np.angle(r.pitch[i])):10.1f}")
assert np.allclose(r.omega_e, encounter_frequency(omega, V, math.pi))    # eq. 2

# In very long waves the ship follows the surface: heave -> 1 in phase, pitch -> the wave slope,
# |pitch| -> k with arg -> -90 deg (in head seas the slope at the CG peaks a quarter period
# before the crest arrives there: a LEAD of 90 deg).
assert abs(r.heave[-1] - 1.0) < 0.02
assert abs(abs(r.pitch[-1]) / k[-1] - 1.0) < 0.03
assert abs(np.degrees(np.angle(r.pitch[-1])) + 90.0) < 3.0

# The same in the time domain: one regular wave of 1 m at the CG, eta = Re[exp(-i omega_e t)].
we = r.omega_e[-1]
t = np.linspace(0.0, 2 * math.pi / we, 20001)
eta = np.real(np.exp(-1j * we * t))                 # crest at the CG at t = 0 (and one period on)
pitch = np.real(r.pitch[-1] * np.exp(-1j * we * t))
t_pitch = t[np.argmax(pitch)]                       # first bow-up maximum
lead = (2 * math.pi / we - t_pitch) * we            # how long before the next crest, as a phase
print(f"long waves: the bow-up pitch maximum comes {np.degrees(lead):.1f} deg before the crest")
assert abs(np.degrees(lead) - (-np.degrees(np.angle(r.pitch[-1])))) < 0.1
