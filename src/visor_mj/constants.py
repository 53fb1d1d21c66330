"""Physical constants shared by every module (SI units)."""

#: Standard gravity, m/s².
G = 9.80665
#: One knot, m/s.
KNOT = 1852.0 / 3600.0
#: Water density of VALC106 (§2.3: 1.01 t/m³, the Baltic), kg/m³.
RHO_BALTIC = 1010.0
#: MV Estonia length between perpendiculars (VALC106 Table 2.4), m: the FP is at x = LPP (hull frame).
LPP = 137.4
#: The visor reference station, 3.44 m forward of the FP (VALC106 §3.3), m from AP (hull frame).
X_VISOR = LPP + 3.44
