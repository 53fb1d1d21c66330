#!/usr/bin/env python
"""Collision parts of the hull bow *without* the visor, for the failure model (issue 17).

    python scripts/make_contact_parts.py

The coacd parts under models/estonia/coacd/hull_bow_*.stl are the whole bow of hull.stl, which
includes the space the closed visor fills (the hull mesh runs to the stem head): they would
overlap the visor's own parts. The failure model (visor_mj.sim.failure) needs the hull around the
visor instead, so this script cuts hull.stl (boolean intersection with boxes, manifold3d) into

* ``fore``: the hull below the forepeak deck (z <= z_low - gap) forward of ``x0``: the forepeak
  deck (its top face), the stem foot and the bulb;
* ``aft``: the hull above the forepeak deck and aft of the visor's back bulkhead
  (x <= x_bulkhead - gap): the collision bulkhead's front face (the ramp opening) and the deck
  aft of the visor,

with ``gap`` = 0.02 m of clearance, so that the closed visor touches nothing, and decomposes each
with coacd (threshold 0.03, seed 0). Writes models/estonia/coacd/contact/{fore,aft}_NN.stl and
provenance.json. (A separate folder: build_model's visual parts glob ``hull*.stl``/``visor*.stl``
in coacd/ and must not pick these up.)
"""
from __future__ import annotations

import datetime as dt
import hashlib
import json
import sys

import numpy as np

from visor_mj.paths import ESTONIA_DIR
from visor_mj.visor import VisorGeometry, convex_decomposition, union_volume

#: clearance between the closed visor and the hull's collision parts, m
GAP_M = 0.02
#: the bow part starts this far aft of the visor's back bulkhead, m (as scripts/make_visor_tables.py)
AFT_OF_BULKHEAD_M = 15.0
THRESHOLD = 0.03


def _box(lo, hi):
    import trimesh

    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    b = trimesh.creation.box(extents=hi - lo)
    b.apply_translation((lo + hi) / 2)
    return b


def cut_regions(hull, geom: VisorGeometry, gap: float = GAP_M) -> dict:
    """The two regions of the hull around the visor, as closed meshes."""
    import trimesh

    lo, hi = hull.bounds
    x0 = geom.x_bulkhead - AFT_OF_BULKHEAD_M
    big = 5.0
    fore = _box([x0, lo[1] - big, lo[2] - big], [hi[0] + big, hi[1] + big, geom.z_low - gap])
    aft = _box([x0, lo[1] - big, geom.z_low - gap], [geom.x_bulkhead - gap, hi[1] + big, hi[2] + big])
    return {name: trimesh.boolean.intersection([hull, box], engine="manifold")
            for name, box in (("fore", fore), ("aft", aft))}


def main(argv=None) -> int:
    import trimesh

    geom = VisorGeometry()
    hull_path = ESTONIA_DIR / "hull.stl"
    hull = trimesh.load(hull_path, force="mesh")
    out = ESTONIA_DIR / "coacd" / "contact"
    out.mkdir(parents=True, exist_ok=True)
    prov = {"created_utc": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
            "command": "python scripts/make_contact_parts.py", "gap_m": GAP_M, "threshold": THRESHOLD,
            "seed": 0, "hull_file_sha256": hashlib.sha256(hull_path.read_bytes()).hexdigest(),
            "x_from_m": geom.x_bulkhead - AFT_OF_BULKHEAD_M,
            "regions": {"fore": f"hull below z = {geom.z_low} - gap (forepeak deck, stem foot, bulb)",
                        "aft": f"hull above z = {geom.z_low} - gap, aft of x = {geom.x_bulkhead} - gap "
                               "(collision bulkhead front, deck)"},
            "parts": {}}
    for old in out.glob("*.stl"):
        old.unlink()
    for name, mesh in cut_regions(hull, geom).items():
        parts = convex_decomposition(mesh, threshold=THRESHOLD, seed=0)
        files = []
        for i, p in enumerate(parts):
            f = out / f"{name}_{i:02d}.stl"
            p.export(f)
            files.append(f.name)
        uv, se = union_volume(parts, samples=400_000)
        prov["parts"][name] = {"files": files, "n_parts": len(parts), "mesh_volume_m3": float(mesh.volume),
                               "union_volume_m3": uv, "union_volume_se_m3": se,
                               "bounds_m": np.asarray(mesh.bounds).round(3).tolist()}
        print(f"{name}: {len(parts)} parts, union {uv:.1f} m3 vs mesh {mesh.volume:.1f} m3", file=sys.stderr)
    (out / "provenance.json").write_text(json.dumps(prov, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
