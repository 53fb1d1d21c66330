"""The campaign on one pool of workers (visor_mj.campaign.pool) against the campaign case after case.

Both paths must write the same files: the tables and the case summaries byte for byte, the run
records, level distributions and windows array for array (the run files differ only in their wall
time). A resumed pooled campaign must give the same files again; and the prepared Simulator
that the pool's level and member runs go through (:meth:`Simulator.for_scenario`) must give what a
Simulator made afresh for their scenario gives.
"""
from __future__ import annotations

import filecmp
import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from visor_mj import campaign
from visor_mj.errors import VisorInputError
from visor_mj.scenario import default_scenario
from visor_mj.sim import Simulator


def _same_outputs(a: Path, b: Path) -> None:
    files = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    assert files == sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file())
    for rel in files:
        fa, fb = a / rel, b / rel
        if rel.name == "campaign.json":
            da, db = (json.loads(f.read_text()) for f in (fa, fb))
            da.pop("wall_s"), db.pop("wall_s")
            assert da == db
        elif fa.suffix in (".csv", ".md", ".json"):
            assert filecmp.cmp(fa, fb, shallow=False), rel
        elif fa.suffix == ".npz":
            with np.load(fa) as za, np.load(fb) as zb:
                assert za.files == zb.files, rel
                for k in za.files:
                    if k != "info_json":                    # its metadata holds the wall time
                        assert np.array_equal(za[k], zb[k], equal_nan=True), (rel, k)
        elif fa.suffix == ".nc":
            assert xr.load_dataset(fa).identical(xr.load_dataset(fb)), rel
        else:                                               # pragma: no cover
            raise AssertionError(f"unexpected file {rel}")


@pytest.mark.slow
def test_the_pooled_campaign_writes_what_the_case_after_case_campaign_writes_and_resumes(tmp_path):
    cases = campaign.resolve_cases(["1", "7", "9"])       # 1 and 7: one bundle a seed (test below)
    kw = dict(hours=0.05, runs=2, progress=False, figures=False, ensemble=2, log=lambda m: None)
    campaign.run_campaign(cases, tmp_path / "serial", workers=1, **kw)
    campaign.run_campaign(cases, tmp_path / "pool", workers=2, **kw)
    _same_outputs(tmp_path / "serial", tmp_path / "pool")
    # an interrupted pooled campaign: a run, a member run, a level file and a summary lost
    c1, c9 = (campaign.case_dir(tmp_path / "pool", s) for s in (cases[0], cases[2]))
    for f in (c1 / "run1.npz", c1 / "summary.json", c9 / "levels.npz", c9 / "ensemble" / "m1_run0.npz",
              c9 / "summary.json"):
        f.unlink()
    campaign.run_campaign(cases, tmp_path / "pool", workers=2, **kw)
    _same_outputs(tmp_path / "serial", tmp_path / "pool")


def test_a_simulator_for_another_scenario_runs_as_one_made_for_it():
    sc = default_scenario().with_(run={"hours": 0.05})
    sim = Simulator(sc)
    other = sc.with_(sea={"seeds": [21, 22]}, run={"hours": 0.02, "runs": 2},
                     output={"windows_per_run": 0, "full_series": True, "channels": ["fz_kN"]})
    got = sim.for_scenario(other).run(1, progress=False)
    want = Simulator(other).run(1, progress=False)
    assert got.metadata["seed"] == 22 and got.windows.sizes["window"] == 0
    for k, v in want.peaks.items():
        assert np.array_equal(got.peaks[k], v), k
    assert got.series.identical(want.series)
    assert sim.sc is sc                                     # the original is left as it was
    with pytest.raises(VisorInputError, match="differs from"):
        sim.for_scenario(sc.with_(sea={"hs": 5.0}))


@pytest.mark.slow
def test_a_ctrl_c_stops_the_pooled_campaign_in_one_line_and_it_resumes(tmp_path):
    """Ctrl-C reaches the whole process group: the parent says so in one line (exit 130), the
    workers leave without tracebacks or temporary files, and the next call resumes the runs."""
    import os
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "visor_mj", "reproduce", "--cases", "1", "--hours-per-run", "6", "--runs", "6",
           "--workers", "2", "--no-figures", "--quiet", "--out", str(out)]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True)
    cdir = out / "cases" / "01_head15_hs4.0_t8.0"
    t0 = time.monotonic()
    while not list(cdir.glob("run*.npz")) and p.poll() is None and time.monotonic() - t0 < 120:
        time.sleep(0.05)
    assert p.poll() is None, "the campaign ended before it could be interrupted"
    os.killpg(p.pid, signal.SIGINT)
    text = p.communicate(timeout=120)[0].decode()
    assert p.returncode == 130, text
    assert text.strip().splitlines() == ["visor-mj: interrupted"], text
    assert not [f for f in out.rglob("*") if f.name.startswith(".")]
    done = sorted(f.name for f in cdir.glob("run*.npz"))
    assert 1 <= len(done) < 6
    assert subprocess.run(cmd, capture_output=True).returncode == 0
    assert len(list(cdir.glob("run*.npz"))) == 6 and (cdir / "summary.json").exists()


def test_the_pool_bundles_the_runs_of_a_seed_that_share_their_strip_theory_longest_first(tmp_path):
    """Cases 1 and 7 differ only in Hs (their runs draw the same frequencies: one RAO call a seed),
    case 9 in its heading: the pool's jobs are bundled by seed over 1 and 7, the level runs with
    run 0 (the same seed), every job once, the bundles of most simulated hours first."""
    from visor_mj.campaign.plan import plan_case
    from visor_mj.campaign.pool import _jobs
    from visor_mj.sim.inputs import shipped_hull_raos

    cases = campaign.resolve_cases(["1", "7", "9"])
    plans = [plan_case(s, tmp_path, 0.05, 3, ensemble=2) for s in cases]
    bundles = _jobs(plans)
    jobs = [j for b in bundles for j in b]
    want = [(k, ci, i) for ci, p in enumerate(plans)
            for k, n in (("run", len(p.todo)), ("member", len(p.members.todo)), ("levels", 1)) for i in range(n)]
    assert sorted(jobs) == sorted(want) and len(jobs) == len(want)
    sets = [set(b) for b in bundles]
    assert {("run", 0, 0), ("run", 1, 0), ("levels", 0, 0), ("levels", 1, 0)} in sets
    assert {("run", 0, 2), ("run", 1, 2)} in sets and {("run", 2, 2)} in sets
    assert {("member", 0, 1), ("member", 1, 1)} in sets
    hours = [sum((plans[ci].levels if k == "levels" else plans[ci].scenario).run.hours for k, ci, _ in b)
             for b in bundles]
    assert hours == sorted(hours, reverse=True)
    # one bundle, one call of the strip theory: the runs of a bundle ask for the same RAOs
    s0, s1 = (Simulator.from_scenario(plans[c].scenario) for c in (0, 1))
    shipped_hull_raos.cache_clear()
    for sim in (s0, s1):
        sim._transfer(sim.components(2).omega)
    assert shipped_hull_raos.cache_info().misses == 1 and shipped_hull_raos.cache_info().hits == 1
