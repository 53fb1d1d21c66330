"""Bow visor geometry, exact hydrostatics, shipped tables, attachments (VALC106 §3.3.1, §5; issue 4).

No capytaine here (see tests/test_bem.py)."""
from __future__ import annotations

import dataclasses
import hashlib
import json

import numpy as np
import pytest
import trimesh

from visor_mj.errors import VisorInputError
from visor_mj.paths import ESTONIA_DIR
from visor_mj.visor import (
    FP_X,
    HYDRO_COLUMNS,
    RHO_SEA,
    VISOR_CENTRE_X,
    G,
    VisorAttachments,
    VisorGeometry,
    VisorTables,
    fit_cubic_from_lower_end,
    hydrostatics_by_clipping,
    load_tables,
    shell_inertia,
    union_volume,
    validate_user_mesh,
    visor_mesh,
)


@pytest.fixture(scope="module")
def geom():
    return VisorGeometry()


@pytest.fixture(scope="module")
def mesh(geom):
    return visor_mesh(geom)


@pytest.fixture(scope="module")
def tables():
    return load_tables()


# --- geometry constraints (VALC106 §3.3.1, §5) ------------------------------------------------
def test_geometry_meets_the_report_constraints(geom, mesh):
    # sharp lower end between 6 and 7 m (Table 3.1 has elements at 7 m), top at 15.4 m
    assert 6.0 <= mesh.vertices[:, 2].min() < 7.0
    assert mesh.vertices[:, 2].max() == pytest.approx(15.4)
    hs = hydrostatics_by_clipping(mesh, [7.0, 12.5, 15.0])
    assert hs["volume_m3"][0] > 0  # still wetted at 7 m
    assert hs["volume_m3"][1] == pytest.approx(150.0, rel=0.10)  # VALC106 §5
    assert hs["volume_m3"][2] == pytest.approx(400.0, rel=0.10)
    # centre 3.44 m forward of the FP: the centroid of the visor volume
    assert VISOR_CENTRE_X == pytest.approx(FP_X + 3.44)
    assert geom.centre_x() == pytest.approx(VISOR_CENTRE_X, abs=0.05)
    full = hydrostatics_by_clipping(mesh, [geom.z_top])
    assert full["buoyancy_x_m"][0] == pytest.approx(VISOR_CENTRE_X, abs=0.05)


def test_sections_are_v_shaped_with_the_flare_high_up(geom):
    z = np.linspace(geom.z_low, geom.z_top, 50)
    b = geom.bulkhead_half_breadth(z)
    assert b[0] == 0.0  # sharp lower end
    db = np.diff(b)
    assert np.all(db > 0) and np.all(np.diff(db) > 0)  # widening faster higher up (flare)


def test_back_bulkhead_is_vertical_and_mesh_fits_the_shape_functions(geom, mesh):
    v = mesh.vertices
    assert v[:, 0].min() == pytest.approx(geom.x_bulkhead)
    back = np.abs(mesh.triangles_center[:, 0] - geom.x_bulkhead) < 1e-9
    assert np.allclose(mesh.face_normals[back], [-1.0, 0.0, 0.0], atol=1e-9)  # vertical, facing aft
    # every vertex lies on or inside the parametric surface (the hull generator uses the same functions)
    assert np.all(np.abs(v[:, 1]) <= geom.half_breadth(v[:, 0], v[:, 2]) + 1e-9)
    z = np.linspace(geom.z_low, geom.z_top, 7)
    assert np.allclose(geom.half_breadth(np.full_like(z, geom.x_bulkhead), z), geom.bulkhead_half_breadth(z))
    assert np.allclose(geom.half_breadth(geom.stem_x(z), z), 0.0)


def test_mesh_is_watertight_outward_and_matches_the_closed_form_volume(geom, mesh):
    assert mesh.is_watertight and mesh.is_winding_consistent
    assert mesh.volume > 0  # outward normals
    assert mesh.volume == pytest.approx(float(geom.volume_exact(geom.z_top)), rel=2e-3)


def test_bad_geometry_parameters_raise_one_line_errors():
    with pytest.raises(VisorInputError, match="z_top"):
        VisorGeometry(z_top=5.0)
    with pytest.raises(VisorInputError, match="b_top"):
        VisorGeometry(b_top=-1.0)


# --- exact clipping ------------------------------------------------------------------------
def test_clipping_hydrostatics_of_a_box_are_exact():
    box = trimesh.creation.box(extents=[4.0, 2.0, 3.0])
    box.apply_translation([10.0, 0.5, 1.5])  # x 8..12, y -0.5..1.5, z 0..3
    hs = hydrostatics_by_clipping(box, [-1.0, 1.2, 3.0, 5.0])
    assert hs["volume_m3"][0] == 0.0
    assert hs["volume_m3"][1] == pytest.approx(4 * 2 * 1.2, rel=1e-12)
    assert hs["waterplane_area_m2"][1] == pytest.approx(8.0, rel=1e-12)
    assert hs["buoyancy_z_m"][1] == pytest.approx(0.6, rel=1e-12)
    assert hs["buoyancy_x_m"][1] == pytest.approx(10.0, rel=1e-12)
    assert hs["buoyancy_y_m"][1] == pytest.approx(0.5, rel=1e-12)
    assert hs["waterplane_x_m"][1] == pytest.approx(10.0, rel=1e-12)
    assert hs["waterplane_y_m"][1] == pytest.approx(0.5, rel=1e-12)
    assert hs["volume_m3"][3] == pytest.approx(24.0)  # above the top: clamped at the full volume


def test_clipping_agrees_with_closed_form_and_dV_dz_is_the_waterplane_area(geom, mesh):
    d = np.linspace(8.0, 15.3, 12)
    hs = hydrostatics_by_clipping(mesh, d)
    np.testing.assert_allclose(hs["volume_m3"], geom.volume_exact(d), rtol=5e-3)
    np.testing.assert_allclose(hs["waterplane_area_m2"], geom.waterplane_area_exact(d), rtol=5e-3)
    h = 1e-3
    dv = (hydrostatics_by_clipping(mesh, d + h)["volume_m3"] - hydrostatics_by_clipping(mesh, d - h)["volume_m3"]) / (2 * h)
    np.testing.assert_allclose(dv, hs["waterplane_area_m2"], rtol=1e-3)
    assert np.allclose(hs["buoyancy_y_m"], 0.0, atol=1e-9)  # port-starboard symmetric


# --- shipped tables --------------------------------------------------------------------------
def assert_current_visor_mesh(prov, mesh):
    """The shipped files of provenance ``prov`` were made from the mesh that ``visor_mesh()``
    makes now: the same geometry parameters, exactly, and the same faces, and the mesh that the
    same generator run wrote (``models/estonia/visor.stl``, float32) face for face within float32
    rounding (10 µm). The mesh's ``mesh_sha256`` in ``prov`` is a record, not compared: it hashes
    the float64 bytes, which are not the same on every machine: on one of this project's (AMD
    EPYC, no AVX-512) the hash differed from the recorded one with the same code, with trimesh
    4.0 to 5.2.5 and numpy 2.3 and 2.4, while the volume agreed to all 17 digits."""
    assert prov["source"]["geometry"] == dataclasses.asdict(VisorGeometry())
    assert prov["mesh_faces"] == len(mesh.faces)
    stl = trimesh.load(ESTONIA_DIR / "visor.stl", process=False, force="mesh")
    assert stl.faces.shape == mesh.faces.shape
    np.testing.assert_allclose(stl.vertices[stl.faces], mesh.vertices[mesh.faces], rtol=0, atol=1e-5)
    assert len(prov["mesh_sha256"]) == 64


def test_shipped_table_columns_and_provenance(mesh):
    header = (ESTONIA_DIR / "visor_hydro.csv").read_text().splitlines()[0]
    assert tuple(header.split(",")) == HYDRO_COLUMNS
    prov = json.loads((ESTONIA_DIR / "visor_hydro_provenance.json").read_text())
    for key in ("mesh_sha256", "capytaine_version", "hull_panels", "frequencies_hz", "command"):
        assert key in prov
    assert prov["frequencies_hz"] == [0.172, 0.208, 0.263]
    assert len(prov["bem_draughts_m"]) >= 12
    # the shipped tables belong to the current geometry (regenerate them after changing it)
    assert_current_visor_mesh(prov, mesh)
    stl = trimesh.load(ESTONIA_DIR / "visor.stl", force="mesh")
    assert stl.is_watertight and stl.volume == pytest.approx(mesh.volume, rel=1e-6)


def test_shipped_table_meets_volume_constraints_and_steps(tables):
    d = tables._d
    assert np.all(np.diff(d) <= 0.1 + 1e-9)
    assert d[0] == pytest.approx(tables.z_low) and d[-1] == pytest.approx(15.4)
    assert float(tables.volume(12.5)) == pytest.approx(150.0, rel=0.10)
    assert float(tables.volume(15.0)) == pytest.approx(400.0, rel=0.10)


def test_tables_zero_below_and_clamped_above(tables):
    lo = tables.z_low - np.array([0.01, 1.0, 5.0])
    for f in (tables.volume, tables.waterplane_area, tables.m33, tables.dm33_dd, tables.b33,
              tables.db33_dd, tables.m11):
        assert np.all(f(lo) == 0.0)
        assert np.allclose(f(np.array([16.0, 20.0])), f(tables.z_top))
    assert np.all(tables.dm33_dd([16.0, 20.0]) == 0.0)
    assert tables.buoyancy_centroid([3.0, 12.0, 20.0]).shape == (3, 3)
    assert tables.waterplane_centroid(12.0).shape == (3,)


def test_cubic_fits_are_nonnegative_zero_at_the_lower_end_and_differentiate_analytically(tables):
    d = np.linspace(tables.z_low, tables.z_top, 400)
    for f, df in ((tables.m33, tables.dm33_dd), (tables.b33, tables.db33_dd)):
        assert f(tables.z_low) == 0.0
        assert np.all(f(d) >= 0.0)
        dd = d[1:-1]
        h = 1e-5
        np.testing.assert_allclose(df(dd), (f(dd + h) - f(dd - h)) / (2 * h), rtol=1e-5, atol=1e-3)
    # the fit represents the panel-method values over the upper half, where the load acts
    up = tables._d > tables.z_low + 0.5 * (tables.z_top - tables.z_low)
    np.testing.assert_allclose(tables.m33(tables._d[up]), tables._m33[up], rtol=0.05)
    np.testing.assert_allclose(tables.b33(tables._d[up]), tables._b33[up], rtol=0.05)


def test_volume_interpolant_is_consistent_with_the_area(tables):
    d = np.linspace(tables.z_low + 0.05, tables.z_top - 0.05, 60)
    h = 1e-4
    dv = (tables.volume(d + h) - tables.volume(d - h)) / (2 * h)
    np.testing.assert_allclose(dv, tables.waterplane_area(d), rtol=0.02, atol=0.05)
    np.testing.assert_allclose(tables.volume(tables._d), tables._vol, rtol=1e-12)


def test_m33_follows_the_displaced_volume(tables):
    """VALC106 §3.3.1/Fig. 3.5: m33 follows closely the displaced volume of the visor."""
    d = np.linspace(tables.z_low + 0.3 * (tables.z_top - tables.z_low), tables.z_top, 30)
    ratio = tables.m33(d) / (RHO_SEA * tables.volume(d))
    assert np.all((ratio > 0.6) & (ratio < 1.3))
    assert np.all(np.diff(tables.m33(d)) > 0) and np.all(tables.b33(d) > 0)


def test_cubic_fit_falls_back_to_nonnegative_coefficients():
    z = np.linspace(0.0, 5.0, 12)
    y = np.where(z < 2.5, 0.0, (z - 2.5) ** 2)  # would make a free cubic negative near 0
    c = fit_cubic_from_lower_end(z, y, 0.0)
    zz = np.linspace(0, 5, 200)
    assert np.all(((c[2] * zz + c[1]) * zz + c[0]) * zz >= -1e-12)


def test_small_nnls_is_the_nonnegative_least_squares_optimum():
    """The subset-enumeration NNLS used by the cubic fit equals scipy's active-set NNLS."""
    from scipy.optimize import nnls

    from visor_mj.visor import _nnls_small

    rng = np.random.default_rng(3)
    n_bound = 0
    for _ in range(300):
        A = rng.normal(size=(9, 3))
        y = rng.normal(size=9)
        ref, _ = nnls(A, y)
        c = _nnls_small(A, y)
        assert np.all(c >= 0)
        np.testing.assert_allclose(c, ref, atol=1e-10)
        n_bound += int(np.any(ref == 0))
    assert n_bound > 50  # the cases exercise the constraint


def test_tables_reject_bad_input():
    with pytest.raises(VisorInputError, match="missing"):
        VisorTables({"draught_m": np.arange(5.0)})
    with pytest.raises(VisorInputError, match="not found"):
        load_tables("/nonexistent/visor_hydro.csv")


# --- attachments -----------------------------------------------------------------------------
def test_shell_inertia_of_a_sphere_is_two_thirds_m_r2():
    s = trimesh.creation.icosphere(subdivisions=4, radius=2.0)
    s.apply_translation([1.0, 2.0, 3.0])
    com, inertia = shell_inertia(s, 10.0)
    np.testing.assert_allclose(com, [1, 2, 3], atol=1e-9)
    np.testing.assert_allclose(inertia, np.eye(3) * 2.0 / 3.0 * 10.0 * 4.0, rtol=2e-3, atol=1e-6)


def test_attachments(geom, mesh):
    a = VisorAttachments()
    assert a.mass_kg == 60000.0
    lo, hi = mesh.bounds
    assert np.all(a.com > lo) and np.all(a.com < hi) and abs(a.com[1]) < 1e-9
    w = np.linalg.eigvalsh(a.inertia)
    assert np.allclose(a.inertia, a.inertia.T) and np.all(w > 0)
    assert w[0] + w[1] >= w[2] - 1e-6  # triangle inequality of a physical body
    assert np.allclose(a.hinge_axis, [0, 1, 0])
    for name, p in a.hinges.items():
        # on the upper deck (14.3 m), at the top aft of the visor, within the visor's top breadth
        assert p[2] == pytest.approx(14.3) and p[0] <= geom.x_bulkhead
        assert abs(p[1]) < geom.bulkhead_half_breadth(geom.z_top)
    assert a.hinges["port"][1] > 0 > a.hinges["starboard"][1]
    assert a.locks["atlantic"][2] == pytest.approx(geom.z_low) and a.locks["atlantic"][1] == 0
    for side, sgn in (("side_port", 1), ("side_starboard", -1)):
        p = a.locks[side]
        assert p[0] == pytest.approx(geom.x_bulkhead) and np.sign(p[1]) == sgn
        assert p[2] < 0.5 * (geom.z_low + geom.z_top)  # low down
        assert abs(p[1]) < geom.bulkhead_half_breadth(p[2])
    for cap in a.lock_capacity_N.values():
        assert cap == pytest.approx(80e3 * G)  # 80 t per device (JAIC ch. 15)
    assert set(a.lock_capacity_N) == {"atlantic", "side_port", "side_starboard"}


# --- user meshes -----------------------------------------------------------------------------
def test_validate_user_mesh_accepts_a_good_mesh_and_names_defects(tmp_path, mesh):
    good = tmp_path / "good.stl"
    mesh.export(good)
    assert validate_user_mesh(good).volume == pytest.approx(mesh.volume, rel=1e-6)

    opened = mesh.copy()
    opened.update_faces(np.arange(len(opened.faces)) != 5)
    opened.export(tmp_path / "open.stl")
    with pytest.raises(VisorInputError, match="not watertight"):
        validate_user_mesh(tmp_path / "open.stl")

    inv = mesh.copy()
    inv.invert()
    inv.export(tmp_path / "inv.stl")
    with pytest.raises(VisorInputError, match="inverted normals"):
        validate_user_mesh(tmp_path / "inv.stl")

    mm = mesh.copy()
    mm.apply_scale(1000.0)
    mm.export(tmp_path / "mm.stl")
    with pytest.raises(VisorInputError, match="units") as exc:
        validate_user_mesh(tmp_path / "mm.stl")
    assert "\n" not in str(exc.value)

    with pytest.raises(VisorInputError, match="not found"):
        validate_user_mesh(tmp_path / "missing.stl")


# --- convex decomposition ------------------------------------------------------------------
def _parts(prefix):
    return [trimesh.load(f, force="mesh") for f in sorted((ESTONIA_DIR / "coacd").glob(f"{prefix}_*.stl"))]


def test_coacd_parts_cover_the_visor(mesh):
    parts = _parts("visor")
    assert len(parts) >= 2 and all(p.is_convex for p in parts)
    uv, se = union_volume(parts, samples=120_000)
    assert uv == pytest.approx(mesh.volume, rel=0.05)
    prov = json.loads((ESTONIA_DIR / "coacd" / "provenance.json").read_text())
    # made from the mesh of the visor tables (the same generator run), which is today's mesh
    tables = json.loads((ESTONIA_DIR / "visor_hydro_provenance.json").read_text())
    assert prov["parts"]["visor"]["mesh_sha256"] == tables["mesh_sha256"]
    assert_current_visor_mesh(tables, mesh)
    assert prov["parts"]["visor"]["mesh_volume_m3"] == pytest.approx(mesh.volume, rel=1e-12)


def test_coacd_parts_cover_the_hull_bow():
    prov = json.loads((ESTONIA_DIR / "coacd" / "provenance.json").read_text())
    if "hull_bow" not in prov["parts"]:
        pytest.skip("hull.stl was not there when the parts were made (rerun make_visor_tables.py --only-coacd)")
    digest = hashlib.sha256((ESTONIA_DIR / "hull.stl").read_bytes()).hexdigest()
    assert prov["hull_file_sha256"] == digest, \
        "hull.stl changed since the coacd parts were made: python scripts/make_visor_tables.py --only-coacd"
    parts = _parts("hull_bow")
    assert all(p.is_convex for p in parts)
    uv, se = union_volume(parts, samples=120_000)
    assert uv == pytest.approx(prov["parts"]["hull_bow"]["mesh_volume_m3"], rel=0.05)


# --- CLI -------------------------------------------------------------------------------------
def test_cli_plot_and_errors(tmp_path, capsys):
    from visor_mj.cli import main

    out = tmp_path / "fig35.png"
    assert main(["visor", "plot", str(out)]) == 0
    assert out.stat().st_size > 10_000
    capsys.readouterr()
    bad = tmp_path / "bad.stl"
    bad.write_text("solid x\nendsolid x\n")
    assert main(["visor", "tables", "--mesh", str(bad), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("visor-mj: error: mesh:")
    assert main(["visor", "plot", str(tmp_path / "x.txt")]) == 2


def test_default_hinges_make_the_stem_normal_load_an_opening_moment():
    """A load normal to the raked stem (VALC106 §5.3: F_x ≈ F_z, aft and up) at the centre of
    buoyancy of the deeply submerged visor opens it about the default hinge axis; hinges at the
    top of the visor forward of the bulkhead would make the same load close it."""
    a = VisorAttachments()
    g = a.geom
    tables = load_tables()
    th = np.arctan2(g.x_stem_top - g.x_stem_foot, g.z_top - g.z_low)  # stem rake from vertical
    f = np.array([-np.cos(th), np.sin(th)])  # inward normal of the stem in the x-z plane
    for d in (11.5, 12.5, 13.5):
        cb = tables.buoyancy_centroid(np.array([d]))[0]
        h = a.hinges["port"]
        rx, rz = cb[0] - h[0], cb[2] - h[2]
        assert rx * f[1] - rz * f[0] > 0  # opening (bow-up) moment about the hinge axis
        h2 = VisorAttachments(hinge_dx=1.0, hinge_z=g.z_top).hinges["port"]
        rx, rz = cb[0] - h2[0], cb[2] - h2[2]
        assert rx * f[1] - rz * f[0] < 0
