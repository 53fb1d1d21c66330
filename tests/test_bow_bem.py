"""The visor as part of the wetted bow (visor_mj.bow_bem, issue 18 deliverable 1): the panel mesh,
the summation and reciprocity identities of the visor-panel pressure integrals, the 2-D strip
check, a coarse regeneration of the shipped table, and the table loader.

Run alone with ``OMP_NUM_THREADS=2 PYTHONPATH=$PWD/src pytest tests/test_bow_bem.py``; the
capytaine tests take 1-2 min on 2 cores."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from visor_mj import bow_bem as bb
from visor_mj.paths import ESTONIA_DIR
from visor_mj.validation import estonia_hull as M
from visor_mj.visor import VisorGeometry

TWO_PI = 2.0 * math.pi


@pytest.fixture(scope="module")
def lines():
    return M.shipped_lines()


@pytest.fixture(scope="module")
def shipped():
    return bb.load_bow_tables()


# ----------------------------------------------------------------------------------------------
# Mesh (no capytaine)
# ----------------------------------------------------------------------------------------------
def _area_vectors(V, F):
    tri = V[F]
    return 0.5 * np.cross(tri[:, 2] - tri[:, 0], tri[:, 3] - tri[:, 1]), tri.mean(axis=1)


def test_half_mesh_closes_the_hull_of_hull_stl_plus_the_visor_above_the_deck(lines):
    """Volume by the divergence theorem over the port half (the centre plane adds nothing to
    y n_y): the hull of hull.stl (built from the same lines by another mesher, up to the deck)
    plus the part of the visor above the deck (closed form of VisorGeometry)."""
    g = VisorGeometry(**json.loads((ESTONIA_DIR / "hull_provenance.json").read_text())["visor_geometry"])
    hull_stl_volume = json.loads((ESTONIA_DIR / "hull_provenance.json").read_text())["mesh"]["volume_m3"]
    expected = hull_stl_volume + float(g.volume_exact(15.4) - g.volume_exact(14.3))
    V, F, T = bb.bow_half_mesh(lines, 0.6, top="deck")
    n, c = _area_vectors(V, F)
    assert 2 * np.sum(c[:, 1] * n[:, 1]) == pytest.approx(expected, rel=3e-3)
    assert 2 * np.sum(c[:, 0] * n[:, 0]) == pytest.approx(expected, rel=3e-3)
    # outward normals: the port side faces +y
    assert np.all(n[:, 1] >= -1e-9)


def test_visor_panels_are_the_visor_surface(lines):
    """The tagged panels cover the visor's outer surface: with the deck variant, sides + top +
    the back face above the deck = the closed visor mesh minus its back bulkhead below the deck."""
    g = lines.v
    from visor_mj.visor import visor_mesh

    vm = visor_mesh(g, n_z=60, n_s=80, n_y=40)
    z = np.linspace(g.z_low, 14.3, 4001)
    back_below_deck = float(np.trapezoid(2 * g.bulkhead_half_breadth(z), z))
    V, F, T = bb.bow_half_mesh(lines, 0.45, top="deck")
    n, c = _area_vectors(V, F)
    a = np.linalg.norm(n, axis=1)
    assert 2 * a[T].sum() == pytest.approx(vm.area - back_below_deck, rel=5e-3)
    # every visor panel lies forward of the bulkhead and above z_low, no other panel does both
    inside = (c[:, 0] > g.x_bulkhead - 1e-9) & (c[:, 2] > g.z_low) & (c[:, 2] <= g.z_top + 1e-9)
    assert np.all(inside[T])
    side = inside & ~T & (np.abs(n[:, 1]) > 1e-9 * a)
    assert not np.any(side & (c[:, 2] < 14.3))  # below the deck, the region is all visor


def test_pose_puts_the_water_at_d_at_the_visor_centre():
    P = bb.hull_particulars()
    pose = bb.waterline_pose(12.0, P)
    r = np.array([[bb.VISOR_CENTRE_X, 0.0, 12.0], [P.lcg, 0.0, float(P.trim_line(P.lcg))]])
    np.testing.assert_allclose(pose.to_earth(r)[:, 2], 0.0, atol=1e-12)
    assert pose.alpha > 0  # bow down
    assert pose.water_level(bb.VISOR_CENTRE_X) == pytest.approx(12.0)


# ----------------------------------------------------------------------------------------------
# capytaine identities
# ----------------------------------------------------------------------------------------------
cpt = pytest.importorskip("capytaine")


@pytest.fixture(scope="module")
def coarse_level(lines):
    body, info = bb.bow_body(lines, 12.0, bb.COARSE_H)
    c = bb.level_coefficients(body, info, [np.inf, TWO_PI * 0.208], reciprocity=False)
    return body, info, c


def test_summation_check_all_panels_equal_capytaine_heave_added_mass(coarse_level):
    """(a) The integral of −p n_z over ALL hull panels of the per-panel pressure (lid dropped) is
    capytaine's body-level heave added mass and damping, at ω = ∞ and at 0.208 Hz; and the own
    visor-panel integrals equal capytaine's generalised influenced dofs (DofOnSubmesh) on the
    visor panels: the hinge moment and the vertical force."""
    body, info, c = coarse_level
    np.testing.assert_allclose(c["a33_sum"], c["a33_body"], rtol=1e-6)
    np.testing.assert_allclose(c["b33_sum"][1], c["b33_body"][1], rtol=1e-6)
    np.testing.assert_allclose(c["a_theta3"], c["a_open_cpt"], rtol=1e-6)
    np.testing.assert_allclose(c["b_theta3"][1], c["b_open_cpt"][1], rtol=1e-6)
    np.testing.assert_allclose(c["a_vz_earth"], c["a_vz_cpt"], rtol=1e-6)
    # the visor is a small part of the ship, and its hull-frame vertical force is the earth-frame
    # one turned by the trim (cos 4.8 deg) plus the horizontal part
    assert 0 < c["a_z3"][0] < 0.02 * c["a33_body"][0]
    ex, ez = info["e_x"], info["e_z"]
    assert abs(ex @ ez) < 1e-12 and ez[2] == pytest.approx(math.cos(info["pose"].alpha))


def test_signs_heave_up_pulls_the_visor_down_and_forward_and_closes_it(coarse_level):
    _, _, c = coarse_level
    assert c["a_z3"][0] > 0 and c["a_x3"][0] < 0  # F = -A xi'': down and forward for xi'' > 0
    # the vertical force acts forward of the hinge (134.65 m): it closes the visor for heave up
    assert c["a_theta3"][0] > 0
    assert c["b_z3"][1] > 0


def test_reciprocity_of_the_visor_only_modes(lines):
    """(b) Green's reciprocity A_ij = A_ji for generalised modes: the hinge moment on the visor
    panels due to the ship's heave (visor-panel pressure integral) equals the heave force on the
    whole ship radiated by the visor panels alone rotating about the hinge axis (a DofOnSubmesh
    mode, zero normal velocity elsewhere); likewise the vertical force vs the visor-only heave.
    Within 2 % at ω = ∞ and at the VALC106 frequencies, added mass and damping (h = 0.85 m).
    Measured with the table's mesh (provenance "reciprocity"): < 1.2 % (added mass) and < 0.7 %
    (damping) at every frequency for d >= 10 m; at ω = ∞ < 0.4 % from 9 m, < 1.6 % from 7.5 m,
    2.6 % at 7 m (0.1 t); at 7-9 m the finite-frequency values are a few tonnes, pass through
    zero, and differ by up to 12 % (more where a value is near zero)."""
    body, info = bb.bow_body(lines, 12.0, 0.85)
    om = [np.inf] + [TWO_PI * f for f in bb.FREQUENCIES_HZ]
    c = bb.level_coefficients(body, info, om, reciprocity=True)
    np.testing.assert_allclose(c["a_3open"], c["a_theta3"], rtol=0.02)
    np.testing.assert_allclose(c["a_3vz"], c["a_vz_earth"], rtol=0.02)
    np.testing.assert_allclose(c["b_3open"][1:], c["b_theta3"][1:], rtol=0.02)
    np.testing.assert_allclose(c["b_3vz"][1:], c["b_vz_earth"][1:], rtol=0.02)
    # the whole hull rotating about the hinge axis (capytaine RotationDof about the hinge point)
    np.testing.assert_allclose(c["a_3_hinge"], c["a_hinge_3"], rtol=0.02)


def test_strip_check_vertical_added_mass_within_15_percent(lines):
    """(d) 2-D strips through the visor (close-fit conformal sections, infinite frequency, the same
    pitched water surface) against the panel method's infinite-frequency A_z3 at d = 10, 12, 14 m
    (h = 0.85 m, within 0.5 % of the table). Against the table the strips are 6.5-15 % high from
    8.5 to 16 m, largest near the top, and 15-24 % high at 7-8 m where the visor's wet part is a
    small triangle at the stem foot (under 3 t): at the raked stem the flow escapes forward
    round the end (a 3-D end effect strips cannot have), and the wet bow aft of the bulkhead and
    below the visor (forefoot, bulb) shares the flow."""
    ds = bb.bow_visor_coefficients(lines, [10.0, 12.0, 14.0], 0.85, freqs_hz=(), reciprocity=False)
    for i, d in enumerate(ds.d.values):
        s = bb.strip_visor_added_mass(float(d))
        panel = float(ds.a_z3.values[i, 0])
        assert s["a_z3_closefit"] == pytest.approx(panel, rel=0.15), d
        assert s["a_z3_plate"] > s["a_z3_closefit"]  # the plate of the waterline breadth bounds it


def test_coarse_regeneration_reproduces_the_shipped_table(lines, shipped, tmp_path):
    """(c) The designated artefact check: the table rebuilt with coarse panels (h = 1.2 m, about
    half the panels per side of the shipped h = 0.6 m) at three of its levels matches the shipped
    table. Measured h = 1.2 -> 0.6 m differences (provenance "convergence", d = 11 and 14 m):
    A_z3 within 1.3 %, A_x3 within 2.2 %, A_θ3 within 1.2 %, B within 1.1 %, at ω = ∞ and at
    the VALC106 frequencies (and 0.6 -> 0.45 m within 0.6 %). Tolerances 4 % (ω = ∞) and 5 %
    (VALC106 frequencies) leave a margin yet catch a changed geometry, pose, lid or frequency
    (the trim pivot at the AP instead of the CG moves the 0.172 Hz A_z3 by 13 %)."""
    levels = (11.0, 12.0, 14.0)
    tab, prov, _ = bb.build_bow_tables(lines, tmp_path, levels=levels, h=bb.COARSE_H, reciprocity=False)
    assert prov["capytaine_version"] == cpt.__version__
    new = bb.load_bow_tables(tmp_path / "visor_bow_hydro.csv")
    sel = np.isin(np.round(shipped.d, 6), levels)
    assert sel.sum() == len(levels)
    np.testing.assert_allclose(new.d, shipped.d[sel])
    np.testing.assert_allclose(new.columns["trim_deg"], shipped.columns["trim_deg"][sel], rtol=1e-9)
    for col in ("inf_a_z3_kg", "inf_a_x3_kg", "inf_a_theta3_kg_m"):
        np.testing.assert_allclose(new.columns[col], shipped.columns[col][sel], rtol=0.04, err_msg=col)
    for col in ("a_z3_kg", "a_x3_kg", "a_theta3_kg_m", "b_z3_kg_s", "b_x3_kg_s", "b_theta3_kg_m_s"):
        np.testing.assert_allclose(new.columns[col], shipped.columns[col][sel], rtol=0.05, err_msg=col)


# ----------------------------------------------------------------------------------------------
# Loader (e)
# ----------------------------------------------------------------------------------------------
def test_loader_zero_below_the_lower_edge_and_columns(shipped):
    g = VisorGeometry()
    for name in ("a_z3", "inf_a_z3", "a_x3", "a_theta3", "b_z3", "inf_a_theta3"):
        assert float(shipped.value(name, g.z_low - 0.5)) == 0.0
        assert float(shipped.derivative(name, g.z_low - 0.5)) == 0.0
        assert abs(float(shipped.value(name, g.z_low))) < 1.0   # the visor is dry at its lower edge
    assert shipped.d[0] == pytest.approx(g.z_low) and shipped.d[-1] >= g.z_top
    assert float(shipped.inf_a_z3(20.0)) == pytest.approx(float(shipped.inf_a_z3(shipped.d[-1])))
    assert float(shipped.derivative("inf_a_z3", 20.0)) == 0.0
    with pytest.raises(AttributeError):
        shipped.no_such_coefficient  # noqa: B018


def test_loader_added_mass_grows_with_the_water_level(shipped):
    """Infinite-frequency A_z3 grows monotonically over the whole table. The VALC106-frequency
    A_z3 grows from 9 m to the visor top, 15.4 m: below 9 m the wetted visor is a thin strip at
    the waterline, where the pressure of the ship's own radiated wave (ρ g ζ) makes the
    finite-frequency values small and of either sign (a few tonnes, against 300 t at 14 m);
    above the top it levels off (the wall above the visor's top edge takes the rise)."""
    d = np.linspace(6.0, shipped.d[-1], 400)
    assert np.all(np.diff(shipped.inf_a_z3(d)) >= 0)
    mid = (d >= 9.0) & (d <= 15.4)
    assert np.all(np.diff(shipped.a_z3(d[mid])) > 0)
    assert np.all(shipped.inf_a_x3(d[d >= 7.0]) < 0)


def test_loader_derivative_matches_finite_differences(shipped):
    d = np.linspace(7.0, shipped.d[-1] - 0.1, 60)
    eps = 1e-4
    for name in ("inf_a_z3", "a_z3", "b_z3", "inf_a_theta3", "a_x3"):
        fd = (shipped.value(name, d + eps) - shipped.value(name, d - eps)) / (2 * eps)
        np.testing.assert_allclose(shipped.derivative(name, d), fd, rtol=1e-4, atol=1e-3 * np.abs(fd).max(),
                                   err_msg=name)
    np.testing.assert_allclose(shipped.dinf_a_z3_dd(d), shipped.derivative("inf_a_z3", d))


def test_loader_rejects_a_bad_table(tmp_path):
    from visor_mj.errors import VisorInputError

    p = tmp_path / "bad.csv"
    p.write_text("d_m,a_z3_kg\n7,1\n8,2\n")
    with pytest.raises(VisorInputError, match="missing columns"):
        bb.load_bow_tables(p)
