"""The bow load model's pieces (visor_mj.bowload, issue 18): closed forms and identities."""
from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

from visor_mj import bowload as B
from visor_mj.errors import VisorInputError
from visor_mj.loads import KNOT, STEADY_REFERENCE_N
from visor_mj.loads import RHO as RHO_W
from visor_mj.seastate import draw_components, synthesize


def _box(lo, hi):
    m = trimesh.creation.box(bounds=[lo, hi])
    assert m.is_watertight and m.volume > 0
    return m


def test_relative_flow_on_a_box_is_the_stagnation_pressure_on_the_faces_it_meets():
    """A box 2 m long (x), 3 m wide, from z = 0 to 4: water level 2 m wets the lower half."""
    box = _box([0.0, -1.5, 0.0], [2.0, 1.5, 4.0])
    t = B.RelativeFlowTable.from_mesh(box, 0.0, 4.0, ref=(0.0, 0.0, 0.0), n=41, n_phi=72)
    front = 3.0 * 2.0                      # wetted area of the face x = 2 (normal +x), 3 m x 2 m
    bottom = 2.0 * 3.0                     # the bottom z = 0 (normal -z)
    # calm-water flow aft (phi = pi) meets only the front face: force -n A = (-A, 0)
    fx, fz, my = t.integrals(np.array([2.0]), np.array([np.pi]))
    assert fx[0] == pytest.approx(-front, rel=1e-9) and abs(fz[0]) < 1e-9
    # its centre: the face's centroid (2, *, 1): M_y = r_z F_x - r_x F_z = 1 * (-6)
    assert my[0] == pytest.approx(-1.0 * front, rel=1e-9)
    # flow aft and up at 30 degrees meets the front face (cos^2 30) and the bottom (sin^2 30)
    phi = np.pi - np.radians(30.0)
    fx, fz, _ = t.integrals(np.array([2.0]), np.array([phi]))
    assert fx[0] == pytest.approx(-front * math.cos(math.radians(30)) ** 2, rel=1e-9)
    assert fz[0] == pytest.approx(bottom * math.sin(math.radians(30)) ** 2, rel=1e-9)
    # between grid angles the interpolation stays within 1 % of the closed form
    phi = np.pi - np.radians(32.5)
    fx, _, _ = t.integrals(np.array([2.0]), np.array([phi]))
    assert fx[0] == pytest.approx(-front * math.cos(phi) ** 2, rel=1e-2)
    # dry below the box, and the level cuts the side faces linearly
    assert t.integrals(np.array([0.0]), np.array([np.pi]))[0][0] == 0.0
    assert t.integrals(np.array([3.0]), np.array([np.pi]))[0][0] == pytest.approx(-9.0, rel=1e-9)


def test_the_relative_flow_coefficient_is_calibrated_to_100_t_at_15_kn():
    box = _box([0.0, -1.5, 0.0], [2.0, 1.5, 4.0])
    # a raked front: a wedge whose front faces forward and down, so that calm flow pushes it up
    wedge = trimesh.Trimesh(vertices=[[0, -1, 0], [0, 1, 0], [0, -1, 14], [0, 1, 14], [6, -1, 14], [6, 1, 14]],
                            faces=[[0, 2, 1], [1, 2, 3], [0, 1, 4], [1, 5, 4], [2, 4, 3], [3, 4, 5],
                                   [0, 4, 2], [1, 3, 5]])
    wedge.fix_normals()
    t = B.RelativeFlowTable.from_mesh(wedge, 0.0, 14.0, ref=(0.0, 0.0, 0.0), n=57).calibrated()
    fx, fz, _ = t.force(np.array([12.0]), np.array([-15 * KNOT]), np.array([0.0]))
    assert fz[0] == pytest.approx(STEADY_REFERENCE_N, rel=1e-9)
    # the rake (6 m over 14 m) sets the ratio of the two components: the face's normal (14, -6)/|.|
    assert fx[0] / fz[0] == pytest.approx(-14.0 / 6.0, rel=1e-6)
    # the force grows as |U|^2: twice the speed, four times the force
    _, fz2, _ = t.force(np.array([12.0]), np.array([-30 * KNOT]), np.array([0.0]))
    assert fz2[0] == pytest.approx(4 * fz[0], rel=1e-12)
    with pytest.raises(VisorInputError):
        B.RelativeFlowTable.from_mesh(box, 0.0, 4.0, ref=(0, 0, 0), n=9).calibrated(draught_m=2.0)


def test_the_orbital_velocity_is_the_deep_water_one_of_each_component():
    comps = draw_components("jonswap", 4.0, 8.0, n=1, seed=5)
    a, w0, eps = comps.amp[0], comps.omega[0], comps.phase[0]
    V, mu, x = 15 * KNOT, math.radians(150.0), 77.0
    k = w0**2 / 9.80665
    we = comps.encounter(V, mu)
    eta = comps.complex_amplitude * np.exp(1j * k * x * math.cos(mu))
    coeffs = {"eta": eta, **B.flow_coefficients(eta, comps.omega, mu)}
    t, ch = next(synthesize(we, coeffs, 0.05, 400))
    theta = k * x * math.cos(mu) - we[0] * t + eps
    np.testing.assert_allclose(ch["eta"][0], a * np.cos(theta), atol=1e-12)
    np.testing.assert_allclose(ch["u_x"][0], a * w0 * math.cos(mu) * np.cos(theta), atol=1e-12)
    # w = the time derivative of eta at a fixed point (not in the moving frame)
    np.testing.assert_allclose(ch["w"][0], a * w0 * np.sin(theta), atol=1e-12)


def _coeffs():
    from visor_mj.bow_bem import BowTables

    d = np.linspace(6.5, 15.4, 12)
    u = d - d[0]
    # linear in the water level, which the monotone cubics reproduce exactly
    cols = {"d_m": d, "trim_deg": 0 * d, "a_z3_kg": 1e3 * u, "a_x3_kg": -300 * u, "a_theta3_kg_m": -2e3 * u,
            "b_z3_kg_s": 50 * u, "b_x3_kg_s": -10 * u, "b_theta3_kg_m_s": -90 * u, "inf_a_z3_kg": 1.2e3 * u,
            "inf_a_x3_kg": -400 * u, "inf_a_theta3_kg_m": -2.5e3 * u}
    return B.BowCoefficients(BowTables(cols), table_hinge=(134.65, 14.3))


def test_impact_on_entry_keeps_only_the_rising_water():
    c = _coeffs()
    d = np.full(5, 10.0)
    xr, xr_t, xr_tt = np.full(5, 1.0), np.array([-2.0, -0.5, 0.0, 0.5, 2.0]), np.zeros(5)
    both = B.momentum_vector(c, d, xr, xr_t, xr_tt, "always")
    entry = B.momentum_vector(c, d, xr, xr_t, xr_tt, "entry")
    for k in B.ROWS:
        np.testing.assert_array_equal(entry[f"lin_{k}"], both[f"lin_{k}"])
        np.testing.assert_array_equal(entry[f"imp_{k}"][xr_t > 0], both[f"imp_{k}"][xr_t > 0])
        assert np.all(entry[f"imp_{k}"][xr_t <= 0] == 0)
    # the impact terms of eq. 15, with dA/dz of the infinite-frequency added mass (1200 kg/m) and
    # dB/dz of the frequency set (50 kg/(m s)): 1200 * 2^2 + 50 * 1 * 2
    assert both["imp_z"][4] == pytest.approx(1200 * 4.0 + 50 * 2.0, rel=1e-9)
    with pytest.raises(VisorInputError):
        B.momentum_vector(c, d, xr, xr_t, xr_tt, "sometimes")


def test_moving_the_hinge_moves_the_moment_by_the_lever_of_the_force():
    c = _coeffs()
    h2 = (140.25, 14.3)
    m = c.moved_to(h2)
    d = np.array([9.0, 12.0])
    a, b = c.coefficients(d), m.coefficients(d)
    rx, rz = 134.65 - h2[0], 0.0
    np.testing.assert_allclose(b["a_t3"], a["a_t3"] + rz * a["a_x3"] - rx * a["a_z3"])
    np.testing.assert_allclose(b["da_t3"], a["da_t3"] + rz * a["da_x3"] - rx * a["da_z3"])
    back = m.moved_to(c.hinge).coefficients(d)
    for k in a:
        np.testing.assert_allclose(back[k], a[k], rtol=1e-12, atol=1e-9)
    # dry below the lowest level, the derivatives zero above the top
    dry = c.coefficients(np.array([6.0, 16.0]))
    assert dry["a_z3"][0] == 0 and dry["da_z3"][1] == 0 and dry["a_z3"][1] > 0


def test_the_point_of_application_reproduces_the_moment():
    fx, fz = np.array([-3.0, 0.0]), np.array([4.0, 0.0])
    my = np.array([7.0, 5.0])            # the second is a pure couple: it is lost (documented)
    px, pz = B._point_on_line(fx, fz, my, 1.0, 2.0, 10.0, 8.0)
    got = (pz - 2.0) * fx - (px - 1.0) * fz
    assert got[0] == pytest.approx(7.0, rel=1e-12)
    assert (px[1], pz[1]) == (10.0, 8.0)


@pytest.fixture(scope="module")
def visor_model():
    from visor_mj.loads import FastTables, PressureTable
    from visor_mj.visor import load_tables, visor_mesh

    tables = load_tables()
    return FastTables(tables), PressureTable.from_mesh(visor_mesh(), tables.z_low, tables.z_top)


def _still_ship(eta):
    z = np.zeros_like(eta)
    return (eta, z, z), (z, z, z), (z, z, z)


@pytest.mark.parametrize("fk", ["valc106", "consistent"])
def test_the_consistent_pressure_counts_the_incident_wave_once(visor_model, fk):
    """A still ship under a wave crest: the water stands at d = T + η + h_bw on the visor. The
    hydrostatic pressure to that surface alone gives Archimedes' force ρg∇(d) (the missing back
    bulkhead is vertical); VALC106 adds ρgη A_wv on top (eq. 14), the incident wave twice."""
    from visor_mj.loads import G, visor_loads

    tables, pressure = visor_model
    eta = np.array([2.0, 4.0, 6.0])
    e, h, p = _still_ship(eta)
    ld = visor_loads(e, h, p, tables, speed_mps=0.0, bow_wave_m=1.33, horizontal="pressure", pressure=pressure,
                     froude_krylov=fk)
    archimedes = RHO_W * G * tables.volume(ld["draught"])
    fk_term = RHO_W * G * tables.waterplane_area(ld["draught"]) * eta
    expect = archimedes if fk == "consistent" else archimedes + fk_term
    np.testing.assert_allclose(ld["fz_a"], expect, rtol=0.01)
    np.testing.assert_allclose(ld["f_froude_krylov"], 0.0 if fk == "consistent" else fk_term, rtol=1e-12)


def test_impact_on_entry_in_the_valc106_model(visor_model):
    from visor_mj.loads import visor_loads

    tables, pressure = visor_model
    n = 200
    t = np.linspace(0, 10, n)
    eta = (5.0 * np.sin(0.8 * t), 4.0 * np.cos(0.8 * t), -3.2 * np.sin(0.8 * t))
    z = np.zeros(n)
    kw = dict(speed_mps=7.7, bow_wave_m=1.33, horizontal="pressure", pressure=pressure)
    a = visor_loads(eta, (z, z, z), (z, z, z), tables, impact="always", **kw)
    b = visor_loads(eta, (z, z, z), (z, z, z), tables, impact="entry", **kw)
    up = a["rel_velocity"] > 0
    assert up.any() and (~up).any() and np.any(a["f_impact"][~up] != 0)
    np.testing.assert_array_equal(b["f_impact"][up], a["f_impact"][up])
    assert np.all(b["f_impact"][~up] == 0)
    np.testing.assert_array_equal(b["f_radiation"], a["f_radiation"])
