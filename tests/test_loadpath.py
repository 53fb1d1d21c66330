"""The closed load path of the visor (issue 18, deliverable 4).

At every sample the loads that the visor puts on the hull through its hinges, its locks and its
seat add up to the hydrodynamic load on the visor plus its weight plus its inertial force
(Newton's second law for the visor as a rigid body), within 0.1 %, on both paths: the closed-form
fast path and the MuJoCo rollout (exact), where the reaction comes from MuJoCo's own sensors.
"""
from __future__ import annotations

import numpy as np
import pytest

from visor_mj.scenario import default_scenario
from visor_mj.sim import Simulator


@pytest.fixture(scope="module")
def sim():
    sc = default_scenario().with_(run={"hours": 0.25, "runs": 1}, output={"full_series": True})
    return Simulator(sc)


@pytest.mark.parametrize("method", ["fast", "exact"])
def test_hinge_locks_and_seat_carry_the_load_at_every_sample(sim, method):
    s = sim.run(0, method=method, progress=False).series
    lhs_x = s["hinge_fx_kN"] + s["locks_fx_kN"] + s["seat_fx_kN"]
    lhs_z = s["hinge_fz_kN"] + s["locks_fz_kN"] + s["seat_fz_kN"]
    rhs_x = s["fx_kN"] + s["visor_inertia_fx_kN"]
    rhs_z = s["hydro_fz_kN"] + s["f_weight_kN"] + s["visor_inertia_fz_kN"]
    scale = np.hypot(rhs_x, rhs_z)           # >= the weight, 588 kN, up to the largest loads
    err = np.hypot(lhs_x - rhs_x, lhs_z - rhs_z) / scale
    assert scale.size > 80000 and err.max() < 1e-3
    # the seat carries the closing moments and the locks the opening ones, never both at once
    closing = s["opening_moment_kNm"] < 0
    assert closing.any() and (~closing).any()
    assert np.all(s["seat_kN"][~closing] == 0) and np.all(s["seat_kN"][closing] > 0)
    locks = s["lock_atlantic_kN"] + s["lock_side_port_kN"] + s["lock_side_starboard_kN"]
    assert np.all(locks[closing] == 0)
    # the seat force is the closing moment over the Atlantic lock's lever (the series is float32)
    lever = sim.info.lock_lever[0]
    assert np.allclose(s["seat_kN"][closing], -s["opening_moment_kNm"][closing] / lever, rtol=1e-6)


def test_the_inertial_force_is_the_rigid_body_one(sim):
    """Against the visor mass times the hull acceleration at its COM from heave and pitch alone
    (the rotational terms of a 5 m lever are small: within 2 % of the largest value)."""
    s = sim.run(0, progress=False).series
    heave_tt = np.gradient(np.gradient(s["heave_m"].values.astype(float), 0.01), 0.01)
    pitch_tt = np.gradient(np.gradient(s["pitch_rad"].values.astype(float), 0.01), 0.01)
    x_com = sim.info.com_hull[0] - sim.info.cg_hull[0]
    approx = -sim.mass * (heave_tt + x_com * pitch_tt) / 1e3
    got = s["visor_inertia_fz_kN"].values
    sl = slice(10, -10)
    assert np.max(np.abs(got[sl] - approx[sl])) < 0.02 * np.max(np.abs(got))
