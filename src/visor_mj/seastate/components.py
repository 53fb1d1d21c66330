"""The regular wave components of an irregular sea: discretisation, random draw, spreading.

This module owns :class:`WaveComponents`, the draws of :func:`draw_components` (discretisations ``valc106``,
``equal_energy``, ``fine``; eq. 3) and the cos-2s directional spreading (see :mod:`visor_mj.seastate`).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import lru_cache

import numpy as np
from scipy import integrate

from ..errors import VisorInputError, require_positive
from .checks import check_sea_steepness
from .dispersion import encounter_frequency, wavenumber
from .spectra import OMEGA_MAX, _spectrum_callable, lower_cutoff, modal_from_mean_period, spectral_moment

__all__ = [
    "DISCRETISATIONS", "SPREADINGS", "WaveComponents", "draw_components", "draw_sea", "spreading_function",
    "spreading_quantile"
]


#: ``sea.discretisation``: the VALC106 §3.1 random frequency per equal band, equal-energy bands,
#: a fine deterministic grid with random phases (see the module docstring).
DISCRETISATIONS = ("valc106", "equal_energy", "fine")
#: ``sea.spreading``: long-crested, or cos^2s((θ − μ)/2) about the mean direction μ.
SPREADINGS = ("none", "cos2s")


# --------------------------------------------------------------------------------------------
# Components
# --------------------------------------------------------------------------------------------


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
    named = (name, hs, t0, gamma) if isinstance(spectrum, str) else None
    if omega_min is None:
        omega_min = _named_lower_cutoff(*named, omega_max, tail) if named else lower_cutoff(S, omega_max, tail)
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
    frac = _named_m0_fraction(*named, omega_min, omega_max) if named else _m0_fraction(S, omega_min, omega_max)
    return WaveComponents(omega=omega, amp=amp, phase=phase, domega=dw, bands=bands, hs=hs,
                          spectrum_name=name, seed=seed, m0_fraction=frac,
                          meta={"t0": t0, "omega_min": omega_min, "omega_max": omega_max, "tail": tail,
                                "gamma": gamma if name == "jonswap" else None,
                                "spreading": spreading, "spreading_s": spreading_s if spreading != "none" else None},
                          direction=direction, discretisation=discretisation)


def _m0_fraction(S, omega_min: float, omega_max: float) -> float:
    """The share of the variance of the spectrum ``S`` between the cut-offs."""
    m0 = spectral_moment(S, 0, 1e-3, max(20.0, 4 * omega_max))
    w_in = np.linspace(omega_min, omega_max, 20001)
    return float(integrate.trapezoid(S(w_in), w_in) / m0) if m0 > 0 else 0.0


# The seed-independent integrals of a named spectrum, once per process for each sea (they take
# about 0.05 s, as long as a tenth of a 6 h run): the same numbers as computed afresh.
@lru_cache(maxsize=64)
def _named_lower_cutoff(name: str, hs, t0, gamma, omega_max: float, tail: float) -> float:
    return lower_cutoff(_spectrum_callable(name, hs, t0, gamma)[0], omega_max, tail)


@lru_cache(maxsize=64)
def _named_m0_fraction(name: str, hs, t0, gamma, omega_min: float, omega_max: float) -> float:
    return _m0_fraction(_spectrum_callable(name, hs, t0, gamma)[0], omega_min, omega_max)


def draw_sea(sea, seed: int) -> WaveComponents:
    """The components of a scenario's ``[sea]`` (:class:`visor_mj.scenario.SeaConfig`) for one seed.

    The one place that maps the scenario keys (spectrum, hs, t0, components, omega_max, gamma,
    discretisation, spreading, spreading_s) to :func:`draw_components`, so that the simulation,
    the video and the campaign's diagnostics draw the same sea."""
    return draw_components(sea.spectrum.lower(), hs=sea.hs, t0=sea.t0, n=sea.components, seed=seed,
                           omega_max=sea.omega_max, gamma=sea.gamma, discretisation=sea.discretisation,
                           spreading=sea.spreading, spreading_s=sea.spreading_s)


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
