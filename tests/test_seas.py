"""Sea options of issue 12: discretisations, many components, directional spreading, scenario keys,
and the Simulator's short-crested and second-order kinematics."""
import math

import numpy as np
import pytest
from scipy import integrate

from visor_mj import seastate as ss
from visor_mj import second_order as so
from visor_mj.errors import VisorInputError
from visor_mj.scenario import CHOICES, PRESETS, default_scenario, parse_scenario

W = np.linspace(1e-3, 40.0, 400001)


# ------------------------------------------------------------------ discretisations
def test_default_draw_is_the_valc106_one_bit_for_bit():
    """The default keeps the §3.1 draws in their order: N offsets, then N phases, nothing else."""
    a = ss.draw_components("jonswap", 4.0, 8.0, n=20, seed=11)
    b = ss.draw_components("jonswap", 4.0, 8.0, n=20, seed=11, discretisation="valc106", spreading="none")
    rng = np.random.default_rng(11)
    u = rng.uniform(0.0, 1.0, size=20)
    phase = rng.uniform(0.0, 2.0 * np.pi, size=20)
    dw = (1.72 - a.bands[0]) / 20
    omega = np.linspace(a.bands[0], 1.72, 21)[:-1] + u * dw
    for c in (a, b):
        assert c.omega.tobytes() == omega.tobytes()
        assert c.phase.tobytes() == phase.tobytes()
        assert c.amp.tobytes() == np.sqrt(2.0 * ss.jonswap(omega, 4.0, 8.0) * dw).tobytes()
        assert c.direction is None


@pytest.mark.parametrize("disc", ss.DISCRETISATIONS)
@pytest.mark.parametrize("spreading", ss.SPREADINGS)
def test_same_seed_same_bytes(disc, spreading):
    kw = dict(n=64, seed=7, discretisation=disc, spreading=spreading, spreading_s=6.0)
    a, b = ss.draw_components("jonswap", 4.0, 8.0, **kw), ss.draw_components("jonswap", 4.0, 8.0, **kw)
    for f in ("omega", "amp", "phase", "bands"):
        assert getattr(a, f).tobytes() == getattr(b, f).tobytes()
    if spreading != "none":
        assert a.direction.tobytes() == b.direction.tobytes()
    c = ss.draw_components("jonswap", 4.0, 8.0, **{**kw, "seed": 8})
    assert not np.array_equal(a.phase, c.phase)


def test_equal_energy_bands_hold_m0_over_n():
    n = 50
    c = ss.draw_components("jonswap", 4.0, 8.0, n=n, seed=3, discretisation="equal_energy")
    S = lambda w: ss.jonswap(w, 4.0, 8.0)
    m0_cut = integrate.quad(S, c.bands[0], c.bands[-1], limit=400)[0]
    per_band = [integrate.quad(S, lo, hi, limit=200)[0] for lo, hi in zip(c.bands[:-1], c.bands[1:])]
    np.testing.assert_allclose(per_band, m0_cut / n, rtol=1e-4)
    np.testing.assert_allclose(c.amp, math.sqrt(2 * m0_cut / n), rtol=1e-6)
    assert c.variance == pytest.approx(m0_cut, rel=1e-6)         # for every seed, not on average
    assert c.variance == pytest.approx(c.m0_fraction * 4.0**2 / 16, rel=1e-3)
    idx = np.searchsorted(c.bands, c.omega) - 1
    np.testing.assert_array_equal(idx, np.arange(n))
    np.testing.assert_allclose(c.domega, np.diff(c.bands))
    assert c.bands[0] == ss.draw_components("jonswap", 4.0, 8.0, n=n, seed=3).bands[0]


def test_fine_grid_is_deterministic_with_random_phases():
    a = ss.draw_components("jonswap", 4.0, 8.0, n=500, seed=1, discretisation="fine")
    b = ss.draw_components("jonswap", 4.0, 8.0, n=500, seed=2, discretisation="fine")
    np.testing.assert_array_equal(a.omega, b.omega)
    np.testing.assert_array_equal(a.amp, b.amp)
    assert not np.array_equal(a.phase, b.phase)
    np.testing.assert_allclose(a.omega, 0.5 * (a.bands[:-1] + a.bands[1:]))
    np.testing.assert_allclose(np.diff(a.omega), a.domega)
    np.testing.assert_allclose(a.amp, np.sqrt(2 * ss.jonswap(a.omega, 4.0, 8.0) * a.domega))
    # the phases are those of the random-frequency draw of the same seed
    np.testing.assert_array_equal(a.phase, ss.draw_components("jonswap", 4.0, 8.0, n=500, seed=1).phase)
    # midpoint rule: Σa²/2 is the m0 between the cut-offs
    assert a.variance == pytest.approx(a.m0_fraction * 1.0, rel=2e-3)


def test_thousand_components_synthesize_in_sub_blocks():
    """N = 1000 at the simulator's 16384-sample chunks exceeds the phasor-table bound: the chunk is
    done in sub-blocks, with the same values as the direct sum and unchanged chunk sizes."""
    c = ss.draw_components("jonswap", 4.0, 8.0, n=1000, seed=5, discretisation="equal_energy")
    assert 1000 * 16384 > ss._BASIS_MAX
    V, mu = 15 * ss.KNOT, np.pi
    we = c.encounter(V, mu)
    ph = c.complex_amplitude * np.exp(1j * c.k * 77.14 * np.cos(mu))
    t0, dt, n = 3600.0, 0.01, 20000
    chunks = list(ss.synthesize(we, {"eta": ph}, dt, n, t0=t0, chunk=16384))
    assert [t.size for t, _ in chunks] == [16384, n - 16384]
    got = [np.concatenate(a) for a in zip(*[ch["eta"] for _, ch in chunks])]
    t = np.concatenate([t for t, _ in chunks])
    np.testing.assert_allclose(t, t0 + np.arange(n) * dt, rtol=0, atol=1e-9)
    sel = np.arange(0, n, 97)
    ref = ss.wave_kinematics(c, t[sel], x=77.14, speed_mps=V, heading_rad=mu)
    for g, r in zip(got, ref):
        assert np.max(np.abs(g[sel] - r)) < 1e-9 * np.max(np.abs(r))


# ------------------------------------------------------------------ spreading
@pytest.mark.parametrize("s", [1.0, 2.0, 10.0, 30.0, 200.0])
def test_spreading_function_is_normalised(s):
    val = integrate.quad(lambda d: ss.spreading_function(d, s), -np.pi, np.pi, limit=400)[0]
    assert val == pytest.approx(1.0, rel=1e-8)
    # C(s) = Γ(s+1)/(2√π Γ(s+½))
    assert ss.spreading_function(0.0, s) == pytest.approx(
        math.gamma(s + 1) / (2 * math.sqrt(math.pi) * math.gamma(s + 0.5))
                                                          if s < 100 else ss._spreading_norm(s), rel=1e-10)
    q = np.array([0.1, 0.5, 0.9])
    d = ss.spreading_quantile(q, s)
    cdf = [integrate.quad(lambda x: ss.spreading_function(x, s), -np.pi, di, limit=400)[0] for di in d]
    np.testing.assert_allclose(cdf, q, atol=1e-6)
    assert d[1] == pytest.approx(0.0, abs=1e-9)


def test_spreading_conserves_the_one_dimensional_spectrum():
    """Σ over directions of the directional spectrum of the components = the 1-D spectrum: each
    frequency keeps the amplitude (and phase) of the long-crested draw of the same seed; and the
    energy per direction follows D: with equal-energy bands and N/M components in each of M
    equal-probability direction sectors, every sector holds exactly m0/M."""
    n, m = 400, 8
    lc = ss.draw_components("jonswap", 4.0, 8.0, n=n, seed=21, discretisation="equal_energy")
    sc = ss.draw_components("jonswap", 4.0, 8.0, n=n, seed=21, discretisation="equal_energy",
                            spreading="cos2s", spreading_s=5.0)
    np.testing.assert_array_equal(sc.omega, lc.omega)
    np.testing.assert_array_equal(sc.amp, lc.amp)
    np.testing.assert_array_equal(sc.phase, lc.phase)
    # 2-D binning (frequency band x direction sector), summed over the directions
    edges = ss.spreading_quantile(np.linspace(0, 1, m + 1), 5.0)
    edges[0], edges[-1] = -np.pi, np.pi
    sector = np.clip(np.searchsorted(edges, sc.direction, side="right") - 1, 0, m - 1)
    band = np.searchsorted(sc.bands, sc.omega) - 1
    E = np.zeros((n, m))
    np.add.at(E, (band, sector), sc.amp**2 / 2)
    np.testing.assert_allclose(E.sum(axis=1), lc.amp**2 / 2, rtol=1e-12)
    np.testing.assert_allclose(E.sum(axis=0), lc.variance / m, rtol=1e-12)
    # fixed 30° sectors: the energy follows ∫D over each (to the 1/N of the stratified draw)
    fixed = np.radians(np.arange(-180, 181, 30))
    got = np.histogram(sc.direction, fixed, weights=sc.amp**2 / 2)[0] / sc.variance
    want = [integrate.quad(lambda d: ss.spreading_function(d, 5.0), lo, hi)[0] for lo, hi in zip(fixed[:-1], fixed[1:])]
    np.testing.assert_allclose(got, want, atol=2.0 / n)


def test_each_component_travels_in_its_own_direction():
    c = ss.draw_components("issc", 4.0, 8.0, n=12, seed=2, spreading="cos2s", spreading_s=3.0)
    V, mu, x, y = 7.7, math.radians(150), 77.14, 3.0
    th = mu + c.direction
    np.testing.assert_allclose(c.encounter(V, mu), c.omega - c.k * V * np.cos(th))
    t = np.linspace(0, 60, 601)
    eta = ss.wave_kinematics(c, t, x, y, V, mu)[0]
    ref = sum(a * np.cos(k * (x * np.cos(h) + y * np.sin(h)) - we * t + e)
              for a, k, h, we, e in zip(c.amp, c.k, th, c.encounter(V, mu), c.phase))
    np.testing.assert_allclose(eta, ref, atol=1e-12)


# ------------------------------------------------------------------ scenario keys
def test_scenario_keys_and_one_line_errors():
    sc = parse_scenario({"sea": {"discretisation": "fine", "order": 2, "components": 300}})
    assert (sc.sea.discretisation, sc.sea.order, sc.sea.spreading) == ("fine", 2, "none")
    assert CHOICES[("sea", "discretisation")] == ss.DISCRETISATIONS
    assert CHOICES[("sea", "spreading")] == ss.SPREADINGS
    assert CHOICES[("sea", "order")] == (1, 2)
    for bad, match in [({"discretisation": "random"}, "sea.discretisation must be one of"),
                       ({"order": 3}, "sea.order must be one of"),
                       ({"order": True}, "sea.order must be 1 or 2"),
                       ({"spreading": "cos2"}, "sea.spreading must be one of"),
                       ({"spreading": "cos2s", "spreading_s": 0.0}, "sea.spreading_s"),
                       ({"spreading": "cos2s", "order": 2, "components": 500}, "at most 200 components")]:
        with pytest.raises(VisorInputError, match=match) as e:
            parse_scenario({"sea": bad})
        assert "\n" not in str(e.value)


def test_presets_sea_part():
    assert PRESETS["valc106"] == {}
    sea = PRESETS["physical"]["sea"]
    assert sea["order"] == 2 and sea["discretisation"] in ss.DISCRETISATIONS and sea["components"] >= 100
    assert "spreading" not in sea           # the model tests were long-crested
    sc = default_scenario("physical")
    assert (sc.sea.order, sc.sea.components, sc.sea.spreading) == (2, sea["components"], "none")
    d = default_scenario("valc106").sea
    assert (d.discretisation, d.order, d.spreading, d.components) == ("valc106", 1, "none", 20)


# ------------------------------------------------------------------ Simulator
@pytest.fixture(scope="module")
def sim_short():
    from visor_mj.sim.simulate import Simulator
    sc = default_scenario().with_(sea={"components": 8, "spreading": "cos2s", "spreading_s": 4.0},
                                  ship={"heading_deg": 150.0}, run={"hours": 0.1, "runs": 1})
    return Simulator(sc)


def test_short_crested_raos_at_each_heading(sim_short):
    from visor_mj.sim.inputs import shipped_hull_sections as _hull_sections
    from visor_mj.strip import raos
    sim = sim_short
    hull, sections = _hull_sections(sim.sc.ship.sections)
    c = sim.components(0)
    we, co = sim.coefficients(c)
    th = sim.mu + c.direction
    np.testing.assert_allclose(we, c.omega - c.k * sim.speed * np.cos(th))
    for i in (0, 3, 7):
        r = raos(hull, c.omega[i:i + 1], sim.speed, float(th[i]), warn=False, sections=sections)
        assert co["heave"][i] == pytest.approx(r.heave[0] * c.complex_amplitude[i], rel=1e-12)
        assert co["pitch"][i] == pytest.approx(r.pitch[0] * c.complex_amplitude[i], rel=1e-12)
    x_b = __import__("visor_mj").loads.X_B
    np.testing.assert_allclose(co["eta"], c.complex_amplitude * np.exp(1j * c.k * x_b * np.cos(th)))
    # a second call is served from the per-Simulator cache
    import visor_mj.strip as strip
    calls = []
    orig = strip.raos
    strip.raos = lambda *a, **k: calls.append(1) or orig(*a, **k)
    try:
        sim.coefficients(c)
    finally:
        strip.raos = orig
    assert calls == []


def test_narrow_spreading_tends_to_the_long_crested_sea():
    from visor_mj.sim.simulate import Simulator
    base = default_scenario().with_(sea={"components": 10}, run={"hours": 0.1, "runs": 1})
    narrow = base.with_(sea={"spreading": "cos2s", "spreading_s": 1e6})
    s0, s1 = Simulator(base), Simulator(narrow)
    c0, c1 = s0.components(0), s1.components(0)
    assert np.max(np.abs(c1.direction)) < 0.01
    _, a = s0.coefficients(c0)
    _, b = s1.coefficients(c1)
    for ch in ("eta", "heave", "pitch"):
        np.testing.assert_allclose(b[ch], a[ch], rtol=0.02, atol=1e-3 * np.max(np.abs(a[ch])))


def test_user_transfer_needs_a_heading_for_short_crested_seas():
    from visor_mj.sim.simulate import Simulator
    sc = default_scenario().with_(sea={"components": 6, "spreading": "cos2s"}, run={"hours": 0.1, "runs": 1})
    one = Simulator(sc, transfer=lambda w: (np.ones_like(w, complex), np.zeros_like(w, complex)))
    with pytest.raises(VisorInputError, match="omega, heading_rad"):
        one.coefficients(one.components(0))
    two = Simulator(sc, transfer=lambda w, h: (np.cos(h) * np.ones_like(w, complex), np.zeros_like(w, complex)))
    c = two.components(0)
    _, co = two.coefficients(c)
    np.testing.assert_allclose(co["heave"], np.cos(two.mu + c.direction) * c.complex_amplitude)


def test_short_crested_orbital_velocity_along_each_direction():
    from visor_mj.sim.simulate import Simulator
    sc = default_scenario().with_(sea={"components": 8, "spreading": "cos2s"}, run={"hours": 0.1, "runs": 1})
    sim = Simulator(sc)
    assert sc.visor.orbital_flow
    sim.flow = object()     # as the bow load model sets it (only tested for not None here)
    c = sim.components(0)
    _, co = sim.coefficients(c)
    np.testing.assert_allclose(co["u_x"], c.omega * np.cos(sim.mu + c.direction) * co["eta"])
    np.testing.assert_allclose(co["w"], -1j * c.omega * co["eta"])


def test_second_order_kinematics_add_the_bound_waves_to_eta_only():
    from visor_mj.sim.simulate import Simulator
    sc1 = default_scenario().with_(sea={"components": 40}, run={"hours": 0.1, "runs": 1})
    sc2 = sc1.with_(sea={"order": 2})
    s1, s2 = Simulator(sc1), Simulator(sc2)
    c = s1.components(0)
    we1, co1 = s1.coefficients(c)
    we2, co2 = s2.coefficients(c)
    assert getattr(co1, "second_order", None) is None and isinstance(co2.second_order, so.SecondOrderPoint)
    k1 = next(s1.kinematics(we1, co1, 120.0, 3000, chunk=3000))
    k2 = next(s2.kinematics(we2, co2, 120.0, 3000, chunk=3000))
    from visor_mj.loads import X_B
    e2 = so.second_order_elevation(c, k1.t[::50], X_B, 0.0, s1.speed, s1.mu)
    for i in range(3):
        np.testing.assert_allclose(k2.eta[i][::50] - k1.eta[i][::50], e2[i], atol=1e-9 * np.max(np.abs(e2[i])))
        np.testing.assert_array_equal(k2.heave[i], k1.heave[i])
        np.testing.assert_array_equal(k2.pitch[i], k1.pitch[i])


def test_second_order_time_step_resolves_the_sum_frequencies():
    """The bound sum-frequency waves reach 2 ω_e,max: a step that resolves the linear sea (10
    samples in its shortest encounter period) can be too coarse for the second-order one."""
    from visor_mj.scenario import parse_scenario

    parse_scenario({"run": {"dt": 0.1}})                          # linear: 0.1 s <= 0.155 s
    with pytest.raises(VisorInputError, match="run.dt"):
        parse_scenario({"sea": {"order": 2}, "run": {"dt": 0.1}})  # order 2: needs <= 0.078 s
    parse_scenario({"sea": {"order": 2}, "run": {"dt": 0.05}})
