"""The checks of a user's visor mesh (``visor tables --mesh``, a scenario's ``[visor] mesh``).

This module owns :func:`validate_user_mesh` (load a mesh file and refuse, in one line, a mesh
that is not a closed outward surface in metres) and :func:`check_mesh_placement` (refuse a mesh
that is not where the visor is, in the hull frame).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import VisorInputError
from .geometry import VisorGeometry

__all__ = ["validate_user_mesh", "check_mesh_placement"]


def validate_user_mesh(path, geom: VisorGeometry | None = None):
    """Load a user visor mesh (STL/OBJ/PLY, metres, hull frame) and check it.

    Returns the trimesh.Trimesh. Raises :class:`VisorInputError` with one line naming the defect:
    missing/unreadable file, no triangles, not watertight, inconsistent winding, inverted normals,
    implausible units (e.g. millimetres), not placed where the visor is (:func:`check_mesh_placement`,
    against ``geom``, default :class:`VisorGeometry`). The one validator of ``visor tables --mesh``
    and of a scenario's ``[visor] mesh``.
    """
    import trimesh

    p = Path(path)
    if not p.is_file():
        raise VisorInputError(f"mesh: file not found: {p}")
    try:
        mesh = trimesh.load(p, force="mesh", process=True)
    except Exception as exc:  # trimesh raises many types
        raise VisorInputError(f"mesh: cannot read {p.name}: {exc}".splitlines()[0]) from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise VisorInputError(f"mesh: {p.name} contains no triangles")
    mesh.update_faces(mesh.nondegenerate_faces())
    mesh.remove_unreferenced_vertices()
    ext = float(np.max(mesh.extents))
    if ext > 200.0:
        raise VisorInputError(
            f"mesh: {p.name} is {ext:.0f} units across: implausible units (millimetres?); give metres")
    if ext < 0.5:
        raise VisorInputError(f"mesh: {p.name} is {ext:.3g} units across: implausible units; give metres")
    if not mesh.is_watertight:
        n_open = int(len(trimesh.grouping.group_rows(mesh.edges_sorted, require_count=1)))
        raise VisorInputError(
            f"mesh: {p.name} is not watertight ({n_open} open edges); close it with its back bulkhead")
    if not mesh.is_winding_consistent:
        raise VisorInputError(f"mesh: {p.name} has inconsistent face winding (mixed normals)")
    if mesh.volume < 0:
        raise VisorInputError(f"mesh: {p.name} has inverted normals (pointing inwards, negative volume)")
    if mesh.volume < 1e-6 * ext**3:
        raise VisorInputError(f"mesh: {p.name} encloses no volume")
    check_mesh_placement(mesh, geom, name=f"mesh: {p.name}")
    return mesh


def check_mesh_placement(mesh, geom: VisorGeometry | None = None, name: str = "mesh") -> None:
    """Refuse a visor mesh that is not where the visor is, in the hull frame.

    The mesh's bounding box must overlap the visor's box (from ``x_bulkhead`` to the stem,
    ``z_low`` to ``z_top``; default :class:`VisorGeometry`) by at least half of the visor's length
    and height. A mesh in another frame (origin at its own corner, z down, metres from the FP)
    would otherwise run and give loads and moments about the wrong point.
    """
    g = geom or VisorGeometry()
    (x0, _, z0), (x1, _, z1) = np.asarray(mesh.bounds, float)
    vx0, vx1 = g.x_bulkhead, max(g.x_stem_foot, g.x_stem_top)
    ox = min(x1, vx1) - max(x0, vx0)
    oz = min(z1, g.z_top) - max(z0, g.z_low)
    if ox < 0.5 * (vx1 - vx0) or oz < 0.5 * (g.z_top - g.z_low):
        raise VisorInputError(
            f"{name}: lies at x = {x0:.1f}..{x1:.1f} m, z = {z0:.1f}..{z1:.1f} m, but the visor is at "
            f"x = {vx0:.1f}..{vx1:.1f} m, z = {g.z_low:.1f}..{g.z_top:.1f} m: give it in the hull frame "
            "(x from AP forward, z above baseline)")
