#!/usr/bin/env python
"""Benchmark of the visor simulation paths (issue 5 item 9). Prints a table; never used as a test.

All paths are measured side by side in one run on the same model (the MV Estonia base case) and
the same outputs (every channel, per-encounter peaks):

* exact   : MuJoCo ``rollout`` with precomputed controls (loads, feed-forward), sensors read back
* rollout : the MuJoCo stepping inside the exact path alone (steps/s per thread)
* fast    : vectorised loads + closed-form rigid-body reactions
* naive   : a per-step Python loop (scalar wave sums, scalar loads, ``mj_step``, sensors)

Then a sweep of 8 cells (``visor_mj.sweep``, 4 Hs x 2 speeds, 6 x 1 h runs per cell) in this
process, on a 1-worker and on a 2-worker Dask LocalCluster (127.0.0.1, warmed up first), side by
side, with the check that all give the same Dataset (issue 13 target: 2 workers >= 1.7x one).

``--presets``: the 36 h base case in the valc106 and the physical preset (200 components, second
order, bow load model) on 2 workers, side by side (issue 12). ``--campaign [--ensemble 10]``: the
wall time of the full ``visor-mj reproduce`` and of its 10-member ensemble (issue 13 targets: 45 s
and 6 min on this 2-core machine).

Then the wall time of one 36 h base case (6 × 6 h at dt = 0.01 s, fast path), and the change of
the 1e-4 F_Z level (log-linear tail fit over the 36 h) when dt is halved, when the components go
from 20 to 40, when the steady-force coefficient changes by ±30 %, and when the ship motions use
close-fit sections or the ordinary strip theory; plus the share of F_st in F_Z at the encounters
near the 1e-3 level.

    OMP_NUM_THREADS=1 python scripts/bench.py            # full (several minutes)
    OMP_NUM_THREADS=1 python scripts/bench.py --quick    # timings only
    OMP_NUM_THREADS=1 python scripts/bench.py --sweep    # the sweep engines only
    OMP_NUM_THREADS=1 python scripts/bench.py --presets  # valc106 vs physical, 36 h, 2 workers
    OMP_NUM_THREADS=1 python scripts/bench.py --campaign --ensemble 10
"""
from __future__ import annotations

import argparse
import math
import os
import time

import mujoco
import numpy as np

from visor_mj import loads as L
from visor_mj import stats
from visor_mj.scenario import default_scenario
from visor_mj.sim import Simulator


def naive_loop(sim: Simulator, comps, n: int):
    """Per-step Python loop: scalar cosine sums for η, heave, pitch; the scalar load model; mj_step."""
    we, co = sim.coefficients(comps)
    m = sim.model
    d = mujoco.MjData(m)
    fa = sim._sa["hinge_force"][0]
    ta = sim._sa["hinge_torque"][0]
    vid = sim._vid
    tb = sim.tables
    C = {k: (np.abs(v), np.angle(v)) for k, v in co.items()}
    arm = sim.info.armature
    out = np.empty((n, 4))
    dt = sim.dt
    for i in range(n):
        t = i * dt
        ch = {}
        for k, (a, ph) in C.items():
            x = v = acc = 0.0
            for j in range(we.size):
                arg = -we[j] * t + ph[j]
                c, s = math.cos(arg), math.sin(arg)
                x += a[j] * c
                v += a[j] * we[j] * s
                acc -= a[j] * we[j] * we[j] * c
            ch[k] = (x, v, acc)
        e, h, p = ch["eta"], ch["heave"], ch["pitch"]
        xr = e[0] - h[0] - L.X_B * p[0]
        xr1 = e[1] - h[1] - L.X_B * p[1] + sim.speed * p[0]
        xr2 = e[2] - h[2] - L.X_B * p[2] + sim.speed * p[1]
        dd = np.array([sim.calm_draught + xr + sim.bow_wave])
        vol, awp = float(tb.volume(dd)[0]), float(tb.waterplane_area(dd)[0])
        m33, dm = float(tb.m33(dd)[0]), float(tb.dm33_dd(dd)[0])
        b33, db = float(tb.b33(dd)[0]), float(tb.db33_dd(dd)[0])
        fz = (m33 * xr2 + b33 * xr1 + L.RHO * L.G * vol + L.RHO * L.G * awp * e[0] + dm * xr1 * xr1
              + db * xr * xr1 + float(sim.steady.force(dd, sim.speed, np.array([awp]))[0]))
        bc = tb.buoyancy_centroid(dd)[0]
        psi = p[0] + sim.info.trim_rad
        rx = (bc[0] - sim.info.com_hull[0]) * math.cos(psi) - (bc[2] - sim.info.com_hull[2]) * math.sin(psi)
        rz = (bc[0] - sim.info.com_hull[0]) * math.sin(psi) + (bc[2] - sim.info.com_hull[2]) * math.cos(psi)
        fx = -fz
        d.qfrc_applied[0] = arm[0] * h[2] + sim._bias0[0]
        d.qfrc_applied[1] = arm[1] * p[2] + sim._bias0[1]
        d.xfrc_applied[vid] = [fx, 0.0, fz, 0.0, rz * fx - rx * fz, 0.0]
        mujoco.mj_step(m, d)
        out[i] = (d.sensordata[fa], d.sensordata[fa + 2], d.sensordata[ta + 1], fz)
    return out


def timed(f, *a, **k):
    t = time.perf_counter()
    r = f(*a, **k)
    return time.perf_counter() - t, r


def case_levels(sim, runs=6, hours=6.0, n=None):
    peaks = []
    wall = 0.0
    for i in range(runs):
        comps = sim.components(i, n=n)
        w, r = timed(sim.run, i, "fast", progress=False, hours=hours, components=comps)
        wall += w
        peaks.append(r)
    fz = np.concatenate([r.peaks["fz_kN"] for r in peaks])
    lv = stats.level_at(fz, np.array([1e-3, 1e-4]))
    return wall, lv, peaks


def _warm_worker():
    """One short run in a fresh worker: imports, hull offsets, the lazy set-up (not timed)."""
    from visor_mj.sim import simulate

    simulate(default_scenario().with_(run={"hours": 0.02, "runs": 1}), progress=False)
    return True


def sweep_engines(hours: float = 1.0, runs: int = 6):
    """The 8-cell sweep in this process, on 1 and on 2 LocalCluster workers: a table of wall times."""
    import tempfile

    from dask.distributed import Client

    from visor_mj.sweep import _local_cluster, make_sweep, run_sweep

    sw = make_sweep(axes={"sea.hs": [3.0, 4.0, 5.0, 5.5], "ship.speed_kn": [10.0, 15.0]},
                    settings={"run.hours": hours, "run.runs": runs, "visor.lock_failure": False}, name="bench")
    rows, sets = [], []
    load0 = os.getloadavg()[0]
    _warm_worker()
    with tempfile.TemporaryDirectory() as tmp:
        t, r = timed(run_sweep, sw, f"{tmp}/inproc", workers=1, progress=False, filename=None)
        rows.append(("in this process (--workers 1, no Dask)", t))
        sets.append(r.dataset)
        for n in (1, 2):
            t0 = time.perf_counter()
            cluster = _local_cluster(n)
            client = Client(cluster)
            client.run(_warm_worker)
            t_start = time.perf_counter() - t0
            try:
                t, r = timed(run_sweep, sw, f"{tmp}/dask{n}", client=client, progress=False, filename=None)
            finally:
                client.close()
                cluster.close()
            label = f"LocalCluster, {n} worker{'s' if n > 1 else ''}"
            rows.append((f"{label} (start + warm-up {t_start:.1f} s, not counted)",
                         t))
            sets.append(r.dataset)
    same = all(sets[0].identical(d) for d in sets[1:])
    print(f"\nSweep of {len(sw.cells())} cells ({runs} x {hours:g} h fast-path runs each), wall time of run_sweep:")
    print("\n| engine | wall s | speed-up vs 1 worker |\n|---|---:|---:|")
    base = rows[1][1]
    for name, t in rows:
        print(f"| {name} | {t:.1f} | {base / t:.2f}x |")
    print(f"Datasets identical on all three engines: {same}; load average {load0:.1f} before, "
          f"{os.getloadavg()[0]:.1f} after, on {os.cpu_count()} cores (other jobs share them)")
    return rows, same


def presets_36h(workers: int = 2):
    """Issue 12: the 36 h base case in the valc106 and the physical preset, each from a prepared
    Simulator on ``workers`` forked processes, side by side; with their 1e-4 F_Z."""
    from visor_mj.campaign import simulate_runs

    rows = []
    for preset in ("valc106", "physical"):
        sc = default_scenario(preset=None if preset == "valc106" else preset)
        sim = Simulator(sc)
        sim.warm_up()
        list(simulate_runs(sc.with_(run={"hours": 0.02}), [0], workers=1, progress=False, simulator=sim))
        t0 = time.perf_counter()
        res = [r for _, r in simulate_runs(sc, range(6), workers=workers, progress=False, simulator=sim)]
        wall = time.perf_counter() - t0
        fz = np.concatenate([r.peaks["fz_kN"] for r in res])
        rows.append((preset, sc.sea.components, sc.sea.order, wall, stats.level_at(fz, 1e-4)))
    print(f"\n36 h base case (6 x 6 h) on {workers} worker processes from a prepared Simulator:")
    print("\n| preset | components | order | wall s | vs valc106 | F_Z 1e-4 kN |\n|---|---:|---:|---:|---:|---:|")
    for name, n, order, wall, lv in rows:
        print(f"| {name} | {n} | {order} | {wall:.1f} | {wall / rows[0][3]:.2f}x | {lv:,.0f} |")
    return rows


def reproduce_wall(ensemble: int = 1, figures: bool = True):
    """Wall time of ``visor-mj reproduce`` (all 11 cases, 6 x 6 h each, default workers) in a fresh
    process and an empty folder; with ``ensemble`` > 1 the K-member ensemble too."""
    import subprocess
    import sys
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "visor_mj", "reproduce", "--out", tmp, "--quiet"]
        cmd += ["--ensemble", str(ensemble)] if ensemble > 1 else []
        cmd += [] if figures else ["--no-figures"]
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        return time.perf_counter() - t0


def campaign_bench(ensemble: int):
    """Issue 13: the full reproduction, and (``ensemble`` > 1) the K-member ensemble of the 11
    cases, side by side in this run."""
    rows = [("visor-mj reproduce (11 cases, 396 h, figures)", 396.0, reproduce_wall()),
            ("visor-mj reproduce --no-figures", 396.0, reproduce_wall(figures=False))]
    if ensemble > 1:
        rows.append((f"visor-mj reproduce --ensemble {ensemble} --no-figures", 396.0 * ensemble,
                     reproduce_wall(ensemble, figures=False)))
    print(f"\nCampaign on {os.cpu_count()} cores (default workers), fresh process, empty folder:")
    print("\n| command | simulated h | wall s | simulated h per wall s |\n|---|---:|---:|---:|")
    for name, h, wall in rows:
        print(f"| {name} | {h:,.0f} | {wall:.1f} | {h / wall:.1f} |")
    print(f"load average {os.getloadavg()[0]:.1f} after (other jobs share the cores)")
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="timings only (no 36 h level studies)")
    ap.add_argument("--sweep", action="store_true", help="only the sweep engines (in-process, 1 and 2 Dask workers)")
    ap.add_argument("--presets", action="store_true",
                    help="only the 36 h base case in the valc106 and physical presets on 2 workers")
    ap.add_argument("--campaign", action="store_true",
                    help="only the wall time of the full reproduce (and of --ensemble K)")
    ap.add_argument("--ensemble", type=int, default=1, metavar="K",
                    help="with --campaign: also time reproduce --ensemble K (K = 10: 3,960 simulated hours)")
    ap.add_argument("--hours", type=float, default=6.0, help="hours per run for the level studies")
    args = ap.parse_args()
    if args.sweep:
        sweep_engines()
        return
    if args.presets:
        presets_36h()
        return
    if args.campaign:
        campaign_bench(args.ensemble)
        return
    sc = default_scenario()
    sim = Simulator(sc)
    comps = sim.components(0)
    we, co = sim.coefficients(comps)
    rows = []
    n_naive = 3000
    t_naive, _ = timed(naive_loop, sim, comps, n_naive)
    rows.append(("naive Python per-step loop", n_naive / t_naive))
    hours = 2.0   # the same run length as the fast path below: RAOs and windows are amortised alike
    n = int(hours * 3600 / sim.dt)
    t_exact, _ = timed(sim.run, 0, "exact", progress=False, hours=hours, components=comps)
    rows.append(("exact path (rollout, 1 thread, all outputs, 2 h run)", n / t_exact))
    # the MuJoCo stepping alone
    kins = list(sim.kinematics(we, co, 0.0, 30 * 6000, chunk=6000))
    lds = [sim.loads(k) for k in kins]
    from mujoco import rollout
    ctrl = np.stack([sim._controls(k, ld) for k, ld in zip(kins, lds)])
    st0 = sim._state(np.array([k.t[0] for k in kins]), tuple(np.array([k.heave[j][0] for k in kins]) for j in range(3)),
                     tuple(np.array([k.pitch[j][0] for k in kins]) for j in range(3)))
    dd = mujoco.MjData(sim.model_locked)
    t_roll, _ = timed(rollout.rollout, sim.model_locked, dd, st0, ctrl, control_spec=sim._cspec)
    rows.append(("  of which MuJoCo rollout stepping (1 thread)", ctrl.shape[0] * ctrl.shape[1] / t_roll))
    t_fast, _ = timed(sim.run, 0, "fast", progress=False, hours=2.0, components=comps)
    rows.append(("fast path (all outputs, 2 h run)", 2.0 * 3600 / sim.dt / t_fast))
    print("\n| path | steps/s | vs naive |\n|---|---:|---:|")
    for name, sps in rows:
        print(f"| {name} | {sps:,.0f} | {sps / rows[0][1]:.0f}x |")
    wall36, lv, peaks = case_levels(sim, hours=6.0)
    print(f"\n36 h base case (6 x 6 h, dt 0.01 s, fast path, incl. per-run RAOs): wall {wall36:.1f} s; "
          f"F_Z 1e-3 = {lv[0]:.0f} kN, 1e-4 = {lv[1]:.0f} kN (log-linear tail fit, 36 h)")
    from visor_mj.campaign import simulate_runs
    for backend in ("process", "thread"):
        t0 = time.perf_counter()
        par = [r for _, r in simulate_runs(sc, range(6), workers=2, progress=False, simulator=sim, backend=backend)]
        wall_par = time.perf_counter() - t0
        same = all(np.array_equal(a.peaks["fz_kN"], b.peaks["fz_kN"]) for a, b in zip(peaks, par))
        print(f"36 h base case on 2 workers ({backend} backend, campaign.simulate_runs, same prepared Simulator): "
              f"wall {wall_par:.1f} s; per-encounter F_Z identical to the sequential runs: {same}")
    t0 = time.perf_counter()
    sim2 = Simulator(sc)
    t_build = time.perf_counter() - t0
    _ = [r for _, r in simulate_runs(sc, range(6), workers=2, progress=False, simulator=sim2)]
    print(f"36 h base case from a new Simulator (set-up {t_build:.1f} s + 6 runs on 2 processes): "
          f"wall {time.perf_counter() - t0:.1f} s")
    sweep_engines()
    if args.quick:
        return
    h = args.hours
    base = case_levels(sim, hours=h)[1] if h != 6.0 else lv
    half = Simulator(sc.with_(run={"dt": sc.run.dt / 2}))
    lv_dt = case_levels(half, hours=h)[1]
    lv_40 = case_levels(sim, hours=h, n=40)[1]
    out = [("dt 0.01 -> 0.005 s", lv_dt), ("components 20 -> 40", lv_40)]
    for f in (0.7, 1.3):
        s2 = Simulator(sc.with_(visor={"steady_force_scale": f}))
        out.append((f"F_st coefficient x {f}", case_levels(s2, hours=h)[1]))
    s0 = Simulator(sc.with_(visor={"steady_force_scale": 0.0}))
    out.append(("no F_st", case_levels(s0, hours=h)[1]))
    from visor_mj.visor import load_tables
    s_top = Simulator(sc, steady=L.SteadyForceModel.calibrated(load_tables(), draught_m=None))
    out.append(("F_st: 100 t at the visor top (C 0.222), not at 12 m", case_levels(s_top, hours=h)[1]))
    for label, ship in (("ship motions: close-fit sections", {"sections": "closefit"}),
                        ("ship motions: ordinary strip theory", {"strip_formulation": "ordinary"})):
        out.append((label, case_levels(Simulator(sc.with_(ship=ship)), hours=h)[1]))
    print(f"\n| change ({6 * h:g} h per case) | F_Z 1e-3 kN | F_Z 1e-4 kN | change of 1e-4 |\n|---|---:|---:|---:|")
    print(f"| base | {base[0]:.0f} | {base[1]:.0f} | - |")
    for name, l2 in out:
        print(f"| {name} | {l2[0]:.0f} | {l2[1]:.0f} | {100 * (l2[1] / base[1] - 1):+.2f} % |")
    # share of each term at the F_Z maxima of the encounters near the 1e-3 level
    fz = np.concatenate([r.peaks["fz_kN"] for r in peaks])
    sel = np.abs(fz - lv[0]) < 0.1 * lv[0]
    print(f"\nLoad components at the F_Z peak of the {sel.sum()} encounters with F_Z within ±10 % of the "
          f"1e-3 level ({lv[0]:.0f} kN), mean kN (share of F_Z):")
    for c in ("f_steady_kN", "f_impact_kN", "f_hydrostatic_kN", "f_froude_krylov_kN", "f_radiation_kN",
              "f_inertia_kN", "f_weight_kN"):
        v = np.concatenate([r.at_fz_peak[c] for r in peaks])[sel]
        print(f"  {c:20s} {v.mean():8.0f}  ({np.mean(v / fz[sel]):+.2f})")

if __name__ == "__main__":
    main()
