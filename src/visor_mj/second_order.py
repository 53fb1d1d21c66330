"""Second-order (bound) waves of an irregular sea in deep water, at a point of the moving frame.

The linear sea of :mod:`visor_mj.seastate` is η1 = Σ a_i cos ψ_i, ψ_i = k_i·x − ω_i t + ε_i. To
second order in the wave slope its elevation gains the bound sum- and difference-frequency waves

    η2 = Σ_i Σ_j a_i a_j [K⁺_ij cos(ψ_i + ψ_j) + K⁻_ij cos(ψ_i − ψ_j)]            (ordered pairs)

(Longuet-Higgins 1963, "The effect of non-linearities on statistical distributions in the
theory of sea waves", J. Fluid Mech. 17, 459-480; Sharma & Dean 1981, "Second-order directional
seas and associated wave forces", Soc. Petroleum Eng. J. 21, 129-140). In the frame moving with
the ship the phases carry the encounter frequencies, ψ_i = k_i·x − ω_e,i t + ε_i, and so do the
bound waves: they travel with the free waves that force them.

Kernels (deep water, k_i = |k_i| = ω_i²/g)
------------------------------------------
Directional (Sharma & Dean 1981 in deep water, as written by Forristall 2000, J. Phys. Oceanogr.
30, 1931-1943, eq. 6-9, with the factor ¼ taken into K):

    K±_ij = ¼ { [D±_ij − (k_i·k_j ∓ k_i k_j)] / sqrt(k_i k_j) + k_i + k_j },
    D±_ij = 2 (√k_i ± √k_j)² (k_i·k_j ∓ k_i k_j) / [(√k_i ± √k_j)² − |k_i ± k_j|].

Long-crested (all k_i along one direction, k_i·k_j = k_i k_j): D⁺ = 0 and D⁻ =
−2 k_i √k_j (√k_i − √k_j) (k_i > k_j), so that

    K⁺_ij = (k_i + k_j)/4,      K⁻_ij = −|k_i − k_j|/4

(Longuet-Higgins 1963). Check: one component gives η2 = a² K⁺_ii cos 2ψ = ½ k a² cos 2ψ, the
Stokes (1847) second-order wave; and K⁻_ii = 0 (no mean set-down in deep water).
``tests/test_second_order.py`` derives both kernels again from the second-order free-surface
conditions (φ2_tt + g φ2_z = −∂_t|∇φ1|², η2 = −[φ2_t + ½|∇φ1|² + η1 φ1_tz]/g at z = 0) for pairs
of waves in arbitrary directions and compares them with the formulas here.

Cost: O(N) per sample for long-crested seas
-------------------------------------------
With Z_i(t) = a_i exp(i ψ_i) (the complex amplitude at the point times exp(−i ω_e,i t)),
Q = Σ Z_i (so η1 = Re Q) and P = Σ k_i Z_i, the sum-frequency part factorises,

    η2⁺ = Re Σ_ij (k_i + k_j)/4 Z_i Z_j = ½ Re(P Q).

For the difference part sort the components by k (k_1 <= ... <= k_N) and write
k_i − k_j = Σ_{j<l<=i} Δk_l (Δk_l = k_l − k_{l−1}): with the prefix sums L_l = Σ_{j<l} Z_j,

    Σ_{i>j} (k_i − k_j) Z_i Z̄_j = Σ_l Δk_l (Q − L_l) L̄_l,
    η2⁻ = −½ Re Σ_{i>j} (k_i − k_j) Z_i Z̄_j = −½ [k_N |Q|² − Re(Q P̄) − Σ_l Δk_l |L_l|²].

Per sample that is one cumulative sum over the components (for the value and each of the two
time derivatives, d/dt Z_i = −iω_e,i Z_i) and a few weighted sums: O(N), where the direct double
sum is O(N²). Memory is bounded: samples are evaluated in blocks of ``BLOCK_ENTRIES / N`` (at least 8).
Measured (``scripts/bench_second_order.py``, one core of the 2-core development machine): about
27 ns × N a sample when it was quiet, 55-60 ns × N while it ran other jobs, so a 36 h record at
dt = 0.01 s takes 1-2 min at N = 200 and 3-7 min at N = 500.

Short-crested seas have no such factorisation: :class:`SecondOrderPoint` evaluates the full
kernel as two (m × N)·(N × 2N) matrix products per block of m samples, O(N²) per sample, and
:data:`DIRECT_MAX` bounds N there.

Scope: the free incident sea only (no diffraction or radiation by the hull). The ship's motions
stay the first-order RAOs; the orbital velocity of the bow load model stays first order.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .constants import G
from .errors import VisorInputError, require_positive

__all__ = ["DIRECT_MAX", "Coefficients", "SecondOrderPoint", "sum_difference_kernels", "second_order_elevation",
           "stokes_second_order", "skewness", "forristall_parameters", "forristall_exceedance"]

#: Largest number of components of a short-crested second-order sea (full kernel, O(N²) a sample).
DIRECT_MAX = 200
#: Samples × components per block of the second-order evaluation (128 kB per complex array: the
#: block's arrays stay in cache, which matters more than the arithmetic: 2^13 ran 2-10x faster
#: than 2^16-2^18 on the development machine).
BLOCK_ENTRIES = 1 << 13


def sum_difference_kernels(k, theta=None) -> tuple[np.ndarray, np.ndarray]:
    """Deep-water second-order kernels (K⁺, K⁻), each (N, N), 1/m (module docstring).

    ``k``: wave numbers (N,), 1/m; ``theta``: directions of propagation (N,), rad, or None for
    a long-crested sea (the closed forms (k_i + k_j)/4 and −|k_i − k_j|/4).
    """
    k = np.asarray(k, dtype=float)
    if np.any(k <= 0):
        raise VisorInputError("wave numbers must be > 0")
    ki, kj = k[:, None], k[None, :]
    if theta is None:
        return 0.25 * (ki + kj), -0.25 * np.abs(ki - kj)
    th = np.asarray(theta, dtype=float)
    if th.shape != k.shape:
        raise VisorInputError("theta must have one direction per wave number")
    kx, ky = k * np.cos(th), k * np.sin(th)
    dot = kx[:, None] * kx[None, :] + ky[:, None] * ky[None, :]
    kk = ki * kj
    si, sj = np.sqrt(ki), np.sqrt(kj)
    kplus = np.hypot(kx[:, None] + kx[None, :], ky[:, None] + ky[None, :])
    kminus = np.hypot(kx[:, None] - kx[None, :], ky[:, None] - ky[None, :])
    dp = 2.0 * (si + sj) ** 2 * (dot - kk) / ((si + sj) ** 2 - kplus)
    num = 2.0 * (si - sj) ** 2 * (dot + kk)
    den = (si - sj) ** 2 - kminus
    # identical wave vectors: 0/0; the limit along one direction is D⁻ → 0 and K⁻ → 0
    same = np.abs(den) <= 1e-14 * (ki + kj)
    dm = np.where(same, 0.0, num / np.where(same, 1.0, den))
    root = np.sqrt(kk)
    kp = 0.25 * ((dp - (dot - kk)) / root + ki + kj)
    km = 0.25 * ((dm - (dot + kk)) / root + ki + kj)
    km = np.where(same, 0.0, km)
    return kp, km


@dataclass
class SecondOrderPoint:
    """The bound waves at one point of the moving frame, ready for long uniform records.

    ``amp``: complex amplitudes of η1 at the point at t = 0, a_i exp(i(k_i·x + ε_i)) (N,);
    ``omega_e``: encounter frequencies (N,), rad/s; ``k``: wave numbers (N,), 1/m; ``theta``:
    component directions (N,), rad, or None (long-crested: the O(N) factorisation).
    """

    amp: np.ndarray
    omega_e: np.ndarray
    k: np.ndarray
    theta: np.ndarray | None = None

    def __post_init__(self):
        amp = np.asarray(self.amp, dtype=complex)
        w = np.asarray(self.omega_e, dtype=float)
        k = np.asarray(self.k, dtype=float)
        if not (amp.shape == w.shape == k.shape) or amp.ndim != 1:
            raise VisorInputError("second order: amp, omega_e and k need one value per component")
        order = np.argsort(k, kind="stable")
        self.amp, self.omega_e, self.k = amp[order], w[order], k[order]
        if self.theta is not None:
            self.theta = np.asarray(self.theta, dtype=float)[order]
            if self.k.size > DIRECT_MAX:
                raise VisorInputError(f"second-order short-crested seas take at most {DIRECT_MAX} components "
                                      f"(full Sharma-Dean kernel, N^2 a sample), got {self.k.size}")
            kp, km = sum_difference_kernels(self.k, self.theta)
            self._K = np.concatenate([kp, km], axis=1)      # (N, 2N)
        self._dk = np.diff(self.k)
        self._basis: dict = {}

    @property
    def n(self) -> int:
        return int(self.k.size)

    def _table(self, dt: float, m: int):
        key = (float(dt), int(m))
        b = self._basis.get(key)
        if b is None:
            self._basis.clear()
            # component-major (N, m): the running sums over the components add whole rows
            b = self._basis[key] = np.exp(-1j * np.outer(self.omega_e, np.arange(m) * dt))
        return b

    def evaluate(self, t0: float, n: int, dt: float):
        """(η2, dη2/dt, d²η2/dt²) on t = t0 + j·dt, j < n (arrays, m, m/s, m/s²)."""
        n = int(n)
        out = np.empty((3, n))
        if n == 0:
            return out[0], out[1], out[2]
        m_blk = max(1, min(n, max(8, BLOCK_ENTRIES // max(self.n, 1))))
        B = self._table(dt, m_blk)
        for s in range(0, n, m_blk):
            e = min(s + m_blk, n)
            Z = (self.amp * np.exp(-1j * self.omega_e * (t0 + s * dt)))[:, None] * B[:, : e - s]
            out[:, s:e] = self._direct(Z) if self.theta is not None else self._factorised(Z)
        return out[0], out[1], out[2]

    def _factorised(self, Z0):
        """Long-crested: O(N) a sample (module docstring). Z0: (N, m) complex, sorted by k."""
        w, k = self.omega_e, self.k
        m = Z0.shape[1]
        miw = (-1j * w)[:, None]
        Z1 = Z0 * miw
        Z2 = Z1 * miw
        # real gemv on the (re, im) interleaved views (numpy's complex-by-real matvec is slow)
        P0, P1, P2 = ((k @ Zp.view(float)).view(complex) for Zp in (Z0, Z1, Z2))
        dk = self._dk
        # S_p[l] = Σ_{j<=l} Z_p[j]: the last row is Q_p; rows 0..N-2 are the prefix sums L_{l+1}
        S0 = np.cumsum(Z0, axis=0)
        S1 = np.cumsum(Z1, axis=0)
        S2 = np.cumsum(Z2, axis=0)
        Q0, Q1, Q2 = S0[-1], S1[-1], S2[-1]
        if dk.size:
            # weighted sums over l of real parts of products, on the (re, im) interleaved views
            v0 = S0[:-1].view(float)
            v1 = S1[:-1].view(float)
            v2 = S2[:-1].view(float)
            A0 = (dk @ (v0 * v0)).reshape(m, 2).sum(axis=1)
            A1 = 2.0 * (dk @ (v1 * v0)).reshape(m, 2).sum(axis=1)
            t = v2 * v0
            t += v1 * v1
            A2 = 2.0 * (dk @ t).reshape(m, 2).sum(axis=1)
        else:
            A0 = A1 = A2 = 0.0
        re = np.real
        kmax = k[-1]
        plus0 = 0.5 * re(P0 * Q0)
        plus1 = 0.5 * re(P1 * Q0 + P0 * Q1)
        plus2 = 0.5 * re(P2 * Q0 + 2.0 * P1 * Q1 + P0 * Q2)
        q0 = re(Q0 * Q0.conj())
        q1 = 2.0 * re(Q1 * Q0.conj())
        q2 = 2.0 * re(Q2 * Q0.conj()) + 2.0 * re(Q1 * Q1.conj())
        c0 = re(Q0 * P0.conj())
        c1 = re(Q1 * P0.conj() + Q0 * P1.conj())
        c2 = re(Q2 * P0.conj() + 2.0 * Q1 * P1.conj() + Q0 * P2.conj())
        return (plus0 - 0.5 * (kmax * q0 - c0 - A0),
                plus1 - 0.5 * (kmax * q1 - c1 - A1),
                plus2 - 0.5 * (kmax * q2 - c2 - A2))

    def _direct(self, Z):
        """Short-crested: the full kernel, O(N²) a sample. Z: (N, m) complex."""
        w = self.omega_e
        n = self.n
        Z = Z.T
        W = Z * w
        W2 = W * w
        YZ = Z @ self._K          # [Z K⁺ | Z K⁻]
        YW = W @ self._K
        Y, V = YZ[:, :n], YZ[:, n:]
        Yw, Vw = YW[:, :n], YW[:, n:]
        re = np.real
        # sum: Re Σ K⁺ Z_i Z_j and its derivatives (d/dt Z = −iωZ, K symmetric)
        p0 = re(np.sum(Y * Z, axis=1))
        p1 = re(-2j * np.sum(Yw * Z, axis=1))
        p2 = -2.0 * re(np.sum(Y * W2, axis=1) + np.sum(Yw * W, axis=1))
        # difference: Re Σ K⁻ Z_i conj(Z_j)
        m0 = re(np.sum(Z * V.conj(), axis=1))
        m1 = 2.0 * np.imag(np.sum(W * V.conj(), axis=1))
        m2 = -2.0 * re(np.sum(W2 * V.conj(), axis=1) - np.sum(W * Vw.conj(), axis=1))
        return p0 + m0, p1 + m1, p2 + m2


class Coefficients(dict):
    """The linear channels' complex amplitudes (a dict, as :func:`visor_mj.seastate.synthesize`
    takes them) that also carry the bound waves at the same point (``second_order``), so that
    every evaluation of the kinematics from these coefficients adds them."""

    def __init__(self, channels, second_order: SecondOrderPoint | None = None):
        super().__init__(channels)
        self.second_order = second_order


def _point_amplitudes(comps, x: float, y: float, heading_rad: float):
    mu = comps.headings(heading_rad)
    return comps.complex_amplitude * np.exp(1j * comps.k * (x * np.cos(mu) + y * np.sin(mu)))


def point(comps, x: float = 0.0, y: float = 0.0, speed_mps: float = 0.0, heading_rad: float = math.pi):
    """:class:`SecondOrderPoint` of :class:`visor_mj.seastate.WaveComponents` at (x, y) of the moving frame."""
    theta = None if comps.direction is None else np.asarray(comps.headings(heading_rad), dtype=float)
    return SecondOrderPoint(_point_amplitudes(comps, x, y, heading_rad), comps.encounter(speed_mps, heading_rad),
                            comps.k, theta)


def second_order_elevation(comps, t, x: float = 0.0, y: float = 0.0, speed_mps: float = 0.0,
                           heading_rad: float = math.pi):
    """(η2, η̇2, η̈2) at (x, y) of the moving frame at the times ``t`` by the direct double sum.

    O(N²) per sample, for checks and short records; long records: :class:`SecondOrderPoint`.
    """
    t = np.asarray(t, dtype=float)
    theta = None if comps.direction is None else np.asarray(comps.headings(heading_rad), dtype=float)
    kp, km = sum_difference_kernels(comps.k, theta)
    c = _point_amplitudes(comps, x, y, heading_rad)
    w = comps.encounter(speed_mps, heading_rad)
    out = np.empty((3,) + t.shape)
    flat = t.ravel()
    o = out.reshape(3, -1)
    wp = w[:, None] + w[None, :]
    wm = w[:, None] - w[None, :]
    for s in range(0, flat.size, 256):
        Z = c[None, :] * np.exp(-1j * np.outer(flat[s:s + 256], w))
        zz = Z[:, :, None] * Z[:, None, :]
        zc = Z[:, :, None] * Z.conj()[:, None, :]
        for p in range(3):
            fp = (-1j * wp) ** p
            fm = (-1j * wm) ** p
            o[p, s:s + 256] = np.real(np.sum(kp * fp * zz + km * fm * zc, axis=(1, 2)))
    return out[0], out[1], out[2]


def stokes_second_order(a: float, k: float, phase):
    """Stokes (1847) second-order deep-water wave: a cos θ + ½ k a² cos 2θ, m."""
    th = np.asarray(phase, dtype=float)
    return a * np.cos(th) + 0.5 * k * a * a * np.cos(2.0 * th)


def skewness(comps, heading_rad: float = math.pi) -> float:
    """Skewness λ3 = E[η³]/σ³ of η1 + η2 to leading order, 3 E[η1² η2]/σ³, for these components.

    E[η1² η2] = Σ_{i≠j} a_i² a_j² (K⁺_ij + K⁻_ij)/2 + Σ_i a_i⁴ K⁺_ii/4 (averaged over the
    phases). For a narrow band at k_p it tends to 3 k_p σ (Longuet-Higgins 1963; Tayfun 1980,
    J. Geophys. Res. 85(C3), 1548-1552): in a long-crested sea K⁺ + K⁻ = min(k_i, k_j)/2.
    """
    theta = None if comps.direction is None else np.asarray(comps.headings(heading_rad), dtype=float)
    kp, km = sum_difference_kernels(comps.k, theta)
    a2 = comps.amp**2
    off = a2[:, None] * a2[None, :] * (kp + km) / 2.0
    e3 = float(np.sum(off) - np.sum(np.diag(off)) + np.sum(a2**2 * np.diag(kp)) / 4.0)
    sigma = math.sqrt(float(np.sum(a2)) / 2.0)
    return 3.0 * e3 / sigma**3


def forristall_parameters(hs: float, t1: float, depth: float | None = None,
                          short_crested: bool = False) -> tuple[float, float]:
    """Weibull (α, β) of the second-order crest heights of Forristall (2000), eq. 4-5 (2-D) / 6-7 (3-D).

    P(η_c > η) = exp(−(η/(α Hs))^β), with the steepness S1 = 2π Hs/(g T1²) and the Ursell number
    Ur = Hs/(k1² d³) (k1: the wave number of the mean period T1 = 2π m0/m1 at depth d; Ur = 0 in
    deep water, ``depth=None``):

    * long-crested (2-D): α = 0.3536 + 0.2892 S1 + 0.1060 Ur, β = 2 − 2.1597 S1 + 0.0968 Ur²;
    * short-crested (3-D): α = 0.3536 + 0.2568 S1 + 0.0800 Ur, β = 2 − 1.7912 S1 − 0.5302 Ur + 0.284 Ur².

    At S1 = Ur = 0 both are the Rayleigh law, α = 1/√8, β = 2. The 2-D coefficients are the
    ones the project's issue quotes and as we know the paper; the 3-D ones are as we recall them
    (not checked against the paper here; their Ur terms vanish in deep water, where this package
    works).
    """
    hs = require_positive("hs", hs)
    t1 = require_positive("t1", t1)
    s1 = 2.0 * math.pi * hs / (G * t1**2)
    if depth is None or not math.isfinite(depth):
        ur = 0.0
    else:
        from scipy.optimize import brentq
        d = require_positive("depth", depth)
        w = 2.0 * math.pi / t1
        k1 = brentq(lambda k: G * k * math.tanh(k * d) - w * w, 1e-9, 10 * w * w / G + 10.0)
        ur = hs / (k1**2 * d**3)
    if short_crested:
        return 0.3536 + 0.2568 * s1 + 0.0800 * ur, 2.0 - 1.7912 * s1 - 0.5302 * ur + 0.284 * ur**2
    return 0.3536 + 0.2892 * s1 + 0.1060 * ur, 2.0 - 2.1597 * s1 + 0.0968 * ur**2


def forristall_exceedance(eta_c, hs: float, t1: float, depth: float | None = None, short_crested: bool = False):
    """Forristall (2000) probability that a crest exceeds ``eta_c`` (m): exp(−(η/(α Hs))^β)."""
    a, b = forristall_parameters(hs, t1, depth, short_crested)
    x = np.maximum(np.asarray(eta_c, dtype=float), 0.0)
    return np.exp(-((x / (a * hs)) ** b))
