"""The lock logic of the rigid lock model: the split of the opening moment, lock and hinge failures.

This module owns how the joint reaction on the locked visor divides into locks, seat and hinge
(:func:`split`: lock i carries f_i = k_i l_i M_L / Σ_active k_j l_j², M_L = max(M_open, 0); the
seat carries max(−M_open, 0)), the lock failure events (a lock fails at its first exceedance of
its capacity, the others take its share), and the hinge events (:func:`log_hinge_exceedance`
while locked, :func:`hinge_failure` after the last lock has failed). Pure numpy on the arrays of
:class:`visor_mj.sim.model.ModelInfo`; no mujoco.
"""
from __future__ import annotations

import numpy as np

from .records import Reactions

__all__ = ["split", "log_hinge_exceedance", "hinge_failure"]


def split(inf, Fr_x, Fr_z, m_open, ct, st, active, t, events):
    """Locks, seat, hinge from the joint reaction on the visor (world) and the opening moment.

    ``inf``: the :class:`~visor_mj.sim.model.ModelInfo` of the model. Lock i carries
    f_i = c_i M_L with c_i = k_i l_i / Σ_active k_j l_j² (M_L = max(M_open, 0)); it fails when
    f_i > capacity_i (first exceedance in time; the others take its share at once; the event
    is appended to ``events``). Returns (f (n, nlock), active, :class:`Reactions`, i_fail or None);
    f is the transposed view of a (nlock, n) array, so that each lock's column is contiguous."""
    n = m_open.shape[0]
    ml = np.maximum(m_open, 0.0)
    cap = inf.lock_capacity
    kl = inf.lock_stiffness * inf.lock_lever
    u = inf.lock_dir_hull
    fT = np.empty((kl.size, n))     # a row a lock (contiguous products); returned as its (n, nlock) view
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
        for j in range(kl.size):
            np.multiply(ml[seg], coef[j], out=fT[j, seg])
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
            fT[:, end:] = 0.0
            FLx[end:] = 0.0
            FLz[end:] = 0.0
            break
    seat = np.maximum(-m_open, 0.0) * (1.0 / inf.lock_lever[0])
    ua = u[0]
    sx, sz = seat * (ct * ua[0] - st * ua[2]), seat * (st * ua[0] + ct * ua[2])
    return fT.T, active, Reactions(Fr_x - FLx + sx, Fr_z - FLz + sz, seat, FLx, FLz, sx, sz), i_fail


def log_hinge_exceedance(res: Reactions, i_fail, t, capacity, events):
    """While the locks hold: log the first sample (before ``i_fail``) where the hinge force
    exceeds ``capacity`` (N), once per run (lock "hinge", no ``visor_lost``)."""
    if capacity is None:
        return
    hm = np.hypot(res.hinge_x, res.hinge_z)[: i_fail]
    over = np.flatnonzero(hm > capacity)
    if over.size and not any(e["lock"] == "hinge" and not e.get("visor_lost") for e in events):
        events.append({"time_s": float(t[over[0]]), "lock": "hinge", "force_kN": float(hm[over[0]] / 1e3)})


def hinge_failure(post, events, capacity):
    """After the last lock has failed the visor hangs on its hinges alone: the first sample where
    the hinge force exceeds ``capacity`` (N, ``visor.hinge_capacity_kN``) tears it off. Logs the
    event (lock "hinge", ``visor_lost``) and cuts the post-failure record there, in place. Returns
    the time (s) or None. (While the locks hold, an exceedance is only logged: the locks carry the visor.)"""
    if capacity is None:
        return None
    hm = np.hypot(post["hinge_fx_kN"], post["hinge_fz_kN"]) * 1e3
    over = np.flatnonzero(hm > capacity)
    if over.size == 0:
        return None
    j = int(over[0])
    t = float(post["time_s"][j])
    events.append({"time_s": t, "lock": "hinge", "force_kN": float(hm[j] / 1e3), "visor_lost": True})
    for c in list(post):
        post[c] = np.asarray(post[c])[: j + 1]
    return t
