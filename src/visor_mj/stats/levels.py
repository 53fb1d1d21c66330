"""Level distributions: all samples of a channel, not only the peaks (VALC106 §4, App. 2).

This module owns the streaming histogram of every sample of a channel ("one value taken at each
time step", :class:`LevelHistogram`) and the level distribution of a series
(:func:`level_distribution`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import VisorInputError
from .extremes import _clean

__all__ = ["LevelHistogram", "level_distribution"]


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
