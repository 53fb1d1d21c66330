"""Exceptions of visor-mj.

Every error caused by user input is a :class:`VisorInputError`. The CLI prints its
message on one line (``visor-mj: error: ...``) and exits with status 2, never with a
traceback. Library users catch it as a ``ValueError``.
"""
from __future__ import annotations

import math
from typing import Any


class VisorInputError(ValueError):
    """Bad user input: the message names the parameter and what is wrong with it."""


def require_positive(name: str, value: Any, *, allow_zero: bool = False) -> float:
    """Return ``value`` as float, or raise :class:`VisorInputError` naming ``name``."""
    v = require_finite(name, value)
    if v < 0 or (v == 0 and not allow_zero):
        bound = ">= 0" if allow_zero else "> 0"
        raise VisorInputError(f"{name} must be {bound}, got {value!r}")
    return v


def require_finite(name: str, value: Any) -> float:
    """Return ``value`` as a finite float, or raise :class:`VisorInputError`."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise VisorInputError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise VisorInputError(f"{name} must be finite, got {value!r}")
    return v


def require_heading(name: str, value: Any) -> float:
    """Return a wave heading in degrees, 0 <= value < 360, or raise :class:`VisorInputError`.

    A heading outside that range is refused rather than wrapped, so that what is echoed is what
    was asked for (180 head seas, 150 bow seas, 90 beam seas, 0 following seas).
    """
    v = require_finite(name, value)
    if not 0.0 <= v < 360.0:
        raise VisorInputError(f"{name} must be in [0, 360) deg (180 head seas, 150 bow seas), got {value!r}")
    return v
