"""The bow ramp behind the visor, as data (models/estonia/visor_attachments.toml, table [ramp]; issue 17).

The ramp is the inner door of the bow: hinged at its lower edge on the car deck, closed upright
just aft of the visor's back bulkhead, held shut by two locks near its top (port and starboard).
The opening visor can force it open through its ramp housing, modelled as a lug on the visor
behind the ramp's top. Every number of the table is ``{ value = ..., source = "..." }``; all of
them are estimates (the table says so). Hull frame: x forward from the AP, y to port, z above the
baseline, metres. Used by :mod:`visor_mj.sim.failure`; no MuJoCo here.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .constants import G
from .errors import VisorInputError, require_positive

__all__ = ["RampData", "load_ramp", "RAMP_KEYS"]

#: The keys of the [ramp] table (each a {value, source} pair).
RAMP_KEYS = ("front_x_m", "thickness_m", "hinge_z_m", "top_z_m", "half_width_m", "mass_t", "lock_z_m", "lock_y_m",
             "lock_capacity_t", "lock_stiffness_MN_per_m", "lug_z_m", "lug_height_m", "lug_depth_m",
             "lug_half_width_m")
#: Clearance between the ramp's back face and the lug, m (as between the visor and the hull's parts).
LUG_GAP_M = 0.02


@dataclass(frozen=True)
class RampData:
    """The ramp and the visor's ramp-housing lug (hull frame, SI; the table's units converted)."""

    front_x_m: float
    thickness_m: float
    hinge_z_m: float
    top_z_m: float
    half_width_m: float
    mass_kg: float
    lock_z_m: float
    lock_y_m: float
    lock_capacity_N: float
    lock_stiffness_N_per_m: float
    lug_z_m: float
    lug_height_m: float
    lug_depth_m: float
    lug_half_width_m: float
    sources: dict = field(default_factory=dict, compare=False)

    def __post_init__(self):
        for k in ("thickness_m", "half_width_m", "mass_kg", "lock_capacity_N", "lock_stiffness_N_per_m",
                  "lug_height_m", "lug_depth_m", "lug_half_width_m"):
            require_positive(f"ramp.{k}", getattr(self, k))
        if not self.hinge_z_m < self.lock_z_m < self.top_z_m:
            raise VisorInputError(f"ramp: the locks (z = {self.lock_z_m} m) must lie between the hinge "
                                  f"({self.hinge_z_m} m) and the top ({self.top_z_m} m)")
        if not 0 < self.lock_y_m <= self.half_width_m:
            raise VisorInputError(f"ramp.lock_y_m must lie in (0, half_width_m], got {self.lock_y_m}")
        if not self.hinge_z_m < self.lug_z_m < self.top_z_m:
            raise VisorInputError(f"ramp.lug_z_m must lie between the hinge and the top, got {self.lug_z_m}")

    @property
    def height_m(self) -> float:
        return self.top_z_m - self.hinge_z_m

    @property
    def hinge(self) -> np.ndarray:
        """The hinge axis (at the ramp's mid-thickness, lower edge), hull frame."""
        return np.array([self.front_x_m - 0.5 * self.thickness_m, 0.0, self.hinge_z_m])

    @property
    def locks(self) -> dict:
        """The two lock points on the ramp's back face, hull frame."""
        x = self.front_x_m - self.thickness_m
        return {"ramp_port": np.array([x, self.lock_y_m, self.lock_z_m]),
                "ramp_starboard": np.array([x, -self.lock_y_m, self.lock_z_m])}

    @property
    def lug_centre(self) -> np.ndarray:
        """Centre of the lug box (on the visor, behind the ramp's top), hull frame."""
        x = self.front_x_m - self.thickness_m - LUG_GAP_M - 0.5 * self.lug_depth_m
        return np.array([x, 0.0, self.lug_z_m])

    @property
    def lug_half_size(self) -> np.ndarray:
        return np.array([0.5 * self.lug_depth_m, self.lug_half_width_m, 0.5 * self.lug_height_m])

    @property
    def inertia_about_hinge(self) -> float:
        """I_yy about the hinge axis of a uniform plate, kg m²."""
        h, t = self.height_m, self.thickness_m
        return self.mass_kg * (h * h + t * t / 4.0) / 3.0


def load_ramp(path=None) -> RampData:
    """The [ramp] table of the attachment data file (default ``models/estonia/visor_attachments.toml``).

    One-line :class:`VisorInputError` for a missing table or key, or a number without a source."""
    from .fileio import read_toml
    from .visor import ATTACHMENTS_TOML

    p = Path(path) if path is not None else ATTACHMENTS_TOML
    raw = read_toml(p, "ramp")
    tab = raw.get("ramp")
    if not isinstance(tab, dict):
        raise VisorInputError(f"attachments {p.name}: missing table [ramp] (the bow ramp of the failure model)")
    vals, sources = {}, {}
    for k in RAMP_KEYS:
        v = tab.get(k)
        if not isinstance(v, dict) or "value" not in v or not str(v.get("source", "")).strip():
            raise VisorInputError(f"attachments {p.name}: ramp.{k} needs {{ value = ..., source = \"...\" }}")
        try:
            vals[k] = float(v["value"])
        except (TypeError, ValueError):
            raise VisorInputError(f"attachments {p.name}: ramp.{k} must be a number") from None
        sources[f"ramp.{k}"] = str(v["source"])
    return RampData(front_x_m=vals["front_x_m"], thickness_m=vals["thickness_m"], hinge_z_m=vals["hinge_z_m"],
                    top_z_m=vals["top_z_m"], half_width_m=vals["half_width_m"], mass_kg=vals["mass_t"] * 1000.0,
                    lock_z_m=vals["lock_z_m"], lock_y_m=vals["lock_y_m"],
                    lock_capacity_N=vals["lock_capacity_t"] * 1000.0 * G,
                    lock_stiffness_N_per_m=vals["lock_stiffness_MN_per_m"] * 1e6, lug_z_m=vals["lug_z_m"],
                    lug_height_m=vals["lug_height_m"], lug_depth_m=vals["lug_depth_m"],
                    lug_half_width_m=vals["lug_half_width_m"], sources=sources)
