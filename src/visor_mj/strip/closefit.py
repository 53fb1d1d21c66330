"""Conformal maps of sections with N terms, and their close fit to a station's offsets.

This module owns the N-parameter maps x + i y = M_s (zeta + sum_n a_(2n-1) zeta^-(2n-1)) of the
strip theory's sections (Lewis: N = 2): their contour and its derivatives
(:func:`conformal_contour`), immersed area (:func:`conformal_area`), rigid-wall added mass
(:func:`conformal_added_mass_infinite`) and admissibility (:func:`conformal_admissible`), and the
close-fit maps of von Kerczek & Tuck (1969) fitted to the offsets of each station
(:func:`closefit_maps`, :func:`closefit_map`), which follow shapes a Lewis form cannot.
"""
from __future__ import annotations

import numpy as np

from ..errors import VisorInputError

__all__ = ["conformal_contour", "conformal_area", "conformal_added_mass_infinite", "conformal_admissible",
           "closefit_maps", "closefit_map"]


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
    higher = np.sum(k[1:] * c[..., 1:] ** 2, axis=-1)
    return rho * np.pi / 2 * np.asarray(ms, float) ** 2 * ((1 + c[..., 0]) ** 2 + higher)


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
        du, dv = np.einsum("spi,si->sp", cb, p) - u, np.einsum("spi,si->sp", sb, p) - v
        err = np.sqrt(np.mean(du ** 2 + dv ** 2, axis=1))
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


def _contour_derivatives(coefs, ms, th):
    """dx/dtheta (lateral) and dy/dtheta (depth) of :func:`conformal_contour`, shape (..., n)."""
    c = np.asarray(coefs, dtype=float)
    k = _odd(c.shape[-1])
    kth = k[:, None] * th[None, :]
    ms = np.asarray(ms, dtype=float)[..., None]
    xp = -ms * (np.sin(th) + np.einsum("...k,kn->...n", c * k, np.sin(kth)))
    yp = ms * (np.cos(th) - np.einsum("...k,kn->...n", c * k, np.cos(kth)))
    return xp, yp
