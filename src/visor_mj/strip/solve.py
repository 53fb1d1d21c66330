"""The solve: heave and pitch RAOs of a hull by strip theory, and their result.

This module owns :func:`raos` (check the inputs, make the sections and the shared terms of
:mod:`visor_mj.strip.terms`, take the coefficients of the chosen formulation, :mod:`~visor_mj.strip.stf`
or :mod:`~visor_mj.strip.ordinary`, add the 3-D interaction of :mod:`~visor_mj.strip.unified` on
request, and solve the coupled heave-pitch equations of motion, :func:`solve_motions`), its result
:class:`RAOResult` with :meth:`RAOResult.to_dataset`, and :func:`estonia_raos` for the shipped hull.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, fields

import numpy as np

from ..attributes import CONVENTIONS, RAO_ATTRS
from ..constants import G
from ..errors import VisorInputError
from . import ordinary, stf
from .lewis import LewisWarning
from .sections import SectionData, section_data
from .terms import Coefficients, strip_terms
from .unified import interaction

__all__ = ["RAOResult", "FORMULATIONS", "raos", "solve_motions", "estonia_raos"]

#: The formulations of the forward-speed terms.
FORMULATIONS = ("stf", "ordinary")


@dataclass
class RAOResult(Coefficients):
    """Heave and pitch response of a ship in regular waves (strip theory; ``formulation`` says which).

    The formulation's :class:`~visor_mj.strip.terms.Coefficients` (a33 ... b55, x3, x5) with the
    motions, the frequencies and the ship. Arrays have the shape of ``omega``. heave (m/m) and
    pitch (rad/m, bow up) are complex: their argument is the phase lag behind the wave crest at
    the moving-frame origin (VALC106 eq. 4), time dependence exp(-i omega_e t):
    xi = |R| a cos(-omega_e t + eps + arg R), so a positive argument is a response peaking
    arg R / omega_e after the crest. Coefficients are about the CG's
    station (moving frame). :meth:`to_dataset` gives the result as an xarray Dataset.
    """

    omega: np.ndarray
    omega_e: np.ndarray
    k: np.ndarray
    speed_mps: float
    heading_rad: float
    heave: np.ndarray
    pitch: np.ndarray
    x3_fk: np.ndarray
    x5_fk: np.ndarray
    mass_kg: float
    i55_kgm2: float
    c33: float
    c35: float
    c55: float
    formulation: str
    formulation_key: str
    sections: str
    n_terms: int
    n_sections: int
    n_multipoles: int
    transom_terms: bool
    unified: bool

    @property
    def heave_amp(self):
        """|heave| (m/m)."""
        return np.abs(self.heave)

    @property
    def pitch_amp(self):
        """|pitch| (rad/m)."""
        return np.abs(self.pitch)

    @property
    def meta(self) -> dict:
        """The options of the computation as a dict (``formulation`` here is :attr:`formulation_key`)."""
        return {"n_sections": self.n_sections, "n_multipoles": self.n_multipoles,
                "formulation": self.formulation_key, "sections": self.sections, "n_terms": self.n_terms,
                "unified": self.unified}

    def to_dataset(self):
        """The result as an :class:`xarray.Dataset` along ``omega`` (raveled), every variable with the
        ``units`` and ``long_name`` of :data:`visor_mj.attributes.RAO_ATTRS`.

        ``omega_e`` and ``k`` are coordinates; the responses, coefficients and forces data
        variables along ``omega`` (heave, pitch and the forces complex: to write the Dataset as
        NetCDF split them, e.g. into ``abs`` and ``angle``, or use ``engine="h5netcdf",
        invalid_netcdf=True``); the ship's mass, inertia and restoring coefficients, the speed and
        the heading 0-d data variables; the options of the computation global attributes
        (booleans as 0/1).
        """
        import xarray as xr

        coords, data, attrs = {}, {}, {"title": "visor-mj strip-theory heave and pitch RAOs",
                                       "Conventions": CONVENTIONS}
        for name in _field_names():
            units, long_name = RAO_ATTRS[name]
            value = getattr(self, name)
            if units is None:
                attrs[name] = int(value) if isinstance(value, (bool, np.bool_)) else value
                continue
            meta = {"units": units, "long_name": long_name}
            if np.ndim(value) == 0:
                data[name] = xr.DataArray(value, attrs=meta)
            elif name in ("omega", "omega_e", "k"):
                coords[name] = xr.DataArray(np.ravel(value), dims="omega", attrs=meta)
            else:
                data[name] = xr.DataArray(np.ravel(value), dims="omega", attrs=meta)
        return xr.Dataset(data, coords=coords, attrs=attrs)


def _field_names() -> list[str]:
    """The fields of RAOResult in the order of :data:`visor_mj.attributes.RAO_ATTRS`."""
    names = {f.name for f in fields(RAOResult)}
    return [n for n in RAO_ATTRS if n in names]


def _field_docs() -> str:
    """The "Fields" section of the RAOResult docstring, from :data:`visor_mj.attributes.RAO_ATTRS`."""
    lines = ["", "    Fields (units and descriptions: :data:`visor_mj.attributes.RAO_ATTRS`)", "    ------"]
    types = {f.name: f.type for f in fields(RAOResult)}
    for name in _field_names():
        units, long_name = RAO_ATTRS[name]
        lines.append(f"    {name} : {types[name]}" + (f", {units}" if units else ""))
        lines.append(f"        {long_name}")
    return "\n".join(lines) + "\n"


if RAOResult.__doc__:                       # None under python -OO
    RAOResult.__doc__ += _field_docs()


def _check_inputs(omega, speed_mps, heading_rad, formulation, unified):
    """(omega as a float array, V, mu, the formulation's key, unified) after the checks of :func:`raos`."""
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
    return om, V, mu, form, unified


def _sections_of(hull, hs, sections, warn, n_terms) -> SectionData:
    """The SectionData of ``hull`` about its LCG: made here, or ``sections`` itself if it is one."""
    if isinstance(sections, SectionData):
        sec = sections
        if sec.x.shape != hull.x.shape or not np.allclose(sec.x, hull.x - hs.lcg_m):
            raise VisorInputError("sections: this SectionData belongs to another hull or LCG "
                                  "(make it with section_data(hull, lcg=hydrostatics(hull).lcg_m))")
        return sec
    return section_data(hull, warn=warn, lcg=hs.lcg_m, sections=sections, n_terms=n_terms)


def solve_motions(c: Coefficients, omega_e, mass, i55, c33, c35, c55):
    """Heave and pitch (xi3, xi5) of the 2x2 system per frequency, exp(-i w t):
    sum_k [-omega_e^2 (M_jk + A_jk) - i omega_e B_jk + C_jk] xi_k = X_j."""
    wv = omega_e
    m11 = -wv**2 * (mass + c.a33) - 1j * wv * c.b33 + c33
    m12 = -wv**2 * c.a35 - 1j * wv * c.b35 + c35
    m21 = -wv**2 * c.a53 - 1j * wv * c.b53 + c35
    m22 = -wv**2 * (i55 + c.a55) - 1j * wv * c.b55 + c55
    det = m11 * m22 - m12 * m21
    xi3 = (c.x3 * m22 - m12 * c.x5) / det
    xi5 = (m11 * c.x5 - m21 * c.x3) / det
    return xi3, xi5


def _describe(form: str, transom_terms: bool, unified: bool) -> str:
    return (("Salvesen-Tuck-Faltinsen (1970)" if form == "stf" else
             "ordinary strip theory (Korvin-Kroukovsky & Jacobs 1957; Gerritsma & Beukelman 1967)")
            + (" with transom terms" if transom_terms else "")
            + (" and the unified-theory 3-D interaction (Newman 1978)" if unified else ""))


def raos(hull, omega, speed_mps=0.0, heading_rad=math.pi, *, g=G, transom_terms=True,
         n_multipoles=10, warn=True, formulation="stf", sections="lewis", n_terms=8, unified=False) -> RAOResult:
    """Heave and pitch RAOs of ``hull`` in regular deep-water waves by linear strip theory.

    Two formulations of the forward-speed terms (VALC106 §2.3, §3.2); they share the Lewis /
    Ursell–Tasai 2-D coefficients a(x) = M'(x), b(x) = N'(x) at the encounter frequency, the
    Froude–Krylov force and the zero-speed 2-D diffraction force (:mod:`visor_mj.strip.terms`), so
    that **at V = 0 they give identical results**:

    * ``"stf"`` (default): Salvesen, Tuck & Faltinsen (1970), Trans. SNAME 78, 250–287
      (:mod:`visor_mj.strip.stf`, where its coefficients are written out).
    * ``"ordinary"``: the "ordinary" strip theory of Korvin-Kroukovsky & Jacobs (1957), Trans.
      SNAME 65, 590–632, in the form of Gerritsma & Beukelman (1967), Int. Shipbuilding Progress
      14(156), 319–337, as written in Journée & Adegeest (2003), "Theoretical Manual of Strip
      Theory Program SEAWAY for Windows", TU Delft Ship Hydromechanics Lab. Report 1370, chapter
      on strip theory methods ("ordinary strip theory"). This is, to our knowledge, the theory of
      program SCORES (Raff 1972, SSC-230) used by VALC106: speed terms in dM'/dx form and exciting
      forces from the relative motion of the water (:mod:`visor_mj.strip.ordinary`, where its
      coefficients and exciting force are written out).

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
        Speed terms and exciting force, see above.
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
    Equations of motion (bow-up pitch xi5, vertical displacement xi3 + x xi5), solved per
    frequency by :func:`solve_motions`:
    sum_k [-omega_e^2 (M_jk + A_jk) - i omega_e B_jk + C_jk] xi_k = X_j,
    with the added mass A, damping B and exciting force X of the formulation
    (:mod:`visor_mj.strip.stf`, :mod:`visor_mj.strip.ordinary`; plus :func:`visor_mj.strip.unified.interaction`
    with ``unified``), the ship's mass M and pitch inertia mass kyy^2, and the hydrostatic restoring C
    (:func:`visor_mj.hull.hydrostatics`).
    """
    from ..hull import hydrostatics

    om, V, mu, form, unified = _check_inputs(omega, speed_mps, heading_rad, formulation, unified)
    shape = om.shape
    om = om.ravel()
    hs = hydrostatics(hull)
    sec = _sections_of(hull, hs, sections, warn, n_terms)
    t = strip_terms(sec, om, V, mu, rho=hull.rho, g=g, n_multipoles=n_multipoles, transom_terms=transom_terms)
    c = (stf if form == "stf" else ordinary).coefficients(t)
    if unified:
        # Newman (1978): the 3-D interaction (V = 0 here, so w_e = omega and both formulations agree)
        c = c + interaction(t)
    mass = hs.displacement_kg
    i55 = mass * hull.kyy**2
    xi3, xi5 = solve_motions(c, t.omega_e, mass, i55, hs.c33, hs.c35, hs.c55)

    def rs(v):
        return np.reshape(v, shape)

    return RAOResult(
        omega=rs(om), omega_e=rs(t.omega_e), k=rs(t.k), speed_mps=V, heading_rad=mu,
        heave=rs(xi3), pitch=rs(xi5),
        a33=rs(c.a33), b33=rs(c.b33), a35=rs(c.a35), b35=rs(c.b35), a53=rs(c.a53), b53=rs(c.b53),
        a55=rs(c.a55), b55=rs(c.b55), x3=rs(c.x3), x5=rs(c.x5),
        x3_fk=rs(t.wx @ t.fk), x5_fk=rs((t.wx * t.x) @ t.fk),
        mass_kg=mass, i55_kgm2=i55, c33=hs.c33, c35=hs.c35, c55=hs.c55,
        formulation=_describe(form, transom_terms, unified), formulation_key=form,
        sections=sec.mapping, n_terms=int(sec.coefs.shape[-1]), n_sections=int(sec.ok.sum()),
        n_multipoles=n_multipoles, transom_terms=bool(transom_terms), unified=unified,
    )


_ESTONIA = {}


def estonia_raos(omega, speed_mps=0.0, heading_rad=math.pi, **kw) -> RAOResult:
    """:func:`raos` of the shipped MV Estonia hull (``models/estonia/estonia.toml``, loaded once)."""
    from ..hull import load_offsets
    from ..paths import ESTONIA_DIR

    path = ESTONIA_DIR / "estonia.toml"
    if path not in _ESTONIA:
        _ESTONIA[path] = load_offsets(path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LewisWarning)  # 18 clamped bulb/transom sections, documented
        return raos(_ESTONIA[path], omega, speed_mps, heading_rad, **kw)
