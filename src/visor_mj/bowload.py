"""The "bow" load model: the visor as part of the wetted bow, its load as a vector (issue 18).

This module owns the load model ``[visor] load_model = "bow"``; the VALC106 model of eq. (5)-(15)
stays in :mod:`visor_mj.loads`, unchanged. Pure, vectorised numpy; SI units inside (m, s, kg, N);
hull frame (x forward from the AP, z above the baseline); moments about +y as in
:class:`visor_mj.loads.PressureTable` (``M_y = r_z F_x − r_x F_z``, so an opening moment is
negative here and ``−M_y`` in the reactions).

Three groups of forces, each a force (x, z) at a point of application, as the MuJoCo model
takes them (:meth:`visor_mj.sim.Simulator._hydro_wrench`):

a. **Hydrostatic and Froude-Krylov pressure** integrated over the instantaneous wetted outer panels
   of the visor mesh (:class:`visor_mj.loads.PressureTable`, VALC106 eq. 10, 13), as the
   ``pressure`` horizontal model does. With ``froude_krylov = "consistent"`` the separate
   Froude-Krylov term ρgη is left out: the hydrostatic pressure ρg(d − z) is already taken to the
   instantaneous wave surface (d includes η), so adding ρgη there counts the incident wave twice
   and gives a pressure ρgη at the free surface instead of zero (VALC106 eq. 10-14). The
   "consistent" pressure ρg(d − z) is zero at the free surface. It neglects the decay e^{kz} of
   the wave's dynamic pressure over the wetted height (k|z| ≈ 0.2 at the spectral peak).

b. **The momentum load as a vector**, each component k in {z, x, θ}::

       F_k = A_k3 ξ̈r + (dA_k3/dz) ξ̇r² + B_k3 ξ̇r + (dB_k3/dz) ξr ξ̇r

   with A_k3, B_k3 the heave added mass and damping of the *visor panels* of the wetted hull
   (:class:`BowTables`; the θ row is the moment about the hinge axis). The vertical row with the
   bow coefficients replaces eq. (9) + (15); the x and θ rows give its horizontal part and its
   moment from the same pressure, not from an assumption. With ``impact = "entry"`` the two
   non-linear (impact) terms act only while the water rises on the visor (ξ̇r > 0): a body leaving
   the water sheds no momentum into a jet (von Karman / Wagner water entry has no exit
   counterpart), so the slamming force is not mirrored at water exit.

c. **The horizontal relative flow** as a stagnation pressure on the forward-facing wetted panels
   (:class:`RelativeFlowTable`)::

       p = C_p ½ρ |U_r|² (n·Û_r)²   where n·Û_r < 0 (the panel faces the flow)

   with U_r the velocity of the water past the visor in the x-z plane: the ship's speed plus the
   incident wave's orbital velocity, U_r = (u_x − V, w). The orbital velocity is taken at the
   visor's reference station at the instantaneous surface (Wheeler stretching): the same wave
   components as η, deep water, u_x = ω cos μ η_i, w = ∂η/∂t at a fixed point. It is uniform over
   the visor (15 m long against wavelengths of 60-100 m) and an upper bound over the wetted
   height (e^{−ks} ≥ 0.88 at the peak for s ≤ 2 m). The transverse component (bow seas) is left
   out: the model is symmetric in y. C_p is the one coefficient, **calibrated** by the only
   quantitative statement of VALC106 §3.3.4, "at a large bow submergence the force is about 100 t
   at 15 kn": in calm water (u = w = 0), the vertical component at d = 12 m
   (:data:`visor_mj.loads.STEADY_REFERENCE_DRAUGHT_M`) is 100 t·g, as the steady-force model of
   the VALC106 load model is set. Its horizontal component and its moment then follow from the
   geometry and the waves. It replaces the steady force F_st of §3.3.4.

F_Z of the bow model (channel ``fz_kN``) is eq. (7) with these terms: F_i + (b, vertical) +
ρg∇ + F_FK (0 when consistent) + (c, vertical) + F_W; the channels ``f_radiation_kN`` and
``f_impact_kN`` hold the linear and non-linear parts of (b), ``f_steady_kN`` the vertical part of (c).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from .errors import VisorInputError
from .loads import (
    KNOT,
    LCG,
    RHO,
    STEADY_REFERENCE_DRAUGHT_M,
    STEADY_REFERENCE_KN,
    STEADY_REFERENCE_N,
    TERM_KEYS,
    VISOR_MASS,
    X_B,
    G,
    PressureTable,
    _clip_below,
    _coeffs,
    relative_motion,
    trim_draught,
    visor_draught,
)

__all__ = ["BowTablesLike", "BowCoefficients", "load_bow_coefficients", "RelativeFlowTable", "momentum_vector",
           "bow_loads", "IMPACT_MODES",
           "FROUDE_KRYLOV_MODES", "flow_coefficients"]

#: ``impact``: the non-linear momentum terms always (VALC106) or only while the water rises.
IMPACT_MODES = ("always", "entry")
#: ``froude_krylov``: VALC106's ρgη on top of the hydrostatic pressure to the wave surface, or not.
FROUDE_KRYLOV_MODES = ("valc106", "consistent")
#: Rows of the bow coefficients: vertical force, horizontal force, moment about the hinge axis.
ROWS = ("z", "x", "t")


class BowTablesLike(Protocol):
    """What the bow model needs from the visor-panel coefficients of the wetted bow.

    ``coefficients(d)`` returns a dict of arrays shaped like d: ``a_z3, a_x3, a_t3`` [kg, kg,
    kg m], ``b_z3, b_x3, b_t3`` [kg/s, kg/s, kg m/s] and their derivatives with the water level
    ``da_z3`` … ``db_t3`` (per m). ``a_t3``/``b_t3`` are moments about +y through ``hinge`` (x, z),
    hull frame, m; zero below ``z_low``.
    """

    z_low: float
    hinge: tuple

    def coefficients(self, d) -> dict: ...


class BowCoefficients:
    """The wetted-bow coefficients as functions of the water level d (:class:`BowTablesLike`).

    A view of :class:`visor_mj.bow_bem.BowTables` (the one reader and interpolator of
    ``models/estonia/visor_bow_hydro.csv``). The linear terms A_k3 ξ̈r + B_k3 ξ̇r use the largest
    value over the VALC106 frequencies, as VALC106 §3.3.1 does for m33 (the wave-frequency
    radiation). The impact terms take dA_k3/dz of the **infinite-frequency** added mass: water
    entry is a high-frequency event, in which the free surface acts as φ = 0 (von Karman 1929,
    Wagner 1932); dB_k3/dz comes from the frequency set (B vanishes at infinite frequency).
    Moments are returned about +y through ``hinge`` (the module's convention): the table's
    opening-positive moments about its own hinge ``table_hinge`` (x, z), negated, and moved with
    M' = M + (h − h') × F, applied to the interpolated values (so the transfer is exact).
    """

    _ROWS = {"z": "z3", "x": "x3", "t": "theta3"}

    def __init__(self, tables, table_hinge, hinge=None):
        self.tables = tables
        self.z_low = float(tables.d[0])
        self.table_hinge = (float(table_hinge[0]), float(table_hinge[1]))
        self.hinge = self.table_hinge if hinge is None else (float(hinge[0]), float(hinge[1]))

    @classmethod
    def from_csv(cls, path=None) -> BowCoefficients:
        """The shipped table (default ``models/estonia/visor_bow_hydro.csv``) and the hinge of its
        provenance (``hinge_point_m``)."""
        import json
        from pathlib import Path

        from .bow_bem import load_bow_tables
        from .paths import ESTONIA_DIR

        p = Path(path) if path is not None else ESTONIA_DIR / "visor_bow_hydro.csv"
        tables = load_bow_tables(p)
        prov = p.with_name(p.stem + "_provenance.json")
        try:
            hinge = json.loads(prov.read_text())["hinge_point_m"]
        except (OSError, ValueError, KeyError) as exc:
            raise VisorInputError(f"bow tables: {prov.name} must give hinge_point_m ({exc})") from None
        return cls(tables, (hinge[0], hinge[2]))

    def moved_to(self, hinge) -> BowCoefficients:
        """The same coefficients with the moments about another hinge axis (x, z), hull frame."""
        return BowCoefficients(self.tables, self.table_hinge, hinge)

    def coefficients(self, d) -> dict:
        t = self.tables
        d = np.asarray(d, dtype=float)
        out = {}
        for k, c in self._ROWS.items():
            sign = -1.0 if k == "t" else 1.0          # opening-positive (about -y) -> about +y
            out[f"a_{k}3"] = sign * t.value(f"a_{c}", d)
            out[f"b_{k}3"] = sign * t.value(f"b_{c}", d)
            out[f"da_{k}3"] = sign * t.derivative(f"inf_a_{c}", d)
            out[f"db_{k}3"] = sign * t.derivative(f"b_{c}", d)
        rx, rz = self.table_hinge[0] - self.hinge[0], self.table_hinge[1] - self.hinge[1]
        if rx or rz:
            for key in ("a", "b", "da", "db"):
                out[f"{key}_t3"] = out[f"{key}_t3"] + rz * out[f"{key}_x3"] - rx * out[f"{key}_z3"]
        return out


def load_bow_coefficients(path=None) -> BowCoefficients:
    """The shipped wetted-bow coefficients (:meth:`BowCoefficients.from_csv`)."""
    return BowCoefficients.from_csv(path)


def momentum_vector(tables: BowTablesLike, d, xr, xr_t, xr_tt, impact: str = "always") -> dict:
    """The momentum load F_k = A_k3 ξ̈r + A'_k3 ξ̇r² + B_k3 ξ̇r + B'_k3 ξr ξ̇r, k in (z, x, t).

    Returns {"lin_k": linear part, "imp_k": non-linear (impact) part} for each row, N (N m for t,
    about +y through ``tables.hinge``). ``impact="entry"`` keeps the non-linear part only where
    ξ̇r > 0.
    """
    if impact not in IMPACT_MODES:
        raise VisorInputError(f"visor.impact must be one of {IMPACT_MODES}, got {impact!r}")
    c = tables.coefficients(d)
    rising = 1.0 if impact == "always" else (np.asarray(xr_t) > 0.0)
    out = {}
    for k in ROWS:
        out[f"lin_{k}"] = c[f"a_{k}3"] * xr_tt + c[f"b_{k}3"] * xr_t
        out[f"imp_{k}"] = (c[f"da_{k}3"] * xr_t * xr_t + c[f"db_{k}3"] * xr * xr_t) * rising
    return out


@dataclass
class RelativeFlowTable:
    """Stagnation-pressure integrals of the wetted outer visor panels, against (d, flow angle φ).

    For a flow direction Û = (cos φ, 0, sin φ) (the direction the water moves past the visor, in
    the x-z plane; φ = π is the calm-water flow of a ship going ahead) and a water level d::

        force(d, φ) = Σ_wet max(−n·Û, 0)² (−n) dS          (x, z), m²
        moment(d, φ) = Σ_wet max(−n·Û, 0)² (c − ref) × (−n) dS   (about +y), m³

    so that the force of the pressure C_p ½ρ|U|²(n·Û)² is C_p ½ρ|U|² force(d, φ). Panels of the
    back bulkhead (inside the hull) are excluded, as in :class:`visor_mj.loads.PressureTable`;
    panels cut by the waterline are clipped. Bilinear interpolation on the uniform grid, periodic
    in φ; zero at and below the grid's first level.
    """

    draught: np.ndarray      # (nd,)
    phi: np.ndarray          # (nphi,), uniform on [-π, π)
    ref: np.ndarray          # (3,)
    fx: np.ndarray           # (nd, nphi)
    fz: np.ndarray
    my: np.ndarray
    coefficient: float = 1.0  # C_p (set by :meth:`calibrated`)

    @classmethod
    def from_mesh(cls, mesh, z_low: float, z_top: float, ref, n: int = 120, n_phi: int = 144):
        tri = np.asarray(mesh.triangles, dtype=float)
        nrm = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        nn = np.linalg.norm(nrm, axis=1)
        keep = nn > 0
        tri, nrm = tri[keep], nrm[keep] / nn[keep, None]
        tri = tri[nrm[:, 0] > -np.cos(np.radians(10.0))]          # not the back bulkhead
        ref = np.asarray(ref, dtype=float)
        ds = np.linspace(z_low, z_top, n)
        phi = -np.pi + 2.0 * np.pi * np.arange(n_phi) / n_phi
        U = np.stack([np.cos(phi), np.sin(phi)], axis=0)            # (2, nphi): x, z
        def terms(t):
            """Per panel: (fx, fz, my) weighted by max(-n.U, 0)^2 for every phi, (k, nphi) each."""
            f = -0.5 * np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])     # -(n dS)
            a = np.linalg.norm(f, axis=1)
            ok = a > 0
            f, t, a = f[ok], t[ok], a[ok]
            facing = np.maximum((f[:, [0, 2]] / a[:, None]) @ U, 0.0) ** 2   # (-n . U)^2 where facing
            m = np.cross(t.mean(axis=1) - ref, f)[:, 1]
            return f[:, 0, None] * facing, f[:, 2, None] * facing, m[:, None] * facing

        # panels wholly below a level contribute whole: sort them by their top and keep prefix sums;
        # only the panels that the level cuts are clipped (as PressureTable does)
        zmax = tri[:, :, 2].max(axis=1)
        order = np.argsort(zmax, kind="stable")
        tri, zmax = tri[order], zmax[order]
        zmin = tri[:, :, 2].min(axis=1)
        prefix = [np.vstack([np.zeros((1, n_phi)), np.cumsum(c, axis=0)]) for c in terms(tri)]
        FX, FZ, MY = (np.zeros((n, n_phi)) for _ in range(3))
        for i, d in enumerate(ds):
            k = int(np.searchsorted(zmax, d, side="right"))
            cut = k + np.flatnonzero(zmin[k:] < d)
            part = terms(_clip_below(tri[cut], d)) if cut.size else None
            for T, P, j in ((FX, prefix[0], 0), (FZ, prefix[1], 1), (MY, prefix[2], 2)):
                T[i] = P[k] + (part[j].sum(axis=0) if part is not None else 0.0)
        return cls(ds, phi, ref, FX, FZ, MY)

    def integrals(self, d, phi):
        """(fx, fz, my) at water levels d and flow angles phi (arrays of one shape)."""
        d = np.asarray(d, dtype=float)
        phi = np.asarray(phi, dtype=float)
        nd, nphi = self.fx.shape
        u = np.clip((d - self.draught[0]) * ((nd - 1) / (self.draught[-1] - self.draught[0])), 0.0, nd - 1.0)
        i = np.minimum(u.astype(np.int64), nd - 2)
        wu = u - i
        v = ((phi - self.phi[0]) * (nphi / (2.0 * np.pi))) % nphi
        j = v.astype(np.int64) % nphi
        wv = v - np.floor(v)
        j1 = (j + 1) % nphi
        out = []
        for T in (self.fx, self.fz, self.my):
            val = ((1 - wu) * ((1 - wv) * T[i, j] + wv * T[i, j1])
                   + wu * ((1 - wv) * T[i + 1, j] + wv * T[i + 1, j1]))
            out.append(np.where(d <= self.draught[0], 0.0, val))
        return out

    def calibrated(self, force_N: float = STEADY_REFERENCE_N, speed_kn: float = STEADY_REFERENCE_KN,
                   draught_m: float = STEADY_REFERENCE_DRAUGHT_M, rho: float = RHO) -> RelativeFlowTable:
        """A copy with C_p set so that the calm-water vertical force at ``draught_m`` and ``speed_kn`` is
        ``force_N`` (VALC106 §3.3.4: about 100 t at 15 kn at a large bow submergence). **Calibrated.**"""
        _, fz, _ = self.integrals(np.array([draught_m]), np.array([np.pi]))
        if not fz[0] > 0:
            raise VisorInputError(f"relative-flow table: no upward calm-water force at {draught_m} m")
        v = speed_kn * KNOT
        from dataclasses import replace

        return replace(self, coefficient=float(force_N / (0.5 * rho * v * v * fz[0])))

    def force(self, d, ux, w, rho: float = RHO):
        """Force (fx, fz) N and moment about +y through ``ref`` (N m) of the relative flow
        U_r = (ux, w) (m/s, the water's velocity past the visor) at water levels d."""
        ux = np.asarray(ux, dtype=float)
        w = np.asarray(w, dtype=float)
        q = self.coefficient * 0.5 * rho * (ux * ux + w * w)
        fx, fz, my = self.integrals(d, np.arctan2(w, ux))
        return q * fx, q * fz, q * my


def flow_coefficients(amp_at_point, omega, heading_rad: float) -> dict:
    """Complex amplitudes at t = 0 of the orbital velocity at the surface for the synthesis.

    ``amp_at_point``: the complex amplitudes of η at the point (as in the η channel); ``omega``:
    the wave (absolute) frequencies. Deep water, at the surface: u (along the propagation
    direction) = ω η, so u_x = ω cos μ η; w = ∂η/∂t at a fixed point = −iω η (time factor
    exp(−iω_e t) in the moving frame). Returns {"u_x": ..., "w": ...}.
    """
    a = np.asarray(amp_at_point)
    w = np.asarray(omega, dtype=float)
    return {"u_x": w * math.cos(heading_rad) * a, "w": -1j * w * a}


def _point_on_line(fx, fz, my, ref_x, ref_z, cx, cz):
    """The point of application nearest to (cx, cz) of a force (fx, fz) with moment ``my`` about +y
    through ``ref`` (hull frame, x-z plane). A pure couple (f = 0) is lost: the point is (cx, cz)."""
    resid = my - ((cz - ref_z) * fx - (cx - ref_x) * fz)
    f2 = fx * fx + fz * fz
    pos = f2 > 0
    s = np.where(pos, resid / np.where(pos, f2, 1.0), 0.0)
    return cx - s * fz, cz + s * fx


def bow_loads(eta, heave, pitch, tables, *, bow: BowTablesLike, pressure: PressureTable,
              flow: RelativeFlowTable | None, flow_velocity=None, speed_mps: float, bow_wave_m: float,
              calm_draught_m: float | None = None, x_b: float = X_B, mass: float = VISOR_MASS,
              rho: float = RHO, g: float = G, impact: str = "always", froude_krylov: str = "valc106") -> dict:
    """The bow load model (module docstring), vectorised over time; same outputs as
    :func:`visor_mj.loads.visor_loads` plus a third force group ``c`` (the relative flow).

    ``tables``: the isolated-visor tables (volume, waterplane area, centroids: eq. 11, 14 and the
    centres); ``bow``: the wetted-bow coefficients; ``pressure``: the mesh integrals of group a;
    ``flow``: the relative-flow table (None: no relative-flow force); ``flow_velocity``:
    (u_x, w) orbital velocity at the visor, m/s (None: calm water, u = w = 0).
    """
    if froude_krylov not in FROUDE_KRYLOV_MODES:
        raise VisorInputError(f"visor.froude_krylov must be one of {FROUDE_KRYLOV_MODES}, got {froude_krylov!r}")
    if calm_draught_m is None:
        calm_draught_m = float(trim_draught(x_b + LCG))
    xr, xr1, xr2 = relative_motion(eta, heave, pitch, x_b, speed_mps)
    d = visor_draught(xr, calm_draught_m, bow_wave_m)
    if not (np.all(np.isfinite(xr1)) and np.all(np.isfinite(xr2)) and np.all(np.isfinite(d))):
        raise VisorInputError("bow_loads: the kinematics (eta, heave, pitch) contain NaN or inf")
    e0 = np.asarray(eta[0], dtype=float)
    fk = 1.0 if froude_krylov == "valc106" else 0.0
    vol, awp, _, _, _, _, (bcx, bcz), (wcx, wcz) = _coeffs(tables, d, need_wc=True)
    # a: hydrostatic (+ Froude-Krylov) pressure over the wetted panels
    hfx, hfz, kfx, kfz, hmy, kmy, _, _ = pressure.xz_at(d)
    rg = rho * g
    fxa, fza, mya = rg * (hfx + fk * e0 * kfx), rg * (hfz + fk * e0 * kfz), rg * (hmy + fk * e0 * kmy)
    pxa, pza = _point_on_line(fxa, fza, mya, pressure.ref[0], pressure.ref[2], bcx, bcz)
    # b: the momentum load of the wetted bow's visor panels
    mv = momentum_vector(bow, d, xr, xr1, xr2, impact)
    fxb, fzb = mv["lin_x"] + mv["imp_x"], mv["lin_z"] + mv["imp_z"]
    hx, hz = bow.hinge
    pxb, pzb = _point_on_line(fxb, fzb, mv["lin_t"] + mv["imp_t"], hx, hz, wcx, wcz)
    # c: the relative flow
    if flow is None:
        fxc = fzc = myc = np.zeros_like(d)
    else:
        ux, w = (np.zeros_like(d), np.zeros_like(d)) if flow_velocity is None else flow_velocity
        fxc, fzc, myc = flow.force(d, np.asarray(ux, float) - speed_mps, np.asarray(w, float), rho)
    ref = flow.ref if flow is not None else pressure.ref
    pxc, pzc = _point_on_line(fxc, fzc, myc, ref[0], ref[2], wcx, wcz)
    n = d.size
    terms = {
        "f_inertia": -mass * (np.asarray(heave[2], dtype=float) + x_b * np.asarray(pitch[2], dtype=float)),
        "f_radiation": mv["lin_z"], "f_hydrostatic": rho * g * vol, "f_froude_krylov": fk * rho * g * awp * e0,
        "f_impact": mv["imp_z"], "f_steady": fzc, "f_weight": np.full(n, -mass * g),
    }
    out = {"rel_motion": xr, "rel_velocity": xr1, "rel_accel": xr2, "draught": d}
    out.update({k: terms[k] for k in TERM_KEYS})
    out["fz"] = sum(terms[k] for k in TERM_KEYS)
    out.update(fx_a=fxa, fz_a=fza, px_a=pxa, pz_a=pza, fx_b=fxb, fz_b=fzb, px_b=pxb, pz_b=pzb,
               fx_c=fxc, fz_c=fzc, px_c=pxc, pz_c=pzc)
    out["fz_hydro"] = fza + fzb + fzc
    out["fx"] = fxa + fxb + fxc
    out["f_hydrostatic_pressure_z"] = fza
    return out

