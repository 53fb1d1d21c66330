#!/usr/bin/env python
"""Generate the parametric MV Estonia hull: offsets TOML, watertight STL and provenance.

    python scripts/make_estonia_hull.py            # writes models/estonia/{estonia.toml,hull.stl,hull_provenance.json}
    python scripts/make_estonia_hull.py --check    # prints the hydrostatics, writes nothing

The lines, offsets and mesh are visor_mj.validation.estonia_hull, whose docstring gives every
number of the parametric hull (VALC106 Table 2.4 and §2.3) and where it comes from; this script
fits the fullness exponents and writes the files with their provenance.
"""
from __future__ import annotations

import argparse
import json
import sys
from dataclasses import asdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from visor_mj.validation.estonia_hull import (  # noqa: E402
    B_DECK,
    BULB,
    BWL,
    DECK,
    KG,
    KYY,
    LCG,
    LPP,
    LWL,
    R_BILGE,
    RHO,
    TA,
    TF,
    VOLUME,
    X_KEEL_AFT,
    X_PA,
    X_PF,
    X_T,
    Y_MIN,
    Z_TB,
    EstoniaLines,
    fit_lines,
    hull_mesh,
    make_hull,
    to_trimesh,
)


def provenance(lines: EstoniaLines, hs, mesh, toml_path, stl_path):
    from visor_mj.provenance import versions

    return {
        "description": "Parametric MV Estonia hull from VALC106 Table 2.4 (lines of Fig. 2.1 unavailable)",
        "command": "python scripts/make_estonia_hull.py",
        "files": {"offsets": toml_path.name, "mesh": stl_path.name},
        "frame": "hull frame: x from AP forward, y to port, z above baseline (m)",
        "inputs_table_2_4": {"lpp_m": LPP, "lwl_m": LWL, "bwl_m": BWL, "b_deck_m": B_DECK, "draught_aft_m": TA,
                             "draught_fwd_m": TF, "volume_m3": VOLUME, "rho_kg_m3": RHO, "lcg_m": LCG, "kg_m": KG,
                             "kyy_m": KYY},
        "assumptions": {"deck_m": DECK, "transom_x_m": X_T, "transom_bottom_z_m": Z_TB, "bilge_radius_m": R_BILGE,
                        "parallel_body_m": [X_PA, X_PF], "flat_keel_aft_end_m": X_KEEL_AFT, "bulb": BULB,
                        "mesh_min_half_breadth_m": Y_MIN},
        "fitted": {"entrance_exponent_p_e": lines.p_e, "run_exponent_p_r": lines.p_r},
        "visor_geometry": asdict(lines.v),
        "hydrostatics_offsets": {k: float(v) for k, v in asdict(hs).items()},
        "mesh": {"vertices": int(len(mesh.vertices)), "faces": int(len(mesh.faces)),
                 "watertight": bool(mesh.is_watertight), "volume_m3": float(mesh.volume)},
        "versions": versions("trimesh"),
    }


def main(argv=None):
    from visor_mj.hull import hydrostatics, write_offsets
    from visor_mj.paths import ESTONIA_DIR

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=ESTONIA_DIR, help="output folder (default models/estonia)")
    ap.add_argument("--check", action="store_true", help="print the hydrostatics only")
    args = ap.parse_args(argv)
    lines = fit_lines()
    hull = make_hull(lines)
    hs = hydrostatics(hull)
    print(f"p_e = {lines.p_e:.4f}, p_r = {lines.p_r:.4f}")
    for k, v in asdict(hs).items():
        print(f"  {k:16s} {v:14.4f}")
    V, F = hull_mesh(lines)
    mesh = to_trimesh(V, F)
    print(f"mesh: {len(mesh.faces)} faces, watertight {mesh.is_watertight}, volume {mesh.volume:.1f} m3")
    if args.check:
        return 0
    args.out.mkdir(parents=True, exist_ok=True)
    toml_path = args.out / "estonia.toml"
    stl_path = args.out / "hull.stl"
    write_offsets(toml_path, hull, header=(
        "MV Estonia, parametric lines from VALC106 Table 2.4 (generated: python scripts/make_estonia_hull.py).\n"
        "Hull frame: x from AP (m), z above baseline (m). Do not edit: regenerate."),
        displacement_m3=VOLUME)
    mesh.export(stl_path)
    (args.out / "hull_provenance.json").write_text(json.dumps(provenance(lines, hs, mesh, toml_path, stl_path),
                                                              indent=2))
    print(f"wrote {toml_path}, {stl_path}, hull_provenance.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
