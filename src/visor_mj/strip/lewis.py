"""Lewis sections: the two-parameter conformal map of a section from its beam, draught and area.

This module owns the Lewis forms of the strip theory (VALC106 §3.2; SCORES): the coefficients
a1, a3 and the scale M_s of x + i y = M_s (zeta + a1/zeta + a3/zeta**3) from each section's
half-breadth b, draught d and area coefficient sigma = A / (2 b d) (:func:`lewis_coefficients`),
the admissible band of sigma into which non-admissible sections are clamped (:func:`sigma_bounds`,
Journee & Massie 2001, *Offshore Hydromechanics*, §6.3) with a :class:`LewisWarning`, and the
contour of a Lewis form (:func:`lewis_contour`).
"""
from __future__ import annotations

import warnings

import numpy as np

__all__ = ["LewisWarning", "sigma_bounds", "lewis_coefficients", "lewis_contour"]


class LewisWarning(UserWarning):
    """A section's area coefficient was clamped into the Lewis-admissible band."""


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
