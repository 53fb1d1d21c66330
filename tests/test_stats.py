"""Tests of visor_mj.stats: encounters, per-encounter peaks, exceedance and tail fits.

Every expected value is analytic (a known signal, a known distribution), never the code's output.
"""
from __future__ import annotations

import numpy as np
import pytest

from visor_mj import stats
from visor_mj.errors import VisorInputError


# ---------------------------------------------------------------- encounters
def test_encounter_starts_of_a_sine_are_its_upcrossings():
    # eta = sin(2 pi t / T), dt chosen so that no sample sits exactly at a crossing except t=kT
    T, dt = 8.0, 0.01
    t = np.arange(0.0, 10 * T + 0.5, dt)
    eta = np.sin(2 * np.pi * (t - 0.003) / T)      # up-crossings at t = 0.003 + kT
    s = stats.encounter_starts(eta)
    # the first sample at or above zero after each crossing
    expected = np.ceil((0.003 + T * np.arange(0, 11)) / dt - 1e-9).astype(int)
    assert np.array_equal(s, expected)
    assert np.allclose(np.diff(t[s]), T, atol=dt)


def test_encounter_starts_counts_only_strict_up_crossings():
    eta = np.array([-1.0, 0.0, 1.0, 0.0, -1.0, -1.0, 2.0, 0.0, 0.0, -0.5, 0.5])
    # -1 -> 0 is an up-crossing (0 counts as above), 0 -> -1 down, -1 -> 2 up, -0.5 -> 0.5 up
    assert stats.encounter_starts(eta).tolist() == [1, 6, 10]


def test_encounter_maxima_matches_a_python_loop_1d_and_2d():
    rng = np.random.default_rng(3)
    t = np.arange(20000) * 0.05
    eta = np.sin(0.8 * t) + 0.3 * np.sin(1.9 * t + 1.0) + 0.1 * rng.standard_normal(t.size)
    vals = np.column_stack([eta**2, rng.standard_normal(t.size), -eta])
    s = stats.encounter_starts(eta)
    loop = np.array([vals[a:b].max(axis=0) for a, b in zip(s[:-1], s[1:])])
    loopmin = np.array([vals[a:b].min(axis=0) for a, b in zip(s[:-1], s[1:])])
    assert np.array_equal(stats.encounter_maxima(vals, s), loop)
    assert np.array_equal(stats.encounter_maxima(vals[:, 1], s), loop[:, 1])
    assert np.array_equal(stats.encounter_minima(vals, s), loopmin)
    am = stats.encounter_argmax(vals[:, 1], s)
    assert np.array_equal(vals[am, 1], loop[:, 1])
    assert np.all((am >= s[:-1]) & (am < s[1:]))


def test_encounter_maxima_drops_incomplete_encounters_and_bad_starts():
    v = np.arange(10.0)
    assert stats.encounter_maxima(v, [2, 5, 8]).tolist() == [4.0, 7.0]
    assert stats.encounter_maxima(v, [3]).shape == (0,)
    with pytest.raises(VisorInputError):
        stats.encounter_maxima(v, [5, 2])
    with pytest.raises(VisorInputError):
        stats.encounter_starts(np.array([0.0, np.nan]))


def test_streaming_accumulator_equals_whole_record():
    rng = np.random.default_rng(7)
    n = 30011
    t = np.arange(n) * 0.02
    eta = np.cos(1.1 * t) * (1 + 0.5 * np.sin(0.05 * t)) + 0.05 * rng.standard_normal(n)
    vals = np.column_stack([rng.gamma(2.0, size=n), eta])
    s = stats.encounter_starts(eta)
    acc = stats.EncounterAccumulator(["a", "b"])
    for lo in range(0, n, 997):                       # chunk edges fall inside encounters
        acc.update(eta[lo:lo + 997], vals[lo:lo + 997], t[lo:lo + 997])
    mx = acc.maxima()
    assert acc.n_encounters == s.size - 1
    assert np.array_equal(mx["a"], stats.encounter_maxima(vals[:, 0], s))
    assert np.array_equal(acc.minima()["b"], stats.encounter_minima(vals[:, 1], s))
    assert np.array_equal(acc.peak_times(), t[stats.encounter_argmax(vals[:, 0], s)])
    assert np.array_equal(acc.start_times(), t[s[:-1]])


# ---------------------------------------------------------------- exceedance and fits
def test_weibull_plotting_position_is_unbiased_for_uniform_order_statistics():
    # For U(0,1) samples, E[U_(i)] = i/(n+1): the plotted P of the i-th value averages 1 - E[U_(i)]
    rng = np.random.default_rng(1)
    n, reps = 50, 4000
    u = np.sort(rng.uniform(size=(reps, n)), axis=1)
    _, P = stats.exceedance(u[0])
    assert np.allclose(P, 1 - np.arange(1, n + 1) / (n + 1))
    assert np.allclose(1 - u.mean(axis=0), P, atol=0.01)


def _exp_true_level(p, scale=1.0, loc=0.0, frac=1.0):
    return loc + scale * np.log(frac / p)


@pytest.mark.parametrize("method", ["mle", "lsq"])
def test_loglinear_tail_recovers_exponential_levels(method):
    # P(X > x) = exp(-x): the log-linear tail is exact; level at p is -ln p
    rng = np.random.default_rng(11)
    x = rng.exponential(1.0, 36000)
    fit = stats.tail_fit_loglinear(x, method=method)
    assert fit.k == int(0.01 * 36001)
    for p in (1e-3, 1e-4):
        assert fit.level_at(p) == pytest.approx(_exp_true_level(p), rel=0.06)
    assert fit.sigma == pytest.approx(1.0, rel=0.15)


def test_loglinear_tail_with_a_mass_at_minus_weight():
    # Like F_Z: 90 % of encounters leave the visor dry (F_Z = -m g = -589 kN); the wet ones
    # have an exponential excess: P(F > f) = 0.1 exp(-(f + 589)/300)
    rng = np.random.default_rng(5)
    n = 60000
    wet = rng.uniform(size=n) < 0.1
    f = np.where(wet, -589.0 + rng.exponential(300.0, n), -589.0)
    for p in (1e-3, 1e-4):
        true = _exp_true_level(p, 300.0, -589.0, 0.1)
        assert stats.level_at(f, p) == pytest.approx(true, rel=0.06)
        assert stats.level_at(f, p, "weibull") == pytest.approx(true, rel=0.08)
    assert stats.level_at(f, 1e-3, "empirical") == pytest.approx(
        _exp_true_level(1e-3, 300.0, -589.0, 0.1), rel=0.06)


def test_tail_level_error_converges_with_sample_size():
    # RMS relative error of the 1e-3 level of an exponential falls roughly like 1/sqrt(n)
    rng = np.random.default_rng(2)
    true = _exp_true_level(1e-3)
    rms = []
    for n in (3000, 30000, 300000):
        err = [stats.level_at(rng.exponential(1.0, n), 1e-3) / true - 1 for _ in range(24)]
        rms.append(np.sqrt(np.mean(np.square(err))))
    assert rms[0] > rms[1] > rms[2]
    assert rms[2] < 0.02
    assert rms[0] / rms[2] > 4.0            # sqrt(100) = 10 ideally


def test_empirical_level_of_exponential_and_no_extrapolation():
    rng = np.random.default_rng(4)
    x = rng.exponential(2.0, 200000)
    assert stats.empirical_level(x, 1e-2) == pytest.approx(2.0 * np.log(100), rel=0.03)
    assert np.isnan(stats.empirical_level(x[:1000], 1e-4))      # beyond 1/(n+1)


def test_weibull_whole_sample_fit_recovers_rayleigh():
    # Rayleigh(sigma=1) is Weibull(shape 2, scale sqrt 2); P(X > x) = exp(-x^2/2)
    rng = np.random.default_rng(9)
    x = rng.rayleigh(1.0, 20000)
    w = stats.weibull_fit(x, p_tail=None, loc=0.0)
    assert w.shape == pytest.approx(2.0, rel=0.03)
    assert w.scale == pytest.approx(np.sqrt(2.0), rel=0.02)
    assert w.level_at(1e-4) == pytest.approx(np.sqrt(2 * np.log(1e4)), rel=0.02)
    # the tail Weibull of an exponential sample has shape ~ 1 (memoryless excess)
    wt = stats.weibull_fit(rng.exponential(1.0, 50000))
    assert wt.shape == pytest.approx(1.0, abs=0.12)
    # a log-linear line through the Rayleigh tail over-predicts further out (concave ln P)
    assert stats.level_at(x, 1e-4) > np.sqrt(2 * np.log(1e4))


def test_bootstrap_band_covers_the_true_level_about_90_percent():
    rng = np.random.default_rng(21)
    true = _exp_true_level(1e-3)
    hits, widths = 0, []
    trials = 40
    for _ in range(trials):
        runs = [rng.exponential(1.0, 1500) for _ in range(6)]
        lo, hi = stats.level_band(runs, 1e-3, n_boot=100, seed=1)
        hits += lo <= true <= hi
        widths.append(hi - lo)
    assert 0.75 <= hits / trials <= 1.0
    # the run-to-run band of 6 h levels is wider than the band of the pooled estimate
    lo_r, hi_r = stats.level_band(runs, 1e-3, kind="runs")
    assert hi_r - lo_r > np.mean(widths) * 0.5
    assert stats.run_levels(runs, [1e-3, 1e-4]).shape == (6, 2)


def _resampled_band(runs, p, n_boot, seed, conf=0.9):
    """The stratified bootstrap band by its definition: each replica resamples each run's
    encounters with replacement (``rng.integers(0, n, n)`` run after run), pools them and fits the
    log-linear tail; the band is the central ``conf`` of the replicas' levels."""
    rng = np.random.default_rng(seed)
    reps = [stats.level_at(np.concatenate([r[rng.integers(0, r.size, r.size)] for r in runs]), p)
            for _ in range(n_boot)]
    return np.moveaxis(np.nanquantile(np.asarray(reps, float), [(1 - conf) / 2, (1 + conf) / 2], axis=0), 0, -1)


def test_bootstrap_bands_counted_together_are_the_bands_of_the_resamples_bit_for_bit():
    """level_bands counts each replica's draws once for all the channels of the same run lengths
    and reads each replica's tail off the largest maxima: the same numbers, to the last bit, as
    resampling and fitting each replica of each channel (ties, zeros, a short record whose tail is
    the 10 largest, one run or six, a probability or two)."""
    rng = np.random.default_rng(4)
    sizes = [1500, 1480, 1530, 1511, 1499, 1502]
    channels = [[rng.exponential(1.0, n) for n in sizes],
                [np.round(rng.gumbel(0.0, 1.0, n), 1) for n in sizes],           # many ties
                [np.where(rng.random(n) < 0.995, 0.0, rng.exponential(1.0, n)) for n in sizes],
                [rng.exponential(2.0, 40), rng.exponential(2.0, 45)],            # k = 10 of 85
                [rng.rayleigh(1.0, 3000)]]
    for p in (1e-3, np.array([1e-3, 1e-4])):
        got = stats.level_bands(channels, p, n_boot=60, seed=3)
        for runs, g in zip(channels, got):
            want = _resampled_band(runs, p, 60, 3)
            assert g.shape == want.shape
            assert np.array_equal(g.view(np.int64), want.view(np.int64))
        assert np.array_equal(stats.level_band(channels[0], p, n_boot=60, seed=3), got[0])


def test_a_replica_that_draws_few_of_the_largest_maxima_is_sorted_in_full():
    """The tail of a replica is read off the m largest maxima; a replica holding fewer than k + 1
    of those (here none) still gives the k + 1 largest of its resample."""
    from visor_mj.stats.extremes import _replica_tails

    rng = np.random.default_rng(2)
    v = rng.exponential(1.0, 400)
    k = 10
    counts = rng.integers(0, 3, (3, v.size)).astype(np.int32)
    counts[1, np.argsort(v)[-70:]] = 0                # replica 1 draws none of the 70 largest
    for x, c in zip(_replica_tails(v, counts, k), counts):
        want = np.sort(np.repeat(v, c))[::-1][: k + 1]
        assert np.array_equal(x, want)


def test_bad_probabilities_and_empty_records_raise():
    with pytest.raises(VisorInputError):
        stats.level_at(np.arange(100.0), 0.0)
    with pytest.raises(VisorInputError):
        stats.level_at(np.array([]), 1e-3)
    with pytest.raises(VisorInputError):
        stats.level_at(np.arange(100.0), 1e-3, method="magic")


# ---------------------------------------------------------------- level distributions, crests
def test_level_distribution_of_gaussian_samples():
    from scipy.stats import norm

    rng = np.random.default_rng(8)
    x = rng.standard_normal(400000)
    edges = np.linspace(-4, 4, 41)
    e, dens, P = stats.level_distribution(x, edges)
    mid = 0.5 * (e[1:] + e[:-1])
    assert np.allclose(dens, norm.pdf(mid), atol=0.01)
    assert np.allclose(P, norm.sf(e), atol=0.005)
    # streaming in chunks gives the same histogram
    h = stats.LevelHistogram(edges)
    for c in np.array_split(x, 7):
        h.add(c)
    assert np.array_equal(h.counts, np.histogram(x, edges)[0]) and h.n == x.size


def test_narrow_band_crests_and_troughs_follow_rayleigh():
    # a narrow-band Gaussian sea: crest heights are Rayleigh, P(A > a) = exp(-a^2/(2 m0))
    rng = np.random.default_rng(13)
    nc = 400                                   # one random frequency per band of 0.9 .. 1.1
    edges = np.linspace(0.9, 1.1, nc + 1)
    w = edges[:-1] + rng.uniform(0, 1, nc) * np.diff(edges)
    a = np.full(nc, 0.1)
    eps = rng.uniform(0, 2 * np.pi, nc)
    t = np.arange(0, 6000 * 2 * np.pi, 2 * np.pi / 16)
    eta = np.zeros(t.size)
    for wi, ai, ei in zip(w, a, eps):
        eta += ai * np.cos(wi * t + ei)
    m0 = np.sum(a ** 2) / 2
    crest, trough = stats.crest_trough(eta)
    assert crest.size == pytest.approx(6000, rel=0.02)
    for P in (0.3, 0.1, 0.03):
        lev = np.sqrt(-2 * m0 * np.log(P))            # Rayleigh level at P
        assert stats.rayleigh_exceedance(lev, m0=m0) == pytest.approx(P)
        assert np.mean(crest > lev) == pytest.approx(P, rel=0.15)
        assert np.mean(trough > lev) == pytest.approx(P, rel=0.15)
    assert stats.rayleigh_exceedance(1.0, hs=4.0) == pytest.approx(np.exp(-0.5))


def test_encounters_per_24h():
    assert stats.encounters_per_24h(1000, 3600.0) == pytest.approx(24000.0)
    with pytest.raises(VisorInputError):
        stats.encounters_per_24h(10, 0.0)


def test_sspa_level_is_the_force_at_one_over_encounters_in_the_measurement():
    # exponential per-encounter maxima, one encounter per 6 s: P(F > f) = exp(-(f + 589)/300)
    rng = np.random.default_rng(17)
    n = 36000
    f = -589.0 + rng.exponential(300.0, n)
    out = stats.sspa_level(f, duration_s=n * 6.0, measurement_s=19161.0)
    n_meas = 19161.0 / 6.0
    assert out["encounters_in_measurement"] == pytest.approx(n_meas)
    assert out["p"] == pytest.approx(1 / n_meas)
    assert out["fz_level_kN"] == pytest.approx(-589.0 + 300.0 * np.log(n_meas), rel=0.04)
    assert out["compare_kN"] == pytest.approx(out["fz_level_kN"] + 600.0)
    with pytest.raises(VisorInputError, match="measurement"):
        stats.sspa_level(f, n * 6.0, 3.0)


def test_constant_tail_gives_its_value_not_nan_or_tiny():
    # a lock that never carries load: every per-encounter maximum is 0 kN
    z = np.zeros(5000)
    assert stats.level_at(z, 1e-4) == 0.0
    assert stats.level_at(z, 1e-4, "weibull") == 0.0
    lo, hi = stats.level_band([z, z], 1e-4, n_boot=5)
    assert lo == hi == 0.0


def test_rise_time_of_a_ramp_and_of_a_step():
    """10-90 % rise: 0.8 of a linear ramp's duration; zero for a step (both thresholds at one sample)."""
    from visor_mj.stats import rise_time

    t = np.linspace(0.0, 2.0, 2001)
    assert rise_time(t, 3.0 * t + 5.0, 0, 2000) == pytest.approx(1.6, abs=2e-3)
    step = (t >= 1.0).astype(float)
    assert rise_time(t, step, 0, 2000) == pytest.approx(0.0, abs=1e-12)
