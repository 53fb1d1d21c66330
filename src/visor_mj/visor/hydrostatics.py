"""Exact hydrostatics of a closed visor mesh clipped at a water level (VALC106 eq. 11, 14).

This module owns :func:`hydrostatics_by_clipping` (volume, waterplane area and their centroids at
each draught, exact for the polyhedron) and the columns of the hydrostatics table it fills
(:data:`HYDROSTATICS_COLUMNS`).
"""
from __future__ import annotations

import numpy as np

__all__ = ["HYDROSTATICS_COLUMNS", "hydrostatics_by_clipping"]

#: Column names of the shipped hydrostatics (centroid) table.
HYDROSTATICS_COLUMNS = (
    "draught_m", "volume_m3", "waterplane_area_m2",
    "buoyancy_x_m", "buoyancy_y_m", "buoyancy_z_m",
    "waterplane_x_m", "waterplane_y_m",
)


def hydrostatics_by_clipping(mesh, draughts):
    """Exact hydrostatics of a closed mesh clipped at each water level d (m above baseline).

    At or above the top of the mesh the limit from below is returned (full volume, the area of
    the top), i.e. the table is clamped there. The faces are clipped at z = d and the integrals are
    taken over the wetted surface with the divergence theorem, so no cap is needed (the integrands
    vanish on z = d):
    ∇ = ∮ (z-d) n_z dS, ∇ x_B = ∮ x (z-d) n_z dS, ∇ z_B = ∮ (z²-d²)/2 n_z dS,
    A_wv = -∮ n_z dS, A_wv x_F = -∮ x n_z dS. Triangle integrals use the edge-midpoint rule,
    exact for these (at most quadratic) integrands, so the result is exact for the polyhedron.

    Returns a dict of arrays: draught_m, volume_m3, waterplane_area_m2, buoyancy_{x,y,z}_m,
    waterplane_{x,y}_m (centroids NaN where the volume/area is zero).
    """
    from trimesh.intersections import slice_faces_plane

    d_all = np.atleast_1d(np.asarray(draughts, dtype=float))
    out = {k: np.zeros(d_all.shape) for k in HYDROSTATICS_COLUMNS}
    out["draught_m"] = d_all.copy()
    V = np.asarray(mesh.vertices, float)
    F = np.asarray(mesh.faces)
    zmin, zmax = V[:, 2].min(), V[:, 2].max()
    for i, d in enumerate(d_all):
        # at or above the top: the limit from below (full volume, the top's area: clamped)
        d = min(d, zmax - 1e-9 * max(1.0, abs(zmax)))
        if d <= zmin:
            vol = area = 0.0
            cb = np.full(3, np.nan)
            cf = np.full(2, np.nan)
        else:
            v, f = slice_faces_plane(V, F, plane_normal=np.array([0.0, 0.0, -1.0]),
                                     plane_origin=np.array([0.0, 0.0, d]))[:2]
            tri = v[f]
            nvec = 0.5 * np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
            nz = nvec[:, 2]
            mid = 0.5 * (tri + np.roll(tri, -1, axis=1))  # edge midpoints (n, 3, 3)
            x, y, z = mid[..., 0], mid[..., 1], mid[..., 2]
            zeta = z - d

            def integ(fun, nz=nz):
                return float(np.sum(nz * fun.mean(axis=1)))

            vol = integ(zeta)
            area = -integ(np.ones_like(x))
            ax = -integ(x) / area if area > 0 else np.nan
            ay = -integ(y) / area if area > 0 else np.nan
            if vol > 0:
                cb = np.array([integ(x * zeta), integ(y * zeta), integ(0.5 * (z**2 - d**2))]) / vol
            else:
                cb = np.full(3, np.nan)
            cf = np.array([ax, ay])
        out["volume_m3"][i] = vol
        out["waterplane_area_m2"][i] = area
        out["buoyancy_x_m"][i], out["buoyancy_y_m"][i], out["buoyancy_z_m"][i] = cb
        out["waterplane_x_m"][i], out["waterplane_y_m"][i] = cf
    return out
