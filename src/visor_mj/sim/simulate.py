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

This module owns :class:`Simulator` (waves and motions, loads, the run loop) and :func:`simulate`.
The roles it builds on live beside it: :mod:`.inputs` (the scenario's files and settings resolved
into ready objects, :meth:`Simulator.from_scenario`), :mod:`.plant` (the MuJoCo models and the
exact and fast reactions), :mod:`.locks` (the lock split and the failure events),
:mod:`.observers` (peaks, channels, windows) and :mod:`.records` (the data classes).
"""
from __future__ import annotations

import copy as _copy
import math
import os
import time as _time
from dataclasses import replace

import numpy as np

from .. import loads as L
from ..errors import VisorInputError
from ..parallel import single_blas_thread
from ..provenance import versions
from ..scenario import Scenario
from . import locks, observers
from .inputs import SimulatorInputs, resolve_inputs, shipped_hull_raos
from .inputs import scenario_attachments as _attachments  # noqa: F401  (the old private name)
from .observers import _Peaks  # noqa: F401  (re-exported: sim.failure, tests)
from .plant import Plant
from .records import Kinematics, Reactions, RunResult  # noqa: F401  (Reactions: sim.failure)

__all__ = ["Simulator", "simulate", "RunResult", "Kinematics"]

G = L.G
POST_FAILURE_S = 60.0
#: the versions record of the run metadata (:func:`visor_mj.provenance.versions`; the old name,
#: which :mod:`visor_mj.sim.failure` imports)
_versions = versions
_RESOLVE_KW = ("tables", "transfer", "attachments", "steady")


class Simulator(Plant):
    """Prepared model for one scenario: tables, RAOs, MuJoCo model. Call :meth:`run`.

    :meth:`from_scenario` resolves the scenario's files and settings
    (:func:`visor_mj.sim.inputs.resolve_inputs`); ``Simulator(scenario, inputs)`` takes them ready.
    ``Simulator(scenario, tables=..., ...)`` (no ``inputs``) resolves them as :meth:`from_scenario` does.

    Parameters
    ----------
    scenario : :class:`visor_mj.scenario.Scenario`.
    inputs : :class:`visor_mj.sim.inputs.SimulatorInputs` (default: resolved from ``scenario``
        and the keywords ``tables``, ``transfer``, ``attachments``, ``steady`` of
        :func:`~visor_mj.sim.inputs.resolve_inputs`).
    chunk_s : length of the exact path's rollout chunks, s.  nthread : rollout threads (default
        ``$VISOR_MJ_THREADS`` or 1).  post_failure_s : the record kept after the last lock fails, s.
    """

    def __init__(self, scenario: Scenario, inputs: SimulatorInputs | None = None, *, chunk_s: float = 60.0,
                 nthread: int | None = None, post_failure_s: float = POST_FAILURE_S, **resolve_kw):
        unknown = set(resolve_kw) - set(_RESOLVE_KW)
        if unknown:
            raise TypeError(f"Simulator: unexpected keyword(s) {sorted(unknown)}")
        if inputs is None:
            inputs = resolve_inputs(scenario, **resolve_kw)
        elif resolve_kw:
            raise TypeError("Simulator: give either inputs or the keywords that resolve them")
        self.sc = scenario
        self.inputs = inputs
        self.post_failure_s = float(post_failure_s)
        super().__init__(inputs.attachments, inputs.lock_stiffness, inputs.lock_capacity, scenario.run.dt,
                         int(nthread or os.environ.get("VISOR_MJ_THREADS", 1)))
        self.tables = inputs.tables
        self.fast_tables = inputs.fast_tables
        self.steady = inputs.steady
        self.transfer = inputs.transfer
        self.attachments = inputs.attachments
        self.hinge_capacity = inputs.hinge_capacity
        self.pressure = inputs.pressure
        self.bow = inputs.bow          # the wetted-bow coefficients (load_model "bow")
        self.flow = inputs.flow        # the relative-flow table (load_model "bow")
        self.speed = scenario.speed_mps
        self.mu = scenario.heading_rad
        self.bow_wave = scenario.bow_wave_total_m()
        self.calm_draught = float(L.trim_draught(L.X_B_HULL))
        self.horizontal = scenario.visor.horizontal_model
        self.chunk_n = max(1, int(round(chunk_s / self.dt)))
        self.fast_chunk = 16384
        #: Synthesis chunks that one fast-path block carries through the load chain (4 × 16,384
        #: samples: a quarter of the numpy calls a sample). The numbers are those of one chunk a
        #: block: the synthesis keeps its phase reference per chunk, the load chain is elementwise,
        #: and the per-encounter peaks and the lock split stream (``tests/test_sim.py``). A
        #: second-order sea keeps one chunk a block (its bound waves are summed per block).
        self.fast_block = 4
        self._raos = None                      # the RAO cache of :meth:`_transfer`

    @classmethod
    def from_scenario(cls, scenario: Scenario, **overrides) -> Simulator:
        """The simulator of ``scenario``: its files and settings resolved
        (:func:`visor_mj.sim.inputs.resolve_inputs`; keywords ``tables``, ``transfer``,
        ``attachments``, ``steady`` override them), the other keywords (``chunk_s``, ``nthread``,
        ``post_failure_s``) passed on to the constructor."""
        res = {k: overrides.pop(k) for k in _RESOLVE_KW if k in overrides}
        return cls(scenario, resolve_inputs(scenario, **res), **overrides)

    def for_scenario(self, scenario: Scenario) -> Simulator:
        """This prepared simulator for ``scenario``, which may differ from its own scenario only in
        the seeds, the run length and count, the name and the ``[output]`` settings: a shallow copy
        sharing the model, the tables and the RAO cache (no set-up; the same results, bit for bit,
        as a Simulator of ``scenario`` made afresh). Anything else differing is a one-line error."""
        if physics_key(scenario) != physics_key(self.sc):
            raise VisorInputError(f"scenario {scenario.name!r} differs from {self.sc.name!r} in more than "
                                  "its seeds, run length and outputs; make a Simulator of its own")
        new = _copy.copy(self)
        new.sc = scenario
        return new

    def warm_up(self):
        """Do the one-time lazy work of a first run now (load the hull offsets for the RAOs, import
        xarray and do its first-use work for the windows: :func:`visor_mj.parallel.warm_xarray`,
        read the package versions that each run records: :func:`visor_mj.provenance.versions`),
        so that worker processes forked or threads started afterwards inherit it."""
        from ..parallel import warm_xarray

        warm_xarray()
        versions()
        self._transfer(np.array([0.6]))
        return self

    # ------------------------------------------------------------------ waves and motions
    def components(self, run: int = 0, n: int | None = None):
        """The wave components of run ``run`` (seed ``sea.seeds[run]``): ``[sea]`` spectrum,
        discretisation and spreading (:func:`visor_mj.seastate.draw_sea`); ``n`` overrides
        the number of components."""
        from ..seastate import draw_sea
        s = self.sc.sea
        return draw_sea(replace(s, components=n) if n else s, self.sc.seed(run))

    def _transfer(self, omega, heading=None):
        """Heave (m/m) and pitch (rad/m) RAOs at the wave frequencies ``omega``.

        ``heading``: None (the scenario's heading μ, one call of :func:`visor_mj.strip.raos`), or
        one direction per component (short-crested seas): the components are grouped by
        distinct heading, one ``raos`` call per group. Strip-theory results are cached per
        Simulator by (heading, ω), so the deterministic frequencies of ``discretisation =
        "fine"`` are computed once for all runs, and each ``raos`` call per process
        (:func:`visor_mj.sim.inputs.shipped_hull_raos`: Simulators of the same ship, speed and
        heading share the RAOs of the same seeds). A user ``transfer`` callable takes ``(omega)``
        for the scenario's heading and must take ``(omega, heading_rad)`` for a short-crested sea
        (not cached)."""
        omega = np.asarray(omega, dtype=float)
        if heading is None and self.transfer is not None:
            return self.transfer(omega)

        def at(w, h):
            if self.transfer is None:
                sh = self.sc.ship
                return shipped_hull_raos(sh.sections, sh.strip_formulation, bool(sh.unified), float(self.speed),
                                         float(h), np.ascontiguousarray(w, dtype=float).tobytes())
            import inspect
            try:
                two = len(inspect.signature(self.transfer).parameters) >= 2
            except (TypeError, ValueError):
                two = True
            if not two:
                raise VisorInputError("a short-crested sea needs a transfer callable of (omega, heading_rad)")
            return self.transfer(w, h)

        cache = self._raos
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
        spread = comps.direction is not None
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
        if self.sc.ship.swell_up != "none":   # the surface disturbed by the hull (visor_mj.swellup)
            from ..swellup import simulation_eta
            coeffs["eta"] = A * simulation_eta(self.sc.ship.swell_up, comps.omega, self.mu if theta is None
                                               else theta, r3, r5, self.speed)
            coeffs["eta_incident"] = eta      # the wave encounters and eta_m stay those of the incident wave
        if self.flow is not None and self.sc.visor.orbital_flow:
            from ..bowload import flow_coefficients
            if not spread:
                coeffs.update(flow_coefficients(eta, comps.omega, self.mu))
            else:
                fl = flow_coefficients(eta, comps.omega, 0.0)   # u along each direction
                fl["u_x"] = fl["u_x"] * np.cos(theta)
                coeffs.update(fl)
        if int(self.sc.sea.order) == 2:
            from ..second_order import Coefficients, SecondOrderPoint
            coeffs = Coefficients(coeffs, second_order=SecondOrderPoint(eta, we, k, theta))
        return we, coeffs

    def kinematics(self, we, coeffs, t0: float, n: int, chunk: int | None = None, block: int = 1):
        """Kinematics chunks on t = t0 + j·dt: the linear channels of ``coeffs`` by
        :func:`visor_mj.seastate.synthesize` (``block`` of its chunks a yielded one), plus
        (``sea.order = 2``: one chunk a block) the second-order elevation triple of
        ``coeffs.second_order`` added to η at the visor (and to the incident wave, where
        ``[ship] swell_up`` makes η the disturbed surface)."""
        from ..seastate import synthesize
        so = getattr(coeffs, "second_order", None)
        for t, ch in synthesize(we, coeffs, self.dt, n, t0=t0, chunk=chunk or self.chunk_n,
                                block=block if so is None else 1):
            flow = (ch["u_x"][0], ch["w"][0]) if "u_x" in ch else None
            eta, inc = ch["eta"], ch.get("eta_incident")
            if so is not None and t.size:
                e2 = so.evaluate(float(t[0]), t.size, self.dt)
                eta = (eta[0] + e2[0], eta[1] + e2[1], eta[2] + e2[2])
                if inc is not None:
                    inc = (inc[0] + e2[0], inc[1] + e2[1], inc[2] + e2[2])
            yield Kinematics(t, eta, ch["heave"], ch["pitch"], flow, inc)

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

    # ------------------------------------------------------------------ per-step loop (open visor)
    def _step_loop(self, we, coeffs, t_start: float, n: int):
        """Per-step MuJoCo loop from t_start with the locks released (the visor free to open)
        (:meth:`visor_mj.sim.plant.Plant.step_loop` on this simulator's kinematics and loads)."""
        kin0 = next(self.kinematics(we, coeffs, t_start, 1, chunk=1))
        chunks = self.kinematics(we, coeffs, t_start, n, chunk=min(n, 4096))
        return self.step_loop(kin0, chunks, self.loads, t_start)

    # ------------------------------------------------------------------ channels
    def channels(self, kin: Kinematics, ld, f_locks, r: Reactions, m_open, theta, inertia=None, order=None):
        """The output channels (:func:`visor_mj.sim.observers.channels`; ``order``: only those, as
        one block); ``inertia`` defaults to that of the locked visor on the prescribed hull, −m a_COM."""
        if inertia is None:
            acx, acz = self.com_accel(kin)
            inertia = (-self.mass * acx, -self.mass * acz)
        return observers.channels(kin, ld, f_locks, r, m_open, theta, inertia, self.info.lock_names, order)

    def _chunk_channels(self, kins, method, active, events, order=None):
        """Channels for consecutive chunks. Returns (list of channel dicts, active, failure or None)."""
        lds = [self.loads(k) for k in kins]
        if method == "exact":
            reac = [r + (None,) for r in self.reactions_exact(kins, lds)]
        else:   # (its COM acceleration is the one of the channels' inertial force: computed once)
            reac = [r[:5] + (0.0, r[5]) for r in (self.reactions_and_accel(k, ld) for k, ld in zip(kins, lds))]
        out = []
        for k, ld, (Frx, Frz, mo, ct, st, th, acc) in zip(kins, lds, reac):
            f, active, res, i_fail = locks.split(self.info, Frx, Frz, mo, ct, st, active, k.t, events)
            locks.log_hinge_exceedance(res, i_fail, k.t, self.hinge_capacity, events)
            inertia = None if acc is None else (-self.mass * acc[0], -self.mass * acc[1])
            ch = self.channels(k, ld, f, res, mo, th, inertia, order)
            if i_fail is not None:
                out.append({c: np.asarray(v)[:i_fail] for c, v in ch.items()})
                return out, active, (k, ld, i_fail)
            out.append(ch)
        return out, active, None

    def run(self, run: int = 0, method: str | None = None, progress: bool = True, hours: float | None = None,
            components=None) -> RunResult:
        """Simulate one run (seed ``scenario.sea.seeds[run]``). See :func:`simulate`.

        The run uses one BLAS thread (:func:`visor_mj.parallel.single_blas_thread`: its matrix
        products are small, and on several threads OpenBLAS would change the last bits of the rows
        where the threads' blocks meet)."""
        with single_blas_thread():
            return self._run(run, method, progress, hours, components)

    def _run(self, run, method, progress, hours, components) -> RunResult:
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
        gen = self.kinematics(we, coeffs, 0.0, n_total, chunk=chunk, block=self.fast_block if method == "fast" else 1)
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
            out, active, failure = self._chunk_channels(kins, method, active, events, acc.names)
            for ch in out:
                self._feed(acc, ch, full)
            if bar is not None:
                bar.update(sum(k.t.size for k in kins))
            if failure is not None:
                k, ld, i0 = failure
                t_f = float(k.t[i0])
                n_post = min(int(round(self.post_failure_s / self.dt)), n_total - int(round(t_f / self.dt)))
                post = self._post_failure(we, coeffs, t_f, n_post, k, i0, method, active)
                lost_at = locks.hinge_failure(post, events, self.hinge_capacity)
                self._feed(acc, post, full)
                break
        if bar is not None:
            bar.close()
        maxima = acc.maxima()
        minima = acc.minima()
        ptimes = acc.peak_times()
        windows = self._windows(we, coeffs, maxima["fz_kN"], ptimes, method, n_total, post, names, events)
        meta = self._metadata(run, comps, method, hours, n_total, maxima, failure, lost_at, post)
        meta["wall_s"] = _time.perf_counter() - wall0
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

    def _metadata(self, run, comps, method, hours, n_total, maxima, failure, lost_at, post):
        """The metadata of a run (without ``wall_s``): scenario, seed, model, failure times."""
        return {
            "scenario": self.sc.to_dict(), "run": run, "seed": int(comps.seed) if comps.seed is not None else None,
            "method": method, "dt_s": self.dt, "hours": hours, "n_steps": n_total,
            "n_encounters": int(maxima["fz_kN"].size), "versions": versions(),
            "lock_stiffness_N_per_m": dict(zip(self.info.lock_names, self.info.lock_stiffness.tolist())),
            "lock_lever_m": dict(zip(self.info.lock_names, self.info.lock_lever.tolist())),
            "steady_force": getattr(self.steady, "source", str(self.steady)),
            "steady_coefficient": getattr(self.steady, "coefficient", None),
            "bow_wave_total_m": self.bow_wave, "horizontal_model": self.horizontal,
            "load_model": self.sc.visor.load_model, "impact": self.sc.visor.impact,
            "froude_krylov": self.sc.visor.froude_krylov, "swell_up": self.sc.ship.swell_up,
            "relative_flow_coefficient": None if self.flow is None else self.flow.coefficient,
            "hinge_hull_m": self.info.hinge_hull.tolist(),
            "lock_direction_hull": dict(zip(self.info.lock_names, self.info.lock_dir_hull.tolist())),
            "failed_at_s": None if failure is None else float(failure[0].t[failure[2]]),
            # with a hinge capacity: the time the swinging visor tore off its hinges (run ends there)
            "visor_lost_at_s": lost_at,
            # the run stops post_failure_s after the last lock fails (the visor is gone)
            "simulated_s": (n_total * self.dt if post is None
                            else float(post["time_s"][-1]) + self.dt),
        }

    def _channel_names(self):
        return observers.channel_names(self.sc.output)

    def _feed(self, acc, ch, full):
        observers.feed(acc, ch, full)

    def _split(self, kin, Fr_x, Fr_z, m_open, ct, st, active, t, events):
        """:func:`visor_mj.sim.locks.split` on this model (``kin`` is not used)."""
        return locks.split(self.info, Fr_x, Fr_z, m_open, ct, st, active, t, events)

    def _hinge_failure(self, post, events):
        """:func:`visor_mj.sim.locks.hinge_failure` at ``visor.hinge_capacity_kN``."""
        return locks.hinge_failure(post, events, self.hinge_capacity)

    def _post_failure(self, we, coeffs, t_f, n_post, k, i0, method, active):
        """All locks failed at t_f: per-step MuJoCo loop with the visor free to open."""
        rows = self._step_loop(we, coeffs, t_f, max(n_post, 1))
        flow = None if rows[0][0].flow is None else tuple(np.array([r[0].flow[j][0] for r in rows]) for j in range(2))
        kin = Kinematics(np.array([r[0].t[0] for r in rows]),
                         tuple(np.array([r[0].eta[j][0] for r in rows]) for j in range(3)),
                         tuple(np.array([r[0].heave[j][0] for r in rows]) for j in range(3)),
                         tuple(np.array([r[0].pitch[j][0] for r in rows]) for j in range(3)), flow,
                         None if rows[0][0].eta_incident is None else
                         tuple(np.array([r[0].eta_incident[j][0] for r in rows]) for j in range(3)))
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
        nwin = int(self.sc.output.windows_per_run)
        w = float(self.sc.output.window_s)
        nhalf = int(round(w / self.dt))
        chosen = observers.choose_windows(fz_peaks, ptimes, nwin, w, post)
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
        return observers.windows_dataset(wins, names, nhalf, w, self.dt, self.sc.name, post is not None)

    def _dataset(self, cols, names):
        return observers.series_dataset(cols, names)


_LAST: dict = {}


def _scenario_key(scenario: Scenario, *, seeds: bool, output: bool) -> str:
    """The scenario as a string, less its name, source, run length and count (and, when not
    asked for, its seeds and ``[output]``)."""
    d = scenario.to_dict()
    d["run"] = {k: v for k, v in d["run"].items() if k not in ("hours", "runs")}
    if not seeds:
        d["sea"] = {k: v for k, v in d["sea"].items() if k != "seeds"}
    for k in ("name", "source") + (() if output else ("output",)):
        d.pop(k, None)
    return repr(d)


def _sim_key(scenario: Scenario) -> str:
    return _scenario_key(scenario, seeds=True, output=True)


def physics_key(scenario: Scenario) -> str:
    """What a prepared :class:`Simulator` depends on: the scenario less its seeds, run length and
    count, name, source and ``[output]`` (:meth:`Simulator.for_scenario`)."""
    return _scenario_key(scenario, seeds=False, output=False)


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
        sim = Simulator.from_scenario(scenario, **kwargs)
    else:
        key = _sim_key(scenario)
        sim = _LAST.get(key)
        if sim is None:
            _LAST.clear()
            sim = _LAST[key] = Simulator.from_scenario(scenario)
        if run >= scenario.run.runs:
            raise VisorInputError(f"run must be in 0..{scenario.run.runs - 1}, got {run}")
    res = sim.run(run, method=method, progress=progress, **run_kw)
    res.metadata["scenario"] = scenario.to_dict()
    return res
