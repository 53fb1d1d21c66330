"""The sections of a hull: immersed properties, section maps and Froude–Krylov quadrature.

This module owns :class:`SectionData`, what the strip theory knows of each station of a hull
(:class:`visor_mj.hull.Hull`): beam, draught, area, the conformal map of the 2-D problems (Lewis
forms, :mod:`visor_mj.strip.lewis`, or close-fit maps, :mod:`visor_mj.strip.closefit`) and the
quadrature of the exact immersed section for the Froude–Krylov force (:func:`section_data`), and the
immersed contour of a station from its offsets (:func:`section_contour`).
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from ..errors import VisorInputError
from .closefit import closefit_maps
from .lewis import LewisWarning, lewis_coefficients

__all__ = ["SectionData", "SECTION_MAPPINGS", "section_contour", "section_data"]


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
    from ..hull import section_properties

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
