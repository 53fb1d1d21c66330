"""Wave encounters and the peaks of a channel in each (VALC106 §4), and the crests against Rayleigh.

This module owns the definition of a wave encounter (the zero up-crossings of η at the visor in the
moving frame, :func:`encounter_starts`), the per-encounter maxima, minima and arg-maxima of a
series (:func:`encounter_maxima`, :func:`encounter_minima`, :func:`encounter_argmax`), their
streaming form for chunked records (:class:`EncounterAccumulator`), and the crest heights and
trough depths per encounter with their Rayleigh law (:func:`crest_trough`,
:func:`rayleigh_exceedance`, VALC106 App. 2). The definitions are in :mod:`visor_mj.stats`.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import VisorInputError, require_positive
from ..seastate import crest_trough as _crest_trough
from ..seastate import rayleigh_exceedance as _rayleigh
from ..seastate import zero_upcrossings

__all__ = ["encounter_starts", "encounter_maxima", "encounter_minima", "encounter_argmax", "EncounterAccumulator",
           "crest_trough", "rayleigh_exceedance", "rise_time"]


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


def rise_time(t, y, j0: int, i: int) -> float:
    """Seconds from 10 % to 90 % of the rise of ``y`` (s-sampled at ``t``) from sample ``j0`` to
    sample ``i`` (VALC106 §5: the rise of the largest loads)."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    a = y[i] - y[j0]
    up = y[j0:i + 1] - y[j0]
    return float(t[j0 + np.flatnonzero(up >= 0.9 * a)[0]] - t[j0 + np.flatnonzero(up >= 0.1 * a)[0]])
