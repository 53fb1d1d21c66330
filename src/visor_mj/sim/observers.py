"""The observers of a run: per-encounter peaks, output channels, windows and full records.

This module owns what a run keeps of its samples: :class:`_Peaks` (the streaming per-encounter
maxima and minima of every channel), :func:`channels` (the output channels of
:data:`visor_mj.scenario.CHANNELS` from kinematics, loads and reactions), :func:`channel_names`
(the ``[output] channels`` selection), :func:`choose_windows` and :func:`windows_dataset` (the
±``window_s`` windows around the largest F_Z peaks, and the failure window) and
:func:`series_dataset` (the full record). It imports neither mujoco nor the plant.
"""
from __future__ import annotations

import numpy as np

from ..attributes import annotate
from ..scenario import CHANNELS
from .records import Kinematics, Reactions

__all__ = ["ChannelBlock", "channels", "channel_names", "feed", "choose_windows", "windows_dataset", "series_dataset"]


class _Peaks:
    """Streaming per-encounter maxima and minima of many channels (bounded memory).

    Same definition as :mod:`visor_mj.stats` (encounter ``j`` = samples from one zero up-crossing
    of η, ``eta[i-1] < 0 <= eta[i]``, to the next; incomplete first/last encounters dropped), laid
    out channel-major so that one ``reduceat`` per chunk covers all channels. Also records the time
    of the maximum of the first channel in each encounter. ``tests/test_sim.py`` checks it against
    :func:`visor_mj.stats.encounter_maxima`.
    """

    def __init__(self, names):
        self.names = list(names)
        self.nc = len(self.names)
        self._last = np.nan
        self._started = False
        self._rmax = self._rmin = None
        self._rt = np.nan
        self._max, self._min, self._tmax, self._atmax = [], [], [], []
        self._rval = None
        self._buf = None

    def update(self, eta, cols, t):
        eta = np.asarray(eta, float)
        n = eta.size
        if n == 0:
            return
        if isinstance(cols, np.ndarray) and cols.shape == (self.nc, n):
            A = cols                           # the channels as rows already (a ChannelBlock)
        else:
            if self._buf is None or self._buf.shape[1] < n:
                self._buf = np.empty((self.nc, n))
            A = self._buf[:, :n]
            for i, c in enumerate(cols):
                A[i] = c
        prev = np.empty(n)
        prev[0] = self._last
        prev[1:] = eta[:-1]
        self._last = eta[-1]
        up = np.flatnonzero((prev < 0.0) & (eta >= 0.0))
        if up.size == 0:
            if self._started:
                self._merge(A, t)
            return
        if self._started:
            if up[0] > 0:
                self._merge(A[:, : up[0]], t[: up[0]])
            self._max.append(self._rmax[:, None].copy())
            self._min.append(self._rmin[:, None].copy())
            self._tmax.append(np.array([self._rt]))
            self._atmax.append(self._rval[:, None].copy())
        if up.size >= 2:
            B = A[:, up[0]: up[-1]]
            idx = up[:-1] - up[0]
            mx = np.maximum.reduceat(B, idx, axis=1)
            self._max.append(mx)
            self._min.append(np.minimum.reduceat(B, idx, axis=1))
            v = B[0]
            rep = np.repeat(mx[0], np.diff(up))
            hit = np.flatnonzero(v == rep)
            seg = np.searchsorted(idx, hit, side="right") - 1
            _, first = np.unique(seg, return_index=True)
            self._tmax.append(np.asarray(t)[up[0] + hit[first]])
            self._atmax.append(A[:, up[0] + hit[first]])
        tail = A[:, up[-1]:]
        self._started = True
        self._rmax = tail.max(axis=1)
        self._rmin = tail.min(axis=1)
        j = int(np.argmax(tail[0]))
        self._rt = float(t[up[-1] + j])
        self._rval = tail[:, j].copy()

    def _merge(self, A, t):
        if A.shape[1] == 0:
            return
        m0 = A[0].max()
        if m0 > self._rmax[0]:
            j = int(np.argmax(A[0]))
            self._rt = float(t[j])
            self._rval = A[:, j].copy()
        np.maximum(self._rmax, A.max(axis=1), out=self._rmax)
        np.minimum(self._rmin, A.min(axis=1), out=self._rmin)

    def _cat(self, lst):
        return np.concatenate(lst, axis=1) if lst else np.empty((self.nc, 0))

    def maxima(self):
        m = self._cat(self._max)
        return {c: m[i].copy() for i, c in enumerate(self.names)}

    def minima(self):
        m = self._cat(self._min)
        return {c: m[i].copy() for i, c in enumerate(self.names)}

    def peak_times(self):
        return np.concatenate(self._tmax) if self._tmax else np.empty(0)

    def at_max(self):
        """Every channel at the time of the first channel's maximum in each encounter."""
        m = self._cat(self._atmax)
        return {c: m[i].copy() for i, c in enumerate(self.names)}

def channel_names(output):
    """The channels a run records: every one of :data:`~visor_mj.scenario.CHANNELS`, or the
    ``[output] channels`` selection plus time, η and F_Z (always kept)."""
    names = list(CHANNELS)
    if output.channels != "all":
        keep = set(output.channels) | {"time_s", "eta_m", "fz_kN"}
        names = [c for c in names if c in keep]
    return names


def feed(acc, ch, full):
    """One chunk of channels ``ch`` into the peaks ``acc`` (and, float32, into ``full``); a
    :class:`ChannelBlock` of the peaks' channel order is read as it is, without a copy."""
    stack = ch.stack if isinstance(ch, ChannelBlock) and ch.order == acc.names else None
    acc.update(ch["eta_m"], [ch[c] for c in acc.names] if stack is None else stack, ch["time_s"])
    if full is not None:
        full.append({c: np.asarray(ch[c], np.float32) for c in ch})


class ChannelBlock(dict):
    """The channels of one chunk (name -> array), those of ``order`` the rows of one
    ``(len(order), n)`` array ``stack`` (which the per-encounter peaks read as they are)."""

    order: list
    stack: np.ndarray


def channels(kin: Kinematics, ld, f_locks, r: Reactions, m_open, theta, inertia, lock_names, order=None):
    """The output channels (names and units: :data:`visor_mj.scenario.CHANNELS`).

    ``r``: the reactions on the visor (:class:`Reactions`); ``inertia``: the visor's inertial
    force −m a_COM (x, z), N. Reactions are reported as loads on the hull (minus the reaction on
    the visor), so that hinge + locks + seat = hydrodynamic load + weight + inertia at every sample.

    ``order`` (the names of a :class:`_Peaks`): only these channels, written into the rows of one
    new array, returned as a :class:`ChannelBlock` (the same numbers: each channel is its SI
    array, or that array divided by ±1000, either way)."""
    hx, hz = r.hinge_x, r.hinge_z
    # name: (array, divisor or None); a load on the hull is the reaction on the visor over −1000
    src = {
        "time_s": (kin.t, None), "eta_m": (kin.incident[0], None), "heave_m": (kin.heave[0], None),
        "pitch_rad": (kin.pitch[0], None), "rel_motion_m": (ld["rel_motion"], None),
        "rel_velocity_mps": (ld["rel_velocity"], None), "rel_accel_mps2": (ld["rel_accel"], None),
        "draught_m": (ld["draught"], None),
        "f_inertia_kN": (ld["f_inertia"], 1e3), "f_radiation_kN": (ld["f_radiation"], 1e3),
        "f_hydrostatic_kN": (ld["f_hydrostatic"], 1e3), "f_froude_krylov_kN": (ld["f_froude_krylov"], 1e3),
        "f_impact_kN": (ld["f_impact"], 1e3), "f_steady_kN": (ld["f_steady"], 1e3),
        "f_weight_kN": (ld["f_weight"], 1e3), "fz_kN": (ld["fz"], 1e3), "fx_kN": (ld["fx"], 1e3),
        "hinge_fx_kN": (hx, -1e3), "hinge_fz_kN": (hz, -1e3),
    }
    for j, name in enumerate(lock_names):
        src[f"lock_{name}_kN"] = (f_locks[:, j], 1e3)
    src.update({
        "hydro_fz_kN": (ld["fz_hydro"], 1e3), "locks_fx_kN": (r.locks_x, -1e3), "locks_fz_kN": (r.locks_z, -1e3),
        "seat_kN": (r.seat, 1e3), "seat_fx_kN": (r.seat_x, 1e3), "seat_fz_kN": (r.seat_z, 1e3),
        "visor_inertia_fx_kN": (inertia[0], 1e3), "visor_inertia_fz_kN": (inertia[1], 1e3),
        "opening_moment_kNm": (m_open, 1e3),
        "opening_angle_deg": ((np.degrees(theta) if np.ndim(theta) else np.full(kin.t.shape, np.degrees(theta))),
                              None),
    })
    if order is None:
        return {c: (a if d is None else a / d) for c, (a, d) in src.items()}
    block = ChannelBlock()
    block.order = list(order)
    block.stack = np.empty((len(block.order), kin.t.size))
    for row, c in zip(block.stack, block.order):
        a, d = src[c]
        if d is None:
            row[...] = a
        else:
            np.divide(a, d, out=row)
        block[c] = row
    return block


def choose_windows(fz_peaks, ptimes, nwin: int, w: float, post=None):
    """The peak times of the windows: the ``nwin`` largest F_Z peaks, each more than 2 ``w`` from
    the ones already chosen, none within ``w`` of the post-failure record ``post``."""
    order = np.argsort(fz_peaks)[::-1]
    chosen = []
    for i in order:
        if len(chosen) >= nwin:
            break
        tp = float(ptimes[i])
        if post is not None and tp >= post["time_s"][0] - w:
            continue
        if all(abs(tp - c) > 2 * w for c in chosen):
            chosen.append(tp)
    return chosen


def windows_dataset(wins, names, nhalf: int, w: float, dt: float, scenario_name: str, failure_window: bool):
    """The windows ``wins`` (list of (peak time, channels)) as an xarray Dataset (``window`` ×
    ``sample``, NaN-padded to the longest), annotated (:func:`visor_mj.attributes.annotate`)."""
    import xarray as xr
    n = 2 * nhalf + 1
    data = {c: np.full((len(wins), max(n, max((len(ch["time_s"]) for _, ch in wins), default=n))), np.nan)
            for c in names}
    for iw, (_tp, ch) in enumerate(wins):
        for c in names:
            data[c][iw, : len(ch[c])] = ch[c]
    ds = xr.Dataset({c: (("window", "sample"), data[c]) for c in names if c != "time_s"},
                    coords={"window": np.arange(len(wins)), "peak_time_s": ("window", [tp for tp, _ in wins]),
                            "time_s": (("window", "sample"), data["time_s"])})
    annotate(ds)
    ds.attrs.update({"title": f"visor-mj windows ±{w:g} s around the largest F_Z peaks",
                     "scenario": scenario_name, "dt_s": dt,
                     "failure_window": int(failure_window)})
    return ds


def series_dataset(cols, names):
    """The full record of one run (channels ``cols``) as an annotated xarray Dataset."""
    import xarray as xr
    ds = xr.Dataset({c: ("time", cols[c]) for c in names if c != "time_s"},
                    coords={"time_s": ("time", cols["time_s"])})
    ds.attrs["title"] = "visor-mj full record of one run"
    return annotate(ds)
