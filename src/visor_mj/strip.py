"""Linear strip theory for heave and pitch (VALC106 §2.3, §3.2; the report used SCORES, Raff 1972).

Conventions: docs/conventions.md. Moving frame, origin on the calm waterplane at the CG's station,
x forward, z up; heave positive up, pitch positive **bow up**; time dependence exp(-i omega_e t);
RAO phases are the phase lag behind the wave crest at the origin (VALC106 eq. 4): in
xi = |R| a cos(-omega_e t + eps + alpha) a positive alpha = arg R puts the response's maximum
alpha / omega_e after the crest's.

The chain, all vectorised over sections x frequencies:

1. **Lewis sections** (:func:`lewis_coefficients`): a1, a3 of the map
   x + i y = M_s (zeta + a1/zeta + a3/zeta**3) from each section's half-breadth b, draught d and
   area coefficient sigma = A / (2 b d). Non-admissible sigma (re-entrant or looped contours) is
   clamped to the admissible band
   3 pi/32 (2 - H0) < sigma < pi/32 (10 + H0 + 1/H0)   (H0 = b/d <= 1; 2 - 1/H0 for H0 > 1)
   (Journee & Massie 2001, *Offshore Hydromechanics*, §6.3), with a :class:`LewisWarning`.
   Degenerate sections (zero beam, draught or area: pointed ends) get zero coefficients.
   Alternatively (``sections="closefit"``), **close-fit conformal maps**
   x + i y = M_s (zeta + sum_n a_(2n-1) zeta^-(2n-1)) fitted to each station's offsets
   (:func:`closefit_maps`; von Kerczek & Tuck 1969), which follow shapes a Lewis form cannot.
2. **Ursell–Tasai multipoles** (:func:`lewis_heave_coefficients`): the heave radiation potential of a
   Lewis section is a pulsating free-surface source plus the wave-free multipoles
   e^{-2m alpha} cos 2m theta - K M_s [ e^{-(2m-1) alpha} sin(2m-1) theta/(2m-1)
        - a1 e^{-(2m+1) alpha} sin(2m+1) theta/(2m+1) - 3 a3 e^{-(2m+3) alpha} sin(2m+3) theta/(2m+3) ]
   (Ursell 1949; Tasai 1959), fitted to the body condition on the stream function by least squares;
   for N-term maps the bracket carries - sum_n (2n-1) a_(2n-1) e^{-(2m+2n-1) alpha} sin(2m+2n-1) theta/(2m+2n-1)
   (:func:`conformal_heave_coefficients`).
   The source is Ursell's phi_c + i phi_s in closed form with the exponential integral E1.
   Added mass and damping per unit length come from the pressure integral.
3. **Strip theory** (:func:`raos`): Salvesen, Tuck & Faltinsen (1970), "Ship motions and sea loads",
   Trans. SNAME 78 — the STF speed terms including the transom (aft-end) terms, Froude–Krylov force
   from the exact section offsets, and the STF diffraction force from the 2-D radiation potential by
   Green's reciprocity, h(x) = i omega_e rho * int_C psi_3 d(phi_I)/dn dl, with its speed term.
   ``raos(..., formulation="ordinary")`` instead uses the ordinary strip theory of Korvin-Kroukovsky
   & Jacobs (1957) / Gerritsma & Beukelman (1967) (Journée & Adegeest 2003, TU Delft report 1370),
   to our knowledge the theory of SCORES: speed terms in dM'/dx form and the relative-motion
   exciting force. Both agree exactly at zero speed (see :func:`raos`).
4. **Unified theory** (zero speed, ``raos(..., unified=True)``): the 3-D interaction of the
   sections by Newman's (1978) unified slender-body theory — the inner 2-D solutions matched to a
   line of 3-D free-surface sources (:func:`unified_lambda`, :func:`interaction_matrix`,
   :func:`unified_radiation`), in the added mass, damping and diffraction force.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy.special import exp1

from .errors import VisorInputError
from .constants import G  # noqa: F401


__all__ = [
    "LewisWarning",
    "lewis_coefficients",
    "lewis_contour",
    "lewis_heave_coefficients",
    "conformal_contour",
    "conformal_area",
    "conformal_admissible",
    "conformal_added_mass_infinite",
    "conformal_heave_coefficients",
    "closefit_map",
    "closefit_maps",
    "section_contour",
    "semicircle_heave_coefficients",
    "unified_lambda",
    "unified_kernel",
    "interaction_matrix",
    "unified_radiation",
    "SectionData",
    "section_data",
    "RAOResult",
    "raos",
    "estonia_raos",
]


class LewisWarning(UserWarning):
    """A section's area coefficient was clamped into the Lewis-admissible band."""


# --------------------------------------------------------------------------------------------
# Lewis sections
# --------------------------------------------------------------------------------------------
def sigma_bounds(h0):
    """Admissible area-coefficient band (lower, upper) of Lewis forms for H0 = b/d.

    Lower: a3 reaching the re-entrant limit; upper: the map's critical point reaching the contour
    (Journee & Massie 2001, §6.3). Verified against |roots of zeta^4 - a1 zeta^2 - 3 a3| < 1.
    """
    h0 = np.asarray(h0, dtype=float)
    lo = np.where(h0 <= 1.0, 3 * np.pi / 32 * (2 - h0), 3 * np.pi / 32 * (2 - 1 / np.maximum(h0, 1e-300)))
    hi = np.pi / 32 * (10 + h0 + 1 / np.maximum(h0, 1e-300))
    return lo, hi


def lewis_coefficients(half_breadth, draught, area, *, margin=0.005, warn=True):
    """Lewis coefficients of sections from half-breadth b (m), draught d (m) and area (m^2).

    Returns ``(a1, a3, ms, ok)``: the map coefficients, the scale M_s = b / (1 + a1 + a3) (m) and a
    mask of the non-degenerate sections (b, d, area > 0). sigma = area / (2 b d) is clamped into the
    admissible band shrunk by ``margin`` (relative) and a :class:`LewisWarning` is issued when that
    happens. Degenerate sections return a1 = a3 = ms = 0 and ok = False.
    """
    b = np.asarray(half_breadth, dtype=float)
    d = np.asarray(draught, dtype=float)
    a = np.asarray(area, dtype=float)
    b, d, a = np.broadcast_arrays(b, d, a)
    ok = (b > 1e-9) & (d > 1e-9) & (a > 1e-12)
    bb = np.where(ok, b, 1.0)
    dd = np.where(ok, d, 1.0)
    h0 = bb / dd
    sig = np.where(ok, a / (2 * bb * dd), np.pi / 4)
    lo, hi = sigma_bounds(h0)
    span = hi - lo
    lo_c, hi_c = lo + margin * span, hi - margin * span
    clamped = ok & ((sig < lo_c) | (sig > hi_c))
    if warn and np.any(clamped):
        warnings.warn(
            f"Lewis sections: area coefficient clamped into the admissible band for "
            f"{int(clamped.sum())} of {int(ok.sum())} sections (sigma range "
            f"{sig[ok].min():.3f}..{sig[ok].max():.3f})",
            LewisWarning,
            stacklevel=2,
        )
    sig = np.clip(sig, lo_c, hi_c)
    r = ((h0 - 1) / (h0 + 1)) ** 2
    c1 = 3 + 4 * sig / np.pi + (1 - 4 * sig / np.pi) * r
    a3 = (-c1 + 3 + np.sqrt(np.maximum(9 - 2 * c1, 0.0))) / c1
    a1 = (h0 - 1) * (1 + a3) / (h0 + 1)
    ms = bb / (1 + a1 + a3)
    z = np.zeros_like(a1)
    return np.where(ok, a1, z), np.where(ok, a3, z), np.where(ok, ms, z), ok


def lewis_contour(a1, a3, ms, theta):
    """Lewis contour points: lateral x = Ms((1+a1)cos th + a3 cos 3th), depth y = Ms((1-a1) sin th - a3 sin 3th).

    theta = 0 is the waterline at x = b, theta = pi/2 the keel (y = d, depth positive down).
    """
    x = ms * ((1 + a1) * np.cos(theta) + a3 * np.cos(3 * theta))
    y = ms * ((1 - a1) * np.sin(theta) - a3 * np.sin(3 * theta))
    return x, y


def _odd(nc):
    """The odd orders 1, 3, ..., 2 nc - 1 of the map terms a_1, a_3, ..."""
    return 2 * np.arange(1, nc + 1) - 1


def conformal_contour(coefs, ms, theta):
    """Contour of the N-parameter map x + i y = M_s (zeta + sum_n a_(2n-1) zeta^-(2n-1)), |zeta| = 1.

    ``coefs`` (..., N): a_1, a_3, ..., a_(2N-1) (Lewis: N = 2); ``ms`` (...) the scale M_s (m);
    ``theta`` (n,). Returns lateral x and depth y (positive down), shape (..., n):
    x = M_s (cos th + sum a_k cos k th),  y = M_s (sin th - sum a_k sin k th),  k = 2n - 1.
    theta = 0 is the waterline, theta = pi/2 the keel on the centre plane.
    """
    c = np.asarray(coefs, dtype=float)
    ms = np.asarray(ms, dtype=float)[..., None]
    th = np.asarray(theta, dtype=float)
    kth = _odd(c.shape[-1])[:, None] * th[None, :]            # (N, n)
    x = ms * (np.cos(th) + np.einsum("...k,kn->...n", c, np.cos(kth)))
    y = ms * (np.sin(th) - np.einsum("...k,kn->...n", c, np.sin(kth)))
    return x, y


def conformal_area(coefs, ms):
    """Immersed area (m^2) of the mapped section, both sides: pi/2 M_s^2 (1 - sum k a_k^2), k = 2n - 1."""
    c = np.asarray(coefs, dtype=float)
    return np.pi / 2 * np.asarray(ms, dtype=float) ** 2 * (1 - np.sum(_odd(c.shape[-1]) * c**2, axis=-1))


def conformal_added_mass_infinite(coefs, ms, rho=1000.0):
    """Rigid-wall (omega -> infinity) heave added mass (kg/m) of a conformally mapped section,
    rho pi/2 M_s^2 ((1 + a_1)^2 + sum_{n>=2} (2n-1) a_(2n-1)^2) (Landweber & de Macagno 1957;
    Lewis 1929 for N = 2)."""
    c = np.asarray(coefs, dtype=float)
    k = _odd(c.shape[-1])
    return rho * np.pi / 2 * np.asarray(ms, float) ** 2 * ((1 + c[..., 0]) ** 2 + np.sum(k[1:] * c[..., 1:] ** 2, axis=-1))


def conformal_admissible(coefs):
    """True where the map is one-to-one outside the unit circle: every root w of
    w^N - sum_n (2n-1) a_(2n-1) w^(N-n) (the zeros of dz/dzeta, w = zeta^2) has |w| < 1."""
    c = np.atleast_2d(np.asarray(coefs, dtype=float))
    out = np.empty(c.shape[0], dtype=bool)
    k = _odd(c.shape[-1])
    for i, ci in enumerate(c):
        r = np.roots(np.concatenate([[1.0], -k * ci]))
        out[i] = bool(np.all(np.abs(r) < 1.0)) if r.size else True
    return out.reshape(np.shape(coefs)[:-1])


def _arc_resample(u, v, n):
    """n points equally spaced in arc length along the polyline (u, v), and their arc-length fraction."""
    seg = np.hypot(np.diff(u), np.diff(v))
    s = np.concatenate([[0.0], np.cumsum(seg)])
    t = np.linspace(0.0, s[-1], n)
    return np.interp(t, s, u), np.interp(t, s, v), t / s[-1]


def _map_basis(theta, nc):
    """Columns of x and y in the map terms p = (M_s, M_s a_1, ..., M_s a_(2nc-1)): (..., P, nc + 1) each."""
    k = np.concatenate([[1.0], _odd(nc)])
    kth = theta[..., None] * k
    sgn = np.concatenate([[1.0], -np.ones(nc)])
    return np.cos(kth), sgn * np.sin(kth), k, sgn


def _fit_maps_once(u, v, theta, nc):
    """Least-squares map terms p (S, nc + 1) for points (u, v) (S, P) at theta (S, P), with the
    half-breadth u(0) = b and the draught v(pi/2) = d held exactly (one KKT system per section)."""
    Au, Av, _, _ = _map_basis(theta, nc)
    ata = np.einsum("spi,spj->sij", Au, Au) + np.einsum("spi,spj->sij", Av, Av)
    atb = np.einsum("spi,sp->si", Au, u) + np.einsum("spi,sp->si", Av, v)
    n = nc + 1
    Cm = np.vstack([np.ones(n), np.concatenate([[1.0], -((-1.0) ** np.arange(nc))])])  # u(0), v(pi/2)
    kkt = np.zeros((u.shape[0], n + 2, n + 2))
    kkt[:, :n, :n] = 2 * ata
    kkt[:, :n, n:] = Cm.T
    kkt[:, n:, :n] = Cm
    rhs = np.concatenate([2 * atb, u[:, :1], v[:, -1:]], axis=1)
    try:
        sol = np.linalg.solve(kkt, rhs[..., None])[..., 0]
    except np.linalg.LinAlgError:          # a rank-deficient section (points bunched in theta)
        sol = np.einsum("sij,sj->si", np.linalg.pinv(kkt), rhs)
    return sol[:, :n]


def _project_maps(p, u, v, theta0, grid):
    """theta (S, P) of the nearest contour point to each (u, v): a grid search (``theta0`` None) or
    a warm start, then Newton on the tangency condition; the end points stay at 0 and pi/2."""
    nc = p.shape[1] - 1
    if theta0 is None:
        cg, sg, _, _ = _map_basis(grid, nc)                      # (G, n)
        xg, yg = p @ cg.T, p @ sg.T                               # (S, G)
        d2 = (xg[:, None, :] - u[:, :, None]) ** 2 + (yg[:, None, :] - v[:, :, None]) ** 2
        th = grid[np.argmin(d2, axis=2)]
    else:
        th = theta0.copy()
    for _ in range(3):
        c, sn, k, sgn = _map_basis(th, nc)                         # (S, P, n)
        x, y = np.einsum("spi,si->sp", c, p), np.einsum("spi,si->sp", sn, p)
        xp = np.einsum("spi,si->sp", -sn * sgn * k, p)
        yp = np.einsum("spi,si->sp", c * sgn * k, p)
        xpp = np.einsum("spi,si->sp", -c * k * k, p)
        ypp = np.einsum("spi,si->sp", -sn * k * k, p)
        f = (x - u) * xp + (y - v) * yp
        fp = xp**2 + yp**2 + (x - u) * xpp + (y - v) * ypp
        th = np.clip(th - f / np.where(np.abs(fp) > 1e-300, fp, 1.0), 0.0, np.pi / 2)
    th[:, 0], th[:, -1] = 0.0, np.pi / 2
    return th


def closefit_maps(contours, n_terms=8, *, n_points=61, iterations=40):
    """N-parameter close-fit conformal maps of sections (von Kerczek & Tuck 1969, J. Ship Res. 13(4);
    N-parameter maps are also an option of SEAWAY, Journée & Adegeest 2003), all sections at once.
    The fit here is our own alternating least squares, described below.

    ``contours``: a sequence of (lateral, depth) arrays (m), each the section contour as a polyline
    from the waterline (lateral = b, depth = 0) to the keel on the centre plane (lateral = 0,
    depth = d). The map x + i y = M_s (zeta + sum_(n=1..N) a_(2n-1) zeta^-(2n-1)) keeps b and d
    exactly and minimises the squared distance of the contour to ``n_points`` points equally spaced
    along the polyline, alternating a linear least-squares fit of the terms with a projection of the
    points onto the contour. Where the map with N terms is not one-to-one
    (:func:`conformal_admissible`), that section is refitted with N - 1 terms, and so on down to 2.

    Returns ``(coefs, ms, rms)``: (S, n_terms) terms a_1 ... a_(2N-1) padded with zeros, M_s (S,)
    (m) and the rms distance of the points to the contour (S,) (m). Sections without an admissible
    map get NaN coefficients, ms = 0 and rms NaN.
    """
    nt = int(n_terms) if isinstance(n_terms, (int, np.integer)) and not isinstance(n_terms, bool) else -1
    if not 2 <= nt <= 30:
        raise VisorInputError(f"n_terms must be an integer in 2..30, got {n_terms!r}")
    if int(n_points) < 2 * nt + 4:
        raise VisorInputError(f"n_points must be >= 2 n_terms + 4 = {2 * nt + 4}, got {n_points!r}")
    S = len(contours)
    res = []
    for i, (u, v) in enumerate(contours):
        u, v = np.asarray(u, dtype=float), np.asarray(v, dtype=float)
        if u.ndim != 1 or u.shape != v.shape or u.size < 2 or not (np.all(np.isfinite(u)) and np.all(np.isfinite(v))):
            raise VisorInputError(f"section {i}: lateral and depth must be finite 1-D arrays of one length >= 2")
        tol = 1e-9 * max(float(np.max(np.abs(u))), float(np.max(np.abs(v))), 1e-300)
        if (np.any(u < -tol) or np.any(v < -tol) or not (u[0] > tol and abs(v[0]) <= tol
                                                          and abs(u[-1]) <= tol and v[-1] > tol)):
            raise VisorInputError(f"section {i}: the contour must run from the waterline (b > 0, depth 0) to "
                                  f"the keel on the centre plane (0, d > 0), with lateral and depth >= 0")
        u, v = np.clip(u, 0.0, None), np.clip(v, 0.0, None)
        u[-1], v[0] = 0.0, 0.0
        res.append(_arc_resample(u, v, int(n_points)))
    coefs = np.full((S, nt), np.nan)
    ms = np.zeros(S)
    rms = np.full(S, np.nan)
    if S == 0:
        return coefs, ms, rms
    uu = np.array([r[0] for r in res])
    vv = np.array([r[1] for r in res])
    frac = np.array([r[2] for r in res])
    grid = np.linspace(0.0, np.pi / 2, 721)
    todo = np.arange(S)
    for nc in range(nt, 1, -1):
        if todo.size == 0:
            break
        u, v = uu[todo], vv[todo]
        th = frac[todo] * np.pi / 2
        active = np.ones(todo.size, dtype=bool)   # a converged section is frozen: its fit does not
        for it in range(int(iterations)):         # depend on the other sections of the batch
            a = np.flatnonzero(active)
            p = _fit_maps_once(u[a], v[a], th[a], nc)
            th_new = _project_maps(p, u[a], v[a], None if it % 10 == 0 else th[a], grid)
            conv = np.max(np.abs(th_new - th[a]), axis=1) < 1e-7
            th[a] = th_new
            active[a[conv]] = False
            if not active.any():
                break
        p = _fit_maps_once(u, v, th, nc)
        c = p[:, 1:] / np.where(p[:, :1] != 0, p[:, :1], 1.0)
        good = (p[:, 0] > 0) & np.all(np.isfinite(p), axis=1) & conformal_admissible(c)
        cb, sb, _, _ = _map_basis(th, nc)
        err = np.sqrt(np.mean((np.einsum("spi,si->sp", cb, p) - u) ** 2 + (np.einsum("spi,si->sp", sb, p) - v) ** 2, axis=1))
        idx = todo[good]
        coefs[idx] = np.concatenate([c[good], np.zeros((idx.size, nt - nc))], axis=1)
        ms[idx] = p[good, 0]
        rms[idx] = err[good]
        todo = todo[~good]
    return coefs, ms, rms


def closefit_map(lateral, depth, n_terms=8, *, n_points=61, iterations=40):
    """:func:`closefit_maps` of one section: ``(coefs, ms, rms)`` with coefs (n_terms,), or
    ``(None, 0.0, nan)`` when no admissible map with at least two terms was found."""
    c, m, r = closefit_maps([(lateral, depth)], n_terms, n_points=n_points, iterations=iterations)
    if not np.all(np.isfinite(c[0])):
        return None, 0.0, float("nan")
    return c[0], float(m[0]), float(r[0])


# --------------------------------------------------------------------------------------------
# Ursell–Tasai 2-D heave radiation
# --------------------------------------------------------------------------------------------
def _exp_e1(u):
    """e^u E1(u) for complex u (principal branch), without overflow for large |u|.

    |u| > 40: asymptotic series sum (-1)^n n! / u^(n+1) (12 terms; relative error < 1e-9).
    """
    u = np.asarray(u, dtype=complex)
    big = np.abs(u) > 40.0
    us = np.where(big, 1.0, u)
    out = np.exp(us) * exp1(us)
    ub = np.where(big, u, 1.0)
    term = 1.0 / ub
    ser = term.copy()
    for n in range(1, 12):
        term = term * (-n) / ub
        ser = ser + term
    return np.where(big, ser, out)


def _ut_solve(coefs, ms, K, n_multipoles=10, n_points=None):
    """Solve the heave radiation problem for a batch of mapped sections.

    ``coefs`` (..., N) the map coefficients a_1, a_3, ... (Lewis: N = 2), ``ms`` and ``K`` broadcast
    against coefs[..., 0]. Unit downward velocity, exp(-i omega t). Returns (theta (P,), phi (..., P)
    on the contour, source strength A (...), x, y (..., P)) on the half contour 0 < theta < pi/2
    (midpoint points; P = 2 M + 12 + 2 (N - 2) for N > 2 terms, M multipoles).
    """
    M = int(n_multipoles)
    coefs = np.asarray(coefs, dtype=float)
    nc = coefs.shape[-1]
    N = int(n_points or 2 * M + 12 + 2 * max(nc - 2, 0))
    c0, ms, K = np.broadcast_arrays(coefs[..., 0], *(np.asarray(v, dtype=float) for v in (ms, K)))
    shape = c0.shape
    coefs = np.broadcast_to(coefs, shape + (nc,)).reshape(-1, nc)
    ms, K = (v.reshape(-1, 1) for v in (ms, K))
    th = (np.arange(N) + 0.5) * (np.pi / 2) / N  # (N,)
    x, y = conformal_contour(coefs, ms[:, 0], th)  # lateral, depth (n, N)
    # ---- wave source (Ursell 1949), x > 0 side, s = x - i y (analytic in s):
    # regular standing wave  phi_r = pi e^{-Ky} cos Kx           = Re F_r,  F_r = pi e^{-iKs}
    # singular source        phi_q = I(x,y) - pi e^{-Ky} sin K|x| = Re F_q,  F_q = e^{-iKs}(E1(-iKs) - i pi)
    # with I = int_0^inf (k cos ky - K sin ky)/(k^2+K^2) e^{-k|x|} dk; outgoing: phi_r - i phi_q
    # ~ pi e^{-Ky} e^{iK|x|}. Stream functions: psi = -Im F (harmonic conjugate in z = x + i y).
    def src(xx, yy):
        s = xx - 1j * yy
        arg = -1j * K * s
        e = np.exp(arg)
        fr = np.pi * e
        fq = _exp_e1(arg) - 1j * np.pi * e
        phi = fr.real - 1j * fq.real
        psi = -fr.imag + 1j * fq.imag
        return phi, psi
    phi_s, psi_s = src(np.maximum(x, 1e-12 * ms), y)
    kodd = _odd(nc)
    d = ms * (1 - coefs @ ((-1.0) ** (np.arange(nc)))[:, None])  # keel depth M_s (1 - a1 + a3 - a5 ...)
    _, psi_keel = src(1e-12 * ms, d)
    psi_s = psi_s - psi_keel  # the stream function vanishes at the keel by symmetry
    # ---- wave-free multipoles (n, N, M): Re/Im of zeta^-2m - i K M_s [zeta^-(2m-1)/(2m-1)
    #      - sum_n (2n-1) a_(2n-1) zeta^-(2m+2n-1)/(2m+2n-1)] on |zeta| = 1 (free-surface condition
    #      K phi + phi_y = 0 on theta = 0 for the map's dz/dzeta = M_s (1 - sum (2n-1) a_(2n-1) zeta^-2n))
    m = np.arange(1, M + 1)[None, None, :]
    t = th[None, :, None]
    km = (K * ms)[:, :, None]
    sin_sum = np.sin((2 * m - 1) * t) / (2 * m - 1)
    cos_sum = np.cos((2 * m - 1) * t) / (2 * m - 1)
    for j, kj in enumerate(kodd):
        cj = kj * coefs[:, j][:, None, None]
        sin_sum = sin_sum - cj * np.sin((2 * m + kj) * t) / (2 * m + kj)
        cos_sum = cos_sum - cj * np.cos((2 * m + kj) * t) / (2 * m + kj)
    phi_m = np.cos(2 * m * t) - km * sin_sum
    psi_m = -np.sin(2 * m * t) - km * cos_sum
    # ---- least squares on the stream function: A psi_s + sum P_m psi_m = -v x  (v = 1, downward)
    scale = ms  # make the columns dimensionless
    Gm = np.concatenate([psi_s[:, :, None], psi_m.astype(complex)], axis=2)
    rhs = (-x / scale).astype(complex)
    q, r = np.linalg.qr(Gm)
    coef = np.linalg.solve(r, np.einsum("nji,nj->ni", q.conj(), rhs)[..., None])[..., 0]
    coef = coef * scale[:, :1]
    A = coef[:, 0]
    P = coef[:, 1:]
    phi = A[:, None] * phi_s + np.einsum("njm,nm->nj", phi_m, P)
    return th, phi.reshape(shape + (N,)), A.reshape(shape), x.reshape(shape + (N,)), y.reshape(shape + (N,))


def conformal_heave_coefficients(coefs, ms, omega, *, rho=1000.0, g=G, n_multipoles=10, return_potential=False,
                                 return_source=False):
    """2-D heave added mass a33 (kg/m) and damping b33 (kg/m/s) of conformally mapped sections
    (Ursell 1949; Tasai 1959 for Lewis forms; the multipoles generalised to N map terms).

    ``coefs`` (..., N): a_1, a_3, ..., a_(2N-1) of the map (:func:`conformal_contour`); ``ms`` (m)
    and ``omega`` (rad/s, the oscillation = encounter frequency) broadcast against coefs[..., 0].
    Sections with ms <= 0 get zeros. omega -> infinity gives the rigid-wall limit
    (:func:`conformal_added_mass_infinite`). With ``return_potential`` also returns
    (theta, phi_up, x, y): the radiation potential on the half contour per unit **upward** velocity
    (m), with lateral x and depth y of the contour points. With ``return_source`` the last item
    returned is also sigma (m, complex): the strength of the 2-D wave source that the far field of the
    upward-velocity potential is, phi_up -> -i sigma e^{Kz} e^{iK|y|} (z up), normalised as a source
    of unit flux, (1/pi) log r; |sigma|^2 = b33 / (rho omega). The unified theory
    (:func:`unified_radiation`) matches it.
    """
    coefs = np.asarray(coefs, dtype=float)
    nc = coefs.shape[-1]
    c0, ms, omega = np.broadcast_arrays(coefs[..., 0], *(np.asarray(v, dtype=float) for v in (ms, omega)))
    shape = c0.shape
    coefs = np.broadcast_to(coefs, shape + (nc,))
    ok = ms > 0
    K = omega**2 / g
    okf = ok.ravel()
    th, phi_s, A_s, x_s, y_s = _ut_solve(coefs.reshape(-1, nc)[okf], ms.ravel()[okf], K.ravel()[okf],
                                         n_multipoles=n_multipoles)
    N = th.size
    phi = np.zeros((okf.size, N), dtype=complex)
    x = np.zeros((okf.size, N))
    y = np.zeros((okf.size, N))
    phi[okf], x[okf], y[okf] = phi_s, x_s, y_s
    phi, x, y = (v.reshape(shape + (N,)) for v in (phi, x, y))
    msu = np.where(ok, ms, 1.0)
    dth = (np.pi / 2) / N
    xp = _contour_derivatives(coefs, msu, th)[0]
    # force (downward) per unit downward velocity: F/v = 2 i w rho int_0^{pi/2} phi x' dth = i w a - b
    integ = 2 * np.sum(phi * xp, axis=-1) * dth
    a33 = rho * integ.real
    b33 = rho * omega * integ.imag
    a33 = np.where(ok, a33, 0.0)
    b33 = np.where(ok, b33, 0.0)
    out = (a33, b33)
    if return_potential:
        out += ((th, np.where(ok[..., None], -phi, 0.0), x, y),)
    if return_source:
        # far field of the downward-velocity potential: A pi e^{Kz} e^{iK|y|} = -i (i pi A) e^{Kz} e^{iK|y|}
        sig = np.zeros(okf.size, dtype=complex)
        sig[okf] = -1j * np.pi * A_s
        out += (sig.reshape(shape),)
    return out


def _contour_derivatives(coefs, ms, th):
    """dx/dtheta (lateral) and dy/dtheta (depth) of :func:`conformal_contour`, shape (..., n)."""
    c = np.asarray(coefs, dtype=float)
    k = _odd(c.shape[-1])
    kth = k[:, None] * th[None, :]
    ms = np.asarray(ms, dtype=float)[..., None]
    xp = -ms * (np.sin(th) + np.einsum("...k,kn->...n", c * k, np.sin(kth)))
    yp = ms * (np.cos(th) - np.einsum("...k,kn->...n", c * k, np.cos(kth)))
    return xp, yp


def lewis_heave_coefficients(a1, a3, ms, omega, *, rho=1000.0, g=G, n_multipoles=10, return_potential=False):
    """2-D heave added mass a33 (kg/m) and damping b33 (kg/m/s) of Lewis sections (Ursell–Tasai).

    Arrays broadcast against each other. omega (rad/s) is the oscillation (encounter) frequency;
    omega -> infinity gives the rigid-wall limit (rho pi R^2 / 2 for a semicircle).
    With ``return_potential`` also returns (theta, phi_up, x, y): the radiation potential on the half
    contour per unit **upward** velocity (m), with lateral x and depth y of the contour points.
    (:func:`conformal_heave_coefficients` with the two map terms a1, a3.)
    """
    a1, a3, ms, omega = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (a1, a3, ms, omega)))
    return conformal_heave_coefficients(np.stack([a1, a3], axis=-1), ms, omega, rho=rho, g=g,
                                        n_multipoles=n_multipoles, return_potential=return_potential)


def semicircle_heave_coefficients(radius, omega, *, rho=1000.0, g=G, n_multipoles=10):
    """Heave a33 (kg/m) and b33 (kg/m/s) of a semicircle of ``radius`` (m): Lewis a1 = a3 = 0."""
    r = np.asarray(radius, dtype=float)
    return lewis_heave_coefficients(0.0 * r, 0.0 * r, r, omega, rho=rho, g=g, n_multipoles=n_multipoles)


def radiated_wave_damping(radius_or_ms, a1, a3, omega, *, rho=1000.0, g=G, n_multipoles=10):
    """Damping (kg/m/s) from the far-field wave of the source term, B = rho omega pi^2 |A|^2.

    An energy-flux check of :func:`lewis_heave_coefficients` (independent of the pressure integral).
    """
    a1, a3, ms, omega = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (a1, a3, radius_or_ms, omega)))
    _, _, A, _, _ = _ut_solve(np.stack([a1, a3], axis=-1), ms, omega**2 / g, n_multipoles=n_multipoles)
    return rho * omega * np.pi**2 * np.abs(A) ** 2


# --------------------------------------------------------------------------------------------
# Unified slender-body theory (Newman 1978): the 3-D interaction of the sections, zero speed
# --------------------------------------------------------------------------------------------
def unified_lambda(k, K):
    """Fourier symbol Lambda(k) of the 3-D interaction (dimensionless, complex), exp(-i omega t).

    A line of 3-D free-surface sources along the waterline, of unit flux per metre and longitudinal
    wavenumber k (rad/m), seen from close to the line, differs from the 2-D wave source of the same
    flux (:func:`conformal_heave_coefficients`, ``return_source``) by the regular standing wave
    Lambda(k) e^{Kz} cos(Ky). From the Fourier representation
    phi_k(y, z) = -(1/pi) int_0^inf cos(l y) e^{mz} / (m - K) dl,  m = sqrt(l^2 + k^2),
    with the outgoing-wave (K + i0) contour,
    Lambda(k) = -(1/pi) [ log(2K/k) + K/(2a) log((K - a)/(K + a)) + i pi (K/a - 1) ]    (k < K, a = sqrt(K^2 - k^2)),
    Lambda(k) = -(1/pi) [ log(2K/k) + (K/c) atan(K/c) + pi K/(2c) - i pi ]           (k > K, c = sqrt(k^2 - K^2)).
    Lambda(0) = 0 (the 2-D limit); |k| is used (Lambda is even). K = omega^2/g (1/m).
    """
    k = np.abs(np.asarray(k, dtype=float))
    K = float(K)
    kk = np.maximum(k, 1e-300)
    lo = kk < K
    a = np.sqrt(np.where(lo, K * K - kk * kk, 1.0))
    c = np.sqrt(np.where(lo, 1.0, kk * kk - K * K))
    with np.errstate(divide="ignore", invalid="ignore"):
        # log((K - a)/(K + a)) = 2 log(k/(K + a)) without the cancellation of K - a at small k
        low = np.log(2 * K / kk) + (K / a) * np.log(kk / (K + a)) + 1j * np.pi * (K / a - 1)
        high = np.log(2 * K / kk) + (K / c) * np.arctan(K / c) + np.pi * K / (2 * c) - 1j * np.pi
    out = -np.where(lo, low, high) / np.pi
    return np.where(k == 0, 0.0, out)


_H0_TABLE = {}


def _struve_h0(v):
    """Struve H0(v) for v >= 0: a 0.002-step table on [0, 25] (linear interpolation, error < 1e-6; the
    table is made once) and the asymptotic series of H0 - Y0 beyond (relative error < 1e-9)."""
    from scipy.special import struve, y0

    if not _H0_TABLE:
        g = np.linspace(0.0, 25.0, 12501)
        _H0_TABLE["v"], _H0_TABLE["h"] = g, struve(0, g)
    v = np.asarray(v, dtype=float)
    near = np.interp(v, _H0_TABLE["v"], _H0_TABLE["h"])
    vb = np.maximum(v, 25.0)
    ser, term = 1.0 / vb, 1.0 / vb
    for m in range(1, 6):   # (2/pi) sum (-1)^m ((2m-1)!!)^2 / v^(2m+1)
        term = -term * (2 * m - 1) ** 2 / vb**2
        ser = ser + term
    return np.where(v <= 25.0, near, y0(vb) + (2 / np.pi) * ser)


def unified_kernel(u, K):
    """The regular part of the interaction kernel, lambda_b(u) = (K/4) [H0 + Y0 - 2i J0](K|u|) (1/m).

    It is the inverse cosine transform (1/pi) int_0^inf Lambda_b(k) cos(k u) dk of
    Lambda_b = :func:`unified_lambda` - [ -(1/pi) log(2K/k) + i ] (H0: Struve, Y0, J0: Bessel);
    the remainder is the finite-part integral of :func:`interaction_matrix`. Log-singular at u = 0.
    """
    from scipy.special import j0, y0

    v = K * np.abs(np.asarray(u, dtype=float))
    v = np.maximum(v, 1e-300)
    return (K / 4) * (_struve_h0(v) + y0(v) - 2j * j0(v))


def interaction_matrix(x, K, *, n_gauss=None):
    """Matrix L (n, n) of the 3-D interaction D(x_i) = sum_j L_ij q_j (Newman 1978, zero speed).

    D(x) = (1/2 pi) int q^(k) Lambda(k) e^{ikx} dk is the standing-wave amplitude that the sources of
    all the other sections induce at section x (:func:`unified_lambda`), for the source strength
    q(x) piecewise linear between the stations ``x`` (m, strictly increasing) and zero outside
    [x_0, x_n-1] (D has the unit of q: m per unit velocity in :func:`raos`). In real space (verified against the Fourier integral in the tests):
    D(x) = q(x) [ i - (log 2K + gamma)/pi - log((x - x_0)(x_n-1 - x))/(2 pi) ]
           - (1/2 pi) int (q(xi) - q(x)) / |x - xi| dxi + int q(xi) lambda_b(x - xi) dxi,
    gamma Euler's constant, lambda_b = :func:`unified_kernel`. The first integral is exact for the
    piecewise-linear q; the second uses ``n_gauss`` Gauss–Legendre points per segment, graded towards
    the end nearer x_i (where lambda_b is log-singular). At an end station the log of the first
    term is its mean over the half station spacing, the part of the length that the station's
    trapezoid weight stands for.
    """
    x = np.asarray(x, dtype=float)
    n = x.size
    if n < 2 or not np.all(np.diff(x) > 0):
        raise VisorInputError("interaction_matrix: stations must be at least two, strictly increasing")
    K = float(K)
    if not (math.isfinite(K) and K > 0):
        raise VisorInputError(f"interaction_matrix: K must be finite and > 0, got {K!r}")
    h = np.diff(x)
    L = np.zeros((n, n), dtype=complex)
    # ---- local term
    da, db = x - x[0], x[-1] - x
    with np.errstate(divide="ignore"):
        la = np.where(da > 0, np.log(np.where(da > 0, da, 1.0)), math.log(h[0] / 2) - 1)
        lb = np.where(db > 0, np.log(np.where(db > 0, db, 1.0)), math.log(h[-1] / 2) - 1)
    idx = np.arange(n)
    L[idx, idx] += 1j - (math.log(2 * K) + np.euler_gamma) / np.pi - (la + lb) / (2 * np.pi)
    # ---- segments seen from each node: near / far end, distances dn <= df
    I, J = np.meshgrid(idx, np.arange(n - 1), indexing="ij")   # node i, segment j
    left = J + 1 <= I
    near = np.where(left, J + 1, J)
    far = np.where(left, J, J + 1)
    dn = np.abs(x[I] - x[near])
    hj = h[J]
    df = dn + hj
    # finite part: int (q - q_i)/|x_i - xi| over the segment, q linear: q_n + (q_f - q_n) s, s = (d - dn)/hj
    adj = dn == 0
    lr = np.log(df / np.where(adj, 1.0, dn))
    c_f = np.where(adj, 1.0, (hj - dn * lr) / hj)
    c_n = np.where(adj, -1.0, lr - c_f)
    c_i = np.where(adj, 0.0, -lr)
    w = -1.0 / (2 * np.pi)
    np.add.at(L, (I, near), w * c_n)
    np.add.at(L, (I, far), w * c_f)
    np.add.at(L, (I, I), w * c_i)
    # ---- regular kernel: graded Gauss-Legendre, u = dn + s hj, s = t^2
    ng = int(n_gauss or max(16, math.ceil(4 * K * h.max()) + 8))
    t, wt = np.polynomial.legendre.leggauss(ng)
    t, wt = (t + 1) / 2, wt / 2
    s = t**2
    u = dn[..., None] + s * hj[..., None]
    ker = unified_kernel(u, K) * (2 * t * wt) * hj[..., None]
    np.add.at(L, (I, near), np.sum(ker * (1 - s), axis=-1))
    np.add.at(L, (I, far), np.sum(ker * s, axis=-1))
    return L


def unified_radiation(x, sigma, K, modes):
    """The 3-D source strengths q_j and interactions D_j of unified slender-body theory, zero speed.

    Newman (1978), "The theory of ship motions", Adv. Appl. Mech. 18, 221–283, §VI; Newman &
    Sclavounos (1980), "The unified theory of ship motions", 13th ONR Symp. Naval Hydrodynamics.
    At each section the inner (2-D) solution of mode j is its strip-theory potential plus a
    multiple of the homogeneous solution that the body condition allows,
    phi_j = f_j [phi + C_j (phi - conj(phi))],
    phi the 2-D radiation potential of unit heave velocity with the far-field source strength sigma
    (:func:`conformal_heave_coefficients`, ``return_source``), and f_j the mode shape (1 for heave,
    x for bow-up pitch). Its far field, (sigma + C (sigma - conj sigma)) G2 - 2 i C conj(sigma) W
    (G2 the 2-D wave source, W = e^{Kz} cos Ky), is matched to the near field of a line of 3-D
    sources of strength q_j, q_j G2 + D_j W with D_j = L q_j (:func:`interaction_matrix`):
    q_j = f_j sigma - (Im sigma / conj sigma) D_j,   f_j C_j = i D_j / (2 conj sigma).
    The sectional force per unit mode-j velocity, rho (a + i b/omega) f_j with strip theory,
    becomes rho [(a + i b/omega) f_j - sigma D_j] (with Im(a + i b/omega) = rho |sigma|^2).

    ``x`` (n,) stations (m), ``sigma`` (n,) complex, 0 at stations without a section, ``modes``
    (m, n) the f_j. Returns (q (m, n), D (m, n)).
    """
    sigma = np.asarray(sigma, dtype=complex)
    modes = np.atleast_2d(np.asarray(modes, dtype=float))
    L = interaction_matrix(x, K)
    has = np.abs(sigma) > 0
    r = np.where(has, sigma.imag / np.where(has, np.conj(sigma), 1.0), 0.0)
    q = np.linalg.solve(np.eye(sigma.size) + r[:, None] * L, (modes * sigma[None, :]).T).T
    return q, q @ L.T


# --------------------------------------------------------------------------------------------
# Sections of a hull
# --------------------------------------------------------------------------------------------
@dataclass
class SectionData:
    """Immersed section properties at the hull's stations (moving frame x, m from the CG station).

    Attributes: x (m), half_breadth b (m, at the local waterline), draught d (m, waterline to the
    lowest point), area (m^2), coefs (nsec, N): the conformal-map terms a_1, a_3, ... of each section
    (Lewis: N = 2), a1 and a3 (their first two), ms (the map scale M_s, m), ok (non-degenerate),
    mapping ("lewis" or "closefit"), fit_rms (m; rms distance of the close-fit contour to the
    offsets, NaN for Lewis), zq, yq, wq: quadrature of the exact immersed section for the
    Froude–Krylov integrals (depth below the waterline zq < 0, half breadth yq, weight wq in m).
    """

    x: np.ndarray
    half_breadth: np.ndarray
    draught: np.ndarray
    area: np.ndarray
    a1: np.ndarray
    a3: np.ndarray
    ms: np.ndarray
    ok: np.ndarray
    zq: np.ndarray
    yq: np.ndarray
    wq: np.ndarray
    coefs: np.ndarray | None = None
    mapping: str = "lewis"
    fit_rms: np.ndarray | None = None

    def __post_init__(self):
        if self.coefs is None:
            self.coefs = np.stack([self.a1, self.a3], axis=-1)
        if self.fit_rms is None:
            self.fit_rms = np.full(self.x.shape, np.nan)


SECTION_MAPPINGS = ("lewis", "closefit")


def section_contour(hull, i):
    """The immersed contour of station ``i`` of ``hull`` as (lateral, depth) arrays (m), from the
    waterline (b, 0) down to the keel on the centre plane (0, d): the offsets, piecewise linear in z."""
    z, y = hull.z, hull.half_breadth[i]
    t = float(hull.draught_at(hull.x[i : i + 1])[0])
    zz = np.concatenate([z[z < t], [t]])
    yy = np.interp(zz, z, y)
    pos = np.nonzero(yy > 0)[0]
    if pos.size == 0:
        return np.zeros(1), np.zeros(1)
    j0 = max(pos[0] - 1, 0)
    zz, yy = zz[j0:], yy[j0:]
    lat, dep = yy[::-1], t - zz[::-1]
    if lat[-1] > 0:  # a flat bottom: close the contour on the centre plane
        lat, dep = np.append(lat, 0.0), np.append(dep, dep[-1])
    return lat, dep


def section_data(hull, *, warn=True, nq=24, lcg=None, sections="lewis", n_terms=8) -> SectionData:
    """Section maps and Froude–Krylov quadrature for every station of ``hull`` (visor_mj.hull.Hull).

    ``sections="lewis"`` (default, as SCORES and VALC106): two-parameter Lewis forms from beam,
    draught and area (:func:`lewis_coefficients`). ``sections="closefit"``: the ``n_terms``-parameter
    close-fit map of each station's offsets (:func:`closefit_map`); a station where no admissible map
    is found keeps its Lewis form (with a :class:`LewisWarning`).
    """
    from .hull import section_properties

    mapping = str(sections).strip().lower() if isinstance(sections, str) else None
    if mapping not in SECTION_MAPPINGS:
        raise VisorInputError(f"sections must be one of {SECTION_MAPPINGS}, got {sections!r}")
    sp = section_properties(hull, nq=nq)
    a1, a3, ms, ok = lewis_coefficients(sp["half_breadth"], sp["draught"], sp["area"],
                                        warn=warn and mapping == "lewis")
    coefs = np.stack([a1, a3], axis=-1)
    rms = np.full(a1.shape, np.nan)
    if mapping == "closefit":
        idx = np.flatnonzero(ok)
        c, m, r = closefit_maps([section_contour(hull, i) for i in idx], n_terms)   # validates n_terms
        coefs = np.concatenate([coefs, np.zeros((a1.size, c.shape[1] - 2))], axis=1)
        fit = np.all(np.isfinite(c), axis=1)
        coefs[idx[fit]], ms[idx[fit]], rms[idx[fit]] = c[fit], m[fit], r[fit]
        fallback = idx[~fit]
        if fallback.size:
            a1f, a3f, msf, _ = lewis_coefficients(sp["half_breadth"][fallback], sp["draught"][fallback],
                                                  sp["area"][fallback], warn=False)
            coefs[fallback, 0], coefs[fallback, 1], coefs[fallback, 2:] = a1f, a3f, 0.0
            ms[fallback] = msf
            if warn:
                warnings.warn(f"close-fit sections: no admissible map for {len(fallback)} of {int(ok.sum())} "
                              f"sections; their Lewis forms are used", LewisWarning, stacklevel=2)
    return SectionData(
        x=sp["x"] - (hull.lcg_m if lcg is None else lcg),
        half_breadth=sp["half_breadth"],
        draught=sp["draught"],
        area=sp["area"],
        a1=coefs[:, 0].copy(),
        a3=coefs[:, 1].copy(),
        ms=ms,
        ok=ok,
        zq=sp["zq"],
        yq=sp["yq"],
        wq=sp["wq"],
        coefs=coefs,
        mapping=mapping,
        fit_rms=rms,
    )


# --------------------------------------------------------------------------------------------
# Strip theory
# --------------------------------------------------------------------------------------------
@dataclass
class RAOResult:
    """Heave and pitch response of a ship in regular waves (strip theory; ``formulation`` says which).

    Arrays have the shape of ``omega``. heave (m/m) and pitch (rad/m, bow up) are complex: their
    argument is the phase lag behind the wave crest at the moving-frame origin (VALC106 eq. 4),
    time dependence exp(-i omega_e t): xi = |R| a cos(-omega_e t + eps + arg R), so a positive
    argument is a response peaking arg R / omega_e after the crest. Coefficients are about the CG's
    station (moving frame): a33 (kg), b33 (kg/s), a35 / a53 (kg m), b35 / b53 (kg m/s), a55 (kg m^2),
    b55 (kg m^2/s); exciting force x3 (N per m of wave amplitude) and moment x5 (N m per m, bow-up
    positive), ``x3_fk`` / ``x5_fk`` their Froude–Krylov parts.
    """

    omega: np.ndarray
    omega_e: np.ndarray
    k: np.ndarray
    speed_mps: float
    heading_rad: float
    heave: np.ndarray
    pitch: np.ndarray
    a33: np.ndarray
    b33: np.ndarray
    a35: np.ndarray
    b35: np.ndarray
    a53: np.ndarray
    b53: np.ndarray
    a55: np.ndarray
    b55: np.ndarray
    x3: np.ndarray
    x5: np.ndarray
    x3_fk: np.ndarray
    x5_fk: np.ndarray
    mass_kg: float
    i55_kgm2: float
    c33: float
    c35: float
    c55: float
    formulation: str = "Salvesen-Tuck-Faltinsen (1970) with transom terms"
    meta: dict = field(default_factory=dict)

    @property
    def heave_amp(self):
        """|heave| (m/m)."""
        return np.abs(self.heave)

    @property
    def pitch_amp(self):
        """|pitch| (rad/m)."""
        return np.abs(self.pitch)


def _trapz_w(x):
    """Trapezoid weights for nodes x."""
    x = np.asarray(x, dtype=float)
    w = np.zeros_like(x)
    dx = np.diff(x)
    w[:-1] += dx / 2
    w[1:] += dx / 2
    return w


FORMULATIONS = ("stf", "ordinary")


def raos(hull, omega, speed_mps=0.0, heading_rad=math.pi, *, g=G, transom_terms=True,
         n_multipoles=10, warn=True, formulation="stf", sections="lewis", n_terms=8, unified=False) -> RAOResult:
    """Heave and pitch RAOs of ``hull`` in regular deep-water waves by linear strip theory.

    Two formulations of the forward-speed terms (VALC106 §2.3, §3.2); they share the Lewis /
    Ursell–Tasai 2-D coefficients a(x) = M'(x), b(x) = N'(x) at the encounter frequency, the
    Froude–Krylov force and the zero-speed 2-D diffraction force, so that **at V = 0 they give
    identical results**:

    * ``"stf"`` (default): Salvesen, Tuck & Faltinsen (1970), Trans. SNAME 78, 250–287.
    * ``"ordinary"``: the "ordinary" strip theory of Korvin-Kroukovsky & Jacobs (1957), Trans.
      SNAME 65, 590–632, in the form of Gerritsma & Beukelman (1967), Int. Shipbuilding Progress
      14(156), 319–337, as written in Journée & Adegeest (2003), "Theoretical Manual of Strip
      Theory Program SEAWAY for Windows", TU Delft Ship Hydromechanics Lab. Report 1370, chapter
      on strip theory methods ("ordinary strip theory"). This is, to our knowledge, the theory of
      program SCORES (Raff 1972, SSC-230) used by VALC106: speed terms in dM'/dx form and exciting
      forces from the relative motion of the water.

    Parameters
    ----------
    hull : visor_mj.hull.Hull
    omega : array_like
        Wave (absolute) frequencies, rad/s, > 0.
    speed_mps : float
        Ship speed V, m/s (>= 0).
    heading_rad : float
        Wave propagation direction relative to +x (pi = head seas).
    transom_terms : bool
        Include the aft-end (transom) terms; they vanish for hulls with a pointed stern. In
        "ordinary" this means that the jump of M' to zero behind the aft-end station is left out of
        the integrals of dM'/dx (flow separation at the transom), as in STF; the jump at the bow is
        always included.
    formulation : "stf" | "ordinary"
        Speed terms and exciting force, see above and the Notes.
    sections : "lewis" | "closefit" | SectionData
        The 2-D section shapes of the radiation and diffraction problems (the Froude–Krylov force
        always uses the exact offsets). "lewis" (default): two-parameter Lewis forms, as SCORES
        and VALC106. "closefit": an ``n_terms``-parameter conformal map fitted to each station's
        offsets (:func:`closefit_map`), which follows bulbous, hollow or chined sections that a
        Lewis form (beam, draught and area only) cannot. A :class:`SectionData` from
        :func:`section_data` (with ``lcg=hydrostatics(hull).lcg_m``) is used as it is, which saves
        the fit on repeated calls.
    n_terms : int
        Map terms of the close-fit sections (2..30; default 8).
    unified : bool
        Zero speed only. Add the 3-D interaction of the sections that strip theory leaves out, by
        the unified slender-body theory of Newman (1978) (:func:`unified_radiation`): the added
        mass and damping coefficients, and the diffraction force through the same inner
        solutions (Green's reciprocity, as for h(x) below, with the unified heave and pitch
        potentials). It matters at long waves: for the Estonia hull at lambda/Lpp = 1 it raises
        A33 by 6 % and A55 by 23 % and lowers |X5| by 26 %, towards capytaine's 3-D BEM. A speed
        > 0 raises VisorInputError (the forward-speed interaction kernel is not implemented).

    Returns
    -------
    RAOResult
        Complex heave (m/m) and pitch (rad/m, bow up) at omega_e = omega - k V cos(mu) (VALC106 eq. 2),
        referred to the wave crest at the origin (VALC106 eq. 4), exp(-i omega_e t).

    Notes
    -----
    Equations of motion (bow-up pitch xi5, vertical displacement xi3 + x xi5). In the coefficients
    w = |omega_e|; a, b are the sectional a33, b33 at |omega_e|; int means int over the stations dx.
    sum_k [-omega_e^2 (M_jk + A_jk) - i omega_e B_jk + C_jk] xi_k = X_j, with the STF coefficients
    (signs for bow-up pitch, x_A the aft end, superscript 0 the zero-speed integrals):
    A33 = int a - V/w^2 b_A;  B33 = int b + V a_A;
    A35 = int x a + V/w^2 B33^0 - V/w^2 x_A b_A + V^2/w^2 a_A;  B35 = int x b - V A33^0 + V x_A a_A - V^2/w^2 b_A;
    A53 = int x a - V/w^2 B33^0 - V/w^2 x_A b_A;  B53 = int x b + V A33^0 + V x_A a_A;
    A55 = int x^2 a + V^2/w^2 A33^0 - V/w^2 x_A^2 b_A + V^2/w^2 x_A a_A;
    B55 = int x^2 b + V^2/w^2 B33^0 + V x_A^2 a_A + V^2/w^2 x_A b_A.
    Excitation per unit wave amplitude: f(x) = FK + h(x);
    X3 = int f + i V/w_e h_A;  X5 = int x f + i V/w_e (int h + x_A h_A).

    **Ordinary strip theory** (Gerritsma & Beukelman 1967; Journée & Adegeest 2003). In a plane
    fixed in space the hull section at x moves vertically with z_h = xi3 + x xi5 and
    D/Dt = d/dt - V d/dx, so Dz_h/Dt = xi3' + x xi5' - V xi5 (cf. VALC106 eq. 6). The sectional
    hydromechanic force is  f_H = -D/Dt[M' Dz_h/Dt] - N' Dz_h/Dt - rho g 2b z_h
    = -M'(xi3'' + x xi5'' - 2V xi5') - (N' - V dM'/dx)(xi3' + x xi5' - V xi5) - rho g 2b z_h.
    The dM'/dx integrals are taken by parts, I[q] = int_A^F (dM'/dx) q dx = -E a_A q(x_A)
    - int M' q' dx (E = 1 with transom terms: the jump of M' at the transom is excluded, the one
    at the bow included). The speed-dependent restoring terms (coefficients of xi5) are folded into
    the added masses as A_jk -= C_jk^V / w_e^2, as STF does, so that the same
    [-w_e^2 (M + A) - i w_e B + C] xi = X is solved with the hydrostatic C:
    A33 = int a;  B33 = int b + E V a_A;
    A35 = int x a + V/w^2 B33^0 + E V^2/w^2 a_A;  B35 = int x b - V A33^0 + E V x_A a_A;
    A53 = int x a;  B53 = int x b + V A33^0 + E V x_A a_A;
    A55 = int x^2 a + V/w^2 int x b + V^2/w^2 A33^0 + E V^2/w^2 x_A a_A;  B55 = int x^2 b + E V x_A^2 a_A.
    Exciting force: the relative-motion form (G&B 1967 eq. for the wave force; SEAWAY "ordinary"),
    f_W = FK + M' Dw*/Dt + (N' - V dM'/dx) w*,  with Dw*/Dt = -i w w* (here w = omega, the wave frequency:
    the water's orbital motion seen in a fixed plane), FK the Froude–Krylov force of the exact
    section (the "Smith correction", identical to STF), and w*(x) the equivalent vertical orbital
    velocity of the incident wave, here its average over the section weighted by the 2-D heave
    radiation potential psi3 (the Haskind relation):
    w* = int_C psi3 dphi_I/dn dl / int_C psi3 n3 dl = -i w e^{i k x cos mu} ID / ID0,
    which -> -i w zeta e^{-k T*} for long waves and makes (N' - i w M') w* equal the 2-D
    diffraction force h(x) at V = 0 exactly. Hence
    X3 = int FK + int (b - i w a) w* dx - V I[w*];  X5 = int x FK + int x (b - i w a) w* dx - V I[x w*].
    Sections without a Lewis form (zero beam or draught) take w*/(-i w e^{ikx cos mu}) of the
    nearest valid sections (linear interpolation in x); their a = b = 0.
    """
    from .hull import hydrostatics

    om = np.atleast_1d(np.asarray(omega, dtype=float))
    if om.size == 0 or not np.all(np.isfinite(om)) or np.any(om <= 0):
        raise VisorInputError("omega must be finite and > 0 (rad/s)")
    V = float(speed_mps)
    if not math.isfinite(V) or V < 0:
        raise VisorInputError(f"speed_mps must be finite and >= 0, got {speed_mps!r}")
    mu = float(heading_rad)
    if not math.isfinite(mu):
        raise VisorInputError(f"heading_rad must be finite, got {heading_rad!r}")
    form = str(formulation).strip().lower() if isinstance(formulation, str) else None
    if form not in FORMULATIONS:
        raise VisorInputError(f"formulation must be one of {FORMULATIONS}, got {formulation!r}")
    if not isinstance(unified, (bool, np.bool_)):
        raise VisorInputError(f"unified must be True or False, got {unified!r}")
    unified = bool(unified)
    if unified and V > 0:
        raise VisorInputError(f"unified theory is implemented at zero speed only, got speed_mps={V:g}")
    shape = om.shape
    om = om.ravel()
    rho = hull.rho
    k = om**2 / g
    we = om - k * V * math.cos(mu)
    wabs = np.maximum(np.abs(we), 1e-3)  # following seas: |omega_e| for the 2-D problems
    hs = hydrostatics(hull)
    if isinstance(sections, SectionData):
        sec = sections
        if sec.x.shape != hull.x.shape or not np.allclose(sec.x, hull.x - hs.lcg_m):
            raise VisorInputError("sections: this SectionData belongs to another hull or LCG "
                                  "(make it with section_data(hull, lcg=hydrostatics(hull).lcg_m))")
    else:
        sec = section_data(hull, warn=warn, lcg=hs.lcg_m, sections=sections, n_terms=n_terms)
    x = sec.x
    wx = _trapz_w(x)
    # ---- 2-D coefficients (nsec, nw)
    a2, b2, (th, psi3, xc, yc), sig2 = conformal_heave_coefficients(
        sec.coefs[:, None, :], sec.ms[:, None], wabs[None, :], rho=rho, g=g,
        n_multipoles=n_multipoles, return_potential=True, return_source=True,
    )
    # ---- diffraction (STF): h = i w_e rho phi_I0 k int_C psi3 e^{kz}[n3 cos(k y s) - n2 sin(k y s)] dl
    N = th.size
    dth = (np.pi / 2) / N
    xp, yp = _contour_derivatives(sec.coefs[:, None, :], sec.ms[:, None], th)  # dx/dtheta (lateral), d(depth)/dtheta
    kk = k[None, :, None]
    smu = math.sin(mu)
    ang = kk * xc * smu
    # omega_e < 0 (following seas): the outgoing 2-D solution of exp(-i omega_e t) is the conjugate
    psi3 = np.where((we < 0)[None, :, None], np.conj(psi3), psi3)
    dphi_dn = np.exp(-kk * yc) * (xp * np.cos(ang) - yp * np.sin(ang))   # incident-wave normal velocity weight
    ID = 2 * np.sum(psi3 * dphi_dn, axis=-1) * dth
    # per unit wave amplitude: h(x) = (w_e / w) rho g k ID e^{i k x cos mu}
    phase_x = np.exp(1j * k[None, :] * x[:, None] * math.cos(mu))
    h = (we / om)[None, :] * rho * g * k[None, :] * ID * phase_x
    # ---- Froude–Krylov from the exact sections
    # -int_C e^{kz} cos(k y s) n3 dl = lid - k int int e^{kz} cos(k y s) dA
    kq = k[None, :, None]
    zq, yq, wq = sec.zq[:, None, :], sec.yq[:, None, :], sec.wq[:, None, :]
    if abs(smu) > 1e-9:
        ks = kq * smu
        lat = 2 * np.sin(ks * yq) / ks
        lid = 2 * np.sin(k[None, :] * smu * sec.half_breadth[:, None]) / (k[None, :] * smu)
    else:
        lat = 2 * yq
        lid = 2 * sec.half_breadth[:, None] * np.ones_like(k)[None, :]
    fk_int = lid - k[None, :] * np.sum(np.exp(kq * zq) * lat * wq, axis=-1)
    fk = rho * g * fk_int * phase_x
    # ---- integrals over the length
    A0 = wx @ a2
    B0 = wx @ b2
    Ax = (wx * x) @ a2
    Bx = (wx * x) @ b2
    Axx = (wx * x * x) @ a2
    Bxx = (wx * x * x) @ b2
    iA = int(np.argmin(x))  # aft-end station
    if transom_terms and sec.ok[iA]:
        aA, bA, hA, xA = a2[iA], b2[iA], h[iA], x[iA]
    else:
        aA = bA = np.zeros_like(om)
        hA = np.zeros_like(om, dtype=complex)
        xA = x[iA]
    w2 = wabs**2
    if form == "stf":
        A33 = A0 - V / w2 * bA
        B33 = B0 + V * aA
        A35 = Ax + V / w2 * B0 - V / w2 * xA * bA + V**2 / w2 * aA
        B35 = Bx - V * A0 + V * xA * aA - V**2 / w2 * bA
        A53 = Ax - V / w2 * B0 - V / w2 * xA * bA
        B53 = Bx + V * A0 + V * xA * aA
        A55 = Axx + V**2 / w2 * A0 - V / w2 * xA**2 * bA + V**2 / w2 * xA * aA
        B55 = Bxx + V**2 / w2 * B0 + V * xA**2 * aA + V**2 / w2 * xA * bA
        f = fk + h
        iv = 1j * V / np.where(we < 0, -wabs, wabs)
        X3 = wx @ f + iv * hA
        X5 = (wx * x) @ f + iv * (wx @ h + xA * hA)
    else:
        # ordinary strip theory (Gerritsma & Beukelman 1967), see the Notes
        A33 = A0
        B33 = B0 + V * aA
        A35 = Ax + V / w2 * B0 + V**2 / w2 * aA
        B35 = Bx - V * A0 + V * xA * aA
        A53 = Ax.copy()
        B53 = Bx + V * A0 + V * xA * aA
        A55 = Axx + V / w2 * Bx + V**2 / w2 * A0 + V**2 / w2 * xA * aA
        B55 = Bxx + V * xA**2 * aA
        # equivalent orbital velocity w* = -i w e^{ikx cos mu} ID/ID0 (psi3-weighted, Haskind)
        ID0 = 2 * np.sum(psi3 * xp, axis=-1) * dth
        okw = sec.ok[:, None] & (np.abs(ID0) > 0)
        kap = np.where(okw, ID / np.where(okw, ID0, 1.0), 0.0)
        okx = sec.ok & np.all(okw, axis=1)
        if np.any(okx) and not np.all(okx):
            fill = np.empty_like(kap)
            for j in range(kap.shape[1]):
                fill[:, j] = (np.interp(x, x[okx], kap[okx, j].real)
                              + 1j * np.interp(x, x[okx], kap[okx, j].imag))
            kap = np.where(okx[:, None], kap, fill)
        cmu = math.cos(mu)
        ws = (-1j * om)[None, :] * kap * phase_x  # w*(x), m/s per m of wave amplitude
        dws = (-1j * om)[None, :] * phase_x * (np.gradient(kap, x, axis=0) + 1j * k[None, :] * cmu * kap)
        E = 1.0 if (transom_terms and sec.ok[iA]) else 0.0
        # I[q] = int (dM'/dx) q dx = -E a_A q(x_A) - int M' q' dx
        I_w = -E * a2[iA] * ws[iA] - wx @ (a2 * dws)
        I_xw = -E * a2[iA] * x[iA] * ws[iA] - wx @ (a2 * (ws + x[:, None] * dws))
        fd = (b2 - 1j * om[None, :] * a2) * ws
        f = fk + fd
        X3 = wx @ f - V * I_w
        X5 = (wx * x) @ f - V * I_xw
    if unified:
        # Newman (1978): the 3-D interaction (V = 0 here, so w_e = omega and both formulations agree)
        IDc = 2 * np.sum(np.conj(psi3) * dphi_dn, axis=-1) * dth
        dh = rho * g * k[None, :] * (ID - IDc) * phase_x   # h[psi] - h[conj psi]
        modes = np.stack([np.ones_like(x), x])
        has = np.abs(sig2) > 0
        dZ = np.zeros((2, 2, om.size), dtype=complex)
        dX = np.zeros((2, om.size), dtype=complex)
        for j in range(om.size):
            _, D = unified_radiation(x, sig2[:, j], k[j], modes)
            dZ[:, :, j] = -rho * np.einsum("x,ax,x,bx->ab", wx, modes, sig2[:, j], D)
            Cj = np.where(has[:, j], 1j * D / (2 * np.where(has[:, j], np.conj(sig2[:, j]), 1.0)), 0.0)
            dX[:, j] = (Cj * dh[:, j]) @ wx
        A33, B33 = A33 + dZ[0, 0].real, B33 + om * dZ[0, 0].imag
        A35, B35 = A35 + dZ[0, 1].real, B35 + om * dZ[0, 1].imag
        A53, B53 = A53 + dZ[1, 0].real, B53 + om * dZ[1, 0].imag
        A55, B55 = A55 + dZ[1, 1].real, B55 + om * dZ[1, 1].imag
        X3, X5 = X3 + dX[0], X5 + dX[1]
    X3fk = wx @ fk
    X5fk = (wx * x) @ fk
    mass = hs.displacement_kg
    i55 = mass * hull.kyy**2
    c33, c35, c55 = hs.c33, hs.c35, hs.c55
    # ---- solve the 2x2 system per frequency (exp(-i w t): -w^2 (M+A) - i w B + C)
    wv = we
    m11 = -wv**2 * (mass + A33) - 1j * wv * B33 + c33
    m12 = -wv**2 * A35 - 1j * wv * B35 + c35
    m21 = -wv**2 * A53 - 1j * wv * B53 + c35
    m22 = -wv**2 * (i55 + A55) - 1j * wv * B55 + c55
    det = m11 * m22 - m12 * m21
    xi3 = (X3 * m22 - m12 * X5) / det
    xi5 = (m11 * X5 - m21 * X3) / det
    rs = lambda v: np.reshape(v, shape)
    return RAOResult(
        omega=rs(om), omega_e=rs(we), k=rs(k), speed_mps=V, heading_rad=mu,
        heave=rs(xi3), pitch=rs(xi5),
        a33=rs(A33), b33=rs(B33), a35=rs(A35), b35=rs(B35), a53=rs(A53), b53=rs(B53),
        a55=rs(A55), b55=rs(B55), x3=rs(X3), x5=rs(X5), x3_fk=rs(X3fk), x5_fk=rs(X5fk),
        mass_kg=mass, i55_kgm2=i55, c33=c33, c35=c35, c55=c55,
        formulation=(("Salvesen-Tuck-Faltinsen (1970)" if form == "stf" else
                      "ordinary strip theory (Korvin-Kroukovsky & Jacobs 1957; Gerritsma & Beukelman 1967)")
                     + (" with transom terms" if transom_terms else "")
                     + (" and the unified-theory 3-D interaction (Newman 1978)" if unified else "")),
        meta={"n_sections": int(sec.ok.sum()), "n_multipoles": n_multipoles, "formulation": form,
              "sections": sec.mapping, "n_terms": int(sec.coefs.shape[-1]), "unified": unified},
    )


_ESTONIA = {}


def estonia_raos(omega, speed_mps=0.0, heading_rad=math.pi, **kw) -> RAOResult:
    """:func:`raos` of the shipped MV Estonia hull (``models/estonia/estonia.toml``, loaded once)."""
    from .hull import load_offsets
    from .paths import ESTONIA_DIR

    path = ESTONIA_DIR / "estonia.toml"
    if path not in _ESTONIA:
        _ESTONIA[path] = load_offsets(path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LewisWarning)  # 18 clamped bulb/transom sections, documented
        return raos(_ESTONIA[path], omega, speed_mps, heading_rad, **kw)
