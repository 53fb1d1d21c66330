#!/usr/bin/env python
"""Regenerate the shipped bow-visor data in models/estonia/ (VALC106 §3.3.1-3.3.2, issue 4).

    OMP_NUM_THREADS=1 python scripts/make_visor_tables.py            # tables + coacd parts
    OMP_NUM_THREADS=1 python scripts/make_visor_tables.py --coarse   # quick coarse version
    python scripts/make_visor_tables.py --only-coacd                 # convex parts only

Writes visor.stl, visor_hydro.csv, visor_hydrostatics.csv, visor_bem_points.csv,
visor_hydro_provenance.json and, under coacd/, the convex parts of the visor and of the bow part
of the hull (models/estonia/hull.stl, when it exists) with coacd/provenance.json.
Takes about 2 min on one core (capytaine needed: pip install -e '.[bem]').
"""
from __future__ import annotations

import argparse
import datetime as dt
import hashlib
import json
import shlex
import sys
from pathlib import Path

from visor_mj import bem
from visor_mj.paths import ESTONIA_DIR
from visor_mj.visor import (
    VisorGeometry,
    convex_decomposition,
    mesh_sha256,
    union_volume,
    visor_mesh,
)

#: The bow part of the hull goes from this distance aft of the visor bulkhead to the stem, m.
BOW_PART_AFT_OF_BULKHEAD_M = 15.0


#: coacd concavity thresholds (smaller: more, tighter parts); the hull bow needs a tighter one
#: to keep the union within 5 % of its volume.
THRESHOLDS = {"visor": 0.05, "hull_bow": 0.03}


def make_coacd(out_dir: Path, seed: int = 0) -> dict:
    """coacd convex parts of the visor and the hull bow, with a provenance dict."""
    import coacd
    import trimesh

    geom = VisorGeometry()
    cdir = out_dir / "coacd"
    cdir.mkdir(parents=True, exist_ok=True)
    prov = {"created_utc": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
            "coacd_version": getattr(coacd, "__version__", "1.0.x"),
            "thresholds": THRESHOLDS, "seed": seed,
            "command": "python scripts/make_visor_tables.py --only-coacd", "parts": {}}
    targets = {"visor": visor_mesh(geom)}
    hull_path = out_dir / "hull.stl"
    if hull_path.is_file():
        hull = trimesh.load(hull_path, force="mesh")
        x0 = geom.x_bulkhead - BOW_PART_AFT_OF_BULKHEAD_M
        # the bow part: the hull forward of x0, capped (closed) at the cut
        bow = hull.slice_plane([x0, 0, 0], [1, 0, 0], cap=True) if _has_shapely() else None
        if bow is None or not bow.is_watertight:
            bow = _clip_convex_box(hull, x0)
        targets["hull_bow"] = bow
        prov["hull_file_sha256"] = hashlib.sha256(hull_path.read_bytes()).hexdigest()
        prov["hull_bow_x_from_m"] = x0
    else:
        prov["hull_bow"] = "models/estonia/hull.stl missing when generated: rerun --only-coacd"
    for name, mesh in targets.items():
        parts = convex_decomposition(mesh, threshold=THRESHOLDS[name], seed=seed)
        for old in cdir.glob(f"{name}_*.stl"):
            old.unlink()
        files = []
        for i, p in enumerate(parts):
            f = cdir / f"{name}_{i:02d}.stl"
            p.export(f)
            files.append(f.name)
        uv, se = union_volume(parts, samples=600_000)
        prov["parts"][name] = {"files": files, "n_parts": len(parts),
                               "mesh_sha256": mesh_sha256(mesh),
                               "mesh_volume_m3": float(mesh.volume),
                               "union_volume_m3": uv, "union_volume_se_m3": se,
                               "sum_part_volumes_m3": float(sum(p.volume for p in parts))}
        print(f"coacd {name}: {len(parts)} parts, union {uv:.1f} m3 (+-{se:.1f}) vs mesh "
              f"{mesh.volume:.1f} m3 ({100 * (uv / mesh.volume - 1):+.1f} %)", file=sys.stderr)
    (cdir / "provenance.json").write_text(json.dumps(prov, indent=2) + "\n")
    return prov


def _has_shapely() -> bool:
    try:
        import shapely  # noqa: F401
    except ImportError:
        return False
    return True


def _clip_convex_box(mesh, x0):
    """Hull forward of x = x0 as a closed mesh (boolean intersection with a box, manifold3d)."""
    import trimesh

    lo, hi = mesh.bounds
    ext = hi - lo
    box = trimesh.creation.box(extents=[hi[0] - x0 + 1.0, ext[1] + 2.0, ext[2] + 2.0])
    box.apply_translation([(x0 + hi[0] + 1.0) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2])
    return trimesh.boolean.intersection([mesh, box], engine="manifold")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=ESTONIA_DIR, help="output folder (default models/estonia)")
    ap.add_argument("--coarse", action="store_true", help=f"coarse panels (n={bem.COARSE_N}) for a quick check")
    ap.add_argument("--n", type=int, default=None, help=f"panel resolution n (~10 n^2 panels; default {bem.DEFAULT_N})")
    ap.add_argument("--only-coacd", action="store_true", help="only redo the convex decomposition")
    ap.add_argument("--no-coacd", action="store_true", help="skip the convex decomposition")
    args = ap.parse_args(argv)
    cmd = "python scripts/make_visor_tables.py " + " ".join(shlex.quote(a) for a in (argv or sys.argv[1:]))
    if not args.only_coacd:
        n = args.n or (bem.COARSE_N if args.coarse else bem.DEFAULT_N)
        prov = bem.build_tables(VisorGeometry(), args.out, n=n, command=cmd.strip())
        print(f"tables written to {args.out} in {prov['elapsed_s']} s", file=sys.stderr)
    if not args.no_coacd:
        make_coacd(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
