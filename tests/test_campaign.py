"""Tests of visor_mj.campaign and `visor-mj reproduce`/`sspa` on a synthetic simulator.

The synthetic simulator has a known exceedance law per encounter,
P(F_Z > f) = exp(-(f + 589)/(75 Hs)) with a constant encounter period, so the campaign's levels,
bands and encounter rates are checked against the analytic values. Its per-run records come from
the run's base seed and scale linearly with Hs, as the campaign's seeds are meant to (VALC106 §5).
"""
from __future__ import annotations

import json
import math
import os

import numpy as np
import pytest
import xarray as xr

from visor_mj import campaign
from visor_mj.errors import VisorInputError

TE = 6.0          # s, encounter period of the synthetic simulator
W = 589.0         # kN, visor weight


class FakeResult:
    """The fields of visor_mj.sim.RunResult that the campaign reads (metadata: ``simulated_s``)."""

    def __init__(self, peaks, windows, events, metadata):
        self.peaks, self.windows, self.events, self.metadata = peaks, windows, events, metadata
        self.minima, self.peak_times_s, self.series = {}, None, None


def fake_loader(spec, hours, runs):
    return {"hs": spec.hs_m, "hours": hours, "runs": runs, "seeds": [11, 12, 13, 14, 15, 16]}


class FakeSim:
    def __init__(self, fail_at=None):
        self.calls = []
        self.fail_at = fail_at

    def __call__(self, sc, run=0, progress=False):
        if self.fail_at is not None and len(self.calls) == self.fail_at:
            raise KeyboardInterrupt
        self.calls.append(run)
        rng = np.random.default_rng(sc["seeds"][run])
        n = int(round(sc["hours"] * 3600 / TE))
        e = rng.exponential(1.0, n)
        crest = rng.rayleigh(1.0, n) * sc["hs"] / 4
        fz = -W + 75.0 * sc["hs"] * e
        peaks = {"fz_kN": fz, "opening_moment_kNm": 4.0 * (fz + W), "hinge_fz_kN": 0.4 * fz,
                 "lock_atlantic_kN": 0.3 * (fz + W), "lock_side_port_kN": 0.15 * (fz + W),
                 "eta_m": crest, "rel_motion_m": 1.5 * crest, "draught_m": 7.9 + 1.5 * crest}
        t = np.arange(-5, 5, 0.05)
        i = int(np.argmax(fz))
        pulse = np.exp(-t**2)
        ds = xr.Dataset({"fz_kN": (("window", "sample"), [fz[i] * pulse]),
                         "eta_m": (("window", "sample"), [crest[i] * np.cos(t)]),
                         "time_s": (("window", "sample"), [i * TE + t])})
        return FakeResult(peaks, ds, [], {"simulated_s": n * TE})


def analytic_level(hs, p):
    return -W + 75.0 * hs * math.log(1 / p)


@pytest.fixture
def two_cases():
    return campaign.resolve_cases(["1", "07_head15_hs5.5_t8.0"])


def test_shipped_cases_are_table_4_1():
    cs = campaign.case_specs()
    assert len(cs) == 11
    rows = {(c.heading_deg, c.bow_wave_m, c.speed_kn, c.hs_m, c.t0_s) for c in cs}
    table_4_1 = {(180, 1.0, 15, 4.0, 8.0), (180, 1.0, 15, 4.0, 8.5), (180, 0.65, 12, 4.0, 8.0),
                 (180, 0.4, 10, 4.0, 8.0), (180, 0.4, 10, 5.5, 8.0), (180, 0.65, 12, 5.5, 8.0),
                 (180, 1.0, 15, 5.5, 8.0), (180, 1.5, 15, 5.5, 8.0), (150, 1.0, 15, 4.0, 8.0),
                 (150, 1.0, 15, 4.5, 8.0), (150, 1.5, 15, 4.0, 8.0)}
    assert rows == table_4_1
    import tomllib
    seeds = {tuple(tomllib.loads(c.path.read_text())["sea"]["seeds"]) for c in cs}
    assert len(seeds) == 1 and len(next(iter(seeds))) == 6          # six seeds, shared
    assert all(c.trim_correction_m == 0.33 and c.runs == 6 and c.hours == 6.0 for c in cs)
    assert [c.figure for c in cs] == ["5.4", "5.5", "5.4", "5.4", "5.6", "5.6", "5.6", "5.7",
                                      "5.8", "5.8", "5.8"]


def test_case_selection_and_errors(tmp_path):
    assert [c.name[:2] for c in campaign.resolve_cases(["base", "3", "03"])] == ["01", "03"]
    with pytest.raises(VisorInputError, match="unknown case"):
        campaign.resolve_cases(["nope"])
    bad = tmp_path / "bad.toml"
    bad.write_text("[sea]\nhs = 0.0\nt0 = 8.0\n[ship]\nspeed_kn = 15\n")
    with pytest.raises(VisorInputError, match="sea.hs"):
        campaign.resolve_cases([str(bad)])
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(VisorInputError, match="not writable"):
        campaign.check_writable(blocker / "sub")


def test_campaign_levels_tables_json_and_resume(tmp_path, two_cases):
    sim = FakeSim()
    out = tmp_path / "out"
    doc = campaign.run_campaign(two_cases, out, hours=6.0, runs=6, json_path=tmp_path / "c.json",
                                progress=False, simulate=sim, n_boot=40, loader=fake_loader,
                                log=lambda m: None)
    assert sim.calls == list(range(6)) * 2
    j = json.loads((tmp_path / "c.json").read_text())
    assert set(j) >= {"cases", "versions", "wall_s"}
    for row, spec in zip(j["cases"], two_cases):
        assert set(campaign.JSON_KEYS) <= set(row)
        for p, key in ((1e-3, "fz_p1e-3_kN"), (1e-4, "fz_p1e-4_kN")):
            true = analytic_level(spec.hs_m, p)
            assert row[key] == pytest.approx(true, rel=0.05)
            lo, hi = row[key.replace("_kN", "_band_kN")]
            assert lo < row[key] < hi
            assert hi - lo < 0.2 * (true + W)
        # 6 x 6 h at one encounter per 6 s
        assert row["encounters_per_24h"] == pytest.approx(86400 / TE, rel=1e-9)
        # reactions scale as built into the synthetic simulator
        assert row["opening_moment_p1e-4_kNm"] == pytest.approx(4.0 * (row["fz_p1e-4_kN"] + W), rel=1e-6)
        assert set(row["locks_p1e-4_kN"]) == {"atlantic", "side_port"}
    # same seeds: the same encounters across Hs, the records scale linearly with Hs
    r1, r7 = doc["cases"]
    assert r1["encounters"] == r7["encounters"]
    assert (r7["fz_p1e-4_kN"] + W) / (r1["fz_p1e-4_kN"] + W) == pytest.approx(5.5 / 4.0, rel=1e-9)
    # the tables and figures exist and carry the numbers
    csv = (out / "table_5_1.csv").read_text().splitlines()
    head = csv[0].split(",")
    assert "fz_p1e-3_kN" in head and "opening_moment_p1e-4_hi_kNm" in head and "lock_atlantic_p1e-4_kN" in head
    assert float(csv[1].split(",")[head.index("fz_p1e-3_kN")]) == pytest.approx(r1["fz_p1e-3_kN"], abs=0.06)
    assert "| 180 | 1 | 15 | 4 | 8 |" in (out / "table_5_1.md").read_text()
    t42 = (out / "table_4_2.csv").read_text().splitlines()
    assert len(t42) == 2 and t42[1].startswith("180,15,8,14400")        # Hs does not count
    for f in ("fig_5_4.png", "fig_5_6.png", "fig_5_9.png", "app1_01_head15_hs4.0_t8.0.png",
              "app2_07_head15_hs5.5_t8.0.png"):
        assert (out / f).stat().st_size > 5000
    # App. 1 also for the highest peak of every 6 h run (VALC106 §4)
    runs_app1 = sorted(p.name for p in out.glob("app1_01_head15_hs4.0_t8.0_run*.png"))
    assert runs_app1 == [f"app1_01_head15_hs4.0_t8.0_run{r}.png" for r in range(6)]   # as run<r>.npz
    # resume: nothing is simulated again, same numbers
    sim2 = FakeSim()
    doc2 = campaign.run_campaign(two_cases, out, hours=6.0, runs=6, progress=False, simulate=sim2,
                                 n_boot=40, loader=fake_loader, log=lambda m: None, figures=False)
    assert sim2.calls == []
    assert doc2["cases"][0]["fz_p1e-4_kN"] == r1["fz_p1e-4_kN"]
    # a different run length is a different campaign: rerun
    sim3 = FakeSim()
    campaign.run_campaign(two_cases[:1], out, hours=1.0, runs=2, progress=False, simulate=sim3,
                          n_boot=10, loader=fake_loader, log=lambda m: None, figures=False)
    assert sim3.calls == [0, 1]


def test_figures_number_the_runs_from_zero_like_the_files_and_seeds(two_cases):
    """run r in a figure is run<r>.npz / windows_run<r>.nc and sea.seeds[r] (was r + 1 in figures)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    spec = two_cases[0]
    sim = FakeSim()
    sc = fake_loader(spec, 1.0, 6)
    wins = [(r, sim(sc, run=r).windows) for r in range(6)]
    best = max(range(6), key=lambda r: float(wins[r][1]["fz_kN"].max()))
    assert best != 0
    figs = []
    try:
        figs.append(campaign.plot_time_history(plt, wins, spec))
        assert f"(run {best}, " in figs[-1]._suptitle.get_text()
        figs.append(campaign.plot_time_history(plt, [(3, wins[3][1])], spec))    # the demo's call
        assert "(run 3, " in figs[-1]._suptitle.get_text()
        runs = [{"peaks": sim(sc, run=r).peaks, "minima": {}, "run": r} for r in (0, 2, 5)]
        levels = {"fz_kN": {"edges": np.linspace(-600, 2000, 11), "counts": np.arange(10), "hours": 1.0}}
        figs.append(campaign.plot_distributions(plt, runs, spec, levels))
        labels = figs[-1].axes[1].get_legend_handles_labels()[1]
        assert labels == ["run 0", "run 2", "run 5"]
        assert any("of run 0" in t for t in figs[-1].axes[2].get_legend_handles_labels()[1])
    finally:
        for f in figs:
            plt.close(f)


def test_figures_on_two_workers_are_those_of_one_in_the_same_order(tmp_path, two_cases):
    """write_figures on a pool (which takes the longest jobs first) returns the paths in the jobs'
    order, and every PNG has the bytes that one process draws."""
    out = tmp_path / "out"
    campaign.run_campaign(two_cases, out, hours=1.0, runs=2, progress=False, simulate=FakeSim(), n_boot=10,
                          loader=fake_loader, log=lambda m: None, figures=False)
    rows = [json.loads((campaign.case_dir(out, s) / "summary.json").read_text()) for s in two_cases]
    one = campaign.write_figures(two_cases, rows, out, workers=1)
    drawn = {p: p.read_bytes() for p in one}
    assert len(one) == len(drawn) > 8
    assert [p.name for p in one[:3]] == ["fig_5_4.png", "fig_5_6.png", f"app1_{two_cases[0].name}.png"]
    for p in one:
        p.unlink()
    two = campaign.write_figures(two_cases, rows, out, workers=2)
    assert two == one
    assert all(p.read_bytes() == drawn[p] for p in two)


def _app1_window(seed, scale, channels=None):
    """A window series with the App. 1 channels (a pulse on noise, of size ``scale``)."""
    from visor_mj.campaign import plots

    rng = np.random.default_rng(seed)
    t = 3600.0 * seed + np.arange(-30.0, 30.0, 0.01)
    pulse = np.exp(-((t - t[len(t) // 2 + 40 * seed]) / 2.0) ** 2)
    names = channels or [c for c in plots._APP1_CHANNELS if c != "time_s"]
    d = {c: scale * (pulse + 0.1 * rng.standard_normal(t.size)) * (k + 1) for k, c in enumerate(names)}
    return dict(d, time_s=t)


def test_a_refilled_app1_figure_draws_the_bytes_of_a_new_one(two_cases):
    """The per-run App. 1 figures of a case refill one figure (its emptied axes drawn into anew,
    plots._emptied): each PNG is byte for byte that of a figure made new for its window, also
    after a window of other limits, and with other series."""
    from visor_mj.campaign import plots
    from visor_mj.fileio import figure_bytes

    plt = plots._pyplot()
    spec = two_cases[0]
    windows = [(0, _app1_window(1, 900.0)), (4, _app1_window(2, 40.0)), (2, _app1_window(3, 7000.0)),
               (5, _app1_window(4, 300.0, ["fz_kN", "eta_m", "f_impact_kN"])),
               (1, _app1_window(5, 300.0, ["fz_kN", "eta_m", "f_steady_kN"]))]   # as many series, others
    fresh = []
    for run, d in windows:
        fig = plots._time_history_figure(plt, run, d, spec)
        fresh.append(figure_bytes(fig))
        plt.close(fig)
    fig = None
    try:
        for (run, d), want in zip(windows, fresh):
            fig = plots._time_history_figure(plt, run, d, spec, fig)
            assert f"(run {run}, " in fig._suptitle.get_text()
            assert figure_bytes(fig) == want
    finally:
        plt.close(fig)
    assert len(set(fresh)) == len(fresh)                 # five different figures
    assert plt.get_fignums() == []                       # no figure left open


def _peak_runs(seed, n_runs, scale, troughs=True):
    """Per-encounter records of ``n_runs`` runs: Rayleigh crests, F_Z and opening moment of size ``scale``."""
    rng = np.random.default_rng(seed)
    runs = []
    for r in range(n_runs):
        n = 3000 + 50 * r
        peaks = {"eta_m": rng.rayleigh(1.0, n), "fz_kN": scale * rng.gumbel(1.0, 0.4, n),
                 "opening_moment_kNm": 3 * scale * rng.gumbel(1.0, 0.5, n)}
        runs.append({"peaks": peaks, "minima": {"eta_m": -rng.rayleigh(1.0, n)} if troughs else {}, "run": r})
    return runs


def test_refilled_app2_and_exceedance_figures_draw_the_bytes_of_new_ones(two_cases):
    """An App. 2 or exceedance figure drawn into the emptied axes of the one before (plots._emptied:
    its axes and ticks kept) is byte for byte the figure made new, after figures of other limits,
    other numbers of runs and cases, with and without troughs and level distributions."""
    from visor_mj.campaign import plots
    from visor_mj.fileio import figure_bytes

    plt = plots._pyplot()
    spec = two_cases[0]
    levels = {"fz_kN": {"edges": np.linspace(-600, 2000, 41), "counts": np.arange(40) ** 2, "hours": 1.0}}
    no_eta = [dict(r, peaks={k: v for k, v in r["peaks"].items() if k != "eta_m"}) for r in _peak_runs(5, 2, 80.0)]
    app2 = [(_peak_runs(1, 6, 900.0), levels), (_peak_runs(2, 3, 40.0, troughs=False), None),
            (no_eta, levels), (_peak_runs(3, 6, 7000.0), levels), (_peak_runs(4, 2, 300.0), None)]
    groups = [[two_cases[0]], two_cases, [two_cases[1]]]
    exceed = [{s.name: _peak_runs(10 + i + j, 3 + j, 500.0 * (i + 1)) for j, s in enumerate(g)}
              for i, g in enumerate(groups)]

    def drawn(make):
        fresh, refilled, fig = [], [], None
        for args in make:
            new = args(None)
            fresh.append(figure_bytes(new))
            plt.close(new)
        try:
            for args in make:
                fig = args(fig)
                refilled.append(figure_bytes(fig))
        finally:
            plt.close(fig)
        return fresh, refilled

    fresh, refilled = drawn([lambda f, r=r, lv=lv: plots.plot_distributions(plt, r, spec, lv, f) for r, lv in app2])
    assert refilled == fresh and len(set(fresh)) == len(fresh)
    fresh, refilled = drawn([lambda f, g=g, r=r: plots._exceedance_figure(plt, "5.4", g, r, f)
                             for g, r in zip(groups, exceed)])
    assert refilled == fresh and len(set(fresh)) == len(fresh)
    assert plt.get_fignums() == []


def test_highest_window_of_lazily_opened_windows_is_that_of_the_loaded_ones(tmp_path, two_cases):
    """The App. 1 figures open the windows files lazily and read F_Z, then the drawn series of one
    window (``names``): the same run, window and values as from the files read whole; of equal
    peaks the first (run 0's window 1, before run 1's windows 0 and 2)."""
    spec = two_cases[0]
    cdir = campaign.case_dir(tmp_path, spec)
    cdir.mkdir(parents=True)
    t = np.arange(0.0, 10.0, 0.5)
    for r, peaks in enumerate(([1.0, 3.0, 2.0], [3.0, 0.5, 3.0])):
        fz = np.array([p * np.sin(t / 10 * np.pi) for p in peaks])
        ds = xr.Dataset({"fz_kN": (("window", "sample"), fz), "eta_m": (("window", "sample"), fz / 100),
                         "heave_m": (("window", "sample"), -fz)},
                        coords={"time_s": (("window", "sample"), np.array([t + 100 * w for w in range(3)]))})
        campaign.save_windows(cdir / f"windows_run{r}.nc", FakeResult({}, ds, [], {}))
    whole = campaign.highest_window(campaign.load_case_windows(tmp_path, spec))
    with campaign.open_case_windows(tmp_path, spec) as wins:
        lazy = campaign.highest_window(wins, names=("fz_kN", "eta_m"))
    assert whole[0] == lazy[0] == 0
    np.testing.assert_array_equal(lazy[1]["time_s"], t + 100)
    assert set(lazy[1]) == {"fz_kN", "eta_m", "time_s"} and "heave_m" in whole[1]
    for k, v in lazy[1].items():
        np.testing.assert_array_equal(v, whole[1][k])


def test_interrupted_campaign_resumes_and_leaves_no_partial_files(tmp_path, two_cases):
    out = tmp_path / "out"
    sim = FakeSim(fail_at=8)            # dies during case 2, run 3
    with pytest.raises(KeyboardInterrupt):
        campaign.run_campaign(two_cases, out, hours=1.0, runs=6, progress=False, simulate=sim,
                              n_boot=10, loader=fake_loader, log=lambda m: None, figures=False)
    c2 = out / "cases" / two_cases[1].name
    assert sorted(p.name for p in c2.glob("run*.npz")) == ["run0.npz", "run1.npz"]
    assert not (c2 / "summary.json").exists()
    assert (out / "cases" / two_cases[0].name / "summary.json").exists()
    leftovers = [p for p in out.rglob("*") if p.name.startswith(".") or p.suffix == ".tmp"]
    assert leftovers == []
    sim2 = FakeSim()
    campaign.run_campaign(two_cases, out, hours=1.0, runs=6, progress=False, simulate=sim2,
                          n_boot=10, loader=fake_loader, log=lambda m: None, figures=False)
    assert sim2.calls == [2, 3, 4, 5]


def test_atomic_write_keeps_old_file_on_failure(tmp_path, monkeypatch):
    p = tmp_path / "a.txt"
    campaign.atomic_write_text(p, "old")

    def boom(src, dst):
        raise OSError("disk full")
    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(OSError):
        campaign.atomic_write_text(p, "new")
    assert p.read_text() == "old" and list(tmp_path.iterdir()) == [p]


def test_reproduce_cli_errors(tmp_path, capsys):
    from visor_mj.cli import main

    assert main(["reproduce", "--cases", "42"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "unknown case" in err[0]
    blocker = tmp_path / "f"
    blocker.write_text("")
    assert main(["reproduce", "--cases", "1", "--out", str(blocker / "x"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not writable" in err[0]
    bad = tmp_path / "bad.toml"
    bad.write_text("[sea]\nhs = -1\nt0 = 8\n")
    assert main(["reproduce", "--cases", str(bad), "--out", str(tmp_path / "o")]) == 2
    assert "hs" in capsys.readouterr().err


def test_shipped_cases_load_with_the_scenario_reader():
    from visor_mj.scenario import load_scenario

    for c in campaign.case_specs():
        sc = load_scenario(c.path)
        assert (sc.sea.hs, sc.sea.t0, sc.ship.speed_kn, sc.ship.heading_deg) == (c.hs_m, c.t0_s, c.speed_kn, c.heading_deg)
        assert sc.bow_wave_total_m() == pytest.approx(c.bow_wave_m + 0.33)


def test_sspa_cli_on_the_synthetic_simulator(capsys):
    from visor_mj.cli import build_parser, sspa

    def sim(sc, run=0, progress=False):
        rng = np.random.default_rng(sc.seed(run))
        n = int(round(sc.run.hours * 3600 / TE))
        return FakeResult({"fz_kN": -W + 75.0 * sc.sea.hs * rng.exponential(1.0, n)}, None, [],
                          {"simulated_s": n * TE})

    args = build_parser().parse_args(["sspa", "--hs", "3.945", "--t0", "8", "--measurement-s",
                                      "19161", "--json", "--quiet", "--runs", "6"])
    assert sspa.main(args, simulate=sim) == 0
    out = json.loads(capsys.readouterr().out)
    n_meas = 19161 / TE
    assert out["encounters_in_measurement"] == pytest.approx(n_meas)
    true = -W + 75.0 * 3.945 * math.log(n_meas)
    assert out["fz_level_kN"] == pytest.approx(true, rel=0.05)
    assert out["compare_kN"] == pytest.approx(out["fz_level_kN"] + 600.0)


def test_reproduce_end_to_end_with_the_simulator(tmp_path):
    """Real simulator, short runs: files are written, and the encounter count agrees with Rice's
    zero up-crossing rate of the drawn encounter spectrum, (1/2 pi) sqrt(m2e/m0e)."""
    pytest.importorskip("visor_mj.sim")
    from visor_mj import seastate
    from visor_mj.cli import main
    from visor_mj.scenario import load_scenario

    out = tmp_path / "o"
    hours = 0.4
    assert main(["reproduce", "--cases", "1", "--hours-per-run", str(hours), "--runs", "2",
                 "--out", str(out), "--json", str(tmp_path / "r.json"), "--quiet"]) == 0
    row = json.loads((tmp_path / "r.json").read_text())["cases"][0]
    assert set(campaign.JSON_KEYS) <= set(row)
    assert row["fz_p1e-3_kN"] > -W                       # a load above the dry-visor weight
    sc = load_scenario(campaign.resolve_cases(["1"])[0].path)
    rate = []
    for r in range(2):
        c = seastate.draw_components(sc.sea.spectrum, hs=sc.sea.hs, t0=sc.sea.t0, n=sc.sea.components,
                                     seed=sc.seed(r), omega_max=sc.sea.omega_max, gamma=sc.sea.gamma)
        we = seastate.encounter_frequency(c.omega, sc.speed_mps, sc.heading_rad)
        rate.append(np.sqrt(np.sum(c.amp**2 * we**2) / np.sum(c.amp**2)) / (2 * np.pi))
    expected = np.mean(rate) * 86400
    assert row["encounters_per_24h"] == pytest.approx(expected, rel=0.12)
    for f in ("table_5_1.csv", "table_5_1.md", "table_4_2.md", "fig_5_4.png", "fig_5_9.png",
              "app1_01_head15_hs4.0_t8.0.png", "app2_01_head15_hs4.0_t8.0.png"):
        assert (out / f).exists()
    assert (out / "cases" / "01_head15_hs4.0_t8.0" / "levels.npz").exists()


def test_runs_on_two_threads_are_bit_identical_to_sequential():
    """simulate_runs with 2 workers (forked processes, and threads) gives the same peaks and
    windows as one run after the other, bit for bit, in run order."""
    import multiprocessing as mp

    from visor_mj.scenario import default_scenario

    sc = default_scenario().with_(run={"hours": 0.1, "runs": 2})
    seq = dict(campaign.simulate_runs(sc, [0, 1], workers=1, progress=False))
    backends = ["thread"] + (["process"] if "fork" in mp.get_all_start_methods() else [])
    for be in backends:
        par = list(campaign.simulate_runs(sc, [1, 0], workers=2, progress=False, backend=be))
        assert [r for r, _ in par] == [1, 0]
        par = dict(par)
        for r in (0, 1):
            assert set(seq[r].peaks) == set(par[r].peaks)
            for k in seq[r].peaks:
                np.testing.assert_array_equal(seq[r].peaks[k], par[r].peaks[k])
            np.testing.assert_array_equal(seq[r].windows.fz_kN.values, par[r].windows.fz_kN.values)
            assert par[r].metadata["scenario"] == sc.to_dict()
    assert not np.array_equal(seq[0].peaks["fz_kN"][:50], seq[1].peaks["fz_kN"][:50])  # two seeds
    with pytest.raises(VisorInputError, match="workers"):
        list(campaign.simulate_runs(sc, [0, 1], workers=0))
    with pytest.raises(VisorInputError, match="backend"):
        list(campaign.simulate_runs(sc, [0, 1], workers=2, backend="gpu"))


def test_parallel_runs_show_one_progress_bar_of_finished_runs(capfd):
    from visor_mj.scenario import default_scenario

    sc = default_scenario().with_(run={"hours": 0.02, "runs": 2})
    out = list(campaign.simulate_runs(sc, [0, 1], workers=2, progress=True, backend="thread"))
    assert [r for r, _ in out] == [0, 1]
    err = capfd.readouterr().err
    assert "runs (2 threads)" in err and "0/2" in err   # tqdm throttles the later updates


def test_the_seat_is_tabulated_after_every_earlier_column():
    """Issue 18: the seat joins the tables that list the lock forces; the columns that existed
    before it keep their places in table_5_1.csv (the seat's come last)."""
    from visor_mj.campaign import summarize_case
    from visor_mj.campaign.io import table_5_1_rows

    rng = np.random.default_rng(3)
    names = ("fz_kN", "opening_moment_kNm", "hinge_fz_kN", "lock_atlantic_kN", "seat_kN")
    peaks = [{c: rng.gamma(2.0, 100.0, 4000) for c in names} for _ in range(2)]
    spec = {"name": "x", "heading_deg": 180.0, "bow_wave_m": 1.0, "speed_kn": 15.0, "hs_m": 4.0, "t0_s": 8.0}
    row = summarize_case(spec, peaks, [3600.0, 3600.0], n_boot=20)
    row["case"] = "x"
    head, body = table_5_1_rows([row])
    i = head.index("fz_p1e-4_weibull_kN")
    assert head[i + 1:] == ["seat_p1e-3_kN", "seat_p1e-3_lo_kN", "seat_p1e-3_hi_kN",
                            "seat_p1e-4_kN", "seat_p1e-4_lo_kN", "seat_p1e-4_hi_kN"]
    assert body[0][head.index("seat_p1e-4_kN")] == row["channels"]["seat_kN"]["p1e-4"]
