"""Fast lookup of the visor tables: one resampled table on a uniform draught grid.

This module owns :class:`FastTables`, the visor coefficients of :class:`visor_mj.visor.VisorTables`
resampled once so that a load evaluation is one index and one linear interpolation.
"""
from __future__ import annotations

import numpy as np

from .params import VisorTablesLike

__all__ = [
    "FastTables", "lerp_rows"
]


# --------------------------------------------------------------------------------------------
# Fast lookup of the visor tables
# --------------------------------------------------------------------------------------------
_FAST_COLS = ("volume", "waterplane_area", "m33", "dm33_dd", "b33", "db33_dd")


def lerp_rows(values, differences, cols, i, w, cache: dict) -> np.ndarray:
    """``values[k][i] + w · differences[k][i]`` for each k of ``cols``, as the rows of one
    (len(cols), len(i)) array: linear interpolation on a uniform grid (``i`` the cells, ``w`` the
    fractions) with one gather from a (2 len(cols), n) table, made once per selection and kept in
    ``cache``. The same numbers as the column-by-column sums (w·Δ + v = v + w·Δ exactly)."""
    key = tuple(cols)
    vd = cache.get(key)
    if vd is None:
        vd = cache[key] = np.stack([values[k] for k in key] + [differences[k] for k in key])
    g = vd.take(i, axis=1)
    out = np.multiply(g[len(key):], w)
    out += g[: len(key)]
    return out


class FastTables:
    """The visor tables resampled on a fine uniform draught grid for fast vectorised lookup.

    Linear interpolation between samples ``step`` m apart (default 2 mm): with smooth (cubic) table
    functions the error is ≤ step²/8 · max|f''| (about 1e-6 relative here). Same methods as
    :class:`visor_mj.visor.VisorTables`; below ``z_low`` every value is 0, above ``z_top`` clamped.
    """

    def __init__(self, tables: VisorTablesLike, step: float = 0.002):
        self.source = tables
        self.z_low = float(tables.z_low)
        self.z_top = float(tables.z_top)
        n = int(np.ceil((self.z_top - self.z_low) / step)) + 1
        self.grid = np.linspace(self.z_low, self.z_top, n)
        self.step = (self.z_top - self.z_low) / (n - 1)
        cols = [np.asarray(getattr(tables, c)(self.grid), dtype=float) for c in _FAST_COLS]
        bc = np.asarray(tables.buoyancy_centroid(self.grid), dtype=float)
        wc = np.asarray(tables.waterplane_centroid(self.grid), dtype=float)
        # at z_low the centroids may be undefined (nothing wetted): take the first finite value
        for arr in (bc, wc):
            bad = ~np.all(np.isfinite(arr), axis=1)
            if bad.all():
                arr[:] = 0.0
            elif bad.any():
                good = np.flatnonzero(~bad)
                arr[bad] = arr[good[np.argmin(np.abs(good[:, None] - np.flatnonzero(bad)[None, :]), axis=0)]]
        self.table = np.column_stack(cols + [bc, wc])  # (n, 6 + 3 + 3)
        # one extra "dry" row: coefficients 0, centroids at the lower end
        above = self.table[n - 1].copy()
        above[[3, 5]] = 0.0  # above the top: coefficients clamped, their derivatives 0
        self.table = np.vstack([self.table, np.concatenate([np.zeros(6), self.table[0, 6:]]), above])
        self._dry = n
        self._above = n + 1
        diff = np.zeros_like(self.table)
        diff[: n - 1] = self.table[1:n] - self.table[: n - 1]
        self._val = [np.ascontiguousarray(self.table[:, k]) for k in range(12)]
        self._dif = [np.ascontiguousarray(diff[:, k]) for k in range(12)]
        self._rows: dict = {}   # lerp_rows tables of the selections asked for

    def _index(self, d):
        u = (np.asarray(d, dtype=float) - self.z_low) * (1.0 / self.step)
        dry = u < 0.0
        top = u >= self.grid.size - 1.0
        u = np.clip(u, 0.0, self.grid.size - 1.0)
        i = u.astype(np.int64)
        w = u - i
        i[dry] = self._dry
        i[top] = self._above
        w[dry | top] = 0.0
        return i, w

    def columns(self, d, cols=range(12)):
        """Selected columns (list of arrays) at draughts d; column k as in :meth:`lookup`."""
        i, w = self._index(np.atleast_1d(d))
        return list(lerp_rows(self._val, self._dif, cols, i, w, self._rows))

    def lookup(self, d):
        """All columns at draughts d: (len(d), 12) = volume, A_wv, m33, dm33, b33, db33, bc(3), wc(3)."""
        return np.column_stack(self.columns(d))

    def _col(self, k, d):
        d = np.atleast_1d(np.asarray(d, dtype=float))
        return self.lookup(d)[:, k]

    def volume(self, d): return self._col(0, d)
    def waterplane_area(self, d): return self._col(1, d)
    def m33(self, d): return self._col(2, d)
    def dm33_dd(self, d): return self._col(3, d)
    def b33(self, d): return self._col(4, d)
    def db33_dd(self, d): return self._col(5, d)
    def buoyancy_centroid(self, d): return self.lookup(np.atleast_1d(d))[:, 6:9]
    def waterplane_centroid(self, d): return self.lookup(np.atleast_1d(d))[:, 9:12]
