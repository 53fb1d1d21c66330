"""The failure sequence in MuJoCo: compliant locks, redistribution, the opening visor, hinges, ramp, contact (issue 17).

``[visor] lock_model = "compliant"`` (default ``"rigid"``: the model of :mod:`visor_mj.sim.simulate`,
unchanged bit for bit) runs a scenario as follows.

1. **Locked, far from capacity**: the rigid path of :class:`~visor_mj.sim.Simulator` (``fast`` or
   ``exact``), its static split f_i = k_i l_i M / Σ k l² over the intact locks. The locks are
   quasi-static there (the lock mode ω_L ≈ 190-260 rad/s against ≤ 30 rad/s for the 0.1 s impact
   rise: dynamic amplification 1/(1 − (30/ω_L)²) ≤ 3 %).
2. **A window around every failure event**: when the static force on a lock exceeds
   (1 − ``failure_margin``) of its capacity (or the hinge force per hinge that of its capacity),
   the run switches to the failure model (:mod:`visor_mj.sim.failure_model`) at the small time
   step ``failure_dt`` from ``PRE_S`` = 1 s before (started at the static deflection of the locks,
   so that it begins in equilibrium), stepped one step at a time in Python with mj_step1/mj_step2
   (the tension-only lock damping needs the step's own tendon velocities):

   * each lock a compliant tendon spring (force from MuJoCo's tendon length and velocity), failing
     when its force exceeds its capacity; the others take its share *dynamically*;
   * after the first failure the hydrodynamic load follows the visor's own pose every
     ``failure_load_dt`` (:mod:`visor_mj.sim.posed`: the moved visor's wetted panels and their
     relative flow; the momentum terms at the relative motion of the moved visor), vectorised numpy;
     as the visor opens its inside floods (:data:`FLOOD_ANGLE_DEG`);
   * the hinges (two connect equalities) fail when their force exceeds
     ``hinge_capacity_each_kN``; with both gone the visor is a free body (flooded shell: the
     pressure inside and outside its plating cancels, leaving the buoyancy of the steel), under
     gravity, the relative-flow load and contact with the hull's parts and the ramp;
   * the ramp (its own hinge and locks, the [ramp] table of the attachment data) can be forced
     open by the visor's ramp-housing lug.

   The window returns to the rigid path when no failure is under way: every intact lock
   statically below the trigger level for ``SETTLE_S`` = 1 s, both hinges intact, the visor shut.
   It does not return once every lock has failed: the run then ends ``post_failure_s`` after the
   last lock's failure, or ``POST_LOSS_S`` = 10 s (at most ``post_failure_s``) after the visor's loss.

Outputs: the standard channels at the run's dt (lock forces, reactions and the opening moment
from MuJoCo inside the windows), the event log in time order (locks, hinges, ramp locks, the
visor's loss: time, force, state) and :attr:`RunResult.failure`, an xarray Dataset of the windows
at ``RECORD_DT`` = 1 ms: each lock, hinge, ramp lock and the seat, the contact forces, the opening
angle, the ramp angle, the hydrodynamic load.

Opening moment in a window: while a lock or the seat holds, the moment they hold about the hinge
axis from their MuJoCo forces (the rigid model's opening moment, which is what its locks and
seat hold); once every lock has failed, the moment of the load, the weight and the hull-carried
inertia about the hinge axis at the visor's pose (as :mod:`visor_mj.sim.simulate` does after a
failure); NaN once the visor is lost.
"""
from __future__ import annotations

import math
import time as _time
from dataclasses import dataclass, replace

import mujoco
import numpy as np

from .. import loads as L
from ..errors import VisorInputError
from .failure_model import TENDON_LENGTH_M, build_failure_model
from .model import rot_up

__all__ = ["FailureSim", "drop_test", "run_compliant", "compliant_window", "failure_summary", "PRE_S", "SETTLE_S",
           "POST_LOSS_S", "RECORD_DT"]

PRE_S = 1.0
SETTLE_S = 1.0
#: once every visor lock has failed the lock mode is gone: after POST_SWITCH_S the failure model
#: steps at POST_DT (contact, time constant 5 ms, and the ramp locks, ~230 rad/s, need no less)
POST_DT = 1.0e-3
POST_SWITCH_S = 0.5
POST_LOSS_S = 10.0
RECORD_DT = 1.0e-3
#: the opened visor's inside floods as it opens (its back open to the sea): the flooded fraction
#: grows with the largest opening angle reached, from 0 at the seat to 1 at this angle, and stays
#: (the water inside does not leave when the visor falls back)
FLOOD_ANGLE_DEG = 5.0
RHO_STEEL = 7850.0
#: relative-flow coefficient of a free visor when the load model has none (load_model "valc106")
FREE_FLOW_CP = 1.0


def _rot_y_open(theta):
    """Rotation of the visor by θ about −y (positive = opening, bow up), as a matrix."""
    return rot_up(theta)


@dataclass
class _Wave:
    """The incident wave at any moving-frame x (for a free visor away from the visor station)."""

    we: np.ndarray
    kx: np.ndarray
    amp: np.ndarray
    omega: np.ndarray
    cos_mu: float

    def at(self, x, t):
        ph = np.exp(1j * (self.kx * x - self.we * t))
        a = self.amp * ph
        eta = float(np.real(a).sum())
        eta_t = float(np.real(-1j * self.we * a).sum())
        ux = float(np.real(self.omega * self.cos_mu * a).sum())
        w = float(np.real(-1j * self.omega * a).sum())
        return eta, eta_t, ux, w


class FailureSim:
    """The failure model of a :class:`~visor_mj.sim.Simulator`, stepped one step at a time.

    Parameters (defaults from the scenario's ``[visor]`` keys): ``dt`` (failure_dt), ``damping_ratio``
    (lock_damping_ratio), ``contact``, ``ramp`` (a :class:`visor_mj.ramp.RampData`, True: the
    attachment data's, False/None: none), ``hinge_capacity`` (N per hinge, None: never fails),
    ``load_dt`` (failure_load_dt).
    """

    def __init__(self, sim, *, dt=None, damping_ratio=None, contact=None, ramp=None, hinge_capacity="scenario",
                 load_dt=None, post_dt=None):
        v = sim.sc.visor
        self.sim = sim
        self.dt = float(v.failure_dt if dt is None else dt)
        self.post_dt = max(self.dt, float(POST_DT if post_dt is None else post_dt))
        self.load_dt = float(v.failure_load_dt if load_dt is None else load_dt)
        zeta = float(v.lock_damping_ratio if damping_ratio is None else damping_ratio)
        contact = bool(v.contact if contact is None else contact)
        if ramp is None:
            ramp = v.ramp
        if ramp is True:
            from ..ramp import load_ramp
            src = v.attachments if v.attachments not in ("auto", "valc106", "shipped") else None
            ramp = load_ramp(src)
        elif ramp is False:
            ramp = None
        if hinge_capacity == "scenario":
            hinge_capacity = None if v.hinge_capacity_each_kN is None else v.hinge_capacity_each_kN * 1e3
        self.hinge_capacity = hinge_capacity
        self.model, self.fi = build_failure_model(sim.info, sim.attachments.hinges, dt=self.dt, damping_ratio=zeta,
                                                  contact=contact, ramp=ramp, hinge_capacity=hinge_capacity)
        m = self.model
        self.data = mujoco.MjData(m)
        fi = self.fi
        self._k0 = m.tendon_stiffness.copy()
        self._lt = np.concatenate([fi.lock_tendons, fi.ramp_lock_tendons]).astype(int)
        self._lk = np.concatenate([fi.lock_stiffness, fi.ramp_lock_stiffness])
        self._lc = np.concatenate([fi.lock_damping, fi.ramp_lock_damping])
        self._lcap = np.concatenate([fi.lock_capacity, fi.ramp_lock_capacity])
        self._lnames = tuple(fi.lock_names) + tuple(fi.ramp_lock_names)
        self._nlock = len(fi.lock_names)

        def sites(t):
            a = int(m.tendon_adr[t])
            return [int(m.wrap_objid[a]), int(m.wrap_objid[a + 1])]
        self._sites = np.array([sites(t) for t in self._lt], int)
        self._seat_sites = np.array(sites(fi.seat_tendon), int)
        st = fi.seat_tendon
        self._jseat = (np.asarray(m.ten_J_colind[m.ten_J_rowadr[st]: m.ten_J_rowadr[st] + m.ten_J_rownnz[st]]),
                       int(m.ten_J_rowadr[st]))
        self.T_seat = 0.0
        # the sparse rows of the lock tendons' Jacobians (the structure is the model's)
        self._jrows = [(np.asarray(m.ten_J_colind[m.ten_J_rowadr[t]: m.ten_J_rowadr[t] + m.ten_J_rownnz[t]]),
                        int(m.ten_J_rowadr[t])) for t in self._lt]
        self._vid = fi.ids["visor"]
        self._sid = fi.ids["ship"]
        self._qv = fi.ids["visor_qpos"]
        self._dv = fi.ids["visor_dof"]
        self._arm = np.array([m.dof_armature[0], m.dof_armature[1]])
        inf = sim.info
        self._R0 = rot_up(inf.trim_rad)
        self._geom_visor = {int(g) for g in fi.visor_geoms}
        self._geom_hull = {int(g) for g in fi.hull_geoms}
        self._geom_ramp = {int(g) for g in fi.ramp_geoms}
        self._geom_lug = {int(g) for g in fi.lug_geoms}
        self._panels = None
        self.reset_state()

    # ------------------------------------------------------------------ state
    def reset_state(self):
        """Intact locks, hinges and ramp; the model's parameters as built."""
        m = self.model
        m.tendon_stiffness[:] = self._k0
        self.intact = np.ones(self._lt.size, bool)
        self.hinge_intact = np.ones(2, bool)
        self.data.eq_active[:] = 1
        self.events = []
        self.lost = False
        self.flooded = 0.0
        self._qc_prev = np.zeros(2)

    @property
    def lock_intact(self):
        return self.intact[: self._nlock]

    def set_intact(self, locks=None, ramp_locks=None):
        """Fail locks before a window (the intact flags of an earlier window or of the rigid path)."""
        if locks is not None:
            self.intact[: self._nlock] = np.asarray(locks, bool)
        if ramp_locks is not None:
            self.intact[self._nlock:] = np.asarray(ramp_locks, bool)
        self.model.tendon_stiffness[self._lt] = np.where(self.intact, self._lk, 0.0)

    def fail_lock(self, i, t=None, force=None, state="failed"):
        """Fail lock ``i`` (index into visor locks then ramp locks) from the next step on."""
        self.intact[i] = False
        self.model.tendon_stiffness[self._lt[i]] = 0.0
        kind = "lock" if i < self._nlock else "ramp_lock"
        self.events.append({"time_s": float(self.data.time if t is None else t), "lock": self._lnames[i],
                            "kind": kind, "state": state,
                            "force_kN": float("nan") if force is None else float(force) / 1e3})

    def fail_hinge(self, j, t=None, force=None):
        self.hinge_intact[j] = False
        self.data.eq_active[self.fi.hinge_eqs[j]] = 0
        self.events.append({"time_s": float(self.data.time if t is None else t),
                            "lock": f"hinge_{self.fi.hinge_names[j]}",
                            "kind": "hinge", "state": "failed",
                            "force_kN": float("nan") if force is None else float(force) / 1e3})
        if not self.hinge_intact.any():
            self.lost = True
            self.model.tendon_stiffness[self.fi.seat_tendon] = 0.0     # no seat once the visor has left
            self.events.append({"time_s": self.events[-1]["time_s"], "lock": "visor", "kind": "visor",
                                "state": "lost", "visor_lost": True, "force_kN": self.events[-1]["force_kN"]})

    def reset(self, t0, heave, pitch, theta0=0.0, theta_dot=0.0):
        """Hull at the prescribed state (position at t0, velocity at t0 − dt/2: midpoint stepping), the
        visor on its hinges at the opening angle θ0 (rad), carried by the hull, the ramp shut."""
        m, d = self.model, self.data
        inf = self.sim.info
        mujoco.mj_resetData(m, d)
        d.eq_active[:] = self.hinge_intact.astype(np.uint8)
        d.time = float(t0)
        h, h1, h2 = (float(x) for x in heave)
        p, p1, p2 = (float(x) for x in pitch)
        dt = float(m.opt.timestep)
        v3 = h1 - 0.5 * dt * h2
        v5 = p1 - 0.5 * dt * p2
        d.qpos[0], d.qpos[1] = h, p
        d.qvel[0], d.qvel[1] = v3, v5
        Rs = rot_up(p)
        x_ship = inf.ship_origin + np.array([0.0, 0.0, h])
        x_h = x_ship + Rs @ inf.hinge_ship
        Rv = Rs @ self._R0 @ _rot_y_open(theta0)
        q = np.zeros(4)
        mujoco.mju_mat2Quat(q, Rv.flatten())
        qa, da = self._qv, self._dv
        d.qpos[qa: qa + 3] = x_h
        d.qpos[qa + 3: qa + 7] = q
        w = np.array([0.0, -(v5 + theta_dot), 0.0])           # about −y: the ship's pitch rate + opening
        w_ship = np.array([0.0, -v5, 0.0])
        v_h = np.array([0.0, 0.0, v3]) + np.cross(w_ship, x_h - x_ship)
        d.qvel[da: da + 3] = v_h
        d.qvel[da + 3: da + 6] = Rv.T @ w
        mujoco.mj_forward(m, d)
        self._qc_prev = d.qfrc_constraint[:2].copy()

    def set_dt(self, dt, kin=None):
        """Change the time step; with ``kin`` (the kinematics now), the hull's velocity is moved to
        the new half step (midpoint stepping)."""
        self.model.opt.timestep = float(dt)
        if kin is not None:
            d = self.data
            d.qvel[0] = float(kin.heave[1][0]) - 0.5 * dt * float(kin.heave[2][0])
            d.qvel[1] = float(kin.pitch[1][0]) - 0.5 * dt * float(kin.pitch[2][0])

    # ------------------------------------------------------------------ one step
    def step(self, h2, p2, wrench, check=True):
        """One step: hull feed-forward (prescribed accelerations h2, p2), the visor's applied wrench
        (world [F; torque at the COM]), tension-only lock damping; then the failure checks."""
        m, d = self.model, self.data
        mujoco.mj_step1(m, d)
        L_ = d.ten_length[self._lt]
        v_ = d.ten_velocity[self._lt]
        s = L_ - TENDON_LENGTH_M
        k = np.where(self.intact, self._lk, 0.0)
        el = k * np.maximum(s, 0.0)
        T = np.where((s > 0.0) & self.intact, np.maximum(el + self._lc * v_, 0.0), 0.0)
        extra = T - el
        qa = np.zeros(m.nv)
        tj = d.ten_J
        for i, (cols, adr) in enumerate(self._jrows):
            if extra[i] != 0.0:
                qa[cols] -= extra[i] * tj[adr: adr + cols.size]
        # the seat: compression only, damped while compressed
        st = self.fi.seat_tendon
        sc_ = TENDON_LENGTH_M - float(d.ten_length[st])
        ks = float(m.tendon_stiffness[st])
        if sc_ > 0.0 and ks > 0.0:
            el_s = ks * sc_
            Ts = max(el_s - self.fi.seat_damping * float(d.ten_velocity[st]), 0.0)
            cols, adr = self._jseat
            qa[cols] += (Ts - el_s) * tj[adr: adr + cols.size]
        else:
            Ts = 0.0
        self.T_seat = Ts
        comp = d.qfrc_bias[:2] - d.qfrc_passive[:2] - self._qc_prev - qa[:2]
        qa[0] += self._arm[0] * h2 + comp[0]
        qa[1] += self._arm[1] * p2 + comp[1]
        d.qfrc_applied[:] = qa
        d.xfrc_applied[self._vid] = wrench
        self.T = T
        self.t_step = float(d.time)
        mujoco.mj_step2(m, d)
        self._qc_prev = d.qfrc_constraint[:2].copy()
        if not check:
            return
        over = np.flatnonzero(self.intact & (T > self._lcap))
        for i in over:
            self.fail_lock(int(i), self.t_step, T[i])
        if self.hinge_capacity is not None and self.hinge_intact.any():
            hf = self.hinge_forces()
            mag = np.linalg.norm(hf, axis=1)
            for j in np.flatnonzero(self.hinge_intact & (mag > self.hinge_capacity)):
                self.fail_hinge(int(j), self.t_step, mag[j])

    # ------------------------------------------------------------------ readers (after a step)
    def hinge_forces(self):
        """(2, 3) force of each hinge on the visor, world (N), from the connect equalities' efc rows."""
        d = self.data
        out = np.zeros((2, 3))
        if d.nefc == 0:
            return out
        typ = d.efc_type[: d.nefc]
        ids = d.efc_id[: d.nefc]
        f = d.efc_force[: d.nefc]
        for j, eq in enumerate(self.fi.hinge_eqs):
            rows = np.flatnonzero((typ == mujoco.mjtConstraint.mjCNSTR_EQUALITY) & (ids == eq))
            if rows.size == 3:
                out[j] = f[rows]
        return out

    def lock_vectors(self):
        """(n, 3) unit vectors from each lock's visor point to its hull point, world."""
        x = self.data.site_xpos
        v = x[self._sites[:, 1]] - x[self._sites[:, 0]]
        n = np.linalg.norm(v, axis=1)
        return v / np.where(n > 0, n, 1.0)[:, None]

    def lock_points(self):
        """(n, 3) each lock's point on the visor (or the ramp), world."""
        return self.data.site_xpos[self._sites[:, 0]].copy()

    def seat_force(self):
        """The seat's compressive force, N (of the last step)."""
        return float(self.T_seat)

    def seat_vector(self):
        x = self.data.site_xpos
        v = x[self._seat_sites[1]] - x[self._seat_sites[0]]
        return v / np.linalg.norm(v)

    def contact_forces(self):
        """Contact forces on the visor from the hull's parts and from the ramp (world, N, each (3,)),
        on the ramp from the visor and its lug, and the number of contacts."""
        m, d = self.model, self.data
        hull = np.zeros(3)
        ramp = np.zeros(3)
        f6 = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            g1, g2 = int(c.geom1), int(c.geom2)
            mujoco.mj_contactForce(m, d, i, f6)
            fw = np.asarray(c.frame).reshape(3, 3).T @ f6[:3]      # on geom2, world
            vis = self._geom_visor
            if g2 in vis or g2 in self._geom_lug:
                on_visor, other = fw, g1
            elif g1 in vis or g1 in self._geom_lug:
                on_visor, other = -fw, g2
            else:
                continue
            if other in self._geom_ramp:
                ramp += on_visor
            else:
                hull += on_visor
        return hull, ramp, int(d.ncon)

    def theta(self):
        """Opening angle (rad): the visor's rotation about −y relative to its closed pose on the hull."""
        d = self.data
        Rv = d.xmat[self._vid].reshape(3, 3)
        Rs = d.xmat[self._sid].reshape(3, 3)
        A = (Rs @ self._R0).T @ Rv
        return math.atan2(A[2, 0], A[0, 0])

    def relative_pose(self):
        """The visor relative to the hull, hull frame: (A, h', v_h' (x, z), ω about +y), where a hull-
        frame point P of the closed visor is now at h' + A (P − h), moving at v_h' + ω ŷ × (P' − h')."""
        d = self.data
        inf = self.sim.info
        Rs = d.xmat[self._sid].reshape(3, 3)
        Q = Rs @ self._R0
        Rv = d.xmat[self._vid].reshape(3, 3)
        A = Q.T @ Rv
        xs = d.xpos[self._sid]
        xv = d.xpos[self._vid]
        h_new = inf.cg_hull + Q.T @ (xv - xs)
        qv = d.qvel
        w_ship = np.array([0.0, -qv[1], 0.0])
        v_ship = np.array([0.0, 0.0, qv[0]])
        v_vis = qv[self._dv: self._dv + 3]
        w_vis = Rv @ qv[self._dv + 3: self._dv + 6]
        v_rel = Q.T @ (v_vis - v_ship - np.cross(w_ship, xv - xs))
        w_rel = Q.T @ (w_vis - w_ship)
        return A, h_new, np.array([v_rel[0], v_rel[2]]), float(w_rel[1])

    def com_state(self):
        """World COM position, velocity and acceleration of the visor (after a step)."""
        m, d = self.model, self.data
        v6 = np.zeros(6)
        a6 = np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, self._vid, v6, 0)
        mujoco.mj_rnePostConstraint(m, d)
        mujoco.mj_objectAcceleration(m, d, mujoco.mjtObj.mjOBJ_BODY, self._vid, a6, 0)
        # MuJoCo's accelerations count gravity as an upward acceleration of the world
        return d.xipos[self._vid].copy(), v6[3:].copy(), a6[3:] + m.opt.gravity, v6[:3].copy()

    def visor_energy(self):
        """Kinetic + gravitational potential energy of the visor alone, J (z from the world origin)."""
        m, d = self.model, self.data
        v6 = np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, self._vid, v6, 0)
        R = d.ximat[self._vid].reshape(3, 3)
        Iw = R @ np.diag(m.body_inertia[self._vid]) @ R.T
        mass = float(m.body_mass[self._vid])
        w, v = v6[:3], v6[3:]
        return 0.5 * mass * float(v @ v) + 0.5 * float(w @ Iw @ w) - mass * float(m.opt.gravity[2]) * float(
            d.xipos[self._vid, 2])

    # ------------------------------------------------------------------ loads on the moved visor
    def panels(self):
        if self._panels is None:
            from .posed import PosedPanels
            sc = self.sim.sc
            if sc.visor.mesh:
                from ..visor import validate_user_mesh
                mesh = validate_user_mesh(sc.visor.mesh)
            else:
                from ..visor import visor_mesh
                mesh = visor_mesh()
            self._panels = PosedPanels(mesh, self.sim.info.hinge_hull)
        return self._panels

    def posed_wrench(self, kin, wave=None):
        """The hydrodynamic load on the visor at its present pose (module docstring of
        :mod:`visor_mj.sim.posed`): returns (world wrench (6,) at the COM, load dict of scalars)."""
        sim, inf = self.sim, self.sim.info
        d = self.data
        pan = self.panels()
        v = sim.sc.visor
        fk = 1.0 if v.froude_krylov == "valc106" else 0.0
        rho, g = L.RHO, L.G
        com_w = d.xipos[self._vid].copy()
        if not self.lost:
            A, h_new, v_h, w_y = self.relative_pose()
            th = math.atan2(A[2, 0], A[0, 0])
            h = inf.hinge_hull
            ref = np.array([L.X_B_HULL, 0.0, sim.calm_draught + sim.bow_wave])
            ref_new = h_new + A @ (ref - h)
            dz = ref_new[2] - ref[2]
            r = ref_new - h_new
            dzt = v_h[1] - w_y * r[0]
            e = kin.eta
            kin_s = replace(kin, eta=(e[0] - dz, e[1] - dzt, e[2]))
            ld = sim.loads(kin_s)
            xr, _, _ = L.relative_motion(e, kin.heave, kin.pitch, L.X_B, sim.speed)
            level = float(L.visor_draught(xr, sim.calm_draught, sim.bow_wave)[0])
            wet = pan.wet(A, h_new, level)
            com_h = h_new + A @ (inf.com_hull - h)
            self.flooded = max(self.flooded, min(max(math.degrees(th), 0.0) / FLOOD_ANGLE_DEG, 1.0))
            phi = self.flooded
            fxa, fza, mya, wa = pan.pressure(wet, level, fk * float(e[0][0]), h_new, rho, g)
            steel = rho * g * inf.mass / RHO_STEEL * wa / pan.area          # the plating's own buoyancy
            fxa, fza = (1.0 - phi) * fxa, (1.0 - phi) * fza + phi * steel
            mya = (1.0 - phi) * mya - phi * (com_h[0] - h_new[0]) * steel
            groups = [(fxa, fza, mya, h_new)]
            # b: the momentum load at the relative motion of the moved visor, its point moved with it
            pb = h_new + A @ (np.array([float(ld["px_b"][0]), 0.0, float(ld["pz_b"][0])]) - h)
            fxb, fzb = float(ld["fx_b"][0]), float(ld["fz_b"][0])
            groups.append((fxb, fzb, (pb[2] - h_new[2]) * fxb - (pb[0] - h_new[0]) * fzb, h_new))
            fxc = fzc = 0.0
            if sim.flow is not None:
                ux, w = (0.0, 0.0) if kin.flow is None else (float(kin.flow[0][0]), float(kin.flow[1][0]))
                fxc, fzc, myc = pan.flow(wet, (ux - sim.speed, w), v_h, w_y, h_new, h_new,
                                         sim.flow.coefficient, rho)
                groups.append((fxc, fzc, myc, h_new))
            # forces as world vectors (the convention of Simulator._hydro_wrench), points to the world
            Rs = d.xmat[self._sid].reshape(3, 3)
            Q = Rs @ self._R0
            xs = d.xpos[self._sid]
            F = np.zeros(3)
            tau = 0.0
            for fx, fz, my, p0 in groups:
                pw = xs + Q @ (p0 - inf.cg_hull)
                rc = pw - com_w
                F += (fx, 0.0, fz)
                tau += my + rc[2] * fx - rc[0] * fz
            out = {"fx_a": fxa, "fz_a": fza, "fx_b": fxb, "fz_b": fzb, "fx_c": fxc, "fz_c": fzc,
                   "draught": level, "theta": th}
            for key in ("rel_motion", "rel_velocity", "rel_accel", "f_inertia", "f_radiation", "f_impact", "f_weight"):
                out[key] = float(ld[key][0])
            out["f_steady"] = fzc if sim.flow is not None else float(ld["f_steady"][0])
            out["f_hydrostatic"] = fza
            out["f_froude_krylov"] = 0.0
        else:
            # a free visor: world frame, the water level at its reference point, a flooded shell
            xmat = d.xmat[self._vid].reshape(3, 3)
            xv = d.xpos[self._vid]
            ref_w = xv + xmat @ (np.array([L.X_B_HULL, 0.0, 0.0]) - inf.hinge_hull)
            t = float(kin.t[0])
            if wave is not None:
                eta, _, ux, w = wave.at(ref_w[0], t)
            else:
                eta = float(kin.eta[0][0])
                ux, w = (0.0, 0.0) if kin.flow is None else (float(kin.flow[0][0]), float(kin.flow[1][0]))
            level = eta + sim.bow_wave
            wet = pan.wet(xmat, xv, level)
            _, _, _, wa = pan.pressure(wet, level, 0.0, com_w, rho, g)
            fza = rho * g * inf.mass / RHO_STEEL * wa / pan.area
            v6 = np.zeros(6)
            mujoco.mj_objectVelocity(self.model, d, mujoco.mjtObj.mjOBJ_XBODY, self._vid, v6, 0)
            cp = sim.flow.coefficient if sim.flow is not None else FREE_FLOW_CP
            fxc, fzc, myc = pan.flow(wet, (ux - sim.speed, w), (v6[3], v6[5]), v6[1], xv, com_w, cp, rho)
            F = np.array([fxc, 0.0, fza + fzc])
            tau = myc
            th = self.theta()
            out = {"fx_a": 0.0, "fz_a": fza, "fx_b": 0.0, "fz_b": 0.0, "fx_c": fxc, "fz_c": fzc, "draught": level,
                   "theta": th, "rel_motion": float("nan"), "rel_velocity": float("nan"), "rel_accel": float("nan"),
                   "f_inertia": 0.0, "f_radiation": 0.0, "f_impact": 0.0, "f_weight": -inf.mass * g,
                   "f_steady": fzc, "f_hydrostatic": fza, "f_froude_krylov": 0.0}
        out["fx"] = float(F[0])
        out["fz_hydro"] = float(F[2])
        out["fz"] = out["fz_hydro"] + out["f_weight"] + out["f_inertia"]
        return np.array([F[0], 0.0, F[2], 0.0, tau, 0.0]), out

    def opening_moment_formula(self, kin_j, F, tau_c):
        """Moment about the hinge axis (−y, N m) of the load (world force F at the COM and torque
        tau_c about +y), the weight and the hull-carried inertia, at the visor's present pose."""
        d = self.data
        inf = self.sim.info
        xs = d.xpos[self._sid]
        com = d.xipos[self._vid]
        hinge_w = xs + d.xmat[self._sid].reshape(3, 3) @ inf.hinge_ship
        r = com - hinge_w
        rs = com - xs
        w, a = float(kin_j.pitch[1][0]), float(kin_j.pitch[2][0])
        acx = -a * rs[2] - w * w * rs[0]
        acz = float(kin_j.heave[2][0]) + a * rs[0] - w * w * rs[2]
        mass = inf.mass
        fx = F[0] - mass * acx
        fz = F[2] - mass * G_ - mass * acz
        # about −y: r_x F_z − r_z F_x; the torque about +y counts negative
        return r[0] * fz - r[2] * fx - tau_c - self.sim.iyy * a


G_ = L.G


def drop_test(sim, height_m: float = 0.3, steps: int = 6000, dt: float = 1e-4):
    """The visor, free of its hinges and locks, dropped ``height_m`` onto the forepeak deck.

    No water, contact on, no ramp; ``steps`` steps of ``dt``. Returns ``(fs, v, contact, n_contact)``:
    the :class:`FailureSim`, the COM velocity (steps + 1, 3) m/s at the step ends, the contact force
    on the visor (steps, 3) N and the number of contacts per step. The check of the momentum
    balance (``scripts/failure_checks.py``, ``tests/test_failure.py``)."""
    fs = FailureSim(sim, contact=True, ramp=False, dt=dt)
    fs.set_intact(np.zeros(3, bool))
    fs.reset(0.0, (0, 0, 0), (0, 0, 0))
    fs.fail_hinge(0, 0.0)
    fs.fail_hinge(1, 0.0)
    d, m = fs.data, fs.model
    d.qpos[fs._qv + 2] += height_m
    mujoco.mj_forward(m, d)
    v6 = np.zeros(6)

    def v_com():
        mujoco.mj_fwdPosition(m, d)
        mujoco.mj_fwdVelocity(m, d)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, fs._vid, v6, 0)
        return v6[3:].copy()

    v = [v_com()]
    fc, nc = [], []
    for _ in range(steps):
        fs.step(0.0, 0.0, np.zeros(6), check=False)
        hc, _, n = fs.contact_forces()
        fc.append(hc)
        nc.append(n)
        v.append(v_com())
    return fs, np.array(v), np.array(fc), np.array(nc)


def _kin_block(sim, we, coeffs, t0, n, dt):
    """Kinematics at the fine step (the same synthesis as Simulator.kinematics, at dt)."""
    from ..seastate import synthesize
    from .simulate import Kinematics

    ts, chans = [], {}
    for t, ch in synthesize(we, coeffs, dt, n, t0=t0, chunk=n):
        ts.append(t)
        for k, v in ch.items():
            chans.setdefault(k, []).append(v)
    cat = {k: tuple(np.concatenate([c[i] for c in v]) for i in range(3)) for k, v in chans.items()}
    flow = (cat["u_x"][0], cat["w"][0]) if "u_x" in cat else None
    return Kinematics(np.concatenate(ts), cat["eta"], cat["heave"], cat["pitch"], flow)


def _wave_from(sim, comps):
    from ..seastate import encounter_frequency

    k = comps.omega ** 2 / L.G
    we = encounter_frequency(comps.omega, sim.speed, sim.mu)
    return _Wave(we=np.asarray(we, float), kx=np.asarray(k * math.cos(sim.mu), float),
                 amp=np.asarray(comps.complex_amplitude), omega=np.asarray(comps.omega, float),
                 cos_mu=math.cos(sim.mu))


class _Window:
    """One window of the failure model on a run's waves (see the module docstring)."""

    def __init__(self, fs: FailureSim, we, coeffs, wave, t_start, t_trig, t_end, margin, post_failure_s,
                 stay=False):
        self.stay = stay
        self.fs, self.we, self.coeffs, self.wave = fs, we, coeffs, wave
        self.t_start, self.t_trig, self.t_end = t_start, t_trig, t_end
        self.margin = margin
        self.post_failure_s = post_failure_s

    def run(self):
        fs, sim = self.fs, self.fs.sim
        inf = sim.info
        first = None        # time of the first failure event in this window
        coarse, rec = [], []
        ld_cur, wrench_cur = None, None
        last_event_t = -np.inf
        calm_since = None
        ended = "end"
        t_lock_all = None
        t_lost = None
        ev0 = len(fs.events)
        kin0 = _kin_block(sim, self.we, self.coeffs, self.t_start, 1, fs.dt)
        ld0 = sim.loads(kin0)
        _, _, m0, _, _ = sim.reactions_fast(kin0, ld0)
        K = float(np.sum(fs.fi.lock_stiffness * inf.lock_lever ** 2 * fs.lock_intact))
        th0 = max(float(m0[0]), 0.0) / K if K > 0 else 0.0
        fs.set_dt(fs.dt)
        fs.reset(self.t_start, tuple(a[0] for a in kin0.heave), tuple(a[0] for a in kin0.pitch), th0)
        capl = fs.fi.lock_capacity
        n_coarse_left = int(round((self.t_end - self.t_start) / sim.dt))
        t_r, dt_r = self.t_start, fs.dt
        stop = False
        while not stop and n_coarse_left > 0:
            # one time-step regime: the fine step while a lock can fail, post_dt once they all have
            nd = max(1, int(round(sim.dt / dt_r)))
            nl = max(1, int(round(fs.load_dt / dt_r)))
            nr = max(1, int(round(RECORD_DT / dt_r)))
            n_regime = n_coarse_left * nd
            blk = nd * max(1, int(round(1.0 / sim.dt)))
            done = 0
            switch_at = None
            while done < n_regime and not stop and switch_at is None:
                n = min(blk, n_regime - done)
                kb = _kin_block(sim, self.we, self.coeffs, t_r + done * dt_r, n, dt_r)
                ldb = sim.loads(kb)
                Fx, Fz, _, m_c, _ = sim._hydro_wrench(kb, ldb)
                _, _, m_st, _, _ = sim.reactions_fast(kb, ldb)
                for j in range(n):
                    jj = done + j
                    t = float(kb.t[j])
                    if (jj % nd == 0 and jj > 0 and t_lock_all is not None and dt_r < fs.post_dt
                            and t >= t_lock_all + POST_SWITCH_S):
                        switch_at = (jj, t, kb.sample(j))
                        break
                    posed = first is not None
                    if posed:
                        if jj % nl == 0 or ld_cur is None:
                            wrench_cur, ld_cur = fs.posed_wrench(kb.sample(j), self.wave)
                        wr = wrench_cur
                    else:
                        wr = np.array([Fx[j], 0.0, Fz[j], 0.0, -m_c[j], 0.0])
                    nev = len(fs.events)
                    fs.step(float(kb.heave[2][j]), float(kb.pitch[2][j]), wr)
                    if len(fs.events) > nev:
                        last_event_t = t
                        if first is None:
                            first = t
                        if t_lock_all is None and not fs.lock_intact.any():
                            t_lock_all = t
                        if t_lost is None and fs.lost:
                            t_lost = t
                    if jj % nr == 0:
                        rec.append(self._record(t, wr, ld_cur if posed else None))
                    if jj % nd == 0 and t >= self.t_trig - 0.5 * sim.dt:
                        coarse.append(self._coarse(kb.sample(j), ldb, j, wr, ld_cur if posed else None))
                        # the end conditions, on the coarse grid
                        if t_lost is not None and t >= t_lost + min(POST_LOSS_S, self.post_failure_s):
                            ended, stop = "lost", True
                        elif t_lock_all is not None and t >= t_lock_all + self.post_failure_s:
                            ended, stop = "post", True
                        elif t_lock_all is None and fs.hinge_intact.all() and not fs.lost and not self.stay:
                            act = fs.lock_intact
                            kl = inf.lock_stiffness * inf.lock_lever * act
                            Ka = float(np.sum(kl * inf.lock_lever))
                            fst = max(float(m_st[j]), 0.0) * kl / Ka
                            hot = bool(np.any(fst > (1.0 - self.margin) * capl * act))
                            if fs.hinge_capacity is not None:
                                hm = np.linalg.norm(fs.hinge_forces(), axis=1)
                                hot = hot or bool(np.any(hm > (1.0 - self.margin) * fs.hinge_capacity))
                            shut = abs(fs.theta()) < 1e-3
                            if hot or not shut:
                                calm_since = None
                            elif calm_since is None:
                                calm_since = t
                            if (calm_since is not None and t - calm_since >= SETTLE_S
                                    and t - last_event_t >= SETTLE_S and t >= self.t_trig + SETTLE_S):
                                ended, stop = "settled", True
                    if stop:
                        break
                if switch_at is None:
                    done += j + 1
            n_used = (switch_at[0] if switch_at is not None else done) // nd
            n_coarse_left -= n_used
            if switch_at is not None and not stop:
                _, t_r, ks = switch_at
                dt_r = fs.post_dt
                fs.set_dt(dt_r, ks)
        self.ended = ended
        self.t_stop = float(fs.t_step)
        self.coarse = coarse
        self.record = rec
        self.new_events = fs.events[ev0:]
        return self

    def _reactions(self):
        fs = self.fs
        T = fs.T[: fs._nlock]
        U = fs.lock_vectors()[: fs._nlock]
        FL = (T[:, None] * U).sum(axis=0)
        hf = fs.hinge_forces().sum(axis=0)
        seat = fs.seat_force()
        sv = fs.seat_vector()
        seat_on_visor = -seat * sv
        return T, U, FL, hf, seat, seat_on_visor

    def _held_moment(self, T, U, seat, sv):
        """Moment about the hinge axis (−y) that the locks and the seat hold: −Σ r × F·(−ŷ)."""
        fs = self.fs
        d = fs.data
        inf = fs.sim.info
        hinge_w = d.xpos[fs._sid] + d.xmat[fs._sid].reshape(3, 3) @ inf.hinge_ship
        m = 0.0
        pts = fs.lock_points()[: fs._nlock]
        for i in range(fs._nlock):
            p = pts[i] - hinge_w
            F = T[i] * U[i]
            m += p[2] * F[0] - p[0] * F[2]
        p = d.site_xpos[fs._seat_sites[0]] - hinge_w
        F = -seat * sv
        m += p[2] * F[0] - p[0] * F[2]
        return m

    def _coarse(self, kj, ldb, j, wr, ld_post):
        """One sample of the standard channels."""
        from .simulate import Reactions

        fs, sim = self.fs, self.fs.sim
        T, U, FL, hf, seat, sov = self._reactions()
        if ld_post is None:
            ld = {k: (v[j: j + 1] if np.ndim(v) and np.size(v) == ldb["fz"].size else v) for k, v in ldb.items()}
        else:
            ld = {k: np.array([v]) for k, v in ld_post.items()}
        th = fs.theta()
        if fs.lock_intact.any() or (seat > 0 and not fs.lost):
            mo = self._held_moment(T, U, seat, fs.seat_vector())
        elif fs.lost:
            mo = float("nan")
        else:
            mo = fs.opening_moment_formula(kj, wr[:3], wr[4])
        _, _, a_com, _ = fs.com_state()
        mass = sim.info.mass
        r = Reactions(np.array([hf[0]]), np.array([hf[2]]), np.array([seat]), np.array([FL[0]]), np.array([FL[2]]),
                      np.array([-sov[0]]), np.array([-sov[2]]))
        f = T[None, :]
        return sim.channels(kj, ld, f, r, np.array([mo]), np.array([th]),
                            (np.array([-mass * a_com[0]]), np.array([-mass * a_com[2]])))

    def _record(self, t, wr, ld_post):
        fs = self.fs
        d = fs.data
        hf = fs.hinge_forces()
        hull_c, ramp_c, ncon = fs.contact_forces() if fs.fi.contact else (np.zeros(3), np.zeros(3), 0)
        row = {"time_s": t, "opening_angle_deg": math.degrees(fs.theta()), "seat_kN": fs.seat_force() / 1e3,
               "contact_hull_fx_kN": hull_c[0] / 1e3, "contact_hull_fz_kN": hull_c[2] / 1e3,
               "contact_ramp_fx_kN": ramp_c[0] / 1e3, "contact_ramp_fz_kN": ramp_c[2] / 1e3, "n_contacts": ncon,
               "hydro_fx_kN": wr[0] / 1e3, "hydro_fz_kN": wr[2] / 1e3,
               "visor_com_x_m": float(d.xipos[fs._vid, 0]), "visor_com_z_m": float(d.xipos[fs._vid, 2]),
               "posed_load": int(ld_post is not None), "visor_lost": int(fs.lost)}
        for i, n in enumerate(fs._lnames):
            row[f"lock_{n}_kN"] = fs.T[i] / 1e3
            row[f"lock_{n}_intact"] = int(fs.intact[i])
        for j, n in enumerate(fs.fi.hinge_names):
            row[f"hinge_{n}_fx_kN"] = hf[j, 0] / 1e3
            row[f"hinge_{n}_fz_kN"] = hf[j, 2] / 1e3
            row[f"hinge_{n}_kN"] = float(np.linalg.norm(hf[j])) / 1e3
            row[f"hinge_{n}_intact"] = int(fs.hinge_intact[j])
        if fs.fi.ramp is not None:
            row["ramp_angle_deg"] = math.degrees(float(d.qpos[fs.fi.ids["ramp_qpos"]]))
            row["ramp_seat_kN"] = float(d.sensordata[fs.fi.ids["ramp_seat_sensor"]]) / 1e3
        return row


def _dataset(records, attrs):
    import xarray as xr

    if not records:
        return None
    keys = list(records[0])
    cols = {k: np.array([r.get(k, np.nan) for r in records], float) for k in keys}
    ds = xr.Dataset({k: ("time", v) for k, v in cols.items() if k != "time_s"},
                    coords={"time_s": ("time", cols["time_s"])})
    ds.attrs.update(attrs)
    return ds


def run_compliant(sim, run=0, method=None, progress=True, hours=None, components=None):
    """:meth:`Simulator.run` with ``lock_model = "compliant"`` (module docstring). Same outputs, plus
    ``RunResult.failure`` (the windows at 1 ms) and events with ``kind`` and ``state``."""
    from .simulate import RunResult, _Peaks, _versions

    sc = sim.sc
    v = sc.visor
    method = method or sc.run.method
    if method not in ("fast", "exact"):
        raise VisorInputError(f"method must be 'fast' or 'exact', got {method!r}")
    wall0 = _time.perf_counter()
    comps = components if components is not None else sim.components(run)
    we, coeffs = sim.coefficients(comps)
    wave = _wave_from(sim, comps)
    hours = sc.run.hours if hours is None else hours
    n_total = int(round(hours * 3600.0 / sim.dt))
    t_end = n_total * sim.dt
    names = sim._channel_names()
    acc = _Peaks(["fz_kN"] + [c for c in names if c != "fz_kN"])
    full = [] if sc.output.full_series else None
    fs = getattr(sim, "_failure_sim", None)
    if fs is None:
        fs = sim._failure_sim = FailureSim(sim)
    fs.reset_state()
    events = fs.events
    margin = float(v.failure_margin)
    inf = sim.info
    cap0 = inf.lock_capacity.copy()
    hcap = fs.hinge_capacity
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=n_total, unit="step", unit_scale=True, desc=f"{sc.name} run {run} ({method}, compliant)",
                   leave=False)
    chunk = sim.chunk_n if method == "exact" else sim.fast_chunk
    batch = 10 if method == "exact" else 1
    i_cur = 0
    windows_done = []
    post = None
    fine_wall = 0.0
    fine_sim_s = 0.0
    finished = False
    lock_failure = bool(v.lock_failure)
    while i_cur < n_total and not finished:
        gen = sim.kinematics(we, coeffs, i_cur * sim.dt, n_total - i_cur, chunk=chunk)
        trig = None
        for_end = False
        while trig is None:
            kins = []
            for _ in range(batch):
                try:
                    kins.append(next(gen))
                except StopIteration:
                    for_end = True
                    break
            if not kins:
                break
            ev = []
            if lock_failure:
                inf.lock_capacity[:] = cap0 * (1.0 - margin)
            try:
                out, _, _ = sim._chunk_channels(kins, method, fs.lock_intact.copy(), ev)
            finally:
                inf.lock_capacity[:] = cap0
            t_tr = min((e["time_s"] for e in ev if e["lock"] != "hinge"), default=None)
            if lock_failure and hcap is not None:
                for ch in out:
                    hm = 0.5 * np.hypot(ch["hinge_fx_kN"], ch["hinge_fz_kN"]) * 1e3
                    hot = np.flatnonzero(hm > (1.0 - margin) * hcap)
                    if hot.size:
                        th_ = float(ch["time_s"][hot[0]])
                        t_tr = th_ if t_tr is None else min(t_tr, th_)
                        break
            if not lock_failure:
                t_tr = None
            for ch in out:
                if t_tr is not None:
                    keep = np.asarray(ch["time_s"]) < t_tr - 0.5 * sim.dt
                    ch = {c: np.asarray(x)[keep] for c, x in ch.items()}
                if np.size(ch["time_s"]):
                    sim._feed(acc, ch, full)
                    if bar is not None:
                        bar.update(int(np.size(ch["time_s"])))
            if t_tr is not None:
                trig = t_tr
            if for_end:
                break
        if trig is None:
            break
        # the window around the event
        i_trig = int(round(trig / sim.dt))
        t_start = max(0.0, (i_trig - int(round(PRE_S / sim.dt))) * sim.dt)
        w0 = _time.perf_counter()
        win = _Window(fs, we, coeffs, wave, t_start, i_trig * sim.dt, t_end, margin, sim.post_failure_s).run()
        fine_wall += _time.perf_counter() - w0
        fine_sim_s += win.t_stop - t_start
        if win.coarse:
            cols = {c: np.concatenate([np.atleast_1d(r[c]) for r in win.coarse]) for c in win.coarse[0]}
            sim._feed(acc, cols, full)
            if bar is not None:
                bar.update(len(win.coarse))
        windows_done.append(win)
        i_cur = int(round(win.t_stop / sim.dt)) + 1
        if win.ended in ("lost", "post"):
            finished = True
            post = cols if win.coarse else None
        elif win.ended == "end":
            finished = True
    if bar is not None:
        bar.close()
    events.sort(key=lambda e: e["time_s"])
    maxima, minima, ptimes = acc.maxima(), acc.minima(), acc.peak_times()
    windows = sim._windows(we, coeffs, maxima["fz_kN"], ptimes, method, n_total, post, names, events)
    lock_ev = [e for e in events if e.get("kind") == "lock"]
    t_all = None
    if lock_ev and len({e["lock"] for e in lock_ev}) == len(inf.lock_names):
        t_all = max(e["time_s"] for e in lock_ev)
    lost = [e for e in events if e.get("visor_lost")]
    last = windows_done[-1] if windows_done else None
    meta = {
        "scenario": sc.to_dict(), "run": run, "seed": int(comps.seed) if comps.seed is not None else None,
        "method": method, "lock_model": "compliant", "dt_s": sim.dt, "failure_dt_s": fs.dt,
        "failure_load_dt_s": fs.load_dt, "lock_damping_ratio": fs.fi.damping_ratio,
        "lock_mode_rad_s": fs.fi.lock_mode_rad_s, "hours": hours, "n_steps": n_total,
        "n_encounters": int(maxima["fz_kN"].size), "versions": _versions(),
        "lock_stiffness_N_per_m": dict(zip(inf.lock_names, inf.lock_stiffness.tolist())),
        "lock_damping_N_s_per_m": dict(zip(inf.lock_names, fs.fi.lock_damping.tolist())),
        "lock_lever_m": dict(zip(inf.lock_names, inf.lock_lever.tolist())),
        "hinge_capacity_each_kN": None if hcap is None else hcap / 1e3,
        "load_model": v.load_model, "contact": fs.fi.contact, "ramp": fs.fi.ramp is not None,
        "first_failure_s": lock_ev[0]["time_s"] if lock_ev else None,
        "failed_at_s": t_all, "visor_lost_at_s": lost[0]["time_s"] if lost else None,
        "failure_windows": [(w.t_start, w.t_stop, w.ended) for w in windows_done],
        "simulated_s": (t_end if last is None or last.ended in ("settled",) else last.t_stop + sim.dt),
        "failure_wall_s": fine_wall, "failure_simulated_s": fine_sim_s,
        "wall_s": _time.perf_counter() - wall0,
    }
    if last is not None and last.ended == "end":
        meta["simulated_s"] = t_end
    recs = [r for w in windows_done for r in w.record]
    failure = _dataset(recs, {"title": "visor-mj failure windows (failure model, 1 ms)", "record_dt_s": RECORD_DT,
                              "failure_dt_s": fs.dt, "run": int(run)})
    series = None
    if full is not None:
        series = sim._dataset({c: np.concatenate([f[c] for f in full]) for c in names}, names)
    for ds in (windows, series, failure):
        if ds is not None:
            ds.attrs["run"] = int(run)
            if meta["seed"] is not None:
                ds.attrs["seed"] = meta["seed"]
    return RunResult(peaks=maxima, minima=minima, peak_times_s=ptimes, windows=windows, events=list(events),
                     metadata=meta, series=series, at_fz_peak=acc.at_max(), failure=failure)


def compliant_window(sim, run, t0, t1, components=None, fail=False, fs=None):
    """The compliant model on the waves of run ``run`` from ``t0`` to ``t1`` (s), started at the
    static deflection of the locks and kept to the end (no return to the rigid path). With
    ``fail=False`` the locks and hinges never fail. Returns (standard channels (dict of arrays) from
    ``t0 + PRE_S`` on, the 1 ms record as a Dataset, the :class:`FailureSim`)."""
    comps = components if components is not None else sim.components(run)
    we, coeffs = sim.coefficients(comps)
    if fs is None:
        fs = FailureSim(sim)
    fs.reset_state()
    cap, hcap = fs._lcap.copy(), fs.hinge_capacity
    if not fail:
        fs._lcap[:] = np.inf
        fs.hinge_capacity = None
    try:
        win = _Window(fs, we, coeffs, _wave_from(sim, comps), t0, t0 + PRE_S, t1, 0.0, np.inf, stay=True).run()
    finally:
        fs._lcap[:] = cap
        fs.hinge_capacity = hcap
    cols = {c: np.concatenate([np.atleast_1d(r[c]) for r in win.coarse]) for c in win.coarse[0]}
    return cols, _dataset(win.record, {"record_dt_s": RECORD_DT}), fs


def failure_summary(results) -> dict:
    """Over runs (seeds): the time to the first lock failure, the order of the failures, and the
    time from the first failure to the visor's loss. ``results``: RunResults of the compliant model."""
    rows = []
    for r in results:
        ev = r.events
        locks = [e for e in ev if e.get("kind") == "lock"]
        lost = [e for e in ev if e.get("visor_lost")]
        t1 = locks[0]["time_s"] if locks else None
        order = " > ".join(e["lock"] for e in ev if e.get("kind") in ("lock", "hinge", "ramp_lock"))
        rows.append({"seed": r.metadata.get("seed"), "first_failure_s": t1,
                     "first_lock": locks[0]["lock"] if locks else None, "order": order or "(none)",
                     "lost_after_s": (lost[0]["time_s"] - t1) if (lost and t1 is not None) else None,
                     "simulated_s": r.metadata.get("simulated_s")})

    def stats(vals):
        x = np.array([v for v in vals if v is not None], float)
        if x.size == 0:
            return {"n": 0}
        return {"n": int(x.size), "min": float(x.min()), "median": float(np.median(x)), "mean": float(x.mean()),
                "max": float(x.max())}

    orders = {}
    for r in rows:
        orders[r["order"]] = orders.get(r["order"], 0) + 1
    return {"runs": rows, "n_runs": len(rows),
            "time_to_first_failure_s": stats([r["first_failure_s"] for r in rows]),
            "n_without_failure": sum(r["first_failure_s"] is None for r in rows),
            "first_to_loss_s": stats([r["lost_after_s"] for r in rows]),
            "n_lost": sum(r["lost_after_s"] is not None for r in rows),
            "orders": dict(sorted(orders.items(), key=lambda kv: -kv[1]))}
