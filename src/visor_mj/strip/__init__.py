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

Modules, in the order of the chain:

* :mod:`~visor_mj.strip.lewis`        -- Lewis forms from beam, draught and area
* :mod:`~visor_mj.strip.closefit`     -- N-term conformal maps and their close fit to the offsets
* :mod:`~visor_mj.strip.ursell_tasai` -- the 2-D heave radiation problem (a33, b33, the potential)
* :mod:`~visor_mj.strip.sections`     -- the sections of a hull (:class:`SectionData`)
* :mod:`~visor_mj.strip.terms`        -- the sectional terms every formulation shares
* :mod:`~visor_mj.strip.stf`, :mod:`~visor_mj.strip.ordinary` -- the two formulations of the speed terms
* :mod:`~visor_mj.strip.unified`      -- the 3-D interaction of unified theory (zero speed)
* :mod:`~visor_mj.strip.solve`        -- :func:`raos`, the equations of motion and :class:`RAOResult`

This package re-exports their public names (and ``_ut_solve``, which the tests use).
"""
from __future__ import annotations

from .closefit import (
    closefit_map,
    closefit_maps,
    conformal_added_mass_infinite,
    conformal_admissible,
    conformal_area,
    conformal_contour,
)
from .lewis import LewisWarning, lewis_coefficients, lewis_contour, sigma_bounds
from .sections import SECTION_MAPPINGS, SectionData, section_contour, section_data
from .solve import FORMULATIONS, RAOResult, estonia_raos, raos, solve_motions
from .terms import Coefficients, StripTerms, strip_terms
from .unified import interaction_matrix, unified_kernel, unified_lambda, unified_radiation
from .ursell_tasai import _ut_solve as _ut_solve
from .ursell_tasai import (
    conformal_heave_coefficients,
    lewis_heave_coefficients,
    radiated_wave_damping,
    semicircle_heave_coefficients,
)

__all__ = [
    "LewisWarning",
    "sigma_bounds",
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
    "radiated_wave_damping",
    "unified_lambda",
    "unified_kernel",
    "interaction_matrix",
    "unified_radiation",
    "SECTION_MAPPINGS",
    "SectionData",
    "section_data",
    "StripTerms",
    "Coefficients",
    "strip_terms",
    "FORMULATIONS",
    "RAOResult",
    "raos",
    "solve_motions",
    "estonia_raos",
]
