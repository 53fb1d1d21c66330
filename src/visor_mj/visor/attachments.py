"""Mass, inertia, hinges and locks of the visor (VALC106 §3.3, §5.3), and their data file.

This module owns :class:`VisorAttachments` (the parametric or sourced hinge and lock points, the
shell mass and inertia, the lock capacities), :func:`load_attachments` with its file
:data:`ATTACHMENTS_TOML`, and :func:`stem_normal_force_arm` (the VALC106 §5.3 moment arm).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..constants import G
from ..errors import VisorInputError, require_finite, require_positive
from ..paths import ESTONIA_DIR
from .geometry import VisorGeometry
from .mesh import shell_inertia, visor_mesh

__all__ = ["VisorAttachments", "ATTACHMENTS_TOML", "load_attachments", "stem_normal_force_arm"]


def _default_geom():
    return VisorGeometry()


@dataclass
class VisorAttachments:
    """Mass, inertia and attachment points of the visor, hull frame (m, kg). All ESTIMATES.

    - ``mass_kg`` = 60 000 kg (VALC106 §3.3).
    - ``com``, ``inertia``: a uniform steel shell over the outer plating and the top of the
      visor mesh (the back is open towards the ramp, so the bulkhead faces are left out),
      scaled to ``mass_kg``; inertia about the com, kg m².
    - ``hinges``: port and starboard on the upper deck (``hinge_z`` = 14.3 m, the foredeck at the
      stem head) at the top aft of the visor, ``hinge_dx`` from the back bulkhead (negative: aft;
      default −2.0 m: the visor's top structure reaches aft over the foredeck to the hinge lugs
      and lifting arms), at ±``hinge_y``; ``hinge_axis`` along +y. The hinge position decides the
      sign of the opening moment: a raked stem turns the wave pressure aft as well as up
      (VALC106 §5.3, F_x ≈ F_z), and the aft component, acting below the hinges, closes the visor.
      With the hinges at the visor's top forward of the bulkhead the closing part wins for every
      encounter; with them on the deck aft of the bulkhead the vertical load opens the visor, as it
      did on 28 September 1994.
    - ``locks``: "atlantic" at the stem foot on the forepeak deck (z_low, 0.5 m aft of the
      stem foot, on the centreline); "side_port"/"side_starboard" on the back bulkhead, low down
      (``side_lock_z``), either side of the ramp opening, at 0.8 of the bulkhead half-breadth.
    - ``lock_capacity_N``: 80 t·g each, the 1980 design load per locking device (JAIC final
      report, ch. 15).
    """

    geom: VisorGeometry = field(default_factory=_default_geom)
    mass_kg: float = 60000.0
    hinge_dx: float = -2.0
    hinge_y: float = 5.0
    hinge_z: float = 14.3
    side_lock_z: float | None = None
    lock_capacity_t: float = 80.0
    #: explicit hull-frame points that replace the parametric ones (from :func:`load_attachments`):
    #: ``{"hinge": (x, y, z) of the port hinge (starboard at -y), "<lock>": (x, y, z), ...}``
    points: dict | None = None
    #: capacity of each lock, t (overrides ``lock_capacity_t`` per lock)
    capacities_t: dict | None = None
    #: where each number comes from ({"hinges.x_m": "estimate: ...", ...}), from the data file
    sources: dict | None = None
    com: np.ndarray = field(init=False)
    inertia: np.ndarray = field(init=False)
    hinges: dict = field(init=False)
    hinge_axis: np.ndarray = field(init=False)
    locks: dict = field(init=False)
    lock_capacity_N: dict = field(init=False)

    def __post_init__(self):
        g = self.geom
        require_positive("mass_kg", self.mass_kg)
        require_positive("lock_capacity_t", self.lock_capacity_t)
        mesh = visor_mesh(g)
        back = np.abs(mesh.triangles_center[:, 0] - g.x_bulkhead) < 1e-9
        nx = np.abs(mesh.face_normals[:, 0])
        mask = ~(back & (nx > 0.999))
        self.com, self.inertia = shell_inertia(mesh, self.mass_kg, mask)
        hy = float(self.hinge_y)
        xh = g.x_bulkhead + float(self.hinge_dx)
        zh = require_finite("hinge_z", self.hinge_z)
        if not g.z_low < zh <= g.z_top:
            raise VisorInputError(f"hinge_z must lie between z_low and z_top ({g.z_low}..{g.z_top} m), got {zh}")
        if xh > float(g.stem_x(zh)):
            raise VisorInputError(f"hinge_dx puts the hinges forward of the stem (x = {xh:.2f} m)")
        # the hinge lugs sit within the breadth of the visor's top at the bulkhead
        bmax = float(g.bulkhead_half_breadth(g.z_top))
        if not 0 < hy < bmax:
            raise VisorInputError(f"hinge_y must lie inside the visor deck (0 < hinge_y < {bmax:.2f}), got {hy}")
        self.hinges = {"port": np.array([xh, hy, zh]), "starboard": np.array([xh, -hy, zh])}
        self.hinge_axis = np.array([0.0, 1.0, 0.0])
        zs = g.z_low + 0.3 * (g.z_top - g.z_low) if self.side_lock_z is None else float(self.side_lock_z)
        if not g.z_low < zs < g.z_top:
            raise VisorInputError(f"side_lock_z must lie between z_low and z_top, got {zs}")
        ys = 0.8 * float(g.bulkhead_half_breadth(zs))
        self.locks = {
            "atlantic": np.array([g.x_stem_foot - 0.5, 0.0, g.z_low]),
            "side_port": np.array([g.x_bulkhead, ys, zs]),
            "side_starboard": np.array([g.x_bulkhead, -ys, zs]),
        }
        if self.points is not None:
            self._place(g)
        cap = self.lock_capacity_t * 1000.0 * G
        self.lock_capacity_N = {k: cap for k in self.locks}
        for k, t in (self.capacities_t or {}).items():
            self.lock_capacity_N[k] = require_positive(f"locks.{k}.capacity_t", t) * 1000.0 * G

    def _place(self, g):
        """Use the explicit points of a data file (checked to lie on the visor)."""
        pts = {k: np.asarray(v, dtype=float) for k, v in self.points.items()}
        missing = {"hinge", *self.locks} - set(pts)
        if missing:
            raise VisorInputError(f"attachments: missing point(s) {', '.join(sorted(missing))}")
        xh, yh, zh = pts["hinge"]
        if not (g.z_low < zh <= g.z_top and g.x_bulkhead - 5.0 <= xh < float(g.stem_x(zh)) and yh > 0):
            raise VisorInputError(f"attachments: the hinge ({xh:g}, {yh:g}, {zh:g}) m is not on the visor's top "
                                  f"(z in {g.z_low}..{g.z_top} m, aft of the stem, y > 0)")
        self.hinges = {"port": np.array([xh, yh, zh]), "starboard": np.array([xh, -yh, zh])}
        for name in self.locks:
            x, y, z = pts[name]
            if not (g.z_low <= z < g.z_top and g.x_bulkhead <= x <= float(g.stem_x(z))):
                raise VisorInputError(f"attachments: lock {name} at ({x:g}, {y:g}, {z:g}) m is not on the visor")
            self.locks[name] = np.array([x, y, z])


#: The sourced attachment data (hinges, locks, mass) of the "bow" load model.
ATTACHMENTS_TOML = ESTONIA_DIR / "visor_attachments.toml"


def _valued(table, key, where):
    v = table.get(key)
    if not isinstance(v, dict) or "value" not in v or "source" not in v:
        raise VisorInputError(f"attachments {where}.{key}: needs {{ value = ..., source = \"...\" }}")
    return require_finite(f"{where}.{key}", v["value"]), str(v["source"])


def load_attachments(path=None, geom: VisorGeometry | None = None) -> VisorAttachments:
    """Read the hinge, lock and mass data file (default ``models/estonia/visor_attachments.toml``).

    Each number is ``{ value = ..., source = "..." }`` (sources starting with "estimate" are
    estimates). Returns a :class:`VisorAttachments` with those points; ``.sources`` maps
    ``"hinges.x_m"``-style keys to the sources. One-line :class:`VisorInputError` for a bad file.
    """
    from ..fileio import read_toml

    p = Path(path) if path is not None else ATTACHMENTS_TOML
    raw = read_toml(p, "attachments")
    sources, points, caps = {}, {}, {}
    for sec in ("visor", "hinges", "locks"):
        if not isinstance(raw.get(sec), dict):
            raise VisorInputError(f"attachments {p.name}: missing table [{sec}]")
    mass_t, sources["visor.mass_t"] = _valued(raw["visor"], "mass_t", "visor")
    xyz = []
    for c in ("x_m", "y_m", "z_m"):
        v, sources[f"hinges.{c}"] = _valued(raw["hinges"], c, "hinges")
        xyz.append(v)
    points["hinge"] = tuple(xyz)
    for name, tab in raw["locks"].items():
        xyz = []
        for c in ("x_m", "y_m", "z_m"):
            v, sources[f"locks.{name}.{c}"] = _valued(tab, c, f"locks.{name}")
            xyz.append(v)
        points[name] = tuple(xyz)
        caps[name], sources[f"locks.{name}.capacity_t"] = _valued(tab, "capacity_t", f"locks.{name}")
    for sec, tab in raw.items():
        if sec not in ("visor", "hinges", "locks") and isinstance(tab, dict):
            for k in tab:
                sources[f"{sec}.{k}"] = _valued(tab, k, sec)[1]
    kw = {} if geom is None else {"geom": geom}
    att = VisorAttachments(mass_kg=mass_t * 1000.0, points=points, capacities_t=caps, sources=sources, **kw)
    return att


def stem_normal_force_arm(att: VisorAttachments, z: float = 11.5) -> float:
    """Arm (m) about the hinge axis of a force through the stem at height ``z``, normal to it.

    The VALC106 §5.3 estimate of the total visor load: it acts about 11.5 m above the baseline,
    nearly perpendicular to the stem (inward: aft and up), with a moment arm of about 3 m. The
    result is the signed perpendicular distance from the hinge axis to that line of action:
    positive when such a force opens the visor (bow up about the hinges).
    """
    g = att.geom
    th = math.atan2(g.x_stem_top - g.x_stem_foot, g.z_top - g.z_low)      # stem rake from vertical
    fx, fz = -math.cos(th), math.sin(th)                                   # inward normal, unit
    h = att.hinges["port"]
    rx, rz = float(g.stem_x(z)) - h[0], z - h[2]
    return rx * fz - rz * fx
