"""Ensembles in the campaign (issue 13): ``visor-mj reproduce --ensemble K``.

The spread over the seed sets is checked against a case with a known answer (the largest of N
Rayleigh peaks); the member runs against the same seeds run as an ordinary case (so the seeds of
each member and the level estimator are right, and the member runs' lack of windows does not
change their maxima); resume and the tables of a run without ``--ensemble`` against the ones
written before.
"""
from __future__ import annotations

import json

import numpy as np
import pytest
from cli_errors import fails

from visor_mj import campaign
from visor_mj.campaign.ensemble import ENSEMBLE_CHANNELS, ensemble_summary, member_levels, member_scenario
from visor_mj.errors import VisorInputError
from visor_mj.scenario import load_scenario
from visor_mj.sweep import member_seeds


def test_the_spread_of_the_largest_of_n_rayleigh_peaks_has_its_closed_form_quantiles():
    """Members whose "level" is the largest of N Rayleigh(σ) peaks: the maximum has the CDF
    F(x)^N, so its q-quantile is σ sqrt(−2 ln(1 − q^(1/N))). The 5/95 % spread of the summary
    must match within a few standard errors of a sample quantile, sqrt(q(1−q)/M)/f(x_q)."""
    rng = np.random.default_rng(5)
    sigma, n, m = 300.0, 2000, 4000
    top = rng.rayleigh(sigma, (m, n)).max(axis=1)
    members = [{"fz_kN": {"p1e-3": float(v), "p1e-4": float(v)}} for v in top]
    s = ensemble_summary(members)
    assert s["members"] == m and s["quantiles"] == [0.05, 0.95]
    for q, got in zip((0.05, 0.95), s["fz_kN"]["p1e-4_spread"]):
        x = sigma * np.sqrt(-2 * np.log(1 - q ** (1 / n)))
        u = np.exp(-x**2 / (2 * sigma**2))
        pdf = n * (1 - u) ** (n - 1) * u * x / sigma**2        # d/dx F(x)^N
        se = np.sqrt(q * (1 - q) / m) / pdf
        assert abs(got - x) < 4 * se, (q, got, x, se)
    assert s["fz_kN"]["p1e-4"][0] == top[0]                      # member 0 first
    assert s["fz_kN"]["p1e-4_spread"][0] < s["fz_kN"]["p1e-4_median"] < s["fz_kN"]["p1e-4_spread"][1]


def test_member_scenario_lays_the_members_seeds_end_to_end():
    sc = load_scenario(campaign.resolve_cases(["1"])[0].path).with_(run={"runs": 3})
    ms = member_scenario(sc, 4)
    assert ms.run.runs == 9
    for m in (1, 2, 3):
        for r in range(3):
            assert ms.seed((m - 1) * 3 + r) == member_seeds(sc.sea.seeds[:3], m)[r]
    assert ms.output.windows_per_run == 0 and not ms.output.full_series
    assert "fz_kN" in ms.output.channels and set(ms.output.channels) <= set(ENSEMBLE_CHANNELS)


@pytest.mark.slow
def test_a_member_equals_its_seeds_run_as_a_case_and_resumes(tmp_path, capsys):
    """Member 1 of ``--ensemble 2`` has the levels of the case run on member 1's seeds; a second
    call resumes every member run; a later run without --ensemble writes the old tables."""
    from visor_mj.cli import main

    spec = campaign.resolve_cases(["1"])[0]
    args = ["--hours-per-run", "0.1", "--runs", "2", "--quiet", "--no-figures", "--workers", "1"]
    assert main(["reproduce", "--cases", "1", "--out", str(tmp_path / "plain")] + args) == 0
    assert "table_4_2.md (" in capsys.readouterr().err          # --no-figures: no "and figures"
    plain = {f: (tmp_path / "plain" / f).read_bytes() for f in ("table_5_1.csv", "table_5_1.md")}
    out = tmp_path / "ens"
    assert main(["reproduce", "--cases", "1", "--out", str(out), "--ensemble", "2"] + args) == 0
    row = json.loads((out / "campaign.json").read_text())["cases"][0]
    e = row["ensemble"]
    assert e["members"] == 2
    assert e["fz_kN"]["p1e-4"][0] == row["fz_p1e-4_kN"]          # member 0: the fixed seeds

    seeds = member_seeds(load_scenario(spec.path).sea.seeds, 1)   # per seed: the first two are those of runs 0, 1
    text = spec.path.read_text().replace("seeds = [11, 12, 13, 14, 15, 16]", f"seeds = {list(seeds)}")
    assert text != spec.path.read_text()
    alone = tmp_path / "member1.toml"
    alone.write_text(text)
    assert main(["reproduce", "--cases", str(alone), "--out", str(tmp_path / "m1")] + args) == 0
    m1 = json.loads((tmp_path / "m1" / "campaign.json").read_text())["cases"][0]
    assert e["fz_kN"]["p1e-4"][1] == m1["fz_p1e-4_kN"]
    assert e["fz_kN"]["p1e-3"][1] == m1["fz_p1e-3_kN"]

    files = sorted((out / "cases" / spec.name / "ensemble").glob("*.npz"))
    assert [f.name for f in files] == ["m1_run0.npz", "m1_run1.npz"]
    stamps = [f.stat().st_mtime_ns for f in files]
    (out / "cases" / spec.name / "summary.json").unlink()          # the case again, members resumed
    assert main(["reproduce", "--cases", "1", "--out", str(out), "--ensemble", "2"] + args) == 0
    assert [f.stat().st_mtime_ns for f in files] == stamps
    assert json.loads((out / "campaign.json").read_text())["cases"][0]["ensemble"] == e
    assert "spread" in (out / "table_5_1.md").read_text()
    assert main(["reproduce", "--cases", "1", "--out", str(out)] + args) == 0
    assert {f: (out / f).read_bytes() for f in plain} == plain


def test_member_levels_use_the_tables_estimator():
    rng = np.random.default_rng(1)
    runs = [{"fz_kN": rng.exponential(100.0, 3000)} for _ in range(2)]
    lv = member_levels(runs, ["fz_kN", "absent_kN"])
    assert set(lv) == {"fz_kN"}
    row = campaign.summary.channel_levels([r["fz_kN"] for r in runs], n_boot=2)
    assert lv["fz_kN"] == {"p1e-3": row["p1e-3"], "p1e-4": row["p1e-4"]}


def test_bad_ensemble_or_workers_is_a_one_line_error_and_leaves_no_folder(capsys, tmp_path):
    for opt in ("--ensemble", "--workers"):
        out = tmp_path / opt.strip("-") / "o"
        fails(capsys, ["reproduce", "--cases", "1", opt, "0", "--out", str(out), "--quiet"], opt)
        assert not out.exists()


def test_an_ensemble_needs_the_packages_simulator(tmp_path):
    spec = campaign.resolve_cases(["1"])[0]
    with pytest.raises(VisorInputError, match="ensemble"):
        campaign.run_case(spec, tmp_path, hours=0.1, runs=2, simulate=lambda *a, **k: None, ensemble=2)
