"""The records a simulation passes around: prescribed kinematics, reactions, the result of one run.

This module owns the plain data classes of :mod:`visor_mj.sim`: :class:`Kinematics` (the
prescribed wave, heave and pitch triples on a time grid), :class:`Reactions` (hinge, locks and
seat on the visor) and :class:`RunResult` (what :meth:`visor_mj.sim.simulate.Simulator.run`
returns). It imports nothing of the package, so every other module of :mod:`visor_mj.sim` may use it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Kinematics", "Reactions", "RunResult"]


@dataclass
class Kinematics:
    """Prescribed motion on a time grid: (value, d/dt, d²/dt²) triples (SI)."""

    t: np.ndarray
    eta: tuple
    heave: tuple
    pitch: tuple
    #: (u_x, w): the incident wave's orbital velocity at the visor, m/s (bow load model only)
    flow: tuple | None = None
    #: the incident wave at the visor where ``eta`` is the surface disturbed by the hull
    #: (``[ship] swell_up``); None: ``eta`` is the incident wave
    eta_incident: tuple | None = None

    @property
    def incident(self) -> tuple:
        """The incident wave triple at the visor: it defines the wave encounters and ``eta_m``."""
        return self.eta if self.eta_incident is None else self.eta_incident

    def sample(self, j: int) -> Kinematics:
        """The kinematics at sample ``j`` alone (arrays of length 1)."""
        sl = slice(j, j + 1)

        def cut(x):
            return None if x is None else tuple(a[sl] for a in x)

        return Kinematics(self.t[sl], cut(self.eta), cut(self.heave), cut(self.pitch), cut(self.flow),
                          cut(self.eta_incident))


@dataclass
class Reactions:
    """Reactions on the visor (N, world x and z): through the hinge, the locks (total) and the seat.

    ``seat`` is the seat's normal force (≥ 0, along the Atlantic lock's line, carrying closing
    moments); ``seat_x, seat_z`` its components as a load on the hull."""

    hinge_x: np.ndarray
    hinge_z: np.ndarray
    seat: np.ndarray
    locks_x: np.ndarray
    locks_z: np.ndarray
    seat_x: np.ndarray
    seat_z: np.ndarray


@dataclass
class RunResult:
    """One run: per-encounter peaks, windows, events, metadata (and the full series on request)."""

    peaks: dict
    minima: dict
    peak_times_s: np.ndarray
    windows: object
    events: list
    metadata: dict
    series: object = None
    #: every channel at the time of the F_Z maximum of each encounter (load components of the peaks)
    at_fz_peak: dict = None
    #: lock_model "compliant": the failure model's windows at 1 ms (:mod:`visor_mj.sim.failure`)
    failure: object = None

    def to_netcdf(self, path):
        """Write the windows (their attributes hold the run and the seed) to the NetCDF file
        ``path``, atomically (:func:`visor_mj.fileio.write_netcdf`)."""
        from ..fileio import write_netcdf

        write_netcdf(self.windows, path)

