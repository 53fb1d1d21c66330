"""Units and descriptions of every output channel: the one table behind the NetCDF attributes.

Modelled on capytaine's ``io/xarray.py`` attribute tables. Each channel of
:data:`visor_mj.scenario.CHANNELS` (and each coordinate of the windows and series Datasets of
:mod:`visor_mj.sim.simulate`) maps to its ``units`` and ``long_name``. Units are written as CF
(udunits) strings, so a CF-aware units registry reads them (``cf_xarray.units`` with
``pint-xarray``'s ``Dataset.pint.quantify()``); the unit in the channel name's suffix is a short
form of the same unit (``_kNm`` = ``kN m``, ``_mps`` = ``m s-1``; a test checks every name against
this table). Signs and frames are those of docs/conventions.md.

:func:`annotate` puts the attributes on a Dataset; every Dataset the package writes goes through it.

:data:`RAO_ATTRS` is the same table for the fields of :class:`visor_mj.strip.RAOResult` (the
strip-theory response): :meth:`visor_mj.strip.RAOResult.to_dataset` takes its attributes from it
and the class's documentation of its fields is made from it.
"""
from __future__ import annotations

__all__ = ["CHANNEL_ATTRS", "COORD_ATTRS", "RAO_ATTRS", "attrs_of", "annotate", "CONVENTIONS"]

#: The CF version the files follow (global ``Conventions`` attribute).
CONVENTIONS = "CF-1.8"

_LOCK_LONG = "force carried by the {} lock along its line of action (tension positive)"

#: channel -> (units, long_name)
CHANNEL_ATTRS: dict[str, tuple[str, str]] = {
    "time_s": ("s", "time since the start of the run"),
    "eta_m": ("m", "incident wave elevation at the visor, moving frame (VALC106 eq. 1)"),
    "heave_m": ("m", "heave of the ship at its centre of gravity, positive up"),
    "pitch_rad": ("rad", "pitch of the ship, positive bow up"),
    "rel_motion_m": ("m", "relative motion of the water at the visor, submergence positive, "
                          "without the bow wave (VALC106 eq. 5)"),
    "rel_velocity_mps": ("m s-1", "relative velocity of the water at the visor (VALC106 eq. 6)"),
    "rel_accel_mps2": ("m s-2", "relative acceleration of the water at the visor (time derivative of "
                                "VALC106 eq. 6)"),
    "draught_m": ("m", "water level at the visor above the baseline, bow wave included"),
    "f_inertia_kN": ("kN", "rigid-body inertia force of the visor, -m_v a, positive up (VALC106 eq. 8)"),
    "f_radiation_kN": ("kN", "radiation and diffraction force on the visor: added-mass inertia plus "
                             "damping, positive up (VALC106 eq. 9)"),
    "f_hydrostatic_kN": ("kN", "hydrostatic (displacement) force on the visor, positive up (VALC106 eq. 11)"),
    "f_froude_krylov_kN": ("kN", "Froude-Krylov force on the visor, positive up (VALC106 eq. 14)"),
    "f_impact_kN": ("kN", "non-linear impact (slamming) force on the visor, positive up (VALC106 eq. 15)"),
    "f_steady_kN": ("kN", "steady-flow force on the visor, positive up (VALC106 section 3.3.4)"),
    "f_weight_kN": ("kN", "weight of the visor, -m_v g (positive up)"),
    "fz_kN": ("kN", "vertical wave load on the visor F_Z, weight included, positive up (VALC106 eq. 7)"),
    "fx_kN": ("kN", "horizontal wave load on the visor F_X, positive forward"),
    "hinge_fx_kN": ("kN", "horizontal load of the visor on the hull at the hinges, positive forward"),
    "hinge_fz_kN": ("kN", "vertical load of the visor on the hull at the hinges, positive up"),
    "lock_atlantic_kN": ("kN", _LOCK_LONG.format("Atlantic")),
    "lock_side_port_kN": ("kN", _LOCK_LONG.format("port side")),
    "lock_side_starboard_kN": ("kN", _LOCK_LONG.format("starboard side")),
    "opening_moment_kNm": ("kN m", "moment of the wave load about the hinge axis, positive opening (bow up)"),
    "opening_angle_deg": ("degree", "opening angle of the visor about its hinge axis"),
    "hydro_fz_kN": ("kN", "vertical hydrodynamic load on the visor as applied to the rigid body (weight and "
                          "inertia excluded), positive up"),
    "locks_fx_kN": ("kN", "horizontal load of the visor on the hull through all the locks, positive forward"),
    "locks_fz_kN": ("kN", "vertical load of the visor on the hull through all the locks, positive up"),
    "seat_kN": ("kN", "normal force of the visor on its seat at the Atlantic lock (closing moments), >= 0"),
    "seat_fx_kN": ("kN", "horizontal load of the visor on the hull through its seat, positive forward"),
    "seat_fz_kN": ("kN", "vertical load of the visor on the hull through its seat, positive up"),
    "visor_inertia_fx_kN": ("kN", "inertial force of the visor, -m a_COM, horizontal, positive forward"),
    "visor_inertia_fz_kN": ("kN", "inertial force of the visor, -m a_COM, vertical, positive up"),
}

#: coordinates of the Datasets that are not channels -> (units, long_name)
COORD_ATTRS: dict[str, tuple[str, str]] = {
    "window": ("1", "window number (0-based)"),
    "peak_time_s": ("s", "time of the F_Z peak (or the lock failure) the window is centred on"),
}


_PHASE = "complex; its argument is the phase lag behind the wave crest at the origin (VALC106 eq. 4)"

#: field of visor_mj.strip.RAOResult -> (units, long_name); units None: a description of the
#: computation (a global attribute of the Dataset), not a quantity
RAO_ATTRS: dict[str, tuple[str | None, str]] = {
    "omega": ("rad s-1", "wave frequency (absolute)"),
    "omega_e": ("rad s-1", "encounter frequency omega - k V cos(mu) (VALC106 eq. 2)"),
    "k": ("rad m-1", "wavenumber of the wave in deep water, omega^2 / g"),
    "speed_mps": ("m s-1", "ship speed V"),
    "heading_rad": ("rad", "wave propagation direction relative to +x (pi: head seas)"),
    "heave": ("m m-1", "heave at the CG's station per unit wave amplitude, positive up; " + _PHASE),
    "pitch": ("rad m-1", "pitch per unit wave amplitude, positive bow up; " + _PHASE),
    "a33": ("kg", "heave added mass A33"),
    "b33": ("kg s-1", "heave damping B33"),
    "a35": ("kg m", "added mass A35: heave force per unit pitch acceleration"),
    "b35": ("kg m s-1", "damping B35: heave force per unit pitch velocity"),
    "a53": ("kg m", "added mass A53: pitch moment per unit heave acceleration"),
    "b53": ("kg m s-1", "damping B53: pitch moment per unit heave velocity"),
    "a55": ("kg m2", "pitch added moment of inertia A55"),
    "b55": ("kg m2 s-1", "pitch damping B55"),
    "x3": ("N m-1", "heave exciting force per unit wave amplitude (Froude-Krylov and diffraction); " + _PHASE),
    "x5": ("N m m-1", "pitch exciting moment per unit wave amplitude, bow up positive; " + _PHASE),
    "x3_fk": ("N m-1", "Froude-Krylov part of the heave exciting force; " + _PHASE),
    "x5_fk": ("N m m-1", "Froude-Krylov part of the pitch exciting moment; " + _PHASE),
    "mass_kg": ("kg", "displacement mass of the ship"),
    "i55_kgm2": ("kg m2", "pitch moment of inertia of the ship about its CG, mass kyy^2"),
    "c33": ("N m-1", "heave restoring coefficient C33"),
    "c35": ("N", "heave-pitch restoring coefficient C35 (per rad of pitch)"),
    "c55": ("N m", "pitch restoring coefficient C55 (per rad of pitch)"),
    "formulation": (None, "the strip theory, in words (with its options)"),
    "formulation_key": (None, "the formulation: stf (Salvesen-Tuck-Faltinsen 1970) or ordinary "
                              "(Gerritsma & Beukelman 1967)"),
    "sections": (None, "the section maps of the 2-D problems: lewis or closefit"),
    "n_terms": (None, "terms of the section maps (2 for Lewis forms)"),
    "n_sections": (None, "sections with a map (non-degenerate stations)"),
    "n_multipoles": (None, "Ursell-Tasai multipoles of the 2-D radiation problems"),
    "transom_terms": (None, "the aft-end (transom) terms are included"),
    "unified": (None, "the unified-theory 3-D interaction of the sections (Newman 1978) is included"),
}


def attrs_of(name: str) -> dict[str, str]:
    """``{"units": ..., "long_name": ...}`` of a channel or coordinate (KeyError if unknown)."""
    units, long_name = CHANNEL_ATTRS[name] if name in CHANNEL_ATTRS else COORD_ATTRS[name]
    return {"units": units, "long_name": long_name}


def annotate(ds):
    """``ds`` with the units and long_name of every data variable and coordinate (in place; returned).

    A variable missing from the tables is an error: a new channel needs its line here.
    """
    for name in list(ds.data_vars) + list(ds.coords):
        ds[name].attrs.update(attrs_of(name))
    ds.attrs.setdefault("Conventions", CONVENTIONS)
    return ds
