"""Sweeps (issue 13): the sweep file, the members' seeds, the Dataset, resuming, and the Dask engine
(a 2-worker LocalCluster on 127.0.0.1 gives the same bytes as the in-process run), and the ensemble
spread against the closed-form distribution of the largest of N Rayleigh peaks."""
from __future__ import annotations

import json
import math
import shutil
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import xarray as xr
from cli_errors import fails as _fails

from visor_mj import sweep as S
from visor_mj.cli import main
from visor_mj.errors import VisorInputError

#: a tiny sweep: 2 x 2 grid x 2 members, two 72 s runs per cell (about 19 encounters each)
TINY = """\
name = "tiny"
base = "default"
ensemble = 2
[set]
"run.hours" = 0.02
"run.runs" = 2
[axes]
"sea.hs" = [3, 4.0]
ship.speed_kn = [10.0, 15.0]
"""



def _open(path):
    path = Path(path)
    if path.suffix == ".zarr":
        return xr.open_zarr(path).load()
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.load()


def _same_bytes(a: xr.Dataset, b: xr.Dataset):
    assert a.identical(b)
    for name in list(a.variables):
        va, vb = a[name].values, b[name].values
        if va.dtype.kind in "fiub":
            assert va.tobytes() == vb.tobytes(), name
        else:
            assert va.tolist() == vb.tolist(), name


# --- seeds ----------------------------------------------------------------------------------
def test_member_seeds_are_the_documented_function_of_the_base_seed():
    assert S.member_seeds((11, 12, 13), 0) == (11, 12, 13)
    m1 = S.member_seeds((11, 12), 1)
    assert m1 == tuple(int(np.random.SeedSequence(entropy=s, spawn_key=(1,)).generate_state(1, np.uint32)[0])
                       for s in (11, 12))
    # fixed numbers: the same sweep gives the same seeds on any machine and numpy version (NEP 19)
    assert m1 == (1982228470, 741055479)
    assert S.member_seeds((11, 12), 1) == m1                      # deterministic
    seeds = {s for m in range(20) for s in S.member_seeds(tuple(range(11, 17)), m)}
    assert len(seeds) == 20 * 6                                   # distinct over members and runs
    with pytest.raises(VisorInputError):
        S.member_seeds((11,), -1)


# --- sweep files ----------------------------------------------------------------------------
def test_a_sweep_file_gives_every_cell_validated(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text(TINY)
    sw = S.load_sweep(p)
    assert sw.name == "tiny" and sw.shape == (2, 2, 2)
    assert [a.key for a in sw.axes] == ["sea.hs", "ship.speed_kn"]
    assert sw.axes[0].values == (3.0, 4.0) and isinstance(sw.axes[0].values[0], float)   # int -> float
    cells = sw.cells()
    assert len(cells) == 8 and len({c.key for c in cells}) == 8
    c = cells[5]                                                 # index (1, 0), member 1
    assert (c.index, c.member) == ((1, 0), 1)
    assert c.scenario["sea"]["hs"] == 4.0 and c.scenario["ship"]["speed_kn"] == 10.0
    assert c.scenario["run"] == {**c.scenario["run"], "hours": 0.02, "runs": 2}
    assert c.scenario["sea"]["seeds"] == list(S.member_seeds((11, 12), 1))
    # the same member has the same seeds at every grid point (records scale with Hs)
    assert {tuple(x.scenario["sea"]["seeds"]) for x in cells if x.member == 1} == {S.member_seeds((11, 12), 1)}


def test_a_base_scenario_file_and_per_lock_axes(tmp_path):
    (tmp_path / "sc").mkdir()
    (tmp_path / "sc" / "base.toml").write_text('name = "b"\n[sea]\nseeds = [5, 6]\n[run]\nhours = 0.02\nruns = 2\n')
    p = tmp_path / "s.toml"
    p.write_text('base = "sc/base.toml"\n[axes.visor.lock_capacity_kN]\natlantic = [500, 785]\n'
                 '[set.visor]\nlock_failure = false\n')
    sw = S.load_sweep(p)
    assert sw.axes[0].key == "visor.lock_capacity_kN.atlantic" and sw.axes[0].name == "visor_lock_capacity_kN_atlantic"
    caps = [c.scenario["visor"]["lock_capacity_kN"] for c in sw.cells()]
    assert [c["atlantic"] for c in caps] == [500.0, 785.0]
    assert caps[0]["side_port"] == pytest.approx(80 * 9.80665)   # the other locks keep their default
    assert all(c.scenario["visor"]["lock_failure"] is False and c.scenario["sea"]["seeds"] == [5, 6]
               for c in sw.cells())


@pytest.mark.parametrize("text, match", [
    ('[axes]\n"sea.height" = [1.0]\n', "unknown scenario key 'sea.height'"),
    ('[axes]\n"hs" = [1.0]\n', "write section.key"),
    ('[axes]\n"sea.hs" = []\n', "sea.hs is empty"),
    ('[axes]\n"sea.hs" = 4.0\n', "must be a list"),
    ('[axes]\n"sea.hs" = [3.0, 3]\n', "more than once"),
    ('[axes]\n"sea.hs" = [4.0, "big"]\n', "sea.hs must be a number"),
    ('[axes]\n"sea.hs" = [true]\n', "sea.hs must be a number"),
    ('[axes]\n"sea.hs" = [4.0, -1.0]\n', "cell sea.hs = -1.0"),
    ('[axes]\n"sea.hs" = [4.0, 40.0]\n', "breaking"),
    ('[axes]\n"ship.heading_deg" = [180.0, 400.0]\n', "ship.heading_deg must be in [0, 360)"),
    ('[axes]\n"ship.unified" = [true]\n', "needs ship.speed_kn = 0"),
    ('[axes]\n"sea.seeds" = [[1, 2]]\n', "sea.seeds cannot be an axis"),
    ('[axes]\n"visor.lock_capacity_kN.bow" = [1.0]\n', "unknown lock 'bow'"),
    ('ensemble = 0\n[axes]\n"sea.hs" = [4.0]\n', "ensemble must be an integer >= 1"),
    ('ensemble = 1\n', "nothing to sweep"),
    ('axes = 3\n', "[axes] must be a table"),
    ('seeds = 3\n[axes]\n"sea.hs" = [4.0]\n', "unknown key(s) seeds"),
    ('base = "nothere.toml"\n[axes]\n"sea.hs" = [4.0]\n', "scenario file not found"),
    ('[set]\n"run.hours" = 0.001\n[axes]\n"sea.hs" = [4.0]\n', "wave encounters"),
    ('[set]\n"run.runs" = 7\n[axes]\n"sea.hs" = [4.0]\n', "run.runs = 7"),
    ('[set]\n"sea.hs" = 4.0\n[axes]\n"sea.hs" = [4.0]\n', "both an axis and in [set]"),
    ('[axes\n', "invalid TOML"),
])
def test_a_bad_sweep_file_fails_on_one_line_and_leaves_nothing(tmp_path, capsys, text, match):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    out = tmp_path / "new" / "out"
    _fails(capsys, ["sweep", str(p), "--out", str(out), "--workers", "1", "--no-progress"], match)
    assert not (tmp_path / "new").exists()


def test_an_unreachable_scheduler_is_a_one_line_error():
    with pytest.raises(VisorInputError, match="cannot connect to a Dask scheduler"):
        S.connect("tcp://127.0.0.1:1", timeout=1)


# --- summaries (pure) -----------------------------------------------------------------------
def _fake(peaks, hours=1.0, events=(), seed=1):
    md = {"simulated_s": hours * 3600.0, "seed": seed, "failed_at_s": None, "visor_lost_at_s": None,
          "versions": {"visor_mj": "x"}}
    return SimpleNamespace(peaks=peaks, metadata=md, events=list(events))


def test_summarize_cell_skips_missing_channels_and_reads_the_capacity():
    from visor_mj.scenario import default_scenario
    from visor_mj.stats import tail_fit_loglinear

    rng = np.random.default_rng(1)
    sc = default_scenario()
    cap = sc.visor.lock_capacity_kN["atlantic"]
    only_fz = [_fake({"fz_kN": rng.rayleigh(500.0, 800)}) for _ in range(2)]
    rec = S.summarize_cell(sc, only_fz)
    assert set(rec["levels"]) == {"fz_kN"} and rec["locks"] == {} and rec["any_lock"] is None
    pooled = np.concatenate([r.peaks["fz_kN"] for r in only_fz])
    assert rec["levels"]["fz_kN"] == pytest.approx(list(tail_fit_loglinear(pooled).level_at(np.array(S.PROBS))),
                                                   rel=0, abs=0)
    assert rec["encounters_per_24h"] == pytest.approx(1600 * 24 / 2.0)
    # locks: Atlantic near its capacity, the side locks far below
    runs = [_fake({"fz_kN": rng.rayleigh(500.0, 800), "lock_atlantic_kN": rng.rayleigh(0.25 * cap, 800),
                   "lock_side_port_kN": np.zeros(800), "lock_side_starboard_kN": np.zeros(800)},
                  events=[{"time_s": 30.0, "lock": "atlantic", "force_kN": 1.0}] if i else ())
            for i in range(2)]
    rec = S.summarize_cell(sc, runs)
    at = rec["locks"]["atlantic"]
    x = np.concatenate([r.peaks["lock_atlantic_kN"] for r in runs])
    p_fit = float(tail_fit_loglinear(x).prob(cap))
    assert at["p_encounter"] == pytest.approx(p_fit, rel=1e-12)
    assert at["p_hour"] == pytest.approx(1 - (1 - p_fit) ** 800, rel=1e-9)
    assert at["p_encounter_empirical"] == np.count_nonzero(x > cap) / x.size
    assert rec["locks"]["side_port"]["p_hour"] == 0.0
    assert rec["any_lock"]["p_hour"] == pytest.approx(at["p_hour"], rel=1e-9)   # the side locks add nothing
    assert rec["runs_with_lock_failure"] == 1 and rec["runs"][1]["first_lock_failure_s"] == 30.0


def test_exceedance_probability_reads_the_fitted_curve():
    x = np.random.default_rng(2).exponential(1.0, 20000)
    fit, emp = S.exceedance_probability(x, 0.5)              # below the tail threshold: empirical
    assert fit == emp == np.count_nonzero(x > 0.5) / x.size
    fit, emp = S.exceedance_probability(x, 8.0)              # far in the tail: exp(-8) = 3.4e-4
    assert fit == pytest.approx(math.exp(-8.0), rel=0.25)
    assert S.exceedance_per_hour(0.0, 700) == 0.0 and S.exceedance_per_hour(1.0, 700) == 1.0
    assert S.exceedance_per_hour(1e-9, 700) == pytest.approx(7e-7, rel=1e-6)
    assert S.exceedance_per_hour(0.01, 100) == pytest.approx(1 - 0.99**100, rel=1e-12)


# --- the ensemble spread against a closed form ------------------------------------------------
def test_the_ensemble_spread_of_the_largest_of_n_rayleigh_peaks():
    """M members, each the largest of N i.i.d. Rayleigh(σ) peaks: the max has the CDF F(x)^N with
    F = 1 - exp(-x²/2σ²), so its q-quantile is x_q = σ sqrt(-2 ln(1 - q^(1/N))).

    Tolerance: the sample q-quantile of M draws has the standard deviation sqrt(q(1-q)/M) / f(x_q)
    (asymptotic normality of sample quantiles), f = N F^(N-1) F' the density of the max; 4 standard
    deviations make a false failure a 1-in-15 000 event per check, and the seed is fixed anyway."""
    sigma, N, M = 2.0, 500, 4000
    rng = np.random.default_rng(20261213)
    members = rng.rayleigh(sigma, (M, N)).max(axis=1)            # one "level" per member
    lo, hi = S.ensemble_spread(members)
    for q, got in zip(S.SPREAD_QUANTILES, (lo, hi)):
        xq = sigma * math.sqrt(-2.0 * math.log(1.0 - q ** (1.0 / N)))
        F = 1.0 - math.exp(-xq**2 / (2 * sigma**2))
        f = N * F ** (N - 1) * xq / sigma**2 * math.exp(-xq**2 / (2 * sigma**2))
        sd = math.sqrt(q * (1 - q) / M) / f
        assert abs(got - xq) < 4 * sd, (q, got, xq, sd)
        assert sd < 0.01 * xq                                     # the check is sharp: < 1 % of the level
    # along an axis of a grid, NaN members ignored
    grid = np.stack([members, 2 * members])                       # (2, M)
    grid[1, :10] = np.nan
    sp = S.ensemble_spread(grid, axis=-1)
    assert sp.shape == (2, 2)
    assert sp[:, 0] == pytest.approx([lo, hi]) and sp[1, 1] == pytest.approx(2 * hi, rel=0.01)


# --- running: in-process, LocalCluster, resumed ---------------------------------------------
@pytest.fixture(scope="module")
def cluster():
    from dask.distributed import Client, LocalCluster

    lc = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None)
    client = Client(lc)
    yield client
    client.close()
    lc.close()


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    d = tmp_path_factory.mktemp("sweep")
    p = d / "tiny.toml"
    p.write_text(TINY)
    out = d / "inproc"
    assert main(["sweep", str(p), "--out", str(out), "--workers", "1", "--no-progress"]) == 0
    return SimpleNamespace(dir=d, file=p, out=out, sweep=S.load_sweep(p), ds=_open(out / "sweep.nc"))


def test_the_dataset_has_every_output_with_units(tiny):
    from visor_mj.attributes import CHANNEL_ATTRS

    ds, sw = tiny.ds, tiny.sweep
    assert dict(ds.sizes) == {"sea_hs": 2, "ship_speed_kn": 2, "member": 2, "probability": 2, "lock": 3,
                              "run": 2, "quantile": 2}
    assert list(ds["probability"].values) == [1e-3, 1e-4]
    for c in S.LEVEL_CHANNELS:
        assert ds[c].dims == ("sea_hs", "ship_speed_kn", "member", "probability")
        assert ds[c].attrs["units"] == CHANNEL_ATTRS[c][0] and "level exceeded" in ds[c].attrs["long_name"]
        assert np.all(ds[c].sel(probability=1e-4) >= ds[c].sel(probability=1e-3))
    cf = pytest.importorskip("cf_xarray.units").units
    for name in list(ds.data_vars) + list(ds.coords):
        a = ds[name].attrs
        assert a.get("long_name"), name
        if ds[name].dtype.kind in "fiub":
            cf.Unit(a["units"])                                   # every number has a CF unit
    assert ds["sea_hs"].attrs["units"] == "m" and ds["ship_speed_kn"].attrs["units"] == "knot"
    enc = ds["encounters"].values
    np.testing.assert_allclose(ds["encounters_per_24h"], enc * 86400.0 / ds["simulated_s"], rtol=1e-12)
    assert np.all(ds["simulated_s"] == 2 * 72.0)
    p = ds["lock_exceedance_per_hour"].values
    pe = ds["lock_exceedance_per_hour_empirical"].values
    assert np.all((p >= 0) & (p <= 1)) and np.all((pe >= 0) & (pe <= 1))
    assert np.all(ds["any_lock_exceedance_per_hour_empirical"] >= pe.max(axis=-1))   # any lock >= each lock
    np.testing.assert_array_equal(ds["lock_utilisation"].sel(lock="atlantic"),
                                  ds["lock_atlantic_kN"] / ds["lock_capacity_kN"].sel(lock="atlantic"))
    # the scenario of every cell is recorded, with its seeds
    for c in sw.cells():
        i = dict(sea_hs=c.index[0], ship_speed_kn=c.index[1], member=c.member)
        rec = json.loads(str(ds["scenario"].isel(i).values))
        assert rec == c.scenario and str(ds["cell_key"].isel(i).values) == c.key
        assert list(ds["seed"].isel(i).values) == c.scenario["sea"]["seeds"]
    # the same seeds scale the sea with Hs: the same encounters, larger loads
    np.testing.assert_array_equal(enc[0], enc[1])
    assert np.all(ds["fz_kN"].isel(sea_hs=1) > ds["fz_kN"].isel(sea_hs=0))
    sp = ds["fz_kN_spread"]
    assert sp.dims == ("sea_hs", "ship_speed_kn", "probability", "quantile")
    np.testing.assert_array_equal(sp, S.ensemble_spread(ds["fz_kN"].values, axis=2).transpose(1, 2, 3, 0))
    assert json.loads(ds.attrs["sweep"])["axes"] == {"sea.hs": [3.0, 4.0], "ship.speed_kn": [10.0, 15.0]}


def test_the_cluster_gives_the_same_bytes_and_a_resumed_run_too(tiny, cluster, tmp_path):
    out = tmp_path / "dask"
    res = S.run_sweep(tiny.sweep, out, client=cluster, progress=False)
    assert (res.computed, res.reused) == (8, 0)
    _same_bytes(tiny.ds, _open(out / "sweep.nc"))
    # resume: three cells lost; they run again (on the cluster), the rest is read back
    for f in sorted((out / "cells").glob("*.json"))[:3]:
        f.unlink()
    (out / "sweep.nc").unlink()
    res = S.run_sweep(tiny.sweep, out, client=cluster, progress=False)
    assert (res.computed, res.reused) == (3, 5)
    _same_bytes(tiny.ds, _open(out / "sweep.nc"))
    # nothing left to do: no engine is needed, and Zarr holds the same Dataset
    res = S.run_sweep(tiny.sweep, out, workers=2, progress=False, zarr=True)
    assert (res.computed, res.reused) == (0, 8) and res.path.name == "sweep.zarr"
    _same_bytes(tiny.ds, _open(out / "sweep.zarr"))


def test_the_cli_resumes_and_lists(tiny, capsys, tmp_path):
    out = tmp_path / "again"
    shutil.copytree(tiny.out, out)
    cells = sorted((out / "cells").glob("*.json"))
    cells[0].write_text("{ truncated")                           # a damaged cell file is computed again
    assert main(["sweep", str(tiny.file), "--out", str(out), "--list"]) == 0
    txt = capsys.readouterr()
    assert txt.out.count("todo") == 1 and txt.out.count("done") == 7
    assert main(["sweep", str(tiny.file), "--out", str(out), "--workers", "1", "--no-progress"]) == 0
    err = capsys.readouterr().err
    assert "(1 computed, 7 already in" in err
    _same_bytes(tiny.ds, _open(out / "sweep.nc"))
    assert {p.stat().st_mode & 0o777 for p in (out / "cells").glob("*.json")} == \
        {0o666 & ~_umask()}                                       # cell files honour the umask


def test_a_renamed_sweep_reuses_the_cells(tiny, tmp_path):
    out = tmp_path / "renamed"
    shutil.copytree(tiny.out, out)
    p = tmp_path / "other.toml"
    p.write_text(TINY.replace('name = "tiny"', 'name = "other"'))
    res = S.run_sweep(S.load_sweep(p), out, workers=1, progress=False)
    assert (res.computed, res.reused) == (0, 8)
    assert json.loads(str(res.dataset["scenario"].values[0, 0, 0]))["name"] == "other"
    for name in ("fz_kN", "lock_exceedance_per_hour", "seed"):
        assert res.dataset[name].values.tobytes() == tiny.ds[name].values.tobytes()


def test_dask_workers_with_the_nanny_malloc_setting_are_flagged(cluster):
    # the plain LocalCluster recipe keeps Dask's MALLOC_TRIM_THRESHOLD_ (2.5x slower, same results)
    with pytest.warns(UserWarning, match="MALLOC_TRIM_THRESHOLD_"):
        S.check_workers(cluster)


def test_the_cli_local_cluster_runs_without_the_slow_malloc_setting(tmp_path, capsys, monkeypatch):
    # a nanny sets the variable in the process that starts it (the cluster fixture did, here)
    monkeypatch.delenv("MALLOC_TRIM_THRESHOLD_", raising=False)
    p = tmp_path / "two.toml"
    p.write_text('ensemble = 2\n[set]\n"run.hours" = 0.02\n"run.runs" = 1\n')
    assert main(["sweep", str(p), "--out", str(tmp_path / "o"), "--workers", "2", "--no-progress"]) == 0
    err = capsys.readouterr().err
    assert "MALLOC" not in err and "warning" not in err, err
    ds = _open(tmp_path / "o" / "sweep.nc")
    assert dict(ds["fz_kN"].sizes) == {"member": 2, "probability": 2}
    assert list(ds["seed"].values[:, 0]) == [11, S.member_seeds((11,), 1)[0]]


def _umask():
    from visor_mj.fileio import current_umask

    return current_umask()
