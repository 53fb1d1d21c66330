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

Modules: :mod:`~visor_mj.stats.encounters` (encounters, per-encounter peaks, crests and
troughs), :mod:`~visor_mj.stats.extremes` (exceedance, tail fits, levels, bands, the model-test
comparison), :mod:`~visor_mj.stats.levels` (level distributions of all samples). This package
re-exports their public names.
"""
from __future__ import annotations

from .encounters import (
    EncounterAccumulator,
    crest_trough,
    encounter_argmax,
    encounter_maxima,
    encounter_minima,
    encounter_starts,
    rayleigh_exceedance,
    rise_time,
)
from .extremes import (
    MIN_TAIL_POINTS,
    P_TAIL_DEFAULT,
    FewPointsWarning,
    TailFit,
    WeibullTailFit,
    empirical_level,
    encounters_per_24h,
    exceedance,
    level_at,
    level_band,
    level_bands,
    run_levels,
    sspa_level,
    tail_fit_loglinear,
    weibull_fit,
)
from .levels import LevelHistogram, level_distribution

__all__ = [
    "rise_time",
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
    "level_bands",
    "run_levels",
    "LevelHistogram",
    "level_distribution",
    "crest_trough",
    "rayleigh_exceedance",
    "encounters_per_24h",
    "sspa_level",
    "P_TAIL_DEFAULT",
    "MIN_TAIL_POINTS",
    "FewPointsWarning",
]
