"""The vertical (and horizontal) wave load on the bow visor, VALC106 eq. (5)-(15) and §3.3.4, §5.3.

Pure, vectorised numpy; SI units inside (m, s, kg, N). Frames and signs: docs/conventions.md.

Relative motion at the visor reference point x_b (moving frame, VALC106 eq. 5-6)::

    ξr  = η − ξ3 − x_b ξ5                       (eq. 5, submergence positive)
    ξ̇r  = η̇ − ξ̇3 − x_b ξ̇5 + V ξ5               (eq. 6)
    ξ̈r  = η̈ − ξ̈3 − x_b ξ̈5 + V ξ̇5               (time derivative of eq. 6)

Instantaneous draught at the visor (water level above baseline): d = T(X_b) + ξr + h_bw(V), with
T(X) the calm-water trim line and h_bw the bow wave (Table 4.1 plus the 0.33 m trim correction of
§5). All visor coefficients are evaluated at d.

Vertical load, eq. (7), each term on its own (N, positive up)::

    F_i   = −m_v (ξ̈3 + x_b ξ̈5)                 (eq. 8)   inertia of the visor
    F_rd  = m33(d) ξ̈r + b33(d) ξ̇r              (eq. 9)   radiation + diffraction
    F_s   = ρ g ∇(d)                             (eq. 11)  hydrostatic (displacement)
    F_FK  = ρ g A_wv(d) η                        (eq. 14)  Froude-Krylov
    F_imp = ∂m33/∂z ξ̇r² + ∂b33/∂z ξr ξ̇r         (eq. 15)  non-linear impact (momentum)
    F_st  = F_st(d, V)                           (§3.3.4)  steady (stationary-flow) force
    F_W   = −m_v g
    F_Z   = F_i + F_rd + F_s + F_FK + F_imp + F_st + F_W     (eq. 7)

The steady force model (:class:`SteadyForceModel`) is a stagnation-type pressure on the visor's
instantaneous waterplane area, F_st = C · ½ρV² · A_wv(d), with one coefficient C set by VALC106
§3.3.4 "at a large bow submergence, the force is about 100 tons at 15 kn". "Large bow
submergence" is taken as the report's own description of the bow at the highest loads (§5:
"submerged to about 12 m above baseline, bow wave included"): C ½ρV² A_wv(12 m) = 100 t·g at
15 kn (:data:`STEADY_REFERENCE_DRAUGHT_M`). It is zero until the water reaches the visor
(A_wv = 0 below the visor's lower end), grows with the forward draught through A_wv(d) and with
speed through V². At 20 kn and the same water level it gives (20/15)² × 100 t = 178 t; with the
higher 20-kn bow wave (over 3 m, §3.3.4) the same fore draught puts the water ~2 m higher on the
visor and the model gives well over 200 t, as the report says. The reference draught is the one
modelling choice here; the README ("Calibration") gives what the 1e-4 level does when it moves.

Horizontal force (two models, ``horizontal=``):

* ``"report"`` (VALC106 §5.3): the water pressure acts normal to the raked stem, so the hydrodynamic
  horizontal force is as large as the vertical one, F_x = −F_z,hydro (aft when the water pushes up),
  acting with it at the centre of buoyancy of the submerged part of the visor.
* ``"pressure"``: the hydrostatic plus Froude-Krylov pressure ρg(d − z) + ρgη (eq. 10, 13) is
  integrated over the instantaneous wetted outer panels of the visor mesh (the back bulkhead is
  inside the hull and never wetted), which gives its horizontal component and its centre of pressure;
  the radiation, impact and steady terms are applied along the mean inward normal of the wetted panels
  in a band below the waterline, at the waterplane centroid, with their vertical component equal to
  eq. (9) + (15) + F_st. The integrals are tabulated against d once (:class:`PressureTable`).
* ``"vertical"``: eq. (7) alone, no horizontal force; the vertical force acts at the centre of
  buoyancy (the report's own load model, for comparison and what-if studies).

The MuJoCo model (:mod:`visor_mj.sim`) applies only the *hydrodynamic* part (F_rd, F_s, F_FK, F_imp,
F_st and F_x) as an external wrench; the visor's inertia and weight come from its rigid body.
"""
from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np

from .constants import KNOT, LPP, RHO_BALTIC, X_VISOR, G  # noqa: F401
from .errors import VisorInputError, require_finite
from .fileio import atomic_write_text
from .paths import ESTONIA_DIR

#: Water density used by VALC106 (1.01 t/m³), kg/m³.
RHO = RHO_BALTIC
#: Visor mass (VALC106 eq. 7), kg.
VISOR_MASS = 60000.0
#: MV Estonia (VALC106 Table 2.4): Lpp (visor_mj.constants), draughts at AP and FP, LCG from AP (m).
T_AFT = 5.75
T_FWD = 5.25
LCG = 63.7
#: The visor reference station, 3.44 m forward of the FP (VALC106 §3.3), m from AP (hull frame).
X_B_HULL = X_VISOR
#: ... and in the moving frame (x from the CG's station), m.
X_B = X_B_HULL - LCG
#: VALC106 §5: "0.33 m must be added to the nominal bow wave heights ... due to the actual stern trim".
TRIM_CORRECTION_M = 0.33
#: VALC106 §3.3.4 calibration statement of the steady force: about 100 t at large submergence, 15 kn.
STEADY_REFERENCE_N = 100.0e3 * G
STEADY_REFERENCE_KN = 15.0
#: Water level at the visor (m above baseline) of VALC106's "large bow submergence" (§3.3.4):
#: the bow at the highest loads, "submerged to about 12 m above baseline, bow wave included" (§5).
STEADY_REFERENCE_DRAUGHT_M = 12.0

BOW_WAVE_CSV = ESTONIA_DIR / "bow_wave.csv"
STEADY_CSV = ESTONIA_DIR / "steady_force.csv"
STEADY_JSON = ESTONIA_DIR / "steady_force.json"

HORIZONTAL_MODELS = ("report", "pressure", "vertical")

__all__ = [
    "RHO", "G", "KNOT", "VISOR_MASS", "LPP", "T_AFT", "T_FWD", "LCG", "X_B", "X_B_HULL",
    "TRIM_CORRECTION_M", "HORIZONTAL_MODELS",
    "VisorTablesLike", "trim_draught", "relative_motion", "visor_draught",
    "BowWaveTable", "load_bow_wave", "SteadyForceModel", "SteadyForceTable", "load_steady_force",
    "FastTables", "PressureTable", "vertical_terms", "visor_loads", "TERM_KEYS",
]


class VisorTablesLike(Protocol):
    """What the load model needs from :class:`visor_mj.visor.VisorTables` (functions of d, m)."""

    z_low: float
    z_top: float

    def volume(self, d): ...
    def waterplane_area(self, d): ...
    def m33(self, d): ...
    def dm33_dd(self, d): ...
    def b33(self, d): ...
    def db33_dd(self, d): ...
    def buoyancy_centroid(self, d): ...
    def waterplane_centroid(self, d): ...


# --------------------------------------------------------------------------------------------
# Kinematics (eq. 5-6)
# --------------------------------------------------------------------------------------------
def trim_draught(x_from_ap, t_aft: float = T_AFT, t_fwd: float = T_FWD, lpp: float = LPP):
    """Calm-water draught T(X) = T_a + (T_f − T_a) X / Lpp on the trim line, m (docs/conventions.md)."""
    x = np.asarray(x_from_ap, dtype=float)
    return t_aft + (t_fwd - t_aft) * x / lpp


def _triple(v, name):
    if isinstance(v, (tuple, list)) and len(v) == 3:
        return tuple(np.asarray(a, dtype=float) for a in v)
    raise VisorInputError(f"{name} must be a (value, d/dt, d2/dt2) triple of arrays")


def relative_motion(eta, heave, pitch, x_b: float = X_B, speed_mps: float = 0.0):
    """Vertical relative motion, velocity and acceleration at the visor (VALC106 eq. 5, 6, d/dt of 6).

    Parameters
    ----------
    eta : (η, η̇, η̈) wave elevation at the visor in the moving frame, m, m/s, m/s².
    heave : (ξ3, ξ̇3, ξ̈3), m (positive up).  pitch : (ξ5, ξ̇5, ξ̈5), rad (positive bow up).
    x_b : moving-frame station of the visor, m.  speed_mps : forward speed V, m/s.

    Returns
    -------
    (ξr, ξ̇r, ξ̈r): m, m/s, m/s² (submergence positive).
    """
    e, e1, e2 = _triple(eta, "eta")
    h, h1, h2 = _triple(heave, "heave")
    p, p1, p2 = _triple(pitch, "pitch")
    xr = e - h - x_b * p
    xr1 = e1 - h1 - x_b * p1 + speed_mps * p
    xr2 = e2 - h2 - x_b * p2 + speed_mps * p1
    return xr, xr1, xr2


def visor_draught(rel_motion, calm_draught_m: float, bow_wave_m: float):
    """Instantaneous draught at the visor, d = T(X_b) + ξr + h_bw, m above baseline (VALC106 §3.3.4)."""
    return calm_draught_m + np.asarray(rel_motion, dtype=float) + bow_wave_m


# --------------------------------------------------------------------------------------------
# Bow wave (Table 4.1, §3.3.4, §5)
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class BowWaveTable:
    """Nominal bow-wave height against speed (VALC106 Table 4.1), plus the §5 trim correction.

    ``height(speed_kn)`` interpolates linearly inside the table and scales as V² (Froude scaling of
    a wave height) outside it, from the nearest tabulated speed. The trim correction is added by
    :meth:`total`.
    """

    speed_kn: np.ndarray
    height_m: np.ndarray
    trim_correction_m: float = TRIM_CORRECTION_M
    source: str = "VALC106 Table 4.1"

    def __post_init__(self):
        s = np.asarray(self.speed_kn, dtype=float)
        h = np.asarray(self.height_m, dtype=float)
        if s.ndim != 1 or s.size < 1 or s.shape != h.shape:
            raise VisorInputError("bow-wave table needs matching 1-D speed_kn and bow_wave_m columns")
        if not (np.all(np.isfinite(s)) and np.all(np.isfinite(h))) or np.any(s <= 0) or np.any(h < 0):
            raise VisorInputError("bow-wave table: speeds must be > 0 and heights >= 0")
        order = np.argsort(s)
        object.__setattr__(self, "speed_kn", s[order])
        object.__setattr__(self, "height_m", h[order])

    def height(self, speed_kn):
        """Nominal bow-wave height h_bw(V), m (Table 4.1 values at 10, 12, 15 kn)."""
        v = np.asarray(speed_kn, dtype=float)
        s, h = self.speed_kn, self.height_m
        out = np.interp(v, s, h)
        lo = v < s[0]
        hi = v > s[-1]
        out = np.where(lo, h[0] * (v / s[0]) ** 2, out)
        out = np.where(hi, h[-1] * (v / s[-1]) ** 2, out)
        return out if out.ndim else float(out)

    def total(self, speed_kn):
        """Bow wave plus the trim correction, m (what is added to the relative motion)."""
        return self.height(speed_kn) + self.trim_correction_m


def load_bow_wave(path=None) -> BowWaveTable:
    """Read the bow-wave speed table (CSV columns ``speed_kn,bow_wave_m``); default the shipped one."""
    p = Path(path) if path is not None else BOW_WAVE_CSV
    if not p.exists():
        if path is None:  # shipped table missing: the Table 4.1 values themselves
            return BowWaveTable(np.array([10.0, 12.0, 15.0]), np.array([0.4, 0.65, 1.0]))
        raise VisorInputError(f"bow_wave table not found: {p}")
    rows = [r for r in csv.DictReader(line for line in p.open() if not line.startswith("#"))]
    try:
        s = np.array([float(r["speed_kn"]) for r in rows])
        h = np.array([float(r["bow_wave_m"]) for r in rows])
    except (KeyError, ValueError) as exc:
        raise VisorInputError(f"bow_wave table {p}: needs numeric columns speed_kn,bow_wave_m ({exc})") from None
    return BowWaveTable(s, h, source=str(p))


# --------------------------------------------------------------------------------------------
# Steady-flow force (§3.3.4)
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SteadyForceModel:
    """Stagnation-pressure model of the steady vertical force, F_st = C · ½ρV² · A_wv(d) (VALC106 §3.3.4).

    Physics: in the stationary flow past the bow the water is brought towards rest on the visor's
    flared, raked surfaces, so the mean pressure on the wetted part scales with the stagnation
    pressure ½ρV²; its vertical resultant is that pressure times the area the visor presents from
    below, which is its waterplane area at the water level d. One dimensionless coefficient C holds
    the mean pressure coefficient times the direction factor. It is set so that F_st = 100 t · g at
    15 kn at a large bow submergence, taken as the water level of the report's highest-load events
    (d = 12 m, VALC106 §5), the only quantitative statement of the report; everything else (zero
    until the water reaches the visor, growth with draught and V²) follows from the model.

    Attributes: ``coefficient`` C (-), ``rho`` kg/m³, ``scale`` a user multiplier (default 1) for
    sensitivity studies.
    """

    coefficient: float
    rho: float = RHO
    scale: float = 1.0
    source: str = "stagnation model, C from VALC106 §3.3.4 (100 t at 15 kn, large submergence)"

    @classmethod
    def calibrated(cls, tables: VisorTablesLike, force_N: float = STEADY_REFERENCE_N,
                   speed_kn: float = STEADY_REFERENCE_KN, rho: float = RHO, scale: float = 1.0,
                   draught_m: float | None = STEADY_REFERENCE_DRAUGHT_M):
        """C such that C ½ρV² A_wv(draught_m) = force_N at speed_kn (VALC106 §3.3.4).

        ``draught_m`` is the water level of "a large bow submergence" (default 12 m, see
        :data:`STEADY_REFERENCE_DRAUGHT_M`); None takes the top of the visor (full submergence).
        """
        d_ref = float(tables.z_top) if draught_m is None else require_finite("draught_m", draught_m)
        a_top = float(np.asarray(tables.waterplane_area(np.array([d_ref])))[0])
        if not a_top > 0:
            raise VisorInputError(f"visor waterplane area at the reference draught {d_ref} m must be > 0")
        v = speed_kn * KNOT
        return cls(coefficient=force_N / (0.5 * rho * v * v * a_top), rho=rho, scale=scale)

    def force(self, draught, speed_mps, waterplane_area):
        """F_st in N for draught d (m) and speed V (m/s), given A_wv(d) (m²) already evaluated."""
        v = float(speed_mps)
        return self.scale * self.coefficient * 0.5 * self.rho * v * v * np.asarray(waterplane_area)

    def table(self, tables: VisorTablesLike, draughts, speeds_kn):
        """Tabulate F_st (N), shape (len(draughts), len(speeds_kn))."""
        d = np.asarray(draughts, dtype=float)
        a = np.asarray(tables.waterplane_area(d), dtype=float)
        return np.stack([self.force(d, s * KNOT, a) for s in np.asarray(speeds_kn, float)], axis=1)


@dataclass(frozen=True)
class SteadyForceTable:
    """User-supplied steady force F_st(d, V) as a table (CSV ``draught_m`` then one ``f_st_kN@<V>kn``
    column per speed). Bilinear in d and V inside; 0 below the first draught; clamped above the last
    draught and outside the speed range. Overrides :class:`SteadyForceModel`."""

    draught_m: np.ndarray
    speed_kn: np.ndarray
    force_N: np.ndarray  # (n_d, n_v)
    source: str = "table"
    scale: float = 1.0

    def force(self, draught, speed_mps, waterplane_area=None):
        d = np.asarray(draught, dtype=float)
        vk = float(speed_mps) / KNOT
        cols = [np.interp(d, self.draught_m, self.force_N[:, j], left=0.0) for j in range(self.speed_kn.size)]
        cols = np.stack(cols, axis=-1)
        if self.speed_kn.size == 1:
            return self.scale * cols[..., 0]
        j = int(np.clip(np.searchsorted(self.speed_kn, vk) - 1, 0, self.speed_kn.size - 2))
        w = float(np.clip((vk - self.speed_kn[j]) / (self.speed_kn[j + 1] - self.speed_kn[j]), 0.0, 1.0))
        return self.scale * ((1 - w) * cols[..., j] + w * cols[..., j + 1])


def load_steady_force(path):
    """Read a :class:`SteadyForceTable` CSV (``draught_m,f_st_kN@10kn,f_st_kN@15kn,...``)."""
    p = Path(path)
    if not p.exists():
        raise VisorInputError(f"steady_force table not found: {p}")
    lines = [line for line in p.open() if not line.startswith("#")]
    rows = list(csv.reader(lines))
    head = rows[0]
    try:
        speeds = np.array([float(h.split("@")[1].replace("kn", "")) for h in head[1:]])
        data = np.array([[float(x) for x in r] for r in rows[1:] if r])
    except (IndexError, ValueError) as exc:
        raise VisorInputError(f"steady_force table {p}: bad header/values ({exc})") from None
    if head[0] != "draught_m" or data.ndim != 2 or data.shape[1] != speeds.size + 1:
        raise VisorInputError(f"steady_force table {p}: first column must be draught_m")
    return SteadyForceTable(draught_m=data[:, 0], speed_kn=speeds, force_N=data[:, 1:] * 1e3, source=str(p))


# --------------------------------------------------------------------------------------------
# Fast lookup of the visor tables
# --------------------------------------------------------------------------------------------
_FAST_COLS = ("volume", "waterplane_area", "m33", "dm33_dd", "b33", "db33_dd")


class FastTables:
    """The visor tables resampled on a fine uniform draught grid for fast vectorised lookup.

    Linear interpolation between samples ``step`` m apart (default 2 mm): with smooth (cubic) table
    functions the error is ≤ step²/8 · max|f''| (about 1e-6 relative here). Same methods as
    :class:`visor_mj.visor.VisorTables`; below ``z_low`` every value is 0, above ``z_top`` clamped.
    """

    def __init__(self, tables: VisorTablesLike, step: float = 0.002):
        self.source = tables
        self.z_low = float(tables.z_low)
        self.z_top = float(tables.z_top)
        n = int(np.ceil((self.z_top - self.z_low) / step)) + 1
        self.grid = np.linspace(self.z_low, self.z_top, n)
        self.step = (self.z_top - self.z_low) / (n - 1)
        cols = [np.asarray(getattr(tables, c)(self.grid), dtype=float) for c in _FAST_COLS]
        bc = np.asarray(tables.buoyancy_centroid(self.grid), dtype=float)
        wc = np.asarray(tables.waterplane_centroid(self.grid), dtype=float)
        # at z_low the centroids may be undefined (nothing wetted): take the first finite value
        for arr in (bc, wc):
            bad = ~np.all(np.isfinite(arr), axis=1)
            if bad.all():
                arr[:] = 0.0
            elif bad.any():
                good = np.flatnonzero(~bad)
                arr[bad] = arr[good[np.argmin(np.abs(good[:, None] - np.flatnonzero(bad)[None, :]), axis=0)]]
        self.table = np.column_stack(cols + [bc, wc])  # (n, 6 + 3 + 3)
        # one extra "dry" row: coefficients 0, centroids at the lower end
        above = self.table[n - 1].copy()
        above[[3, 5]] = 0.0  # above the top: coefficients clamped, their derivatives 0
        self.table = np.vstack([self.table, np.concatenate([np.zeros(6), self.table[0, 6:]]), above])
        self._dry = n
        self._above = n + 1
        diff = np.zeros_like(self.table)
        diff[: n - 1] = self.table[1:n] - self.table[: n - 1]
        self._val = [np.ascontiguousarray(self.table[:, k]) for k in range(12)]
        self._dif = [np.ascontiguousarray(diff[:, k]) for k in range(12)]

    def _index(self, d):
        u = (np.asarray(d, dtype=float) - self.z_low) * (1.0 / self.step)
        dry = u < 0.0
        top = u >= self.grid.size - 1.0
        u = np.clip(u, 0.0, self.grid.size - 1.0)
        i = u.astype(np.int64)
        w = u - i
        i[dry] = self._dry
        i[top] = self._above
        w[dry | top] = 0.0
        return i, w

    def columns(self, d, cols=range(12)):
        """Selected columns (list of arrays) at draughts d; column k as in :meth:`lookup`."""
        i, w = self._index(np.atleast_1d(d))
        return [np.take(self._val[k], i) + w * np.take(self._dif[k], i) for k in cols]

    def lookup(self, d):
        """All columns at draughts d: (len(d), 12) = volume, A_wv, m33, dm33, b33, db33, bc(3), wc(3)."""
        return np.column_stack(self.columns(d))

    def _col(self, k, d):
        d = np.atleast_1d(np.asarray(d, dtype=float))
        return self.lookup(d)[:, k]

    def volume(self, d): return self._col(0, d)
    def waterplane_area(self, d): return self._col(1, d)
    def m33(self, d): return self._col(2, d)
    def dm33_dd(self, d): return self._col(3, d)
    def b33(self, d): return self._col(4, d)
    def db33_dd(self, d): return self._col(5, d)
    def buoyancy_centroid(self, d): return self.lookup(np.atleast_1d(d))[:, 6:9]
    def waterplane_centroid(self, d): return self.lookup(np.atleast_1d(d))[:, 9:12]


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
        differences on the uniform draught grid, with (d0, 1/step, n). Built once."""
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
                                         float(d[0]), (d.size - 1) / float(d[-1] - d[0]), d.size)
        return lk

    def _interp(self, d, cols):
        """Columns ``cols`` (indices into the 15) at draughts d: linear on the uniform grid, clamped
        at the top; the forces and moments (columns < 12) are 0 at and below the grid's first draught."""
        vals, difs, d0, inv, n = self._lookup()
        u = np.clip((d - d0) * inv, 0.0, n - 1.0)
        i = np.minimum(u.astype(np.int64), n - 2)
        w = u - i
        out = [np.take(vals[k], i) + w * np.take(difs[k], i) for k in cols]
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


# --------------------------------------------------------------------------------------------
# The load model
# --------------------------------------------------------------------------------------------
#: Keys of the eq. (7) terms returned by :func:`vertical_terms`.
TERM_KEYS = ("f_inertia", "f_radiation", "f_hydrostatic", "f_froude_krylov", "f_impact", "f_steady", "f_weight")


def _coeffs(tables, d, need_wc=True):
    """(vol, A_wv, m33, dm33, b33, db33, (bcx, bcz), (wcx, wcz)) at draughts d."""
    if isinstance(tables, FastTables):
        cols = (0, 1, 2, 3, 4, 5, 6, 8, 9, 11) if need_wc else (0, 1, 2, 3, 4, 5, 6, 8)
        c = tables.columns(d, cols)
        wc = (c[8], c[9]) if need_wc else (c[6], c[7])
        return c[0], c[1], c[2], c[3], c[4], c[5], (c[6], c[7]), wc
    f = lambda name: np.asarray(getattr(tables, name)(d), dtype=float)  # noqa: E731
    bc = np.asarray(tables.buoyancy_centroid(d), dtype=float).reshape(-1, 3)
    wc = np.asarray(tables.waterplane_centroid(d), dtype=float).reshape(-1, 3)
    return (f("volume"), f("waterplane_area"), f("m33"), f("dm33_dd"), f("b33"), f("db33_dd"),
            (bc[:, 0], bc[:, 2]), (wc[:, 0], wc[:, 2]))


def vertical_terms(xr, xr_t, xr_tt, eta, heave_tt, pitch_tt, draught, tables, *, speed_mps: float,
                   x_b: float = X_B, mass: float = VISOR_MASS, rho: float = RHO, g: float = G,
                   steady=None, coeffs=None) -> dict:
    """Each term of VALC106 eq. (7), N (positive up), for arrays of the kinematics.

    Parameters: relative motion ξr, ξ̇r, ξ̈r (m, m/s, m/s²); η at the visor (m); ξ̈3 (m/s²); ξ̈5
    (rad/s²); draught d (m above baseline); ``tables`` (VisorTables-like); ``steady`` a
    :class:`SteadyForceModel`/:class:`SteadyForceTable` or None (no steady force).
    """
    d = np.atleast_1d(np.asarray(draught, dtype=float))
    vol, awp, m33, dm33, b33, db33, _, _ = coeffs if coeffs is not None else _coeffs(tables, d)
    out = {
        "f_inertia": -mass * (np.asarray(heave_tt) + x_b * np.asarray(pitch_tt)),   # eq. 8
        "f_radiation": m33 * xr_tt + b33 * xr_t,                                     # eq. 9
        "f_hydrostatic": rho * g * vol,                                              # eq. 11
        "f_froude_krylov": rho * g * awp * np.asarray(eta),                          # eq. 14
        "f_impact": dm33 * xr_t * xr_t + db33 * xr * xr_t,                           # eq. 15
        "f_steady": (np.zeros_like(d) if steady is None else
                     np.asarray(steady.force(d, speed_mps, awp), dtype=float)),       # §3.3.4
        "f_weight": np.full(d.shape, -mass * g),
    }
    return out


def visor_loads(eta, heave, pitch, tables, *, speed_mps: float, bow_wave_m: float,
                calm_draught_m: float | None = None, x_b: float = X_B, mass: float = VISOR_MASS,
                rho: float = RHO, g: float = G, steady=None, horizontal: str = "report",
                pressure: PressureTable | None = None, impact: str = "always",
                froude_krylov: str = "valc106") -> dict:
    """The visor load model of VALC106 eq. (5)-(15), §3.3.4 and §5.3, vectorised over time.

    Parameters
    ----------
    eta, heave, pitch : (value, d/dt, d²/dt²) triples: η at the visor (m), ξ3 (m), ξ5 (rad, bow up).
    tables : visor tables (:class:`visor_mj.visor.VisorTables` or :class:`FastTables`).
    speed_mps : V, m/s.  bow_wave_m : bow wave incl. trim correction, m.
    calm_draught_m : T(X_b), m (default: the Estonia trim line at X_b).
    steady : steady-force model (None: no steady force).  horizontal : "report" | "pressure".
    pressure : :class:`PressureTable` (required for ``horizontal="pressure"``).
    impact : "always" (VALC106 eq. 15) | "entry": the impact term only while the water rises on
        the visor (ξ̇r > 0; see :mod:`visor_mj.bowload`).
    froude_krylov : "valc106" (eq. 14 on top of the hydrostatic pressure to the wave surface) |
        "consistent": no separate Froude-Krylov term, so that the pressure ρg(d − z) is zero at
        the free surface (the incident wave counted once; see :mod:`visor_mj.bowload`).

    Returns
    -------
    dict of arrays (SI): ``rel_motion``, ``rel_velocity``, ``rel_accel``, ``draught``, the seven
    terms of :data:`TERM_KEYS`, ``fz`` (eq. 7 total incl. −m_v g), ``fz_hydro`` (the hydrodynamic
    part F_rd + F_s + F_FK + F_imp + F_st, which acts on the visor as an external force), ``fx``
    (hydrodynamic horizontal force), and the application of the hydrodynamic force as two groups,
    each a force (x, z) at a hull-frame point: ``fx_a, fz_a, px_a, pz_a`` (hydrostatic + FK) and
    ``fx_b, fz_b, px_b, pz_b`` (radiation + impact + steady).
    """
    if horizontal not in HORIZONTAL_MODELS:
        raise VisorInputError(f"horizontal_model must be one of {HORIZONTAL_MODELS}, got {horizontal!r}")
    if calm_draught_m is None:
        calm_draught_m = float(trim_draught(x_b + LCG))
    if horizontal == "pressure" and pressure is None:
        raise VisorInputError("horizontal_model 'pressure' needs the visor mesh (PressureTable)")
    xr, xr1, xr2 = relative_motion(eta, heave, pitch, x_b, speed_mps)
    d = visor_draught(xr, calm_draught_m, bow_wave_m)
    if not (np.all(np.isfinite(xr1)) and np.all(np.isfinite(xr2)) and np.all(np.isfinite(d))):
        raise VisorInputError("visor_loads: the kinematics (eta, heave, pitch) contain NaN or inf")
    e0 = np.asarray(eta[0], dtype=float)
    n = d.size
    need_wc = horizontal == "pressure"
    wet = np.flatnonzero(d > tables.z_low) if isinstance(tables, FastTables) else None
    if wet is not None and wet.size < 0.7 * n:
        # Only the wet samples carry hydrodynamic terms: evaluate everything there and scatter the
        # results (exactly the same numbers: below z_low every coefficient, area and pressure
        # integral is 0, so the dry samples get 0 forces at the dry centroids).
        xw, xw1, xw2, dw, ew = xr[wet], xr1[wet], xr2[wet], d[wet], e0[wet]
        dry = tables.table[tables._dry]
        fill = {"px_a": dry[6], "pz_a": dry[8], "px_b": dry[9 if need_wc else 6], "pz_b": dry[11 if need_wc else 8]}
    else:
        xw, xw1, xw2, dw, ew = xr, xr1, xr2, d, e0
        wet = None
    cw = _coeffs(tables, dw, need_wc=need_wc)
    tw = vertical_terms(xw, xw1, xw2, ew, 0.0, 0.0, dw, tables, speed_mps=speed_mps, x_b=x_b, mass=mass,
                        rho=rho, g=g, steady=steady, coeffs=cw)
    if impact == "entry":
        tw["f_impact"] = tw["f_impact"] * (xw1 > 0.0)
    elif impact != "always":
        raise VisorInputError(f"impact must be 'always' or 'entry', got {impact!r}")
    if froude_krylov == "consistent":
        tw["f_froude_krylov"] = np.zeros_like(tw["f_froude_krylov"])
        ew = np.zeros_like(ew)            # no ρgη in the pressure integral either
    elif froude_krylov != "valc106":
        raise VisorInputError(f"froude_krylov must be 'valc106' or 'consistent', got {froude_krylov!r}")
    fa = tw["f_hydrostatic"] + tw["f_froude_krylov"]
    fb = tw["f_radiation"] + tw["f_impact"] + tw["f_steady"]
    (bcx, bcz), (wcx, wcz) = cw[6], cw[7]
    if horizontal == "vertical":
        # eq. (7) alone: no horizontal force, the vertical force at the centre of buoyancy
        z0 = np.zeros_like(fa)
        grp = dict(fz_a=fa, fx_a=z0, px_a=bcx, pz_a=bcz, fz_b=fb, fx_b=z0, px_b=bcx, pz_b=bcz)
    elif horizontal == "report":
        # VALC106 §5.3: F_x ≈ F_z, normal to the stem, at the centre of buoyancy
        grp = dict(fz_a=fa, fx_a=-fa, px_a=bcx, pz_a=bcz, fz_b=fb, fx_b=-fb, px_b=bcx, pz_b=bcz)
    else:
        hfx, hfz, kfx, kfz, hmy, kmy, nx, nz = pressure.xz_at(dw)
        rg = rho * g
        fx = rg * (hfx + ew * kfx)
        fz = rg * (hfz + ew * kfz)
        my = rg * (hmy + ew * kmy)
        # centre of pressure: point on the line of action nearest to the buoyancy centroid (x-z plane)
        ref = pressure.ref
        resid = my - ((bcz - ref[2]) * fx - (bcx - ref[0]) * fz)
        f2 = fx * fx + fz * fz
        pos = f2 > 0
        sc = np.where(pos, resid / np.where(pos, f2, 1.0), 0.0)
        nz = np.where(np.abs(nz) > 1e-3, nz, 1e-3)
        grp = dict(fz_a=fz, fx_a=fx, px_a=bcx - sc * fz, pz_a=bcz + sc * fx,
                   fz_b=fb, fx_b=fb * nx / nz, px_b=wcx, pz_b=wcz)
    if wet is not None:
        def scatter(a, value=0.0):
            full = np.full(n, value)
            full[wet] = a
            return full
        terms = {k: scatter(tw[k]) for k in ("f_radiation", "f_hydrostatic", "f_froude_krylov", "f_impact", "f_steady")}
        grp = {k: scatter(v, fill.get(k, 0.0)) for k, v in grp.items()}
        if horizontal != "pressure":
            for k in ("px_b", "pz_b"):   # same point as group a: keep the identity (one point of application)
                grp[k] = grp[k.replace("_b", "_a")]
    else:
        terms = {k: tw[k] for k in ("f_radiation", "f_hydrostatic", "f_froude_krylov", "f_impact", "f_steady")}
    terms["f_inertia"] = -mass * (np.asarray(heave[2], dtype=float) + x_b * np.asarray(pitch[2], dtype=float))  # eq. 8
    terms["f_weight"] = np.full(n, -mass * g)
    terms = {k: terms[k] for k in TERM_KEYS}
    out = {"rel_motion": xr, "rel_velocity": xr1, "rel_accel": xr2, "draught": d}
    out.update(terms)
    out["fz"] = sum(terms[k] for k in TERM_KEYS)
    out.update(grp)
    out["fz_hydro"] = grp["fz_a"] + grp["fz_b"]
    if horizontal == "pressure":
        out["f_hydrostatic_pressure_z"] = grp["fz_a"]
    out["fx"] = out["fx_a"] + out["fx_b"]
    return out


def write_tables(out_dir=None, tables=None, speeds_kn=(10.0, 12.0, 15.0, 20.0)):
    """Write ``bow_wave.csv``, ``steady_force.csv`` and ``steady_force.json`` (provenance) to models/estonia.

    Regenerate with ``python -c "from visor_mj.loads import write_tables; write_tables()"``.
    """
    from .provenance import versions

    out = Path(out_dir) if out_dir is not None else ESTONIA_DIR
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out / "bow_wave.csv",
                      "# VALC106 Table 4.1 nominal bow-wave heights; "
                      "the 0.33 m trim correction (§5) is added separately\n"
                      "speed_kn,bow_wave_m\n10,0.40\n12,0.65\n15,1.00\n")
    if tables is None:
        from .visor import load_tables
        tables = load_tables()
    model = SteadyForceModel.calibrated(tables)
    ds = np.round(np.arange(np.floor(tables.z_low * 4) / 4, tables.z_top + 0.26, 0.25), 3)
    F = model.table(tables, ds, speeds_kn)
    lines = ["# F_st(d, V) = C 0.5 rho V^2 A_wv(d), kN; d = water level at the visor (m above baseline)",
             ",".join(["draught_m"] + [f"f_st_kN@{s:g}kn" for s in speeds_kn])]
    for i, d in enumerate(ds):
        lines.append(",".join([f"{d:.3f}"] + [f"{F[i, j] / 1e3:.3f}" for j in range(len(speeds_kn))]))
    atomic_write_text(out / "steady_force.csv", "\n".join(lines) + "\n")
    prov = {
        "what": "bow-wave speed table and steady vertical force F_st(d, V) of the MV Estonia visor",
        "model": ("F_st = C * 0.5 * rho * V^2 * A_wv(d), C from VALC106 §3.3.4: 100 t at 15 kn at a large "
                  f"bow submergence, d = {STEADY_REFERENCE_DRAUGHT_M} m (the water level of the highest loads, §5)"),
        "coefficient_C": model.coefficient,
        "rho_kg_m3": model.rho,
        "reference_draught_m": STEADY_REFERENCE_DRAUGHT_M,
        "waterplane_area_reference_m2": float(
            np.asarray(tables.waterplane_area(np.array([STEADY_REFERENCE_DRAUGHT_M])))[0]),
        "waterplane_area_top_m2": float(np.asarray(tables.waterplane_area(np.array([tables.z_top])))[0]),
        "f_st_20kn_top_kN": float(F[-1, -1] / 1e3) if speeds_kn[-1] == 20.0 else None,
        "bow_wave": {"source": "VALC106 Table 4.1", "speed_kn": [10, 12, 15], "bow_wave_m": [0.4, 0.65, 1.0],
                     "trim_correction_m": TRIM_CORRECTION_M},
        "inputs": ["models/estonia/visor_hydro.csv (visor_mj.visor.load_tables)"],
        "versions": versions(),
        "command": 'python -c "from visor_mj.loads import write_tables; write_tables()"',
    }
    atomic_write_text(out / "steady_force.json", json.dumps(prov, indent=2) + "\n")
    return model
