"""The bow visor's draught tables (VALC106 §3.3.1) and the load terms of eq. (7) at one state.

    python docs/examples/visor_tables.py
"""
import numpy as np

from visor_mj.loads import RHO, SteadyForceModel
from visor_mj.visor import VisorAttachments, VisorGeometry, load_tables, visor_mesh

tab = load_tables()                      # models/estonia/visor_hydro.csv (+ visor_hydrostatics.csv)
for d in (9.0, 11.0, 12.5, 15.0):
    print(f"d = {d:5.1f} m: volume {float(tab.volume(d)):6.1f} m3, A_wv {float(tab.waterplane_area(d)):6.1f} m2, "
          f"m33 {float(tab.m33(d)) / 1e3:6.1f} t, b33 {float(tab.b33(d)) / 1e3:6.1f} t/s")

# the calibrated visor volumes: 160 m3 at 12.5 m and 420 m3 at 15 m (nominal 150 and 400, +-10 %)
assert abs(float(tab.volume(12.5)) - 160.0) < 0.5
assert abs(float(tab.volume(15.0)) - 420.0) < 0.5
# nothing below the sharp lower end, clamped above the top
g = VisorGeometry()
assert float(tab.volume(g.z_low - 0.5)) == 0.0 and float(tab.m33(g.z_low - 0.5)) == 0.0
assert float(tab.volume(g.z_top + 1.0)) == float(tab.volume(g.z_top))
# dm33/dd (the impact term of eq. 15) is the analytic derivative of the cubic fit of m33
d, h = 13.0, 1e-4
assert abs(float(tab.dm33_dd(d)) - float(tab.m33(d + h) - tab.m33(d - h)) / (2 * h)) < 1e-3 * float(tab.dm33_dd(d))
print("centre of buoyancy at 13 m (hull frame):", tab.buoyancy_centroid(13.0))

# the mesh (trimesh, hull frame) is watertight and holds the table's volume at the top
mesh = visor_mesh(VisorGeometry())
assert mesh.is_watertight and abs(mesh.volume - float(tab.volume(g.z_top))) < 0.01 * mesh.volume

# m33 follows the displaced mass (m33 / rho V = 0.93 at 12.5 m)
assert abs(float(tab.m33(12.5)) / (RHO * float(tab.volume(12.5))) - 0.93) < 0.02

# the calibrated steady force: C 1/2 rho V^2 A_wv(d) = 100 t g at 15 kn with the water at 12 m
st = SteadyForceModel.calibrated(tab)
V = 15 * 1852 / 3600
f12 = float(st.force(12.0, V, tab.waterplane_area(12.0))) / 9.80665e3        # tonnes
f_top = float(st.force(15.4, V, tab.waterplane_area(15.4))) / 9.80665e3
print(f"steady-force coefficient C = {st.coefficient:.3f} (calibrated): {f12:.0f} t at 12 m, "
      f"{f_top:.0f} t with the visor under water (15 kn)")
assert abs(st.coefficient - 0.525) < 0.001 and abs(f12 - 100.0) < 0.01 and abs(f_top - 244) < 1

att = VisorAttachments()                 # 60 t, hinges on the foredeck, three locks of 80 t each
print(f"visor {att.mass_kg / 1e3:.0f} t, locks {sorted(att.locks)}, "
      f"capacity {att.lock_capacity_N['atlantic'] / 1e3:.1f} kN each")
assert att.mass_kg == 60e3 and np.isclose(att.lock_capacity_N["atlantic"], 80 * 9.80665e3)
