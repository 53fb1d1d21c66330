"""Panel-method (capytaine) heave/surge added mass and damping of the visor (VALC106 §3.3.1).

As in the report: the visor alone, as a surface-piercing body clipped at each waterline, infinite
depth, zero speed, linear free-surface condition, oscillation frequencies f = 0.172, 0.208 and
0.263 Hz, keeping the largest value over them. A lid on the interior waterplane suppresses the
irregular frequencies (the first one of the full visor is close to 0.263 Hz).

capytaine (Apache-2.0 since 3.0) is an optional extra: ``pip install -e '.[bem]'``. It is imported only inside
the functions here, so ``visor_mj`` imports without it; the shipped tables need it only to be
regenerated (``python scripts/make_visor_tables.py``).
"""
from __future__ import annotations

import datetime as _dt
import json
import sys
from pathlib import Path

import numpy as np

from .constants import G
from .errors import VisorInputError, require_positive
from .fileio import atomic_write_text
from .visor import (
    HYDRO_COLUMNS,
    HYDROSTATICS_COLUMNS,
    RHO_SEA,
    VisorGeometry,
    hydrostatics_by_clipping,
    mesh_sha256,
    visor_mesh,
    write_csv,
)

#: Oscillation frequencies of VALC106 §3.3.1, Hz.
FREQUENCIES_HZ = (0.172, 0.208, 0.263)
#: Panel resolution index n of the shipped tables (≈ 10 n² hull panels per draught).
DEFAULT_N = 10
#: Coarse resolution for tests and ``--coarse``.
COARSE_N = 5
#: Number of panel-method draughts from the lower end to the top.
DEFAULT_LEVELS = 14


def _capytaine():
    try:
        import capytaine as cpt
    except ImportError:  # pragma: no cover - depends on the environment
        raise VisorInputError(
            "capytaine is needed for the panel-method tables: pip install -e '.[bem]'") from None
    import logging

    cpt.set_logging(logging.WARNING)
    return cpt


def capytaine_version() -> str:
    return _capytaine().__version__


# ----------------------------------------------------------------------------------------------
# Panel meshes
# ----------------------------------------------------------------------------------------------
#: Largest number of wetted panels accepted from a user mesh (memory and time grow as N², N³).
MAX_PANELS = 3000


def wetted_trimesh(source, draught: float, n: int = DEFAULT_N, max_panels: int = MAX_PANELS):
    """Closed (geometry) or clipped (user mesh) trimesh whose part below ``draught`` is panelled.

    - ``VisorGeometry``: a parametric mesh with a row of vertices exactly at the draught, ``n``
      rows below it, 2n divisions along the waterline and n across the bulkhead, so every
      draught gets about 10 n² wetted panels, whatever its size.
    - ``trimesh.Trimesh``: the faces below the draught (exact clipping), subdivided until there
      are at least 10 n² of them; more than ``max_panels`` wetted faces raise VisorInputError
      (give a coarser mesh: about 1000 panels at the top draught is converged to ~1 %).
    """
    import trimesh
    from trimesh.intersections import slice_faces_plane

    n = int(n)
    if n < 2:
        raise VisorInputError(f"n (panel resolution) must be >= 2, got {n}")
    if isinstance(source, VisorGeometry):
        g = source
        if not draught > g.z_low:
            raise VisorInputError(f"draught must be above the lower end {g.z_low} m, got {draught}")
        if draught >= g.z_top:
            return visor_mesh(g, n_z=n, n_s=2 * n, n_y=n)
        return visor_mesh(g, n_z=n + 2, n_s=2 * n, n_y=n, z_cut=draught, n_below=n)
    mesh = source
    zmax = mesh.vertices[:, 2].max()
    if draught >= zmax:
        v, f = mesh.vertices, mesh.faces
    else:
        v, f = slice_faces_plane(np.asarray(mesh.vertices, float), np.asarray(mesh.faces),
                                 plane_normal=np.array([0.0, 0.0, -1.0]),
                                 plane_origin=np.array([0.0, 0.0, draught]))[:2]
    if len(f) == 0:
        raise VisorInputError(f"draught {draught} m is below the mesh")
    if len(f) > max_panels:
        raise VisorInputError(f"mesh: {len(f)} wetted panels at draught {draught:.2f} m exceed max_panels="
                              f"{max_panels}; give a coarser mesh (about 1000 panels is enough)")
    target = 10 * n * n
    while len(f) < target:
        v, f = trimesh.remesh.subdivide(v, f)
    return trimesh.Trimesh(v, f, process=True)


def floating_body(tmesh, draught: float, lid: bool = True, name: str = "visor"):
    """capytaine FloatingBody of the part of ``tmesh`` below z = draught, with Surge and Heave dofs.

    The mesh is translated so that the waterline is z = 0, then ``immersed_part()`` clips it
    (pitfalls: immersed_part clips at z = 0). The lid is generated on the interior waterplane
    slightly below z = 0 (1 % of the wetted depth) against irregular frequencies.
    """
    cpt = _capytaine()
    m = cpt.Mesh(np.asarray(tmesh.vertices, float) - np.array([0.0, 0.0, draught]),
                 np.asarray(tmesh.faces), name=name)
    hull = m.immersed_part()
    # faces lying in the waterplane (the top of a visor submerged to its top) are not wetted
    zf = hull.vertices[np.asarray(hull.faces)][:, :, 2]
    flat = np.all(np.abs(zf) < 1e-9, axis=1)
    if np.any(flat):
        hull = hull.extract_faces(np.nonzero(~flat)[0])
    lid_mesh = None
    if lid:
        depth = -float(hull.vertices[:, 2].min())
        lid_mesh = hull.generate_lid(z=-0.01 * depth)
        if lid_mesh.nb_faces == 0:
            lid_mesh = None
    body = cpt.FloatingBody(mesh=hull, lid_mesh=lid_mesh, name=name)
    body.add_translation_dof(name="Surge", direction=(1.0, 0.0, 0.0))
    body.add_translation_dof(name="Heave", direction=(0.0, 0.0, 1.0))
    return body.immersed_part()


def radiation_coefficients(body, omegas, rho=RHO_SEA, dofs=("Heave", "Surge")):
    """Added mass [kg] and damping [kg/s] of ``body`` for each dof at each omega (rad/s).

    Infinite depth, zero speed. Returns dict dof -> (added_mass (nω,), damping (nω,)).
    """
    cpt = _capytaine()
    solver = cpt.BEMSolver()
    out = {d: (np.zeros(len(omegas)), np.zeros(len(omegas))) for d in dofs}
    for i, w in enumerate(omegas):
        for d in dofs:  # same body and frequency: the influence matrices are reused (cached)
            pb = cpt.RadiationProblem(body=body, radiating_dof=d, omega=float(w), rho=rho,
                                      water_depth=np.inf, g=G)
            res = solver.solve(pb, keep_details=False)
            out[d][0][i] = res.added_mass[d]
            out[d][1][i] = res.radiation_damping[d]
    return out


def hemisphere_heave(ka, radius=1.0, resolution=(24, 48), lid=True, rho=1000.0):
    """Heave added mass and damping of a floating hemisphere, nondimensional as in Hulme (1982):
    A = a33 / (ρ 2/3 π R³), B = b33 / (ρ ω 2/3 π R³), at wavenumbers k = ka / R (deep water)."""
    cpt = _capytaine()
    ka = np.atleast_1d(np.asarray(ka, float))
    mesh = cpt.mesh_sphere(radius=radius, center=(0, 0, 0), resolution=resolution).immersed_part()
    lid_mesh = mesh.generate_lid(z=-0.01 * radius) if lid else None
    body = cpt.FloatingBody(mesh=mesh, lid_mesh=lid_mesh)
    body.add_translation_dof(name="Heave", direction=(0.0, 0.0, 1.0))
    omega = np.sqrt(ka / radius * G)
    c = radiation_coefficients(body, omega, rho=rho, dofs=("Heave",))["Heave"]
    vol = 2.0 / 3.0 * np.pi * radius**3
    return c[0] / (rho * vol), c[1] / (rho * omega * vol), mesh.nb_faces


def visor_coefficients(source, draughts, n: int = DEFAULT_N, freqs_hz=FREQUENCIES_HZ, lid=True,
                       rho=RHO_SEA, progress=True):
    """Heave m33, b33 and surge m11, b11 of the visor clipped at each draught (VALC106 §3.3.1).

    ``source``: a VisorGeometry or a closed trimesh (hull frame, m). Returns a dict of arrays
    with shape (n_draughts, n_freqs): m33_kg, b33_kg_per_s, m11_kg, b11_kg_per_s, and the panel
    counts (n_draughts,): hull_panels, lid_panels.
    """
    from tqdm import tqdm

    draughts = np.atleast_1d(np.asarray(draughts, float))
    omegas = 2.0 * np.pi * np.asarray(freqs_hz, float)
    nd, nf = len(draughts), len(omegas)
    out = {k: np.zeros((nd, nf)) for k in ("m33_kg", "b33_kg_per_s", "m11_kg", "b11_kg_per_s")}
    out["hull_panels"] = np.zeros(nd, int)
    out["lid_panels"] = np.zeros(nd, int)
    it = tqdm(list(enumerate(draughts)), desc="capytaine draughts", unit="draught",
              disable=not progress, file=sys.stderr)
    for i, d in it:
        body = floating_body(wetted_trimesh(source, d, n), d, lid=lid)
        out["hull_panels"][i] = body.mesh.nb_faces
        out["lid_panels"][i] = 0 if body.lid_mesh is None else body.lid_mesh.nb_faces
        c = radiation_coefficients(body, omegas, rho=rho)
        out["m33_kg"][i], out["b33_kg_per_s"][i] = c["Heave"]
        out["m11_kg"][i], out["b11_kg_per_s"][i] = c["Surge"]
    return out


# ----------------------------------------------------------------------------------------------
# Tables
# ----------------------------------------------------------------------------------------------
def table_draughts(z_low, z_top, step=0.1):
    """Table draughts from z_low to z_top at ``step`` (z_top included), m."""
    require_positive("step", step)
    k = int(np.floor((z_top - z_low) / step + 1e-9))
    d = z_low + step * np.arange(k + 1)
    if z_top - d[-1] > 1e-9:
        d = np.append(d, z_top)
    return np.round(d, 9)


def _pchip_from_zero(z_low, zb, values, d):
    """Monotone (PCHIP) interpolation through (z_low, 0) and the panel-method points."""
    from scipy.interpolate import PchipInterpolator

    x = np.concatenate([[z_low], zb])
    y = np.concatenate([[0.0], values])
    return np.clip(PchipInterpolator(x, y)(np.clip(d, z_low, zb[-1])), 0.0, None)


def build_tables(source=None, out_dir=None, n: int = DEFAULT_N, levels: int = DEFAULT_LEVELS,
                 step: float = 0.1, freqs_hz=FREQUENCIES_HZ, lid: bool = True, progress: bool = True,
                 command: str | None = None, write_stl: bool = True):
    """Build and write the visor tables (VALC106 §3.3.1-3.3.2).

    Writes to ``out_dir``: visor.stl (when ``write_stl``), visor_hydro.csv (HYDRO_COLUMNS,
    panel-method values interpolated onto the exact-clipping draughts), visor_hydrostatics.csv
    (HYDROSTATICS_COLUMNS), visor_bem_points.csv (raw per-frequency panel-method values) and
    visor_hydro_provenance.json. Returns the provenance dict.
    """
    from .paths import ESTONIA_DIR

    out_dir = Path(out_dir) if out_dir is not None else ESTONIA_DIR
    out_dir.mkdir(parents=True, exist_ok=True)
    geom = source if source is not None else VisorGeometry()
    if isinstance(geom, VisorGeometry):
        mesh = visor_mesh(geom)
        src_desc = {"kind": "parametric", "geometry": {k: float(v) for k, v in vars(geom).items()}}
    else:
        mesh = geom
        src_desc = {"kind": "user mesh", "faces": int(len(mesh.faces))}
        wetted_trimesh(mesh, float(mesh.vertices[:, 2].max()), n)  # fail early on a too-fine mesh
    z_low = float(mesh.vertices[:, 2].min())
    z_top = float(mesh.vertices[:, 2].max())
    if int(levels) < 12:
        raise VisorInputError(f"levels must be >= 12 (VALC106 §3.3.1 needs the range covered), got {levels}")
    t0 = _dt.datetime.now(_dt.UTC)

    d_tab = table_draughts(z_low, z_top, step)
    hs = hydrostatics_by_clipping(mesh, d_tab)
    d_bem = np.linspace(z_low, z_top, int(levels) + 1)[1:]
    co = visor_coefficients(geom, d_bem, n=n, freqs_hz=freqs_hz, lid=lid, progress=progress)
    m33 = co["m33_kg"].max(1)
    b33 = co["b33_kg_per_s"].max(1)
    m11 = co["m11_kg"].max(1)

    hydro = {
        "draught_m": d_tab,
        "volume_m3": hs["volume_m3"],
        "waterplane_area_m2": hs["waterplane_area_m2"],
        "m33_kg": _pchip_from_zero(z_low, d_bem, m33, d_tab),
        "b33_kg_per_s": _pchip_from_zero(z_low, d_bem, b33, d_tab),
        "m11_kg": _pchip_from_zero(z_low, d_bem, m11, d_tab),
    }
    assert tuple(hydro) == HYDRO_COLUMNS
    write_csv(out_dir / "visor_hydro.csv", hydro, fmt="%.8g")
    write_csv(out_dir / "visor_hydrostatics.csv", {k: hs[k] for k in HYDROSTATICS_COLUMNS}, fmt="%.8g")
    points = {"draught_m": d_bem}
    for j, f in enumerate(freqs_hz):
        tag = f"{f:.3f}Hz".replace(".", "p")
        points[f"m33_kg_{tag}"] = co["m33_kg"][:, j]
        points[f"b33_kg_per_s_{tag}"] = co["b33_kg_per_s"][:, j]
        points[f"m11_kg_{tag}"] = co["m11_kg"][:, j]
    vol_b = hydrostatics_by_clipping(mesh, d_bem)["volume_m3"]
    points["volume_m3"] = vol_b
    points["hull_panels"] = co["hull_panels"]
    points["lid_panels"] = co["lid_panels"]
    write_csv(out_dir / "visor_bem_points.csv", points, fmt="%.8g")
    if write_stl:
        mesh.export(out_dir / "visor.stl")

    from .visor import VisorTables

    tables = VisorTables(hydro, z_low=z_low, z_top=z_top)
    prov = {
        "description": "Bow visor tables, VALC106 §3.3.1-3.3.2 (visor-mj issue 4)",
        "created_utc": t0.isoformat(timespec="seconds"),
        "command": command or "python scripts/make_visor_tables.py",
        "source": src_desc,
        "mesh_sha256": mesh_sha256(mesh),
        "mesh_faces": int(len(mesh.faces)),
        "z_low_m": z_low,
        "z_top_m": z_top,
        "table_step_m": float(step),
        "rho_kg_per_m3": RHO_SEA,
        "g_m_per_s2": G,
        "capytaine_version": capytaine_version(),
        "green_function": "Delhommeau (capytaine default), infinite depth, zero speed",
        "frequencies_hz": [float(f) for f in freqs_hz],
        "max_over_frequencies": True,
        "lid": bool(lid),
        "panel_resolution_n": int(n),
        "bem_draughts_m": [float(x) for x in d_bem],
        "hull_panels": [int(x) for x in co["hull_panels"]],
        "lid_panels": [int(x) for x in co["lid_panels"]],
        "interpolation": "m33, b33, m11 onto table draughts: PCHIP through (z_low, 0) and the panel points",
        "cubic_fit_m33": [float(c) for c in tables.m33_coeffs],
        "cubic_fit_b33": [float(c) for c in tables.b33_coeffs],
        "cubic_fit_variable": "u = draught - z_low [m]; value = c1 u + c2 u^2 + c3 u^3",
        "elapsed_s": round((_dt.datetime.now(_dt.UTC) - t0).total_seconds(), 1),
    }
    atomic_write_text(out_dir / "visor_hydro_provenance.json", json.dumps(prov, indent=2) + "\n")
    return prov
