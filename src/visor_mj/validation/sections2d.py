"""2-D heave coefficients of the Wigley midship section from capytaine (3-D BEM) prisms.

This module owns the BEM side of the 2-D section check: the section y = b (1 - (z/d)^2),
b = 0.15 m, d = 0.1875 m (the Wigley III midship section, Journee 1992) extruded into a prism with
flat end caps, and capytaine's heave added mass and damping of it. The difference
(A(L2) - A(L1)) / (L2 - L1) of two lengths removes the end effects and estimates the 2-D
coefficients per unit length, which visor_mj.strip's Lewis and close-fit sections are checked
against (``scripts/section_2d_check.py`` prints the table; the shipped numbers are
``tests/data/wigley_midship_section_capytaine.json``). Needs the optional ``bem`` extra.
"""
from __future__ import annotations

import numpy as np

from visor_mj.constants import G

RHO = 1000.0
B2, D = 0.15, 0.1875


def prism(length, dx, nz):
    """capytaine Heave body: the parabolic section extruded over ``length`` (m), closed ends."""
    import capytaine as cpt

    nx = max(int(round(length / dx)), 2)
    xs = np.linspace(-length / 2, length / 2, nx + 1)
    zs = -D * np.linspace(0.0, 1.0, nz + 1)
    ys = B2 * (1 - (zs / D) ** 2)
    verts, faces = [], []

    def v(p):
        verts.append(p)
        return len(verts) - 1

    for s in (1.0, -1.0):                       # the two sides
        grid = [[v((x, s * ys[j] if j < nz else 0.0, zs[j])) for j in range(nz + 1)] for x in xs]
        for i in range(nx):
            for j in range(nz):
                q = [grid[i][j], grid[i][j + 1], grid[i + 1][j + 1], grid[i + 1][j]]
                faces.append(q[::-1] if s > 0 else q)
    for x, sgn in ((xs[0], -1.0), (xs[-1], 1.0)):  # end caps, strips between the mirrored sides
        for j in range(nz):
            q = [v((x, ys[j], zs[j])), v((x, -ys[j], zs[j])), v((x, -ys[j + 1] if j + 1 < nz else 0.0, zs[j + 1])),
                 v((x, ys[j + 1] if j + 1 < nz else 0.0, zs[j + 1]))]
            faces.append(q if sgn > 0 else q[::-1])
    cpt.set_logging("ERROR")
    mesh = cpt.Mesh(np.array(verts), np.array(faces)).merged()
    # outward normals: each of int x n_x, int y n_y, int z n_z dS is the volume (the open waterplane
    # z = 0 adds nothing to any of them)
    vol = np.sum(mesh.faces_centers * mesh.faces_normals * mesh.faces_areas[:, None], axis=0)
    if not np.allclose(vol, 4 / 3 * B2 * D * length, rtol=0.02):
        raise RuntimeError(f"prism mesh volumes {np.round(vol, 5)} m3: normals or closure wrong")
    lid = mesh.generate_lid(z=-0.01 * D)
    return cpt.FloatingBody(mesh=mesh, lid_mesh=lid, dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0))
                            ).with_only_dofs(["Heave"]), mesh.nb_faces


def bem_heave(length, omega, dx, nz):
    """capytaine heave added mass (kg) and damping (kg/s) of the prism of ``length`` (m) at the
    frequencies ``omega`` (rad/s), with ``prism``'s panels: (added mass, damping, panel count)."""
    import capytaine as cpt

    body, npan = prism(length, dx, nz)
    pbs = [cpt.RadiationProblem(body=body, radiating_dof="Heave", omega=w, rho=RHO, g=G) for w in omega]
    res = cpt.BEMSolver().solve_all(pbs, progress_bar=False)
    ds = cpt.assemble_dataset(res)
    return (ds.added_mass.sel(radiating_dof="Heave", influenced_dof="Heave").values,
            ds.radiation_damping.sel(radiating_dof="Heave", influenced_dof="Heave").values, npan)
