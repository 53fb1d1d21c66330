"""2-D Lewis/Ursell-Tasai section hydrodynamics and strip theory (visor_mj.strip), STF and ordinary.

Ordinary strip theory (Gerritsma & Beukelman 1967) must equal STF (Salvesen, Tuck & Faltinsen 1970)
at zero speed, where both have no speed terms and share the 2-D coefficients, Froude-Krylov and
(Haskind) diffraction forces; its folded coefficients must follow from the sectional dM'/dx form.

Published data: Wigley hull III, J.M.J. Journee (1992), "Experiments and calculations on four
Wigley hullforms", TU Delft Ship Hydromechanics Laboratory Report 0909, tables 2, 6, 8, 10
(tests/data/wigley_journee1992.json). Analytic limits: the infinite-frequency heave
added mass of a semicircle rho pi R^2 / 2 and of Lewis forms (rho pi/2) Ms^2 ((1 + a1)^2 + 3 a3^2)
(Landweber & de Macagno 1957); the energy-flux relation B = rho omega pi^2 |A|^2 of the radiated
wave; the Kramers-Kronig relation a(w) - a(inf) = (2/pi) PV int_0^inf b(v) / (v^2 - w^2) dv
(Kotik & Mangulis 1962).
"""
from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest

from visor_mj.errors import VisorInputError
from visor_mj.hull import load_offsets
from visor_mj.strip import (
    LewisWarning,
    lewis_coefficients,
    lewis_contour,
    lewis_heave_coefficients,
    radiated_wave_damping,
    raos,
    semicircle_heave_coefficients,
    sigma_bounds,
)
from visor_mj.validation.wigley import compare, load_data, wigley_bem_heave, wigley_fn03, wigley_hull

DATA = Path(__file__).resolve().parent / "data"
WIGLEY_DATA = DATA / "wigley_journee1992.json"  # Journee (1992), tests/data/README.md
G = 9.80665
RHO = 1000.0


@pytest.fixture(scope="module")
def wigley():
    return load_offsets(DATA / "wigley3.toml")


# ---------------------------------------------------------------- Lewis sections
def test_lewis_semicircle_and_contour():
    a1, a3, ms, ok = lewis_coefficients(1.0, 1.0, math.pi / 2)
    assert ok and abs(a1) < 1e-12 and abs(a3) < 1e-12 and ms == pytest.approx(1.0)
    # a general section: the contour reproduces beam, draught and area
    b, d, s = 1.3, 0.7, 0.88
    a1, a3, ms, _ = lewis_coefficients(b, d, 2 * b * d * s)
    th = np.linspace(0, np.pi / 2, 20001)
    x, y = lewis_contour(a1, a3, ms, th)
    assert x[0] == pytest.approx(b) and y[-1] == pytest.approx(d)
    area = 2 * abs(np.trapezoid(x, y))  # int x dy over the half section, both sides
    assert area == pytest.approx(2 * b * d * s, rel=1e-6)


def test_lewis_clamps_non_admissible_with_warning():
    lo, hi = sigma_bounds(1.0)
    assert lo == pytest.approx(3 * np.pi / 32) and hi == pytest.approx(12 * np.pi / 32)
    with pytest.warns(LewisWarning, match="clamped"):
        a1, a3, ms, ok = lewis_coefficients([1.0, 1.0], [1.0, 1.0], [2 * 0.2, 2 * 1.3])
    # clamped maps are one-to-one: the critical points of the map lie inside the unit circle
    for p, q in zip(a1, a3):
        roots = np.roots([1, 0, -p, 0, -3 * q])
        assert np.all(np.abs(roots) < 1)
    # degenerate end sections give zero coefficients, no warning
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        a1, a3, ms, ok = lewis_coefficients([0.0, 1.0], [1.0, 0.0], [0.0, 0.0])
    assert not ok.any() and np.all(ms == 0)
    a, b = lewis_heave_coefficients(a1, a3, ms, 1.0)
    assert np.all(a == 0) and np.all(b == 0)


# ---------------------------------------------------------------- Ursell-Tasai
def test_semicircle_infinite_frequency_limit():
    R = 2.0
    a, b = semicircle_heave_coefficients(R, np.sqrt(np.array([3000.0, 30000.0]) * G / R), rho=RHO)
    np.testing.assert_allclose(a, RHO * np.pi * R**2 / 2, rtol=1e-3)
    assert np.all(b / (RHO * np.pi * R**2 / 2 * np.sqrt(G / R)) < 1e-3)


@pytest.mark.parametrize("b, d, s", [(1.0, 1.0, 0.6), (0.15, 0.1875, 2 / 3), (11.8, 5.5, 0.97), (1.0, 2.0, 0.75)])
def test_lewis_infinite_frequency_closed_form(b, d, s):
    a1, a3, ms, _ = lewis_coefficients(b, d, 2 * b * d * s)
    a_inf = RHO * np.pi / 2 * ms**2 * ((1 + a1) ** 2 + 3 * a3**2)
    a, _ = lewis_heave_coefficients(a1, a3, ms, np.sqrt(3000 * G / b), rho=RHO)
    assert a == pytest.approx(a_inf, rel=2e-3)


@pytest.mark.parametrize("b, d, s", [(1.0, 1.0, np.pi / 4), (0.15, 0.1875, 2 / 3), (11.8, 5.5, 0.97)])
def test_damping_equals_radiated_wave_energy_flux(b, d, s):
    a1, a3, ms, _ = lewis_coefficients(b, d, 2 * b * d * s)
    om = np.sqrt(np.array([0.05, 0.2, 0.5, 1.0, 2.0]) * G / b)
    _, bp = lewis_heave_coefficients(a1, a3, ms, om, rho=RHO)
    bf = radiated_wave_damping(ms, a1, a3, om, rho=RHO)
    np.testing.assert_allclose(bp, bf, rtol=0.01)


@pytest.mark.parametrize("b, d, s", [(1.0, 1.0, np.pi / 4), (11.8, 5.5, 0.95)])
def test_kramers_kronig(b, d, s):
    a1, a3, ms, _ = lewis_coefficients(b, d, 2 * b * d * s)
    sc = np.sqrt(G / b)
    nu = np.concatenate([np.linspace(1e-4, 1, 2500), np.linspace(1.0004, 40, 5000)]) * sc
    aa, bb = lewis_heave_coefficients(a1, a3, ms, nu, rho=RHO)
    a_inf = RHO * np.pi / 2 * ms**2 * ((1 + a1) ** 2 + 3 * a3**2)
    for kb in (0.1, 0.25, 0.5, 2.0):
        w = np.sqrt(kb) * sc
        bw = np.interp(w, nu, bb)
        pv = (np.log(abs((nu[-1] - w) / (nu[-1] + w))) - np.log(abs((nu[0] - w) / (nu[0] + w)))) / (2 * w)
        kk = 2 / np.pi * (np.trapezoid((bb - bw) / (nu**2 - w**2), nu) + bw * pv)
        a, _ = lewis_heave_coefficients(a1, a3, ms, w, rho=RHO)
        assert a - a_inf == pytest.approx(kk, rel=5e-3, abs=2e-3 * a_inf)


def test_semicircle_added_mass_minimum_and_damping_peak():
    # Known shape of the semicircle curves (Ursell 1949; Vugts 1968): the added mass coefficient has a
    # minimum of about 0.6 near omega^2 R/g = 0.8 and the wave amplitude ratio peaks near 0.87 at about 2.
    kr = np.linspace(0.3, 3.0, 271)
    a, b = semicircle_heave_coefficients(1.0, np.sqrt(kr * G), rho=RHO)
    c = a / (RHO * np.pi / 2)
    abar = np.sqrt(b * np.sqrt(kr * G) ** 3 / (RHO * G**2))
    assert 0.55 < c.min() < 0.65 and 0.6 < kr[np.argmin(c)] < 1.1
    assert 0.8 < abar.max() < 0.95 and 1.5 < kr[np.argmax(abar)] < 2.5


# ---------------------------------------------------------------- strip theory
def test_long_wave_limit_follows_the_wave(wigley):
    lam = 40 * wigley.lpp
    om = np.sqrt(2 * np.pi * G / lam)
    k = om**2 / G
    for mu, pitch_phase in ((np.pi, -90.0), (0.0, 90.0)):
        r = raos(wigley, om, 0.0, mu)
        assert abs(r.heave[0]) == pytest.approx(1.0, abs=0.01)
        assert abs(np.degrees(np.angle(r.heave[0]))) < 1.0
        assert abs(r.pitch[0]) / k == pytest.approx(1.0, abs=0.02)  # follows the slope
        assert np.degrees(np.angle(r.pitch[0])) == pytest.approx(pitch_phase, abs=2.0)


def test_beam_seas_no_pitch_for_symmetric_hull(wigley):
    r = raos(wigley, np.array([4.0, 5.0, 6.0]), 0.0, np.pi / 2)
    assert np.all(np.abs(r.pitch) * wigley.lpp < 1e-6 * np.abs(r.heave))


def test_stf_coupling_symmetry(wigley):
    om = np.array([3.0, 5.0, 7.0])
    r0 = raos(wigley, om, 0.0, np.pi)
    np.testing.assert_allclose(r0.a35, r0.a53, atol=1e-9)
    V = 1.0
    r = raos(wigley, om, V, np.pi)
    # STF: B35 - B53 = -2 V A33^0 for a hull without transom (bow-up pitch sign)
    np.testing.assert_allclose(r.b35 - r.b53, -2 * V * r.a33, rtol=1e-9)
    np.testing.assert_allclose(r.omega_e, om + om**2 / G * V)


def test_vectorised_shapes_and_bad_input(wigley):
    om = np.linspace(3, 8, 12).reshape(3, 4)
    r = raos(wigley, om, 0.5, np.pi)
    assert r.heave.shape == (3, 4) and r.pitch.shape == (3, 4)
    r1 = raos(wigley, om[1, 2], 0.5, np.pi)
    assert r1.heave[0] == pytest.approx(r.heave[1, 2])
    for bad in (np.array([1.0, -1.0]), np.array([np.nan])):
        with pytest.raises(VisorInputError, match="omega"):
            raos(wigley, bad, 0.0, np.pi)
    with pytest.raises(VisorInputError, match="speed"):
        raos(wigley, 3.0, -1.0, np.pi)


# ---------------------------------------------------------------- Wigley III vs Journee (1992)
@pytest.fixture(scope="module")
def comparison():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LewisWarning)
        return compare(WIGLEY_DATA)


def _check(rows, kmin, tol):
    for key, exp, strip in rows:
        if key >= kmin:
            assert abs(strip - exp) <= tol * exp, f"key {key}: strip {strip:.3f} vs exp {exp:.3f}"


def test_wigley_zero_speed_heave(comparison):
    _check(comparison["zero-speed heave z/zeta"], 1.0, 0.15)


def test_wigley_zero_speed_pitch(comparison):
    _check(comparison["zero-speed pitch theta L/(2 pi zeta)"], 1.0, 0.25)


def test_wigley_fn03_heave(comparison):
    _check(comparison["Fn 0.3 heave z/zeta"], 1.25, 0.15)


def test_wigley_fn03_wave_loads(comparison):
    _check(comparison["Fn 0.3 X3/(C33 zeta)"], 0.0, 0.15)
    _check(comparison["Fn 0.3 X5/(k C55 zeta)"], 0.0, 0.15)


def test_wigley_fn03_b33(comparison):
    _check(comparison["Fn 0.3 B33/(rho vol) sqrt(L/g)"], 0.0, 0.15)


_A33_MISS = pytest.mark.xfail(strict=True, reason=(
    "known miss of the 15 % gate with Lewis sections at omega' = 3.34, 3.88, 4.45: strip -16.4 %, -15.5 %, "
    "-15.1 %; the Lewis form of the Wigley section is 5-8 % short in 2-D added mass (capytaine, "
    "tests/test_closefit.py); with close-fit sections every point passes (-8.7 ... -12.1 %)"))


@pytest.mark.parametrize("i", [0, 1, pytest.param(2, marks=_A33_MISS), pytest.param(3, marks=_A33_MISS),
                               pytest.param(4, marks=_A33_MISS)])
def test_wigley_fn03_a33(comparison, i):
    key, exp, strip = comparison["Fn 0.3 A33/(rho vol)"][i]
    assert abs(strip - exp) <= 0.15 * exp, f"omega' {key}: strip {strip:.3f} vs exp {exp:.3f}"


# ---------------------------------------------------------------- ordinary strip theory (Gerritsma & Beukelman 1967)
@pytest.fixture(scope="module")
def estonia():
    from visor_mj.paths import ESTONIA_DIR

    return load_offsets(ESTONIA_DIR / "estonia.toml")


@pytest.mark.parametrize("hull_name", ["wigley", "estonia"])
def test_ordinary_equals_stf_at_zero_speed(hull_name, request):
    # At V = 0 every speed term of both theories vanishes and both use the same 2-D coefficients,
    # Froude-Krylov force and 2-D diffraction force (Haskind): the responses must be identical.
    hull = request.getfixturevalue(hull_name)
    lam = np.linspace(0.4, 3.0, 14) * hull.lpp
    om = np.sqrt(2 * np.pi * G / lam)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LewisWarning)
        for mu in (np.pi, 2.6, np.pi / 2, 0.3):
            s = raos(hull, om, 0.0, mu)
            o = raos(hull, om, 0.0, mu, formulation="ordinary")
            L = hull.lpp
            # pitch and X5 of a fore-aft symmetric hull in beam seas are round-off: scale by heave, X3
            scale = {"heave": 1.0, "pitch": 1.0 / L, "x3": 1.0, "x5": L}
            for name in ("heave", "pitch", "x3", "x5", "a33", "b33", "a35", "b35", "a53", "b53", "a55", "b55"):
                a, b = getattr(s, name), getattr(o, name)
                ref = np.max(np.abs(s.heave if name in ("heave", "pitch") else s.x3 if name in ("x3", "x5") else a))
                np.testing.assert_allclose(b, a, rtol=1e-9, atol=1e-9 * scale.get(name, 1.0) * ref,
                                           err_msg=f"{name} mu={mu}")
    assert "ordinary" in o.formulation and o.meta["formulation"] == "ordinary"


@pytest.mark.parametrize("hull_name, V, rtol", [("wigley", 1.6, 1e-6), ("estonia", 7.717, 2e-2)])
def test_ordinary_coefficients_from_the_dMdx_form(hull_name, V, rtol, request):
    # The sectional force -D/Dt[M' Dz/Dt] - N' Dz/Dt (D/Dt = d/dt - V d/dx, z = xi3 + x xi5) integrated
    # directly with a finite-difference dM'/dx must reproduce raos()'s folded coefficients
    # (F_j = -(-w^2 A_jk - i w B_jk) xi_k). The jump of M' at a transom is excluded, as with transom terms.
    from visor_mj.hull import hydrostatics
    from visor_mj.strip import section_data

    hull = request.getfixturevalue(hull_name)
    om = np.sqrt(2 * np.pi * G / (np.array([0.6, 1.0, 1.5, 2.0]) * hull.lpp))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LewisWarning)
        r = raos(hull, om, V, np.pi, formulation="ordinary")
        sec = section_data(hull, warn=False, lcg=hydrostatics(hull).lcg_m)
    we = r.omega_e
    a, b = lewis_heave_coefficients(sec.a1[:, None], sec.a3[:, None], sec.ms[:, None], we[None, :], rho=hull.rho)
    x = sec.x[:, None]
    ax = np.gradient(a, sec.x, axis=0)
    iw = -1j * we[None, :]
    for k, (W, DW) in {3: (iw + 0 * x, iw * iw + 0 * x), 5: (iw * x - V, iw * (iw * x - V) - V * iw)}.items():
        f = -a * DW - (b - V * ax) * W
        F3 = np.trapezoid(f, sec.x, axis=0)
        F5 = np.trapezoid(x * f, sec.x, axis=0)
        A3, B3 = (r.a33, r.b33) if k == 3 else (r.a35, r.b35)
        A5, B5 = (r.a53, r.b53) if k == 3 else (r.a55, r.b55)
        np.testing.assert_allclose(F3, we**2 * A3 + 1j * we * B3, rtol=rtol)
        np.testing.assert_allclose(F5, we**2 * A5 + 1j * we * B5, rtol=rtol)


def test_ordinary_bad_formulation(wigley):
    with pytest.raises(VisorInputError, match="formulation"):
        raos(wigley, 3.0, 0.0, np.pi, formulation="scores")


@pytest.fixture(scope="module")
def ordinary_fn03():
    return wigley_fn03(WIGLEY_DATA, "ordinary")


def test_wigley_fn03_heave_ordinary(ordinary_fn03):
    _check(ordinary_fn03["Fn 0.3 heave z/zeta"], 1.25, 0.15)


def test_wigley_fn03_wave_loads_ordinary(ordinary_fn03):
    _check(ordinary_fn03["Fn 0.3 X3/(C33 zeta)"], 0.0, 0.15)
    _check(ordinary_fn03["Fn 0.3 X5/(k C55 zeta)"], 0.0, 0.15)


@pytest.mark.parametrize("formulation", ["stf", "ordinary"])
def test_long_wave_limit_at_speed(wigley, formulation):
    # lambda = 40 L at Fn 0.3: the ship still follows the wave surface (heave 1, pitch = wave slope)
    lam = 40 * wigley.lpp
    om = np.sqrt(2 * np.pi * G / lam)
    k = om**2 / G
    V = 0.3 * math.sqrt(G * wigley.lpp)
    for mu, pitch_phase in ((np.pi, -90.0), (0.0, 90.0)):
        r = raos(wigley, om, V, mu, formulation=formulation)
        assert abs(r.heave[0]) == pytest.approx(1.0, abs=0.01)
        assert abs(np.degrees(np.angle(r.heave[0]))) < 1.0
        assert abs(r.pitch[0]) / k == pytest.approx(1.0, abs=0.04)
        assert np.degrees(np.angle(r.pitch[0])) == pytest.approx(pitch_phase, abs=2.0)


@pytest.mark.slow
def test_wigley_a33_approaches_3d_bem_as_frequency_grows():
    """Strip theory is the high-frequency (short-wave) limit of the 3-D problem: against capytaine's
    zero-speed BEM on the Wigley III surface, the strip-theory heave added mass must get closer as
    omega' grows over Journee's forced-heave frequencies (3-D end effects fade), ending within 10 %.
    Measured: strip/BEM = 0.71, 0.84, 0.88, 0.90, 0.91 at omega' = 2.22 ... 4.45 (README)."""
    pytest.importorskip("capytaine")
    J = load_data(WIGLEY_DATA)
    wp = np.array(J["table_2_III_forced_heave_Fn0.3"])[:, 0]
    hull = wigley_hull()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LewisWarning)
        r = raos(hull, wp * np.sqrt(G / hull.lpp), 0.0, math.pi)
    a_strip = r.a33 / (hull.rho * J["hull"]["displacement_m3"])
    a_bem, _, _ = wigley_bem_heave(wp, nx=60, nz=12, data=J)
    gap = np.abs(1 - a_strip / a_bem)
    assert np.all(np.diff(gap) < 0)
    assert gap[-1] < 0.10


def test_a_positive_rao_argument_is_a_phase_lag_as_documented():
    """xi = Re[R A exp(-i omega_e t)]: with arg R > 0 the response peaks arg R / omega_e *after* the
    wave crest at the origin, a lag. The docstrings said "phase lead" (issue 14, item 7)."""
    import visor_mj.strip as strip
    from visor_mj import seastate as ss
    from visor_mj.cli import build_parser

    comps = ss.draw_components("jonswap", 4.0, 8.0, n=1, seed=3)
    V, mu = 7.7, math.pi
    we = float(comps.encounter(V, mu)[0])
    alpha = 0.6
    t = np.arange(0.0, 2 * 2 * math.pi / we, 1e-3)
    eta, _, _ = ss.wave_kinematics(comps, t, x=0.0, y=0.0, speed_mps=V, heading_rad=mu)
    xi, _, _ = ss.response_kinematics(comps, np.array([np.exp(1j * alpha)]), t, V, mu)
    t_crest = t[np.argmax(eta[: t.size // 2])]
    later = t >= t_crest
    t_peak = t[later][np.argmax(xi[later][: t.size // 2])]
    assert t_peak - t_crest == pytest.approx(alpha / we, abs=2e-3)   # after the crest: a lag
    for doc in (strip.__doc__, strip.RAOResult.__doc__):
        assert "phase lag" in doc and "phase lead" not in doc
    subs = next(a for a in build_parser()._actions if a.__class__.__name__ == "_SubParsersAction")
    desc = subs.choices["rao"].description
    assert "phase lag" in desc and "lead" not in desc
