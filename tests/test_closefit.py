"""Close-fit (N-parameter) conformal sections in visor_mj.strip.

The map x + i y = M_s (zeta + sum a_(2n-1) zeta^-(2n-1)) generalises the Lewis form (N = 2). Checks:

* the fit: a Lewis contour and a semicircle are recovered exactly; on the Wigley section the fit
  converges with the number of terms and keeps the area;
* the map itself: its enclosed area pi/2 M_s^2 (1 - sum k a_k^2) against the polygon of its contour;
  one-to-one exactly when the zeros of dz/dzeta lie inside the unit circle;
* the generalised Ursell-Tasai multipoles: the rigid-wall limit rho pi/2 M_s^2 ((1 + a_1)^2 +
  sum_(n>=2) (2n-1) a_(2n-1)^2) (Landweber & de Macagno 1957), the energy flux of the radiated wave
  B = rho omega pi^2 |A|^2, and the Kramers-Kronig relation (Kotik & Mangulis 1962);
* the 2-D coefficients of the Wigley midship section against capytaine (3-D BEM on long prisms, the
  end effects removed by differencing two lengths; tests/data/wigley_midship_section_capytaine.json);
* strip theory with close-fit sections against Journee (1992) for Wigley III (every gate of issue 3)
  and its long-wave limit.
"""
from __future__ import annotations

import json
import math
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

from visor_mj.errors import VisorInputError
from visor_mj.hull import load_offsets
from visor_mj.strip import (
    LewisWarning,
    _ut_solve,
    closefit_map,
    closefit_maps,
    conformal_added_mass_infinite,
    conformal_admissible,
    conformal_area,
    conformal_contour,
    conformal_heave_coefficients,
    lewis_coefficients,
    lewis_heave_coefficients,
    raos,
    section_data,
)
from visor_mj.validation.sections2d import bem_heave
from visor_mj.validation.wigley import GATES, compare, load_data, wigley_bem_heave, wigley_hull

DATA = Path(__file__).resolve().parent / "data"
WIGLEY_DATA = DATA / "wigley_journee1992.json"  # Journee (1992), tests/data/README.md
G = 9.80665
RHO = 1000.0
B2, D = 0.15, 0.1875          # Wigley III midship section: half-breadth, draught (m)


def _wigley_section(n=60):
    z = np.linspace(0.0, D, n)
    return B2 * (1 - (z / D) ** 2), z


@pytest.fixture(scope="module")
def wigley():
    return load_offsets(DATA / "wigley3.toml")


# ---------------------------------------------------------------- the fit
@pytest.mark.parametrize("b, d, s", [(1.0, 1.3, 0.8), (0.15, 0.1875, 2 / 3), (11.8, 5.5, 0.97), (1.0, 2.0, 0.75)])
def test_closefit_recovers_a_lewis_form(b, d, s):
    a1, a3, ms, _ = lewis_coefficients(b, d, 2 * b * d * s)
    x, y = conformal_contour(np.array([a1, a3]), ms, np.linspace(0, np.pi / 2, 300))
    c, m, rms = closefit_map(x, y, 6)
    assert m == pytest.approx(ms, rel=1e-5)
    np.testing.assert_allclose(c[:2], [a1, a3], atol=1e-5)
    assert np.all(np.abs(c[2:]) < 1e-5)
    assert rms < 1e-5 * b


def test_closefit_of_a_semicircle_is_the_circle():
    th = np.linspace(0, np.pi / 2, 3000)          # polygon sag 2 (1 - cos(pi / 12000)) ~ 7e-8
    c, m, rms = closefit_map(2.0 * np.cos(th), 2.0 * np.sin(th), 8)
    assert m == pytest.approx(2.0, rel=1e-6)
    assert np.all(np.abs(c) < 1e-6)


def test_closefit_converges_on_the_wigley_section():
    lat, dep = _wigley_section()
    om = np.sqrt(np.array([0.25, 0.5, 1.0]) * G / B2)
    rms, a33 = [], []
    for n in (2, 4, 6, 8, 10):
        c, m, r = closefit_map(lat, dep, n)
        rms.append(r)
        a33.append(conformal_heave_coefficients(c, m, om, rho=RHO)[0])
        # the fit keeps beam and draught exactly and the area to 0.5 %
        x, y = conformal_contour(c, m, np.array([0.0, np.pi / 2]))
        assert x[0] == pytest.approx(B2, rel=1e-9) and y[1] == pytest.approx(D, rel=1e-9)
        assert conformal_area(c, m) == pytest.approx(4 / 3 * B2 * D, rel=0.005 if n >= 4 else 0.02)
    assert np.all(np.diff(rms) < 0) and rms[3] < 5e-3 * B2
    np.testing.assert_allclose(a33[4], a33[3], rtol=0.005)   # 8 -> 10 terms: converged


def test_closefit_reduces_the_terms_of_a_map_that_would_fold():
    # a hard-chined box: the many-term least-squares map may loop near the chine; whatever the
    # fit returns must be a one-to-one map that keeps beam and draught
    lat = np.array([1.0, 1.0, 0.0])
    dep = np.array([0.0, 1.0, 1.0])
    c, m, _ = closefit_map(lat, dep, 12)
    assert c is not None and conformal_admissible(c)
    x, y = conformal_contour(c, m, np.array([0.0, np.pi / 2]))
    assert x[0] == pytest.approx(1.0) and y[1] == pytest.approx(1.0)


def test_closefit_maps_batch_equals_single():
    lat, dep = _wigley_section()
    cs, ms, rs = closefit_maps([(lat, dep), (0.5 * lat, 2 * dep)], 6)
    for i, (u, v) in enumerate([(lat, dep), (0.5 * lat, 2 * dep)]):
        c, m, r = closefit_map(u, v, 6)
        np.testing.assert_array_equal(cs[i], c)      # a section's fit is independent of the batch
        assert ms[i] == m and rs[i] == r


# ---------------------------------------------------------------- the map
def test_conformal_area_equals_the_polygon_of_its_contour():
    c = np.array([-0.09, 0.064, -0.02, 0.009, -0.005])
    assert conformal_admissible(c)
    th = np.linspace(0, np.pi / 2, 20001)
    x, y = conformal_contour(c, 1.3, th)
    # quarter contour closed along the axes: shoelace over (x, y) plus the origin; both sides = 2x
    xs, ys = np.append(x, 0.0), np.append(y, 0.0)
    quarter = 0.5 * abs(np.sum(xs * np.roll(ys, -1) - np.roll(xs, -1) * ys))
    assert 2 * quarter == pytest.approx(conformal_area(c, 1.3), rel=1e-6)


def test_admissibility_is_the_zeros_of_dz_dzeta():
    # a1 = 0: dz/dzeta = 0 at zeta^4 = 3 a3, inside the unit circle iff |3 a3| < 1
    assert conformal_admissible(np.array([0.0, 0.3]))
    assert not conformal_admissible(np.array([0.0, 0.34]))
    assert not conformal_admissible(np.array([0.0, -0.34]))
    # Lewis forms inside the admissible sigma band are one-to-one
    for b, d, s in [(1.0, 1.0, 0.6), (11.8, 5.5, 0.97), (1.0, 2.0, 0.5)]:
        a1, a3, _, _ = lewis_coefficients(b, d, 2 * b * d * s, warn=False)
        assert conformal_admissible(np.array([a1, a3]))
    np.testing.assert_array_equal(conformal_admissible(np.array([[0.0, 0.3], [0.0, 0.4]])), [True, False])


# ---------------------------------------------------------------- generalised multipoles
def _maps():
    lat, dep = _wigley_section()
    out = [closefit_map(lat, dep, n)[:2] for n in (4, 8)]
    out.append((np.array([-0.1, 0.05, 0.03]), 1.0))   # a5 != 0
    return out


@pytest.mark.parametrize("k", range(3))
def test_general_map_infinite_frequency_closed_form(k):
    c, m = _maps()[k]
    a, _ = conformal_heave_coefficients(c, m, np.sqrt(3000 * G / m), rho=RHO)
    assert a == pytest.approx(conformal_added_mass_infinite(c, m, rho=RHO), rel=2e-3)


@pytest.mark.parametrize("k", range(3))
def test_general_map_damping_equals_radiated_wave_energy_flux(k):
    c, m = _maps()[k]
    om = np.sqrt(np.array([0.05, 0.2, 0.5, 1.0, 2.0]) * G / m)
    _, bp = conformal_heave_coefficients(c, m, om, rho=RHO)
    _, _, A, _, _ = _ut_solve(np.broadcast_to(c, (om.size, c.size)), np.full(om.size, m), om**2 / G)
    np.testing.assert_allclose(bp, RHO * om * np.pi**2 * np.abs(A) ** 2, rtol=0.01)


def test_general_map_kramers_kronig():
    c, m = _maps()[1]
    sc = np.sqrt(G / B2)
    nu = np.concatenate([np.linspace(1e-4, 1, 2500), np.linspace(1.0004, 40, 5000)]) * sc
    aa, bb = conformal_heave_coefficients(c, m, nu, rho=RHO)
    a_inf = conformal_added_mass_infinite(c, m, rho=RHO)
    for kb in (0.1, 0.25, 0.5, 2.0):
        w = np.sqrt(kb) * sc
        bw = np.interp(w, nu, bb)
        pv = (np.log(abs((nu[-1] - w) / (nu[-1] + w))) - np.log(abs((nu[0] - w) / (nu[0] + w)))) / (2 * w)
        kk = 2 / np.pi * (np.trapezoid((bb - bw) / (nu**2 - w**2), nu) + bw * pv)
        a, _ = conformal_heave_coefficients(c, m, w, rho=RHO)
        assert a - a_inf == pytest.approx(kk, rel=5e-3, abs=2e-3 * a_inf)


def test_lewis_is_the_two_term_map():
    a1, a3, ms, _ = lewis_coefficients(11.8, 5.5, 2 * 11.8 * 5.5 * 0.9)
    om = np.array([0.3, 0.7, 1.5])
    a, b = lewis_heave_coefficients(a1, a3, ms, om, rho=RHO)
    a2, b2 = conformal_heave_coefficients(np.array([a1, a3]), ms, om, rho=RHO)
    np.testing.assert_array_equal(a, a2)
    np.testing.assert_array_equal(b, b2)


# ---------------------------------------------------------------- against capytaine
def test_wigley_section_coefficients_against_capytaine_prisms():
    """The close-fit 2-D coefficients of the Wigley midship section are within 3 % of capytaine's
    per-metre estimate (3220/6440-panel prisms; the BEM added mass fell 1.4-1.7 % from the coarser
    mesh, so the converged gap is smaller). Measured: a' -3.0, -1.7, -1.6 %, b' -0.8, -0.5, +0.2 %.
    The Lewis form of the same section is 5-8 % low in added mass; that is what moves Wigley III's
    A33 (tests/test_strip.py)."""
    ref = json.loads((DATA / "wigley_midship_section_capytaine.json").read_text())
    kb = np.array(ref["Kb"])
    om = np.sqrt(kb * G / B2)
    c, m, _ = closefit_map(*_wigley_section(), 8)
    a, b = conformal_heave_coefficients(c, m, om, rho=RHO)
    area = 4 / 3 * B2 * D
    np.testing.assert_allclose(a / (RHO * area), ref["a_prime"], rtol=0.03)
    np.testing.assert_allclose(b / (RHO * area) * np.sqrt(B2 / G), ref["b_prime"], rtol=0.02)


# ---------------------------------------------------------------- strip theory with close-fit sections
def test_section_data_closefit_and_bad_input(wigley):
    sec = section_data(wigley, sections="closefit", n_terms=6)
    assert sec.mapping == "closefit" and sec.coefs.shape == (wigley.x.size, 6)
    size = np.maximum(sec.half_breadth, sec.draught)
    assert np.all(sec.fit_rms[sec.ok] < 3e-3 * size[sec.ok])     # measured: <= 2.4e-3 with 6 terms
    assert np.all(conformal_admissible(sec.coefs[sec.ok]))
    lew = section_data(wigley, warn=False)
    assert lew.mapping == "lewis" and lew.coefs.shape == (wigley.x.size, 2) and np.all(np.isnan(lew.fit_rms))
    with pytest.raises(VisorInputError, match="sections"):
        section_data(wigley, sections="frank")
    with pytest.raises(VisorInputError, match="n_terms"):
        section_data(wigley, sections="closefit", n_terms=1)
    with pytest.raises(VisorInputError, match="sections"):
        raos(wigley, 3.0, 0.0, math.pi, sections=None)


@pytest.mark.parametrize("formulation", ["stf", "ordinary"])
def test_closefit_long_wave_limit_and_zero_speed_equality(wigley, formulation):
    om = np.array([0.3])                         # lambda = 685 m on a 3 m hull: the hull follows the wave
    r = raos(wigley, om, 0.0, math.pi, sections="closefit", formulation=formulation)
    assert abs(r.heave[0]) == pytest.approx(1.0, abs=0.01)
    assert abs(r.pitch[0]) / (om[0] ** 2 / G) == pytest.approx(1.0, abs=0.04)
    om = np.linspace(3, 8, 6)
    s = raos(wigley, om, 0.0, math.pi, sections="closefit")
    o = raos(wigley, om, 0.0, math.pi, sections="closefit", formulation="ordinary")
    np.testing.assert_allclose(o.heave, s.heave, rtol=1e-9, atol=1e-12)


@pytest.fixture(scope="module")
def comparison_closefit():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LewisWarning)
        return compare(WIGLEY_DATA, sections="closefit"), GATES


def test_wigley_iii_every_gate_with_closefit_sections(comparison_closefit):
    """Issue 3's Wigley III gates (Journee 1992) with close-fit sections: heave and pitch at zero
    speed, heave, X3, X5, A33 and B33 at Fn 0.3. Measured: A33 -8.7 ... -12.1 %, B33 -2.0 ... +13.6 %."""
    res, gates = comparison_closefit
    for name, rows in res.items():
        kmin, tol = gates[name]
        for key, exp, strip in rows:
            if key >= kmin:
                assert abs(strip - exp) <= tol * exp, f"{name} at {key}: strip {strip:.3f} vs exp {exp:.3f}"


def test_rao_cli_sections_option(tmp_path):
    cmd = [sys.executable, "-m", "visor_mj", "rao", str(DATA / "wigley3.toml"),
           "--froude", "0.3", "--lambda-over-l", "1.25", "2", "--json"]
    lew = json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
    cf = json.loads(subprocess.run(cmd + ["--sections", "closefit"], capture_output=True, text=True,
                                   check=True).stdout)
    assert lew["sections"] == "lewis" and cf["sections"] == "closefit"
    hull = load_offsets(DATA / "wigley3.toml")
    r = raos(hull, np.array(cf["omega"]), 0.3 * math.sqrt(G * hull.lpp), math.pi, sections="closefit")
    np.testing.assert_allclose(cf["heave_amp"], np.abs(r.heave), rtol=1e-12)
    bad = subprocess.run(cmd + ["--sections", "closefit", "--terms", "1"], capture_output=True, text=True)
    assert bad.returncode == 2 and "--terms" in bad.stderr and "Traceback" not in bad.stderr


@pytest.mark.slow
def test_wigley_closefit_a33_approaches_3d_bem():
    """With close-fit sections strip theory converges to the 3-D zero-speed A33 of capytaine as
    omega' grows: strip/BEM 0.73, 0.87, 0.92, 0.96, 0.975 at omega' = 2.22 ... 4.45 (Lewis: 0.71 ... 0.91)."""
    pytest.importorskip("capytaine")
    J = load_data(WIGLEY_DATA)
    wp = np.array(J["table_2_III_forced_heave_Fn0.3"])[:, 0]
    hull = wigley_hull()
    r = raos(hull, wp * np.sqrt(G / hull.lpp), 0.0, math.pi, sections="closefit")
    a_strip = r.a33 / (hull.rho * J["hull"]["displacement_m3"])
    a_bem, b_bem, _ = wigley_bem_heave(wp, nx=60, nz=12, data=J)
    gap = np.abs(1 - a_strip / a_bem)
    assert np.all(np.diff(gap) < 0)
    assert gap[-1] < 0.04


@pytest.mark.parametrize("lat, dep, word", [
    ([0.15, 0.0], [0.0], "one length"),
    ([0.15, np.nan, 0.0], [0.0, 0.1, 0.2], "finite"),
    ([0.0, 0.1, 0.0], [0.0, 0.1, 0.2], "waterline"),        # no beam at the waterline
    ([0.15, 0.1, 0.05], [0.0, 0.1, 0.2], "centre plane"),   # does not reach the centre plane
    ([0.15, -0.1, 0.0], [0.0, 0.1, 0.2], ">= 0"),
])
def test_closefit_bad_contour_is_a_one_line_error(lat, dep, word):
    with pytest.raises(VisorInputError, match=word) as exc:
        closefit_map(np.array(lat), np.array(dep), 4)
    assert "\n" not in str(exc.value)


@pytest.mark.slow
def test_capytaine_section_reference_regenerates():
    """The capytaine reference of the Wigley midship section, regenerated on the coarse mesh
    (1296/2576 panels, ~30 s), equals the values shipped in tests/data within 0.5 %; the fine-mesh
    values there come from the same script (its command is recorded in the file)."""
    pytest.importorskip("capytaine")
    ref = json.loads((DATA / "wigley_midship_section_capytaine.json").read_text())
    om = np.sqrt(np.array(ref["Kb"]) * G / B2)
    a1, b1, _ = bem_heave(4.0, om, 0.05, 8)
    a2, b2, _ = bem_heave(8.0, om, 0.05, 8)
    area = 4 / 3 * B2 * D
    a_p = (a2 - a1) / 4.0 / (RHO * area)
    b_p = (b2 - b1) / 4.0 / (RHO * area) * np.sqrt(B2 / G)
    np.testing.assert_allclose(a_p, ref["coarser_mesh"]["a_prime"], rtol=0.005)
    np.testing.assert_allclose(b_p, ref["coarser_mesh"]["b_prime"], rtol=0.005)
