"""Hydrodynamic coefficients of the visor as part of the wetted bow (issue 18, deliverable 1).

What this module owns
---------------------
The radiation coefficients of the **visor panels of the whole wetted hull**, per water level d at
the visor, from capytaine's panel solution of the hull with its visor:

- ``A_z3, A_x3`` (kg), ``B_z3, B_x3`` (kg/s): the vertical and horizontal force on the visor panels
  per unit heave acceleration / velocity of the ship;
- ``A_θ3`` (kg m), ``B_θ3`` (kg m/s): the moment on the visor panels about the hinge axis per unit
  heave acceleration / velocity,

at infinite frequency (the water-entry limit; no damping there) and at the VALC106 §3.3.1
frequencies f = 0.172, 0.208, 0.263 Hz (§3.3.1 used "the largest values"; the table keeps the
added-mass triple at the frequency of the largest A_z3 and the damping triple at that of the
largest B_z3, :func:`valc_frequency_index`). :func:`load_bow_tables` reads the shipped table
``models/estonia/visor_bow_hydro.csv`` and interpolates it, with d-derivatives for the impact
term (VALC106 eq. 15). The isolated-visor tables of VALC106 (the visor alone, clipped at a
horizontal waterline) stay in :mod:`visor_mj.bem`.

Signs and frames (docs/conventions.md)
--------------------------------------
Radiation force F = −A ξ̈₃ − B ξ̇₃ with ξ₃ the ship's heave, positive up (the relative motion of
VALC106 eq. 5 is ξ_r = η − ξ₃ − x_b ξ₅, so F_rd of eq. 9 is +A ξ̈_r + B ξ̇_r for the z part).
Forces are resolved in the **hull frame** (x forward along the baseline, z up normal to it) of
the pitched ship; the heave motion is the earth-vertical translation (the direction of the
relative motion). The moment is about the hinge axis through ``VisorAttachments().hinges``
(x = x_bulkhead + hinge_dx = 134.65 m, z = 14.3 m), **positive in the opening sense**: the
bow-up rotation of the visor about the hinge, i.e. about −y (pitch is positive bow up in this
project, and a bow-up rotation is a negative rotation about +y). M_open = −A_θ3 ξ̈₃ − B_θ3 ξ̇₃.
An upward heave acceleration sucks the visor down and forward (A_z3 > 0, A_x3 < 0).

Method
------
The hull (the lines of ``visor_mj.validation.estonia_hull``, which build ``hull.stl``; the visor
forward of the bulkhead and above z_low is :class:`visor_mj.visor.VisorGeometry` by construction)
is panelled here with quadrilaterals (:func:`bow_half_mesh`): a station at the bulkhead and
waterlines at z_low and z_top, so every panel is either visor or not (tagged when built; the tag
follows the panels through the clipping), fine panels at the bow graded to coarse aft. Above the
deck (14.3 m) the hull side and, above its top (15.4 m), the visor side are continued by vertical
walls, so that water never stands on the deck or on the visor top (VALC106's visor, too, is only
ever clipped at horizontal waterlines up to its top; with the real deck and top the thin water
layers on them spoil the finite-frequency solution, see ``top="deck"``). Only the port half is built:
the mesh is reflection-symmetric about y = 0 (capytaine's ``ReflectionSymmetricMesh``), which
halves the unknowns of these symmetric modes. For each level d the whole ship is pitched (bow
down) about the CG station on its calm trim line until the water surface stands at hull-frame
height d at the visor centre x_b = FP + 3.44 m; the mesh is rotated and translated so that this
plane is z = 0 and then clipped (capytaine's ``immersed_part`` clips at z = 0), a lid on the
interior waterplane suppresses the irregular frequencies, and the heave radiation problem is
solved (infinite depth, zero speed). The visor coefficients are the integrals of −p n over the
visor panels of the per-panel pressure (``keep_details=True``). The same integral over all panels
must equal capytaine's body-level heave added mass (:func:`bow_visor_coefficients` records the
relative difference). For the reciprocity check the body also carries the generalised modes
"visor panels only rotate about the hinge" and "visor panels only translate vertically"
(capytaine ``DofOnSubmesh``): the heave force they radiate must equal the visor load due to heave.

capytaine (Apache-2.0 since 3.0) is an optional extra, imported only inside the functions here.
Pure functions, SI units.
"""
from __future__ import annotations

import datetime as _dt
import json
import logging
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np

from .constants import G
from .errors import VisorInputError, require_positive
from .visor import RHO_SEA, VISOR_CENTRE_X, VisorAttachments, write_csv

#: Oscillation frequencies of VALC106 §3.3.1, Hz.
FREQUENCIES_HZ = (0.172, 0.208, 0.263)
#: Water levels at the visor (hull-frame height of the water surface at x_b, m) of the shipped
#: table: from the visor's lower end (6.5 m) past its top (15.4 m) to 16 m, where the pitched
#: water surface reaches the top of the visor at the bulkhead too (the whole visor side is wet);
#: 14.3 m is the deck.
DEFAULT_LEVELS = (6.5, 7.0, 7.5, 8.0, 8.5, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 14.3, 15.0, 15.4, 16.0)
#: Panel size at the bow of the shipped table, m (about 3,000 wetted hull panels at d = 12 m).
DEFAULT_H = 0.6
#: Coarse panel size for the regeneration test and ``--coarse``, m.
COARSE_H = 1.2
#: Lid depth below the free surface as a fraction of the wetted depth of the ship.
LID_DEPTH_FRACTION = 0.01
#: Lid panel radius (capytaine ``faces_max_radius``), m. Without a lid, or with a 2.4 m one, the
#: visor values at d = 12 m show irregular-frequency spikes near 0.22-0.24 and 0.29 Hz (the
#: ship's first irregular frequency is about 0.23 Hz); with 1.2 m they vary smoothly over
#: 0.15-0.30 Hz (provenance "frequency_sweep"; the step between 0.17 and 0.18 Hz is there
#: without a lid too), and halving it changes them by < 0.2 % (provenance "lid_sensitivity").
LID_RADIUS_M = 1.2
#: Height of the vertical walls that continue the hull and visor sides above the deck and the
#: visor top (mesh ``top="walls"``), m above baseline: above the water at every level tabulated
#: (the water reaches 16.7 m at the stem top at d = 15.4 m with the pitched waterline).
WALL_TOP_Z = 18.0
#: Names of the table columns (the VALC106-frequency maximum, then the infinite-frequency limit).
TABLE_COLUMNS = ("d_m", "trim_deg",
                 "a_z3_kg", "a_x3_kg", "a_theta3_kg_m", "b_z3_kg_s", "b_x3_kg_s", "b_theta3_kg_m_s",
                 "inf_a_z3_kg", "inf_a_x3_kg", "inf_a_theta3_kg_m")
COEFFS = ("a_z3", "a_x3", "a_theta3", "b_z3", "b_x3", "b_theta3")
_UNITS = {"a_z3": "kg", "a_x3": "kg", "a_theta3": "kg m", "b_z3": "kg/s", "b_x3": "kg/s",
          "b_theta3": "kg m/s"}
_LONG = {
    "a_z3": "vertical (hull z) added-mass force on the visor panels per unit heave acceleration",
    "a_x3": "horizontal (hull x) added-mass force on the visor panels per unit heave acceleration",
    "a_theta3": "added-mass moment on the visor panels about the hinge axis (opening positive) "
                "per unit heave acceleration",
    "b_z3": "vertical (hull z) damping force on the visor panels per unit heave velocity",
    "b_x3": "horizontal (hull x) damping force on the visor panels per unit heave velocity",
    "b_theta3": "damping moment on the visor panels about the hinge axis (opening positive) "
                "per unit heave velocity",
}


def _capytaine():
    try:
        import capytaine as cpt
    except ImportError:  # pragma: no cover - depends on the environment
        raise VisorInputError("capytaine is needed for the bow panel method: pip install -e '.[bem]'") from None
    cpt.set_logging(logging.WARNING)
    return cpt


# ----------------------------------------------------------------------------------------------
# Hull particulars and lines
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class HullParticulars:
    """The numbers of the parametric hull that the panel mesh needs (hull frame, m).

    Read from ``models/estonia/hull_provenance.json`` by :func:`hull_particulars`."""

    lpp: float = 137.4
    draught_aft: float = 5.75
    draught_fwd: float = 5.25
    lcg: float = 63.7
    deck: float = 14.3
    transom_x: float = -7.4
    transom_bottom_z: float = 4.9
    bulb_bottom_z: float = 0.3

    def trim_line(self, x):
        """Calm-water draught T(x) = T_a + (T_f − T_a) x / Lpp (docs/conventions.md), m."""
        return self.draught_aft + (self.draught_fwd - self.draught_aft) * np.asarray(x, float) / self.lpp


def hull_particulars(folder=None) -> HullParticulars:
    """:class:`HullParticulars` from ``hull_provenance.json`` (default folder models/estonia)."""
    from .paths import ESTONIA_DIR

    prov = json.loads((Path(folder or ESTONIA_DIR) / "hull_provenance.json").read_text())
    inp, ass = prov["inputs_table_2_4"], prov["assumptions"]
    bulb = ass["bulb"]
    return HullParticulars(lpp=float(inp["lpp_m"]), draught_aft=float(inp["draught_aft_m"]),
                           draught_fwd=float(inp["draught_fwd_m"]), lcg=float(inp["lcg_m"]),
                           deck=float(ass["deck_m"]), transom_x=float(ass["transom_x_m"]),
                           transom_bottom_z=float(ass["transom_bottom_z_m"]),
                           bulb_bottom_z=float(bulb["z_c"]) - float(bulb["semi_height"]))


def _check_lines(lines):
    for name in ("half_breadth", "x_aft", "x_fwd", "x_end"):
        if not callable(getattr(lines, name, None)):
            raise VisorInputError(f"lines must provide {name}(...) (visor_mj.validation.estonia_hull EstoniaLines)")
    if not hasattr(lines, "v"):
        raise VisorInputError("lines must carry the visor geometry as lines.v (a VisorGeometry)")


# ----------------------------------------------------------------------------------------------
# Panel mesh of the port half of the hull with its visor (hull frame)
# ----------------------------------------------------------------------------------------------
def _subdivide(breaks, h):
    """Points from breaks[0] to breaks[-1] through every break, each interval split in equal parts <= h."""
    out = [breaks[0]]
    for a, b in zip(breaks[:-1], breaks[1:]):
        n = max(1, int(math.ceil((b - a) / h - 1e-9)))
        out.extend(list(a + (b - a) * np.arange(1, n + 1) / n))
    return np.array(out)


def _graded_fraction(length, h, grade, h_max):
    """Fractions t in [0, 1] of ``length`` from the fine end (t = 0, spacing h) growing by
    ``grade`` per metre up to ``h_max``."""
    xi = [0.0]
    while xi[-1] < length:
        xi.append(xi[-1] + min(h + grade * xi[-1], h_max))
    xi = np.array(xi)
    if len(xi) > 2 and (xi[-1] - length) > 0.5 * (xi[-1] - xi[-2]):
        xi = xi[:-1]
    return xi / xi[-1]


def bow_half_mesh(lines, h: float = DEFAULT_H, *, particulars: HullParticulars | None = None,
                  top: str = "walls", z_wall: float = WALL_TOP_Z, grade: float = 0.05,
                  h_max_factor: float = 6.0, h_max: float = 2.8):
    """Quadrilateral panels of the port half (y >= 0) of the hull with its visor, hull frame.

    ``lines``: the hull lines (``EstoniaLines`` of visor_mj.validation.estonia_hull: half_breadth(x, z),
    x_aft(z), x_fwd(z), x_end(z), and the visor geometry as ``lines.v``). ``h``: panel size at the
    bow, m; the stations grow aft of the bulkhead by ``grade`` per metre up to ``h_max_factor`` h
    but not beyond ``h_max`` (2.8 m: panel radii below 1/8 of the 22.6 m wavelength at 0.263 Hz).
    Rows: waterlines at spacing <= h through 0, the bulb bottom, the transom bottom, T_f, T_a,
    z_low, the deck and z_top. On each row the stations run from the stern profile to the
    separation x_sep (the bulkhead above z_low, the end of the main waterline below) and from there
    to the stem (the visor above z_low; bulb and stem below). Patches: the side, the flat bottom and
    the transom, and above the deck (14.3 m) either

    - ``top="walls"`` (default): the hull side continued vertically above the deck as a bulwark
      (the deck-edge half-breadth) and the visor side continued vertically above its top, up to
      ``z_wall``, open there (always above the water, clipped away), with the part of the visor's
      back face that stands out of the bulwark: no horizontal surface is ever submerged, so the
      water never flows over the deck or the visor top (as in VALC106, whose visor is clipped at
      horizontal waterlines up to its top); or
    - ``top="deck"``: the deck aft of the bulkhead, the visor's back face above the deck and the
      visor's top at z_top, closed: with the pitched waterline the deck behind the visor and the
      top of the visor are wetted from d ≈ 14.25 m (green water); the finite-frequency linear
      solution is then spoilt by the thin water layers (use it at infinite frequency only).

    Visor panels (tagged): the side forward of the bulkhead station between z_low and z_top, the
    visor's back face above the deck up to z_top, and with ``top="deck"`` the visor top.
    Panels lying in the centre plane (zero breadth: the stem bar below the visor) are left out:
    in the symmetric modes used here the centre plane is a plane of symmetry anyway.

    Returns ``(vertices (nv, 3), faces (nf, 4), visor (nf,) bool)``; a triangle repeats its last
    vertex. Outward normals (into the water).
    """
    _check_lines(lines)
    h = require_positive("h", h)
    if top not in ("walls", "deck"):
        raise VisorInputError(f"top must be 'walls' or 'deck', got {top!r}")
    P = particulars or hull_particulars()
    v = lines.v
    xb, zl, zt, deck = float(v.x_bulkhead), float(v.z_low), float(v.z_top), float(P.deck)
    if not zl < deck < zt:
        raise VisorInputError(f"the deck ({deck} m) must lie between the visor's z_low and z_top")
    z_max = zt
    if top == "walls":
        z_max = float(z_wall)
        if not z_max > zt:
            raise VisorInputError(f"z_wall must lie above the visor top {zt} m, got {z_wall}")

    def Y_aft(x, z):
        x, z = np.broadcast_arrays(np.asarray(x, float), np.asarray(z, float))
        return lines.half_breadth(x, np.minimum(z, deck))

    def Y_fore(x, z):
        x, z = np.broadcast_arrays(np.asarray(x, float), np.asarray(z, float))
        return np.where(z <= deck + 1e-9, lines.half_breadth(x, np.minimum(z, deck)),
                        v.half_breadth(x, np.minimum(z, zt)))

    breaks = sorted({0.0, P.bulb_bottom_z, P.transom_bottom_z, P.draught_fwd, P.draught_aft, zl, deck, zt, z_max})
    zr = _subdivide(np.array(breaks), h)
    nrow = len(zr)
    jd = int(np.argmin(np.abs(zr - deck)))
    jl = int(np.argmin(np.abs(zr - zl)))
    jt = int(np.argmin(np.abs(zr - zt)))
    zc = np.minimum(zr, deck)
    xa = np.asarray(lines.x_aft(zc), float)
    xs = np.where(zr >= zl - 1e-9, xb, np.minimum(np.asarray(lines.x_end(zc), float), xb))
    xf = np.where(zr >= zl - 1e-9, v.stem_x(np.minimum(zr, zt)), np.asarray(lines.x_fwd(zc), float))
    xf = np.maximum(xf, xs)
    t_a = _graded_fraction(xb - P.transom_x, h, grade, min(h_max_factor * h, max(h_max, h)))
    n_v = max(2, int(math.ceil((float(v.stem_x(zt)) - xb) / h)))
    s_v = np.linspace(0.0, 1.0, n_v + 1)
    Xa = xs[:, None] - t_a[::-1][None, :] * (xs - xa)[:, None]        # (nrow, na), last = x_sep
    Xf = xs[:, None] + s_v[None, :] * (xf - xs)[:, None]              # (nrow, n_v + 1), first = x_sep
    Za = np.broadcast_to(zr[:, None], Xa.shape)
    Zf = np.broadcast_to(zr[:, None], Xf.shape)
    GA = np.stack([Xa, Y_aft(Xa, Za), Za], -1)
    GF = np.stack([Xf, Y_fore(Xf, Zf), Zf], -1)

    verts, faces, tags, outward = [], [], [], []
    count = [0]

    def add_points(G):
        base = count[0]
        verts.append(G.reshape(-1, 3))
        count[0] += G.shape[0] * G.shape[1]
        return base + np.arange(G.shape[0] * G.shape[1]).reshape(G.shape[:2])

    def add_quads(idx, keep, vis, out_dir):
        q = np.stack([idx[:-1, :-1], idx[:-1, 1:], idx[1:, 1:], idx[1:, :-1]], -1)
        faces.append(q[keep].reshape(-1, 4))
        tags.append(np.broadcast_to(vis, keep.shape)[keep])
        outward.append(np.tile(out_dir, (int(np.sum(keep)), 1)))

    def strip_to_centre(points, n_across):
        """(k, 3) curve -> (k, n_across + 1, 3) grid to the centre plane y = 0."""
        f = 1.0 - np.linspace(0.0, 1.0, n_across + 1)
        g = np.repeat(points[:, None, :], n_across + 1, axis=1).copy()
        g[:, :, 1] = points[:, None, 1] * f[None, :]
        return g

    def n_across(width):
        return max(1, int(math.ceil(float(width) / (2.0 * h))))

    def add_grid(G, vis, out_dir):
        idx = add_points(G)
        add_quads(idx, np.ones((G.shape[0] - 1, G.shape[1] - 1), bool), vis, out_dir)

    # side, aft piece: below the deck only with top="deck"
    ia = add_points(GA)
    keep = np.ones((nrow - 1, GA.shape[1] - 1), bool)
    if top == "deck":
        keep[jd:] = False
    add_quads(ia, keep, False, (0.0, 1.0, 0.0))
    # side, fore piece: visor between z_low and z_top
    iff = add_points(GF)
    vis = np.zeros((nrow - 1, n_v), bool)
    vis[jl:jt] = True
    add_quads(iff, np.ones((nrow - 1, n_v), bool), vis, (0.0, 1.0, 0.0))
    # step at the bulkhead between the two pieces (zero area below the deck: dropped)
    j0 = jd if top == "walls" else 0
    step = np.stack([GA[j0:, -1], GF[j0:, 0]], axis=1)               # (rows, 2, 3)
    if top == "walls":
        vstep = (zr[j0:-1] < zt - 1e-9)[:, None]
        add_quads(add_points(step), np.ones((step.shape[0] - 1, 1), bool), vstep, (-1.0, 0.0, 0.0))
    # flat bottom (row 0), normal -z
    row0 = np.concatenate([GA[0], GF[0, 1:]])
    add_grid(strip_to_centre(row0, n_across(row0[:, 1].max())), False, (0.0, 0.0, -1.0))
    # transom (first column, rows at or above the transom bottom), normal -x
    jtr = np.nonzero(zr >= P.transom_bottom_z - 1e-9)[0]
    if top == "deck":
        jtr = jtr[zr[jtr] <= deck + 1e-9]
    col0 = GA[jtr, 0]
    if len(jtr) > 1 and col0[:, 1].max() > 0:
        add_grid(strip_to_centre(col0, n_across(col0[:, 1].max())), False, (-1.0, 0.0, 0.0))
    if top == "deck":
        rowd = GA[jd]
        add_grid(strip_to_centre(rowd, n_across(rowd[:, 1].max())), False, (0.0, 0.0, 1.0))
        back = GF[jd:, 0]
        add_grid(strip_to_centre(back, n_across(back[:, 1].max())), True, (-1.0, 0.0, 0.0))
        topv = GF[-1]
        add_grid(strip_to_centre(topv, n_across(topv[:, 1].max())), True, (0.0, 0.0, 1.0))

    V = np.concatenate(verts)
    F = np.concatenate(faces)
    T = np.concatenate(tags).astype(bool)
    O = np.concatenate(outward)
    # orient: the normal (diagonal cross product) along the patch's outward direction
    n = np.cross(V[F[:, 2]] - V[F[:, 0]], V[F[:, 3]] - V[F[:, 1]])
    flip = np.einsum("ij,ij->i", n, O) < 0
    F[flip] = F[flip][:, ::-1]
    # drop panels in the centre plane and degenerate ones; quads with a repeated vertex -> triangles
    on_centre = np.all(V[F][:, :, 1] < 1e-9, axis=1)
    area = 0.5 * np.linalg.norm(np.cross(V[F[:, 2]] - V[F[:, 0]], V[F[:, 3]] - V[F[:, 1]]), axis=1)
    ok = ~on_centre & (area > 1e-6 * h * h)
    F, T = F[ok], T[ok]
    _, first, inv = np.unique(np.round(V, 9), axis=0, return_index=True, return_inverse=True)
    inv = inv.ravel()
    out, good = [], []
    for f in inv[F]:
        u = [f[0]] + [f[k] for k in range(1, 4) if f[k] != f[k - 1] and f[k] != f[0]]
        good.append(len(u) >= 3)
        out.append((u + [u[-1]])[:4] if len(u) >= 3 else [0, 0, 0, 0])
    good = np.array(good)
    return V[first], np.array(out)[good], T[good]


# ----------------------------------------------------------------------------------------------
# Pitched, clipped capytaine body
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class WaterlinePose:
    """Rigid transform of the hull frame to capytaine's frame for water level ``d`` at the visor.

    r' = R (r − pivot): the water surface through (pivot_x, T(pivot_x)) and (x_ref, d) of the
    hull frame becomes z' = 0; ``alpha`` (rad) is the bow-down trim (rotation about +y)."""

    d: float
    alpha: float
    pivot: np.ndarray
    x_ref: float

    @property
    def R(self):
        c, s = math.cos(self.alpha), math.sin(self.alpha)
        return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])

    def to_earth(self, r):
        return (np.asarray(r, float) - self.pivot) @ self.R.T

    def water_level(self, x):
        """Hull-frame height of the water surface at station x, m."""
        return float(self.pivot[2]) + math.tan(self.alpha) * (np.asarray(x, float) - float(self.pivot[0]))


def waterline_pose(d, particulars: HullParticulars | None = None, pivot_x: float | None = None,
                   x_ref: float = VISOR_CENTRE_X) -> WaterlinePose:
    """The pose that puts the water surface at hull-frame height ``d`` at ``x_ref`` (the visor
    centre, FP + 3.44 m) while it stays at the calm draught at ``pivot_x`` (default the CG
    station, LCG): a pitch of the ship, bow down for d above the calm draught at the visor."""
    P = particulars or hull_particulars()
    xp = P.lcg if pivot_x is None else float(pivot_x)
    zp = float(P.trim_line(xp))
    if not x_ref > xp:
        raise VisorInputError("pivot_x must lie aft of the visor reference station")
    alpha = math.atan((float(d) - zp) / (x_ref - xp))
    return WaterlinePose(float(d), alpha, np.array([xp, 0.0, zp]), float(x_ref))


def hinge_point(attachments: VisorAttachments | None = None):
    """The hinge axis point on the centre plane (hull frame), m: x = x_bulkhead + hinge_dx, z = hinge_z."""
    a = attachments or VisorAttachments()
    p = np.array(a.hinges["port"], float)
    return np.array([p[0], 0.0, p[2]])


def bow_body(lines, d, h: float = DEFAULT_H, *, lid: bool = True, particulars=None, pivot_x=None,
             hinge=None, mesh=None, reciprocity_modes: bool = True, lid_radius: float = LID_RADIUS_M):
    """capytaine body of the hull with its visor, pitched to water level ``d`` at the visor and
    clipped at the water surface; returns ``(body, info)``.

    dofs (capytaine frame, z' up = earth vertical): "Heave" (translation along z'); with
    ``reciprocity_modes`` also "VisorOpen" (visor panels only, rotation about the hinge axis,
    opening = bow-up = about −y), "VisorHeave" (visor panels only, translation along z') and
    "HingeOpen" (the whole hull rotating about the hinge axis, opening sense).
    ``info``: pose, hinge point (capytaine frame), hull-frame unit vectors e_x, e_z in the
    capytaine frame, visor mask over ``body.mesh`` faces, panel counts.
    ``mesh``: a precomputed :func:`bow_half_mesh` result (vertices, faces, visor).
    """
    cpt = _capytaine()
    from capytaine.bodies.dofs import DofOnSubmesh, RotationDof, TranslationDof

    P = particulars or hull_particulars()
    V, F, T = mesh if mesh is not None else bow_half_mesh(lines, h, particulars=P)
    pose = waterline_pose(d, P, pivot_x)
    Ve = pose.to_earth(V)
    half = cpt.Mesh(Ve, F, faces_metadata={"visor": T.astype(int)}, name="hull_half", auto_check=False)
    sym = cpt.ReflectionSymmetricMesh(half, plane="xOz", name="hull")
    cap_log = logging.getLogger("capytaine")
    prev = cap_log.level
    cap_log.setLevel(logging.ERROR)  # "metadata dropped when joining" while clipping: harmless here
    try:
        wet = sym.immersed_part()
    finally:
        cap_log.setLevel(prev)
    hw = wet.half
    vis_half = np.asarray(hw.faces_metadata["visor"]).astype(bool)
    # clipping can leave slivers lying in the centre plane (a panel beside the zero-breadth stem
    # cut at the waterline): they would coincide with their mirror images. Drop them, and the
    # metadata (capytaine's connected_components fails on it).
    fy = np.array([np.max(np.abs(hw.vertices[list(f), 1])) for f in hw.faces])
    keep = np.nonzero((fy > 1e-6) & (np.asarray(hw.faces_areas) > 1e-8))[0]
    hw = hw.copy(faces_metadata={}).extract_faces(keep)  # (extract_faces mis-indexes metadata)
    wet = cpt.ReflectionSymmetricMesh(hw, plane="xOz", name="hull")
    visor = np.concatenate([vis_half[keep], vis_half[keep]])
    if wet.merged().nb_faces != wet.nb_faces:
        raise RuntimeError(f"internal error: symmetric wetted mesh at d = {d} m has coinciding panels")
    lid_mesh = None
    if lid:
        depth = -float(wet.vertices[:, 2].min())
        lid_mesh = wet.generate_lid(z=-LID_DEPTH_FRACTION * depth, faces_max_radius=float(lid_radius))
        if lid_mesh.nb_faces == 0:
            lid_mesh = None
    hp = pose.to_earth(hinge_point() if hinge is None else np.asarray(hinge, float))
    axis = np.array([0.0, -1.0, 0.0])  # opening (bow-up) rotation
    dofs = {"Heave": TranslationDof((0.0, 0.0, 1.0))}
    vidx = np.nonzero(visor)[0]
    if reciprocity_modes and len(vidx):
        dofs["VisorOpen"] = DofOnSubmesh(RotationDof(rotation_center=hp, direction=axis), vidx)
        dofs["VisorHeave"] = DofOnSubmesh(TranslationDof((0.0, 0.0, 1.0)), vidx)
        dofs["HingeOpen"] = RotationDof(rotation_center=hp, direction=axis)
    body = cpt.FloatingBody(mesh=wet, lid_mesh=lid_mesh, dofs=dofs, name=f"hull_d{d:g}")
    if body.mesh_including_lid.merged().nb_faces != body.mesh_including_lid.nb_faces:
        raise RuntimeError(f"internal error: hull and lid panels coincide at d = {d} m")
    R = pose.R
    info = {"pose": pose, "hinge": hp, "e_x": R @ np.array([1.0, 0.0, 0.0]),
            "e_z": R @ np.array([0.0, 0.0, 1.0]), "axis": axis, "visor": visor,
            "hull_panels": int(wet.nb_faces), "visor_panels": int(visor.sum()),
            "lid_panels": 0 if lid_mesh is None else int(lid_mesh.nb_faces)}
    return body, info


# ----------------------------------------------------------------------------------------------
# Per-panel pressure integrals
# ----------------------------------------------------------------------------------------------
def _unwrap(x):
    """(value, number of infinite factors) of a capytaine SymbolicMultiplication ("∞" × ...)."""
    n = 0
    while hasattr(x, "symbol") and hasattr(x, "value"):
        if x.symbol != "∞":
            raise VisorInputError(f"unexpected symbolic factor {x.symbol!r} in a capytaine result")
        n += 1
        x = x.value
    return np.asarray(x), n


def radiation_from_force(force, omega):
    """(added mass, damping) from a complex generalised radiation force per unit displacement
    amplitude (capytaine, exp(−iωt)): F = ω² A + iω B. At ω = ∞ ``force`` carries two symbolic
    ∞ factors (ω²) and the damping is 0."""
    f, n = _unwrap(force)
    if math.isinf(float(omega)):
        if n != 2:
            raise VisorInputError(f"infinite-frequency force with {n} infinite factors (expected 2)")
        return np.real(f), np.zeros_like(np.real(f))
    if n:
        raise VisorInputError("finite-frequency force with a symbolic factor")
    w = float(omega)
    return np.real(f) / w**2, np.imag(f) / w


def panel_pressure(result):
    """Per-panel pressure on the hull panels (the lid's dropped), complex amplitude per unit heave
    displacement amplitude (exp(−iωt)); at ω = ∞ divided by ω² (returns ``(p, n_inf)``)."""
    p, n = _unwrap(result.pressure)
    return p[np.asarray(result.body.hull_mask)], n


def visor_loads(result, info):
    """Generalised forces of the per-panel pressure of one radiation result.

    Returns a dict of complex forces per unit displacement amplitude (ω² factors symbolic at
    ω = ∞ handled by :func:`radiation_from_force`): ``fx, fz`` (hull-frame components of
    −∫_visor p n dS), ``m_open`` (the moment of −p n about the hinge axis, opening positive),
    ``f_earth`` (3,) of the visor panels in capytaine's frame, ``fz_all_earth``: −∫_all p n_z' dS
    over every hull panel (the summation check against capytaine's body-level Heave force)."""
    p, n = _unwrap(result.pressure)
    p = p[np.asarray(result.body.hull_mask)]
    mesh = result.body.mesh
    nrm = np.asarray(mesh.faces_normals)
    area = np.asarray(mesh.faces_areas)
    c = np.asarray(mesh.faces_centers)
    vis = info["visor"]
    df = -(p * area)[:, None] * nrm                     # force on each panel (complex)
    f_vis = df[vis].sum(axis=0)
    m = np.cross(c[vis] - info["hinge"], df[vis]).sum(axis=0)
    out = {"f_earth": f_vis, "fx": f_vis @ info["e_x"], "fz": f_vis @ info["e_z"],
           "m_open": m @ info["axis"], "fz_all_earth": df[:, 2].sum(), "n_inf": n}
    return out


def _wrap_like(value, n_inf):
    """Re-apply n_inf infinite factors for :func:`radiation_from_force`."""
    from capytaine.tools.symbolic_multiplication import SymbolicMultiplication

    for _ in range(n_inf):
        value = SymbolicMultiplication("∞", value)
    return value


def level_coefficients(body, info, omegas, rho=RHO_SEA, solver=None, reciprocity=True):
    """Visor coefficients of one pitched, clipped body at each omega (rad/s; ``np.inf`` allowed).

    Returns a dict of arrays over omegas: a_z3, a_x3, a_theta3 (kg, kg, kg m), b_z3, b_x3, b_theta3,
    the heave added mass/damping of the whole ship from capytaine (``a33_body``, ``b33_body``) and
    from the all-panel pressure integral (``a33_sum``, ``b33_sum``), the visor coefficients that
    capytaine's own generalised (DofOnSubmesh) influenced dofs give (``a_open_cpt``, ``a_vz_cpt``),
    and with ``reciprocity`` the reverse couplings: the heave force on the ship radiated by the
    visor-only rotation (``a_3open``, ``b_3open``) and visor-only heave (``a_3vz``, ``b_3vz``), the
    whole-hull rotation about the hinge (``a_hinge_3``, ``a_3_hinge``), and the visor-panel vertical
    force in capytaine's frame (``a_vz_earth``, ``b_vz_earth``).
    """
    cpt = _capytaine()
    solver = solver or cpt.BEMSolver()
    omegas = [float(w) for w in omegas]
    # capytaine's own wavelength / irregular-frequency checks are off: their connected_components
    # fails on these symmetric meshes (and is slow on big ones, pitfalls #601); the panel sizes
    # (<= 2.8 m, < 1/8 of the shortest wavelength) and the lid (smooth over 0.17-0.29 Hz) are
    # chosen and checked here instead (provenance "lid", "frequency_sweep").
    keys = ("a_z3", "a_x3", "a_theta3", "b_z3", "b_x3", "b_theta3", "a33_body", "b33_body", "a33_sum",
            "b33_sum", "a_open_cpt", "b_open_cpt", "a_vz_cpt", "b_vz_cpt", "a_vz_earth", "b_vz_earth",
            "a_3open", "b_3open", "a_3vz", "b_3vz", "a_hinge_3", "a_3_hinge", "b_hinge_3", "b_3_hinge")
    out = {k: np.full(len(omegas), np.nan) for k in keys}
    has_modes = "VisorOpen" in body.dofs
    for i, w in enumerate(omegas):
        pb = cpt.RadiationProblem(body=body, radiating_dof="Heave", omega=w, rho=rho, water_depth=np.inf, g=G)
        res = solver.solve(pb, keep_details=True, _check_wavelength=False)
        L = visor_loads(res, info)
        n = L["n_inf"]
        for name, val in (("z3", L["fz"]), ("x3", L["fx"]), ("theta3", L["m_open"]),
                          ("vz_earth", L["f_earth"][2])):
            a, b = radiation_from_force(_wrap_like(val, n), w)
            out["a_" + name][i], out["b_" + name][i] = a, b
        a, b = radiation_from_force(_wrap_like(L["fz_all_earth"], n), w)
        out["a33_sum"][i], out["b33_sum"][i] = a, b
        a, b = radiation_from_force(res.forces["Heave"], w)
        out["a33_body"][i], out["b33_body"][i] = a, b
        if has_modes:
            for dof, key in (("VisorOpen", "open_cpt"), ("VisorHeave", "vz_cpt"), ("HingeOpen", "hinge_3")):
                a, b = radiation_from_force(res.forces[dof], w)
                out["a_" + key][i], out["b_" + key][i] = a, b
        if reciprocity and has_modes:
            for dof, key in (("VisorOpen", "3open"), ("VisorHeave", "3vz"), ("HingeOpen", "3_hinge")):
                pr = cpt.RadiationProblem(body=body, radiating_dof=dof, omega=w, rho=rho, water_depth=np.inf, g=G)
                rr = solver.solve(pr, keep_details=False, _check_wavelength=False)
                a, b = radiation_from_force(rr.forces["Heave"], w)
                out["a_" + key][i], out["b_" + key][i] = a, b
    return out


# ----------------------------------------------------------------------------------------------
# Coefficients over water levels
# ----------------------------------------------------------------------------------------------
def valc_frequency_index(ds):
    """Per level, the indices (into ``ds.freq``) of the VALC106 frequency at which A_z3 and at
    which B_z3 is largest. VALC106 §3.3.1 used "the largest values of the coefficients" over its
    three frequencies; here the added-mass coefficients (a_z3, a_x3, a_theta3) are all taken at the
    frequency of the largest a_z3 and the damping coefficients at that of the largest b_z3, so
    that each triple (vertical, horizontal, moment) comes from one flow (a horizontal force or a
    moment of largest magnitude at another frequency would not be consistent with the vertical one)."""
    fin = np.nonzero(np.isfinite(ds.freq.values))[0]
    ia = fin[np.argmax(np.nan_to_num(ds.a_z3.values[:, fin], nan=-np.inf), axis=1)]
    ib = fin[np.argmax(np.nan_to_num(ds.b_z3.values[:, fin], nan=-np.inf), axis=1)]
    return ia, ib


def bow_visor_coefficients(lines, levels=DEFAULT_LEVELS, h: float = DEFAULT_H, freqs_hz=FREQUENCIES_HZ, *,
                           lid: bool = True, rho: float = RHO_SEA, pivot_x=None, particulars=None,
                           reciprocity: bool = True, lid_radius: float = LID_RADIUS_M, progress: bool = False):
    """Visor coefficients of the wetted bow at each water level d (m, hull-frame height of the
    water surface at the visor centre), at infinite frequency and at ``freqs_hz``.

    Returns an ``xarray.Dataset`` with dims ``d`` (m) and ``freq`` (Hz; the first entry is
    ``inf``): a_z3, a_x3 (kg), a_theta3 (kg m), b_z3, b_x3 (kg/s), b_theta3 (kg m/s) as defined in
    the module docstring; the checks ``a33_body`` (capytaine's heave added mass of the ship),
    ``sum_check_rel`` (all-panel integral vs a33_body), ``recip_open_rel`` and ``recip_vz_rel``
    (reciprocity of the visor-only generalised modes); per level ``trim_deg``, ``hull_panels``,
    ``visor_panels``, ``lid_panels``.
    """
    import xarray as xr
    from tqdm import tqdm

    P = particulars or hull_particulars()
    levels = np.atleast_1d(np.asarray(levels, float))
    if levels.size == 0:
        raise VisorInputError("levels: give at least one water level")
    freqs = np.concatenate([[np.inf], np.asarray(freqs_hz, float)])
    omegas = 2.0 * np.pi * freqs
    mesh = bow_half_mesh(lines, h, particulars=P)
    cpt = _capytaine()
    solver = cpt.BEMSolver()
    rows = []
    meta = {k: np.zeros(levels.size, int) for k in ("hull_panels", "visor_panels", "lid_panels")}
    trim = np.zeros(levels.size)
    it = tqdm(list(enumerate(levels)), desc="bow levels", unit="level", disable=not progress, file=sys.stderr)
    for i, d in it:
        body, info = bow_body(lines, d, h, lid=lid, particulars=P, pivot_x=pivot_x, mesh=mesh,
                              lid_radius=lid_radius)
        for k in meta:
            meta[k][i] = info[k]
        trim[i] = math.degrees(info["pose"].alpha)
        if info["visor_panels"] == 0:  # the visor is dry: nothing to solve (checks stay NaN)
            c = {k: np.zeros(len(omegas)) for k in COEFFS}
        else:
            c = level_coefficients(body, info, omegas, rho=rho, solver=solver, reciprocity=reciprocity)
        rows.append(c)

    def stack(key):
        return np.array([r.get(key, np.full(len(omegas), np.nan)) for r in rows])

    def rel(a, b):
        a, b = np.asarray(a), np.asarray(b)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(np.abs(b) > 0, a / b - 1.0, np.nan)

    data = {}
    for k in COEFFS:
        data[k] = (("d", "freq"), stack(k), {"units": _UNITS[k], "long_name": _LONG[k]})
    data["a33_body"] = (("d", "freq"), stack("a33_body"),
                        {"units": "kg", "long_name": "heave added mass of the whole ship (capytaine, body level)"})
    data["sum_check_rel"] = (("d", "freq"), rel(stack("a33_sum"), stack("a33_body")),
                             {"units": "1",
                              "long_name": "all-panel pressure integral / capytaine heave added mass - 1"})
    data["recip_open_rel"] = (("d", "freq"), rel(stack("a_3open"), stack("a_open_cpt")),
                              {"units": "1", "long_name": "heave force radiated by the visor-only hinge rotation / "
                                                          "hinge moment on the visor due to heave - 1 (added mass)"})
    data["recip_vz_rel"] = (("d", "freq"), rel(stack("a_3vz"), stack("a_vz_cpt")),
                            {"units": "1", "long_name": "heave force radiated by the visor-only heave / vertical "
                                                        "force on the visor due to heave - 1 (added mass)"})
    data["recip_open_b_rel"] = (("d", "freq"), rel(stack("b_3open"), stack("b_open_cpt")),
                                {"units": "1", "long_name": "as recip_open_rel, damping"})
    # the same differences scaled by the infinite-frequency value of the level (the relative
    # error of a finite-frequency coefficient that passes through zero means little)
    scale_open = np.abs(stack("a_open_cpt")[:, :1])
    scale_vz = np.abs(stack("a_vz_cpt")[:, :1])
    with np.errstate(invalid="ignore", divide="ignore"):
        data["recip_open_scaled"] = (("d", "freq"), (stack("a_3open") - stack("a_open_cpt")) / scale_open,
                                     {"units": "1", "long_name": "reciprocity difference of the hinge-moment "
                                                                 "added mass / its infinite-frequency value"})
        data["recip_vz_scaled"] = (("d", "freq"), (stack("a_3vz") - stack("a_vz_cpt")) / scale_vz,
                                   {"units": "1", "long_name": "reciprocity difference of the vertical added "
                                                               "mass / its infinite-frequency value"})
    data["own_vs_cpt_open_rel"] = (("d", "freq"), rel(stack("a_theta3"), stack("a_open_cpt")),
                                   {"units": "1", "long_name": "own visor-panel moment integral / capytaine's "
                                                               "DofOnSubmesh influenced dof - 1"})
    data["a_vz_earth"] = (("d", "freq"), stack("a_vz_earth"),
                          {"units": "kg", "long_name": "earth-vertical force on the visor panels per unit heave "
                                                       "acceleration (capytaine frame)"})
    data["trim_deg"] = (("d",), trim, {"units": "deg", "long_name": "bow-down trim of the ship at this level"})
    for k, v in meta.items():
        data[k] = (("d",), v, {"units": "1", "long_name": k.replace("_", " ")})
    ds = xr.Dataset(data, coords={"d": ("d", levels, {"units": "m", "long_name": "water level at the visor centre "
                                                                                  "(hull frame, above baseline)"}),
                                  "freq": ("freq", freqs, {"units": "Hz", "long_name": "oscillation frequency"})})
    ds.attrs.update({"h_m": float(h), "lid": int(bool(lid)), "lid_radius_m": float(lid_radius),
                     "rho_kg_m3": float(rho), "pivot_x_m": float(P.lcg if pivot_x is None else pivot_x),
                     "x_ref_m": float(VISOR_CENTRE_X), "hinge_x_m": float(hinge_point()[0]),
                     "hinge_z_m": float(hinge_point()[2])})
    return ds


def table_from_dataset(ds):
    """The shipped table's columns (TABLE_COLUMNS) from :func:`bow_visor_coefficients` output:
    a_* at the VALC106 frequency of the largest a_z3, b_* at that of the largest b_z3
    (:func:`valc_frequency_index`), inf_a_* at infinite frequency."""
    ia, ib = valc_frequency_index(ds)
    rows = np.arange(ds.sizes["d"])
    i_inf = int(np.nonzero(~np.isfinite(ds.freq.values))[0][0])
    out = {"d_m": ds.d.values, "trim_deg": ds.trim_deg.values}
    names = {"a_z3": "a_z3_kg", "a_x3": "a_x3_kg", "a_theta3": "a_theta3_kg_m", "b_z3": "b_z3_kg_s",
             "b_x3": "b_x3_kg_s", "b_theta3": "b_theta3_kg_m_s"}
    for k, col in names.items():
        out[col] = ds[k].values[rows, ia if k.startswith("a") else ib]
    for k in ("a_z3", "a_x3", "a_theta3"):
        out["inf_" + names[k]] = ds[k].values[:, i_inf]
    assert tuple(out) == TABLE_COLUMNS
    return out


def build_bow_tables(lines, out_dir=None, levels=DEFAULT_LEVELS, h: float = DEFAULT_H, freqs_hz=FREQUENCIES_HZ, *,
                     lid: bool = True, command: str | None = None, extra: dict | None = None,
                     progress: bool = False, write: bool = True, reciprocity: bool = True):
    """Compute and write ``visor_bow_hydro.csv`` and ``visor_bow_hydro_provenance.json`` to
    ``out_dir`` (default models/estonia). ``extra``: more provenance entries (the script adds the
    convergence, lid, trim and strip checks). Returns ``(table dict, provenance dict, dataset)``."""
    import capytaine

    t0 = _dt.datetime.now(_dt.UTC)
    P = hull_particulars()
    ds = bow_visor_coefficients(lines, levels, h, freqs_hz, lid=lid, particulars=P, progress=progress,
                                reciprocity=reciprocity)
    tab = table_from_dataset(ds)
    fin = np.isfinite(ds.freq.values)

    def lst(a, nd=6):
        return [None if not np.isfinite(x) else float(f"{x:.{nd}g}") for x in np.ravel(a)]

    vis = ds.visor_panels.values > 0
    prov = {
        "description": "Visor coefficients as part of the wetted bow (visor-mj issue 18, deliverable 1): "
                       "heave radiation of the whole pitched hull with its visor, pressure integrated over the "
                       "visor panels only",
        "created_utc": t0.isoformat(timespec="seconds"),
        "command": command or "python scripts/make_bow_tables.py",
        "module": "visor_mj.bow_bem",
        "capytaine_version": capytaine.__version__,
        "green_function": "Delhommeau (capytaine default), infinite depth, zero speed",
        "rho_kg_per_m3": float(RHO_SEA), "g_m_per_s2": float(G),
        "hull": {"lines": "visor_mj.validation.estonia_hull EstoniaLines (shipped_lines(): models/estonia/"
                          "hull_provenance.json), the lines behind models/estonia/hull.stl, panelled anew by "
                          "bow_bem.bow_half_mesh (hull.stl stops at the deck, 14.3 m, below the visor top)",
                 "particulars": {k: float(v) for k, v in vars(P).items()},
                 "visor_geometry": {k: float(v) for k, v in vars(lines.v).items()},
                 "symmetry": "port half meshed, capytaine ReflectionSymmetricMesh about y = 0"},
        "pose": {"method": "the whole ship pitched (bow down) about the CG station on its calm trim line so that "
                           "the water surface is at hull-frame height d at the visor centre; mesh rotated so that this "
                           "plane is z = 0, then clipped by capytaine immersed_part",
                 "pivot": [float(P.lcg), 0.0, float(P.trim_line(P.lcg))],
                 "x_ref_m": float(VISOR_CENTRE_X)},
        "heave_mode": "earth-vertical translation of the ship (the direction of the relative motion)",
        "frame_of_forces": "hull frame of the pitched ship: x along the baseline forward, z normal to it up",
        "hinge_point_m": [float(x) for x in hinge_point()],
        "hinge_axis": "y; moments positive in the opening (bow-up) sense, i.e. about -y",
        "sign_convention": "F = -A xi3_ddot - B xi3_dot for the ship's heave xi3 (up); M_open = -A_theta3 xi3_ddot "
                           "- B_theta3 xi3_dot. Heave up sucks the visor down and forward: a_z3 > 0, a_x3 < 0",
        "visor_panel_definition": "tagged when the mesh is built: the side panels forward of the bulkhead station "
                                  "between the z_low and z_top waterlines, and the part of the visor's back face "
                                  "above the deck that stands out of the bulwark",
        "mesh_above_deck": "walls (bow_half_mesh top='walls'): the hull side continued vertically above the deck "
                           "(14.3 m) as a bulwark and the visor side continued vertically above its top (15.4 m), "
                           f"to {WALL_TOP_Z} m: no water on the deck or the visor top (as in VALC106, whose visor "
                           "is clipped at horizontal waterlines up to its top); see deck_vs_walls",
        "panel_size_bow_m": float(h),
        "lid": {"used": bool(lid), "faces_max_radius_m": float(LID_RADIUS_M),
                "depth": f"{LID_DEPTH_FRACTION} x the wetted depth of the ship below the free surface"},
        "frequencies_hz": [float(f) for f in freqs_hz],
        "table_columns": {
            "a_*, b_*": "VALC106 frequencies (section 3.3.1, 'the largest values'): a_z3, a_x3, a_theta3 at the "
                        "frequency of the largest a_z3, b_* at the frequency of the largest b_z3 (per level; "
                        "valc_frequency_index), so that each triple comes from one flow",
            "inf_a_*": "infinite frequency (phi = 0 on the free surface), the water-entry limit; damping is 0 there",
            "trim_deg": "bow-down trim of the ship at that level"},
        "which_for_impact": (
            "Eq. 9 (F_rd = m33 xi_r_ddot + b33 xi_r_dot) is a linear radiation force at the encounter frequencies: "
            "use a_* and b_* (the VALC106-frequency maximum) to reproduce the report. The impact term of eq. 15, "
            "dm33/dz xi_r_dot^2, is the momentum change of the water-entry (von Karman / Wagner) flow, whose time "
            "scale (the wetting of the visor) is short against the wave period; the consistent free-surface condition "
            "for it is phi = 0, the infinite-frequency limit: use d(inf_a_z3)/dd. VALC106 used the same "
            "(largest-over-frequencies) m33 in both terms; at these frequencies the largest value is close to the "
            "infinite-frequency one (table), so the choice moves the impact term by the difference of the two slopes."),
        "levels_m": lst(ds.d.values),
        "trim_deg": lst(ds.trim_deg.values, 5),
        "water_level_at_bulkhead_m": lst([waterline_pose(d, P).water_level(lines.v.x_bulkhead)
                                          for d in ds.d.values], 5),
        "water_level_at_stem_top_m": lst([waterline_pose(d, P).water_level(float(lines.v.stem_x(lines.v.z_top)))
                                          for d in ds.d.values], 5),
        "hull_panels": [int(x) for x in ds.hull_panels.values],
        "visor_panels": [int(x) for x in ds.visor_panels.values],
        "lid_panels": [int(x) for x in ds.lid_panels.values],
        "per_frequency": {k: {f"{f:g}Hz" if np.isfinite(f) else "inf": lst(ds[k].values[:, j])
                              for j, f in enumerate(ds.freq.values)} for k in COEFFS},
        "a33_ship_kg": {f"{f:g}Hz" if np.isfinite(f) else "inf": lst(ds.a33_body.values[:, j])
                        for j, f in enumerate(ds.freq.values)},
        "summation_check_max_abs_rel": _nanmax_abs([ds.sum_check_rel.values[vis]]),
        "reciprocity": {
            "definition": "A(visor-only rotation about the hinge -> ship heave force) / A(ship heave -> hinge moment "
                          "on the visor panels) - 1, and likewise for the visor-only vertical translation",
            "open_added_mass_rel": {str(float(d)): lst(ds.recip_open_rel.values[i], 4)
                                    for i, d in enumerate(ds.d.values) if vis[i]},
            "open_damping_rel": {str(float(d)): lst(ds.recip_open_b_rel.values[i][fin], 4)
                                 for i, d in enumerate(ds.d.values) if vis[i]},
            "vertical_added_mass_rel": {str(float(d)): lst(ds.recip_vz_rel.values[i], 4)
                                        for i, d in enumerate(ds.d.values) if vis[i]},
            "open_added_mass_diff_over_inf_value": {str(float(d)): lst(ds.recip_open_scaled.values[i], 4)
                                                    for i, d in enumerate(ds.d.values) if vis[i]},
            "vertical_added_mass_diff_over_inf_value": {str(float(d)): lst(ds.recip_vz_scaled.values[i], 4)
                                                        for i, d in enumerate(ds.d.values) if vis[i]},
            "max_abs_rel_added_mass_d_ge_10m": _nanmax_abs(
                [ds.recip_open_rel.values[ds.d.values >= 10.0], ds.recip_vz_rel.values[ds.d.values >= 10.0]]),
            "max_abs_rel_added_mass_inf_all_levels": _nanmax_abs(
                [ds.recip_open_rel.values[vis, 0], ds.recip_vz_rel.values[vis, 0]]),
            "max_abs_rel_damping_d_ge_10m": _nanmax_abs([ds.recip_open_b_rel.values[ds.d.values >= 10.0][:, fin]]),
            "max_abs_diff_over_inf_value_all_levels": _nanmax_abs(
                [ds.recip_open_scaled.values[vis], ds.recip_vz_scaled.values[vis]]),
            "note": "below d = 9-10 m the wetted visor is a thin strip at the waterline; there the finite-frequency "
                    "coefficients are a few tonnes, pass through zero (the pressure rho g zeta of the ship's own "
                    "radiated wave) and the discrete reciprocity is looser (see the scaled differences)",
        },
        "interpolation": "load_bow_tables: PCHIP through the levels (monotone between points), 0 below the first "
                         "level, held constant above the last; derivatives from the PCHIP",
    }
    if len(ds.d) >= 2:
        bt = BowTables({k: tab[k] for k in TABLE_COLUMNS}, source="build")
        dd = [float(x) for x in ds.d.values if x > ds.d.values[0]]
        prov["impact_slopes_kg_per_m"] = {
            "d_m": dd, "d_inf_a_z3_dd": lst(bt.derivative("inf_a_z3", dd), 5),
            "d_a_z3_dd": lst(bt.derivative("a_z3", dd), 5),
            "note": "PCHIP slopes of the two A_z3 columns at the levels (what eq. 15 multiplies by xi_r_dot^2)"}
    if extra:
        prov.update(extra)
    prov["elapsed_s"] = round((_dt.datetime.now(_dt.UTC) - t0).total_seconds(), 1)
    if write:
        write_bow_tables(out_dir, tab, prov)
    return tab, prov, ds


def _nanmax_abs(arrays):
    v = np.abs(np.concatenate([np.ravel(a) for a in arrays])) if arrays else np.array([])
    v = v[np.isfinite(v)]
    return float(v.max()) if v.size else None


def write_bow_tables(out_dir, tab: dict, prov: dict):
    """Write ``visor_bow_hydro.csv`` (TABLE_COLUMNS) and ``visor_bow_hydro_provenance.json``."""
    from .paths import ESTONIA_DIR

    out_dir = Path(out_dir) if out_dir is not None else ESTONIA_DIR
    out_dir.mkdir(parents=True, exist_ok=True)
    write_csv(out_dir / "visor_bow_hydro.csv", {k: tab[k] for k in TABLE_COLUMNS}, fmt="%.8g")
    (out_dir / "visor_bow_hydro_provenance.json").write_text(json.dumps(prov, indent=2) + "\n")


# ----------------------------------------------------------------------------------------------
# Independent 2-D check: strips through the visor, water-entry (infinite-frequency) added mass
# ----------------------------------------------------------------------------------------------
def strip_visor_added_mass(d, geom=None, *, pose: WaterlinePose | None = None, n_sections: int = 41,
                           n_terms: int = 6, rho: float = RHO_SEA, n_points: int = 40):
    """Strip-theory estimate of the visor's vertical added mass at water level ``d`` (m).

    Transverse sections of the visor (hull-frame stations from the bulkhead to where the water
    surface meets the stem), each a V-section from the water surface (local level of ``pose``; by
    default the same pitched water surface as the panel method) down to the visor's lower edge
    (z_low aft of the stem foot, the stem line forward of it). Each section gets its own 2-D
    infinite-frequency added mass from a close-fit conformal map (:func:`visor_mj.strip.closefit_map`,
    :func:`visor_mj.strip.conformal_added_mass_infinite`), from a Lewis form
    (:func:`visor_mj.strip.lewis_coefficients`) and from a von Karman flat plate of the local
    waterline half-breadth c (ρ π c²/2). The hull below the visor (the zero-breadth stem and the
    bulb) and the hull aft of the bulkhead are not in the sections.

    Returns a dict: x (m), a33_closefit, a33_lewis, a33_plate (kg/m), and the totals a_z3_closefit,
    a_z3_lewis, a_z3_plate (kg), with the vertical-force lever arm about the hinge (m).
    """
    from .strip import closefit_maps, conformal_added_mass_infinite, lewis_coefficients
    from .visor import VisorGeometry

    g = geom or VisorGeometry()
    pose = pose or waterline_pose(d)
    xs_top = float(g.stem_x(g.z_top))

    def z_bottom(x):
        t = (np.asarray(x, float) - g.x_stem_foot) / (g.x_stem_top - g.x_stem_foot)
        return np.where(x <= g.x_stem_foot, g.z_low, g.z_low + np.clip(t, 0, None) * (g.z_top - g.z_low))

    # forward end: where the local water level meets the stem (or the stem top)
    xx = np.linspace(g.x_bulkhead, xs_top, 4001)
    wet = np.minimum(pose.water_level(xx), g.z_top) > z_bottom(xx) + 1e-9
    if not wet.any():
        z = np.zeros(1)
        return {"x": z, "a33_closefit": z, "a33_lewis": z, "a33_plate": z, "a_z3_closefit": 0.0,
                "a_z3_lewis": 0.0, "a_z3_plate": 0.0, "lever_closefit_m": float("nan")}
    x_end = float(xx[np.nonzero(wet)[0][-1]])
    x = np.linspace(g.x_bulkhead, x_end, int(n_sections))
    contours, b, T, area, ok = [], [], [], [], []
    for xi in x:
        zw = min(float(pose.water_level(xi)), g.z_top)
        zb = float(z_bottom(xi))
        if zw - zb < 1e-3:
            ok.append(False)
            contours.append(None)
            b.append(0.0), T.append(0.0), area.append(0.0)
            continue
        zz = np.linspace(zw, zb, 81)
        yy = g.half_breadth(np.full_like(zz, xi), zz)
        yy[-1] = 0.0
        lat, dep = yy, zw - zz
        ok.append(yy[0] > 1e-3)
        contours.append((lat, dep))
        b.append(float(yy[0])), T.append(float(zw - zb))
        area.append(float(2 * np.trapezoid(yy[::-1], zz[::-1])))
    ok = np.array(ok)
    a_cf = np.zeros(x.size)
    idx = np.nonzero(ok)[0]
    if idx.size:
        coefs, ms, _ = closefit_maps([contours[i] for i in idx], n_terms=n_terms, n_points=n_points)
        good = np.all(np.isfinite(coefs), axis=1)
        a_cf[idx[good]] = conformal_added_mass_infinite(coefs[good], ms[good], rho=rho)
    b, T, area = np.array(b), np.array(T), np.array(area)
    a1, a3, msl, okl = lewis_coefficients(b, T, area, warn=False)
    a_lw = np.where(okl & ok, rho * np.pi / 2 * msl**2 * ((1 + a1) ** 2 + 3 * a3**2), 0.0)
    a_pl = np.where(ok, rho * np.pi * b**2 / 2, 0.0)
    xh = float(hinge_point()[0])
    tot = {k: float(np.trapezoid(v, x)) for k, v in (("cf", a_cf), ("lw", a_lw), ("pl", a_pl))}
    lever = float(np.trapezoid(a_cf * (x - xh), x) / tot["cf"]) if tot["cf"] > 0 else float("nan")
    return {"x": x, "a33_closefit": a_cf, "a33_lewis": a_lw, "a33_plate": a_pl, "a_z3_closefit": tot["cf"],
            "a_z3_lewis": tot["lw"], "a_z3_plate": tot["pl"], "lever_closefit_m": lever}


# ----------------------------------------------------------------------------------------------
# Loader of the shipped table
# ----------------------------------------------------------------------------------------------
class BowTables:
    """Interpolators of the shipped bow-visor table against the water level d at the visor (m).

    For every coefficient column c of :data:`TABLE_COLUMNS` (without the unit suffix: ``a_z3``,
    ``a_x3``, ``a_theta3``, ``b_z3``, ``b_x3``, ``b_theta3``, ``inf_a_z3``, ``inf_a_x3``,
    ``inf_a_theta3``) the object has ``c(d)`` and its derivative ``dc_dd(d)``. PCHIP (monotone
    cubic Hermite) through the tabulated levels; 0 below the first level (the visor is dry below
    z_low); the last value is held, with zero derivative, above the last level (16 m in the
    shipped table: the whole visor side is then wet, and the table says nothing about green water
    on the visor top or the deck).
    """

    _SUFFIX: ClassVar[dict] = {"a_z3": "_kg", "a_x3": "_kg", "a_theta3": "_kg_m", "b_z3": "_kg_s", "b_x3": "_kg_s",
               "b_theta3": "_kg_m_s"}

    def __init__(self, columns: dict, source: str = ""):
        from scipy.interpolate import PchipInterpolator

        missing = [c for c in TABLE_COLUMNS if c not in columns]
        if missing:
            raise VisorInputError(f"bow tables: missing columns {missing} in {source or 'table'}")
        d = np.asarray(columns["d_m"], float)
        if d.size < 2 or np.any(np.diff(d) <= 0):
            raise VisorInputError(f"bow tables: d_m must increase with at least two rows ({source})")
        self.source = source
        self.d = d
        self.columns = {k: np.asarray(v, float) for k, v in columns.items()}
        self._pchip = {}
        for base, suf in self._SUFFIX.items():
            for pre in ("", "inf_"):
                col = pre + base + suf
                if col in columns:
                    self._pchip[pre + base] = PchipInterpolator(d, self.columns[col])

    def names(self):
        return tuple(self._pchip)

    def value(self, name, d):
        """Interpolated coefficient ``name`` at water level(s) d (m)."""
        if name not in self._pchip:
            raise VisorInputError(f"bow tables: unknown coefficient {name!r}; have {self.names()}")
        d = np.asarray(d, float)
        v = self._pchip[name](np.clip(d, self.d[0], self.d[-1]))
        return np.where(d < self.d[0], 0.0, v)

    def derivative(self, name, d):
        """d(coefficient)/dd at water level(s) d (per m); 0 outside the table."""
        if name not in self._pchip:
            raise VisorInputError(f"bow tables: unknown coefficient {name!r}; have {self.names()}")
        d = np.asarray(d, float)
        v = self._pchip[name].derivative()(np.clip(d, self.d[0], self.d[-1]))
        return np.where((d < self.d[0]) | (d > self.d[-1]), 0.0, v)

    def __getattr__(self, attr):
        pchip = self.__dict__.get("_pchip", {})
        if attr.startswith("d") and attr.endswith("_dd") and attr[1:-3] in pchip:
            return lambda d, _n=attr[1:-3]: self.derivative(_n, d)
        if attr in pchip:
            return lambda d, _n=attr: self.value(_n, d)
        raise AttributeError(attr)


def load_bow_tables(path=None) -> BowTables:
    """Read ``models/estonia/visor_bow_hydro.csv`` (or ``path``) into :class:`BowTables`."""
    from .paths import ESTONIA_DIR
    from .visor import _read_csv

    path = Path(path) if path is not None else ESTONIA_DIR / "visor_bow_hydro.csv"
    return BowTables(_read_csv(path), source=str(path.name))
