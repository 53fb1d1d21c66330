"""The sectional terms that every strip-theory formulation shares, at the frequencies of one call.

This module owns :class:`StripTerms`, made by :func:`strip_terms` from a hull's sections
(:class:`visor_mj.strip.sections.SectionData`): the 2-D added mass a = M'(x) and damping b = N'(x)
of each section at |omega_e| (Ursell–Tasai, :mod:`visor_mj.strip.ursell_tasai`), the 2-D radiation
potential psi3 on the contour and the STF diffraction force h(x) made from it by Green's
reciprocity, h(x) = i omega_e rho * int_C psi3 d(phi_I)/dn dl, the Froude–Krylov force of the
exact sections, their integrals over the length and their values at the aft end. It also owns the
result of a formulation, :class:`Coefficients` (added mass, damping and exciting force of heave
and pitch), which :mod:`visor_mj.strip.stf`, :mod:`visor_mj.strip.ordinary` and
:mod:`visor_mj.strip.unified` make and :mod:`visor_mj.strip.solve` solves.

Shapes: (nsec,) along the stations, (nw,) over the frequencies, (nsec, nw) per section and
frequency, (nsec, nw, P) on the P contour points of each section.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from .closefit import _contour_derivatives
from .sections import SectionData
from .ursell_tasai import conformal_heave_coefficients

__all__ = ["StripTerms", "Coefficients", "strip_terms", "trapz_weights"]


def trapz_weights(x):
    """Trapezoid weights for nodes x."""
    x = np.asarray(x, dtype=float)
    w = np.zeros_like(x)
    dx = np.diff(x)
    w[:-1] += dx / 2
    w[1:] += dx / 2
    return w


@dataclass
class Coefficients:
    """Heave and pitch added mass, damping (about the CG's station) and exciting force of one
    formulation, arrays over the frequencies: a33 (kg), b33 (kg/s), a35 / a53 (kg m), b35 / b53
    (kg m/s), a55 (kg m^2), b55 (kg m^2/s); x3 (N per m of wave amplitude), x5 (N m per m, bow up).

    ``a + b`` adds the fields one by one (the unified theory's 3-D interaction is such a term).
    """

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

    def __add__(self, other: Coefficients) -> Coefficients:
        return Coefficients(**{f.name: getattr(self, f.name) + getattr(other, f.name) for f in fields(Coefficients)})


@dataclass
class StripTerms:
    """The sectional terms of :func:`strip_terms` (moving frame x, m from the CG's station).

    The frequencies: ``omega`` (rad/s, the wave's), ``k`` (rad/m), ``omega_e`` (encounter, rad/s)
    and ``wabs`` = max(|omega_e|, 1e-3), the frequency of the 2-D problems. ``speed`` (m/s),
    ``heading`` (rad), ``rho`` (kg/m^3), ``g`` (m/s^2).
    """

    #: stations (nsec,), m, and their trapezoid weights (m)
    x: np.ndarray
    wx: np.ndarray
    #: frequencies (nw,)
    omega: np.ndarray
    k: np.ndarray
    omega_e: np.ndarray
    wabs: np.ndarray
    speed: float
    heading: float
    rho: float
    g: float
    #: non-degenerate sections (nsec,) and the index of the aft-end station
    ok: np.ndarray
    i_aft: int
    #: the transom terms are included (asked for, and the aft-end section is not degenerate)
    transom: bool
    #: sectional added mass a = M' (kg/m) and damping b = N' (kg/m/s) at wabs, (nsec, nw)
    a2: np.ndarray
    b2: np.ndarray
    #: far-field source strength of the 2-D heave potential (m, complex), (nsec, nw)
    sigma: np.ndarray
    #: 2-D heave radiation potential per unit upward velocity on the contour (nsec, nw, P), conjugated
    #: where omega_e < 0; the contour's dx/dtheta (lateral), (nsec, 1, P); the theta step
    psi3: np.ndarray
    xp: np.ndarray
    dth: float
    #: the incident wave's normal-velocity weight on the contour (nsec, nw, P) and the reciprocity
    #: integral ID = int_C psi3 dphi_I/dn dl (nsec, nw)
    dphi_dn: np.ndarray
    ID: np.ndarray
    #: e^{i k x cos mu} (nsec, nw); diffraction force h and Froude–Krylov force fk per unit wave
    #: amplitude (N/m per m), (nsec, nw)
    phase_x: np.ndarray
    h: np.ndarray
    fk: np.ndarray
    #: the integrals over the length (nw,): int a, int b, int x a, int x b, int x^2 a, int x^2 b
    A0: np.ndarray
    B0: np.ndarray
    Ax: np.ndarray
    Bx: np.ndarray
    Axx: np.ndarray
    Bxx: np.ndarray
    #: a, b, h at the aft end (zero without the transom terms) and the aft end's x (m)
    aA: np.ndarray
    bA: np.ndarray
    hA: np.ndarray
    xA: float


def _diffraction(sec: SectionData, k, we, om, mu, rho, g, th, psi3, xc, yc, x):
    """The STF diffraction terms: (psi3 for exp(-i omega_e t), xp, dth, dphi_dn, ID, phase_x, h)."""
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
    return psi3, xp, dth, dphi_dn, ID, phase_x, h


def _froude_krylov(sec: SectionData, k, mu, rho, g, phase_x):
    """Froude–Krylov force of the exact sections per unit wave amplitude, (nsec, nw)."""
    # -int_C e^{kz} cos(k y s) n3 dl = lid - k int int e^{kz} cos(k y s) dA
    smu = math.sin(mu)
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
    return rho * g * fk_int * phase_x


def strip_terms(sec: SectionData, om, speed: float, heading: float, *, rho: float, g: float,
                n_multipoles: int = 10, transom_terms: bool = True) -> StripTerms:
    """The shared terms of the sections ``sec`` at the wave frequencies ``om`` (1-D, rad/s, > 0)."""
    V, mu = speed, heading
    k = om**2 / g
    we = om - k * V * math.cos(mu)
    wabs = np.maximum(np.abs(we), 1e-3)  # following seas: |omega_e| for the 2-D problems
    x = sec.x
    wx = trapz_weights(x)
    # ---- 2-D coefficients (nsec, nw)
    a2, b2, (th, psi3, xc, yc), sig2 = conformal_heave_coefficients(
        sec.coefs[:, None, :], sec.ms[:, None], wabs[None, :], rho=rho, g=g,
        n_multipoles=n_multipoles, return_potential=True, return_source=True,
    )
    psi3, xp, dth, dphi_dn, ID, phase_x, h = _diffraction(sec, k, we, om, mu, rho, g, th, psi3, xc, yc, x)
    fk = _froude_krylov(sec, k, mu, rho, g, phase_x)
    iA = int(np.argmin(x))  # aft-end station
    transom = bool(transom_terms and sec.ok[iA])
    if transom:
        aA, bA, hA, xA = a2[iA], b2[iA], h[iA], x[iA]
    else:
        aA = bA = np.zeros_like(om)
        hA = np.zeros_like(om, dtype=complex)
        xA = x[iA]
    return StripTerms(
        x=x, wx=wx, omega=om, k=k, omega_e=we, wabs=wabs, speed=V, heading=mu, rho=rho, g=g,
        ok=sec.ok, i_aft=iA, transom=transom, a2=a2, b2=b2, sigma=sig2, psi3=psi3, xp=xp, dth=dth,
        dphi_dn=dphi_dn, ID=ID, phase_x=phase_x, h=h, fk=fk,
        A0=wx @ a2, B0=wx @ b2, Ax=(wx * x) @ a2, Bx=(wx * x) @ b2, Axx=(wx * x * x) @ a2, Bxx=(wx * x * x) @ b2,
        aA=aA, bA=bA, hA=hA, xA=xA,
    )
