"""Pressure integration over the visor mesh (the ``"pressure"`` horizontal model).

This module owns the clipping of mesh triangles below a water level and :class:`PressureTable`, the
hydrostatic and Froude-Krylov pressure integrals of the wetted outer panels tabulated against d.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import VisorInputError
from .params import X_B_HULL
from .tables import lerp_rows

__all__ = [
    "PressureTable"
]


# --------------------------------------------------------------------------------------------
# Pressure integration over the visor mesh ("pressure" horizontal model)
# --------------------------------------------------------------------------------------------
def _clip_below(tri, level):
    """Clip triangles (n, 3, 3) to z <= level. Returns the sub-triangles (m, 3, 3), vectorised.

    A crossing triangle's clipped polygon walks its edges in winding order (vertex 0, edge 0-1,
    vertex 1, edge 1-2, vertex 2, edge 2-0), keeping the vertices below the level and the edge
    intersections; the polygon (3 or 4 points) is fanned from its first point, so the winding is kept.
    """
    tri = np.asarray(tri, dtype=float)
    z = tri[:, :, 2]
    below = z <= level
    nb = below.sum(axis=1)
    full = tri[nb == 3]
    cut = (nb == 1) | (nb == 2)
    if not cut.any():
        return full
    t = tri[cut]
    b = below[cut]
    q = np.roll(t, -1, axis=1)   # the edge a -> a + 1
    bq = np.roll(b, -1, axis=1)
    dz = q[:, :, 2] - t[:, :, 2]
    cross = b != bq
    s = np.where(cross, (level - t[:, :, 2]) / np.where(cross, dz, 1.0), 0.0)
    hit = t + s[:, :, None] * (q - t)
    cand = np.stack([t, hit], axis=2).reshape(-1, 6, 3)          # v0, i01, v1, i12, v2, i20
    valid = np.stack([b, cross], axis=2).reshape(-1, 6)
    order = np.argsort(~valid, axis=1, kind="stable")             # valid points first, in order
    poly = np.take_along_axis(cand, order[:, :, None], axis=1)[:, :4]
    first = poly[:, [0, 1, 2]]
    quad = valid.sum(axis=1) == 4
    second = poly[quad][:, [0, 2, 3]]
    return np.concatenate([full, first, second], axis=0)


@dataclass
class PressureTable:
    """Integrals of the visor mesh's wetted outer panels against the water level d (hull frame).

    For each d on a grid (pressure acting on the body is −p n, n outward):
      ``hs_force`` (n, 3): ∫ (d − z)(−n) dS  (× ρg gives the hydrostatic force, eq. 10 with p_s)
      ``hs_moment`` (n, 3): ∫ (r − ref) × (d − z)(−n) dS
      ``fk_force`` (n, 3): ∫ (−n) dS over the wetted panels (× ρgη gives the Froude-Krylov force, eq. 13)
      ``fk_moment`` (n, 3): ∫ (r − ref) × (−n) dS
      ``band_normal`` (n, 3): mean inward normal of the panels within ``band`` m below d (unit vector)
    Panels of the back bulkhead (outward normal within 10° of −x) are inside the hull and excluded.
    """

    draught: np.ndarray
    ref: np.ndarray
    hs_force: np.ndarray
    hs_moment: np.ndarray
    fk_force: np.ndarray
    fk_moment: np.ndarray
    band_normal: np.ndarray

    @classmethod
    def from_mesh(cls, mesh, z_low: float, z_top: float, ref=(X_B_HULL, 0.0, 0.0), n: int = 120,
                  band: float = 0.5):
        tri = np.asarray(mesh.triangles, dtype=float)
        nrm = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        nn = np.linalg.norm(nrm, axis=1)
        keep = nn > 0
        tri, nrm = tri[keep], nrm[keep] / nn[keep, None]
        outer = nrm[:, 0] > -np.cos(np.radians(10.0))
        tri = tri[outer]
        ref = np.asarray(ref, dtype=float)
        ds = np.linspace(z_low, z_top, n)
        HF, HM, FF, FM, BN = (np.zeros((n, 3)) for _ in range(5))
        # Panels wholly below a level contribute their whole area: sort them by their top and keep
        # prefix sums of f = -n dS, z_c f, (c - ref) x f and z_c (c - ref) x f, so that at level d
        # the hydrostatic integral is d sum(f) - sum(z_c f) (likewise the moments). Only the panels
        # that the level cuts are clipped (_clip_below).
        zmax = tri[:, :, 2].max(axis=1)
        order = np.argsort(zmax, kind="stable")
        tri, zmax = tri[order], zmax[order]
        zmin = tri[:, :, 2].min(axis=1)

        def panel_terms(t):
            f = -0.5 * np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])   # -(area * outward normal)
            c = t.mean(axis=1)
            m = np.cross(c - ref, f)
            return f, c[:, 2], m

        f_all, cz_all, m_all = panel_terms(tri)

        def prefix(a):
            return np.vstack([np.zeros((1, 3)), np.cumsum(a, axis=0)])

        PF, PG = prefix(f_all), prefix(cz_all[:, None] * f_all)
        PM, PN = prefix(m_all), prefix(cz_all[:, None] * m_all)
        for i, d in enumerate(ds):
            k = int(np.searchsorted(zmax, d, side="right"))          # panels [0, k) wholly below d
            cut = k + np.flatnonzero(zmin[k:] <= d)
            fs, czs, ms = panel_terms(_clip_below(tri[cut], d)) if cut.size else (np.zeros((0, 3)),) * 3
            if k == 0 and fs.shape[0] == 0:
                BN[i] = (-1.0 / np.sqrt(2.0), 0.0, 1.0 / np.sqrt(2.0))
                continue
            if fs.shape[0] == 0:
                czs = np.zeros(0)
            head = d - czs
            HF[i] = d * PF[k] - PG[k] + (head[:, None] * fs).sum(0)
            HM[i] = d * PM[k] - PN[k] + (head[:, None] * ms).sum(0)
            FF[i] = PF[k] + fs.sum(0)
            FM[i] = PM[k] + ms.sum(0)
            # mean inward normal of the wetted panels within `band` below d (all of them if none)
            j0 = int(np.searchsorted(zmax, d - band, side="left"))   # a whole panel in the band has its top there
            near = j0 + np.flatnonzero(cz_all[j0:k] >= d - band)
            inb = czs >= d - band
            if near.size or inb.any():
                bn = f_all[near].sum(0) + fs[inb].sum(0)
            else:
                bn = FF[i]
            nb = np.linalg.norm(bn)
            BN[i] = bn / nb if nb > 0 else (0.0, 0.0, 1.0)
        return cls(ds, ref, HF, HM, FF, FM, BN)

    _COLUMNS = ("hs_force", "hs_moment", "fk_force", "fk_moment", "band_normal")
    #: the columns of :meth:`xz_at`: (column name, component)
    XZ = (("hs_force", 0), ("hs_force", 2), ("fk_force", 0), ("fk_force", 2), ("hs_moment", 1),
          ("fk_moment", 1), ("band_normal", 0), ("band_normal", 2))

    def _lookup(self):
        """The 15 columns (3 per name of ``_COLUMNS``) as contiguous values and forward
        differences on the uniform draught grid, with (d0, 1/step, n) and the cache of
        :func:`~visor_mj.loads.tables.lerp_rows`. Built once."""
        lk = self.__dict__.get("_lk")
        if lk is None:
            d = np.asarray(self.draught, dtype=float)
            h = np.diff(d)
            if d.size < 2 or np.any(h <= 0) or np.ptp(h) > 1e-9 * (d[-1] - d[0]):
                raise VisorInputError("PressureTable: the draught grid must be uniform and increasing")
            V = np.column_stack([np.asarray(getattr(self, c), dtype=float) for c in self._COLUMNS])
            D = np.zeros_like(V)
            D[:-1] = V[1:] - V[:-1]
            lk = self.__dict__["_lk"] = ([np.ascontiguousarray(V[:, k]) for k in range(V.shape[1])],
                                         [np.ascontiguousarray(D[:, k]) for k in range(V.shape[1])],
                                         float(d[0]), (d.size - 1) / float(d[-1] - d[0]), d.size, {})
        return lk

    def _interp(self, d, cols):
        """Columns ``cols`` (indices into the 15) at draughts d: linear on the uniform grid, clamped
        at the top; the forces and moments (columns < 12) are 0 at and below the grid's first draught."""
        vals, difs, d0, inv, n, rows = self._lookup()
        u = np.clip((d - d0) * inv, 0.0, n - 1.0)
        i = np.minimum(u.astype(np.int64), n - 2)
        w = u - i
        out = list(lerp_rows(vals, difs, cols, i, w, rows))
        dry = d <= d0
        if dry.any():
            for k, a in zip(cols, out):
                if k < 12:
                    a[dry] = 0.0
        return out

    def at(self, d):
        """Interpolated columns at draughts d: dict of (len(d), 3) arrays; zero below the grid.

        Linear interpolation on the uniform draught grid, clamped at the top. Below the grid's first
        draught (nothing wetted) the forces and moments are 0 and the band normal is its first
        value, which is exactly what the interpolation gives there.
        """
        d = np.atleast_1d(np.asarray(d, dtype=float))
        c = self._interp(d, range(15))
        return {name: np.stack(c[3 * j:3 * j + 3], axis=1) for j, name in enumerate(self._COLUMNS)}

    def xz_at(self, d):
        """The eight columns the x-z load model uses (:attr:`XZ`), each a 1-D array over d; the same
        interpolation as :meth:`at`."""
        d = np.atleast_1d(np.asarray(d, dtype=float))
        return self._interp(d, [3 * self._COLUMNS.index(c) + k for c, k in self.XZ])
