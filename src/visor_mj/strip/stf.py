"""The STF formulation: Salvesen, Tuck & Faltinsen (1970), "Ship motions and sea loads", Trans. SNAME 78.

This module owns the forward-speed terms of STF, including the transom (aft-end) terms, and its
exciting force: the Froude–Krylov force of the exact sections plus the diffraction force h(x) of
the 2-D radiation potential (Green's reciprocity), with its speed term
(:func:`coefficients`, from the shared :class:`visor_mj.strip.terms.StripTerms`).

In the coefficients w = |omega_e|; a, b are the sectional a33, b33 at |omega_e|; int means int
over the stations dx; signs for bow-up pitch, x_A the aft end, superscript 0 the zero-speed
integrals:

A33 = int a - V/w^2 b_A;  B33 = int b + V a_A;
A35 = int x a + V/w^2 B33^0 - V/w^2 x_A b_A + V^2/w^2 a_A;  B35 = int x b - V A33^0 + V x_A a_A - V^2/w^2 b_A;
A53 = int x a - V/w^2 B33^0 - V/w^2 x_A b_A;  B53 = int x b + V A33^0 + V x_A a_A;
A55 = int x^2 a + V^2/w^2 A33^0 - V/w^2 x_A^2 b_A + V^2/w^2 x_A a_A;
B55 = int x^2 b + V^2/w^2 B33^0 + V x_A^2 a_A + V^2/w^2 x_A b_A.

Excitation per unit wave amplitude: f(x) = FK + h(x);
X3 = int f + i V/w_e h_A;  X5 = int x f + i V/w_e (int h + x_A h_A).
"""
from __future__ import annotations

import numpy as np

from .terms import Coefficients, StripTerms

__all__ = ["coefficients"]


def coefficients(t: StripTerms) -> Coefficients:
    """Added mass, damping and exciting force of heave and pitch by STF (see the module docstring)."""
    V, w2 = t.speed, t.wabs**2
    A0, B0, Ax, Bx, Axx, Bxx = t.A0, t.B0, t.Ax, t.Bx, t.Axx, t.Bxx
    aA, bA, hA, xA = t.aA, t.bA, t.hA, t.xA
    A33 = A0 - V / w2 * bA
    B33 = B0 + V * aA
    A35 = Ax + V / w2 * B0 - V / w2 * xA * bA + V**2 / w2 * aA
    B35 = Bx - V * A0 + V * xA * aA - V**2 / w2 * bA
    A53 = Ax - V / w2 * B0 - V / w2 * xA * bA
    B53 = Bx + V * A0 + V * xA * aA
    A55 = Axx + V**2 / w2 * A0 - V / w2 * xA**2 * bA + V**2 / w2 * xA * aA
    B55 = Bxx + V**2 / w2 * B0 + V * xA**2 * aA + V**2 / w2 * xA * bA
    f = t.fk + t.h
    iv = 1j * V / np.where(t.omega_e < 0, -t.wabs, t.wabs)
    X3 = t.wx @ f + iv * hA
    X5 = (t.wx * t.x) @ f + iv * (t.wx @ t.h + xA * hA)
    return Coefficients(a33=A33, b33=B33, a35=A35, b35=B35, a53=A53, b53=B53, a55=A55, b55=B55, x3=X3, x5=X5)
