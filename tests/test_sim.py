"""The MuJoCo hull-visor-lock model and the exact/fast simulation paths (visor_mj.sim)."""

import copy

import mujoco
import numpy as np
import pytest

from visor_mj import loads as L
from visor_mj import stats
from visor_mj.paths import ESTONIA_DIR
from visor_mj.scenario import default_scenario
from visor_mj.sim import Simulator, build_model
from visor_mj.sim.model import MJCF_PATH, build_compliant_lock_model
from visor_mj.sim.simulate import Kinematics, _Peaks

G = L.G
STIFF = {"atlantic": 3.0e9, "side_port": 1.0e9, "side_starboard": 0.5e9}


@pytest.fixture(scope="module")
def base():
    return Simulator(default_scenario())


@pytest.fixture(scope="module")
def strong():
    """Base case with locks far stronger than any load: no failure during the balance checks."""
    caps = {k: 1e9 for k in ("atlantic", "side_port", "side_starboard")}
    return Simulator(default_scenario().with_(visor={"lock_capacity_kN": caps}))


@pytest.fixture(scope="module")
def vert():
    """Vertical-load model (F_x = 0), unequal lock stiffnesses: the locks carry load."""
    sc = default_scenario().with_(visor={"horizontal_model": "vertical",
                                         "lock_stiffness_MN_per_m": {k: v / 1e6 for k, v in STIFF.items()}})
    return Simulator(sc)


def _prescribed(n=1500, dt=0.01, seed=0):
    """Large sinusoidal heave and pitch and a rich synthetic hydrodynamic load history."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) * dt
    def sine(a, w, p):
        return (a * np.cos(w * t + p), -a * w * np.sin(w * t + p), -a * w * w * np.cos(w * t + p))
    heave = tuple(x + y for x, y in zip(sine(2.0, 0.9, 0.3), sine(0.5, 2.1, 1.0)))
    pitch = tuple(x + y for x, y in zip(sine(0.05, 0.9, 1.2), sine(0.01, 2.3, 0.2)))
    eta = sine(3.0, 0.9, 0.0)
    kin = Kinematics(t, eta, heave, pitch)
    ld = {}
    for g, (x0, z0) in {"a": (141.0, 11.0), "b": (143.0, 12.5)}.items():
        ld[f"fz_{g}"] = 1e6 * (1.5 + np.sin(1.3 * t + rng.uniform(0, 6)))
        ld[f"fx_{g}"] = -0.7e6 * (1.0 + np.cos(0.7 * t + rng.uniform(0, 6)))
        ld[f"px_{g}"] = x0 + 0.5 * np.sin(0.4 * t)
        ld[f"pz_{g}"] = z0 + 0.8 * np.cos(0.3 * t)
    return kin, ld


def _independent_reference(sim, kin, ld):
    """Joint reaction on the visor and opening moment from MuJoCo's own forward kinematics of the
    prescribed motion: a by finite differences of the COM, m(a − g) − F, moments about the hinge."""
    m, inf = sim.model, sim.info
    d = mujoco.MjData(m)
    vid = inf.ids["visor"]
    hid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "hinge")
    n = kin.t.size
    com = np.empty((n, 3))
    hinge = np.empty((n, 3))
    R = np.empty((n, 3, 3))
    for i in range(n):
        d.qpos[:] = [kin.heave[0][i], kin.pitch[0][i], 0.0]
        mujoco.mj_kinematics(m, d)
        com[i], hinge[i], R[i] = d.xipos[vid], d.site_xpos[hid], d.xmat[vid].reshape(3, 3)
    dt = kin.t[1] - kin.t[0]
    a = np.gradient(np.gradient(com, dt, axis=0), dt, axis=0)
    F = np.zeros((n, 3))
    M_h = np.zeros(n)
    for g in "ab":
        Fg = np.column_stack([ld[f"fx_{g}"], np.zeros(n), ld[f"fz_{g}"]])
        p = np.column_stack([ld[f"px_{g}"], np.zeros(n), ld[f"pz_{g}"]]) - inf.hinge_hull
        pw = hinge + np.einsum("nij,nj->ni", R, p)
        F += Fg
        M_h += -np.cross(pw - hinge, Fg)[:, 1]      # about −y (opening)
    gvec = np.array([0.0, 0.0, -G])
    Fr = sim.mass * (a - gvec) - F
    rc = com - hinge
    inertial = sim.mass * (gvec - a)                 # weight + d'Alembert force at the COM
    alpha = np.gradient(kin.pitch[1], dt)
    M_open = M_h - np.cross(rc, inertial)[:, 1] - sim.iyy * alpha
    return Fr, M_open


def test_reactions_equal_rigid_body_balance_for_prescribed_motion(strong):
    """hinge + Σ locks + seat = m_v (a − g) − F_hydro within 0.1 %, and the opening moment."""
    base = strong
    kin, ld = _prescribed()
    Frx, Frz, mo, *_ = base.reactions_exact([kin], [ld])[0]
    Fr, M_ref = _independent_reference(base, kin, ld)
    s = slice(5, -5)  # finite differences at the ends
    for got, ref in ((Frx, Fr[:, 0]), (Frz, Fr[:, 2]), (mo, M_ref)):
        err = np.max(np.abs(got[s] - ref[s])) / np.max(np.abs(ref[s]))
        assert err < 1e-3
    # decomposition: hinge + locks + seat add up to the joint reaction, and locks hold the moment
    f, active, r, i_fail = base._split(kin, Frx, Frz, mo, *base.reactions_fast(kin, ld)[3:5],
                                       np.ones(3, bool), kin.t, [])
    hx, hz, seat = r.hinge_x, r.hinge_z, r.seat
    assert i_fail is None
    np.testing.assert_allclose((f * base.info.lock_lever).sum(1), np.maximum(mo, 0), rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(seat * base.info.lock_lever[0], np.maximum(-mo, 0), rtol=1e-12)


def test_fast_reactions_equal_exact_for_prescribed_motion(base):
    kin, ld = _prescribed(seed=3)
    ex = base.reactions_exact([kin], [ld])[0]
    fa = base.reactions_fast(kin, ld)
    for a, b in zip(fa[:3], ex[:3]):
        assert np.max(np.abs(a - b)) < 1e-4 * np.max(np.abs(b))


def test_lock_split_is_the_statically_indeterminate_spring_solution(vert):
    """Analytic split f_i = k_i l_i M / Σ k_j l_j² checked against MuJoCo's own springs: every lock a
    real spatial tendon of stiffness k_i, integrated to rest at a small time step."""
    inf = vert.info
    mc, names = build_compliant_lock_model(inf)
    d = mujoco.MjData(mc)
    vid = mujoco.mj_name2id(mc, mujoco.mjtObj.mjOBJ_BODY, "visor")
    F = 5.0e6  # upward at the COM: opens against the weight
    for _ in range(6000):
        d.xfrc_applied[vid] = [0.0, 0.0, F, 0.0, 0.0, 0.0]
        mujoco.mj_step(mc, d)
    assert abs(d.qvel[0]) < 1e-8
    f_springs = mc.tendon_stiffness * np.maximum(d.ten_length - 1.0, 0.0)
    # the production model: rigid tension-only lock constraint + split, static load in calm water
    n = 3
    z = (np.zeros(n),) * 3
    kin = Kinematics(np.arange(n) * 0.01, z, z, z)
    cx, cz = inf.com_hull[0], inf.com_hull[2]
    ld = {"fz_a": np.full(n, F), "fx_a": np.zeros(n), "px_a": np.full(n, cx), "pz_a": np.full(n, cz),
          "fz_b": np.zeros(n), "fx_b": np.zeros(n), "px_b": np.full(n, cx), "pz_b": np.full(n, cz)}
    Frx, Frz, mo, ct, st, _ = vert.reactions_exact([kin], [ld])[0]
    events = []
    cap = inf.lock_capacity.copy()
    inf.lock_capacity[:] = np.inf  # strong locks: no failure in this static check
    try:
        f, *_ = vert._split(kin, Frx, Frz, mo, ct, st, np.ones(3, bool), kin.t, events)
    finally:
        inf.lock_capacity[:] = cap
    assert not events
    np.testing.assert_allclose(f[-1], f_springs, rtol=2e-3)
    # hand calculation: θ = M / Σ k l², f_i = k_i l_i θ
    k, l = inf.lock_stiffness, inf.lock_lever
    theta = mo[-1] / np.sum(k * l**2)
    np.testing.assert_allclose(f[-1], k * l * theta, rtol=1e-12)
    assert f[-1, 0] > f[-1, 1] > f[-1, 2] > 0


def test_partial_failure_redistributes(vert):
    inf = vert.info
    n = 400
    z = (np.zeros(n),) * 3
    kin = Kinematics(np.arange(n) * 0.01, z, z, z)
    mo = np.linspace(0.0, 2.0e7, n)
    one = np.ones(n)
    events = []
    cap_before = inf.lock_capacity.copy()
    inf.lock_capacity[:] = [1.0e6, 1e12, 1e12]   # only the Atlantic lock can fail
    try:
        f, active, res, i_fail = vert._split(kin, 0 * one, 0 * one, mo, one, 0 * one, np.ones(3, bool), kin.t, events)
    finally:
        inf.lock_capacity[:] = cap_before
    assert i_fail is None and active.tolist() == [False, True, True]
    assert [e["lock"] for e in events] == ["atlantic"] and events[0]["force_kN"] > 1000.0
    i0 = int(round(events[0]["time_s"] / 0.01))
    assert i0 > 0 and np.all(f[i0:, 0] == 0) and np.all(f[1:i0, 0] > 0)
    # the remaining locks hold the whole moment
    np.testing.assert_allclose((f * inf.lock_lever).sum(1), mo, rtol=1e-12)


def test_fast_agrees_with_exact_around_the_largest_peak(vert, base):
    """Within 0.5 % on hinge reaction, lock forces and opening moment, 10 min around the largest peak."""
    loaded = []
    for sim in (vert, base):
        r = sim.run(0, "fast", progress=False, hours=1.0)
        tp = r.peak_times_s[np.argmax(r.peaks["fz_kN"])]
        i0 = max(0, int(round((tp - 300.0) / sim.dt)))
        comps = sim.components(0)
        we, co = sim.coefficients(comps)
        kins = list(sim.kinematics(we, co, i0 * sim.dt, 60000, chunk=6000))
        ex, _, _ = sim._chunk_channels(kins, "exact", np.ones(3, bool), [])
        fa, _, _ = sim._chunk_channels(kins, "fast", np.ones(3, bool), [])
        chans = ["hinge_fx_kN", "hinge_fz_kN", "opening_moment_kNm"] + [f"lock_{n}_kN" for n in sim.info.lock_names]
        for c in chans:
            a = np.concatenate([o[c] for o in fa])
            b = np.concatenate([o[c] for o in ex])
            scale = np.max(np.abs(b))
            if scale == 0:
                assert np.max(np.abs(a)) == 0
                continue
            assert np.max(np.abs(a - b)) <= 5e-3 * scale, c
        loaded.append(np.max(np.concatenate([o["lock_atlantic_kN"] for o in ex])))
    assert loaded[0] > 0  # the vertical-load model loads the locks in this window


def test_same_seed_same_output_bit_for_bit(base):
    for method, hours in (("fast", 0.1), ("exact", 0.02)):
        a = base.run(1, method, progress=False, hours=hours)
        b = base.run(1, method, progress=False, hours=hours)
        for k in a.peaks:
            np.testing.assert_array_equal(a.peaks[k], b.peaks[k])
        for v in a.windows.data_vars:
            np.testing.assert_array_equal(a.windows[v].values, b.windows[v].values)
    c = base.run(2, "fast", progress=False, hours=0.1)
    assert not np.array_equal(c.peaks["eta_m"][:5], a.peaks["eta_m"][:5])


def _result_bytes(r):
    """Every array of a run's result (peaks, minima, peak times, values at the F_Z peaks, windows)
    and its events, as bytes: the strictest comparison (it tells -0.0 from 0.0)."""
    arrs = [("peak_times", r.peak_times_s)]
    for part in ("peaks", "minima", "at_fz_peak"):
        arrs += [(f"{part}/{k}", v) for k, v in sorted(getattr(r, part).items())]
    arrs += [(f"windows/{v}", r.windows[v].values) for v in r.windows.variables]
    return {k: np.ascontiguousarray(v).tobytes() for k, v in arrs} | {"events": repr(r.events)}


@pytest.mark.parametrize("caps_kN", [None, 150.0])
def test_a_fast_block_of_several_chunks_gives_the_numbers_of_one(base, caps_kN):
    """The fast path carries 4 synthesis chunks a block through the load chain: the same bytes as
    one chunk a block, also where all the locks fail inside a block (at about 2,333 s, in the
    fourth block's third chunk) and the run goes on with the opening visor."""
    sim = base
    if caps_kN is not None:
        sim = Simulator(default_scenario().with_(
            visor={"lock_capacity_kN": {k: caps_kN for k in ("atlantic", "side_port", "side_starboard")}}),
            post_failure_s=5.0)
    one = copy.copy(sim)
    one.fast_block = 1
    assert sim.fast_block == 4
    hours = 0.5 if caps_kN is None else 0.7
    a, b = sim.run(0, "fast", progress=False, hours=hours), one.run(0, "fast", progress=False, hours=hours)
    if caps_kN is not None:
        i_fail = a.metadata["failed_at_s"] / sim.dt
        assert len(a.events) == 3 and 4 * 3 * sim.fast_chunk < i_fail < 4 * 4 * sim.fast_chunk
    assert _result_bytes(a) == _result_bytes(b)


def test_simulators_of_the_same_ship_speed_and_heading_share_their_raos():
    """A Simulator of another Hs and bow wave (same seeds, ship, speed and heading) takes the RAOs
    of a seed from the process's cache of strip-theory calls: the arrays of one raos call on those
    frequencies; another speed makes its own call."""
    from visor_mj.sim.inputs import shipped_hull_raos as _strip_raos
    from visor_mj.sim.inputs import shipped_hull_sections as _hull_sections
    from visor_mj.strip import raos

    first = Simulator(default_scenario())
    other = Simulator(default_scenario().with_(sea={"hs": 5.5}, ship={"bow_wave_m": 1.5}))
    slower = Simulator(default_scenario().with_(ship={"speed_kn": 12.0}))
    w = first.components(4).omega
    a3, a5 = first._transfer(w)
    before = _strip_raos.cache_info()
    b3, b5 = other._transfer(w)
    mid = _strip_raos.cache_info()
    assert (mid.hits, mid.misses) == (before.hits + 1, before.misses)
    assert b3 is a3 and b5 is a5 and not a3.flags.writeable
    hull, sec = _hull_sections(first.sc.ship.sections)
    fresh = raos(hull, w, first.speed, first.mu, warn=False, sections=sec,
                 formulation=first.sc.ship.strip_formulation, unified=first.sc.ship.unified)
    assert a3.tobytes() == np.asarray(fresh.heave).tobytes() and a5.tobytes() == np.asarray(fresh.pitch).tobytes()
    c3, _ = slower._transfer(w)
    assert _strip_raos.cache_info().misses == mid.misses + 1 and not np.array_equal(c3, a3)


def test_calm_water_with_bow_wave_gives_steady_force_alone(base):
    """No waves: the dynamic terms vanish; the load is F_st (+ the static buoyancy of the bow-wave
    submergence) and the hull carries exactly F_Z."""
    comps = base.components(0)
    from dataclasses import replace
    calm = replace(comps, amp=np.zeros_like(comps.amp))
    sc = default_scenario().with_(ship={"bow_wave_m": 2.0}, output={"full_series": True})
    sim = Simulator(sc)
    r = sim.run(0, "fast", progress=False, hours=0.01, components=calm)
    S = r.series
    for c in ("f_inertia_kN", "f_radiation_kN", "f_froude_krylov_kN", "f_impact_kN"):
        assert np.all(S[c].values == 0)
    d = float(L.trim_draught(L.X_B_HULL)) + 2.0 + 0.33
    a = sim.fast_tables.waterplane_area(np.array([d]))
    np.testing.assert_allclose(S["f_steady_kN"].values, sim.steady.force(d, sim.speed, a)[0] / 1e3, rtol=1e-6)
    assert float(S["f_steady_kN"].values[0]) > 10.0
    total = S["f_steady_kN"] + S["f_hydrostatic_kN"] + S["f_weight_kN"]
    np.testing.assert_allclose(S["fz_kN"].values, total.values, rtol=1e-6)


def _largest_event(sim, hours):
    r = sim.run(0, "fast", progress=False, hours=hours)
    w = r.windows.isel(window=0)
    return r, w, int(np.nanargmax(w.fz_kN.values))


@pytest.mark.slow
def test_halving_dt_changes_the_1e4_level_by_less_than_1_percent(base):
    sc2 = default_scenario().with_(run={"dt": 0.005})
    half = Simulator(sc2)
    lv = []
    for sim in (base, half):
        r = sim.run(0, "fast", progress=False, hours=6.0)
        lv.append(float(stats.tail_fit_loglinear(r.peaks["fz_kN"]).level_at(1e-4)))
    assert abs(lv[1] - lv[0]) < 0.01 * lv[0]


@pytest.mark.slow
def test_load_history_pattern_of_the_largest_event(base):
    """VALC106 §5: the load rises quickly, the rise dominated by the impact term; at the maximum the
    buoyancy (F_s + F_FK) is comparable with the impact force; the added-mass inertia term opposes."""
    r, w, i = _largest_event(base, 6.0)
    fz = w.fz_kN.values
    imp, buoy = w.f_impact_kN.values, w.f_hydrostatic_kN.values + w.f_froude_krylov_kN.values
    rad = w.f_radiation_kN.values
    assert 1 / 3 < buoy[i] / imp[i] < 3
    assert rad[i] < 0
    # start of the event: the last sample before the maximum with F_Z at the dry-visor level
    dry = w.f_hydrostatic_kN.values == 0
    j0 = np.flatnonzero(dry[:i])[-1]
    half = j0 + int(np.flatnonzero(fz[j0:i + 1] - fz[j0] >= 0.5 * (fz[i] - fz[j0]))[0])
    assert imp[half] > buoy[half]          # the first half of the rise is impact-dominated
    t = w.time_s.values
    # a fast rise compared with the ~5.5 s encounter period. NOTE: VALC106 reports "about 0.1 s";
    # this model's impact term takes ~0.4 s from 10 % to 90 % (see the README), so that is not asserted.
    assert t[i] - t[j0] < 1.0
    # "The inertia force has its minimum and the Froude-Krylov force its maximum when the relative
    # motion has the maximum ... The impact force is nearly zero at the maximum of relative motion."
    k = i + int(np.argmax(w.rel_motion_m.values[i:i + 200]))   # the relative-motion maximum after the peak
    near = slice(max(k - 10, 0), k + 11)                         # ±0.1 s
    fk = w.f_froude_krylov_kN.values
    assert np.argmax(fk[j0:k + 100]) + j0 in range(near.start, near.stop)
    assert np.argmin(rad[j0:k + 100]) + j0 in range(near.start, near.stop)
    assert abs(imp[k]) < 0.1 * np.max(imp[j0:k])
    # "The impact force oscillates on a high level about half a second and drops then down."
    high = np.flatnonzero(imp[j0:k] > 0.6 * np.max(imp[j0:k]))
    assert 0.2 < (high[-1] - high[0]) * (t[1] - t[0]) < 1.0


def test_low_lock_capacities_open_the_visor():
    sc = default_scenario().with_(
        sea={"hs": 5.5}, visor={"horizontal_model": "pressure",
                                "lock_capacity_kN": {"atlantic": 300.0, "side_port": 300.0, "side_starboard": 300.0}})
    sim = Simulator(sc, post_failure_s=10.0)
    r = sim.run(0, "fast", progress=False, hours=0.1)
    assert {e["lock"] for e in r.events} == {"atlantic", "side_port", "side_starboard"}
    t_f = r.metadata["failed_at_s"]
    assert t_f is not None and all(e["time_s"] <= t_f for e in r.events)
    assert r.metadata["simulated_s"] == pytest.approx(t_f + 10.0, abs=0.02)   # stops after post_failure_s
    assert r.windows.attrs["failure_window"] == 1
    fw = r.windows.isel(window=-1)
    tw = fw.time_s.values
    ang = fw.opening_angle_deg.values
    after, before = tw >= t_f, tw < t_f
    assert before.sum() > 1000 and after.sum() > 900  # the window shows the lead-up and the failure
    assert np.all(ang[before] == 0.0)
    assert np.nanmax(ang[after]) > 5.0                 # the visor swings open
    for n in sim.info.lock_names:
        lk = fw[f"lock_{n}_kN"].values
        assert np.all(lk[after] == 0.0) and np.nanmax(lk[before]) > 0.0
    assert np.all(np.isfinite(fw.hinge_fz_kN.values[np.isfinite(tw)]))


def test_hinge_capacity_tears_off_the_swinging_visor():
    """visor.hinge_capacity_kN: while the locks hold, an exceedance is logged (the locks carry the
    visor); once the last lock has failed, the first exceedance tears the visor off its hinges: the
    event is logged and the run ends there."""
    locks = {"atlantic": 300.0, "side_port": 300.0, "side_starboard": 300.0}
    base_v = {"horizontal_model": "pressure", "lock_capacity_kN": locks}
    runs = {}
    for cap in (None, 5000.0, 1000.0):
        sc = default_scenario().with_(sea={"hs": 5.5}, visor=dict(base_v, hinge_capacity_kN=cap))
        runs[cap] = Simulator(sc, post_failure_s=10.0).run(0, "fast", progress=False, hours=0.1)
    free, lost = runs[None], runs[5000.0]
    t_f = free.metadata["failed_at_s"]
    fw = free.windows.isel(window=-1)
    t = fw.time_s.values
    hm = np.hypot(fw.hinge_fx_kN.values, fw.hinge_fz_kN.values)
    assert np.nanmax(hm[t < t_f]) < 5000.0 < np.nanmax(hm[t >= t_f])      # the case exercises both phases
    assert free.metadata["visor_lost_at_s"] is None
    t_exceed = float(t[np.flatnonzero((t >= t_f) & (hm > 5000.0))[0]])
    ev = [e for e in lost.events if e["lock"] == "hinge"]
    assert len(ev) == 1 and ev[0]["visor_lost"] and ev[0]["force_kN"] > 5000.0
    assert ev[0]["time_s"] == pytest.approx(t_exceed) == lost.metadata["visor_lost_at_s"]
    assert lost.metadata["failed_at_s"] == t_f
    assert lost.metadata["simulated_s"] == pytest.approx(t_exceed + 0.01)   # the run ends with the visor
    tw = lost.windows.isel(window=-1).time_s.values
    assert np.nanmax(tw) == pytest.approx(t_exceed)
    ev1 = [e for e in runs[1000.0].events if e["lock"] == "hinge"]
    assert [bool(e.get("visor_lost")) for e in ev1] == [False, True]      # logged while locked, then lost
    assert ev1[0]["time_s"] < t_f <= ev1[1]["time_s"]


def test_peak_accumulator_equals_stats_definition():
    rng = np.random.default_rng(5)
    n = 20000
    t = np.arange(n) * 0.01
    eta = np.sin(1.1 * t) + 0.3 * np.sin(2.9 * t + 1) + 0.05 * rng.normal(size=n)
    vals = [rng.normal(size=n).cumsum(), eta ** 2]
    acc = _Peaks(["a", "b"])
    for s in range(0, n, 1777):
        acc.update(eta[s:s + 1777], [v[s:s + 1777] for v in vals], t[s:s + 1777])
    st = stats.encounter_starts(eta)
    np.testing.assert_array_equal(acc.maxima()["a"], stats.encounter_maxima(vals[0], st))
    np.testing.assert_array_equal(acc.maxima()["b"], stats.encounter_maxima(vals[1], st))
    np.testing.assert_array_equal(acc.minima()["a"], stats.encounter_minima(vals[0], st))
    am = stats.encounter_argmax(vals[0], st)
    np.testing.assert_array_equal(acc.peak_times(), t[am])
    np.testing.assert_array_equal(acc.at_max()["b"], vals[1][am])


def test_shipped_mjcf_opens_and_matches_a_fresh_build(tmp_path):
    m = mujoco.MjModel.from_xml_path(str(MJCF_PATH))
    assert m.nv == 3 and m.neq == 1 and m.nsensor == 4
    names = {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(m.njnt)}
    assert names == {"heave", "pitch", "visor_hinge"}
    vid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "visor")
    assert m.body_mass[vid] == 60000.0
    _, _, spec = build_model(save=tmp_path / "estonia_visor.xml")
    fresh = (tmp_path / "estonia_visor.xml").read_text()
    shipped = MJCF_PATH.read_text()
    strip = lambda s: "\n".join(line for line in s.splitlines() if "<mesh " not in line)  # noqa: E731
    assert strip(fresh) == strip(shipped)
    assert (ESTONIA_DIR / "estonia_visor_provenance.json").is_file()


def test_cli_run_writes_results_and_rejects_bad_input(tmp_path, capsys):
    import json

    import xarray as xr

    from visor_mj.cli import main
    sc = tmp_path / "case.toml"
    sc.write_text('name = "t"\n[sea]\nseeds = [11]\n[run]\nhours = 0.03\nruns = 1\n')
    out = tmp_path / "out"
    assert main(["run", str(sc), "--out", str(out), "--no-progress"]) == 0
    summ = json.loads((out / "summary.json").read_text())
    assert summ["runs"][0]["metadata"]["seed"] == 11 and summ["runs"][0]["metadata"]["versions"]["mujoco"]
    peaks = np.load(out / "peaks_run0.npz")
    assert peaks["max_fz_kN"].size == summ["runs"][0]["metadata"]["n_encounters"] > 10
    engine = "h5netcdf"
    try:
        import h5py  # noqa: F401
    except ImportError:
        engine = "scipy"
    ds = xr.open_dataset(out / "windows_run0.nc", engine=engine)
    assert "opening_moment_kNm" in ds and ds.sizes["window"] >= 1
    ds.close()
    bad = tmp_path / "bad.toml"
    bad.write_text("[sea]\nhs = 0\n")
    assert main(["run", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err.startswith("visor-mj: error:") and "sea.hs" in err


def test_cli_run_on_two_workers_writes_the_same_results(tmp_path, capsys):
    from visor_mj.cli import main
    sc = tmp_path / "case.toml"
    sc.write_text('name = "t"\n[sea]\nseeds = [11, 12]\n[run]\nhours = 0.03\nruns = 2\n')
    outs = {}
    for w in (1, 2):
        outs[w] = tmp_path / f"out{w}"
        assert main(["run", str(sc), "--out", str(outs[w]), "--no-progress", "--workers", str(w)]) == 0
    for i in (0, 1):
        a, b = np.load(outs[1] / f"peaks_run{i}.npz"), np.load(outs[2] / f"peaks_run{i}.npz")
        assert set(a.files) == set(b.files)
        for k in a.files:
            np.testing.assert_array_equal(a[k], b[k])
    capsys.readouterr()
    assert main(["run", str(sc), "--out", str(outs[1]), "--workers", "0"]) == 2
    assert "--workers" in capsys.readouterr().err


def test_exact_path_converges_in_dt(vert):
    """The MuJoCo integration (midpoint-consistent start, semi-implicit Euler): per-encounter peaks of
    the reactions over 10 minutes change by < 1 % when dt is halved."""
    sc2 = vert.sc.with_(run={"dt": 0.005})
    half = Simulator(sc2)
    comps = vert.components(0)
    r = vert.run(0, "fast", progress=False, hours=1.0, components=comps)
    t0 = max(0.0, float(np.round(r.peak_times_s[np.argmax(r.peaks["fz_kN"])] - 300.0)))
    out = []
    for sim in (vert, half):
        we, co = sim.coefficients(comps)
        n = int(round(600.0 / sim.dt))
        kins = list(sim.kinematics(we, co, t0, n, chunk=int(round(60.0 / sim.dt))))
        ch, _, _ = sim._chunk_channels(kins, "exact", np.ones(3, bool), [])
        cat = {c: np.concatenate([o[c] for o in ch]) for c in ("eta_m", "hinge_fz_kN", "opening_moment_kNm",
                                                               "lock_atlantic_kN", "time_s")}
        st = stats.encounter_starts(cat["eta_m"])
        out.append({c: stats.encounter_maxima(cat[c], st) for c in cat})
    a, b = out
    assert a["hinge_fz_kN"].size == b["hinge_fz_kN"].size
    assert np.max(b["lock_atlantic_kN"]) > 0
    for c in ("hinge_fz_kN", "opening_moment_kNm", "lock_atlantic_kN"):
        scale = np.max(np.abs(b[c]))
        assert np.max(np.abs(a[c] - b[c])) < 0.01 * scale, c


def test_lock_failure_off_keeps_the_visor_shut_and_reports_lock_forces():
    caps = {"atlantic": 50.0, "side_port": 50.0, "side_starboard": 50.0}
    sc = default_scenario().with_(sea={"hs": 5.5}, visor={"lock_capacity_kN": caps, "lock_failure": False})
    r = Simulator(sc).run(0, "fast", progress=False, hours=0.1)
    assert r.events == [] and r.metadata["failed_at_s"] is None
    assert np.nanmax(r.peaks["lock_atlantic_kN"]) > 50.0          # above the capacity, yet intact
    assert np.all(r.peaks["opening_angle_deg"] == 0.0)
    assert r.metadata["simulated_s"] == pytest.approx(0.1 * 3600, abs=0.02)


def test_locked_variant_equals_the_hinged_model_with_its_lock_equality(base):
    """The exact path rolls out the visor welded to the hull while the locks hold. Same controls,
    same hull motion: its hinge-site force and moment equal those of the hinged model held by the
    (soft, impedance 0.9999) lock equality to the 1e-4 that the equality lets leak."""
    from mujoco import rollout

    sim = base
    comps = sim.components(0)
    we, co = sim.coefficients(comps)
    k = next(sim.kinematics(we, co, 0.0, 6000, chunk=6000))
    ld = sim.loads(k)
    u_l = sim._controls(k, ld)[None]
    st_l = sim._state(k.t[:1], tuple(a[:1] for a in k.heave), tuple(a[:1] for a in k.pitch))
    m = sim.model
    u_h = np.zeros((1, k.t.size, sim._ncontrol))
    u_h[..., :2] = u_l[..., :2] - sim._bias0_locked + sim._bias0
    o_l, o_h = sim.model_locked.nv + 6 * sim.info_locked.ids["visor"], m.nv + 6 * sim._vid
    u_h[..., o_h:o_h + 6] = u_l[..., o_l:o_l + 6]
    d = mujoco.MjData(m)
    d.time = k.t[0]
    d.qpos[:] = [k.heave[0][0], k.pitch[0][0], 0.0]
    d.qvel[:] = [k.heave[1][0] - 0.5 * sim.dt * k.heave[2][0], k.pitch[1][0] - 0.5 * sim.dt * k.pitch[2][0], 0.0]
    st_h = np.empty((1, sim._nstate))
    mujoco.mj_getState(m, d, st_h[0], mujoco.mjtState.mjSTATE_FULLPHYSICS)
    _, s_h = rollout.rollout(m, mujoco.MjData(m), st_h, u_h, control_spec=sim._cspec)
    _, s_l = rollout.rollout(sim.model_locked, mujoco.MjData(sim.model_locked), st_l, u_l, control_spec=sim._cspec)
    assert sim.model_locked.nv == 2 and sim.model_locked.neq == 0
    for name, j in (("hinge_force", 0), ("hinge_force", 2), ("hinge_torque", 1)):
        a = s_h[0, :, sim._sa[name][0] + j]
        b = s_l[0, :, sim._sa_locked[name][0] + j]
        assert np.max(np.abs(a - b)) < 3e-4 * np.max(np.abs(a))
    assert np.max(np.abs(s_h[0, :, sim._sa["opening_angle"][0]])) < 1e-6   # the equality holds θ ≈ 0


@pytest.mark.parametrize("ship", [{"sections": "closefit"}, {"strip_formulation": "ordinary"},
                                  {"speed_kn": 0.0, "unified": True}])
def test_scenario_strip_options_reach_the_ship_motions(ship):
    """[ship] sections / strip_formulation / unified select the strip theory of the run's heave and pitch."""
    from visor_mj.hull import load_offsets
    from visor_mj.strip import raos

    sc = default_scenario().with_(ship=ship)
    sim = Simulator(sc)
    comps = sim.components(0)
    r3, r5 = sim._transfer(comps.omega)
    hull = load_offsets(ESTONIA_DIR / "estonia.toml")
    ref = raos(hull, comps.omega, sc.speed_mps, sc.heading_rad, warn=False,
               sections=ship.get("sections", "lewis"), formulation=ship.get("strip_formulation", "stf"),
               unified=ship.get("unified", False))
    np.testing.assert_allclose(r3, ref.heave, rtol=1e-12)
    np.testing.assert_allclose(r5, ref.pitch, rtol=1e-12)
    base = raos(hull, comps.omega, sc.speed_mps, sc.heading_rad, warn=False)
    assert not np.allclose(r3, base.heave, rtol=1e-4)           # a different model, not the default
