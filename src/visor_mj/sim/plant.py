"""The plant: the MuJoCo models of hull and visor, and the reactions of the locked visor on them.

This module owns :class:`Plant`: the hinged model and its locked variant
(:func:`visor_mj.sim.model.build_model`, ``rigid=True``), their compiled constants (the visor's
static weight on the hull DOFs, ids, sensor addresses, state sizes), the hydrodynamic wrench at
hinge and COM (:meth:`Plant._hydro_wrench`), the reactions in closed form (:meth:`Plant.reactions_fast`,
Newton-Euler of the visor carried by the prescribed hull) and by ``mujoco.rollout`` of the locked
variant (:meth:`Plant.reactions_exact`), and the per-step MuJoCo loop of the open visor
(:meth:`Plant.step_loop`). :class:`visor_mj.sim.simulate.Simulator` is a plant with waves, loads
and observers.
"""
from __future__ import annotations

import math

import mujoco
import numpy as np

from ..loads import G
from .model import ModelInfo, build_model
from .records import Kinematics

__all__ = ["Plant"]


class Plant:
    """The hinged and locked MuJoCo models of one attachment set, and their reactions.

    Parameters
    ----------
    attachments : :class:`visor_mj.visor.VisorAttachments`.
    lock_stiffness : dict lock -> N/m, or None (the model's default).
    lock_capacity : dict lock -> N (``np.inf``: no failure).
    dt : time step, s.  nthread : threads of ``mujoco.rollout``.
    """

    def __init__(self, attachments, lock_stiffness, lock_capacity, dt: float, nthread: int):
        self.dt = float(dt)
        self.nthread = int(nthread)
        self.model, self.info, self.spec = build_model(attachments, lock_stiffness=lock_stiffness,
                                                       lock_capacity=lock_capacity, dt=self.dt, visual=False)
        self.info: ModelInfo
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
        self.model_locked, self.info_locked, _ = build_model(attachments, lock_stiffness=lock_stiffness,
                                                             lock_capacity=lock_capacity, dt=self.dt, visual=False,
                                                             rigid=True)
        ml = self.model_locked
        d = mujoco.MjData(ml)
        mujoco.mj_forward(ml, d)
        self._bias0_locked = d.qfrc_bias[:2].copy()
        self._sa_locked = self.info_locked.sensor_adr
        self._nstate_locked = mujoco.mj_stateSize(ml, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        self._ncontrol_locked = mujoco.mj_stateSize(ml, self._cspec)

    # ------------------------------------------------------------------ geometry helpers
    def _world(self, psi_c, psi_s, p_rel):
        """Rotate hull-frame vectors (…, 3) (x, z used) by the bow-up angle psi: returns (x, z)."""
        x, z = p_rel
        return x * psi_c - z * psi_s, x * psi_s + z * psi_c

    def _hydro_wrench(self, kin, ld, theta=0.0, com=True):
        """World force (Fx, Fz) and moment about −y at the hinge (N m) of the hydrodynamic load,
        and the moment about −y at the COM (None where ``com`` is false: not computed)."""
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
        m_c = m_h - (cx * Fz - cz * Fx) if com else None  # about the COM: M_c = M_h − (c − h) × F
        return Fx, Fz, m_h, m_c, (c, s, ct, st, cx, cz)

    # ------------------------------------------------------------------ reactions
    def reactions_fast(self, kin: Kinematics, ld):
        """Rigid-body (Newton-Euler) reactions of the locked visor on the prescribed hull, vectorised.

        Returns Fr (world x, z) on the visor through the joint, the opening moment (N m) and the
        cosine and sine of the visor's bow-up angle (:meth:`reactions_and_accel` without the COM
        acceleration)."""
        return self.reactions_and_accel(kin, ld)[:5]

    def reactions_and_accel(self, kin: Kinematics, ld):
        """:meth:`reactions_fast` and, last, the COM acceleration (x, z) of :meth:`com_accel`
        that they use (the visor's inertial force is −m times it)."""
        Fx, Fz, m_h, _, (c, s, ct, st, cx, cz) = self._hydro_wrench(kin, ld, com=False)
        acx, acz = self.com_accel(kin, c, s)
        a = kin.pitch[2]
        m = self.mass
        Fr_x = m * acx - Fx
        Fr_z = m * acz + m * G - Fz
        m_open = m_h + cx * (-m * G - m * acz) - cz * (-m * acx) - self.iyy * a
        return Fr_x, Fr_z, m_open, ct, st, (acx, acz)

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
    def step_loop(self, kin0: Kinematics, chunks, loads, t_start: float):
        """Per-step MuJoCo loop from t_start with the locks released (the visor free to open).

        ``kin0``: the kinematics at t_start (the initial hull state); ``chunks``: the kinematics
        chunks of the record; ``loads(kin, theta, theta_t)``: the visor loads of the open visor.
        Returns one row per step: (kinematics, loads, Fr_x, Fr_z, M_open, θ, seat moment, COM (x, z))."""
        m = self.model
        d = mujoco.MjData(m)
        d.time = t_start
        d.qpos[:] = [kin0.heave[0][0], kin0.pitch[0][0], 0.0]
        d.qvel[:] = [kin0.heave[1][0] - 0.5 * self.dt * kin0.heave[2][0],
                     kin0.pitch[1][0] - 0.5 * self.dt * kin0.pitch[2][0], 0.0]
        d.eq_active[self._eq] = 0
        rows = []
        inf = self.info
        fa, _ = self._sa["hinge_force"]
        for kin in chunks:
            for j in range(kin.t.size):
                kj = kin.sample(j)
                th, tht = float(d.qpos[2]), float(d.qvel[2])
                ld = loads(kj, np.array([th]), np.array([tht]))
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
