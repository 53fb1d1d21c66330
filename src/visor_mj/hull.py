"""Hull offsets, loading condition and hydrostatics (VALC106 §2.3, Table 2.4).

Hull frame (docs/conventions.md): x forward from the AP, y to port, z up from the baseline.
Moving frame: origin on the calm waterplane at the CG's station; the restoring coefficients are
about that station, for heave xi3 (up) and pitch xi5 (bow up), vertical displacement xi3 + x xi5.

Offsets file (TOML)::

    [ship]
    name = "Wigley III"
    lpp = 3.0                 # m; x = 0 at AP, x = lpp at FP
    [loading]
    draught_aft = 0.1875      # m above baseline at AP
    draught_fwd = 0.1875      # m above baseline at FP
    kg = 0.170                # m above baseline
    kyy = 0.75                # pitch radius of gyration, m
    rho = 1000.0              # kg/m3
    # lcg = 1.5               # optional, m from AP (default: the hydrostatic LCB)
    # displacement_m3 = 0.078 # optional check: warns when the offsets give > 1 % different
    [offsets]
    x = [...]                 # stations, m from AP, increasing (may extend beyond AP/FP)
    z = [...]                 # waterlines, m above baseline, increasing
    half_breadth = [[...]]    # len(x) rows x len(z) columns, m, >= 0

Half-breadths are interpolated linearly between waterlines; a zero half-breadth below the first
positive one means "no hull" (the keel rises there). Integrals along x use the trapezoid rule
over the stations.
"""
from __future__ import annotations

import math
import tomllib
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .constants import G  # noqa: F401
from .errors import VisorInputError

#: How far (fraction of Lpp) the perpendiculars may lie outside the stations, and (4 times it)
#: how much longer than Lpp the stations may be.
LPP_MARGIN = 0.1

__all__ = ["Hull", "Hydrostatics", "load_offsets", "hull_from_dict", "hydrostatics", "section_properties",
           "write_offsets"]


@dataclass
class Hull:
    """A hull from offsets plus its loading condition. Lengths m, hull frame.

    Attributes
    ----------
    name : str
    lpp : float
        Length between perpendiculars (FP at x = lpp), m.
    x : ndarray (nx,)
        Stations, m from AP.
    z : ndarray (nz,)
        Waterlines, m above baseline.
    half_breadth : ndarray (nx, nz)
        Half-breadths, m.
    draught_aft, draught_fwd : float
        Draughts at AP and FP, m above baseline (the trim line).
    kg : float
        Centre of gravity above baseline, m.
    kyy : float
        Pitch radius of gyration, m.
    rho : float
        Water density, kg/m^3.
    lcg : float or None
        Longitudinal CG, m from AP; None = the hydrostatic LCB (equilibrium).
    """

    name: str
    lpp: float
    x: np.ndarray
    z: np.ndarray
    half_breadth: np.ndarray
    draught_aft: float
    draught_fwd: float
    kg: float
    kyy: float
    rho: float = 1025.0
    lcg: float | None = None

    def draught_at(self, x_from_ap):
        """Local calm-water draught T(x) = T_a + (T_f - T_a) x / Lpp, m above baseline."""
        x = np.asarray(x_from_ap, dtype=float)
        return self.draught_aft + (self.draught_fwd - self.draught_aft) * x / self.lpp

    @property
    def lcg_m(self) -> float:
        """The LCG used (m from AP): ``lcg`` or the hydrostatic LCB."""
        if self.lcg is not None:
            return float(self.lcg)
        return hydrostatics(self).lcb_m

    @property
    def mass_kg(self) -> float:
        """Ship mass = rho * displaced volume, kg (free floating)."""
        return hydrostatics(self).displacement_kg

    @property
    def trim_angle_rad(self) -> float:
        """Trim angle (rad), positive bow down (T_f > T_a)."""
        return math.atan2(self.draught_fwd - self.draught_aft, self.lpp)


@dataclass
class Hydrostatics:
    """Hydrostatics at the hull's trimmed waterline. SI; positions m from AP / above baseline.

    c33 (N/m), c35 (N = N m/m), c55 (N m/rad) are about the CG's station for heave (up) and pitch
    (bow up): c35 = rho g int x' 2b dx', c55 = rho g (int x'^2 2b dx' + V (KB - KG)), x' = x - LCG.
    """

    volume_m3: float
    displacement_kg: float
    lcb_m: float
    awp_m2: float
    lcf_m: float
    kb_m: float
    bml_m: float
    gml_m: float
    c33: float
    c35: float
    c55: float
    lcg_m: float
    wetted_length_m: float
    x_aft_m: float
    x_fwd_m: float


# --------------------------------------------------------------------------------------------
def _num(where: str, v) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise VisorInputError(f"{where} must be a number, got {v!r}")
    v = float(v)
    if not math.isfinite(v):
        raise VisorInputError(f"{where} must be finite, got {v!r}")
    return v


def _vector(where: str, v) -> np.ndarray:
    if not isinstance(v, list) or len(v) < 2:
        raise VisorInputError(f"{where} must be a list of at least 2 numbers")
    a = np.array([_num(f"{where}[{i}]", e) for i, e in enumerate(v)])
    if np.any(np.diff(a) <= 0):
        i = int(np.argmax(np.diff(a) <= 0))
        raise VisorInputError(f"{where} must be strictly increasing ({where}[{i}] = {a[i]:g}, "
                              f"{where}[{i + 1}] = {a[i + 1]:g})")
    return a


def hull_from_dict(data: dict, source: str = "offsets") -> Hull:
    """Build and validate a :class:`Hull` from the parsed TOML ``data`` (see module docstring)."""
    def get(section, key, default=KeyError):
        sec = data.get(section)
        if not isinstance(sec, dict):
            raise VisorInputError(f"{source}: missing table [{section}]")
        if key not in sec:
            if default is KeyError:
                raise VisorInputError(f"{source}: missing key '{section}.{key}'")
            return default
        return sec[key]

    name = str(get("ship", "name", "hull"))
    lpp = _num("ship.lpp", get("ship", "lpp"))
    if lpp <= 0:
        raise VisorInputError(f"ship.lpp must be > 0, got {lpp:g}")
    ta = _num("loading.draught_aft", get("loading", "draught_aft"))
    tf = _num("loading.draught_fwd", get("loading", "draught_fwd"))
    kg = _num("loading.kg", get("loading", "kg"))
    kyy = _num("loading.kyy", get("loading", "kyy"))
    rho = _num("loading.rho", get("loading", "rho", 1025.0))
    lcg = get("loading", "lcg", None)
    lcg = None if lcg is None else _num("loading.lcg", lcg)
    disp = get("loading", "displacement_m3", None)
    for nm, v in (("loading.kyy", kyy), ("loading.rho", rho)):
        if v <= 0:
            raise VisorInputError(f"{nm} must be > 0, got {v:g}")
    x = _vector("offsets.x", get("offsets", "x"))
    z = _vector("offsets.z", get("offsets", "z"))
    # the perpendiculars (AP at x = 0, FP at x = lpp) must lie within the stations, give or take
    # LPP_MARGIN of Lpp (a transom or a bulb may end short of them), and the stations must not be
    # much longer than the ship: a wrong lpp scales x/Lpp and the pitch restoring by orders of magnitude
    span = float(x[-1] - x[0])
    if x[0] > LPP_MARGIN * lpp or x[-1] < (1.0 - LPP_MARGIN) * lpp or span > (1.0 + 4 * LPP_MARGIN) * lpp:
        raise VisorInputError(
            f"{source}: ship.lpp = {lpp:g} m disagrees with the stations ({x[0]:g} .. {x[-1]:g} m from AP): "
            f"the AP (x = 0) and the FP (x = lpp) must lie within the stations")
    hb = get("offsets", "half_breadth")
    if not isinstance(hb, list) or len(hb) != len(x):
        n = len(hb) if isinstance(hb, list) else "no"
        raise VisorInputError(f"offsets.half_breadth must have len(offsets.x) = {len(x)} rows, got {n} "
                              "(ragged offsets)")
    for i, row in enumerate(hb):
        if not isinstance(row, list) or len(row) != len(z):
            n = len(row) if isinstance(row, list) else "no"
            raise VisorInputError(f"offsets.half_breadth row {i} (x = {x[i]:g} m) has {n} values, expected "
                                  f"len(offsets.z) = {len(z)} (ragged offsets)")
    y = np.array([[_num(f"offsets.half_breadth[{i}][{j}]", v) for j, v in enumerate(row)]
                  for i, row in enumerate(hb)])
    if np.any(y < 0):
        i, j = np.argwhere(y < 0)[0]
        raise VisorInputError(f"offsets.half_breadth has a negative breadth {y[i, j]:g} m at x = {x[i]:g} m, "
                              f"z = {z[j]:g} m")
    for nm, t in (("loading.draught_aft", ta), ("loading.draught_fwd", tf)):
        if t <= z[0]:
            raise VisorInputError(f"{nm} = {t:g} m is not above the lowest waterline z = {z[0]:g} m")
        if t > z[-1]:
            raise VisorInputError(f"{nm} = {t:g} m is above the highest waterline z = {z[-1]:g} m")
    hull = Hull(name=name, lpp=lpp, x=x, z=z, half_breadth=y, draught_aft=ta, draught_fwd=tf,
                kg=kg, kyy=kyy, rho=rho, lcg=lcg)
    tx = hull.draught_at(x)
    if np.any(tx > z[-1]) or np.any(tx <= z[0]):
        raise VisorInputError(f"the trim line leaves the waterline range {z[0]:g}..{z[-1]:g} m within the stations")
    hs = hydrostatics(hull)
    if hs.volume_m3 <= 0:
        raise VisorInputError(f"{source}: the offsets give no displaced volume at the given draughts")
    if disp is not None:
        d = _num("loading.displacement_m3", disp)
        if abs(hs.volume_m3 - d) > 0.01 * d:
            warnings.warn(f"{source}: offsets give {hs.volume_m3:.4g} m3, loading.displacement_m3 = {d:.4g} m3 "
                          f"({100 * (hs.volume_m3 / d - 1):+.1f} %)", stacklevel=2)
    return hull


def load_offsets(path) -> Hull:
    """Read an offsets TOML file (format in the module docstring) into a :class:`Hull`.

    Raises :class:`VisorInputError` (one line, naming the problem) for a missing file, bad TOML, a
    missing key, ragged arrays, negative breadths or a draught above the highest waterline.
    """
    p = Path(path)
    try:
        text = p.read_text()
    except OSError as exc:
        raise VisorInputError(f"cannot read offsets file {str(p)!r}: {exc.strerror}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise VisorInputError(f"offsets file {p.name}: invalid TOML: {exc}") from None
    return hull_from_dict(data, source=p.name)


def write_offsets(path, hull: Hull, *, header: str = "", displacement_m3: float | None = None) -> None:
    """Write ``hull`` as an offsets TOML file (inverse of :func:`load_offsets`)."""
    def arr(a):
        return "[" + ", ".join(f"{v:.10g}" for v in a) + "]"
    lines = []
    if header:
        lines += ["# " + ln for ln in header.strip().splitlines()]
    lines += ["[ship]", f'name = "{hull.name}"', f"lpp = {hull.lpp!r}", "", "[loading]",
              f"draught_aft = {hull.draught_aft!r}", f"draught_fwd = {hull.draught_fwd!r}",
              f"kg = {hull.kg!r}", f"kyy = {hull.kyy!r}", f"rho = {hull.rho!r}"]
    if hull.lcg is not None:
        lines.append(f"lcg = {hull.lcg!r}")
    if displacement_m3 is not None:
        lines.append(f"displacement_m3 = {displacement_m3!r}")
    lines += ["", "[offsets]", f"x = {arr(hull.x)}", f"z = {arr(hull.z)}", "half_breadth = ["]
    lines += [f"  {arr(row)}," for row in hull.half_breadth]
    lines += ["]", ""]
    from .fileio import atomic_write_text

    atomic_write_text(path, "\n".join(lines))


# --------------------------------------------------------------------------------------------
def section_properties(hull: Hull, nq: int = 24) -> dict:
    """Immersed section properties at every station (to the local trimmed waterline T(x)).

    Returns a dict of arrays over stations: x (m from AP), draught_at (T, m above baseline),
    half_breadth (at T, m), area (m^2), z_centroid (m above baseline), keel (lowest immersed
    point, m above baseline), draught (T - keel, m), and quadrature nodes zq (depth below the
    waterline, m, < 0), yq (half-breadth, m), wq (weights, m) of shape (nx, nq) for the
    Froude–Krylov integrals. Half-breadths are piecewise linear in z; areas are exact for that.
    """
    x, z, y = hull.x, hull.z, hull.half_breadth
    T = hull.draught_at(x)
    nx = x.size
    b = np.empty(nx)
    area = np.empty(nx)
    zc = np.empty(nx)
    keel = np.empty(nx)
    zq = np.empty((nx, nq))
    yq = np.empty((nx, nq))
    wq = np.empty((nx, nq))
    for i in range(nx):
        yi = y[i]
        t = T[i]
        zz = np.concatenate([z[z < t], [t]])
        yy = np.interp(zz, z, yi)
        dz = np.diff(zz)
        seg = 0.5 * (yy[1:] + yy[:-1]) * dz
        area[i] = 2 * seg.sum()
        # first moment of piecewise-linear y: int y z dz exactly per segment
        mom = (dz / 6) * (yy[:-1] * (2 * zz[:-1] + zz[1:]) + yy[1:] * (zz[:-1] + 2 * zz[1:]))
        zc[i] = 2 * mom.sum() / area[i] if area[i] > 0 else t
        b[i] = yy[-1]
        pos = np.nonzero(yy > 0)[0]
        if pos.size == 0:
            keel[i] = t
        else:
            j0 = pos[0]
            keel[i] = zz[j0 - 1] if j0 > 0 else zz[0]
        lo = keel[i]
        edges = np.linspace(lo, t, nq + 1)
        mid = 0.5 * (edges[1:] + edges[:-1])
        zq[i] = mid - t
        yq[i] = np.interp(mid, z, yi)
        wq[i] = np.diff(edges)
    return {"x": x.copy(), "draught_at": T, "half_breadth": b, "area": area, "z_centroid": zc,
            "keel": keel, "draught": T - keel, "zq": zq, "yq": yq, "wq": wq}


def _trapz(f, x):
    return float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(x)))


def hydrostatics(hull: Hull, *, g: float = G) -> Hydrostatics:
    """Hydrostatics of ``hull`` at its trimmed waterline (trapezoid rule over the stations).

    volume_m3, displacement_kg (= rho V), lcb_m and lcf_m (m from AP), awp_m2, kb_m (above
    baseline), bml_m = I_L(LCF) / V, gml_m = KB + BM_L - KG, and the restoring coefficients about
    the CG's station c33 = rho g Awp (N/m), c35 = rho g Awp (LCF - LCG) (N), c55 = rho g (I_L(LCG) + V (KB - KG)) (N m).
    """
    sp = section_properties(hull, nq=2)
    x = sp["x"]
    A = sp["area"]
    b = sp["half_breadth"]
    vol = _trapz(A, x)
    if vol <= 0:
        nan = float("nan")
        return Hydrostatics(0.0, 0.0, nan, 0.0, nan, nan, nan, nan, 0.0, 0.0, 0.0, nan, 0.0, nan, nan)
    lcb = _trapz(A * x, x) / vol
    kb = _trapz(A * sp["z_centroid"], x) / vol
    awp = _trapz(2 * b, x)
    lcf = _trapz(2 * b * x, x) / awp if awp > 0 else float("nan")
    il_f = _trapz(2 * b * (x - lcf) ** 2, x)
    lcg = hull.lcg if hull.lcg is not None else lcb
    xr = x - lcg
    rg = hull.rho * g
    c33 = rg * awp
    c35 = rg * _trapz(2 * b * xr, x)
    il_g = _trapz(2 * b * xr**2, x)
    c55 = rg * (il_g + vol * (kb - hull.kg))
    wet = np.nonzero(A > 0)[0]
    return Hydrostatics(
        volume_m3=vol, displacement_kg=hull.rho * vol, lcb_m=lcb, awp_m2=awp, lcf_m=lcf, kb_m=kb,
        bml_m=il_f / vol, gml_m=kb + il_f / vol - hull.kg, c33=c33, c35=c35, c55=c55, lcg_m=float(lcg),
        wetted_length_m=float(x[wet[-1]] - x[wet[0]]) if wet.size else 0.0,
        x_aft_m=float(x[wet[0]]) if wet.size else float("nan"),
        x_fwd_m=float(x[wet[-1]]) if wet.size else float("nan"),
    )
