"""Unified slender-body theory (Newman 1978): the 3-D interaction of the sections, at zero speed.

This module owns the unified theory of the strip theory's radiation and diffraction: the inner
2-D solutions matched to a line of 3-D free-surface sources along the waterline. Newman (1978),
"The theory of ship motions", Adv. Appl. Mech. 18, 221–283, §VI; Newman & Sclavounos (1980), "The
unified theory of ship motions", 13th ONR Symp. Naval Hydrodynamics. The Fourier symbol of the
interaction (:func:`unified_lambda`), its regular kernel in real space (:func:`unified_kernel`),
the interaction matrix of the stations (:func:`interaction_matrix`), the matched source strengths
(:func:`unified_radiation`) and the resulting change of the added mass, damping and diffraction
force of a strip-theory solution (:func:`interaction`, used by ``raos(..., unified=True)``).
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import VisorInputError
from .terms import Coefficients, StripTerms

__all__ = ["unified_lambda", "unified_kernel", "interaction_matrix", "unified_radiation", "interaction"]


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
    [x_0, x_n-1] (D has the unit of q: m per unit velocity in :func:`raos`). In real space
    (verified against the Fourier integral in the tests):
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


def interaction(t: StripTerms) -> Coefficients:
    """The 3-D interaction terms to add to a zero-speed strip-theory solution (so w_e = omega, and
    both formulations agree): the unified-theory change of the added mass, damping and exciting
    force, through the same inner solutions (Green's reciprocity, as for the diffraction force h(x))."""
    x, wx, om, k, rho = t.x, t.wx, t.omega, t.k, t.rho
    sig2 = t.sigma
    IDc = 2 * np.sum(np.conj(t.psi3) * t.dphi_dn, axis=-1) * t.dth
    dh = rho * t.g * k[None, :] * (t.ID - IDc) * t.phase_x   # h[psi] - h[conj psi]
    modes = np.stack([np.ones_like(x), x])
    has = np.abs(sig2) > 0
    dZ = np.zeros((2, 2, om.size), dtype=complex)
    dX = np.zeros((2, om.size), dtype=complex)
    for j in range(om.size):
        _, D = unified_radiation(x, sig2[:, j], k[j], modes)
        dZ[:, :, j] = -rho * np.einsum("x,ax,x,bx->ab", wx, modes, sig2[:, j], D)
        Cj = np.where(has[:, j], 1j * D / (2 * np.where(has[:, j], np.conj(sig2[:, j]), 1.0)), 0.0)
        dX[:, j] = (Cj * dh[:, j]) @ wx
    return Coefficients(a33=dZ[0, 0].real, b33=om * dZ[0, 0].imag, a35=dZ[0, 1].real, b35=om * dZ[0, 1].imag,
                        a53=dZ[1, 0].real, b53=om * dZ[1, 0].imag, a55=dZ[1, 1].real, b55=om * dZ[1, 1].imag,
                        x3=dX[0], x5=dX[1])
