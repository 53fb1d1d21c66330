"""A scenario file, `visor-mj run`, and its output files read back with numpy and xarray.

    python docs/examples/read_output.py        # writes short.toml and short_out/ here

The scenario is the base case in bow seas (150 deg) with two runs of 0.05 h each.
"""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import xarray as xr

Path("short.toml").write_text("""\
name = "bow-seas-short"
[ship]
heading_deg = 150.0
[run]
hours = 0.05
runs = 2
[output]
windows_per_run = 2
""")
# the same as `visor-mj run short.toml --out short_out --no-progress`
subprocess.run([sys.executable, "-m", "visor_mj", "run", "short.toml", "--out", "short_out",
                "--no-progress"], check=True)

out = Path("short_out")
print(sorted(p.name for p in out.iterdir()))
summary = json.loads((out / "summary.json").read_text())
assert [r["run"] for r in summary["runs"]] == [0, 1]
assert summary["scenario"]["ship"]["heading_deg"] == 150.0
meta = summary["runs"][0]["metadata"]
print("seed", meta["seed"], "encounters", meta["n_encounters"], "max F_Z", round(meta["fz_max_kN"]), "kN")
assert meta["seed"] == 11 and summary["runs"][1]["metadata"]["seed"] == 12

# per-encounter maxima and minima of every channel
peaks = np.load(out / "peaks_run0.npz")
fz = peaks["max_fz_kN"]
assert fz.size == meta["n_encounters"] and np.isclose(fz.max(), meta["fz_max_kN"])
assert np.all(peaks["max_fz_kN"] >= peaks["min_fz_kN"])

# the time series around the largest F_Z peaks of run 0
ds = xr.open_dataset(out / "windows_run0.nc", engine="h5netcdf")
print(ds.sizes, list(ds.data_vars)[:6], "...")
w = int(ds["fz_kN"].max("sample").argmax("window"))  # the window of the largest peak
win = ds.isel(window=w)
i = int(win["fz_kN"].argmax("sample"))
print(f"largest peak at t = {float(win['time_s'][i]):.2f} s: F_Z {float(win['fz_kN'][i]):,.0f} kN, "
      f"water level {float(win['draught_m'][i]):.2f} m above baseline")
assert np.isclose(float(win["fz_kN"][i]), fz.max())
# the relative motion is eta - heave - x_b pitch at the visor (eq. 5, x_b = 77.14 m)
rel = win["eta_m"] - win["heave_m"] - 77.14 * win["pitch_rad"]
assert float(abs(rel - win["rel_motion_m"]).max()) < 1e-6
ds.close()
