"""The hydrodynamic load on a visor that has moved: its own wetted panels at its own pose (issue 17, item 3).

Once a lock has failed, the visor's pose relative to the hull is no longer the closed one, so the
tables of the closed visor (:class:`visor_mj.loads.PressureTable`, the relative-flow table) no
longer describe its wetted surface. :class:`PosedPanels` keeps the outer panels of the visor mesh
(hull frame, closed pose; the back bulkhead's panels left out, as the tables do) and integrates,
for any rigid pose ``P' = h' + A (P − h)`` of the visor:

* **a, pressure**: ρg(d − z) + ρgη·[Froude-Krylov] on the panels below the water level d, each
  panel cut by the waterline clipped (:func:`visor_mj.loads._clip_below`); with ``A = I, h' = h``
  it is the closed visor's pressure table (tested);
* **c, relative flow**: the stagnation pressure C_p ½ρ|U_r|²(n·Û_r)² on each wetted panel facing
  the flow, with U_r the water's velocity past *that panel*: the ship's speed and the orbital
  velocity minus the panel's own velocity (the moving visor's), so an opening or falling visor
  meets the water with its own motion. With the visor at rest in its closed pose it is the closed
  model's relative-flow force.

Everything is vectorised over the panels (numpy, no Python loop over panels). The outputs are
in the frame of the points given (the hull frame while the visor hangs on the hull, the world
frame for a free visor), moments about +y through the reference point given, as in
:mod:`visor_mj.bowload` (``M_y = r_z F_x − r_x F_z``).
"""
from __future__ import annotations

import numpy as np

from ..loads import RHO, G, _clip_below

__all__ = ["PosedPanels"]


class PosedPanels:
    """The outer panels of the visor mesh, for loads at any rigid pose (module docstring)."""

    def __init__(self, mesh, hinge):
        tri = np.asarray(mesh.triangles, dtype=float)
        nrm = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        nn = np.linalg.norm(nrm, axis=1)
        keep = nn > 0
        tri, nrm = tri[keep], nrm[keep] / nn[keep, None]
        outer = nrm[:, 0] > -np.cos(np.radians(10.0))        # not the back bulkhead (inside the hull)
        self.hinge = np.asarray(hinge, dtype=float)
        self.tri = tri[outer]                                # (n, 3, 3) hull frame, closed pose
        self.rel = self.tri - self.hinge                     # relative to the hinge
        area = 0.5 * np.linalg.norm(np.cross(self.tri[:, 1] - self.tri[:, 0], self.tri[:, 2] - self.tri[:, 0]), axis=1)
        self.area = float(area.sum())

        # the vertices as flat coordinate arrays (3n,): the water-level test is three multiply-adds
        flat = self.rel.reshape(-1, 3)
        self._flat = np.ascontiguousarray(flat)
        self._xyz = [np.ascontiguousarray(flat[:, c]) for c in range(3)]

    def posed(self, A, h_new, level=None):
        """The panels at the pose ``P' = h_new + A (P − hinge)`` (n, 3, 3); with ``level``, only
        those that reach below z = level (the others stay dry)."""
        A = np.asarray(A, float)
        h_new = np.asarray(h_new, float)
        n = self.rel.shape[0]
        if level is None:
            return (self._flat @ A.T + h_new).reshape(n, 3, 3)
        x, y, z = self._xyz
        zz = (A[2, 0] * x + A[2, 1] * y + A[2, 2] * z).reshape(n, 3)
        zmin = np.minimum(np.minimum(zz[:, 0], zz[:, 1]), zz[:, 2])
        sel = zmin <= level - h_new[2]
        return (self.rel[sel].reshape(-1, 3) @ A.T + h_new).reshape(-1, 3, 3)

    def wet(self, A, h_new, level):
        """The wetted parts of the panels at a pose: (centroids (m, 3), −n dS (m, 3)), the panels cut by
        the waterline z = level clipped."""
        return self.wetted(self.posed(A, h_new, level), level)

    @staticmethod
    def wetted(tri, level):
        """The parts of the panels ``tri`` below z = level: centroids and −n dS (inward area vectors)."""
        if tri.shape[0] == 0:
            e = np.zeros((0, 3))
            return e, e
        z0, z1, z2 = tri[:, 0, 2], tri[:, 1, 2], tri[:, 2, 2]
        zmax = np.maximum(np.maximum(z0, z1), z2)
        zmin = np.minimum(np.minimum(z0, z1), z2)
        full = tri[zmax <= level]
        cut = tri[(zmin <= level) & (zmax > level)]
        if cut.shape[0]:
            full = np.concatenate([full, _clip_below(cut, level)])
        a, b, c = full[:, 0], full[:, 1], full[:, 2]
        u, v = b - a, c - a
        f = np.empty_like(u)
        f[:, 0] = -0.5 * (u[:, 1] * v[:, 2] - u[:, 2] * v[:, 1])
        f[:, 1] = -0.5 * (u[:, 2] * v[:, 0] - u[:, 0] * v[:, 2])
        f[:, 2] = -0.5 * (u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
        return (a + b + c) * (1.0 / 3.0), f

    @staticmethod
    def pressure(wet, level, eta_fk, ref, rho=RHO, g=G):
        """Group a on the wetted panels ``wet`` (:meth:`wet`) at water level ``level`` (their frame):
        (fx, fz, my about +y through ``ref``, wetted area). ``eta_fk``: the Froude-Krylov elevation
        (0 for "consistent")."""
        c, f = wet
        if c.shape[0] == 0:
            return 0.0, 0.0, 0.0, 0.0
        p = rho * g * ((level - c[:, 2]) + eta_fk)
        fx, fz = f[:, 0], f[:, 2]
        rx, rz = c[:, 0] - ref[0], c[:, 2] - ref[2]
        area = float(np.sqrt(fx * fx + f[:, 1] * f[:, 1] + fz * fz).sum())
        return float(p @ fx), float(p @ fz), float(p @ (rz * fx - rx * fz)), area

    @staticmethod
    def flow(wet, u_water, v_ref, omega_y, ref_point, ref, coefficient, rho=RHO):
        """Group c on the wetted panels ``wet``: (fx, fz, my about +y through ``ref``) of the
        stagnation pressure on the panels facing the flow. ``u_water``: the water's velocity (x, z)
        in their frame (the ship's speed and the orbital velocity); the panels move with the
        rigid-body velocity ``v_ref`` (x, z) at ``ref_point`` and the angular velocity ``omega_y``
        about +y."""
        c, f = wet
        if c.shape[0] == 0:
            return 0.0, 0.0, 0.0
        fx, fy, fz = f[:, 0], f[:, 1], f[:, 2]
        a = np.sqrt(fx * fx + fy * fy + fz * fz)
        ok = a > 0
        if not ok.all():
            c, fx, fz, a = c[ok], fx[ok], fz[ok], a[ok]
        rx, rz = c[:, 0] - ref_point[0], c[:, 2] - ref_point[2]
        # v = v_ref + ω ŷ × r = v_ref + ω (r_z, ., −r_x)
        ux = u_water[0] - (v_ref[0] + omega_y * rz)
        uz = u_water[1] - (v_ref[1] - omega_y * rx)
        q2 = ux * ux + uz * uz
        sp = np.sqrt(q2)
        # n_out = −f/a: facing the flow where n·U < 0, i.e. f·U > 0
        cosn = np.where(sp > 0, (fx * ux + fz * uz) / (a * np.where(sp > 0, sp, 1.0)), 0.0)
        p = coefficient * 0.5 * rho * q2 * np.maximum(cosn, 0.0) ** 2
        rx2, rz2 = c[:, 0] - ref[0], c[:, 2] - ref[2]
        return float(p @ fx), float(p @ fz), float(p @ (rz2 * fx - rx2 * fz))
