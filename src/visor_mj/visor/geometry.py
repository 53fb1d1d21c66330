"""The parametric shape of the bow visor (VALC106 §3.3.1, Fig. 3.4; §5), hull frame.

This module owns :class:`VisorGeometry` and the visor's place on the ship (:data:`FP_X`,
:data:`VISOR_CENTRE_X`) and water (:data:`RHO_SEA`).

The visor is the part of the bow forward of a vertical back bulkhead at ``x_bulkhead`` and above
a sharp lower end at ``z_low`` (the stem foot on the forepeak deck), up to ``z_top``
(VALC106 §3.3.1, Fig. 3.4: "the back bulkhead is vertical and the lower end is sharp"). At height
z its waterline runs from the bulkhead, where the half-breadth is ``b(z)``, to the stem at
``x_stem(z)``; the half-breadth along the waterline is

    y(x, z) = b(z) * (1 - s**q),   s = (x - x_bulkhead) / (x_stem(z) - x_bulkhead),

with V-type sections at the bulkhead, b(z) = b_top * ((z - z_low)/(z_top - z_low))**p
(p > 1 puts the wide flare high up). The stem is straight from (x_stem_foot, z_low) to
(x_stem_top, z_top). The waterplane area and the submerged volume then have closed forms
(:meth:`VisorGeometry.waterplane_area_exact`, :meth:`VisorGeometry.volume_exact`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..constants import LPP, RHO_BALTIC, X_VISOR
from ..errors import VisorInputError, require_finite, require_positive

__all__ = ["RHO_SEA", "FP_X", "VISOR_CENTRE_X", "VisorGeometry"]

#: Water density used for all visor tables, kg/m3: the Baltic value of VALC106 §2.3
#: (1.01 t/m3), the same as in models/estonia/estonia.toml and in the load model.
RHO_SEA = RHO_BALTIC
#: MV Estonia forward perpendicular, m from AP (x = Lpp, :data:`visor_mj.constants.LPP`).
FP_X = LPP
#: Visor reference point: 3.44 m forward of the FP (VALC106 §3.3), m from AP.
VISOR_CENTRE_X = X_VISOR


@dataclass(frozen=True)
class VisorGeometry:
    """Parametric visor shape (VALC106 §3.3.1, Fig. 3.4; §5). Lengths in m, hull frame.

    Each parameter serves one constraint (the defaults meet all of them; see the README section
    "The bow visor" and ``tests/test_visor.py``).

    Attributes
    ----------
    x_bulkhead : float
        Station of the vertical back bulkhead (m from AP). Together with the stem line it places
        the visor: the default puts the centroid of the whole visor volume at
        FP + 3.44 m = 140.84 m, the visor centre of VALC106 §3.3 (eq. 5, 8).
    z_low : float
        Height of the sharp lower end (stem foot) above baseline. VALC106 Table 3.1 still has
        elements at 7 m draught, so 6.0 <= z_low < 7.0.
    z_top : float
        Top of the visor, 15.4 m above baseline (VALC106 Table 3.1, last row; Fig. 3.3).
    x_stem_foot, x_stem_top : float
        Stem line at z_low and at z_top (a raked ferry stem; Loa 155.4 m). Their difference
        with ``x_bulkhead`` is the waterline length L(z).
    b_top : float
        Half-breadth at the back bulkhead at z_top. With ``p`` it is fitted to two submerged
        volumes inside the VALC106 §5 constraints (150 m3 ± 10 % at 12.5 m, 400 m3 ± 10 % at
        15 m). **This is the model's one geometric calibration** (issue 6, on the base case of
        VALC106 Table 5.1 only): the defaults give 160 m3 at 12.5 m and 420 m3 at 15 m
        (+6.7 % and +5 %, inside the bounds). The nominal 150/400 m3 visor is
        ``VisorGeometry(b_top=8.451, p=1.224)``. How the choice was made and what it moves is
        in the README ("Calibration").
    p : float
        Section exponent of b(z): p > 1 gives V-sections with the wide flare high up
        (VALC106 Fig. 3.3-3.4). Fitted with ``b_top`` to the two volumes.
    q : float
        Waterline fullness exponent (1: straight waterlines, larger: fuller bow).
    """

    x_bulkhead: float = 136.65
    z_low: float = 6.5
    z_top: float = 15.4
    x_stem_foot: float = 140.65
    x_stem_top: float = 151.15
    b_top: float = 8.715
    p: float = 1.180
    q: float = 1.5

    def __post_init__(self):
        for name in ("x_bulkhead", "z_low", "z_top", "x_stem_foot", "x_stem_top"):
            require_finite(name, getattr(self, name))
        for name in ("b_top", "p", "q"):
            require_positive(name, getattr(self, name))
        if not self.z_top > self.z_low:
            raise VisorInputError(f"z_top must be > z_low, got z_top={self.z_top}, z_low={self.z_low}")
        if not (self.x_stem_foot > self.x_bulkhead and self.x_stem_top > self.x_bulkhead):
            raise VisorInputError("x_stem_foot and x_stem_top must lie forward of x_bulkhead")

    # --- shape functions (used by the hull generator) ------------------------------------------
    def stem_x(self, z):
        """Stem position x (m from AP) at height z (m above baseline)."""
        z = np.asarray(z, dtype=float)
        t = (z - self.z_low) / (self.z_top - self.z_low)
        return self.x_stem_foot + (self.x_stem_top - self.x_stem_foot) * t

    def bulkhead_half_breadth(self, z):
        """Half-breadth at the back bulkhead b(z), m; zero below the lower end."""
        z = np.asarray(z, dtype=float)
        t = np.clip((z - self.z_low) / (self.z_top - self.z_low), 0.0, None)
        return self.b_top * t**self.p

    def half_breadth(self, x, z):
        """Half-breadth y(x, z) of the visor surface, m; zero outside the visor's extent."""
        x = np.asarray(x, dtype=float)
        z = np.asarray(z, dtype=float)
        xs = self.stem_x(z)
        s = (x - self.x_bulkhead) / (xs - self.x_bulkhead)
        inside = (s >= 0.0) & (s <= 1.0) & (z >= self.z_low)
        y = self.bulkhead_half_breadth(z) * (1.0 - np.clip(s, 0.0, 1.0) ** self.q)
        return np.where(inside, y, 0.0)

    # --- closed-form hydrostatics of the parametric shape --------------------------------------
    def _fill(self):
        # area of y = b (1 - s^q) over s in [0, 1] relative to b: q / (q + 1)
        return self.q / (self.q + 1.0)

    def waterplane_area_exact(self, d):
        """Waterplane area A_wv(d) = 2 b(d) L(d) q/(q+1), m2 (exact for the parametric shape).

        Zero below ``z_low``; zero above ``z_top`` (the visor is then fully submerged).
        """
        d = np.asarray(d, dtype=float)
        a = 2.0 * self.bulkhead_half_breadth(d) * (self.stem_x(d) - self.x_bulkhead) * self._fill()
        return np.where((d > self.z_low) & (d <= self.z_top), a, 0.0)

    def volume_exact(self, d):
        """Submerged volume ∇(d) = ∫ A_wv dz, m3, in closed form; clamped above ``z_top``."""
        d = np.asarray(d, dtype=float)
        h = self.z_top - self.z_low
        t = np.clip((d - self.z_low) / h, 0.0, 1.0)
        l0 = self.x_stem_foot - self.x_bulkhead
        dl = self.x_stem_top - self.x_stem_foot
        p = self.p
        return 2.0 * self._fill() * self.b_top * h * (l0 * t ** (p + 1) / (p + 1) + dl * t ** (p + 2) / (p + 2))

    def centre_x(self):
        """x of the centroid of the whole visor volume (m from AP); the VALC106 visor centre."""
        z = np.linspace(self.z_low, self.z_top, 4001)
        a = self.waterplane_area_exact(z)
        a[-1] = a[-2]
        sbar = (0.5 - 1.0 / (self.q + 2.0)) / self._fill()
        xc = self.x_bulkhead + sbar * (self.stem_x(z) - self.x_bulkhead)
        return float(np.trapezoid(a * xc, z) / np.trapezoid(a, z))
