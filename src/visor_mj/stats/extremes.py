"""Exceedance probabilities per encounter and the levels read off them (VALC106 §4, §5).

This module owns the statistics of the per-encounter maxima: the empirical exceedance (Weibull
plotting positions, :func:`exceedance`, :func:`empirical_level`), the log-linear tail fit of
VALC106 §4 (:func:`tail_fit_loglinear`, :class:`TailFit`) and the Weibull tail fit
(:func:`weibull_fit`), the level at a probability (:func:`level_at`), per run
(:func:`run_levels`) and its bootstrap band (:func:`level_band`), the encounter rate
(:func:`encounters_per_24h`) and the model-test comparison of VALC106 §5.2 (:func:`sspa_level`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import VisorInputError, require_positive

__all__ = ["P_TAIL_DEFAULT", "MIN_TAIL_POINTS", "FewPointsWarning", "exceedance", "empirical_level", "TailFit",
           "tail_fit_loglinear", "WeibullTailFit", "weibull_fit", "level_at", "run_levels", "level_band", "level_bands",
           "encounters_per_24h", "sspa_level"]

#: Default tail: the encounters whose plotting-position exceedance probability is <= 1e-2, i.e.
#: the highest 1 % of the per-encounter maxima (about 300 of the 30 000 encounters of a 36 h
#: case, spanning P = 1e-2 ... 3e-5). VALC106 §4: "straight lines seem to fit the data quite well
#: for high load values"; 1e-2 is where the report's curves become straight, two decades above
#: the 1e-4 level that the fit must reach.
P_TAIL_DEFAULT = 1e-2


#: At least this many of the largest maxima are used for a tail fit, however short the record.
MIN_TAIL_POINTS = 10


class FewPointsWarning(UserWarning):
    """A level asked at a probability that the simulated record does not resolve."""


def _clean(peaks, name="peaks") -> np.ndarray:
    x = np.asarray(peaks, dtype=float).ravel()
    if x.size == 0:
        raise VisorInputError(f"{name} is empty: no complete wave encounter in the record")
    if not np.all(np.isfinite(x)):
        raise VisorInputError(f"{name} must be finite (found NaN or inf)")
    return x


def _check_p(p) -> np.ndarray:
    p = np.asarray(p, dtype=float)
    if np.any(~np.isfinite(p)) or np.any(p <= 0) or np.any(p >= 1):
        raise VisorInputError(f"exceedance probability must be in (0, 1), got {p}")
    return p


def exceedance(peaks) -> tuple[np.ndarray, np.ndarray]:
    """Empirical exceedance probability per encounter (VALC106 §4), Weibull plotting position.

    Parameters
    ----------
    peaks : array_like
        Per-encounter maxima (any unit), e.g. ``fz_kN`` of all encounters of all runs.

    Returns
    -------
    levels : ndarray, ascending
    P : ndarray
        ``P[i] = 1 - (i+1)/(n+1)``: the estimated probability that one encounter's maximum
        exceeds ``levels[i]`` (largest value: ``1/(n+1)``).
    """
    x = np.sort(_clean(peaks))
    n = x.size
    return x, 1.0 - np.arange(1, n + 1) / (n + 1.0)


def empirical_level(peaks, p) -> np.ndarray:
    """Level exceeded with probability ``p`` per encounter, read off the empirical curve.

    Linear interpolation of the load against log P between plotting positions. Returns NaN
    where ``p`` lies outside the plotted range ``[1/(n+1), n/(n+1)]`` (no extrapolation).
    """
    p = _check_p(p)
    x, P = exceedance(peaks)
    # np.interp needs increasing abscissae: -log P increases with the level
    lp = -np.log(P)
    out = np.interp(-np.log(p), lp, x, left=np.nan, right=np.nan)
    return out if out.ndim else float(out)


def _tail_size(n: int, p_tail: float, min_points: int) -> int:
    """k, the number of maxima in the tail of ``n`` (:func:`tail_fit_loglinear`); the threshold is the (k+1)-th."""
    k = max(int(np.floor(p_tail * (n + 1))), min(min_points, n - 1))
    k = min(k, n - 1)
    if k < 2:
        raise VisorInputError(f"too few encounters ({n}) for a tail fit")
    return k


def _tail(peaks, p_tail, min_points):
    """The k+1 largest values, descending (only these are sorted), n and k."""
    x = _clean(peaks)
    n = x.size
    k = _tail_size(n, p_tail, min_points)
    return _largest(x, k), n, k


def _largest(x, k: int):
    """The k+1 largest values of ``x``, descending (only these are sorted)."""
    return np.sort(-np.partition(-x, k)[: k + 1])[::-1]


def _mle_sigma(x, k: int) -> float:
    """The MLE of the log-linear tail of the k+1 largest maxima ``x``, descending: the mean
    excess of the k above the threshold ``x[k]`` (0 for a constant tail)."""
    sigma = float(np.mean(x[:k] - float(x[k])))
    return sigma if sigma > 0 else 0.0


@dataclass(frozen=True)
class TailFit:
    """Log-linear tail, VALC106 §4: ``ln P(x) = ln p_u - (x - u)/sigma`` for ``x >= u``.

    A straight line of log P against the load above the threshold ``u``. ``p_u`` is the
    exceedance probability of ``u``; ``sigma`` (load unit) is the load increase per e-fold of P
    (``sigma * ln 10`` per decade).
    """

    u: float
    p_u: float
    sigma: float
    n: int
    k: int
    method: str

    def level_at(self, p) -> np.ndarray:
        """Load exceeded with probability ``p`` per encounter (extrapolated along the line)."""
        p = _check_p(p)
        out = self.u + self.sigma * np.log(self.p_u / p)
        return out if np.ndim(out) else float(out)

    def prob(self, x) -> np.ndarray:
        """Exceedance probability per encounter of load ``x`` (valid for ``x >= u``)."""
        x = np.asarray(x, dtype=float)
        if self.sigma == 0:                                 # constant tail: nothing exceeds u
            return np.where(x < self.u, self.p_u, 0.0)
        return self.p_u * np.exp(-(x - self.u) / self.sigma)


def tail_fit_loglinear(peaks, p_tail: float = P_TAIL_DEFAULT, method: str = "mle",
                       min_points: int = MIN_TAIL_POINTS) -> TailFit:
    """Fit the straight line of log P against load to the high loads (VALC106 §4).

    Threshold choice: the tail is the ``k = floor(p_tail (n+1))`` largest per-encounter maxima
    (at least ``min_points``), i.e. the points plotted at P <= ``p_tail``; the threshold ``u`` is
    the (k+1)-th largest value, whose plotting position is ``p_u = (k+1)/(n+1)``.

    ``method``
        ``"mle"`` (default): exponential peaks-over-threshold maximum likelihood,
        ``sigma = mean(x_top - u)``; unbiased for an exactly log-linear tail and less sensitive
        to the few largest points. ``"lsq"``: least squares of the load on ``-ln P`` through the
        plotted points, the graphical straight-line fit of the report.
    """
    if not 0 < p_tail < 1:
        raise VisorInputError(f"p_tail must be in (0, 1), got {p_tail}")
    x, n, k = _tail(peaks, p_tail, min_points)
    u = float(x[k])
    p_u = (k + 1) / (n + 1.0)
    if method == "mle":
        sigma = _mle_sigma(x, k)
    elif method == "lsq":
        lp = -np.log(np.arange(1, k + 2) / (n + 1.0))      # ranks 1..k+1 incl. threshold
        A = np.column_stack([np.ones(k + 1), lp])
        (a, sigma), *_ = np.linalg.lstsq(A, x[: k + 1], rcond=None)
        sigma = float(sigma)
        u = float(a + sigma * -np.log(p_u))                 # the line's value at p_u
        if not sigma > 0:
            sigma = 0.0                                     # degenerate (constant) tail, as _mle_sigma
    else:
        raise VisorInputError(f"method must be 'mle' or 'lsq', got {method!r}")
    return TailFit(u=u, p_u=p_u, sigma=sigma, n=n, k=k, method=method)


@dataclass(frozen=True)
class WeibullTailFit:
    """Weibull fit (scipy.stats.weibull_min) of the per-encounter maxima.

    ``P(x) = p_u * exp(-((x - loc)/scale)**shape)`` for ``x >= loc``. For a whole-sample fit
    ``p_u = 1`` and ``loc`` is fitted (three-parameter Weibull) or given. For a tail fit
    (``p_tail``), ``loc = u`` is the tail threshold and ``p_u`` its exceedance probability; with
    ``shape = 1`` this reduces to the log-linear tail.
    """

    shape: float
    scale: float
    loc: float
    p_u: float
    n: int
    k: int

    def prob(self, x) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if self.scale == 0:
            return np.where(x < self.loc, self.p_u, 0.0)
        z = np.clip((x - self.loc) / self.scale, 0, None)
        return self.p_u * np.exp(-(z ** self.shape))

    def level_at(self, p) -> np.ndarray:
        p = _check_p(p)
        r = np.log(self.p_u / p)
        out = self.loc + self.scale * np.clip(r, 0, None) ** (1.0 / self.shape)
        out = np.where(p > self.p_u, np.nan, out)           # above the fitted range
        return out if np.ndim(out) else float(out)


def weibull_fit(peaks, p_tail: float | None = P_TAIL_DEFAULT, loc: float | None = None,
                min_points: int = MIN_TAIL_POINTS) -> WeibullTailFit:
    """Weibull fit of the per-encounter maxima (VALC106 §4 mentions the Weibull distribution).

    ``p_tail`` given (default): two-parameter Weibull of the exceedances ``x - u`` of the same
    tail as :func:`tail_fit_loglinear`, conditional on exceeding ``u``. ``p_tail=None``: the
    whole sample, with ``loc`` fixed if given, else fitted (three-parameter).
    """
    from scipy import stats as ss

    if p_tail is None:
        x = _clean(peaks)
        if loc is None:
            c, lo, sc = ss.weibull_min.fit(x)
        else:
            if np.any(x < loc):
                raise VisorInputError("weibull_fit: peaks below the given loc")
            c, lo, sc = ss.weibull_min.fit(x, floc=loc)
        return WeibullTailFit(shape=float(c), scale=float(sc), loc=float(lo), p_u=1.0,
                              n=x.size, k=x.size)
    x, n, k = _tail(peaks, p_tail, min_points)
    u = float(x[k])
    exc = x[:k] - u
    if not np.any(exc > 0):                                 # constant tail: level = u
        return WeibullTailFit(shape=1.0, scale=0.0, loc=u, p_u=(k + 1) / (n + 1.0), n=n, k=k)
    exc = np.where(exc > 0, exc, np.min(exc[exc > 0]) * 1e-3)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        c, _, sc = ss.weibull_min.fit(exc, floc=0.0)
    return WeibullTailFit(shape=float(c), scale=float(sc), loc=u, p_u=(k + 1) / (n + 1.0),
                          n=n, k=k)


def level_at(peaks, p, method: str = "loglinear", p_tail: float = P_TAIL_DEFAULT) -> np.ndarray:
    """Load exceeded with probability ``p`` per encounter (VALC106 Table 5.1: P = 1e-3, 1e-4).

    ``method``: ``"loglinear"`` (:func:`tail_fit_loglinear`, MLE; the report's straight line),
    ``"loglinear-lsq"``, ``"weibull"`` (tail Weibull) or ``"empirical"`` (interpolated on the
    plotted points; NaN beyond the largest one).
    """
    if method == "loglinear":
        return tail_fit_loglinear(peaks, p_tail).level_at(p)
    if method == "loglinear-lsq":
        return tail_fit_loglinear(peaks, p_tail, method="lsq").level_at(p)
    if method == "weibull":
        return weibull_fit(peaks, p_tail).level_at(p)
    if method == "empirical":
        return empirical_level(peaks, p)
    raise VisorInputError(
        f"method must be loglinear, loglinear-lsq, weibull or empirical, got {method!r}")


def run_levels(peaks_per_run, p, method: str = "loglinear",
               p_tail: float = P_TAIL_DEFAULT) -> np.ndarray:
    """Level at ``p`` of each run separately: array (runs,) or (runs, len(p))."""
    return np.array([level_at(r, p, method, p_tail) for r in peaks_per_run])


def level_band(peaks_per_run, p, method: str = "loglinear", conf: float = 0.9,
               kind: str = "bootstrap", n_boot: int = 200, seed: int = 0,
               p_tail: float = P_TAIL_DEFAULT) -> np.ndarray:
    """``conf`` band (default 90 %) of the level at ``p`` estimated from all runs pooled.

    ``kind="bootstrap"`` (default): stratified bootstrap: the encounters of each run are
    resampled with replacement within that run (``n_boot`` replicas, fixed ``seed``), the
    pooled level is re-estimated, and the band is the central ``conf`` interval of the
    replicas. It is the sampling uncertainty of the 36 h estimate, assuming the per-encounter
    maxima are independent (wave groups make neighbouring encounters correlated, so the true
    band is somewhat wider).
    ``kind="runs"``: run-to-run: the ``(1-conf)/2`` and ``(1+conf)/2`` quantiles of the
    per-run levels (six 6 h runs: the spread of a 6 h estimate, wider than the pooled band).

    Returns ndarray ``[lo, hi]`` (or shape (len(p), 2)).
    """
    if not 0 < conf < 1:
        raise VisorInputError(f"conf must be in (0, 1), got {conf}")
    runs = [_clean(r) for r in peaks_per_run]
    q = [(1 - conf) / 2, (1 + conf) / 2]
    if kind == "runs":
        lv = run_levels(runs, p, method, p_tail)
        return np.moveaxis(np.nanquantile(lv, q, axis=0), 0, -1)
    if kind != "bootstrap":
        raise VisorInputError(f"kind must be 'bootstrap' or 'runs', got {kind!r}")
    if method == "loglinear":
        return level_bands([runs], p, conf, n_boot, seed, p_tail)[0]
    rng = np.random.default_rng(seed)
    reps = []
    for _ in range(n_boot):
        sample = np.concatenate([r[rng.integers(0, r.size, r.size)] for r in runs])
        reps.append(level_at(sample, p, method, p_tail))
    return np.moveaxis(np.nanquantile(np.asarray(reps, dtype=float), q, axis=0), 0, -1)


#: The most bootstrap draw counts held at once (int32 values: 16 MiB); the replicas go in blocks.
_COUNTS_MAX = 1 << 22


def _draw_counts(sizes: tuple, n_boot: int, seed: int):
    """Yield blocks ``(n, sum(sizes))`` (int32) of how often each encounter of the pooled runs is
    drawn in each replica of the stratified bootstrap of :func:`level_band`. The draws are those
    of ``rng.integers(0, n_i, n_i)``, run after run and replica after replica, of one
    ``default_rng(seed)``: the stream that resampling the runs one replica at a time draws."""
    rng = np.random.default_rng(seed)
    off = np.concatenate([[0], np.cumsum(sizes)]).astype(int)
    per = max(1, _COUNTS_MAX // max(int(off[-1]), 1))
    for b0 in range(0, n_boot, per):
        block = np.empty((min(per, n_boot - b0), int(off[-1])), dtype=np.int32)
        for row in block:
            for i, n in enumerate(sizes):
                row[off[i]:off[i + 1]] = np.bincount(rng.integers(0, n, n), minlength=n)
        yield block


def _replica_tails(v, counts, k: int):
    """The k+1 largest values, descending, of each replica of the pooled maxima ``v`` (replica
    ``b`` holds ``v[j]`` ``counts[b, j]`` times): what :func:`_tail` gives of that resample. They
    are read off the m = 3 (k + 1) + 32 largest values of ``v``; a replica that drew fewer than
    k + 1 of those (almost never) is sorted in full."""
    m = min(v.size, 3 * (k + 1) + 32)
    top = np.argpartition(-v, m - 1)[:m] if m < v.size else np.arange(v.size)
    top = top[np.argsort(-v[top], kind="stable")]
    vals, ct = v[top], counts[:, top]
    enough = ct.sum(axis=1) >= k + 1
    for b, c in enumerate(ct):
        yield np.repeat(vals, c)[: k + 1] if enough[b] else _largest(np.repeat(v, counts[b]), k)


def level_bands(channels, p, conf: float = 0.9, n_boot: int = 200, seed: int = 0,
                p_tail: float = P_TAIL_DEFAULT) -> list[np.ndarray]:
    """The bootstrap band of :func:`level_band` (log-linear tail) of each item of ``channels``,
    each a list of per-run maxima: the same values, computed together.

    The resamples are counted rather than drawn: how often each replica draws each encounter
    comes from the seeded stream once for all the channels whose runs have the same lengths (the
    channels of one case), and a replica's tail is read off the channel's few largest maxima
    (:func:`_replica_tails`), so that only the k + 1 largest of a replica are sorted. Its level
    is then the arithmetic of :func:`tail_fit_loglinear` and :meth:`TailFit.level_at` on those."""
    if not 0 < conf < 1:
        raise VisorInputError(f"conf must be in (0, 1), got {conf}")
    if not 0 < p_tail < 1:
        raise VisorInputError(f"p_tail must be in (0, 1), got {p_tail}")
    p = _check_p(p)
    q = [(1 - conf) / 2, (1 + conf) / 2]
    pooled = [np.concatenate([_clean(r) for r in runs]) for runs in channels]
    groups: dict[tuple, list[int]] = {}
    for c, runs in enumerate(channels):
        groups.setdefault(tuple(np.size(r) for r in runs), []).append(c)
    out: list = [None] * len(pooled)
    for sizes, members in groups.items():
        n = int(sum(sizes))
        k = _tail_size(n, p_tail, MIN_TAIL_POINTS)
        log_p = np.log(((k + 1) / (n + 1.0)) / p)          # TailFit.level_at: u + sigma ln(p_u / p)
        reps: dict[int, list] = {c: [] for c in members}
        for counts in _draw_counts(sizes, int(n_boot), seed):
            for c in members:
                for x in _replica_tails(pooled[c], counts, k):
                    lv = float(x[k]) + _mle_sigma(x, k) * log_p
                    reps[c].append(lv if np.ndim(lv) else float(lv))
        for c in members:
            out[c] = np.moveaxis(np.nanquantile(np.asarray(reps[c], dtype=float), q, axis=0), 0, -1)
    return out


def encounters_per_24h(n_encounters: int, duration_s: float) -> float:
    """Encounters per 24 h (VALC106 Table 4.2) from a count over a simulated duration (s)."""
    d = require_positive("duration_s", duration_s)
    return float(n_encounters) * 86400.0 / d


def sspa_level(peaks, duration_s: float, measurement_s: float, weight_kN: float = 600.0,
               method: str = "loglinear") -> dict:
    """The VALC106 §5.1/5.2 comparison with a model-test maximum over a measurement time.

    The simulated force compared with the largest force measured in ``measurement_s`` is the
    force whose exceedance probability per encounter is ``1/N``, N = the number of wave
    encounters in the measurement time (from the simulated encounter rate
    ``len(peaks)/duration_s``). The visor weight (0.6 MN) is added because the model tests took
    the static situation as zero, whereas F_Z (eq. 7) includes −m_v g.

    Returns a dict: ``encounters_in_measurement``, ``p``, ``fz_level_kN`` (eq. 7),
    ``compare_kN`` (= level + weight), ``encounter_rate_per_s``, ``method``.
    """
    x = _clean(peaks)
    duration_s = require_positive("duration_s", duration_s)
    measurement_s = require_positive("--measurement-s", measurement_s)
    rate = x.size / duration_s
    n_meas = rate * measurement_s
    if n_meas <= 1.0:
        raise VisorInputError(
            f"--measurement-s {measurement_s:g} s holds only {n_meas:.2f} encounters; need > 1")
    p = 1.0 / n_meas
    few_tail = x.size * P_TAIL_DEFAULT < MIN_TAIL_POINTS
    if few_tail or x.size * p < 1.0:
        import warnings

        why = (f"the tail fit (P <= {P_TAIL_DEFAULT:g}) needs {MIN_TAIL_POINTS / P_TAIL_DEFAULT:.0f} encounters"
               if few_tail else "the level lies beyond the largest simulated maximum")
        warnings.warn(
            f"too few simulated encounters ({x.size} in {duration_s / 3600:.3g} h) for the level at P = {p:.3g}: "
            f"{why}; simulate longer (at least {max(MIN_TAIL_POINTS / P_TAIL_DEFAULT, 1.0 / p) / rate / 3600:.2g} h)",
            FewPointsWarning, stacklevel=2)
    lev = float(level_at(x, p, method))
    return {"encounters_in_measurement": n_meas, "p": p, "fz_level_kN": lev,
            "weight_kN": float(weight_kN), "compare_kN": lev + float(weight_kN),
            "encounter_rate_per_s": rate, "method": method,
            "encounters_simulated": int(x.size), "simulated_s": duration_s}
