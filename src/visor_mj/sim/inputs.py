"""The inputs of a simulator, resolved from a scenario: tables, steady force, attachments, locks.

This module owns :func:`resolve_inputs`, the one place where a :class:`visor_mj.scenario.Scenario`
is turned into the ready objects :class:`visor_mj.sim.simulate.Simulator` takes
(:class:`SimulatorInputs`): the visor tables (``visor.tables`` or the shipped ones) and their
resampled :class:`visor_mj.loads.FastTables`, the steady-force model (``steady_force_table`` or the
calibrated stagnation model, times ``steady_force_scale``), the attachment set (``[visor]
attachments``), the lock stiffnesses and capacities (SI) and the hinge capacity, and, for
``horizontal_model = "pressure"``, the pressure table of the visor mesh and (``load_model =
"bow"``) the wetted-bow coefficients and the relative-flow table. The strip-theory RAOs of the
shipped hull stay lazy: :meth:`Simulator._transfer` asks :func:`shipped_hull_raos` for them, one
call a set of frequencies kept per process, on the hull of :func:`shipped_hull_sections`. No mujoco.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass, replace

import numpy as np

from .. import loads as L

__all__ = ["SimulatorInputs", "resolve_inputs", "scenario_attachments", "shipped_hull_sections", "shipped_hull_raos"]


@dataclass
class SimulatorInputs:
    """The ready objects of one simulator (SI units)."""

    tables: object
    fast_tables: L.FastTables
    steady: object
    attachments: object
    #: dict lock -> N/m, or None (the model's default stiffness)
    lock_stiffness: dict | None
    #: dict lock -> N (``np.inf`` each without ``lock_failure``)
    lock_capacity: dict
    #: N, or None (no hinge failure)
    hinge_capacity: float | None
    #: callable ``omega -> (R3, R5)`` (or ``(omega, heading_rad)``), or None: strip theory
    transfer: object = None
    #: :class:`visor_mj.loads.PressureTable` (``horizontal_model = "pressure"``)
    pressure: object = None
    #: the wetted-bow coefficients (``load_model = "bow"``)
    bow: object = None
    #: the relative-flow table (``load_model = "bow"``)
    flow: object = None


def scenario_attachments(v):
    """The attachment set of a scenario's ``[visor] attachments`` (see :data:`ATTACHMENT_CHOICES`)."""
    from ..visor import VisorAttachments, load_attachments
    choice = v.attachments
    if choice == "auto":
        choice = "shipped" if v.load_model == "bow" else "valc106"
    if choice == "valc106":
        return VisorAttachments()
    return load_attachments(None if choice == "shipped" else choice)


def _steady(v, tables, steady):
    """The steady-force model: ``steady``, or the scenario's table, or the calibrated model; scaled."""
    if steady is None:
        if v.steady_force_table:
            steady = L.load_steady_force(v.steady_force_table)
        else:
            steady = L.SteadyForceModel.calibrated(tables)
    scale = float(v.steady_force_scale)
    if scale != 1.0:
        steady = replace(steady, scale=steady.scale * scale)
    return steady


@functools.lru_cache(maxsize=4)
def _shipped_visor_pressure(z_low: float, z_top: float):
    """(the shipped visor mesh, its pressure table from z_low to z_top): made once per process
    (0.1 s) and shared, read only, by its Simulators (a campaign's cases differ in their sea and
    speed, not in the visor)."""
    from ..visor import visor_mesh
    mesh = visor_mesh()
    return mesh, L.PressureTable.from_mesh(mesh, z_low, z_top)


def _pressure_and_bow(v, tables, attachments):
    """(pressure table, bow coefficients, relative-flow table) of the horizontal and bow models."""
    if v.horizontal_model != "pressure":
        return None, None, None
    if v.mesh:
        from ..visor import validate_user_mesh
        mesh = validate_user_mesh(v.mesh)
        pressure = L.PressureTable.from_mesh(mesh, tables.z_low, tables.z_top)
    else:
        mesh, pressure = _shipped_visor_pressure(float(tables.z_low), float(tables.z_top))
    bow = flow = None
    if v.load_model == "bow":
        from ..bowload import RelativeFlowTable, load_bow_coefficients
        h = attachments.hinges["port"]
        bow = load_bow_coefficients().moved_to((h[0], h[2]))
        flow = RelativeFlowTable.from_mesh(mesh, tables.z_low, tables.z_top, ref=pressure.ref).calibrated()
    return pressure, bow, flow


def resolve_inputs(scenario, *, tables=None, transfer=None, attachments=None, steady=None) -> SimulatorInputs:
    """The :class:`SimulatorInputs` of ``scenario``; the keywords override the scenario's choice.

    tables : visor tables (default: ``scenario.visor.tables`` or the shipped ones; a
        :class:`visor_mj.loads.FastTables` is used as it is).
    transfer : callable ``omega -> (R3, R5)`` complex heave (m/m) and pitch (rad/m) RAOs (default:
        strip theory on models/estonia/estonia.toml, :func:`visor_mj.strip.raos`).
    attachments : :class:`visor_mj.visor.VisorAttachments` (default: ``[visor] attachments``).
    steady : steady-force model (default: the calibrated stagnation model, or the scenario's
        ``steady_force_table``), scaled by ``visor.steady_force_scale``.
    """
    v = scenario.visor
    if tables is None:
        from ..visor import load_tables
        tables = load_tables(v.tables)
    fast = tables if isinstance(tables, L.FastTables) else L.FastTables(tables)
    steady = _steady(v, tables, steady)
    stiff = None
    if v.lock_stiffness_MN_per_m:
        stiff = {k: x * 1e6 for k, x in v.lock_stiffness_MN_per_m.items()}
    caps = {k: (x * 1e3 if v.lock_failure else np.inf) for k, x in v.lock_capacity_kN.items()}
    if attachments is None:
        attachments = scenario_attachments(v)
    hinge = None if v.hinge_capacity_kN is None else v.hinge_capacity_kN * 1e3
    pressure, bow, flow = _pressure_and_bow(v, tables, attachments)
    return SimulatorInputs(tables=tables, fast_tables=fast, steady=steady, attachments=attachments,
                           lock_stiffness=stiff, lock_capacity=caps, hinge_capacity=hinge, transfer=transfer,
                           pressure=pressure, bow=bow, flow=flow)


@functools.lru_cache(maxsize=4)
def shipped_hull_sections(sections: str):
    """The shipped hull and its section maps of kind ``sections`` (close-fit takes about 1 s):
    made once per process and shared, read only, by its Simulators."""
    from ..hull import hydrostatics, load_offsets
    from ..paths import ESTONIA_DIR
    from ..strip import section_data

    hull = load_offsets(ESTONIA_DIR / "estonia.toml")
    return hull, section_data(hull, warn=False, lcg=hydrostatics(hull).lcg_m, sections=sections)


@functools.lru_cache(maxsize=1024)
def shipped_hull_raos(sections: str, formulation: str, unified: bool, speed_mps: float, heading_rad: float,
                      omega: bytes):
    """Heave (m/m) and pitch (rad/m) RAOs of the shipped hull at the frequencies ``omega`` (float64
    bytes): one :func:`visor_mj.strip.raos` call, kept per process (read-only arrays). Simulators
    of the same ship, speed and heading share the RAOs of the same frequencies: a campaign's cases
    that differ only in Hs or bow wave (their seeds are the same), a sweep's cells over Hs. It is
    the same call, so the same bits as one made anew."""
    from ..strip import raos

    hull, sec = shipped_hull_sections(sections)
    r = raos(hull, np.frombuffer(omega, dtype=float), speed_mps, heading_rad, warn=False, sections=sec,
             formulation=formulation, unified=unified)
    out = np.array(r.heave, dtype=complex), np.array(r.pitch, dtype=complex)
    for a in out:
        a.flags.writeable = False
    return out
