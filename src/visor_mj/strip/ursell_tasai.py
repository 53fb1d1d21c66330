"""Ursell–Tasai: the 2-D heave radiation problem of a mapped section, by multipoles.

This module owns the sectional added mass a33 and damping b33 of the strip theory and the 2-D
radiation potential on the contour that the diffraction force is made from. The heave radiation
potential of a mapped section is a pulsating free-surface source (Ursell 1949, in closed form with
the exponential integral E1) plus the wave-free multipoles
e^{-2m alpha} cos 2m theta - K M_s [ e^{-(2m-1) alpha} sin(2m-1) theta/(2m-1)
    - a1 e^{-(2m+1) alpha} sin(2m+1) theta/(2m+1) - 3 a3 e^{-(2m+3) alpha} sin(2m+3) theta/(2m+3) ]
(Tasai 1959 for Lewis forms; for N-term maps the bracket carries
- sum_n (2n-1) a_(2n-1) e^{-(2m+2n-1) alpha} sin(2m+2n-1) theta/(2m+2n-1)), fitted to the body
condition on the stream function by least squares (:func:`_ut_solve`). Added mass and damping per
unit length come from the pressure integral (:func:`conformal_heave_coefficients`,
:func:`lewis_heave_coefficients`, :func:`semicircle_heave_coefficients`); the far-field wave gives
an independent check of the damping (:func:`radiated_wave_damping`).
"""
from __future__ import annotations

import numpy as np
from scipy.special import exp1

from ..constants import G
from .closefit import _contour_derivatives, _odd, conformal_contour

__all__ = ["conformal_heave_coefficients", "lewis_heave_coefficients", "semicircle_heave_coefficients",
           "radiated_wave_damping"]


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
