"""Ordinary strip theory: Korvin-Kroukovsky & Jacobs (1957) in the form of Gerritsma & Beukelman (1967).

This module owns the "ordinary" formulation (Journée & Adegeest 2003, "Theoretical Manual of Strip
Theory Program SEAWAY for Windows", TU Delft report 1370), to our knowledge the theory of SCORES
(Raff 1972) used by VALC106: the speed terms in dM'/dx form and the relative-motion exciting force
(:func:`coefficients`, from the shared :class:`visor_mj.strip.terms.StripTerms`), and the
equivalent orbital velocity w* of the incident wave at each section (:func:`orbital_velocity`).
It agrees exactly with STF (:mod:`visor_mj.strip.stf`) at zero speed.

In a plane fixed in space the hull section at x moves vertically with z_h = xi3 + x xi5 and
D/Dt = d/dt - V d/dx, so Dz_h/Dt = xi3' + x xi5' - V xi5 (cf. VALC106 eq. 6). The sectional
hydromechanic force is  f_H = -D/Dt[M' Dz_h/Dt] - N' Dz_h/Dt - rho g 2b z_h
= -M'(xi3'' + x xi5'' - 2V xi5') - (N' - V dM'/dx)(xi3' + x xi5' - V xi5) - rho g 2b z_h.
The dM'/dx integrals are taken by parts, I[q] = int_A^F (dM'/dx) q dx = -E a_A q(x_A)
- int M' q' dx (E = 1 with transom terms: the jump of M' at the transom is excluded, the one
at the bow included). The speed-dependent restoring terms (coefficients of xi5) are folded into
the added masses as A_jk -= C_jk^V / w_e^2, as STF does, so that the same
[-w_e^2 (M + A) - i w_e B + C] xi = X is solved with the hydrostatic C (w = |omega_e|):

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
from __future__ import annotations

import math

import numpy as np

from .terms import Coefficients, StripTerms

__all__ = ["coefficients", "orbital_velocity"]


def orbital_velocity(t: StripTerms) -> tuple[np.ndarray, np.ndarray]:
    """w*(x) and its derivative Dw*/dx along the ship (m/s and 1/s per m of wave amplitude, (nsec, nw)):
    the equivalent orbital velocity w* = -i w e^{ikx cos mu} ID/ID0 (psi3-weighted, Haskind)."""
    x, om, k = t.x, t.omega, t.k
    ID0 = 2 * np.sum(t.psi3 * t.xp, axis=-1) * t.dth
    okw = t.ok[:, None] & (np.abs(ID0) > 0)
    kap = np.where(okw, t.ID / np.where(okw, ID0, 1.0), 0.0)
    okx = t.ok & np.all(okw, axis=1)
    if np.any(okx) and not np.all(okx):
        fill = np.empty_like(kap)
        for j in range(kap.shape[1]):
            fill[:, j] = (np.interp(x, x[okx], kap[okx, j].real)
                          + 1j * np.interp(x, x[okx], kap[okx, j].imag))
        kap = np.where(okx[:, None], kap, fill)
    cmu = math.cos(t.heading)
    ws = (-1j * om)[None, :] * kap * t.phase_x  # w*(x), m/s per m of wave amplitude
    dws = (-1j * om)[None, :] * t.phase_x * (np.gradient(kap, x, axis=0) + 1j * k[None, :] * cmu * kap)
    return ws, dws


def coefficients(t: StripTerms) -> Coefficients:
    """Added mass, damping and exciting force of heave and pitch by ordinary strip theory (module docstring)."""
    V, w2 = t.speed, t.wabs**2
    A0, B0, Ax, Bx, Axx, Bxx = t.A0, t.B0, t.Ax, t.Bx, t.Axx, t.Bxx
    aA, xA = t.aA, t.xA
    A33 = A0
    B33 = B0 + V * aA
    A35 = Ax + V / w2 * B0 + V**2 / w2 * aA
    B35 = Bx - V * A0 + V * xA * aA
    A53 = Ax.copy()
    B53 = Bx + V * A0 + V * xA * aA
    A55 = Axx + V / w2 * Bx + V**2 / w2 * A0 + V**2 / w2 * xA * aA
    B55 = Bxx + V * xA**2 * aA
    ws, dws = orbital_velocity(t)
    x, wx, a2, iA = t.x, t.wx, t.a2, t.i_aft
    E = 1.0 if t.transom else 0.0
    # I[q] = int (dM'/dx) q dx = -E a_A q(x_A) - int M' q' dx
    I_w = -E * a2[iA] * ws[iA] - wx @ (a2 * dws)
    I_xw = -E * a2[iA] * x[iA] * ws[iA] - wx @ (a2 * (ws + x[:, None] * dws))
    fd = (t.b2 - 1j * t.omega[None, :] * a2) * ws
    f = t.fk + fd
    X3 = wx @ f - V * I_w
    X5 = (wx * x) @ f - V * I_xw
    return Coefficients(a33=A33, b33=B33, a35=A35, b35=B35, a53=A53, b53=B53, a55=A55, b55=B55, x3=X3, x5=X5)
