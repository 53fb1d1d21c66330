"""Sea state: wave spectra, irregular-wave synthesis and encounter kinematics (VALC106 §2.1, §3.1).

Conventions (docs/conventions.md): the moving frame translates with the ship at speed V along +x;
μ is the direction of wave propagation relative to +x (180° head seas); time dependence
exp(−iω_e t); deep water, k = ω²/g.

The long-crested sea is (VALC106 eq. 1, in the moving frame via eq. 2)

    η(x, y, t) = Σ a_i cos(k_i x cos μ + k_i y sin μ − ω_ei t + ε_i),
    ω_ei = ω_i − k_i V cos μ,                                   (eq. 2)
    a_i = sqrt(2 S(ω_i) Δω)                                      (eq. 3)

with one frequency drawn uniformly at random in each of N equal bands between a lower cut-off
ω_min and the upper cut-off ω_max = 1.72 rad/s, and one phase ε_i uniform in [0, 2π).

Lower cut-off
-------------
ω_min is the frequency below which the spectrum holds a fraction ``tail = 1e-3`` of its variance
(m0). For the two-parameter (ISSC/Bretschneider) spectrum the cumulative fraction below ω is
exactly exp(−1.25 (ω_p/ω)^4), so ω_min = ω_p (1.25 / ln(1/tail))^(1/4) = 0.652 ω_p; for JONSWAP
and user spectra it is found numerically. The variance lost below ω_min and above ω_max is
reported by :func:`draw_components` (``WaveComponents.m0_fraction``).

Speed of long records
---------------------
:func:`synthesize` evaluates any set of linear channels (η at a point, heave, pitch, ...) with
their first and second time derivatives on a uniform time grid. Per chunk of ``m`` samples it
forms the phasors exp(−iω_e t) as exp(−iω_e t_chunk) · exp(−iω_e τ) with a precomputed
(m × N) table of exp(−iω_e τ), so a chunk costs one real matrix product of size
(m × 2N) · (2N × 3M) for M channels: 6·N·M multiply-adds per sample (N = 20, M = 3: 360 MACs),
plus writing 3M doubles. There is no transcendental function per sample. ``scripts/bench_sea.py``
measures it against the direct cosine sum. Memory is bounded by the chunk size; the default chunk
(4096 samples) keeps the phasor table (4096 × 2N doubles) in cache, which matters more than the
arithmetic: the product is bound by reading that table (16·N bytes per sample). Many
components (N × chunk > ``_BASIS_MAX``, e.g. N = 1000 at the simulator's 16384-sample chunks)
are done in sub-blocks of a table of ``_BASIS_SUB`` entries (4 MB, kept in cache), so the cost
stays 6·N·M per sample at any N (``scripts/bench_second_order.py``: about 5 µs a sample at
N = 1000 on the loaded 2-core development machine) and memory bounded; smaller N keep the
single product, bit for bit.

Discretisations
---------------
``discretisation`` of :func:`draw_components` (scenario key ``sea.discretisation``):

* ``"valc106"`` (default, VALC106 §3.1): N equal bands, one frequency drawn uniformly in each,
  a_i = sqrt(2 S(ω_i) Δω).
* ``"equal_energy"``: N bands that each hold m0/N of the variance between the cut-offs; one
  frequency per band drawn from the spectrum within the band (inverse of the cumulative
  variance at (i + u_i)/N), and every a_i = sqrt(2 m0/N), so that Σa²/2 is the m0 between the
  cut-offs for every seed.
* ``"fine"``: the random-phase method: a deterministic equal-Δω grid (band centres),
  a_i = sqrt(2 S(ω_i) Δω), random phases only. In the earth frame the record repeats after
  2π/Δω (at N = 1000 and the base case, about 80 min): use it with many components.

Directional spreading
---------------------
``spreading="cos2s"``: the short-crested sea S(ω, θ) = S(ω) D(θ − μ) with
D(Δθ) = C(s) cos^{2s}(Δθ/2), C(s) = Γ(s + 1)/(2 √π Γ(s + ½)) (Longuet-Higgins, Cartwright &
Smith 1963, "Observations of the directional spectrum of sea waves using the motions of a
floating buoy", Ocean Wave Spectra, Prentice-Hall, 111-136), on −π < Δθ <= π. Each frequency
component keeps its amplitude and gets one direction (the single-summation method, which keeps
the record ergodic: Jefferys 1987, "Directional seas should be ergodic", Applied Ocean Research
9(4), 186-191),
drawn stratified: the N components take the N equal-probability strata of D in a random order,
each at a uniform position within its stratum. The frequencies and phases are those of the
long-crested sea of the same seed (the direction draws come after them), so the 1-D spectrum of
the components is exactly the long-crested one.

Seeds
-----
All randomness comes from ``numpy.random.default_rng(seed)``: the same seed gives bit-identical
components. The frequencies and phases do not depend on Hs, so a record scales exactly
linearly with Hs (``WaveComponents.scaled``), as in VALC106 §5.
"""
from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field, replace
from functools import lru_cache

import numpy as np
from scipy import integrate

from .constants import KNOT, G  # noqa: F401
from .errors import VisorInputError, require_positive

#: VALC106 §3.1 upper cut-off of the wave spectrum, rad/s.
OMEGA_MAX = 1.72

SPECTRA = ("jonswap", "issc")
#: ``sea.discretisation``: the VALC106 §3.1 random frequency per equal band, equal-energy bands,
#: a fine deterministic grid with random phases (see the module docstring).
DISCRETISATIONS = ("valc106", "equal_energy", "fine")
#: ``sea.spreading``: long-crested, or cos^2s((θ − μ)/2) about the mean direction μ.
SPREADINGS = ("none", "cos2s")

__all__ = [
    "G",
    "KNOT",
    "OMEGA_MAX",
    "BREAKING_STEEPNESS",
    "DISCRETISATIONS",
    "SPREADINGS",
    "SteepSeaWarning",
    "WaveComponents",
    "check_sea_steepness",
    "check_time_step",
    "max_encounter_frequency",
    "significant_steepness",
    "crest_trough",
    "draw_components",
    "draw_sea",
    "spreading_function",
    "spreading_quantile",
    "encounter_frequency",
    "issc",
    "jonswap",
    "lower_cutoff",
    "modal_from_mean_period",
    "rayleigh_exceedance",
    "response_kinematics",
    "spectral_moment",
    "synthesize",
    "wave_kinematics",
    "wavenumber",
    "zero_upcrossings",
]


# --------------------------------------------------------------------------------------------
# Spectra
# --------------------------------------------------------------------------------------------
def _pm_shape(omega: np.ndarray, omega_p: float) -> np.ndarray:
    """Pierson-Moskowitz shape ω^-5 exp(-1.25 (ω_p/ω)^4), zero at ω <= 0."""
    w = np.asarray(omega, dtype=float)
    out = np.zeros_like(w)
    pos = w > 0
    wp = w[pos]
    out[pos] = wp**-5 * np.exp(-1.25 * (omega_p / wp) ** 4)
    return out


def _peak_enhancement(omega: np.ndarray, omega_p: float, gamma: float, sigma_a: float, sigma_b: float):
    w = np.asarray(omega, dtype=float)
    sigma = np.where(w <= omega_p, sigma_a, sigma_b)
    r = np.exp(-((w - omega_p) ** 2) / (2.0 * sigma**2 * omega_p**2))
    return gamma**r


@lru_cache(maxsize=64)
def _jonswap_norm(gamma: float, sigma_a: float, sigma_b: float) -> float:
    """∫ shape·γ^r dω / ∫ shape dω for ω_p = 1 (dimensionless, scale-free)."""
    def f(w):
        return float(_pm_shape(np.array([w]), 1.0)[0]
                     * _peak_enhancement(np.array([w]), 1.0, gamma, sigma_a, sigma_b)[0])
    pts = [0.9, 1.0, 1.1]
    val = integrate.quad(f, 0.05, 1.0, points=pts[:2], limit=200, epsabs=0, epsrel=1e-11)[0]
    val += integrate.quad(f, 1.0, 50.0, points=[1.1, 2.0], limit=400, epsabs=0, epsrel=1e-11)[0]
    val += integrate.quad(f, 50.0, np.inf, limit=200)[0]
    # ∫ ω^-5 exp(-1.25 ω^-4) dω over (0, ∞) = 1/(4·1.25) = 0.2
    return val / 0.2


def issc(omega, hs: float, t0: float | None = None, t1: float | None = None):
    """Two-parameter ISSC (Bretschneider / ITTC) spectrum S(ω), m²·s.

    S(ω) = (5/16) Hs² ω_p⁴ ω⁻⁵ exp(−1.25 (ω_p/ω)⁴), ω_p = 2π/T0, so that m0 = Hs²/16 exactly.
    Give the modal (peak) period ``t0`` or the mean period ``t1`` = 2π m0/m1 (T0 = 1.2957 T1).
    """
    hs = require_positive("hs", hs)
    t0 = _resolve_period(t0, t1, "issc")
    wp = 2.0 * np.pi / t0
    return 5.0 / 16.0 * hs**2 * wp**4 * _pm_shape(omega, wp)


def jonswap(omega, hs: float, t0: float | None = None, gamma: float = 3.3, sigma_a: float = 0.07,
            sigma_b: float = 0.09, t1: float | None = None):
    """JONSWAP spectrum S(ω), m²·s, in terms of Hs and the modal period T0.

    S(ω) = C(γ) (5/16) Hs² ω_p⁴ ω⁻⁵ exp(−1.25 (ω_p/ω)⁴) γ^r,
    r = exp(−(ω − ω_p)² / (2 σ² ω_p²)), σ = 0.07 for ω ≤ ω_p and 0.09 above,
    with C(γ) computed by quadrature so that m0 = Hs²/16 exactly. γ = 1 gives :func:`issc`.
    ``t1`` (mean period) may be given instead of ``t0``.
    """
    hs = require_positive("hs", hs)
    gamma = require_positive("gamma", gamma)
    sigma_a = require_positive("sigma_a", sigma_a)
    sigma_b = require_positive("sigma_b", sigma_b)
    if t0 is None and t1 is not None:
        t0 = require_positive("t1", t1) * _modal_over_mean(gamma, sigma_a, sigma_b)
    t0 = _resolve_period(t0, None, "jonswap")
    wp = 2.0 * np.pi / t0
    base = 5.0 / 16.0 * hs**2 * wp**4 * _pm_shape(omega, wp)
    return base * _peak_enhancement(omega, wp, gamma, sigma_a, sigma_b) / _jonswap_norm(gamma, sigma_a, sigma_b)


@lru_cache(maxsize=64)
def _modal_over_mean(gamma: float, sigma_a: float, sigma_b: float) -> float:
    """T0/T1 of the JONSWAP shape (1.2957 for γ = 1)."""
    w = np.linspace(1e-3, 40.0, 400001)
    s = _pm_shape(w, 1.0) * _peak_enhancement(w, 1.0, gamma, sigma_a, sigma_b)
    m0 = integrate.trapezoid(s, w)
    m1 = integrate.trapezoid(s * w, w)
    # T1 = 2π m0/m1 with ω_p = 1 (T0 = 2π) -> T0/T1 = m1/m0
    return float(m1 / m0)


def modal_from_mean_period(t1: float, spectrum: str = "issc", gamma: float = 3.3) -> float:
    """Modal period T0 (s) of a spectrum with mean period T1 = 2π m0/m1 (s)."""
    t1 = require_positive("t1", t1)
    if spectrum == "issc":
        return t1 * _modal_over_mean(1.0, 0.07, 0.09)
    if spectrum == "jonswap":
        return t1 * _modal_over_mean(float(gamma), 0.07, 0.09)
    raise VisorInputError(f"spectrum must be one of {', '.join(SPECTRA)}, got {spectrum!r}")


def _resolve_period(t0, t1, name):
    if t0 is None and t1 is None:
        raise VisorInputError(f"{name}: give the modal period t0 or the mean period t1")
    if t0 is not None and t1 is not None:
        raise VisorInputError(f"{name}: give only one of t0 and t1")
    if t0 is None:
        return modal_from_mean_period(t1, "issc")
    return require_positive("t0", t0)


def _spectrum_callable(spectrum, hs, t0, gamma=3.3) -> tuple[Callable[[np.ndarray], np.ndarray], str]:
    """Resolve ``spectrum`` (name, callable S(ω) or (ω, S) table) to a callable and a name."""
    if isinstance(spectrum, str):
        name = spectrum.strip().lower()
        if name == "jonswap":
            return (lambda w: jonswap(w, hs, t0, gamma=gamma)), name
        if name in ("issc", "bretschneider", "ittc"):
            return (lambda w: issc(w, hs, t0)), "issc"
        raise VisorInputError(f"spectrum must be one of {', '.join(SPECTRA)} (or a callable/table), got {spectrum!r}")
    if callable(spectrum):
        def f(w, _s=spectrum):
            out = np.asarray(_s(np.asarray(w, dtype=float)), dtype=float)
            if out.shape != np.shape(w):
                raise VisorInputError("spectrum callable must return an array shaped like omega")
            if not np.all(np.isfinite(out)) or np.any(out < 0):
                raise VisorInputError("spectrum callable returned negative or non-finite values")
            return out
        return f, getattr(spectrum, "__name__", "user")
    try:
        w_tab, s_tab = (np.asarray(a, dtype=float) for a in spectrum)
    except (TypeError, ValueError):
        raise VisorInputError("spectrum must be a name, a callable S(omega) or a table (omega, S)") from None
    if w_tab.ndim != 1 or w_tab.shape != s_tab.shape or w_tab.size < 3:
        raise VisorInputError("spectrum table must be two 1-D arrays (omega, S) of equal length >= 3")
    if np.any(np.diff(w_tab) <= 0) or np.any(s_tab < 0) or not np.all(np.isfinite(s_tab)):
        raise VisorInputError("spectrum table needs strictly increasing omega and finite S >= 0")
    return (lambda w: np.interp(w, w_tab, s_tab, left=0.0, right=0.0)), "table"


def spectral_moment(spectrum: Callable, n: int = 0, omega_lo: float = 1e-3, omega_hi: float = 20.0,
                    points: int = 200001) -> float:
    """n-th spectral moment ∫ ω^n S(ω) dω of a callable spectrum over [omega_lo, omega_hi]."""
    w = np.linspace(omega_lo, omega_hi, points)
    return float(integrate.trapezoid(w**n * spectrum(w), w))


def lower_cutoff(spectrum: Callable, omega_max: float = OMEGA_MAX, tail: float = 1e-3) -> float:
    """Lower cut-off ω_min (rad/s): the spectrum holds ``tail`` of its variance below it."""
    w = np.linspace(1e-3, max(20.0, 4 * omega_max), 400001)
    s = spectrum(w)
    cum = integrate.cumulative_trapezoid(s, w, initial=0.0)
    if cum[-1] <= 0:
        raise VisorInputError("spectrum has no energy")
    frac = cum / cum[-1]
    i = int(np.searchsorted(frac, tail))
    return float(w[max(i, 0)])


# --------------------------------------------------------------------------------------------
# Physical limits of a sea state and of its time step
# --------------------------------------------------------------------------------------------
#: Limiting steepness of a single deep-water wave, H/λ (Michell 1893, "The highest waves in
#: water", Phil. Mag. 36, 430-437: H/λ = 0.142). A sea whose significant wave at the peak
#: wavelength, Hs/λp with λp = g Tp²/(2π), is steeper than this cannot exist: it would break.
BREAKING_STEEPNESS = 0.142
#: Limiting significant steepness Ss = 2π Hs/(g Tp²) of real storm seas, DNV-RP-C205
#: "Environmental conditions and environmental loads" (2010), §3.5.5.4: 1/15 for Tp <= 8 s,
#: 1/25 for Tp >= 15 s, linear in Tp between. Beyond it a sea is steeper than measured storms.
STORM_STEEPNESS = ((8.0, 1.0 / 15.0), (15.0, 1.0 / 25.0))
#: Samples per shortest encounter period that a time step must give (peaks and up-crossings of
#: the record are resolved only then; the Nyquist limit is 2).
SAMPLES_PER_PERIOD = 10


class SteepSeaWarning(UserWarning):
    """A sea steeper than the storm seas of DNV-RP-C205 §3.5.5.4 (but below breaking)."""


def significant_steepness(hs, tp):
    """Significant steepness Ss = 2π Hs/(g Tp²) = Hs/λp (deep water), dimensionless."""
    return 2.0 * np.pi * np.asarray(hs, float) / (G * np.asarray(tp, float) ** 2)


def storm_steepness_limit(tp):
    """DNV-RP-C205 §3.5.5.4 limiting significant steepness at peak period ``tp`` (s)."""
    (t_a, s_a), (t_b, s_b) = STORM_STEEPNESS
    return np.interp(np.asarray(tp, float), [t_a, t_b], [s_a, s_b])


def check_sea_steepness(hs: float, tp: float, where: str = "sea") -> float:
    """Refuse a sea steeper than the breaking limit, warn beyond real storm seas.

    ``hs`` (m) and the peak (modal) period ``tp`` (s). Returns the significant steepness.
    Raises :class:`VisorInputError` if Hs/λp > :data:`BREAKING_STEEPNESS` (Michell 1893);
    warns (:class:`SteepSeaWarning`) above the DNV-RP-C205 §3.5.5.4 limit
    (:data:`STORM_STEEPNESS`).
    """
    ss = float(significant_steepness(hs, tp))
    lp = G * tp**2 / (2.0 * np.pi)
    if ss > BREAKING_STEEPNESS:
        raise VisorInputError(
            f"{where}: Hs {hs:g} m at T0 {tp:g} s is steeper than breaking (Hs/lambda_p = {ss:.3f} > "
            f"{BREAKING_STEEPNESS}, Michell 1893; lambda_p = {lp:.1f} m): at T0 {tp:g} s, Hs must be "
            f"<= {BREAKING_STEEPNESS * lp:.1f} m")
    lim = float(storm_steepness_limit(tp))
    if ss > lim:
        import warnings

        warnings.warn(
            f"{where}: Hs {hs:g} m at T0 {tp:g} s (steepness {ss:.3f}) is steeper than real storm seas "
            f"(limit {lim:.3f}, DNV-RP-C205 3.5.5.4)", SteepSeaWarning, stacklevel=2)
    return ss


def max_encounter_frequency(omega_max: float, speed_mps: float, heading_rad: float) -> float:
    """Largest |ω_e| (rad/s) of the wave frequencies 0 < ω <= ``omega_max`` (eq. 2)."""
    w = np.linspace(0.0, float(omega_max), 2001)
    return float(np.max(np.abs(encounter_frequency(w, speed_mps, heading_rad))))


def check_time_step(dt: float, omega_e_max: float, where: str = "dt") -> float:
    """Refuse a time step that does not resolve the highest encounter frequency.

    The step must give at least :data:`SAMPLES_PER_PERIOD` samples per shortest encounter period
    2π/``omega_e_max``; a coarser record aliases (a 100 s step counts 194 encounters a day in
    place of 22,000). Returns ``dt``.
    """
    dt = require_positive(where, dt)
    if omega_e_max > 0:
        dt_max = 2.0 * np.pi / (SAMPLES_PER_PERIOD * omega_e_max)
        if dt > dt_max:
            raise VisorInputError(
                f"{where} = {dt:g} s does not resolve the shortest encounter period "
                f"{2 * np.pi / omega_e_max:.2f} s (omega_e up to {omega_e_max:.2f} rad/s): "
                f"use {where} <= {dt_max:.3g} s ({SAMPLES_PER_PERIOD} samples per period)")
    return dt


# --------------------------------------------------------------------------------------------
# Components
# --------------------------------------------------------------------------------------------
def wavenumber(omega):
    """Deep-water wave number k = ω²/g, 1/m."""
    return np.asarray(omega, dtype=float) ** 2 / G


def encounter_frequency(omega, speed_mps: float, heading_rad: float):
    """Encounter frequency ω_e = ω − k V cos μ, rad/s (VALC106 eq. 2). μ = π is head seas.

    May be negative in following seas faster than the waves; the synthesis uses it as is (the
    sum is then still the correct η in the moving frame).
    """
    w = np.asarray(omega, dtype=float)
    return w - wavenumber(w) * speed_mps * np.cos(heading_rad)


@dataclass(frozen=True)
class WaveComponents:
    """Regular wave components of an irregular long-crested sea (VALC106 eq. 1-3).

    Attributes
    ----------
    omega : (N,) rad/s, drawn at random, one per band.
    amp : (N,) m, a_i = sqrt(2 S(ω_i) Δω).
    phase : (N,) rad, uniform in [0, 2π).
    domega : float, band width Δω, rad/s.
    bands : (N+1,) band edges, rad/s.
    hs : float, the nominal significant wave height the amplitudes are scaled to, m.
    m0_fraction : fraction of the spectrum's variance between the cut-offs.
    direction : (N,) rad or None: each component's direction of propagation relative to the
        mean direction μ (short-crested seas; None: long-crested, every component along μ).
    discretisation : "valc106" | "equal_energy" | "fine" (module docstring). ``domega`` is the
        array of band widths for "equal_energy".
    """

    omega: np.ndarray
    amp: np.ndarray
    phase: np.ndarray
    domega: float
    bands: np.ndarray
    hs: float
    spectrum_name: str = "jonswap"
    seed: int | None = None
    m0_fraction: float = 1.0
    meta: dict = field(default_factory=dict, compare=False)
    direction: np.ndarray | None = None
    discretisation: str = "valc106"

    @property
    def n(self) -> int:
        return int(self.omega.size)

    @property
    def k(self) -> np.ndarray:
        """Deep-water wave numbers, 1/m."""
        return wavenumber(self.omega)

    @property
    def complex_amplitude(self) -> np.ndarray:
        """A_i = a_i exp(i ε_i), m."""
        return self.amp * np.exp(1j * self.phase)

    @property
    def variance(self) -> float:
        """Σ a_i²/2, the variance of η of these components, m²."""
        return float(np.sum(self.amp**2) / 2.0)

    def scaled(self, hs: float) -> WaveComponents:
        """The same frequencies and phases with amplitudes scaled to a new Hs (exactly linear)."""
        hs = require_positive("hs", hs)
        return replace(self, amp=self.amp * (hs / self.hs), hs=hs)

    def headings(self, heading_rad: float):
        """Direction of propagation of each component (rad, relative to +x) about the mean
        direction ``heading_rad``: the scalar itself for a long-crested sea, else an (N,) array."""
        if self.direction is None:
            return heading_rad
        return heading_rad + self.direction

    def encounter(self, speed_mps: float, heading_rad: float) -> np.ndarray:
        """Encounter frequencies ω_e (eq. 2), rad/s, each at its component's direction."""
        return encounter_frequency(self.omega, speed_mps, self.headings(heading_rad))


def draw_components(spectrum="jonswap", hs: float = 4.0, t0: float | None = 8.0, n: int = 20,
                    seed: int | None = None, omega_max: float = OMEGA_MAX, omega_min: float | None = None,
                    rng: np.random.Generator | None = None, gamma: float = 3.3, tail: float = 1e-3,
                    t1: float | None = None, discretisation: str = "valc106", spreading: str = "none",
                    spreading_s: float = 10.0) -> WaveComponents:
    """Draw N random wave components exactly as VALC106 §3.1 (or another discretisation).

    Parameters
    ----------
    spectrum : "jonswap" | "issc" | callable S(ω) | (ω, S) table
        A callable or table is used as given (``hs``/``t0`` then only label the result).
    hs : significant wave height Hs, m (> 0).
    t0 : modal (peak) period, s; or give ``t1``, the mean period.
    n : number of components (default 20, as VALC106).
    seed, rng : ``numpy.random.default_rng(seed)`` is used unless ``rng`` is given.
    omega_max : upper cut-off, rad/s (VALC106: 1.72).
    omega_min : lower cut-off, rad/s; default: the spectrum holds ``tail`` of its variance below it.
    discretisation : "valc106" (default, §3.1) | "equal_energy" | "fine" (module docstring).
    spreading : "none" (long-crested, VALC106) | "cos2s": a direction per component drawn from
        D(Δθ) = C(s) cos^{2s}(Δθ/2) about the mean direction (module docstring), ``spreading_s`` = s.

    The uniform draws are made in a fixed order (first N frequency offsets, then N phases, then,
    with spreading, N direction offsets and one permutation of the direction strata),
    independent of Hs, so the same seed gives the same frequencies and phases for every Hs, and
    the default (``"valc106"``, no spreading) the same bytes as before these options existed.
    "fine" draws (and ignores) the frequency offsets too, so its phases are those of the other
    discretisations at the same seed.
    """
    hs = require_positive("hs", hs)
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise VisorInputError(f"components must be an integer >= 1, got {n!r}")
    omega_max = require_positive("omega_max", omega_max)
    if isinstance(spectrum, str) and spectrum.strip().lower() == "jonswap" and t0 is None and t1 is not None:
        t0 = modal_from_mean_period(t1, "jonswap", gamma)
        t1 = None
    if isinstance(spectrum, str):
        if t0 is None and t1 is not None:
            t0 = modal_from_mean_period(t1, "issc")
        if t0 is None:
            raise VisorInputError("t0 (modal period) is required")
        t0 = require_positive("t0", t0)
        check_sea_steepness(hs, t0)
    S, name = _spectrum_callable(spectrum, hs, t0, gamma)
    if omega_min is None:
        omega_min = lower_cutoff(S, omega_max, tail)
    omega_min = require_positive("omega_min", omega_min)
    if omega_min >= omega_max:
        raise VisorInputError(
            f"omega_min ({omega_min:.3f} rad/s) must be below omega_max ({omega_max:.3f} rad/s); "
            "the spectrum peak may lie above the upper cut-off")
    if discretisation not in DISCRETISATIONS:
        raise VisorInputError(f"discretisation must be one of {', '.join(DISCRETISATIONS)}, got {discretisation!r}")
    if spreading not in SPREADINGS:
        raise VisorInputError(f"spreading must be one of {', '.join(SPREADINGS)}, got {spreading!r}")
    if spreading != "none":
        spreading_s = require_positive("spreading_s", spreading_s)
    if rng is None:
        rng = np.random.default_rng(seed)
    bands = np.linspace(omega_min, omega_max, n + 1)
    dw = (omega_max - omega_min) / n
    u = rng.uniform(0.0, 1.0, size=n)
    phase = rng.uniform(0.0, 2.0 * np.pi, size=n)
    if discretisation == "valc106":
        omega = bands[:-1] + u * dw
        amp = np.sqrt(2.0 * S(omega) * dw)
    elif discretisation == "fine":
        omega = 0.5 * (bands[:-1] + bands[1:])
        amp = np.sqrt(2.0 * S(omega) * dw)
    else:   # equal_energy: the inverse of the cumulative variance between the cut-offs
        w_f = np.linspace(omega_min, omega_max, max(200001, 200 * n + 1))
        cum = integrate.cumulative_trapezoid(S(w_f), w_f, initial=0.0)
        if cum[-1] <= 0:
            raise VisorInputError("spectrum has no energy between the cut-offs")
        bands = np.interp(np.arange(n + 1) / n * cum[-1], cum, w_f)
        bands[0], bands[-1] = omega_min, omega_max
        omega = np.interp((np.arange(n) + u) / n * cum[-1], cum, w_f)
        amp = np.full(n, np.sqrt(2.0 * cum[-1] / n))
        dw = np.diff(bands)
    direction = None
    if spreading != "none":
        v = rng.uniform(0.0, 1.0, size=n)
        strata = rng.permutation(n)
        direction = spreading_quantile((strata + v) / n, spreading_s)
    m0 = spectral_moment(S, 0, 1e-3, max(20.0, 4 * omega_max))
    w_in = np.linspace(omega_min, omega_max, 20001)
    frac = float(integrate.trapezoid(S(w_in), w_in) / m0) if m0 > 0 else 0.0
    return WaveComponents(omega=omega, amp=amp, phase=phase, domega=dw, bands=bands, hs=hs,
                          spectrum_name=name, seed=seed, m0_fraction=frac,
                          meta={"t0": t0, "omega_min": omega_min, "omega_max": omega_max, "tail": tail,
                                "gamma": gamma if name == "jonswap" else None,
                                "spreading": spreading, "spreading_s": spreading_s if spreading != "none" else None},
                          direction=direction, discretisation=discretisation)


def draw_sea(sea, seed: int) -> WaveComponents:
    """The components of a scenario's ``[sea]`` (:class:`visor_mj.scenario.SeaConfig`) for one seed.

    The one place that maps the scenario keys (spectrum, hs, t0, components, omega_max, gamma,
    discretisation, spreading, spreading_s) to :func:`draw_components`, so that the simulation,
    the video and the campaign's diagnostics draw the same sea."""
    return draw_components(sea.spectrum.lower(), hs=sea.hs, t0=sea.t0, n=sea.components, seed=seed,
                           omega_max=sea.omega_max, gamma=sea.gamma,
                           discretisation=getattr(sea, "discretisation", "valc106"),
                           spreading=getattr(sea, "spreading", "none"),
                           spreading_s=getattr(sea, "spreading_s", 10.0))


# --------------------------------------------------------------------------------------------
# Directional spreading
# --------------------------------------------------------------------------------------------
def _spreading_norm(s: float) -> float:
    """C(s) = Γ(s + 1)/(2 √π Γ(s + ½)), so that ∫_{−π}^{π} C cos^{2s}(Δθ/2) dΔθ = 1."""
    from scipy.special import gammaln
    return float(np.exp(gammaln(s + 1.0) - gammaln(s + 0.5)) / (2.0 * np.sqrt(np.pi)))


def spreading_function(dtheta, s: float):
    """Directional spreading D(Δθ) = C(s) cos^{2s}(Δθ/2), 1/rad, on −π < Δθ <= π (integral 1)."""
    s = require_positive("spreading_s", s)
    d = np.asarray(dtheta, dtype=float)
    return _spreading_norm(s) * np.abs(np.cos(0.5 * d)) ** (2.0 * s)


@lru_cache(maxsize=16)
def _spreading_cdf(s: float):
    th = np.linspace(-np.pi, np.pi, 200001)
    cum = integrate.cumulative_trapezoid(spreading_function(th, s), th, initial=0.0)
    cum /= cum[-1]
    return th, cum


def spreading_quantile(q, s: float):
    """Δθ (rad) with ∫_{−π}^{Δθ} D = q: the inverse of the cumulative spreading function."""
    th, cum = _spreading_cdf(float(require_positive("spreading_s", s)))
    return np.interp(np.asarray(q, dtype=float), cum, th)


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


def iter_chunks(n_samples: int, chunk: int) -> Iterator[tuple[int, int]]:
    """(start, stop) index pairs covering range(n_samples) in chunks of at most ``chunk``."""
    for s in range(0, int(n_samples), int(chunk)):
        yield s, min(s + int(chunk), int(n_samples))


def synthesize(omega_e, coeffs: Mapping[str, np.ndarray], dt: float, n: int, t0: float = 0.0,
               chunk: int = 4096) -> Iterator[tuple[np.ndarray, dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]]]:
    """Evaluate linear channels Re[Σ c_i exp(−iω_e,i t)] and two derivatives on t = t0 + j·dt.

    Parameters
    ----------
    omega_e : (N,) encounter frequencies, rad/s.
    coeffs : channel name -> (N,) complex amplitudes at t = 0 (e.g. η at x: A exp(ik(x cos μ + y sin μ));
        heave: R3·A; pitch: R5·A).
    dt : time step, s. n : number of samples. chunk : samples per yielded chunk (bounds memory).

    Yields
    ------
    (t, {name: (value, d/dt, d²/dt²)}) per chunk.

    Cost: one (m × 2N)·(2N × 3M) real matrix product per chunk of m samples (see module docstring).
    """
    dt = require_positive("dt", dt)
    if int(n) < 0:
        raise VisorInputError(f"number of samples must be >= 0, got {n}")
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
        arg = np.outer(np.arange(m_sub) * dt, w)
        basis = np.concatenate([np.cos(arg), np.sin(arg)], axis=1)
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
    arg = np.outer(tau, w)
    basis = np.concatenate([np.cos(arg), np.sin(arg)], axis=1)  # (m, 2N): Re[(c - i s)(a + i b)] = c a + s b
    for s, e in iter_chunks(int(n), m_chunk):
        ts = t0 + s * dt
        Dj = np.exp(-1j * w * ts)[:, None] * D
        R = np.concatenate([Dj.real, Dj.imag], axis=0)  # (2N, 3M)
        out = basis[: e - s] @ R
        t = ts + tau[: e - s]
        yield t, {name: (out[:, i], out[:, M + i], out[:, 2 * M + i]) for i, name in enumerate(names)}


# --------------------------------------------------------------------------------------------
# Wave statistics
# --------------------------------------------------------------------------------------------
def zero_upcrossings(x) -> np.ndarray:
    """Indices i with x[i-1] < 0 <= x[i]: the first sample of each zero up-crossing."""
    x = np.asarray(x, dtype=float)
    return np.flatnonzero((x[:-1] < 0.0) & (x[1:] >= 0.0)) + 1


def crest_trough(eta) -> tuple[np.ndarray, np.ndarray]:
    """Crest heights max(η) and trough depths −min(η) (m) of each complete zero up-crossing wave."""
    eta = np.asarray(eta, dtype=float)
    up = zero_upcrossings(eta)
    if up.size < 2:
        return np.empty(0), np.empty(0)
    crests = np.maximum.reduceat(eta[up[0]:up[-1]], up[:-1] - up[0])
    troughs = -np.minimum.reduceat(eta[up[0]:up[-1]], up[:-1] - up[0])
    return crests, troughs


def rayleigh_exceedance(a, hs: float):
    """Rayleigh exceedance probability of a crest (or trough) amplitude a, narrow-band linear sea.

    P(A > a) = exp(−a²/(2 m0)) = exp(−8 a²/Hs²) with Hs = 4 sqrt(m0). (For wave heights
    H = 2a this is the familiar exp(−2 H²/Hs²).)
    """
    hs = require_positive("hs", hs)
    a = np.asarray(a, dtype=float)
    return np.exp(-8.0 * a**2 / hs**2)


def wave_record_summary(comps: WaveComponents, hours: float, speed_mps: float, heading_rad: float,
                        x: float = 0.0, y: float = 0.0, dt: float = 0.05, progress: bool = False) -> dict:
    """Statistics of η at (x, y) in the moving frame over ``hours`` of simulated time.

    Returns a dict with ``encounters_per_24h`` (zero up-crossings scaled to 24 h),
    ``hs_measured_m`` (4·std), ``mean_encounter_period_s``, the components' Σa²/2, the spectral
    (Rice) estimate of the mean encounter period and the largest crest and trough.
    """
    hours = require_positive("hours", hours)
    we = comps.encounter(speed_mps, heading_rad)
    dt = check_time_step(dt, max_encounter_frequency(comps.meta.get("omega_max", float(np.max(comps.omega))),
                                                     speed_mps, heading_rad))
    n = int(round(hours * 3600.0 / dt))
    if n < 3:
        raise VisorInputError("hours too short for the time step")
    coeff = {"eta": _point_phasor(comps, x, y, heading_rad)}
    s1 = s2 = 0.0
    count = 0
    last = None
    cmax, tmax = -np.inf, np.inf
    crests: list[np.ndarray] = []
    troughs: list[np.ndarray] = []
    tail = np.empty(0)
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=n, unit="sample", unit_scale=True, desc="sea", leave=False)
    for _t, ch in synthesize(we, coeff, dt, n, chunk=200000):
        e = ch["eta"][0]
        s1 += float(e.sum())
        s2 += float(np.dot(e, e))
        seg = np.concatenate([tail, e])
        if last is not None and last < 0 <= e[0]:
            count += 1
        count += int(np.count_nonzero((e[:-1] < 0) & (e[1:] >= 0)))
        last = e[-1]
        # keep the open wave at the end of the chunk for crest/trough statistics
        up = zero_upcrossings(seg)
        if up.size >= 2:
            c, tr = crest_trough(seg[up[0] - 1:up[-1] + 1])
            crests.append(c)
            troughs.append(tr)
            tail = seg[up[-1] - 1:]
        else:
            tail = seg
        cmax = max(cmax, float(e.max()))
        tmax = min(tmax, float(e.min()))
        if bar is not None:
            bar.update(e.size)
    if bar is not None:
        bar.close()
    mean = s1 / n
    std = float(np.sqrt(max(s2 / n - mean**2, 0.0)))
    duration = n * dt
    m0e = float(np.sum(comps.amp**2) / 2)
    m2e = float(np.sum(comps.amp**2 * we**2) / 2)
    return {
        "hours": hours,
        "dt_s": dt,
        "samples": n,
        "encounters": count,
        "encounters_per_24h": count * 86400.0 / duration,
        "hs_measured_m": 4.0 * std,
        "hs_components_m": 4.0 * np.sqrt(m0e),
        "hs_nominal_m": comps.hs,
        "variance_components_m2": m0e,
        "mean_encounter_period_s": duration / count if count else float("nan"),
        "mean_encounter_period_spectral_s": 2 * np.pi * np.sqrt(m0e / m2e) if m2e > 0 else float("nan"),
        "max_crest_m": cmax,
        "max_trough_m": -tmax,
        "crests_m": np.concatenate(crests) if crests else np.empty(0),
        "troughs_m": np.concatenate(troughs) if troughs else np.empty(0),
    }
