"""The parametric MV Estonia hull: its lines, offsets, watertight mesh and capytaine RAOs.

This module owns the geometry behind ``models/estonia`` (``estonia.toml``, ``hull.stl``,
``hull_provenance.json``, written by ``scripts/make_estonia_hull.py``) and the zero-speed capytaine
(3-D BEM) head-sea solve of that hull that the strip-theory RAOs are checked against. capytaine is
imported only inside :func:`capytaine_body` and :func:`bem_head_sea_raos` (the ``bem`` extra).

The lines of VALC106 Fig. 2.1 are not available, so the hull is a parametric form built from
VALC106 Table 2.4 and §2.3. Every number and where it comes from (T2.4 = Table 2.4):

* Lpp 137.4 m (T2.4); FP at x = Lpp where the stem meets the forward draught.
* Draughts T_a 5.75 m, T_f 5.25 m (T2.4, §2.3): the trim line T(x) = T_a + (T_f - T_a) x / Lpp.
* Lwl 144.8 m (T2.4): the stem cuts the trimmed waterline at the FP, so the waterline ends aft at
  x = 137.4 - 144.8 = -7.4 m: an immersed transom at x_T = -7.4 m (ro-ro ferry stern).
  Transom bottom z_tb = 4.9 m (assumption: 0.88 m immersion, typical of ferries of the period).
* Bwl 23.6 m (T2.4) at the waterline of the parallel middle body, B = 24.2 m (T2.4, "beam mld,
  A deck") at the deck: a small flare of the midship section above the waterline.
* Deck at D = 14.3 m above baseline (the foredeck / stem head height used for the hull; the visor
  rises to 15.4 m, VALC106 Table 3.1).
* Midship section: flat bottom, bilge radius R_b = 2.0 m (assumption), wall sides to the waterline.
* Displacement 12,243 m3 (T2.4; 12,365 t at rho 1.01 t/m3, §2.3) and LCB = LCG = 63.7 m (T2.4):
  met by solving for the two waterline-fullness exponents (entrance p_e and run p_r).
* KG 10.5 m, kyy = 0.25 Lwl = 36.2 m (T2.4, §2.3).
* Bow above z_low and forward of the visor's back bulkhead: ``visor_mj.visor.VisorGeometry()``
  half_breadth(x, z) (default parameters; recorded in the provenance). Aft of the bulkhead the
  waterlines above z_low end where they meet the bulkhead section, so y(x_bulkhead, z) =
  VisorGeometry.bulkhead_half_breadth(z) by construction (continuous hull-visor seam).
* Below z_low: a stem from the FP at the forward draught up to the visor's stem foot, a forefoot
  and a bulbous bow (ellipsoidal nose at x = 141 m, centre 2.6 m above baseline, half-width 1.6 m,
  semi-height 2.3 m: assumptions, "slender forebody with a bulbous bow", VALC106 §2.3 / Fig. 2.1).
* Parallel middle body from x = 45 m to x = 80 m (assumption); keel flat aft to x = 18 m, then
  the buttocks rise to the transom bottom.
* The mesh gives every interior point a half-breadth of at least 0.05 m (a stem bar), so the port
  and starboard sheets never touch: the mesh is a closed 2-manifold (watertight).
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from visor_mj.constants import RHO_BALTIC as RHO
from visor_mj.loads import LCG, LPP
from visor_mj.loads import T_AFT as TA
from visor_mj.loads import T_FWD as TF
from visor_mj.visor import VisorGeometry

# Lpp, the draughts T_a, T_f, the LCG and rho of Table 2.4 are those of the load model (visor_mj.loads)
LWL = 144.8
BWL = 23.6
B_DECK = 24.2
DECK = 14.3
VOLUME = 12243.0
KG = 10.5
KYY = 0.25 * LWL
X_T = LPP - LWL  # transom, m from AP
Z_TB = 4.9
R_BILGE = 2.0
X_PA, X_PF = 45.0, 80.0
X_KEEL_AFT = 18.0
BULB = dict(x_nose=141.0, x_c=134.0, z_c=2.6, half_width=1.6, semi_height=2.3, aft_length=22.0)
Y_MIN = 0.05


def draught_at(x):
    return TA + (TF - TA) * np.asarray(x, dtype=float) / LPP


class EstoniaLines:
    """Half-breadth y(x, z) of the parametric hull (hull frame, m)."""

    def __init__(self, p_e=2.0, p_r=2.0, visor: VisorGeometry | None = None):
        self.p_e = float(p_e)
        self.p_r = float(p_r)
        self.v = visor or VisorGeometry()

    # ---- sections and profile
    def b_mid(self, z):
        z = np.asarray(z, dtype=float)
        bw = BWL / 2
        y = np.where(z < R_BILGE, bw - R_BILGE + np.sqrt(np.maximum(R_BILGE**2 - (R_BILGE - z) ** 2, 0)), bw)
        t = np.clip((z - 5.5) / (DECK - 5.5), 0, 1)
        return y + (B_DECK / 2 - bw) * t**1.5

    def x_aft(self, z):
        """Aft end of the waterline at height z: the stern profile below the transom, the transom above."""
        z = np.asarray(z, dtype=float)
        t = np.clip(z / Z_TB, 0, 1)
        return np.where(z >= Z_TB, X_T, X_T + (X_KEEL_AFT - X_T) * (1 - t) ** 1.6)

    def w_transom(self, z):
        """Transom half-breadth as a fraction of b_mid: rounded lower corners of radius 2 m."""
        t = np.clip((np.asarray(z, dtype=float) - Z_TB) / 2.0, 0, 1)
        return 0.86 * np.sqrt(1 - (1 - t) ** 2)

    def x_end(self, z):
        """Where the main-hull waterline (without bulb) reaches zero half-breadth."""
        z = np.asarray(z, dtype=float)
        v = self.v
        xb = v.x_bulkhead
        below = LPP - 9.0 * np.clip(1 - z / TF, 0, 1) ** 1.5  # forefoot, z < T_f
        t = np.clip((z - TF) / (v.z_low - TF), 0, 1)
        mid = LPP + (xb - LPP) * t  # T_f..z_low: from the FP back to the bulkhead
        ratio = np.clip(v.bulkhead_half_breadth(z) / self.b_mid(z), 0, 0.999)
        above = X_PF + (xb - X_PF) / (1 - ratio) ** (1 / self.p_e)
        return np.where(z < TF, below, np.where(z < v.z_low, mid, above))

    def x_fwd(self, z):
        """Stem profile: forward end of the hull at height z (visor stem above z_low)."""
        z = np.asarray(z, dtype=float)
        v = self.v
        stem_lo = LPP + (v.x_stem_foot - LPP) * np.clip((z - TF) / (v.z_low - TF), 0, 1)
        xf = np.where(z >= v.z_low, v.stem_x(z), np.where(z >= TF, stem_lo, self.x_end(z)))
        bz = (z - BULB["z_c"]) / BULB["semi_height"]
        nose = BULB["x_c"] + (BULB["x_nose"] - BULB["x_c"]) * np.sqrt(np.clip(1 - bz**2, 0, None))
        return np.where(np.abs(bz) < 1, np.maximum(xf, nose), xf)

    def bulb(self, x, z):
        x = np.asarray(x, dtype=float)
        z = np.asarray(z, dtype=float)
        ax = np.where(x >= BULB["x_c"], BULB["x_nose"] - BULB["x_c"], BULB["aft_length"])
        r = ((x - BULB["x_c"]) / ax) ** 2 + ((z - BULB["z_c"]) / BULB["semi_height"]) ** 2
        return BULB["half_width"] * np.sqrt(np.clip(1 - r, 0, None))

    def half_breadth(self, x, z):
        """y(x, z) >= 0, zero outside the hull (no stem-bar minimum)."""
        x, z = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(z, dtype=float))
        v = self.v
        b = self.b_mid(z)
        # forebody
        xe = self.x_end(z)
        sf = np.clip((x - X_PF) / np.maximum(xe - X_PF, 1e-9), 0, None)
        wf = np.where(x > X_PF, np.clip(1 - sf**self.p_e, 0, 1), 1.0)
        # aftbody
        xa = self.x_aft(z)
        sa = np.clip((X_PA - x) / np.maximum(X_PA - xa, 1e-9), 0, 1)
        wt = self.w_transom(z)
        wa = np.where(x < X_PA, 1 - (1 - wt) * sa**self.p_r, 1.0)
        wa = np.where(x < xa - 1e-9, 0.0, wa)
        y = b * wf * wa
        y = np.where(x > xe, 0.0, y)
        y = np.maximum(y, np.where(x <= self.x_fwd(z), self.bulb(x, z), 0.0))
        visor = (x >= v.x_bulkhead) & (z >= v.z_low)
        y = np.where(visor, v.half_breadth(x, z), y)
        y = np.where((z > DECK + 1e-9) | (z < 0) | (x < xa - 1e-9) | (x > self.x_fwd(z) + 1e-9), 0.0, y)
        return y


# --------------------------------------------------------------------------------------------
def offsets(lines: EstoniaLines, nx=81, nz=33):
    """Stations (cosine-clustered at the ends) and waterlines, with the half-breadth table."""
    x_max = float(np.max(lines.x_fwd(np.linspace(0, DECK, 400))))
    u = np.linspace(0, 1, nx)
    x = X_T + (x_max - X_T) * (0.5 - 0.5 * np.cos(np.pi * u)) ** 0.9
    x = np.unique(np.round(np.concatenate([x, [0.0, LPP, lines.v.x_bulkhead]]), 4))
    z = np.unique(np.round(np.concatenate([np.linspace(0, DECK, nz), [TF, TA, Z_TB, lines.v.z_low,
                                                                      0.25, 0.5, 1.0, 1.5]]), 4))
    y = lines.half_breadth(x[:, None], z[None, :])
    return x, z, y


def make_hull(lines, nx=81, nz=33):
    from visor_mj.hull import Hull

    x, z, y = offsets(lines, nx, nz)
    return Hull(name="MV Estonia (parametric, VALC106 Table 2.4)", lpp=LPP, x=x, z=z, half_breadth=y,
                draught_aft=TA, draught_fwd=TF, kg=KG, kyy=KYY, rho=RHO, lcg=LCG)


def fit_lines(nx=81, nz=33, visor=None):
    """Solve p_e, p_r so that the offsets give VOLUME and LCB = LCG (VALC106 Table 2.4)."""
    from scipy.optimize import fsolve

    from visor_mj.hull import hydrostatics

    def resid(p):
        hs = hydrostatics(make_hull(EstoniaLines(p[0], p[1], visor), nx, nz))
        return [hs.volume_m3 / VOLUME - 1, (hs.lcb_m - LCG) / 10]

    sol = fsolve(resid, [2.0, 2.0], xtol=1e-10)
    return EstoniaLines(sol[0], sol[1], visor)


def hull_mesh(lines: EstoniaLines, nu=120, nz=48, quads=False):
    """Watertight triangle mesh of the hull up to the deck (hull frame), as (vertices, faces).

    With ``quads`` the faces are quadrilaterals (n, 4); a quad with a zero-breadth corner is a
    triangle with its last vertex repeated (the panel format of capytaine).

    Rows at heights z_j run from the stern profile / transom to the stem; the port and starboard
    sheets share their zero-breadth boundary vertices; flat lids close the bottom (z = 0), the
    deck (z = DECK) and the transom.
    """
    v = lines.v
    zs = np.unique(np.concatenate([DECK * (0.5 - 0.5 * np.cos(np.pi * np.linspace(0, 1, nz))),
                                   [TF, TA, Z_TB, v.z_low, 0.3, 4.9]]))
    zs = zs[(zs >= 0) & (zs <= DECK)]
    u = 0.5 - 0.5 * np.cos(np.pi * np.linspace(0, 1, nu))
    xa = lines.x_aft(zs)
    xf = lines.x_fwd(zs)
    X = xa[None, :] + (xf - xa)[None, :] * u[:, None]  # (nu, nz)
    Z = np.broadcast_to(zs[None, :], X.shape)
    Y = lines.half_breadth(X, Z)
    Y[1:-1, :] = np.maximum(Y[1:-1, :], Y_MIN)
    Y[-1, :] = 0.0  # stem
    Y[0, :] = np.where(zs >= Z_TB, np.maximum(Y[0, :], 0.0), 0.0)
    Y[0, zs > Z_TB] = np.maximum(Y[0, zs > Z_TB], Y_MIN)
    # bottom and deck rows keep their breadth (lids); make sure interior is positive
    nuv, nzv = X.shape
    port = np.arange(nuv * nzv).reshape(nuv, nzv)
    verts = [np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)]
    zero = Y.ravel() == 0.0
    star = np.full(nuv * nzv, -1)
    n0 = nuv * nzv
    nz_idx = np.nonzero(~zero)[0]
    star[~zero] = n0 + np.arange(nz_idx.size)
    star[zero] = np.nonzero(zero)[0]
    sv = verts[0][nz_idx].copy()
    sv[:, 1] *= -1
    V = np.concatenate([verts[0], sv])
    S = star.reshape(nuv, nzv)
    faces = []

    def quad(a, b, c, d):
        faces.append((a, b, c, d))

    for i in range(nuv - 1):
        for j in range(nzv - 1):
            quad(port[i, j], port[i + 1, j], port[i + 1, j + 1], port[i, j + 1])
            quad(S[i, j], S[i, j + 1], S[i + 1, j + 1], S[i + 1, j])
    for i in range(nuv - 1):  # bottom (j = 0) and deck (j = -1) lids
        quad(port[i, 0], S[i, 0], S[i + 1, 0], port[i + 1, 0])
        quad(port[i, -1], port[i + 1, -1], S[i + 1, -1], S[i, -1])
    for j in range(nzv - 1):  # transom lid (i = 0)
        quad(port[0, j], port[0, j + 1], S[0, j + 1], S[0, j])
    Q = np.array(faces)
    # outward orientation: the signed volume (triangle fan of each quad) must be positive
    t1 = V[Q[:, [0, 1, 2]]]
    t2 = V[Q[:, [0, 2, 3]]]
    vol = sum(np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2])).sum() for t in (t1, t2)) / 6
    if vol < 0:
        Q = Q[:, ::-1]
    if quads:
        out = []
        for q in Q:
            u = [q[0]] + [q[k] for k in range(1, 4) if q[k] != q[k - 1] and q[k] != q[0]]
            if len(u) == 4:
                out.append(u)
            elif len(u) == 3:
                out.append(u + [u[-1]])
        return V, np.array(out)
    F = np.concatenate([Q[:, [0, 1, 2]], Q[:, [0, 2, 3]]])
    F = F[(F[:, 0] != F[:, 1]) & (F[:, 1] != F[:, 2]) & (F[:, 0] != F[:, 2])]
    return V, F


def capytaine_body(lines: EstoniaLines, nu=40, nz=24, lid=False):
    """capytaine body of the hull clipped at the trimmed calm waterline (rotated to z = 0), with
    the CG at x = 0 and the rotation centre at the CG; dofs Heave and Pitch (capytaine's pitch is
    about +y, i.e. bow down). ``lid``: a lid 1 % of the draught below the waterline against
    irregular frequencies. Returns (body, immersed mesh). Needs the optional ``bem`` extra."""
    import warnings

    import capytaine as cpt

    V, Q = hull_mesh(lines, nu=nu, nz=nz, quads=True)
    th = np.arctan((TF - TA) / LPP)  # rotate the trimmed waterline to z = 0
    c, s = np.cos(th), np.sin(th)

    def tr(P):
        x, y, z = P.T
        return np.stack([x * c + z * s, y, -x * s + z * c], axis=1)

    xg, _, zg = tr(np.array([[LCG, 0.0, KG]]))[0]
    z0 = tr(np.array([[0.0, 0.0, TA]]))[0, 2]
    Vt = tr(V)
    Vt[:, 0] -= xg
    Vt[:, 2] -= z0
    cog = (0.0, 0.0, zg - z0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cpt.set_logging("ERROR")
        mesh = cpt.Mesh(Vt, Q).immersed_part()
        lid_mesh = mesh.generate_lid(z=0.01 * float(mesh.vertices[:, 2].min())) if lid else None
        body = cpt.FloatingBody(mesh=mesh, lid_mesh=lid_mesh, dofs=cpt.rigid_body_dofs(rotation_center=cog),
                                center_of_mass=cog).with_only_dofs(["Heave", "Pitch"])
    return body, mesh


def shipped_lines(folder=None) -> EstoniaLines:
    """The lines behind the shipped hull: the fitted exponents and visor geometry recorded in
    ``hull_provenance.json`` (default folder models/estonia)."""
    from visor_mj.paths import ESTONIA_DIR

    prov = json.loads((Path(folder or ESTONIA_DIR) / "hull_provenance.json").read_text())
    return EstoniaLines(prov["fitted"]["entrance_exponent_p_e"], prov["fitted"]["run_exponent_p_r"],
                        VisorGeometry(**prov["visor_geometry"]))


def bem_head_sea_raos(lines: EstoniaLines, omega, rho, kyy, nu=40, nz=24, lid=False, dofs=("Heave", "Pitch"),
                      return_coefficients=False, wave_direction=np.pi):
    """capytaine zero-speed RAOs of the hull in head seas, rotation about the CG, infinite depth.
    ``wave_direction`` (rad): the direction of propagation relative to +x, as heading mu of
    visor_mj (pi: head seas, the default); for heave and pitch of this symmetric hull the side does not matter.

    ``dofs``: ("Heave", "Pitch"), or with "Surge" for the free-surging ship. Mass rho * volume,
    pitch inertia mass * kyy**2. Returns (X, F, C, panels): the complex motions (n_omega, n_dofs)
    and exciting forces (Froude-Krylov + diffraction), pitch turned to bow up (capytaine's pitch is
    about +y, bow down), the hydrostatic stiffness in capytaine's signs, and the panel count. With
    ``return_coefficients`` also the added mass and damping matrices (n_omega, n_dofs, n_dofs) with
    pitch bow up."""
    import capytaine as cpt

    body, mesh = capytaine_body(lines, nu=nu, nz=nz, lid=lid)
    dofs = list(dofs)
    if dofs != ["Heave", "Pitch"]:
        cog = body.center_of_mass
        body = cpt.FloatingBody(mesh=mesh, lid_mesh=body.lid_mesh, dofs=cpt.rigid_body_dofs(rotation_center=cog),
                                center_of_mass=cog).with_only_dofs(dofs)
    G = 9.80665
    C = body.compute_hydrostatic_stiffness(rho=rho, g=G).values
    pbs = []
    for w in omega:
        pbs += [cpt.RadiationProblem(body=body, radiating_dof=d, omega=w, rho=rho, g=G, water_depth=np.inf)
                for d in dofs]
        pbs.append(cpt.DiffractionProblem(body=body, wave_direction=wave_direction, omega=w, rho=rho, g=G,
                                          water_depth=np.inf))
    ds = cpt.assemble_dataset(cpt.BEMSolver().solve_all(pbs, progress_bar=False))
    mass = rho * mesh.volume
    Mm = np.diag([mass * kyy**2 if d == "Pitch" else mass for d in dofs])
    sign = np.array([-1.0 if d == "Pitch" else 1.0 for d in dofs])
    X, F, AA, BB = [], [], [], []
    for w in omega:
        A = ds.added_mass.sel(omega=w).values
        B = ds.radiation_damping.sel(omega=w).values
        # result.forces is the diffraction part only: add Froude-Krylov (pitfalls.md)
        f = (ds.diffraction_force + ds.Froude_Krylov_force).sel(omega=w, wave_direction=wave_direction).values
        X.append(sign * np.linalg.solve(-w**2 * (Mm + A) - 1j * w * B + C, f))
        F.append(sign * f)
        AA.append(sign[:, None] * A * sign[None, :])
        BB.append(sign[:, None] * B * sign[None, :])
    if return_coefficients:
        return np.array(X), np.array(F), C, mesh.nb_faces, np.array(AA), np.array(BB)
    return np.array(X), np.array(F), C, mesh.nb_faces


def to_trimesh(V, F):
    import trimesh

    m = trimesh.Trimesh(V, F, process=True)
    trimesh.repair.fix_winding(m)
    trimesh.repair.fix_inversion(m)
    return m
