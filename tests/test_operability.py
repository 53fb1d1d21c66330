"""``visor-mj operability`` (issue 13): the polar diagram's grid, its files, a physical check (the same
seeds at a larger Hs give larger lock forces), the failure runs and the Kaplan-Meier estimate."""
from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from cli_errors import fails as _fails

from visor_mj.cli import main
from visor_mj.errors import VisorInputError
from visor_mj.operability import kaplan_meier, operability
from visor_mj.sweep import member_seeds

#: 2 headings x 2 speeds, one 72 s run per cell (15-20 encounters), on one process
TINY = dict(headings=[150.0, 180.0], speeds=[10.0, 15.0], hours=0.02, runs=1, workers=1, progress=False)



# --- Kaplan-Meier ---------------------------------------------------------------------------
def test_kaplan_meier_without_censoring_is_the_empirical_cdf():
    t = np.array([3.0, 1.0, 2.0, 2.0, 5.0])
    kt, kf = kaplan_meier(t, np.ones(5, bool))
    np.testing.assert_array_equal(kt, [0, 1, 2, 3, 5])
    np.testing.assert_allclose(kf, [0, 0.2, 0.6, 0.8, 1.0], rtol=1e-15)


def test_kaplan_meier_with_censoring_by_hand():
    # failures at 1, 3; censored at 2 and 4 (and one censored at the failure time 3: still at risk)
    t = np.array([1.0, 2.0, 3.0, 3.0, 4.0])
    d = np.array([True, False, True, False, False])
    kt, kf = kaplan_meier(t, d)
    np.testing.assert_array_equal(kt, [0, 1, 3])
    # S(1) = 4/5; S(3) = 4/5 * (1 - 1/3)
    np.testing.assert_allclose(1 - kf, [1, 0.8, 0.8 * 2 / 3], rtol=1e-15)
    # all censored at one length: no step, F = 0
    kt, kf = kaplan_meier([3600.0] * 4, [False] * 4)
    assert list(kt) == [0.0] and list(kf) == [0.0]
    with pytest.raises(VisorInputError):
        kaplan_meier([1.0, np.nan], [True, True])


# --- the diagram ------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def two_seas(tmp_path_factory):
    """The tiny grid at Hs 4.0 m (through the CLI) and 5.5 m (the Python API), same seeds and T0."""
    d = tmp_path_factory.mktemp("oper")
    argv = ["operability", "--hs", "4", "--t0", "8", "--out", str(d / "hs4"), "--headings", "150", "180",
            "--speeds", "10", "15", "--hours-per-run", "0.02", "--runs", "1", "--failure-runs", "0",
            "--workers", "1", "--no-progress"]
    assert main(argv) == 0
    with xr.open_dataset(d / "hs4" / "operability.nc", engine="h5netcdf") as ds:
        low = ds.load()
    high, paths = operability(5.5, 8.0, d / "hs55", failure_runs=3, failure_hours=0.05, **TINY)
    return d, low, high, paths


def test_operability_writes_the_figure_and_the_grid(two_seas):
    d, low, high, paths = two_seas
    for sub in ("hs4", "hs55"):
        png = d / sub / "operability.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000
        assert (d / sub / "operability.nc").is_file() and any((d / sub / "cells").glob("*.json"))
    assert [p.name for p in paths] == ["operability.nc", "operability.png"]
    for ds in (low, high):
        u = ds["atlantic_lock_utilisation"]
        assert u.dims == ("ship_heading_deg", "ship_speed_kn") and u.attrs["units"] == "1"
        assert list(ds["ship_heading_deg"].values) == [150.0, 180.0] and list(ds["ship_speed_kn"].values) == [10, 15]
        np.testing.assert_array_equal(
            u, ds["lock_atlantic_kN"].sel(probability=1e-4).median("member")
            / ds["lock_capacity_kN"].sel(lock="atlantic"))
        p = ds["any_lock_failure_per_hour"].values
        assert np.all((p >= 0) & (p <= 1))
        assert ds["scenario"].size == 4
    assert "failure_time_s" not in low                          # --failure-runs 0


def test_a_larger_hs_on_the_same_seeds_gives_larger_lock_forces(two_seas):
    """The sea is linear in Hs on the same seeds (same frequencies and phases), and so are the ship
    motions and the relative motion at the visor: at 5.5 m every encounter's relative motion is 1.375
    times that at 4.0 m, with the same zero up-crossings. The visor loads grow with the relative
    motion (buoyancy, impact, steady force), so the Atlantic-lock level grows at every grid point."""
    _, low, high, _ = two_seas
    np.testing.assert_array_equal(low["encounters"], high["encounters"])    # the same encounters
    ul, uh = low["atlantic_lock_utilisation"].values, high["atlantic_lock_utilisation"].values
    assert np.all(uh >= ul) and np.all(uh[ul > 0] > ul[ul > 0]) and np.any(uh > 0)
    assert np.all(high["fz_kN"].values > low["fz_kN"].values)
    assert np.all(high["any_lock_failure_per_hour"].values >= low["any_lock_failure_per_hour"].values)


def test_the_failure_runs_and_their_censoring(two_seas):
    _, low, high, _ = two_seas
    t, obs = high["failure_time_s"].values, high["failure_observed"].values.astype(bool)
    assert t.size == 3
    # the failure condition is the worst grid cell (highest failure probability per hour)
    worst = high["any_lock_failure_per_hour"].where(high["any_lock_failure_per_hour"] ==
                                                    high["any_lock_failure_per_hour"].max(), drop=True)
    assert high.attrs["failure_heading_deg"] in worst["ship_heading_deg"].values
    assert high.attrs["failure_hours_per_run"] == 0.05
    # each failure run is one member's seed; censored runs last the full 0.05 h
    np.testing.assert_array_equal(high["failure_seed"], [member_seeds((11,), m)[0] for m in range(3)])
    assert np.all(t[~obs] == 0.05 * 3600) and np.all(t[obs] < 0.05 * 3600)
    kt, kf = high["km_time_s"].values, high["km_failure_probability"].values
    assert kf[-1] == pytest.approx(obs.mean(), abs=1e-15)      # censoring only at the end: the ECDF
    np.testing.assert_array_equal(kt[1:], np.unique(t[obs]))
    assert high["failure_time_s"].attrs["units"] == "s"


@pytest.mark.parametrize("extra, match", [
    (["--headings", "200"], "--headings: 200 deg is outside [0, 180]"),
    (["--headings", "150", "150"], "given twice"),
    (["--speeds", "-5"], "--speeds: -5 kn"),
    (["--hs", "40"], "breaking"),
    (["--runs", "7"], "run.runs = 7"),
    (["--failure-heading", "150"], "go together"),
    (["--failure-runs", "-1"], "--failure-runs must be an integer >= 0"),
])
def test_bad_operability_input_fails_on_one_line_and_leaves_nothing(tmp_path, capsys, extra, match):
    out = tmp_path / "new" / "out"
    argv = ["operability", "--hs", "4", "--t0", "8", "--out", str(out), "--hours-per-run", "0.02",
            "--workers", "1", "--no-progress"] + extra
    _fails(capsys, argv, match)
    assert not (tmp_path / "new").exists()
