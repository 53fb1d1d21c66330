"""The VALC106 eq. (5)-(15) load model, the bow-wave table and the steady-force model (visor_mj.loads)."""
import numpy as np
import pytest

from visor_mj import loads as L
from visor_mj.errors import VisorInputError


class WedgeTables:
    """Stand-in visor: a V-prism (wedge) with vertical sides, length ``ell``, half-breadth
    ``tan_a (d - z0)``: A_wv = 2 ell tan_a u, ∇ = ell tan_a u² (u = d - z0), m33 = c ∇,
    b33 = beta u. Everything analytic, zero below z0, clamped above z1."""

    def __init__(self, z0=6.5, z1=15.4, ell=12.0, tan_a=0.9, c=1010.0 * 0.8, beta=2000.0, x_c=141.0):
        self.z_low, self.z_top = z0, z1
        self.ell, self.ta, self.c, self.beta, self.xc = ell, tan_a, c, beta, x_c

    def _u(self, d):
        return np.clip(np.asarray(d, float) - self.z_low, 0.0, self.z_top - self.z_low)

    def _inside(self, d):
        d = np.asarray(d, float)
        return (d > self.z_low) & (d < self.z_top)

    def volume(self, d): return self.ell * self.ta * self._u(d) ** 2
    def waterplane_area(self, d): return 2 * self.ell * self.ta * self._u(d) * (np.asarray(d) > self.z_low)
    def m33(self, d): return self.c * self.volume(d)
    def dm33_dd(self, d): return self.c * 2 * self.ell * self.ta * self._u(d) * self._inside(d)
    def b33(self, d): return self.beta * self._u(d)
    def db33_dd(self, d): return self.beta * self._inside(d).astype(float)

    def buoyancy_centroid(self, d):
        u = self._u(np.atleast_1d(d))
        return np.column_stack([np.full(u.shape, self.xc), 0 * u, self.z_low + 2 * u / 3])

    def waterplane_centroid(self, d):
        u = self._u(np.atleast_1d(d))
        return np.column_stack([np.full(u.shape, self.xc), 0 * u, self.z_low + u])


def _sines(n=2001, dt=0.01, amp=(1.5, 0.4, 0.02), w=(1.1, 1.1, 1.1), ph=(0.0, 0.7, 2.0)):
    t = np.arange(n) * dt
    out = []
    for a, om, p in zip(amp, w, ph):
        x = a * np.cos(om * t + p)
        out.append((x, -a * om * np.sin(om * t + p), -a * om**2 * np.cos(om * t + p)))
    return t, out


def test_relative_motion_eq5_eq6_and_derivative():
    t, (eta, heave, pitch) = _sines()
    V = 7.7
    xr, xr1, xr2 = L.relative_motion(eta, heave, pitch, x_b=77.14, speed_mps=V)
    np.testing.assert_allclose(xr, eta[0] - heave[0] - 77.14 * pitch[0])
    # eq. 6 carries the convective term V ξ5; ξ̈r is the time derivative of eq. 6
    np.testing.assert_allclose(xr1, eta[1] - heave[1] - 77.14 * pitch[1] + V * pitch[0])
    num = np.gradient(xr1, t)
    np.testing.assert_allclose(xr2[5:-5], num[5:-5], atol=1e-3 * np.abs(xr2).max())


def test_static_pitch_gives_convective_relative_velocity():
    n = 5
    z = (np.zeros(n),) * 3
    pitch = (np.full(n, 0.02), np.zeros(n), np.zeros(n))
    _, xr1, _ = L.relative_motion(z, z, pitch, x_b=77.14, speed_mps=7.7)
    np.testing.assert_allclose(xr1, 7.7 * 0.02)


def test_each_term_against_hand_values():
    tb = WedgeTables()
    d = np.array([5.0, 8.0, 10.0, 16.0])
    xr, xr1, xr2, eta = np.array([0.5, 1.0, -1.0, 2.0]), np.array([2.0, 3.0, -1.5, 1.0]), \
        np.array([-4.0, 2.0, 1.0, 0.0]), np.array([1.0, 2.0, -0.5, 3.0])
    h2, p2 = np.array([0.5, -0.3, 0.2, 0.0]), np.array([0.01, 0.0, -0.02, 0.0])
    st = L.SteadyForceModel(coefficient=0.3)
    T = L.vertical_terms(xr, xr1, xr2, eta, h2, p2, d, tb, speed_mps=7.7, steady=st)
    u = np.clip(d - 6.5, 0, 8.9)
    vol, awp = 12 * 0.9 * u**2, 2 * 12 * 0.9 * u * (d > 6.5)
    rho, g = 1010.0, L.G
    np.testing.assert_allclose(T["f_inertia"], -60000 * (h2 + 77.14 * p2))                  # eq. 8
    np.testing.assert_allclose(T["f_radiation"], tb.m33(d) * xr2 + tb.b33(d) * xr1)         # eq. 9
    np.testing.assert_allclose(T["f_hydrostatic"], rho * g * vol)                           # eq. 11
    np.testing.assert_allclose(T["f_froude_krylov"], rho * g * awp * eta)                   # eq. 14
    np.testing.assert_allclose(T["f_impact"], tb.dm33_dd(d) * xr1**2 + tb.db33_dd(d) * xr * xr1)  # eq. 15
    np.testing.assert_allclose(T["f_steady"], 0.3 * 0.5 * rho * 7.7**2 * awp)
    np.testing.assert_allclose(T["f_weight"], -60000 * g)
    # dry visor (d below the lower end): only inertia and weight remain
    assert T["f_radiation"][0] == T["f_hydrostatic"][0] == T["f_impact"][0] == T["f_steady"][0] == 0.0
    # above the top the derivative terms vanish
    assert T["f_impact"][3] == 0.0


def test_impact_pushes_up_when_submerging():
    tb = WedgeTables()
    d = np.full(3, 10.0)
    xr = np.zeros(3)
    xr1 = np.array([0.5, 2.0, 4.0])
    T = L.vertical_terms(xr, xr1, np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3), d, tb, speed_mps=0.0)
    assert np.all(T["f_impact"] > 0)
    # the momentum term d/dt(m33 ξ̇r) = m33 ξ̈r + dm33/dd ξ̇r²: quadratic in the entry velocity
    np.testing.assert_allclose(T["f_impact"][1] / T["f_impact"][0], 16.0)


def test_visor_loads_total_is_sum_of_terms_and_calm_water_gives_steady_only():
    tb = WedgeTables()
    n = 7
    zero = (np.zeros(n),) * 3
    st = L.SteadyForceModel.calibrated(tb)
    out = L.visor_loads(zero, zero, zero, tb, speed_mps=15 * L.KNOT, bow_wave_m=2.5, calm_draught_m=5.24,
                        steady=st)
    d = 5.24 + 2.5
    np.testing.assert_allclose(out["draught"], d)
    for k in ("f_inertia", "f_radiation", "f_froude_krylov", "f_impact"):
        np.testing.assert_array_equal(out[k], 0.0)
    np.testing.assert_allclose(out["f_steady"], st.force(d, 15 * L.KNOT, tb.waterplane_area(d)))
    np.testing.assert_allclose(out["fz"], sum(out[k] for k in L.TERM_KEYS))
    np.testing.assert_allclose(out["fz_hydro"], out["f_hydrostatic"] + out["f_steady"])
    # report model: F_x = -F_z,hydro (VALC106 §5.3) at the centre of buoyancy
    np.testing.assert_allclose(out["fx"], -out["fz_hydro"])
    np.testing.assert_allclose(out["pz_a"], tb.buoyancy_centroid(d)[0, 2])


def test_fast_tables_match_source():
    tb = WedgeTables()
    ft = L.FastTables(tb)
    d = np.linspace(5.0, 16.0, 3001)
    for name in ("volume", "waterplane_area", "m33", "b33"):
        ref = getattr(tb, name)(d)
        np.testing.assert_allclose(getattr(ft, name)(d), ref, atol=1e-6 * np.abs(ref).max())
    inside = (d > 6.6) & (d < 15.3)
    np.testing.assert_allclose(ft.dm33_dd(d)[inside], tb.dm33_dd(d)[inside], rtol=1e-3)
    assert np.all(ft.volume(d[d < 6.5]) == 0) and np.all(ft.dm33_dd(d[d > 15.4]) == 0)


def test_lerp_rows_is_the_column_by_column_interpolation_bit_for_bit():
    """One gather for all the columns gives each column's v[i] + w·Δ[i], to the last bit, and the
    lookups built on it agree with a plain per-column np.interp."""
    from visor_mj.loads.tables import lerp_rows

    rng = np.random.default_rng(3)
    vals = [rng.standard_normal(50) * 10.0 ** rng.integers(-3, 7) for _ in range(6)]
    difs = [np.append(np.diff(v), 0.0) for v in vals]
    cache: dict = {}
    for cols in ((0, 1, 2, 3, 4, 5), (5, 2), (3,)):
        for size in (0, 1, 7, 1000):
            i = rng.integers(0, 49, size)
            w = rng.random(size)
            got = lerp_rows(vals, difs, cols, i, w, cache)
            assert got.shape == (len(cols), size)
            for row, k in zip(got, cols):
                assert row.tobytes() == (np.take(vals[k], i) + w * np.take(difs[k], i)).tobytes()
    assert set(cache) == {(0, 1, 2, 3, 4, 5), (5, 2), (3,)}
    ft = L.FastTables(WedgeTables())
    d = np.linspace(ft.z_low + 1e-3, ft.z_top - 1e-3, 777)
    for k, col in zip((0, 2, 4), ft.columns(d, (0, 2, 4))):
        np.testing.assert_allclose(col, np.interp(d, ft.grid, ft.table[: ft.grid.size, k]), rtol=1e-12, atol=1e-12)


def test_steady_force_calibration_and_trends():
    tb = WedgeTables()
    st = L.SteadyForceModel.calibrated(tb)
    ref = np.array([L.STEADY_REFERENCE_DRAUGHT_M])
    f15 = st.force(ref, 15 * L.KNOT, tb.waterplane_area(ref))[0]
    assert f15 == pytest.approx(100e3 * L.G, rel=1e-12)          # §3.3.4: about 100 t at 15 kn
    top = np.array([tb.z_top])
    full = L.SteadyForceModel.calibrated(tb, draught_m=None)      # the "fully submerged" reading
    assert full.force(top, 15 * L.KNOT, tb.waterplane_area(top))[0] == pytest.approx(100e3 * L.G, rel=1e-12)
    assert full.coefficient < st.coefficient
    d = np.linspace(6.0, 15.4, 50)
    F = st.table(tb, d, [10, 12, 15, 20])
    assert np.all(F[d <= tb.z_low] == 0)                          # zero until water reaches the visor
    assert np.all(np.diff(F, axis=0) >= 0) and np.all(np.diff(F, axis=1) >= 0)  # grows with d and V
    np.testing.assert_allclose(F[-1, 3] / F[-1, 2], (20 / 15) ** 2)  # stagnation pressure ∝ V²


def test_steady_force_table_override(tmp_path):
    p = tmp_path / "fst.csv"
    p.write_text("draught_m,f_st_kN@10kn,f_st_kN@20kn\n7.0,0,0\n15.0,100,400\n")
    t = L.load_steady_force(p)
    # bilinear: at 11 m and 15 kn, midway in both
    assert t.force(np.array([11.0]), 15 * L.KNOT)[0] == pytest.approx(0.5 * (50e3 + 200e3))
    assert t.force(np.array([6.0]), 15 * L.KNOT)[0] == 0.0
    bad = tmp_path / "bad.csv"
    bad.write_text("speed,x\n1,2\n")
    with pytest.raises(VisorInputError):
        L.load_steady_force(bad)


def test_bow_wave_table_defaults_and_override(tmp_path):
    bw = L.load_bow_wave()
    np.testing.assert_allclose(bw.height([10, 12, 15]), [0.4, 0.65, 1.0])     # Table 4.1
    assert bw.total(15.0) == pytest.approx(1.33)                              # + 0.33 m (§5)
    assert bw.height(13.5) == pytest.approx(0.825)
    assert bw.height(20.0) == pytest.approx(1.0 * (20 / 15) ** 2)             # Froude scaling outside
    p = tmp_path / "bw.csv"
    p.write_text("speed_kn,bow_wave_m\n10,0.5\n15,1.5\n")
    assert L.load_bow_wave(p).height(12.5) == pytest.approx(1.0)
    with pytest.raises(VisorInputError):
        L.load_bow_wave(tmp_path / "missing.csv")


def test_pressure_table_on_a_box_is_archimedes():
    trimesh = pytest.importorskip("trimesh")
    # box 4 m (x) by 3 m (y) by 8 m (z), bottom at z = 7; its aft face (normal -x) is the "bulkhead"
    box = trimesh.creation.box(extents=[4.0, 3.0, 8.0])
    box.apply_translation([140.0, 0.0, 11.0])
    P = L.PressureTable.from_mesh(box, 7.0, 15.0, ref=(138.0, 0.0, 0.0), n=33)
    d = np.array([9.0, 12.0])
    at = P.at(d)
    h = d - 7.0
    np.testing.assert_allclose(at["hs_force"][:, 2], 4 * 3 * h, rtol=1e-9)          # ∫(d−z)(−n_z) = ∇
    np.testing.assert_allclose(at["fk_force"][:, 2], 4 * 3, rtol=1e-9)              # ∫(−n_z) = A_wp
    np.testing.assert_allclose(at["hs_force"][:, 0], -3 * h**2 / 2, rtol=1e-9)      # forward face only
    assert np.all(at["band_normal"][:, 0] < 0)                                        # pushes aft


def test_bad_horizontal_model():
    tb = WedgeTables()
    z = (np.zeros(2),) * 3
    with pytest.raises(VisorInputError, match="horizontal_model"):
        L.visor_loads(z, z, z, tb, speed_mps=1.0, bow_wave_m=0.0, horizontal="nope")


def test_non_finite_kinematics_are_a_clear_error():
    tb = L.FastTables(WedgeTables())
    z = (np.zeros(3),) * 3
    bad = (np.array([0.0, np.nan, 0.0]), np.zeros(3), np.zeros(3))
    with pytest.raises(VisorInputError, match="NaN"):
        L.visor_loads(bad, z, z, tb, speed_mps=1.0, bow_wave_m=0.0, horizontal="report")


def test_pressure_integration_on_the_visor_mesh_matches_its_tables():
    """Archimedes on the real visor: the vertical hydrostatic pressure resultant over the wetted outer
    panels equals ρg∇(d), and the vertical FK resultant ρg A_wv(d) η (eq. 10-14)."""
    visor = pytest.importorskip("visor_mj.visor")
    tb = visor.load_tables()
    mesh = visor.visor_mesh()
    P = L.PressureTable.from_mesh(mesh, tb.z_low, tb.z_top, n=24)
    d = P.draught[4:-2]
    at = P.at(d)
    np.testing.assert_allclose(at["hs_force"][:, 2], tb.volume(d), rtol=0.02, atol=0.5)
    np.testing.assert_allclose(at["fk_force"][:, 2], tb.waterplane_area(d), rtol=0.02, atol=0.5)
    assert np.all(at["hs_force"][:, 0] < 0)          # the water pushes the visor aft, onto the hull


def _clip_reference(tri, level):
    """Plain per-triangle clipping (walk the edges, keep the vertices below and the crossings, fan)."""
    out = []
    for t in tri:
        poly = []
        for a in range(3):
            p, q = t[a], t[(a + 1) % 3]
            if p[2] <= level:
                poly.append(p)
            if (p[2] <= level) != (q[2] <= level):
                poly.append(p + (level - p[2]) / (q[2] - p[2]) * (q - p))
        out += [[poly[0], poly[m], poly[m + 1]] for m in range(1, len(poly) - 1)]
    return np.array(out).reshape(-1, 3, 3)


def test_clip_below_against_a_plain_loop_and_archimedes():
    """The vectorised clipping of the pressure table: the same panels as a plain loop, and on a
    sphere the wetted panels give Archimedes: ∫(h − z)(−n_z) dS = the volume below h (to the
    polyhedron's accuracy) with the waterplane closing the area vector (Σ n dS = −A_wp e_z)."""
    trimesh = pytest.importorskip("trimesh")
    R = 2.0
    sphere = trimesh.creation.icosphere(subdivisions=5, radius=R)
    tri = np.asarray(sphere.triangles)
    for h in (-1.3, 0.0, 0.7, 1.9):
        sub = L._clip_below(tri, h)
        ref = _clip_reference(tri, h)
        key = lambda t: np.lexsort(t.reshape(len(t), -1).T[::-1])  # noqa: E731
        np.testing.assert_allclose(sub[key(sub)], ref[key(ref)], atol=1e-12)
        av = 0.5 * np.cross(sub[:, 1] - sub[:, 0], sub[:, 2] - sub[:, 0])
        vol = np.sum((h - sub.mean(axis=1)[:, 2]) * -av[:, 2])
        cap = np.pi * (R + h) ** 2 * (3 * R - (R + h)) / 3          # spherical cap of height R + h
        assert vol == pytest.approx(cap, rel=0.01)
        np.testing.assert_allclose(av.sum(axis=0)[:2], 0.0, atol=1e-9)
        assert -av.sum(axis=0)[2] == pytest.approx(np.pi * (R * R - h * h), rel=0.01)


def test_pressure_xz_columns_equal_the_full_lookup():
    trimesh = pytest.importorskip("trimesh")
    box = trimesh.creation.box(extents=[4.0, 3.0, 8.0])
    box.apply_translation([140.0, 0.0, 11.0])
    P = L.PressureTable.from_mesh(box, 7.0, 15.0, ref=(138.0, 0.0, 0.0), n=33)
    d = np.linspace(5.0, 17.0, 301)
    at = P.at(d)
    for col, (name, k) in zip(P.xz_at(d), P.XZ):
        np.testing.assert_array_equal(col, at[name][:, k])
    for name in ("hs_force", "fk_force"):
        np.testing.assert_array_equal(at[name][d <= 7.0], 0.0)
        ref = np.stack([np.interp(d, P.draught, getattr(P, name)[:, k]) for k in range(3)], 1)
        np.testing.assert_allclose(at[name][d > 7.0], ref[d > 7.0], rtol=1e-12, atol=1e-12)


def test_pressure_table_prefix_sums_equal_a_brute_force_integration():
    """PressureTable.from_mesh (prefix sums over the panels wholly below each level, clipping only
    the cut ones) against clipping every panel at every level with the plain loop."""
    visor = pytest.importorskip("visor_mj.visor")
    mesh = visor.visor_mesh(n_z=12, n_s=16, n_y=10)
    z_low, z_top, band, ref = 6.5, 15.4, 0.5, np.array([L.X_B_HULL, 0.0, 0.0])
    P = L.PressureTable.from_mesh(mesh, z_low, z_top, ref=ref, n=17, band=band)
    tri = np.asarray(mesh.triangles)
    nrm = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    tri = tri[nrm[:, 0] / np.linalg.norm(nrm, axis=1) > -np.cos(np.radians(10.0))]
    for i, d in enumerate(P.draught[1:], start=1):
        sub = _clip_reference(tri, d)
        f = -0.5 * np.cross(sub[:, 1] - sub[:, 0], sub[:, 2] - sub[:, 0])
        c = sub.mean(axis=1)
        head = d - c[:, 2]
        scale = np.abs(P.hs_force).max()
        np.testing.assert_allclose(P.hs_force[i], (head[:, None] * f).sum(0), atol=1e-12 * scale)
        np.testing.assert_allclose(P.fk_force[i], f.sum(0), atol=1e-12 * np.abs(P.fk_force).max())
        m = np.cross(c - ref, f)
        np.testing.assert_allclose(P.fk_moment[i], m.sum(0), atol=1e-12 * np.abs(P.fk_moment).max())
        np.testing.assert_allclose(P.hs_moment[i], (head[:, None] * m).sum(0), atol=1e-12 * np.abs(P.hs_moment).max())
        bn = f[c[:, 2] >= d - band].sum(0)
        np.testing.assert_allclose(P.band_normal[i], bn / np.linalg.norm(bn), atol=1e-12)
