"""The parametric MV Estonia hull (models/estonia): VALC106 Table 2.4 particulars, the visor fit,
the watertight mesh, and a zero-speed cross-check of the strip-theory RAOs against capytaine's
3-D BEM on the same hull surface (infinite depth, head seas; with the unified interaction also bow seas)."""
from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest

from visor_mj.hull import hydrostatics, load_offsets
from visor_mj.paths import ESTONIA_DIR
from visor_mj.strip import LewisWarning, raos
from visor_mj.validation import estonia_hull as M
from visor_mj.visor import VisorGeometry

G = 9.80665


@pytest.fixture(scope="module")
def hull():
    return load_offsets(ESTONIA_DIR / "estonia.toml")


@pytest.fixture(scope="module")
def prov():
    return json.loads((ESTONIA_DIR / "hull_provenance.json").read_text())


@pytest.fixture(scope="module")
def lines():
    return M.shipped_lines()


def test_table_2_4_hydrostatics(hull):
    hs = hydrostatics(hull)
    assert hs.volume_m3 == pytest.approx(12243.0, rel=0.01)          # VALC106 Table 2.4
    assert hs.displacement_kg == pytest.approx(12365e3, rel=0.01)     # 12 365 t at 1.01 t/m3 (§2.3)
    assert abs(hs.lcb_m - 63.7) < 0.5                                 # LCB = LCG = 63.7 m from AP
    assert hull.lcg_m == 63.7 and hull.kg == 10.5 and hull.kyy == pytest.approx(0.25 * 144.8)
    assert hull.draught_at(0.0) == 5.75 and hull.draught_at(137.4) == pytest.approx(5.25)
    # moment equilibrium: no net trimming moment about the CG station (c35 xi5-coupling aside)
    assert hull.mass_kg * G == pytest.approx(hull.rho * G * hs.volume_m3)


def test_main_dimensions(hull):
    sp_b = np.array([np.interp(hull.draught_at(x), hull.z, row) for x, row in zip(hull.x, hull.half_breadth)])
    wet = hull.x[sp_b > 0.05]
    assert wet.max() - wet.min() == pytest.approx(144.8, abs=1.0)     # Lwl
    assert 2 * sp_b.max() == pytest.approx(23.6, rel=0.005)           # Bwl
    assert 2 * hull.half_breadth.max() == pytest.approx(24.2, rel=0.005)  # B at the deck
    assert hull.x.min() < 0 and hull.x.max() > 137.4 + 3.44          # stern overhang and bow overhang
    assert hull.z.max() == pytest.approx(14.3)


def test_bow_is_the_visor(lines, prov):
    v = VisorGeometry(**prov["visor_geometry"])
    z = np.linspace(v.z_low + 0.01, 14.3, 40)
    x = np.linspace(v.x_bulkhead, 150.0, 60)
    X, Z = np.meshgrid(x, z)
    np.testing.assert_allclose(lines.half_breadth(X, Z), v.half_breadth(X, Z), atol=1e-12)
    # the hull aft of the bulkhead meets the bulkhead section continuously
    np.testing.assert_allclose(lines.half_breadth(v.x_bulkhead - 1e-7, z), v.bulkhead_half_breadth(z),
                               atol=1e-4)
    np.testing.assert_allclose(lines.x_fwd(z), v.stem_x(z))


def test_hull_is_current_with_visor_defaults(prov):
    """The shipped hull was generated with today's VisorGeometry() defaults (else rerun
    ``python scripts/make_estonia_hull.py``)."""
    from dataclasses import asdict

    assert prov["visor_geometry"] == asdict(VisorGeometry())


def test_mesh_watertight_outward(hull):
    import trimesh

    m = trimesh.load(ESTONIA_DIR / "hull.stl")
    assert m.is_watertight and m.is_winding_consistent and m.volume > 0
    lo, hi = m.bounds
    assert lo[2] == pytest.approx(0.0, abs=1e-6) and hi[2] == pytest.approx(14.3, abs=1e-6)
    assert hi[1] == pytest.approx(12.1, rel=0.005) and lo[1] == pytest.approx(-12.1, rel=0.005)
    # the mesh below the trimmed waterline holds the offsets' displacement
    cpt = pytest.importorskip("capytaine")
    th = np.arctan((5.25 - 5.75) / 137.4)
    c, s = np.cos(th), np.sin(th)
    x, y, z = np.asarray(m.vertices).T
    V = np.stack([x * c + z * s, y, -x * s + z * c - 5.75 * c], axis=1)  # trimmed waterline -> z = 0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cpt.set_logging("ERROR")
        below = cpt.Mesh(V, np.asarray(m.faces)).immersed_part()
    assert below.volume == pytest.approx(hydrostatics(hull).volume_m3, rel=0.01)


def test_regenerates_shipped_offsets(hull, prov):
    """Fast regeneration: refit the two fullness exponents and rebuild the offsets table."""
    lines = M.fit_lines(visor=VisorGeometry(**prov["visor_geometry"]))
    assert lines.p_e == pytest.approx(prov["fitted"]["entrance_exponent_p_e"], rel=1e-4)
    assert lines.p_r == pytest.approx(prov["fitted"]["run_exponent_p_r"], rel=1e-4)
    h2 = M.make_hull(lines)
    np.testing.assert_allclose(h2.x, hull.x, atol=1e-4)
    np.testing.assert_allclose(h2.half_breadth, hull.half_breadth, atol=2e-5)
    V, F = M.hull_mesh(lines, nu=30, nz=16)
    m = M.to_trimesh(V, F)
    assert m.is_watertight and m.volume > 0


# ----------------------------------------------------------------- capytaine cross-check
LAMBDA_OVER_L = [1.0, 1.25, 1.5, 2.0]


@pytest.fixture(scope="module")
def bem_vs_strip(hull, lines):
    """Zero-speed head-sea heave/pitch RAOs: capytaine (1168 panels) and strip theory."""
    pytest.importorskip("capytaine")
    om = np.sqrt(2 * np.pi * G / (np.array(LAMBDA_OVER_L) * hull.lpp))
    out, _, C, _ = M.bem_head_sea_raos(lines, om, hull.rho, hull.kyy, nu=40, nz=24)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LewisWarning)
        r = raos(hull, om, 0.0, np.pi)
        ru = raos(hull, om, 0.0, np.pi, unified=True)
    return out, r, C, ru


@pytest.mark.slow
def test_bem_hydrostatics_match(bem_vs_strip, hull):
    _, _, C, _ = bem_vs_strip
    hs = hydrostatics(hull)
    assert C[0, 0] == pytest.approx(hs.c33, rel=0.01)
    assert -C[0, 1] == pytest.approx(hs.c35, rel=0.02)  # sign: bow-up pitch
    assert C[1, 1] == pytest.approx(hs.c55, rel=0.01)


_HEAVE_MISS = pytest.mark.xfail(strict=True, reason=(
    "known miss of the 20 % gate at lambda/Lpp = 1.0: strip heave 0.192 m/m vs capytaine 0.245 (-21.6 %; "
    "close-fit sections -24.8 %); with capytaine's added-mass matrix in the strip equations the heave is "
    "0.232: strip A55 / A33 are 0.79 / 0.92 of the 3-D values there (scripts/estonia_bem_checks.py). "
    "The 3-D interaction of the sections (unified theory, test_unified_heave_and_pitch_vs_capytaine) "
    "closes it: -4.9 %"))


@pytest.mark.slow
@pytest.mark.parametrize("i", [pytest.param(0, marks=_HEAVE_MISS), 1, 2, 3])
def test_heave_vs_capytaine(bem_vs_strip, i):
    bem, r, _, _ = bem_vs_strip
    assert abs(r.heave[i]) == pytest.approx(abs(bem[i, 0]), rel=0.20)


@pytest.mark.slow
@pytest.mark.parametrize("i", range(4))
def test_pitch_vs_capytaine(bem_vs_strip, i):
    bem, r, _, _ = bem_vs_strip
    assert abs(r.pitch[i]) == pytest.approx(abs(bem[i, 1]), rel=0.20)


@pytest.mark.slow
@pytest.mark.parametrize("i", range(4))
def test_unified_heave_and_pitch_vs_capytaine(bem_vs_strip, i):
    """Strip theory with the unified-theory 3-D interaction (Newman 1978; raos(unified=True)) against
    capytaine, the issue's 20 % gate. Measured at lambda/Lpp = 1, 1.25, 1.5, 2: heave -4.9, -0.6, +0.6,
    +1.3 % (strip theory -21.5, -1.9, +2.2, +2.0 %), pitch +4.0, +4.3, +3.1, +1.3 % (strip +12.9, +5.9,
    +2.7, +0.8 %)."""
    bem, _, _, ru = bem_vs_strip
    assert abs(ru.heave[i]) == pytest.approx(abs(bem[i, 0]), rel=0.20)
    assert abs(ru.pitch[i]) == pytest.approx(abs(bem[i, 1]), rel=0.20)


@pytest.mark.slow
def test_unified_bow_seas_vs_capytaine(hull, lines):
    """Bow seas (mu = 150 deg, VALC106's second heading), zero speed, lambda/Lpp = 1 ... 2. Measured
    against capytaine (1168 panels): unified heave -0.4 ... +0.4 %, pitch +0.3 ... +1.8 %, |X3| +0.6 ...
    +1.7 %, |X5| +2.5 ... +5.6 % (strip theory: heave -9.0 ... +1.6 %, pitch +0.3 ... +8.9 %, |X3| +14 ...
    +18 %, |X5| +19 ... +41 %)."""
    pytest.importorskip("capytaine")
    mu = math.radians(150.0)
    om = np.sqrt(2 * np.pi * G / (np.array([1.0, 1.25, 1.5, 2.0]) * hull.lpp))
    X, F, _, _ = M.bem_head_sea_raos(lines, om, hull.rho, hull.kyy, nu=40, nz=24, wave_direction=mu)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LewisWarning)
        ru = raos(hull, om, 0.0, mu, unified=True)
        rs = raos(hull, om, 0.0, mu)
    np.testing.assert_allclose(np.abs(ru.heave), np.abs(X[:, 0]), rtol=0.05)
    np.testing.assert_allclose(np.abs(ru.pitch), np.abs(X[:, 1]), rtol=0.05)
    np.testing.assert_allclose(np.abs(ru.x3), np.abs(F[:, 0]), rtol=0.03)
    np.testing.assert_allclose(np.abs(ru.x5), np.abs(F[:, 1]), rtol=0.07)
    assert np.all(np.abs(np.abs(rs.x5) / np.abs(F[:, 1]) - 1) > 0.15)   # strip theory's excitation is not
