"""Irregular-wave synthesis: linear channels and two derivatives on a uniform time grid.

This module owns :func:`synthesize` (the chunked phasor-table product of the
:mod:`visor_mj.seastate` docstring), the direct cosine sums of :func:`wave_kinematics` and
:func:`response_kinematics`, and the chunking helper :func:`iter_chunks`.
"""
from __future__ import annotations

from collections.abc import Iterator, Mapping

import numpy as np

from ..errors import VisorInputError, require_positive
from .components import WaveComponents

__all__ = [
    "response_kinematics", "synthesize", "wave_kinematics"
]


# --------------------------------------------------------------------------------------------
# Kinematics
# --------------------------------------------------------------------------------------------
def _point_phasor(comps: WaveComponents, x, y, heading_rad):
    k = comps.k
    mu = comps.headings(heading_rad)
    return comps.complex_amplitude * np.exp(1j * k * (x * np.cos(mu) + y * np.sin(mu)))


def _direct(coeff: np.ndarray, omega_e: np.ndarray, t: np.ndarray, chunk: int = 8192):
    """Direct sum Re[Σ c exp(−iω t)] with its two time derivatives, chunked over t."""
    t = np.asarray(t, dtype=float)
    out = np.empty((3,) + t.shape)
    flat_t = t.ravel()
    o = out.reshape(3, -1)
    for s in range(0, flat_t.size, chunk):
        tt = flat_t[s:s + chunk, None]
        e = coeff[None, :] * np.exp(-1j * omega_e[None, :] * tt)
        o[0, s:s + chunk] = e.real.sum(axis=1)
        o[1, s:s + chunk] = (e * (-1j * omega_e)).real.sum(axis=1)
        o[2, s:s + chunk] = (e * (-(omega_e**2))).real.sum(axis=1)
    return out[0], out[1], out[2]


def wave_kinematics(comps: WaveComponents, t, x: float = 0.0, y: float = 0.0, speed_mps: float = 0.0,
                    heading_rad: float = np.pi):
    """Elevation η (m) and its time derivatives η̇ (m/s), η̈ (m/s²) at (x, y) of the moving frame.

    VALC106 eq. (1) with ω replaced by ω_e (eq. 2). ``t`` is any array of times, s.
    For long uniform records prefer :func:`synthesize`.
    """
    we = comps.encounter(speed_mps, heading_rad)
    return _direct(_point_phasor(comps, x, y, heading_rad), we, t)


def response_kinematics(comps: WaveComponents, transfer, t, speed_mps: float, heading_rad: float):
    """A linear response ξ(t) = Σ |R| a cos(−ω_e t + α + ε) and its derivatives (VALC106 eq. 4).

    ``transfer`` is the complex transfer function R(ω_i) at the components (e.g. the heave RAO
    in m/m, the pitch RAO in rad/m), referred to the wave crest at the origin.
    """
    r = np.asarray(transfer, dtype=complex)
    if r.shape != comps.omega.shape:
        raise VisorInputError(f"transfer must have one value per component ({comps.n}), got shape {r.shape}")
    we = comps.encounter(speed_mps, heading_rad)
    return _direct(r * comps.complex_amplitude, we, t)


#: Largest phasor table of :func:`synthesize` (samples × components, per cos/sin half): 2^22
#: entries, 32 MB. Up to it a chunk is one product (N = 20 at the simulator's 16384-sample
#: chunks: 0.33 M); beyond it (many components) the chunk is done in sub-blocks.
_BASIS_MAX = 1 << 22
#: Entries of the sub-block table beyond it (2^18: 4 MB, which stays in cache from chunk to chunk).
_BASIS_SUB = 1 << 18


#: The phasor tables of the last few frequency sets, (ω_e bytes, dt) -> (m, 2N) table (read only):
#: a run's windows and steps reuse the first rows of its chunks' table instead of new cosines.
_TABLES: dict = {}
#: How many frequency sets :data:`_TABLES` keeps (a run's, and one of a run on another thread).
_TABLES_KEPT = 2
#: The largest table kept (8 MiB; the simulator's, 16,384 samples × 20 components, is 5 MiB):
#: a larger one is made anew at each call, as before, so that memory stays bounded.
_TABLES_MAX_BYTES = 1 << 23


def _phasor_table(w: np.ndarray, dt: float, m: int) -> np.ndarray:
    """[cos(ω_e τ), sin(ω_e τ)] at τ = j·dt, j < m: an (m, 2N) table (a view of a cached one).

    Each entry is the elementwise function of its own τ_j and ω_e,i, so that the first m rows of
    a longer table are the table of m rows, bit for bit (``tests/test_seastate.py``)."""
    key = (w.tobytes(), float(dt))
    got = _TABLES.get(key)
    if got is None or got.shape[0] < m:
        arg = np.outer(np.arange(m) * dt, w)
        got = np.concatenate([np.cos(arg), np.sin(arg)], axis=1)  # Re[(c - i s)(a + i b)] = c a + s b
        got.flags.writeable = False
        if got.nbytes <= _TABLES_MAX_BYTES:
            for old in list(_TABLES)[: max(0, len(_TABLES) - _TABLES_KEPT + 1)]:   # the oldest (no
                _TABLES.pop(old, None)                                              # lock: atomic steps)
            _TABLES[key] = got
    return got[:m]


def iter_chunks(n_samples: int, chunk: int) -> Iterator[tuple[int, int]]:
    """(start, stop) index pairs covering range(n_samples) in chunks of at most ``chunk``."""
    for s in range(0, int(n_samples), int(chunk)):
        yield s, min(s + int(chunk), int(n_samples))


def synthesize(omega_e, coeffs: Mapping[str, np.ndarray], dt: float, n: int, t0: float = 0.0, chunk: int = 4096,
               block: int = 1) -> Iterator[tuple[np.ndarray, dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]]]:
    """Evaluate linear channels Re[Σ c_i exp(−iω_e,i t)] and two derivatives on t = t0 + j·dt.

    Parameters
    ----------
    omega_e : (N,) encounter frequencies, rad/s.
    coeffs : channel name -> (N,) complex amplitudes at t = 0 (e.g. η at x: A exp(ik(x cos μ + y sin μ));
        heave: R3·A; pitch: R5·A).
    dt : time step, s. n : number of samples. chunk : samples per phase reference and product
        (bounds memory). block : chunks per yielded array (each chunk computed as alone: the
        same numbers whatever ``block``; the many-component path yields one chunk at a time).

    Yields
    ------
    (t, {name: (value, d/dt, d²/dt²)}) per block of chunks.

    Cost: one (m × 2N)·(2N × 3M) real matrix product per chunk of m samples (see module docstring).
    """
    dt = require_positive("dt", dt)
    if int(n) < 0:
        raise VisorInputError(f"number of samples must be >= 0, got {n}")
    if int(block) < 1:
        raise VisorInputError(f"block must be >= 1 chunk, got {block}")
    w = np.asarray(omega_e, dtype=float)
    names = list(coeffs)
    if not names:
        return
    C = np.stack([np.asarray(coeffs[k], dtype=complex) for k in names], axis=1)  # (N, M)
    if C.shape[0] != w.size:
        raise VisorInputError("each channel needs one complex amplitude per component")
    D = np.concatenate([C, (-1j * w)[:, None] * C, (-(w**2))[:, None] * C], axis=1)  # (N, 3M)
    m_chunk = int(min(chunk, max(int(n), 1)))
    M = len(names)
    if w.size * m_chunk > _BASIS_MAX:
        # many components: the same product over sub-blocks of a table of at most _BASIS_MAX
        # entries per half (bounded memory at any N; the yielded chunks are unchanged)
        m_sub = max(16, _BASIS_SUB // w.size)
        basis = _phasor_table(w, dt, m_sub)
        tau = np.arange(m_chunk) * dt
        for s, e in iter_chunks(int(n), m_chunk):
            out = np.empty((e - s, 3 * M))
            for b, b2 in iter_chunks(e - s, m_sub):
                Dj = np.exp(-1j * w * (t0 + (s + b) * dt))[:, None] * D
                out[b:b2] = basis[: b2 - b] @ np.concatenate([Dj.real, Dj.imag], axis=0)
            t = t0 + s * dt + tau[: e - s]
            yield t, {name: (out[:, i], out[:, M + i], out[:, 2 * M + i]) for i, name in enumerate(names)}
        return
    tau = np.arange(m_chunk) * dt
    basis = _phasor_table(w, dt, m_chunk)  # (m, 2N)
    for bs, be in iter_chunks(int(n), m_chunk * int(block)):
        out = np.empty((3 * M, be - bs))   # (3M, samples): each channel one contiguous row
        t = np.empty(be - bs)
        for s, e in iter_chunks(be - bs, m_chunk):
            ts = t0 + (bs + s) * dt
            Dj = np.exp(-1j * w * ts)[:, None] * D
            R = np.concatenate([Dj.real, Dj.imag], axis=0)  # (2N, 3M)
            out[:, s:e] = (basis[: e - s] @ R).T
            t[s:e] = ts + tau[: e - s]
        yield t, {name: (out[i], out[M + i], out[2 * M + i]) for i, name in enumerate(names)}
