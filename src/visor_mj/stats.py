"""Per-encounter peak statistics of the visor loads (VALC106 §4, §5).

Definitions (docs/conventions.md, "Statistics"):

* **Wave encounter.** The record is split at the *zero up-crossings of the wave elevation η at
  the visor in the moving frame* (the undisturbed incident wave at x_b, eq. 1 with ω → ω_e,
  eq. 2). Sample ``i`` starts an encounter when ``eta[i-1] < 0 <= eta[i]``. Encounter ``j`` is
  the half-open index range ``[starts[j], starts[j+1])``. Only *complete* encounters count: the
  samples before the first up-crossing and after the last one are dropped, so ``len(starts)``
  up-crossings give ``len(starts) - 1`` encounters.
* **Peak per encounter.** For every channel, the maximum value in each encounter is one sample
  ("the maximum peak per one wave encounter period", VALC106 §4). The minimum gives the
  negative peaks.
* **Exceedance probability per encounter.** With the ``n`` per-encounter maxima sorted in
  ascending order ``x_(1) <= ... <= x_(n)``, the probability that one encounter's maximum exceeds
  ``x_(i)`` is estimated by the Weibull plotting position ``P_i = 1 - i/(n+1)`` (so the largest
  of ``n`` has ``P = 1/(n+1)``, the report's "about 1/30 000" for 36 h). This is the unbiased
  estimator of the exceedance probability of the i-th order statistic for any continuous
  distribution.

All functions are pure and vectorised (numpy in, numpy out). Loads may be in any unit; the
returned levels are in the unit of the input.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import VisorInputError, require_positive
from .seastate import crest_trough as _crest_trough
from .seastate import rayleigh_exceedance as _rayleigh
from .seastate import zero_upcrossings

__all__ = [
    "encounter_starts",
    "encounter_maxima",
    "encounter_minima",
    "encounter_argmax",
    "EncounterAccumulator",
    "exceedance",
    "empirical_level",
    "TailFit",
    "tail_fit_loglinear",
    "WeibullTailFit",
    "weibull_fit",
    "level_at",
    "level_band",
    "run_levels",
    "LevelHistogram",
    "level_distribution",
    "crest_trough",
    "rayleigh_exceedance",
    "encounters_per_24h",
    "sspa_level",
    "P_TAIL_DEFAULT",
    "MIN_TAIL_POINTS",
]


# --------------------------------------------------------------------------------------------
# Encounters
# --------------------------------------------------------------------------------------------
def encounter_starts(eta) -> np.ndarray:
    """Indices of the zero up-crossings of η: the starts of the wave encounters.

    Parameters
    ----------
    eta : array_like, shape (n,)
        Wave elevation at the visor in the moving frame (m), sampled at constant dt.

    Returns
    -------
    numpy.ndarray of int64
        Indices ``i`` with ``eta[i-1] < 0 <= eta[i]``, ascending. Encounter ``j`` is
        ``[starts[j], starts[j+1])`` (VALC106 §4: one sample per encounter period).
    """
    eta = np.asarray(eta, dtype=float)
    if eta.ndim != 1:
        raise VisorInputError(f"eta must be 1-D, got shape {eta.shape}")
    if eta.size and not np.all(np.isfinite(eta)):
        raise VisorInputError("eta must be finite (found NaN or inf)")
    return zero_upcrossings(eta).astype(np.int64)


def _check_starts(values: np.ndarray, starts) -> np.ndarray:
    starts = np.asarray(starts, dtype=np.int64)
    if starts.ndim != 1:
        raise VisorInputError(f"starts must be 1-D, got shape {starts.shape}")
    if starts.size >= 2:
        if np.any(np.diff(starts) <= 0):
            raise VisorInputError("starts must be strictly increasing")
        if starts[0] < 0 or starts[-1] > values.shape[0]:
            raise VisorInputError(
                f"starts must lie in [0, {values.shape[0]}], got {starts[0]}..{starts[-1]}")
    return starts


def _reduce(ufunc, values, starts) -> np.ndarray:
    values = np.asarray(values)
    if values.ndim not in (1, 2):
        raise VisorInputError(f"values must be 1-D or 2-D (n, channels), got shape {values.shape}")
    starts = _check_starts(values, starts)
    if starts.size < 2:
        return np.empty((0,) + values.shape[1:], dtype=values.dtype)
    # reduceat over [starts[j], starts[j+1]) for j < last; cut the array at the last start so
    # that the final segment is [starts[-2], starts[-1]) and the incomplete tail is dropped.
    return ufunc.reduceat(values[: starts[-1]], starts[:-1], axis=0)


def encounter_maxima(values, starts) -> np.ndarray:
    """Maximum of each channel in each complete encounter ``[starts[j], starts[j+1])``.

    Parameters
    ----------
    values : array_like, shape (n,) or (n, channels)
        Time series sampled at the same instants as the η used for ``starts``.
    starts : array_like of int
        Encounter starts from :func:`encounter_starts` (strictly increasing).

    Returns
    -------
    numpy.ndarray, shape (len(starts) - 1,) or (len(starts) - 1, channels)
        Per-encounter maxima (VALC106 §4 "maximum peak per one wave encounter period").
    """
    return _reduce(np.maximum, values, starts)


def encounter_minima(values, starts) -> np.ndarray:
    """Minimum of each channel in each complete encounter (the negative peaks, VALC106 §4)."""
    return _reduce(np.minimum, values, starts)


def encounter_argmax(values, starts) -> np.ndarray:
    """Index (into ``values``) of the first maximum in each complete encounter (1-D values).

    Returns int64 array of length ``len(starts) - 1``; useful to find the time of each peak.
    """
    values = np.asarray(values)
    if values.ndim != 1:
        raise VisorInputError(f"values must be 1-D for encounter_argmax, got shape {values.shape}")
    starts = _check_starts(values, starts)
    if starts.size < 2:
        return np.empty(0, dtype=np.int64)
    mx = encounter_maxima(values, starts)
    seg = np.repeat(np.arange(starts.size - 1), np.diff(starts))
    v = values[starts[0]: starts[-1]]
    hit = np.flatnonzero(v == mx[seg])
    _, first = np.unique(seg[hit], return_index=True)
    return hit[first] + starts[0]


@dataclass
class EncounterAccumulator:
    """Streaming per-encounter maxima/minima for records processed in chunks (bounded memory).

    Feed consecutive chunks with :meth:`update`; an encounter that straddles a chunk boundary is
    carried over. The result equals :func:`encounter_maxima` on the concatenated record.

    Example
    -------
    >>> acc = EncounterAccumulator(["fz_kN"])
    >>> for t, eta, vals in chunks:          # vals: (n, channels)
    ...     acc.update(eta, vals, t)
    >>> peaks = acc.maxima()                 # dict name -> (n_enc,) array
    """

    channels: list[str]
    _last_eta: float | None = None
    _started: bool = False
    _run_max: np.ndarray | None = None
    _run_min: np.ndarray | None = None
    _run_tmax: float = np.nan
    _max: list = field(default_factory=list)
    _min: list = field(default_factory=list)
    _tmax: list = field(default_factory=list)
    _tstart: list = field(default_factory=list)
    _run_tstart: float = np.nan
    n_samples: int = 0

    def update(self, eta, values, t=None) -> None:
        """Add one chunk. ``eta`` (n,), ``values`` (n, channels) or (n,) for one channel,
        ``t`` (n,) times in s (optional: used for the peak time of the first channel)."""
        eta = np.asarray(eta, dtype=float)
        values = np.asarray(values, dtype=float)
        if values.ndim == 1:
            values = values[:, None]
        if values.shape != (eta.size, len(self.channels)):
            raise VisorInputError(
                f"values must have shape ({eta.size}, {len(self.channels)}), got {values.shape}")
        if t is None:
            t = self.n_samples + np.arange(eta.size, dtype=float)
        t = np.asarray(t, dtype=float)
        prev = np.concatenate([[self._last_eta if self._last_eta is not None else np.nan], eta[:-1]])
        up = np.flatnonzero((prev < 0.0) & (eta >= 0.0))
        self.n_samples += eta.size
        if eta.size:
            self._last_eta = float(eta[-1])
        if up.size == 0:
            if self._started and eta.size:
                self._merge(values, t)
            return
        # close the running encounter with the samples before the first up-crossing
        if self._started and up[0] > 0:
            self._merge(values[: up[0]], t[: up[0]])
        if self._started:
            self._close()
        # complete encounters inside the chunk
        if up.size >= 2:
            mx = np.maximum.reduceat(values[: up[-1]], up[:-1], axis=0)
            mn = np.minimum.reduceat(values[: up[-1]], up[:-1], axis=0)
            am = encounter_argmax(values[:, 0], up)
            self._max.append(mx)
            self._min.append(mn)
            self._tmax.append(t[am])
            self._tstart.append(t[up[:-1]])
        # open the last encounter
        self._started = True
        self._run_max = values[up[-1]:].max(axis=0)
        self._run_min = values[up[-1]:].min(axis=0)
        self._run_tmax = float(t[up[-1] + int(np.argmax(values[up[-1]:, 0]))])
        self._run_tstart = float(t[up[-1]])

    def _merge(self, v, t) -> None:
        if v.shape[0] == 0:
            return
        vmax = v.max(axis=0)
        if vmax[0] > self._run_max[0]:
            self._run_tmax = float(t[int(np.argmax(v[:, 0]))])
        self._run_max = np.maximum(self._run_max, vmax)
        self._run_min = np.minimum(self._run_min, v.min(axis=0))

    def _close(self) -> None:
        self._max.append(self._run_max[None, :])
        self._min.append(self._run_min[None, :])
        self._tmax.append(np.array([self._run_tmax]))
        self._tstart.append(np.array([self._run_tstart]))

    def _stack(self, lst) -> np.ndarray:
        if not lst:
            return np.empty((0, len(self.channels)))
        return np.concatenate(lst, axis=0)

    @property
    def n_encounters(self) -> int:
        """Number of complete encounters so far."""
        return sum(a.shape[0] for a in self._max)

    def maxima(self) -> dict[str, np.ndarray]:
        """Per-encounter maxima, dict channel -> (n_enc,) array."""
        m = self._stack(self._max)
        return {c: m[:, i].copy() for i, c in enumerate(self.channels)}

    def minima(self) -> dict[str, np.ndarray]:
        """Per-encounter minima, dict channel -> (n_enc,) array."""
        m = self._stack(self._min)
        return {c: m[:, i].copy() for i, c in enumerate(self.channels)}

    def peak_times(self) -> np.ndarray:
        """Time (s, or sample index if no t was given) of the maximum of the first channel."""
        return np.concatenate(self._tmax) if self._tmax else np.empty(0)

    def start_times(self) -> np.ndarray:
        """Start time of each complete encounter (s, or sample index)."""
        return np.concatenate(self._tstart) if self._tstart else np.empty(0)


# --------------------------------------------------------------------------------------------
# Exceedance probability per encounter
# --------------------------------------------------------------------------------------------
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


def _tail(peaks, p_tail, min_points):
    """The k+1 largest values, descending (only these are sorted), n and k."""
    x = _clean(peaks)
    n = x.size
    k = max(int(np.floor(p_tail * (n + 1))), min(min_points, n - 1))
    k = min(k, n - 1)
    if k < 2:
        raise VisorInputError(f"too few encounters ({n}) for a tail fit")
    top = -np.partition(-x, k)[: k + 1]
    return np.sort(top)[::-1], n, k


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
    top = x[:k]
    u = float(x[k])
    p_u = (k + 1) / (n + 1.0)
    if method == "mle":
        sigma = float(np.mean(top - u))
    elif method == "lsq":
        lp = -np.log(np.arange(1, k + 2) / (n + 1.0))      # ranks 1..k+1 incl. threshold
        A = np.column_stack([np.ones(k + 1), lp])
        (a, sigma), *_ = np.linalg.lstsq(A, x[: k + 1], rcond=None)
        sigma = float(sigma)
        u = float(a + sigma * -np.log(p_u))                 # the line's value at p_u
    else:
        raise VisorInputError(f"method must be 'mle' or 'lsq', got {method!r}")
    if not sigma > 0:
        sigma = 0.0                                         # degenerate (constant) tail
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
    rng = np.random.default_rng(seed)
    reps = []
    for _ in range(n_boot):
        sample = np.concatenate([r[rng.integers(0, r.size, r.size)] for r in runs])
        reps.append(level_at(sample, p, method, p_tail))
    return np.moveaxis(np.nanquantile(np.asarray(reps, dtype=float), q, axis=0), 0, -1)


def encounters_per_24h(n_encounters: int, duration_s: float) -> float:
    """Encounters per 24 h (VALC106 Table 4.2) from a count over a simulated duration (s)."""
    d = require_positive("duration_s", duration_s)
    return float(n_encounters) * 86400.0 / d


# --------------------------------------------------------------------------------------------
# Level distributions (all samples) and wave crests against Rayleigh (VALC106 App. 2)
# --------------------------------------------------------------------------------------------
@dataclass
class LevelHistogram:
    """Streaming histogram of all samples of a channel ("one value taken at each time step",
    VALC106 §4), on fixed bin edges. ``add(x)`` per chunk; memory is the bin count."""

    edges: np.ndarray
    counts: np.ndarray = None
    below: int = 0
    above: int = 0

    def __post_init__(self):
        self.edges = np.asarray(self.edges, dtype=float)
        if self.edges.ndim != 1 or self.edges.size < 2 or np.any(np.diff(self.edges) <= 0):
            raise VisorInputError("edges must be a strictly increasing 1-D array")
        if self.counts is None:
            self.counts = np.zeros(self.edges.size - 1, dtype=np.int64)

    def add(self, x) -> None:
        x = np.asarray(x, dtype=float).ravel()
        self.below += int(np.count_nonzero(x < self.edges[0]))
        self.above += int(np.count_nonzero(x >= self.edges[-1]))
        self.counts += np.histogram(x, self.edges)[0]

    @property
    def n(self) -> int:
        return int(self.counts.sum() + self.below + self.above)

    def density(self) -> np.ndarray:
        """Probability density per unit of x in each bin (over all samples)."""
        return self.counts / (self.n * np.diff(self.edges))

    def exceedance(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, P(sample > x)) at the bin edges."""
        tail = np.concatenate([np.cumsum(self.counts[::-1])[::-1], [0]]) + self.above
        return self.edges.copy(), tail / self.n


def level_distribution(x, bins: int | np.ndarray = 100) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Distribution of all samples of a series (VALC106 App. 2 "level distribution").

    Returns ``(edges, density, exceedance_at_edges)``.
    """
    x = _clean(x, "x")
    if np.isscalar(bins):
        lo, hi = float(x.min()), float(x.max())
        if hi <= lo:
            hi = lo + 1.0
        bins = np.linspace(lo, hi + 1e-12 * max(1.0, abs(hi)), int(bins) + 1)
    h = LevelHistogram(np.asarray(bins, dtype=float))
    h.add(x)
    e, P = h.exceedance()
    return e, h.density(), P


def crest_trough(eta, starts=None) -> tuple[np.ndarray, np.ndarray]:
    """Crest heights (max η) and trough depths (−min η) per encounter (m), VALC106 App. 2.

    Without ``starts`` (the encounters of ``eta`` itself, checked as by :func:`encounter_starts`)
    this is :func:`visor_mj.seastate.crest_trough`, the one definition; with ``starts``, the
    encounters given.
    """
    eta = np.asarray(eta, dtype=float)
    if starts is None:
        encounter_starts(eta)            # the checks: 1-D and finite
        return _crest_trough(eta)
    return encounter_maxima(eta, starts), -encounter_minima(eta, starts)


def rayleigh_exceedance(a, hs: float | None = None, m0: float | None = None) -> np.ndarray:
    """Rayleigh exceedance of crest height ``a`` (m) for a narrow-band Gaussian sea:
    ``P(A > a) = exp(-a^2 / (2 m0)) = exp(-8 a^2 / Hs^2)`` (Hs = 4 sqrt(m0))."""
    if (hs is None) == (m0 is None):
        raise VisorInputError("give exactly one of hs or m0")
    if hs is None:
        hs = 4.0 * np.sqrt(require_positive("m0", m0))
    return _rayleigh(np.clip(np.asarray(a, dtype=float), 0, None), hs)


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
