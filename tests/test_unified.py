"""Unified slender-body theory (Newman 1978) at zero speed: visor_mj.strip.unified_* and raos(unified=True).

Checks, from the kernel up:

* the closed form of the Fourier symbol Lambda(k) against a direct quadrature of its definition with the
  outgoing-wave prescription K -> K + i eps (no use of the closed form's principal values or residues);
* the real-space interaction operator (finite part + Struve/Bessel kernel + local term, Euler's constant
  included) against the Fourier integral (1/2 pi) int q^(k) Lambda(k) e^{ikx} dk for a Gaussian q, and its
  convergence as the stations are refined;
* energy: the unified heave damping equals the power of the 3-D waves that the line of sources q(x)
  radiates, rho omega (1/2 pi) int_{-K}^{K} |q^(k)|^2 K / sqrt(K^2 - k^2) dk;
* reciprocity A35 = A53, B35 = B53 on the fore-aft asymmetric Estonia hull; the short-wave limit
  (unified -> strip theory); convergence in the number of stations; zero speed only;
* against capytaine (slow): Wigley III zero-speed A33, B33 and the head-sea wave loads X3, X5.
  The Estonia cross-check is in test_estonia_hull.py.
"""
from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from scipy import integrate

from visor_mj.errors import VisorInputError
from visor_mj.hull import hydrostatics, load_offsets
from visor_mj.paths import ESTONIA_DIR
from visor_mj.strip import (
    LewisWarning,
    conformal_heave_coefficients,
    interaction_matrix,
    raos,
    section_data,
    unified_lambda,
    unified_radiation,
)
from visor_mj.validation.wigley import load_data, wigley_bem_heave, wigley_bem_wave_loads, wigley_hull

DATA = Path(__file__).resolve().parent / "data"
WIGLEY_DATA = DATA / "wigley_journee1992.json"  # Journee (1992), tests/data/README.md
G = 9.80665


@pytest.fixture(scope="module")
def estonia():
    return load_offsets(ESTONIA_DIR / "estonia.toml")


def _raos(hull, om, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LewisWarning)
        return raos(hull, om, 0.0, math.pi, **kw)


def _lambda_by_quadrature(k, K):
    """-(1/pi) int_0^inf [1/(m - Kc) - 1/(l - Kc)] dl, m = sqrt(l^2 + k^2), Kc = K + i eps (outgoing
    waves for exp(-i omega t)), by adaptive quadrature at eps = 0.004 K and 0.002 K, extrapolated to 0."""
    def at(eps):
        Kc = K + 1j * eps
        f = lambda l: 1 / (math.sqrt(l * l + k * k) - Kc) - 1 / (l - Kc)
        pts = sorted({K, math.sqrt(max(K * K - k * k, 0.0))} - {0.0})
        out = 0j
        for part, unit in ((lambda l: f(l).real, 1.0), (lambda l: f(l).imag, 1j)):
            v = integrate.quad(part, 0.0, 3 * K, points=pts, limit=2000, epsabs=1e-12, epsrel=1e-10)[0]
            v += integrate.quad(part, 3 * K, np.inf, limit=500, epsabs=1e-12)[0]
            out += unit * v
        return -out / math.pi
    return 2 * at(0.002 * K) - at(0.004 * K)


@pytest.mark.parametrize("kr", [0.3, 0.8, 0.97, 1.05, 1.3, 3.0])
def test_lambda_closed_form_matches_the_outgoing_wave_integral(kr):
    K = 0.7
    ref = _lambda_by_quadrature(kr * K, K)
    assert unified_lambda(kr * K, K) == pytest.approx(ref, abs=5e-3 * max(1, abs(ref)))


def test_lambda_vanishes_in_the_2d_limit():
    K = 1.3
    assert abs(unified_lambda(1e-9 * K, K)) < 1e-6
    assert unified_lambda(0.0, K) == 0


def _gauss_fourier(x, K, s):
    """(1/2 pi) int q^(k) Lambda(k) e^{ikx} dk for q = exp(-(xi/s)^2), q^ = sqrt(pi) s exp(-(ks)^2/4)."""
    out = 0j
    for part, unit in ((np.real, 1.0), (np.imag, 1j)):
        # (Lambda is integrably singular at k = K, where the rule may sample an end point)
        f = lambda k: (part(unified_lambda(k if k != K else K * (1 + 1e-12), K))
                       * math.sqrt(math.pi) * s * math.exp(-(k * s) ** 2 / 4))
        v = 0.0
        for a, b in ((0, K), (K, 2 * K), (2 * K, 2 * K + 40 / s)):
            v += integrate.quad(f, a, b, weight="cos", wvar=x, limit=400)[0]
        out += unit * v / math.pi
    return out


@pytest.mark.parametrize("K, s", [(1.0, 1.0), (3.0, 1.0), (0.5, 2.0)])
def test_interaction_matrix_equals_the_fourier_integral(K, s):
    xs = np.linspace(-10 * s, 10 * s, 801)
    D = interaction_matrix(xs, K) @ np.exp(-(xs / s) ** 2)
    for x0 in (0.0, 0.7 * s, 2.0 * s):
        i = int(np.argmin(np.abs(xs - x0)))
        ref = _gauss_fourier(xs[i], K, s)
        assert D[i] == pytest.approx(ref, abs=1e-3 * abs(ref) + 2e-4)


def test_interaction_matrix_converges_with_the_stations():
    K, s = 1.0, 1.0
    ref = _gauss_fourier(0.5, K, s)
    err = []
    for n in (81, 161, 321):     # spacing 0.25, 0.125, 0.0625: x = 0.5 is a station of each
        xs = np.linspace(-10.0, 10.0, n)
        i = int(np.argmin(np.abs(xs - 0.5)))
        err.append(abs((interaction_matrix(xs, K) @ np.exp(-xs**2))[i] - ref))
    assert err[2] < err[1] < err[0] and err[2] < 2e-3


@pytest.mark.parametrize("lam", [0.8, 1.0, 1.5])
def test_unified_damping_is_the_3d_radiated_wave_power(estonia, lam):
    """B33 from the matched inner solutions against the far field of the 3-D sources q(x)."""
    om = math.sqrt(2 * math.pi * G / (lam * estonia.lpp))
    K = om**2 / G
    r = _raos(estonia, [om], unified=True)
    sec = section_data(estonia, warn=False, lcg=hydrostatics(estonia).lcg_m)
    _, _, sig = conformal_heave_coefficients(sec.coefs, sec.ms, np.full(sec.x.size, om), rho=estonia.rho,
                                             return_source=True)
    q, _ = unified_radiation(sec.x, sig, K, np.ones((1, sec.x.size)))
    xf = np.linspace(sec.x[0], sec.x[-1], 40001)
    qf = np.interp(xf, sec.x, q[0].real) + 1j * np.interp(xf, sec.x, q[0].imag)
    th = np.linspace(-math.pi / 2, math.pi / 2, 801)   # k = K sin(th): K dk / sqrt(K^2 - k^2) = K dth
    qh = np.trapezoid(qf[None, :] * np.exp(-1j * np.outer(K * np.sin(th), xf)), xf, axis=1)
    power = estonia.rho * om * K * np.trapezoid(np.abs(qh) ** 2, th) / (2 * math.pi)
    assert r.b33[0] == pytest.approx(power, rel=0.01)
    strip = _raos(estonia, [om])
    assert abs(r.b33[0] / strip.b33[0] - 1) > 0.02   # the check is not trivially the strip damping


def test_unified_coupling_is_reciprocal(estonia):
    om = np.sqrt(2 * np.pi * G / (np.array([0.7, 1.0, 1.5, 2.5]) * estonia.lpp))
    r = _raos(estonia, om, unified=True)
    s = _raos(estonia, om)
    assert np.all(np.abs(r.a35 / s.a35 - 1) > 0.01)    # the interaction changes the coupling ...
    np.testing.assert_allclose(r.a35, r.a53, rtol=5e-3)  # ... and keeps it symmetric
    np.testing.assert_allclose(r.b35, r.b53, rtol=5e-3)


def test_unified_tends_to_strip_theory_in_short_waves(estonia):
    """The interaction fades as K L grows: measured |A33 unified / strip - 1| = 0.12, 6e-4, 0 and
    |B33 ... - 1| = 0.031, 0.016, 0.002 (it oscillates on the way) at omega = 0.6, 2, 6 rad/s."""
    om = np.array([0.6, 2.0, 6.0])
    r, s = _raos(estonia, om, unified=True), _raos(estonia, om)
    gap = np.abs(r.a33 / s.a33 - 1)
    assert gap[0] > 0.05 and gap[2] < 1e-3 and np.all(np.diff(gap) < 0)
    assert abs(r.b33[2] / s.b33[2] - 1) < 5e-3


def test_unified_converges_in_the_number_of_stations():
    om = np.array([2.22, 3.34]) * math.sqrt(G / 3.0)
    a = [_raos(wigley_hull(nx=nx), om, sections="closefit", unified=True).a33 for nx in (41, 81)]
    np.testing.assert_allclose(a[0], a[1], rtol=5e-3)


def test_unified_is_zero_speed_only(estonia):
    with pytest.raises(VisorInputError, match="zero speed") as exc:
        raos(estonia, [0.6], 5.0, math.pi, unified=True, warn=False)
    assert "\n" not in str(exc.value)
    with pytest.raises(VisorInputError, match="True or False"):
        raos(estonia, [0.6], 0.0, math.pi, unified="false", warn=False)


def test_unified_formulations_agree_at_zero_speed(estonia):
    om = [0.5, 0.7]
    a, b = _raos(estonia, om, unified=True), _raos(estonia, om, unified=True, formulation="ordinary")
    np.testing.assert_allclose(a.heave, b.heave, rtol=1e-10)
    np.testing.assert_allclose(a.pitch, b.pitch, rtol=1e-10)
    assert a.meta["unified"] and "Newman" in a.formulation


# ----------------------------------------------------------------- capytaine (slow)
@pytest.mark.slow
def test_wigley_unified_radiation_matches_3d_bem():
    """Zero-speed A33, B33 of Wigley III at Journee's omega' = 2.22 ... 4.45: close-fit strip theory is
    27 % short of capytaine's A33 at omega' = 2.22; with the unified interaction both are within 4 %."""
    pytest.importorskip("capytaine")
    J = load_data(WIGLEY_DATA)
    wp = np.array(J["table_2_III_forced_heave_Fn0.3"])[:, 0]
    hull = wigley_hull()
    norm = hull.rho * J["hull"]["displacement_m3"]
    r = _raos(hull, wp * np.sqrt(G / hull.lpp), sections="closefit", unified=True)
    a_bem, b_bem, _ = wigley_bem_heave(wp, nx=60, nz=12, data=J)
    np.testing.assert_allclose(r.a33 / norm, a_bem, rtol=0.04)
    np.testing.assert_allclose(r.b33 / norm * np.sqrt(hull.lpp / G), b_bem, rtol=0.04)


@pytest.mark.slow
def test_wigley_unified_wave_loads_match_3d_bem():
    """Zero-speed head-sea |X3|, |X5| at lambda/L = 1 ... 2: strip theory is 7-10 % (X3) and 8-20 % (X5)
    above capytaine; with the unified diffraction within 5 %."""
    pytest.importorskip("capytaine")
    lol = np.array([1.0, 1.5, 2.0])
    hull = wigley_hull()
    Xb = wigley_bem_wave_loads(lol)
    r = _raos(hull, np.sqrt(2 * np.pi * G / (lol * hull.lpp)), unified=True)
    np.testing.assert_allclose(np.abs(r.x3), np.abs(Xb[:, 0]), rtol=0.05)
    np.testing.assert_allclose(np.abs(r.x5), np.abs(Xb[:, 1]), rtol=0.05)
