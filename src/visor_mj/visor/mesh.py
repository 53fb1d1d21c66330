"""Meshes of the visor: the parametric surface, its shell inertia and its convex decomposition.

This module owns the watertight triangulated surface of a :class:`~visor_mj.visor.geometry.VisorGeometry`
(:func:`visor_mesh`, outward normals by construction), a mesh's fingerprint for provenance
(:func:`mesh_sha256`), the centre of mass and inertia of a uniform shell on a mesh
(:func:`shell_inertia`) and the convex parts of the MuJoCo collision geoms
(:func:`convex_decomposition`, :func:`union_volume`). A user's mesh is checked in
:mod:`visor_mj.visor.user_mesh`.
"""
from __future__ import annotations

import hashlib

import numpy as np

from ..errors import VisorInputError
from .geometry import VisorGeometry

__all__ = ["visor_mesh", "mesh_sha256", "shell_inertia", "convex_decomposition", "union_volume"]


def _grid_faces(idx):
    """Two triangles per quad of an index grid idx[r, c]; diagonal from (r, c+1) to (r+1, c)."""
    a = idx[:-1, :-1].ravel()
    b = idx[:-1, 1:].ravel()
    c = idx[1:, 1:].ravel()
    d = idx[1:, :-1].ravel()
    return np.concatenate([np.stack([a, b, d], 1), np.stack([b, c, d], 1)])


def _orient(v, f, outward):
    """Flip the faces f (one consistently wound grid part) when their mean normal points against
    ``outward`` (a unit vector): each part of the visor surface faces one way (port +y, starboard
    -y, back bulkhead -x, deck +z), so its orientation is decided by the sum over its faces."""
    tri = v[f]
    nrm = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    return f[:, ::-1] if float(np.sum(nrm @ np.asarray(outward, float))) < 0 else f


def _structured_mesh(geom: VisorGeometry, z_rows, n_s: int, n_y: int):
    """Closed triangulated surface of the parametric visor through the given z rows.

    Every part is oriented outward by construction (:func:`_orient`); the result is checked to be
    watertight, consistently wound and of positive volume.
    """
    import trimesh

    z_rows = np.asarray(z_rows, dtype=float)
    s = np.linspace(0.0, 1.0, n_s + 1)
    eta = np.linspace(-1.0, 1.0, n_y + 1)
    verts, faces = [], []
    n0 = 0

    def add(v):
        nonlocal n0
        v = v.reshape(-1, 3) if v.ndim == 3 else v
        verts.append(v)
        n0 += len(v)

    Z, S = np.meshgrid(z_rows, s, indexing="ij")
    X = geom.x_bulkhead + S * (geom.stem_x(Z) - geom.x_bulkhead)
    Y = geom.bulkhead_half_breadth(Z) * (1.0 - S**geom.q)
    for sign in (1.0, -1.0):  # port, starboard sides
        idx = n0 + np.arange(Z.size).reshape(Z.shape)
        add(np.stack([X, sign * Y, Z], -1).reshape(-1, 3))
        faces.append(_orient(np.concatenate(verts), _grid_faces(idx), (0.0, sign, 0.0)))
    # back bulkhead, x = x_bulkhead
    Zb, E = np.meshgrid(z_rows, eta, indexing="ij")
    idx = n0 + np.arange(Zb.size).reshape(Zb.shape)
    add(np.stack([np.full_like(Zb, geom.x_bulkhead), geom.bulkhead_half_breadth(Zb) * E, Zb], -1).reshape(-1, 3))
    faces.append(_orient(np.concatenate(verts), _grid_faces(idx), (-1.0, 0.0, 0.0)))
    # top deck, z = z_top
    St, Et = np.meshgrid(s, eta, indexing="ij")
    zt = z_rows[-1]
    Xt = geom.x_bulkhead + St * (geom.stem_x(zt) - geom.x_bulkhead)
    Yt = geom.bulkhead_half_breadth(zt) * (1.0 - St**geom.q) * Et
    idx = n0 + np.arange(St.size).reshape(St.shape)
    add(np.stack([Xt, Yt, np.full_like(Xt, zt)], -1).reshape(-1, 3))
    faces.append(_orient(np.concatenate(verts), _grid_faces(idx), (0.0, 0.0, 1.0)))

    mesh = trimesh.Trimesh(np.concatenate(verts), np.concatenate(faces), process=True)
    mesh.update_faces(mesh.nondegenerate_faces())
    mesh.remove_unreferenced_vertices()
    if not (mesh.is_watertight and mesh.is_winding_consistent) or mesh.volume <= 0:
        raise RuntimeError("internal error: parametric visor mesh is not a closed outward surface")
    return mesh


def visor_mesh(geom: VisorGeometry | None = None, n_z: int = 36, n_s: int = 48, n_y: int = 32,
               z_cut: float | None = None, n_below: int | None = None):
    """Watertight triangulated visor surface (trimesh.Trimesh), outward normals, hull frame.

    Parameters
    ----------
    geom : VisorGeometry, optional
        The shape (default: the Estonia visor).
    n_z, n_s, n_y : int
        Rows from ``z_low`` to ``z_top``, divisions along the waterline (bulkhead to stem) and
        across the back bulkhead / deck.
    z_cut, n_below : float, int, optional
        Put a row of vertices exactly at height ``z_cut`` with ``n_below`` rows below it (the
        rest of the ``n_z`` rows above). Used to build panel meshes that clip cleanly at a
        draught (VALC106 §3.3.1: the visor clipped at each waterline).
    """
    geom = VisorGeometry() if geom is None else geom
    for name, v in (("n_z", n_z), ("n_s", n_s), ("n_y", n_y)):
        if int(v) < 2:
            raise VisorInputError(f"{name} must be an integer >= 2, got {v!r}")
    if z_cut is None or z_cut >= geom.z_top:
        rows = np.linspace(geom.z_low, geom.z_top, int(n_z) + 1)
    else:
        if not z_cut > geom.z_low:
            raise VisorInputError(f"z_cut must be above z_low={geom.z_low}, got {z_cut}")
        nb = int(n_below) if n_below else max(2, int(round(n_z * (z_cut - geom.z_low) / (geom.z_top - geom.z_low))))
        na = max(1, int(n_z) - nb)
        rows = np.concatenate([np.linspace(geom.z_low, z_cut, nb + 1),
                               np.linspace(z_cut, geom.z_top, na + 1)[1:]])
    return _structured_mesh(geom, rows, int(n_s), int(n_y))


def mesh_sha256(mesh) -> str:
    """SHA-256 of a mesh's vertex and face arrays (for provenance)."""
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(mesh.vertices, dtype="<f8").tobytes())
    h.update(np.ascontiguousarray(mesh.faces, dtype="<i8").tobytes())
    return h.hexdigest()


def shell_inertia(mesh, mass, face_mask=None):
    """Centre of mass and 3x3 inertia about it of a uniform thin shell on the mesh faces.

    Exact for flat triangles: ∫ r rᵀ dA = A/12 (Σ v vᵀ + s sᵀ), s = Σ v. kg, m, kg m².
    """
    tri = np.asarray(mesh.triangles, float)
    if face_mask is not None:
        tri = tri[face_mask]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    sigma = mass / area.sum()
    com = (area[:, None] * tri.mean(axis=1)).sum(0) / area.sum()
    s = tri.sum(axis=1)
    second = (area[:, None, None] / 12.0) * (np.einsum("nki,nkj->nij", tri, tri) + np.einsum("ni,nj->nij", s, s))
    S = sigma * second.sum(0)  # ∫ r rᵀ dm about the origin
    S_c = S - mass * np.outer(com, com)
    inertia = np.trace(S_c) * np.eye(3) - S_c
    return com, inertia


def convex_decomposition(mesh, threshold=0.05, max_convex_hull=-1, seed=0, **kwargs):
    """Approximate convex decomposition with coacd; returns a list of trimesh.Trimesh parts."""
    import coacd
    import trimesh

    coacd.set_log_level("error")
    m = coacd.Mesh(np.asarray(mesh.vertices, float), np.asarray(mesh.faces, np.int64))
    parts = coacd.run_coacd(m, threshold=threshold, max_convex_hull=max_convex_hull, seed=seed, **kwargs)
    return [trimesh.Trimesh(v, f, process=True).convex_hull for v, f in parts]


def union_volume(parts, pitch=None, samples=400_000, seed=0):
    """Volume of the union of convex parts by Monte Carlo point sampling in their bounding box, m3.

    Returns (volume, standard error). Points are tested against each convex hull's face planes.
    """
    rng = np.random.default_rng(seed)
    lo = np.min([p.bounds[0] for p in parts], axis=0)
    hi = np.max([p.bounds[1] for p in parts], axis=0)
    pts = lo + (hi - lo) * rng.random((samples, 3))
    inside = np.zeros(samples, bool)
    for p in parts:
        n = p.face_normals
        off = np.einsum("ij,ij->i", n, p.triangles[:, 0])
        inside |= np.all(pts @ n.T - off <= 1e-9, axis=1)
    box = float(np.prod(hi - lo))
    frac = inside.mean()
    return box * frac, box * np.sqrt(frac * (1 - frac) / samples)
