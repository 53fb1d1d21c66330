"""Sea state: spectra, VALC106 §3.1 discretisation, encounter kinematics (issue 2 acceptance)."""
import json
import math
import subprocess
import sys

import numpy as np
import pytest
from scipy import integrate

from visor_mj import seastate as ss
from visor_mj.cli import main
from visor_mj.errors import VisorInputError

W = np.linspace(1e-3, 40.0, 400001)


@pytest.mark.parametrize("name", ["jonswap", "issc"])
@pytest.mark.parametrize("hs,t0", [(4.0, 8.0), (5.5, 8.0), (4.0, 8.5), (1.0, 5.0)])
def test_spectrum_variance_and_peak(name, hs, t0):
    f = ss.jonswap if name == "jonswap" else ss.issc
    S = f(W, hs, t0)
    m0 = integrate.trapezoid(S, W)
    assert m0 == pytest.approx(hs**2 / 16.0, rel=5e-3)
    # the peak sits at 2π/T0 (to the grid spacing)
    assert W[np.argmax(S)] == pytest.approx(2 * np.pi / t0, abs=2 * (W[1] - W[0]))


def test_jonswap_gamma_one_is_two_parameter_form():
    w = np.linspace(0.2, 3.0, 500)
    np.testing.assert_allclose(ss.jonswap(w, 4.0, 8.0, gamma=1.0), ss.issc(w, 4.0, 8.0), rtol=1e-6)


def test_jonswap_is_peakier_than_issc():
    wp = 2 * np.pi / 8.0
    assert ss.jonswap(np.array([wp]), 4, 8)[0] > 1.5 * ss.issc(np.array([wp]), 4, 8)[0]


def test_mean_period_of_bretschneider():
    # analytic: m1/m0 = 1.25**0.25 * Gamma(3/4) * ω_p  ->  T0/T1 = 1.2957
    ratio = 1.25**0.25 * math.gamma(0.75)
    assert ss.modal_from_mean_period(7.0, "issc") / 7.0 == pytest.approx(ratio, rel=1e-4)
    S_t1 = ss.issc(W, 4.0, t1=7.0 / ratio * ratio)  # T1 = 7 s
    m0 = integrate.trapezoid(S_t1, W)
    m1 = integrate.trapezoid(W * S_t1, W)
    assert 2 * np.pi * m0 / m1 == pytest.approx(7.0, rel=2e-3)


def test_user_spectrum_callable_and_table():
    c1 = ss.draw_components(lambda w: ss.issc(w, 4.0, 8.0), hs=4.0, t0=8.0, seed=3)
    c2 = ss.draw_components("issc", hs=4.0, t0=8.0, seed=3)
    np.testing.assert_array_equal(c1.omega, c2.omega)
    np.testing.assert_allclose(c1.amp, c2.amp, rtol=1e-12)
    w = np.linspace(0.3, 2.5, 4000)
    c3 = ss.draw_components((w, ss.issc(w, 4.0, 8.0)), hs=4.0, t0=8.0, seed=3, omega_min=c2.meta["omega_min"])
    np.testing.assert_allclose(c3.amp, c2.amp, rtol=2e-3)


def test_discretisation_follows_valc106():
    c = ss.draw_components("jonswap", 4.0, 8.0, n=20, seed=7)
    assert c.n == 20
    assert c.bands[-1] == pytest.approx(1.72)
    # one frequency in each band, one phase in [0, 2π)
    idx = np.searchsorted(c.bands, c.omega) - 1
    np.testing.assert_array_equal(idx, np.arange(20))
    assert np.all((c.phase >= 0) & (c.phase < 2 * np.pi))
    np.testing.assert_allclose(c.amp, np.sqrt(2 * ss.jonswap(c.omega, 4, 8) * c.domega))
    # lower cut-off leaves 0.1 % of m0 below it
    S = ss.jonswap(W, 4, 8)
    below = integrate.trapezoid(S[W < c.bands[0]], W[W < c.bands[0]]) / integrate.trapezoid(S, W)
    assert below == pytest.approx(1e-3, rel=0.05)
    # ISSC: closed form of the cut-off
    ci = ss.draw_components("issc", 4.0, 8.0, seed=7)
    assert ci.bands[0] == pytest.approx(2 * np.pi / 8 * (1.25 / math.log(1e3)) ** 0.25, rel=1e-3)


def test_record_variance_matches_components():
    c = ss.draw_components("jonswap", 4.0, 8.0, n=20, seed=11)
    V = 15 * ss.KNOT
    we = c.encounter(V, np.pi)
    s1 = s2 = 0.0
    n = 0
    for _, ch in ss.synthesize(we, {"eta": c.complex_amplitude}, 0.1, int(12 * 3600 / 0.1)):
        e = ch["eta"][0]
        s1 += e.sum()
        s2 += e @ e
        n += e.size
    var = s2 / n - (s1 / n) ** 2
    assert var == pytest.approx(c.variance, rel=0.02)


def test_derivatives_agree_with_finite_differences():
    c = ss.draw_components("issc", 4.0, 8.0, seed=2)
    V, mu = 7.7, np.radians(150)
    dt = 1e-3
    t = np.arange(0, 200, dt)
    eta, eta_t, eta_tt = ss.wave_kinematics(c, t, x=77.14, y=3.0, speed_mps=V, heading_rad=mu)
    fd1 = np.gradient(eta, dt)
    fd2 = np.gradient(eta_t, dt)
    sl = slice(2, -2)
    assert np.max(np.abs(fd1[sl] - eta_t[sl])) < 1e-5 * np.max(np.abs(eta_t))
    assert np.max(np.abs(fd2[sl] - eta_tt[sl])) < 1e-5 * np.max(np.abs(eta_tt))


def test_synthesize_matches_direct_sum():
    c = ss.draw_components("jonswap", 4.0, 8.0, seed=5)
    V, mu = 15 * ss.KNOT, np.pi
    we = c.encounter(V, mu)
    phasor = c.complex_amplitude * np.exp(1j * c.k * 77.14 * np.cos(mu))
    t0, dt, n = 50000.0, 0.01, 70000
    got = [np.concatenate(a) for a in zip(*[ch["eta"] for _, ch in ss.synthesize(we, {"eta": phasor}, dt, n, t0=t0, chunk=30000)])]
    t = t0 + np.arange(n) * dt
    ref = ss.wave_kinematics(c, t, x=77.14, speed_mps=V, heading_rad=mu)
    for g, r in zip(got, ref):
        assert np.max(np.abs(g - r)) < 1e-9 * np.max(np.abs(r))


def test_a_cached_phasor_table_gives_the_bits_of_a_new_one():
    """The rows of a run's phasor table serve its windows and single steps: the first m rows of a
    longer table are, to the last bit, the table of m rows made anew, and a window synthesised
    after a long record is the window synthesised alone."""
    from visor_mj.seastate import synthesis

    c = ss.draw_components("jonswap", 4.0, 8.0, seed=11)
    we = c.encounter(15 * ss.KNOT, np.pi)
    synthesis._TABLES.clear()
    for m in (1, 7, 6001):
        fresh = synthesis._phasor_table(we, 0.01, m).copy()
        synthesis._TABLES.clear()
        long = synthesis._phasor_table(we, 0.01, 16384)
        assert synthesis._phasor_table(we, 0.01, m).base is long.base     # served from the cache
        assert fresh.tobytes() == long[:m].tobytes()
        synthesis._TABLES.clear()
    phasor = c.complex_amplitude * np.exp(1j * c.k * 77.14 * np.cos(np.pi))
    coeffs = {"eta": phasor, "heave": 0.3 * phasor}

    def window():
        return [a.tobytes() for _, ch in ss.synthesize(we, coeffs, 0.01, 6001, t0=1234.5, chunk=6001)
                for v in ch.values() for a in v]

    synthesis._TABLES.clear()
    alone = window()
    for _ in ss.synthesize(we, coeffs, 0.01, 40000, chunk=16384):
        pass
    assert len(synthesis._TABLES) == 1 and window() == alone
    # bounded: at most _TABLES_KEPT frequency sets, none larger than _TABLES_MAX_BYTES
    for s in range(5):
        synthesis._phasor_table(we * (1.0 + s / 100), 0.01, 16384)
    assert len(synthesis._TABLES) == synthesis._TABLES_KEPT
    big = ss.draw_components("jonswap", 4.0, 8.0, seed=11, n=100)   # a 26 MB table
    synthesis._phasor_table(big.omega, 0.01, 16384)
    assert all(t.nbytes <= synthesis._TABLES_MAX_BYTES for t in synthesis._TABLES.values())


def test_blocks_of_chunks_are_the_chunks_side_by_side():
    """synthesize(block=k) yields k chunks an array, each computed as alone (its own phase
    reference): the bytes of block=1 concatenated, a partial last chunk included."""
    c = ss.draw_components("jonswap", 4.0, 8.0, seed=3)
    we = c.encounter(15 * ss.KNOT, np.pi)
    coeffs = {"eta": c.complex_amplitude, "pitch": 0.01j * c.complex_amplitude}
    n, chunk = 10 * 1000 + 321, 1000

    def run(block):
        got = list(ss.synthesize(we, coeffs, 0.01, n, t0=17.0, chunk=chunk, block=block))
        return got, [np.concatenate([g[0] for g in got]).tobytes()] + [
            np.concatenate([g[1][k][j] for g in got]).tobytes() for k in coeffs for j in range(3)]

    one, ref = run(1)
    three, got = run(3)
    assert [g[0].size for g in three] == [3000, 3000, 3000, 1321] and len(one) == 11
    assert got == ref
    with pytest.raises(VisorInputError, match="block"):
        next(ss.synthesize(we, coeffs, 0.01, n, chunk=chunk, block=0))


def test_encounter_frequency_direction():
    w = np.linspace(0.4, 1.7, 20)
    V = 15 * ss.KNOT
    head = ss.encounter_frequency(w, V, np.pi)
    follow = ss.encounter_frequency(w, V, 0.0)
    beam = ss.encounter_frequency(w, V, np.pi / 2)
    assert np.all(head > w) and np.all(follow < w)
    np.testing.assert_allclose(beam, w, atol=1e-12)
    np.testing.assert_allclose(head - w, w**2 / ss.G * V)  # eq. (2)


def test_same_seed_bit_identical_and_linear_in_hs():
    a = ss.draw_components("jonswap", 4.0, 8.0, seed=42)
    b = ss.draw_components("jonswap", 4.0, 8.0, seed=42)
    c = ss.draw_components("jonswap", 2.0, 8.0, seed=42)     # (Hs 8 m at 8 s would be a steep sea)
    assert np.array_equal(a.omega, b.omega) and np.array_equal(a.phase, b.phase) and np.array_equal(a.amp, b.amp)
    assert np.array_equal(a.omega, c.omega) and np.array_equal(a.phase, c.phase)
    t = np.arange(0, 600, 0.05)
    ea = ss.wave_kinematics(a, t, 77.14, 0, 7.7, np.pi)[0]
    eb = ss.wave_kinematics(b, t, 77.14, 0, 7.7, np.pi)[0]
    ec = ss.wave_kinematics(c, t, 77.14, 0, 7.7, np.pi)[0]
    assert np.array_equal(ea, eb)
    # halving Hs halves every sample exactly (amplitudes scale by an exact power of two)
    assert np.array_equal(ea, 2.0 * ec)
    np.testing.assert_array_equal(a.scaled(2.0).amp, c.amp)


def test_crest_statistics_follow_rayleigh_for_narrow_band_sea():
    # a narrow-band sea (many components in a narrow band) has Rayleigh-distributed crests
    w = np.linspace(0.7, 0.9, 200)
    spec = (w, np.exp(-((w - 0.8) / 0.03) ** 2))
    c = ss.draw_components(spec, hs=1.0, t0=8.0, n=60, seed=1, omega_min=0.7, omega_max=0.9)
    t = np.arange(0, 24 * 3600, 0.25)
    eta = ss.wave_kinematics(c, t)[0]
    crests, _ = ss.crest_trough(eta)
    hs = 4 * eta.std()
    for a in (0.4 * hs, 0.6 * hs):
        assert np.mean(crests > a) == pytest.approx(float(ss.rayleigh_exceedance(a, hs)), rel=0.15)


def test_zero_upcrossings_of_a_sine():
    t = np.arange(0, 100, 0.01)
    x = np.sin(2 * np.pi * t / 10 - 0.3)
    assert ss.zero_upcrossings(x).size == 10


@pytest.mark.parametrize("kwargs,word", [
    (dict(hs=0.0), "hs"), (dict(hs=-1), "hs"), (dict(t0=0.0), "t0"), (dict(t0=-3), "t0"),
    (dict(n=0), "components"), (dict(spectrum="pm2"), "spectrum"),
])
def test_bad_input_names_parameter(kwargs, word):
    args = dict(spectrum="jonswap", hs=4.0, t0=8.0, n=20, seed=1)
    args.update(kwargs)
    with pytest.raises(VisorInputError, match=word):
        ss.draw_components(**args)


@pytest.mark.parametrize("argv,word", [
    (["--hs", "0"], "hs"), (["--t0", "-1"], "t0"), (["--components", "0"], "components"),
    (["--spectrum", "foo"], "spectrum"), (["--hours", "-2"], "hours"),
])
def test_cli_bad_input_one_line(argv, word):
    r = subprocess.run([sys.executable, "-m", "visor_mj.cli", "sea", *argv], capture_output=True, text=True)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and word in lines[0] and "Traceback" not in r.stderr


def test_cli_json(capsys, tmp_path):
    png = tmp_path / "sea.png"
    rc = main(["sea", "--hs", "4", "--t0", "8", "--speed-kn", "15", "--heading", "180", "--hours", "2",
               "--json", "--plot", str(png)])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert out["hs_measured_m"] == pytest.approx(4 * math.sqrt(out["variance_components_m2"]), rel=0.05)
    # the counted mean encounter period agrees with the spectral (Rice) estimate sqrt(m0/m2)
    assert out["mean_encounter_period_s"] == pytest.approx(out["mean_encounter_period_spectral_s"], rel=0.05)
    assert out["encounters_per_24h"] == pytest.approx(86400 / out["mean_encounter_period_s"], rel=1e-9)
    assert png.stat().st_size > 10000


def test_cli_short_crested_sea_has_each_components_encounter_frequency(capsys):
    """``visor-mj sea --spreading cos2s``: each component meets the ship at ω − k V cos(μ + Δθ_i),
    so in head seas a short-crested sea is met less often than the long-crested one of the same
    seed (cos(π + Δθ) > −1), and the counted encounters follow Rice's rate of those frequencies."""
    common = ["sea", "--hs", "4", "--t0", "8", "--speed-kn", "15", "--heading", "180", "--hours", "2",
              "--components", "60", "--json"]
    assert main(common) == 0
    long = json.loads(capsys.readouterr().out)
    assert main(common + ["--spreading", "cos2s", "--spreading-s", "2"]) == 0
    short = json.loads(capsys.readouterr().out)
    assert short["spreading"] == "cos2s" and long["spreading"] == "none"
    comps = ss.draw_components("jonswap", 4.0, 8.0, n=60, seed=1, spreading="cos2s", spreading_s=2.0)
    V = 15 * ss.KNOT
    we = comps.omega - comps.omega**2 / ss.G * V * np.cos(math.pi + comps.direction)
    np.testing.assert_allclose(short["omega_e_rad_s"], we, rtol=1e-12)
    rice = np.sqrt(np.sum(comps.amp**2 * we**2) / np.sum(comps.amp**2)) / (2 * math.pi) * 86400
    assert short["encounters_per_24h"] == pytest.approx(rice, rel=0.05)
    assert short["encounters_per_24h"] < long["encounters_per_24h"]
    r = subprocess.run([sys.executable, "-m", "visor_mj.cli", "sea", "--spreading", "cos3"], capture_output=True,
                       text=True)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and "spreading" in r.stderr


def test_cli_second_order_sea_is_skewed_as_its_components_say(capsys):
    """``visor-mj sea --order 2``: the crests of the bound-wave sea are higher than its troughs
    are deep; the record's skewness at the moving visor agrees with the phase average of the same
    components (:func:`visor_mj.second_order.skewness`, about 3 k_p σ) within the sampling error
    of 12 h, and the linear record's is near zero."""
    from visor_mj import second_order as so

    common = ["sea", "--hs", "4", "--t0", "8", "--hours", "12", "--components", "100", "--seed", "5",
              "--dt", "0.075", "--json"]
    assert main(common + ["--order", "2"]) == 0
    two = json.loads(capsys.readouterr().out)
    assert main(common) == 0
    one = json.loads(capsys.readouterr().out)
    lam = so.skewness(ss.draw_components("jonswap", 4.0, 8.0, n=100, seed=5))
    assert two["order"] == 2 and two["skewness"] == pytest.approx(lam, rel=0.2)
    assert abs(one["skewness"]) < 0.3 * lam
    assert two["max_crest_m"] - two["max_trough_m"] > one["max_crest_m"] - one["max_trough_m"]
