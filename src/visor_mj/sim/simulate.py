"""Long simulations of the visor loads and reactions: the exact (MuJoCo) and fast paths (VALC106 §3-4).

One run = one seed of a :class:`visor_mj.scenario.Scenario`: draw the wave components (§3.1),
evaluate η at the visor and the strip-theory heave and pitch (eq. 1-4) in chunks, the visor load
model of :mod:`visor_mj.loads` (eq. 5-15), then the hinge, lock and seat reactions of the rigid visor
on the prescribed hull (:mod:`visor_mj.sim.model`).

Two paths, same model and outputs:

* ``method="exact"``: every step goes through MuJoCo. While the visor is locked, ``mujoco.rollout``
  steps the *locked variant* of the model (``build_model(rigid=True)``: the visor welded to the
  hull, so the reactions come from MuJoCo's recursive Newton-Euler with no constraint to solve;
  it equals the hinged model held by its lock equality to 1e-4, a test checks it) in batches of
  60 s chunks with precomputed controls: QFRC_APPLIED = armature × prescribed
  hull acceleration (+ static weight of the visor) and XFRC_APPLIED = the hydrodynamic wrench at
  the visor COM. Each chunk starts from the analytic hull state (qvel at t − dt/2, so the
  semi-implicit Euler step is a midpoint rule and the hull follows the prescribed motion to
  O(dt²)). Reactions are read from the sensors: the hinge-site force (visor ← hull), the hinge-
  site torque about the hinge axis (= the opening moment held by locks and seat). After the last
  lock fails, a per-step Python loop with the equality released lets the visor swing open.
* ``method="fast"``: the same rigid-body reactions in closed form, vectorised (Newton-Euler of the
  visor carried by the prescribed hull, with the mass, COM, inertia, hinge and lock geometry of the
  compiled MuJoCo model). ``tests/test_sim.py`` checks it against the exact path within 0.5 %.
  If every lock fails, the run continues with the exact per-step loop.

Both paths: lock forces f_i = k_i l_i M_L / Σ k_j l_j² over the intact locks (M_L = max(M_open, 0));
the seat (the visor resting on the forepeak deck at the Atlantic lock, closing moments) carries
max(−M_open, 0); the hinge force is the joint reaction minus the lock and seat forces. A lock whose
force exceeds its capacity fails (event: time, lock, force); the others take its share. With a hinge
capacity, an exceedance while locked is logged; after the last lock fails, the first exceedance
tears the visor off (event ``visor_lost``, metadata ``visor_lost_at_s``) and the run ends there.

Outputs (:class:`RunResult`): per-encounter maxima and minima of every channel
(:class:`visor_mj.stats.EncounterAccumulator`, encounters = zero up-crossings of η at the visor),
windows of ±``window_s`` around the ``windows_per_run`` largest F_Z peaks as an xarray Dataset,
the event log, and metadata (scenario, seed, versions). Memory is bounded by the chunk size.
"""
from __future__ import annotations

import math
import os
import time as _time
from dataclasses import dataclass

import mujoco
import numpy as np

from .. import loads as L
from ..attributes import annotate
from ..errors import VisorInputError
from ..scenario import CHANNELS, Scenario
from .model import ModelInfo, build_model

__all__ = ["Simulator", "simulate", "RunResult", "Kinematics"]

G = L.G
POST_FAILURE_S = 60.0


@dataclass
class Kinematics:
    """Prescribed motion on a time grid: (value, d/dt, d²/dt²) triples (SI)."""

    t: np.ndarray
    eta: tuple
    heave: tuple
    pitch: tuple
    #: (u_x, w): the incident wave's orbital velocity at the visor, m/s (bow load model only)
    flow: tuple | None = None

    def sample(self, j: int) -> Kinematics:
        """The kinematics at sample ``j`` alone (arrays of length 1)."""
        sl = slice(j, j + 1)
        return Kinematics(self.t[sl], tuple(a[sl] for a in self.eta), tuple(a[sl] for a in self.heave),
                          tuple(a[sl] for a in self.pitch),
                          None if self.flow is None else tuple(a[sl] for a in self.flow))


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
        """Write the windows (and metadata as attributes) with the h5netcdf engine."""
        self.windows.to_netcdf(path, engine="h5netcdf")


def _versions():
    from ..provenance import versions
    return versions()


class _Peaks:
    """Streaming per-encounter maxima and minima of many channels (bounded memory).

    Same definition as :mod:`visor_mj.stats` (encounter ``j`` = samples from one zero up-crossing
    of η, ``eta[i-1] < 0 <= eta[i]``, to the next; incomplete first/last encounters dropped), laid
    out channel-major so that one ``reduceat`` per chunk covers all channels. Also records the time
    of the maximum of the first channel in each encounter. ``tests/test_sim.py`` checks it against
    :func:`visor_mj.stats.encounter_maxima`.
    """

    def __init__(self, names):
        self.names = list(names)
        self.nc = len(self.names)
        self._last = np.nan
        self._started = False
        self._rmax = self._rmin = None
        self._rt = np.nan
        self._max, self._min, self._tmax, self._atmax = [], [], [], []
        self._rval = None
        self._buf = None

    def update(self, eta, cols, t):
        eta = np.asarray(eta, float)
        n = eta.size
        if n == 0:
            return
        if self._buf is None or self._buf.shape[1] < n:
            self._buf = np.empty((self.nc, n))
        A = self._buf[:, :n]
        for i, c in enumerate(cols):
            A[i] = c
        prev = np.empty(n)
        prev[0] = self._last
        prev[1:] = eta[:-1]
        self._last = eta[-1]
        up = np.flatnonzero((prev < 0.0) & (eta >= 0.0))
        if up.size == 0:
            if self._started:
                self._merge(A, t)
            return
        if self._started:
            if up[0] > 0:
                self._merge(A[:, : up[0]], t[: up[0]])
            self._max.append(self._rmax[:, None].copy())
            self._min.append(self._rmin[:, None].copy())
            self._tmax.append(np.array([self._rt]))
            self._atmax.append(self._rval[:, None].copy())
        if up.size >= 2:
            B = A[:, up[0]: up[-1]]
            idx = up[:-1] - up[0]
            mx = np.maximum.reduceat(B, idx, axis=1)
            self._max.append(mx)
            self._min.append(np.minimum.reduceat(B, idx, axis=1))
            v = B[0]
            rep = np.repeat(mx[0], np.diff(up))
            hit = np.flatnonzero(v == rep)
            seg = np.searchsorted(idx, hit, side="right") - 1
            _, first = np.unique(seg, return_index=True)
            self._tmax.append(np.asarray(t)[up[0] + hit[first]])
            self._atmax.append(A[:, up[0] + hit[first]])
        tail = A[:, up[-1]:]
        self._started = True
        self._rmax = tail.max(axis=1)
        self._rmin = tail.min(axis=1)
        j = int(np.argmax(tail[0]))
        self._rt = float(t[up[-1] + j])
        self._rval = tail[:, j].copy()

    def _merge(self, A, t):
        if A.shape[1] == 0:
            return
        m0 = A[0].max()
        if m0 > self._rmax[0]:
            j = int(np.argmax(A[0]))
            self._rt = float(t[j])
            self._rval = A[:, j].copy()
        np.maximum(self._rmax, A.max(axis=1), out=self._rmax)
        np.minimum(self._rmin, A.min(axis=1), out=self._rmin)

    def _cat(self, lst):
        return np.concatenate(lst, axis=1) if lst else np.empty((self.nc, 0))

    def maxima(self):
        m = self._cat(self._max)
        return {c: m[i].copy() for i, c in enumerate(self.names)}

    def minima(self):
        m = self._cat(self._min)
        return {c: m[i].copy() for i, c in enumerate(self.names)}

    def peak_times(self):
        return np.concatenate(self._tmax) if self._tmax else np.empty(0)

    def at_max(self):
        """Every channel at the time of the first channel's maximum in each encounter."""
        m = self._cat(self._atmax)
        return {c: m[i].copy() for i, c in enumerate(self.names)}


class Simulator:
    """Prepared model for one scenario: tables, RAOs, MuJoCo model. Call :meth:`run`.

    Parameters
    ----------
    scenario : :class:`visor_mj.scenario.Scenario`.
    tables : visor tables (default: ``scenario.visor.tables`` or the shipped ones).
    transfer : callable ``omega -> (R3, R5)`` complex heave (m/m) and pitch (rad/m) RAOs at the
        wave frequencies (default: strip theory on models/estonia/estonia.toml, :func:`visor_mj.strip.raos`).
    attachments : :class:`visor_mj.visor.VisorAttachments` (default the Estonia estimate).
    steady : steady-force model override (default: the calibrated stagnation model, or the
        scenario's ``steady_force_table``), scaled by ``visor.steady_force_scale``.
    """

    def __init__(self, scenario: Scenario, *, tables=None, transfer=None, attachments=None, steady=None,
                 chunk_s: float = 60.0, nthread: int | None = None, post_failure_s: float = POST_FAILURE_S):
        self.sc = scenario
        self.post_failure_s = float(post_failure_s)
        self.dt = float(scenario.run.dt)
        if tables is None:
            from ..visor import load_tables
            tables = load_tables(scenario.visor.tables)
        self.tables = tables
        self.fast_tables = tables if isinstance(tables, L.FastTables) else L.FastTables(tables)
        if steady is None:
            if scenario.visor.steady_force_table:
                steady = L.load_steady_force(scenario.visor.steady_force_table)
            else:
                steady = L.SteadyForceModel.calibrated(tables)
        scale = float(scenario.visor.steady_force_scale)
        if scale != 1.0:
            from dataclasses import replace
            steady = replace(steady, scale=steady.scale * scale)
        self.steady = steady
        self.transfer = transfer
        stiff = None
        if scenario.visor.lock_stiffness_MN_per_m:
            stiff = {k: v * 1e6 for k, v in scenario.visor.lock_stiffness_MN_per_m.items()}
        caps = {k: (v * 1e3 if scenario.visor.lock_failure else np.inf)
                for k, v in scenario.visor.lock_capacity_kN.items()}
        if attachments is None:
            attachments = _attachments(scenario.visor)
        self.attachments = attachments
        self.model, self.info, self.spec = build_model(attachments, lock_stiffness=stiff, lock_capacity=caps,
                                                       dt=self.dt, visual=False)
        self.info: ModelInfo
        self.hinge_capacity = (None if scenario.visor.hinge_capacity_kN is None
                               else scenario.visor.hinge_capacity_kN * 1e3)
        self.speed = scenario.speed_mps
        self.mu = scenario.heading_rad
        self.bow_wave = scenario.bow_wave_total_m()
        self.calm_draught = float(L.trim_draught(L.X_B_HULL))
        self.horizontal = scenario.visor.horizontal_model
        self.pressure = None
        self.bow = None        # the wetted-bow coefficients (load_model "bow")
        self.flow = None       # the relative-flow table (load_model "bow")
        if self.horizontal == "pressure":
            if scenario.visor.mesh:
                from ..visor import validate_user_mesh
                mesh = validate_user_mesh(scenario.visor.mesh)
            else:
                from ..visor import visor_mesh
                mesh = visor_mesh()
            self.pressure = L.PressureTable.from_mesh(mesh, tables.z_low, tables.z_top)
            if scenario.visor.load_model == "bow":
                from ..bowload import RelativeFlowTable, load_bow_coefficients
                h = attachments.hinges["port"]
                self.bow = load_bow_coefficients().moved_to((h[0], h[2]))
                self.flow = RelativeFlowTable.from_mesh(mesh, tables.z_low, tables.z_top,
                                                        ref=self.pressure.ref).calibrated()
        self.chunk_n = max(1, int(round(chunk_s / self.dt)))
        self.fast_chunk = 16384
        self.nthread = int(nthread or os.environ.get("VISOR_MJ_THREADS", 1))
        m = self.model
        # static weight of the visor on the hull DOFs at rest (feed-forward compensation)
        d = mujoco.MjData(m)
        mujoco.mj_forward(m, d)
        self._bias0 = d.qfrc_bias[:2].copy()
        self._vid = self.info.ids["visor"]
        self._eq = self.info.ids["locks_eq"]
        self._vdof = self.info.ids["visor_dof"]
        self._sa = self.info.sensor_adr
        # rigid-body data of the visor from the compiled model (fast path)
        self.mass = float(m.body_mass[self._vid])
        self.iyy = float(self.info.inertia_hull[1, 1])
        self._nstate = mujoco.mj_stateSize(m, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        self._cspec = mujoco.mjtState.mjSTATE_QFRC_APPLIED | mujoco.mjtState.mjSTATE_XFRC_APPLIED
        self._ncontrol = mujoco.mj_stateSize(m, self._cspec)
        # the locked variant (visor welded to the hull) that the exact path rolls out while the
        # locks hold: the same bodies, masses and sensors at the hinge site, no constraint to solve
        self.model_locked, self.info_locked, _ = build_model(attachments, lock_stiffness=stiff, lock_capacity=caps,
                                                             dt=self.dt, visual=False, rigid=True)
        ml = self.model_locked
        d = mujoco.MjData(ml)
        mujoco.mj_forward(ml, d)
        self._bias0_locked = d.qfrc_bias[:2].copy()
        self._sa_locked = self.info_locked.sensor_adr
        self._nstate_locked = mujoco.mj_stateSize(ml, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        self._ncontrol_locked = mujoco.mj_stateSize(ml, self._cspec)

    def warm_up(self):
        """Do the one-time lazy work of a first run now (load the hull offsets for the RAOs, import
        xarray for the windows), so that worker processes forked afterwards inherit it."""
        import xarray  # noqa: F401

        self._transfer(np.array([0.6]))
        return self

    # ------------------------------------------------------------------ waves and motions
    def components(self, run: int = 0, n: int | None = None):
        """The wave components of run ``run`` (seed ``sea.seeds[run]``): ``[sea]`` spectrum,
        discretisation and spreading (:func:`visor_mj.seastate.draw_components`); ``n`` overrides
        the number of components."""
        from ..seastate import draw_components
        s = self.sc.sea
        return draw_components(s.spectrum.lower(), hs=s.hs, t0=s.t0, n=n or s.components, seed=self.sc.seed(run),
                               omega_max=s.omega_max, gamma=s.gamma,
                               discretisation=getattr(s, "discretisation", "valc106"),
                               spreading=getattr(s, "spreading", "none"),
                               spreading_s=getattr(s, "spreading_s", 10.0))

    def _transfer(self, omega, heading=None):
        """Heave (m/m) and pitch (rad/m) RAOs at the wave frequencies ``omega``.

        ``heading``: None (the scenario's heading μ, one call of :func:`visor_mj.strip.raos`), or
        one direction per component (short-crested seas): the components are grouped by
        distinct heading, one ``raos`` call per group. Strip-theory results are cached per
        Simulator by (heading, ω), so the deterministic frequencies of ``discretisation =
        "fine"`` are computed once for all runs. A user ``transfer`` callable takes ``(omega)``
        for the scenario's heading and must take ``(omega, heading_rad)`` for a short-crested sea
        (not cached)."""
        omega = np.asarray(omega, dtype=float)
        if heading is None and self.transfer is not None:
            return self.transfer(omega)

        def at(w, h):
            if self.transfer is not None:
                import inspect
                try:
                    two = len(inspect.signature(self.transfer).parameters) >= 2
                except (TypeError, ValueError):
                    two = True
                if not two:
                    raise VisorInputError("a short-crested sea needs a transfer callable of (omega, heading_rad)")
                return self.transfer(w, h)
            from ..hull import load_offsets
            from ..paths import ESTONIA_DIR
            from ..strip import raos
            if getattr(self, "_hull", None) is None:
                from ..hull import hydrostatics
                from ..strip import section_data
                self._hull = load_offsets(ESTONIA_DIR / "estonia.toml")
                sh = self.sc.ship          # the section maps once per Simulator (close-fit takes ~1 s)
                self._sections = section_data(self._hull, warn=False, lcg=hydrostatics(self._hull).lcg_m,
                                              sections=sh.sections)
            r = raos(self._hull, w, self.speed, h, warn=False, sections=self._sections,
                     formulation=self.sc.ship.strip_formulation, unified=self.sc.ship.unified)
            return r.heave, r.pitch

        cache = getattr(self, "_raos", None)
        if cache is None or len(cache) > 200000 or self.transfer is not None:
            cache = self._raos = {}

        def store(w, h, a3, a5):
            if self.transfer is None:
                for wi, hi, x, y in zip(np.ravel(w), np.ravel(h), np.ravel(a3), np.ravel(a5)):
                    cache[(float(hi), float(wi))] = (complex(x), complex(y))

        if heading is None:
            hit = [cache.get((self.mu, float(w))) for w in omega]
            if omega.size and all(h is not None for h in hit):
                return np.array([h[0] for h in hit]), np.array([h[1] for h in hit])
            r3, r5 = at(omega, self.mu)
            store(omega, np.full(omega.shape, self.mu), r3, r5)
            return r3, r5
        heading = np.broadcast_to(np.asarray(heading, dtype=float), omega.shape)
        r3 = np.empty(omega.shape, complex)
        r5 = np.empty(omega.shape, complex)
        todo = np.ones(omega.shape, bool)
        for i, (w, h) in enumerate(zip(omega, heading)):
            got = cache.get((float(h), float(w)))
            if got is not None:
                r3[i], r5[i] = got
                todo[i] = False
        for h in np.unique(heading[todo]):
            sel = np.flatnonzero(todo & (heading == h))
            a3, a5 = at(omega[sel], float(h))
            r3[sel], r5[sel] = a3, a5
            store(omega[sel], heading[sel], a3, a5)
        return r3, r5

    def coefficients(self, comps):
        """(ω_e, {eta, heave, pitch}) complex amplitudes at t = 0 for :func:`visor_mj.seastate.synthesize`.

        Short-crested seas (``comps.direction``): each component at its own direction θ_i: its
        encounter frequency, its phase at the visor, its RAOs (:meth:`_transfer` per heading) and
        the x-component of its orbital velocity (ω cos θ_i η). ``sea.order = 2``: the returned
        dict carries ``second_order``, the bound waves at the visor
        (:class:`visor_mj.second_order.SecondOrderPoint`) that :meth:`kinematics` adds to η; the
        heave, pitch and orbital velocity stay first order."""
        from ..seastate import encounter_frequency
        A = comps.complex_amplitude
        k = comps.omega**2 / G
        xb = L.X_B
        spread = getattr(comps, "direction", None) is not None
        if not spread:
            we = encounter_frequency(comps.omega, self.speed, self.mu)
            r3, r5 = self._transfer(comps.omega)
            eta = A * np.exp(1j * k * xb * math.cos(self.mu))
            theta = None
        else:
            theta = self.mu + np.asarray(comps.direction, dtype=float)
            we = encounter_frequency(comps.omega, self.speed, theta)
            r3, r5 = self._transfer(comps.omega, theta)
            eta = A * np.exp(1j * k * xb * np.cos(theta))
        coeffs = {"eta": eta, "heave": np.asarray(r3) * A, "pitch": np.asarray(r5) * A}
        if self.flow is not None and self.sc.visor.orbital_flow:
            from ..bowload import flow_coefficients
            if not spread:
                coeffs.update(flow_coefficients(coeffs["eta"], comps.omega, self.mu))
            else:
                fl = flow_coefficients(coeffs["eta"], comps.omega, 0.0)   # u along each direction
                fl["u_x"] = fl["u_x"] * np.cos(theta)
                coeffs.update(fl)
        if int(getattr(self.sc.sea, "order", 1)) == 2:
            from ..second_order import Coefficients, SecondOrderPoint
            coeffs = Coefficients(coeffs, second_order=SecondOrderPoint(eta, we, k, theta))
        return we, coeffs

    def kinematics(self, we, coeffs, t0: float, n: int, chunk: int | None = None):
        """Kinematics chunks on t = t0 + j·dt: the linear channels of ``coeffs`` by
        :func:`visor_mj.seastate.synthesize`, plus (``sea.order = 2``) the second-order
        elevation triple of ``coeffs.second_order`` added to η at the visor."""
        from ..seastate import synthesize
        so = getattr(coeffs, "second_order", None)
        for t, ch in synthesize(we, coeffs, self.dt, n, t0=t0, chunk=chunk or self.chunk_n):
            flow = (ch["u_x"][0], ch["w"][0]) if "u_x" in ch else None
            eta = ch["eta"]
            if so is not None and t.size:
                e2 = so.evaluate(float(t[0]), t.size, self.dt)
                eta = (eta[0] + e2[0], eta[1] + e2[1], eta[2] + e2[2])
            yield Kinematics(t, eta, ch["heave"], ch["pitch"], flow)

    # ------------------------------------------------------------------ loads
    def loads(self, kin: Kinematics, theta=None, theta_t=None):
        """Visor loads (dict, SI) for prescribed kinematics; ``theta`` (rad) lifts an opened visor."""
        eta = kin.eta
        if theta is not None:
            # an open visor: its reference point rises by Δz(θ) about the hinge
            ref = np.array([L.X_B_HULL, 0.0, self.calm_draught + self.bow_wave])
            rho = ref - self.info.hinge_hull
            dz = rho[0] * np.sin(theta) + rho[2] * (np.cos(theta) - 1.0)
            dzt = (rho[0] * np.cos(theta) - rho[2] * np.sin(theta)) * theta_t
            eta = (eta[0] - dz, eta[1] - dzt, eta[2])
        if self.bow is not None:
            from ..bowload import bow_loads
            v = self.sc.visor
            return bow_loads(eta, kin.heave, kin.pitch, self.fast_tables, bow=self.bow, pressure=self.pressure,
                             flow=self.flow, flow_velocity=kin.flow, speed_mps=self.speed, bow_wave_m=self.bow_wave,
                             calm_draught_m=self.calm_draught, impact=v.impact, froude_krylov=v.froude_krylov)
        v = self.sc.visor
        return L.visor_loads(eta, kin.heave, kin.pitch, self.fast_tables, speed_mps=self.speed,
                             bow_wave_m=self.bow_wave, calm_draught_m=self.calm_draught, steady=self.steady,
                             horizontal=self.horizontal, pressure=self.pressure, impact=v.impact,
                             froude_krylov=v.froude_krylov)

    # ------------------------------------------------------------------ geometry helpers
    def _world(self, psi_c, psi_s, p_rel):
        """Rotate hull-frame vectors (…, 3) (x, z used) by the bow-up angle psi: returns (x, z)."""
        x, z = p_rel
        return x * psi_c - z * psi_s, x * psi_s + z * psi_c

    def _hydro_wrench(self, kin, ld, theta=0.0):
        """World force (Fx, Fz) and moment about −y at the hinge (N m) of the hydrodynamic load,
        and the moment about −y at the COM."""
        inf = self.info
        psi = kin.pitch[0] + inf.trim_rad
        c, s = np.cos(psi), np.sin(psi)
        if np.ndim(theta) == 0 and theta == 0.0:
            ct, st = c, s
        else:
            ct, st = np.cos(psi + theta), np.sin(psi + theta)
        groups = ("a", "b", "c") if "fx_c" in ld else ("a", "b")
        Fx = ld["fx_a"] + ld["fx_b"]
        Fz = ld["fz_a"] + ld["fz_b"]
        if len(groups) == 3:
            Fx = Fx + ld["fx_c"]
            Fz = Fz + ld["fz_c"]
        h = inf.hinge_hull
        if len(groups) == 2 and ld["px_a"] is ld["px_b"] and ld["pz_a"] is ld["pz_b"]:   # one point of application
            rx, rz = self._world(ct, st, (ld["px_a"] - h[0], ld["pz_a"] - h[2]))
            m_h = rx * Fz - rz * Fx
        else:
            m_h = 0.0
            for g in groups:
                rx, rz = self._world(ct, st, (ld[f"px_{g}"] - h[0], ld[f"pz_{g}"] - h[2]))
                m_h = m_h + rx * ld[f"fz_{g}"] - rz * ld[f"fx_{g}"]
        cx, cz = self._world(ct, st, (inf.com_hull[0] - h[0], inf.com_hull[2] - h[2]))
        m_c = m_h - (cx * Fz - cz * Fx)  # about the COM: M_c = M_h − (c − h) × F
        return Fx, Fz, m_h, m_c, (c, s, ct, st, cx, cz)

    # ------------------------------------------------------------------ reactions
    def _split(self, kin, Fr_x, Fr_z, m_open, ct, st, active, t, events):
        """Locks, seat, hinge from the joint reaction on the visor (world) and the opening moment.

        Lock i carries f_i = c_i M_L with c_i = k_i l_i / Σ_active k_j l_j² (M_L = max(M_open, 0));
        it fails when f_i > capacity_i (first exceedance in time; the others take its share at once).
        Returns (f (n, nlock), active, :class:`Reactions`, i_fail or None)."""
        inf = self.info
        n = m_open.shape[0]
        ml = np.maximum(m_open, 0.0)
        cap = inf.lock_capacity
        kl = inf.lock_stiffness * inf.lock_lever
        u = inf.lock_dir_hull
        f = np.empty((n, kl.size))
        FLx = np.empty(n)
        FLz = np.empty(n)
        start = 0
        i_fail = None
        while True:
            K = float(np.sum(kl * inf.lock_lever * active))
            coef = np.where(active, kl / K, 0.0) if K > 0 else np.zeros(kl.size)
            with np.errstate(divide="ignore"):
                thr = np.min(np.where(active & (coef > 0), cap / np.where(coef > 0, coef, 1.0), np.inf))
            over = np.flatnonzero(ml[start:] > thr) if np.isfinite(thr) else np.empty(0, int)
            end = start + int(over[0]) if over.size else n
            # the segment [start, end) with this set of intact locks
            seg = slice(start, end)
            f[seg] = ml[seg, None] * coef[None, :]
            Ux, Uz = float(coef @ u[:, 0]), float(coef @ u[:, 2])
            FLx[seg] = ml[seg] * (ct[seg] * Ux - st[seg] * Uz)
            FLz[seg] = ml[seg] * (st[seg] * Ux + ct[seg] * Uz)
            if end == n:
                break
            f0 = ml[end] * coef
            active = active.copy()
            for j in np.flatnonzero((f0 > cap) & active):
                events.append({"time_s": float(t[end]), "lock": inf.lock_names[j], "force_kN": float(f0[j] / 1e3)})
                active[j] = False
            start = end
            if not active.any():
                i_fail = end
                f[end:] = 0.0
                FLx[end:] = 0.0
                FLz[end:] = 0.0
                break
        seat = np.maximum(-m_open, 0.0) * (1.0 / inf.lock_lever[0])
        ua = u[0]
        sx, sz = seat * (ct * ua[0] - st * ua[2]), seat * (st * ua[0] + ct * ua[2])
        return f, active, Reactions(Fr_x - FLx + sx, Fr_z - FLz + sz, seat, FLx, FLz, sx, sz), i_fail

    def reactions_fast(self, kin: Kinematics, ld):
        """Rigid-body (Newton-Euler) reactions of the locked visor on the prescribed hull, vectorised.

        Returns Fr (world x, z) on the visor through the joint and the opening moment (N m)."""
        Fx, Fz, m_h, _, (c, s, ct, st, cx, cz) = self._hydro_wrench(kin, ld)
        acx, acz = self.com_accel(kin, c, s)
        a = kin.pitch[2]
        m = self.mass
        Fr_x = m * acx - Fx
        Fr_z = m * acz + m * G - Fz
        m_open = m_h + cx * (-m * G - m * acz) - cz * (-m * acx) - self.iyy * a
        return Fr_x, Fr_z, m_open, ct, st

    def com_accel(self, kin: Kinematics, c=None, s=None):
        """World acceleration (x, z), m/s², of the locked visor's COM carried by the prescribed hull.

        ``c, s``: cos and sin of the hull's bow-up angle (pitch + trim), if already computed."""
        inf = self.info
        if c is None:
            psi = kin.pitch[0] + inf.trim_rad
            c, s = np.cos(psi), np.sin(psi)
        # COM relative to the pitch axis (ship origin), world
        cg = inf.cg_hull
        rx, rz = self._world(c, s, (inf.com_hull[0] - cg[0], inf.com_hull[2] - cg[2]))
        w, a = kin.pitch[1], kin.pitch[2]
        return -a * rz - w * w * rx, kin.heave[2] + a * rx - w * w * rz

    def _controls(self, kin: Kinematics, ld):
        """rollout controls of the locked model (n, nv + 6 nbody): hull feed-forward and the
        visor's hydrodynamic wrench (at its COM)."""
        n = kin.t.size
        u = np.zeros((n, self._ncontrol_locked))
        arm = self.info.armature
        u[:, 0] = arm[0] * kin.heave[2] + self._bias0_locked[0]
        u[:, 1] = arm[1] * kin.pitch[2] + self._bias0_locked[1]
        Fx, Fz, _, m_c, _ = self._hydro_wrench(kin, ld)
        o = self.model_locked.nv + 6 * self.info_locked.ids["visor"]
        u[:, o + 0] = Fx
        u[:, o + 2] = Fz
        u[:, o + 4] = -m_c  # moment about −y -> torque along +y
        return u

    def _state(self, t, heave, pitch):
        """Initial FULLPHYSICS state rows of the locked model for chunk starts (qvel at t − dt/2:
        midpoint stepping)."""
        m = self.model_locked
        d = mujoco.MjData(m)
        rows = np.empty((len(t), self._nstate_locked))
        for i in range(len(t)):
            d.time = t[i]
            d.qpos[:] = [heave[0][i], pitch[0][i]]
            d.qvel[:] = [heave[1][i] - 0.5 * self.dt * heave[2][i], pitch[1][i] - 0.5 * self.dt * pitch[2][i]]
            mujoco.mj_getState(m, d, rows[i], mujoco.mjtState.mjSTATE_FULLPHYSICS)
        return rows

    def reactions_exact(self, kins: list, lds: list):
        """MuJoCo rollout of a batch of chunks (locked visor). Returns per chunk (Fr_x, Fr_z, m_open, ct, st, θ)."""
        from mujoco import rollout
        nmax = max(k.t.size for k in kins)
        ctrl = np.zeros((len(kins), nmax, self._ncontrol_locked))
        for i, (k, ld) in enumerate(zip(kins, lds)):
            ctrl[i, : k.t.size] = self._controls(k, ld)
        t0 = np.array([k.t[0] for k in kins])
        h0 = tuple(np.array([k.heave[j][0] for k in kins]) for j in range(3))
        p0 = tuple(np.array([k.pitch[j][0] for k in kins]) for j in range(3))
        st0 = self._state(t0, h0, p0)
        ml = self.model_locked
        datas = [mujoco.MjData(ml) for _ in range(self.nthread)]
        state, sens = rollout.rollout(ml, datas if self.nthread > 1 else datas[0], st0, ctrl,
                                      control_spec=self._cspec, nstep=nmax)
        out = []
        fa, _ = self._sa_locked["hinge_force"]
        ta, _ = self._sa_locked["hinge_torque"]
        for i, k in enumerate(kins):
            n = k.t.size
            S = sens[i, :n]
            th = np.zeros(n)   # locked: the visor is welded to the hull
            psi = k.pitch[0] + self.info.trim_rad
            ct, st = np.cos(psi + th), np.sin(psi + th)
            fx, fz = S[:, fa], S[:, fa + 2]
            Fr_x = ct * fx - st * fz
            Fr_z = st * fx + ct * fz
            m_open = S[:, ta + 1]
            out.append((Fr_x, Fr_z, m_open, ct, st, th))
        return out

    # ------------------------------------------------------------------ per-step loop (open visor)
    def _step_loop(self, we, coeffs, t_start: float, n: int):
        """Per-step MuJoCo loop from t_start with the locks released (the visor free to open)."""
        m = self.model
        d = mujoco.MjData(m)
        kin0 = next(self.kinematics(we, coeffs, t_start, 1, chunk=1))
        d.time = t_start
        d.qpos[:] = [kin0.heave[0][0], kin0.pitch[0][0], 0.0]
        d.qvel[:] = [kin0.heave[1][0] - 0.5 * self.dt * kin0.heave[2][0],
                     kin0.pitch[1][0] - 0.5 * self.dt * kin0.pitch[2][0], 0.0]
        d.eq_active[self._eq] = 0
        rows = []
        inf = self.info
        fa, _ = self._sa["hinge_force"]
        for kin in self.kinematics(we, coeffs, t_start, n, chunk=min(n, 4096)):
            for j in range(kin.t.size):
                kj = kin.sample(j)
                th, tht = float(d.qpos[2]), float(d.qvel[2])
                ld = self.loads(kj, np.array([th]), np.array([tht]))
                Fx, Fz, _, m_c, _ = self._hydro_wrench(kj, ld, th)
                d.qfrc_applied[0] = inf.armature[0] * kj.heave[2][0] + self._bias0[0]
                d.qfrc_applied[1] = inf.armature[1] * kj.pitch[2][0] + self._bias0[1]
                d.xfrc_applied[self._vid] = [Fx[0], 0.0, Fz[0], 0.0, -m_c[0], 0.0]
                mujoco.mj_step(m, d)
                psi = kj.pitch[0][0] + inf.trim_rad + th
                fx, fz = d.sensordata[fa], d.sensordata[fa + 2]
                Fr_x = math.cos(psi) * fx - math.sin(psi) * fz
                Fr_z = math.sin(psi) * fx + math.cos(psi) * fz
                # opening moment: generalized force on θ from everything but the joint constraints
                # (applied wrench, gravity/bias, coupling to the hull accelerations)
                jac = np.zeros((3, m.nv))
                jacr = np.zeros((3, m.nv))
                mujoco.mj_jacBodyCom(m, d, jac, jacr, self._vid)
                Mq = np.zeros(m.nv)
                mujoco.mj_mulM(m, d, Mq, np.r_[d.qacc[:2], 0.0])
                m_open = float(jac[:, self._vdof] @ d.xfrc_applied[self._vid, :3]
                               + jacr[:, self._vdof] @ d.xfrc_applied[self._vid, 3:]
                               - d.qfrc_bias[self._vdof] - Mq[self._vdof])
                seat = float(d.sensordata[self._sa["seat_force"][0]])
                rows.append((kj, ld, Fr_x, Fr_z, m_open, th, seat, d.xipos[self._vid, [0, 2]].copy()))
        return rows

    # ------------------------------------------------------------------ channels
    def channels(self, kin: Kinematics, ld, f_locks, r: Reactions, m_open, theta, inertia=None):
        """The output channels (names and units: :data:`visor_mj.scenario.CHANNELS`).

        ``r``: the reactions on the visor (:class:`Reactions`); ``inertia``: the visor's inertial
        force −m a_COM (x, z), N (default: that of the locked visor on the prescribed hull).
        Reactions are reported as loads on the hull (minus the reaction on the visor), so that
        hinge + locks + seat = hydrodynamic load + weight + inertia at every sample."""
        hx, hz = r.hinge_x, r.hinge_z
        if inertia is None:
            acx, acz = self.com_accel(kin)
            inertia = (-self.mass * acx, -self.mass * acz)
        ch = {
            "time_s": kin.t, "eta_m": kin.eta[0], "heave_m": kin.heave[0], "pitch_rad": kin.pitch[0],
            "rel_motion_m": ld["rel_motion"], "rel_velocity_mps": ld["rel_velocity"],
            "rel_accel_mps2": ld["rel_accel"], "draught_m": ld["draught"],
            "f_inertia_kN": ld["f_inertia"] / 1e3, "f_radiation_kN": ld["f_radiation"] / 1e3,
            "f_hydrostatic_kN": ld["f_hydrostatic"] / 1e3, "f_froude_krylov_kN": ld["f_froude_krylov"] / 1e3,
            "f_impact_kN": ld["f_impact"] / 1e3, "f_steady_kN": ld["f_steady"] / 1e3,
            "f_weight_kN": ld["f_weight"] / 1e3, "fz_kN": ld["fz"] / 1e3, "fx_kN": ld["fx"] / 1e3,
            # load on the hull at the hinge = − reaction on the visor
            "hinge_fx_kN": -hx / 1e3, "hinge_fz_kN": -hz / 1e3,
        }
        for j, name in enumerate(self.info.lock_names):
            ch[f"lock_{name}_kN"] = f_locks[:, j] / 1e3
        ch["hydro_fz_kN"] = ld["fz_hydro"] / 1e3
        ch["locks_fx_kN"] = -r.locks_x / 1e3
        ch["locks_fz_kN"] = -r.locks_z / 1e3
        ch["seat_kN"] = r.seat / 1e3
        ch["seat_fx_kN"] = r.seat_x / 1e3
        ch["seat_fz_kN"] = r.seat_z / 1e3
        ch["visor_inertia_fx_kN"] = inertia[0] / 1e3
        ch["visor_inertia_fz_kN"] = inertia[1] / 1e3
        ch["opening_moment_kNm"] = m_open / 1e3
        ch["opening_angle_deg"] = np.degrees(theta) if np.ndim(theta) else np.full(kin.t.shape, np.degrees(theta))
        return ch

    def _chunk_channels(self, kins, method, active, events):
        """Channels for consecutive chunks. Returns (list of channel dicts, active, failure or None)."""
        lds = [self.loads(k) for k in kins]
        if method == "exact":
            reac = self.reactions_exact(kins, lds)
        else:
            reac = [self.reactions_fast(k, ld) + (0.0,) for k, ld in zip(kins, lds)]
        out = []
        for k, ld, (Frx, Frz, mo, ct, st, th) in zip(kins, lds, reac):
            f, active, res, i_fail = self._split(k, Frx, Frz, mo, ct, st, active, k.t, events)
            if self.hinge_capacity is not None:
                hm = np.hypot(res.hinge_x, res.hinge_z)[: i_fail]
                over = np.flatnonzero(hm > self.hinge_capacity)
                if over.size and not any(e["lock"] == "hinge" and not e.get("visor_lost") for e in events):
                    events.append({"time_s": float(k.t[over[0]]), "lock": "hinge",
                                   "force_kN": float(hm[over[0]] / 1e3)})
            ch = self.channels(k, ld, f, res, mo, th)
            if i_fail is not None:
                out.append({c: np.asarray(v)[:i_fail] for c, v in ch.items()})
                return out, active, (k, ld, i_fail)
            out.append(ch)
        return out, active, None

    # ------------------------------------------------------------------ run
    def run(self, run: int = 0, method: str | None = None, progress: bool = True, hours: float | None = None,
            components=None) -> RunResult:
        """Simulate one run (seed ``scenario.sea.seeds[run]``). See :func:`simulate`."""
        if self.sc.visor.lock_model == "compliant":
            from .failure import run_compliant
            return run_compliant(self, run, method, progress, hours, components)
        method = method or self.sc.run.method
        if method not in ("fast", "exact"):
            raise VisorInputError(f"method must be 'fast' or 'exact', got {method!r}")
        wall0 = _time.perf_counter()
        comps = components if components is not None else self.components(run)
        we, coeffs = self.coefficients(comps)
        hours = self.sc.run.hours if hours is None else hours
        n_total = int(round(hours * 3600.0 / self.dt))
        names = self._channel_names()
        acc = _Peaks(["fz_kN"] + [c for c in names if c != "fz_kN"])
        events: list = []
        active = np.ones(len(self.info.lock_names), bool)
        bar = None
        if progress:
            from tqdm import tqdm
            bar = tqdm(total=n_total, unit="step", unit_scale=True, desc=f"{self.sc.name} run {run} ({method})",
                       leave=False, file=None)
        full = [] if self.sc.output.full_series else None
        batch = 10 if method == "exact" else 1   # 10 x 60 s chunks per rollout call (~35 MB)
        chunk = self.chunk_n if method == "exact" else self.fast_chunk
        failure = None
        post = None
        lost_at = None
        gen = self.kinematics(we, coeffs, 0.0, n_total, chunk=chunk)
        done = False
        while not done:
            kins = []
            for _ in range(batch):
                try:
                    kins.append(next(gen))
                except StopIteration:
                    done = True
                    break
            if not kins:
                break
            out, active, failure = self._chunk_channels(kins, method, active, events)
            for ch in out:
                self._feed(acc, ch, full)
            if bar is not None:
                bar.update(sum(k.t.size for k in kins))
            if failure is not None:
                k, ld, i0 = failure
                t_f = float(k.t[i0])
                n_post = min(int(round(self.post_failure_s / self.dt)), n_total - int(round(t_f / self.dt)))
                post = self._post_failure(we, coeffs, t_f, n_post, k, i0, method, active)
                lost_at = self._hinge_failure(post, events)
                self._feed(acc, post, full)
                break
        if bar is not None:
            bar.close()
        maxima = acc.maxima()
        minima = acc.minima()
        ptimes = acc.peak_times()
        windows = self._windows(we, coeffs, maxima["fz_kN"], ptimes, method, n_total, post, names, events)
        meta = {
            "scenario": self.sc.to_dict(), "run": run, "seed": int(comps.seed) if comps.seed is not None else None,
            "method": method, "dt_s": self.dt, "hours": hours, "n_steps": n_total,
            "n_encounters": int(maxima["fz_kN"].size), "versions": _versions(),
            "lock_stiffness_N_per_m": dict(zip(self.info.lock_names, self.info.lock_stiffness.tolist())),
            "lock_lever_m": dict(zip(self.info.lock_names, self.info.lock_lever.tolist())),
            "steady_force": getattr(self.steady, "source", str(self.steady)),
            "steady_coefficient": getattr(self.steady, "coefficient", None),
            "bow_wave_total_m": self.bow_wave, "horizontal_model": self.horizontal,
            "load_model": self.sc.visor.load_model, "impact": self.sc.visor.impact,
            "froude_krylov": self.sc.visor.froude_krylov,
            "relative_flow_coefficient": None if self.flow is None else self.flow.coefficient,
            "hinge_hull_m": self.info.hinge_hull.tolist(),
            "lock_direction_hull": dict(zip(self.info.lock_names, self.info.lock_dir_hull.tolist())),
            "failed_at_s": None if failure is None else float(failure[0].t[failure[2]]),
            # with a hinge capacity: the time the swinging visor tore off its hinges (run ends there)
            "visor_lost_at_s": lost_at,
            # the run stops post_failure_s after the last lock fails (the visor is gone)
            "simulated_s": (n_total * self.dt if post is None
                            else float(post["time_s"][-1]) + self.dt),
            "wall_s": _time.perf_counter() - wall0,
        }
        series = None
        if full is not None:
            series = self._dataset({c: np.concatenate([f[c] for f in full]) for c in names}, names)
        for ds in (windows, series):
            if ds is not None:
                ds.attrs["run"] = int(run)                    # 0-based, as in the file names
                if meta["seed"] is not None:
                    ds.attrs["seed"] = meta["seed"]           # an integer attribute, not a string
        return RunResult(peaks=maxima, minima=minima, peak_times_s=ptimes, windows=windows, events=events,
                         metadata=meta, series=series, at_fz_peak=acc.at_max())

    def _channel_names(self):
        names = list(CHANNELS)
        if self.sc.output.channels != "all":
            keep = set(self.sc.output.channels) | {"time_s", "eta_m", "fz_kN"}
            names = [c for c in names if c in keep]
        return names

    def _feed(self, acc, ch, full):
        acc.update(ch["eta_m"], [ch[c] for c in acc.names], ch["time_s"])
        if full is not None:
            full.append({c: np.asarray(ch[c], np.float32) for c in ch})

    def _hinge_failure(self, post, events):
        """After the last lock has failed the visor hangs on its hinges alone: the first sample where
        the hinge force exceeds ``visor.hinge_capacity_kN`` tears it off. Logs the event (lock
        "hinge", ``visor_lost``) and cuts the post-failure record there, in place. Returns the time
        (s) or None. (While the locks hold, an exceedance is only logged: the locks carry the visor.)"""
        if self.hinge_capacity is None:
            return None
        hm = np.hypot(post["hinge_fx_kN"], post["hinge_fz_kN"]) * 1e3
        over = np.flatnonzero(hm > self.hinge_capacity)
        if over.size == 0:
            return None
        j = int(over[0])
        t = float(post["time_s"][j])
        events.append({"time_s": t, "lock": "hinge", "force_kN": float(hm[j] / 1e3), "visor_lost": True})
        for c in list(post):
            post[c] = np.asarray(post[c])[: j + 1]
        return t

    def _post_failure(self, we, coeffs, t_f, n_post, k, i0, method, active):
        """All locks failed at t_f: per-step MuJoCo loop with the visor free to open."""
        rows = self._step_loop(we, coeffs, t_f, max(n_post, 1))
        flow = None if rows[0][0].flow is None else tuple(np.array([r[0].flow[j][0] for r in rows]) for j in range(2))
        kin = Kinematics(np.array([r[0].t[0] for r in rows]),
                         tuple(np.array([r[0].eta[j][0] for r in rows]) for j in range(3)),
                         tuple(np.array([r[0].heave[j][0] for r in rows]) for j in range(3)),
                         tuple(np.array([r[0].pitch[j][0] for r in rows]) for j in range(3)), flow)
        ld = {key: np.concatenate([np.atleast_1d(r[1][key]) for r in rows]) for key in rows[0][1]}
        Frx = np.array([r[2] for r in rows])
        Frz = np.array([r[3] for r in rows])
        mo = np.array([r[4] for r in rows])
        th = np.array([r[5] for r in rows])
        seatm = np.array([r[6] for r in rows])
        f = np.zeros((th.size, len(self.info.lock_names)))
        ct, st = np.cos(kin.pitch[0] + self.info.trim_rad + th), np.sin(kin.pitch[0] + self.info.trim_rad + th)
        u = self.info.lock_dir_hull[0]
        seat = seatm / self.info.lock_lever[0]
        sx, sz = seat * (ct * u[0] - st * u[2]), seat * (st * u[0] + ct * u[2])
        zero = np.zeros_like(seat)
        # the swinging visor's inertia: the COM's world acceleration by central differences of its
        # positions at the step ends (one-sided at the two ends of the record)
        com = np.array([r[7] for r in rows])
        acc = np.gradient(np.gradient(com, self.dt, axis=0), self.dt, axis=0) if len(rows) > 2 else np.zeros_like(com)
        inertia = (-self.mass * acc[:, 0], -self.mass * acc[:, 1])
        return self.channels(kin, ld, f, Reactions(Frx + sx, Frz + sz, seat, zero, zero, sx, sz), mo, th, inertia)

    def _windows(self, we, coeffs, fz_peaks, ptimes, method, n_total, post, names, events=()):
        import xarray as xr
        nwin = int(self.sc.output.windows_per_run)
        w = float(self.sc.output.window_s)
        nhalf = int(round(w / self.dt))
        order = np.argsort(fz_peaks)[::-1]
        chosen = []
        for i in order:
            if len(chosen) >= nwin:
                break
            tp = float(ptimes[i])
            if post is not None and tp >= post["time_s"][0] - w:
                continue
            if all(abs(tp - c) > 2 * w for c in chosen):
                chosen.append(tp)
        wins = []
        for tp in chosen:
            i0 = max(0, int(round(tp / self.dt)) - nhalf)
            i1 = min(n_total, int(round(tp / self.dt)) + nhalf + 1)
            kins = list(self.kinematics(we, coeffs, i0 * self.dt, i1 - i0, chunk=i1 - i0))
            act = np.array([not any(e["lock"] == nm and e["time_s"] < i0 * self.dt for e in events)
                            for nm in self.info.lock_names])
            out, _, _ = self._chunk_channels(kins, method, act, [])
            ch = {c: np.concatenate([o[c] for o in out]) for c in names}
            wins.append((tp, ch))
        if post is not None:
            # the failure window: window_s before the failure, then the post-failure record
            t_f = float(post["time_s"][0])
            i1 = int(round(t_f / self.dt))
            i0 = max(0, i1 - nhalf)
            pre = {c: np.empty(0) for c in names}
            if i1 > i0:
                kins = list(self.kinematics(we, coeffs, i0 * self.dt, i1 - i0, chunk=i1 - i0))
                act = np.array([not any(e["lock"] == nm and e["time_s"] < t_f for e in events)
                                for nm in self.info.lock_names])
                out, _, _ = self._chunk_channels(kins, method, act, [])
                if out:
                    pre = {c: np.concatenate([o[c] for o in out]) for c in names}
            wins.append((t_f, {c: np.concatenate([pre[c], np.asarray(post[c])]) for c in names}))
        n = 2 * nhalf + 1
        data = {c: np.full((len(wins), max(n, max((len(ch["time_s"]) for _, ch in wins), default=n))), np.nan)
                for c in names}
        for iw, (_tp, ch) in enumerate(wins):
            for c in names:
                data[c][iw, : len(ch[c])] = ch[c]
        ds = xr.Dataset({c: (("window", "sample"), data[c]) for c in names if c != "time_s"},
                        coords={"window": np.arange(len(wins)), "peak_time_s": ("window", [tp for tp, _ in wins]),
                                "time_s": (("window", "sample"), data["time_s"])})
        annotate(ds)
        ds.attrs.update({"title": f"visor-mj windows ±{w:g} s around the largest F_Z peaks",
                         "scenario": self.sc.name, "dt_s": self.dt,
                         "failure_window": int(post is not None)})
        return ds

    def _dataset(self, cols, names):
        import xarray as xr
        ds = xr.Dataset({c: ("time", cols[c]) for c in names if c != "time_s"},
                        coords={"time_s": ("time", cols["time_s"])})
        ds.attrs["title"] = "visor-mj full record of one run"
        return annotate(ds)


_LAST: dict = {}


def _attachments(v):
    """The attachment set of a scenario's ``[visor] attachments`` (see :data:`ATTACHMENT_CHOICES`)."""
    from ..visor import VisorAttachments, load_attachments
    choice = v.attachments
    if choice == "auto":
        choice = "shipped" if v.load_model == "bow" else "valc106"
    if choice == "valc106":
        return VisorAttachments()
    return load_attachments(None if choice == "shipped" else choice)


def _sim_key(scenario: Scenario):
    d = scenario.to_dict()
    d["run"] = {k: v for k, v in d["run"].items() if k not in ("hours", "runs")}
    d.pop("name", None)
    d.pop("source", None)
    return repr(d)


def simulate(scenario: Scenario, run: int = 0, method: str | None = None, progress: bool = True,
             **kwargs) -> RunResult:
    """Simulate one run of ``scenario`` (seed ``scenario.sea.seeds[run]``), ``method`` "fast" | "exact".

    Returns a :class:`RunResult`: per-encounter peaks of every channel (dict name -> array), windows
    (xarray.Dataset with a ``window`` dim), events (list of dicts time_s, lock, force_kN), metadata.
    Keyword arguments go to :class:`Simulator` (tables, transfer, attachments, steady, chunk_s) or
    :meth:`Simulator.run` (hours, components). Without Simulator keywords, the prepared model of the
    previous call is reused when only the run length or count differ (same physics, same result).
    """
    run_kw = {k: kwargs.pop(k) for k in ("hours", "components") if k in kwargs}
    run_kw.setdefault("hours", scenario.run.hours)
    if kwargs:
        sim = Simulator(scenario, **kwargs)
    else:
        key = _sim_key(scenario)
        sim = _LAST.get(key)
        if sim is None:
            _LAST.clear()
            sim = _LAST[key] = Simulator(scenario)
        if run >= scenario.run.runs:
            raise VisorInputError(f"run must be in 0..{scenario.run.runs - 1}, got {run}")
    res = sim.run(run, method=method, progress=progress, **run_kw)
    res.metadata["scenario"] = scenario.to_dict()
    return res
