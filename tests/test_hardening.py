"""Bad and unusual inputs found by trying the package as a new user would (issue 14).

Each bad input must give a one-line ``visor-mj: error: ...`` on stderr, a non-zero exit and no
file or folder left behind; each physically absurd input must be refused with its criterion.
"""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
import trimesh
from cli_errors import fails as _fails

from visor_mj import seastate as ss
from visor_mj.cli import main
from visor_mj.errors import VisorInputError
from visor_mj.fileio import output_folder
from visor_mj.hull import load_offsets
from visor_mj.scenario import default_scenario, parse_scenario
from visor_mj.visor import visor_mesh

DATA = Path(__file__).parent / "data"



def _scenario(tmp_path, text, name="s.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


# --- wrong answers with exit 0 ---------------------------------------------------------------
@pytest.fixture(scope="module")
def meshes(tmp_path_factory):
    """A good visor mesh and four bad ones that used to run with exit 0."""
    d = tmp_path_factory.mktemp("meshes")
    good = visor_mesh(n_z=12, n_s=16, n_y=12)
    rng = np.random.default_rng(0)
    files = {}
    soup = trimesh.Trimesh(vertices=rng.uniform(0, 10, (60, 3)) + [138, 0, 8],
                           faces=rng.integers(0, 60, (40, 3)), process=False)
    files["garbage"] = soup
    mm = good.copy()
    mm.apply_scale(1000.0)
    files["millimetres"] = mm
    inv = good.copy()
    inv.invert()
    files["inside_out"] = inv
    opened = good.copy()
    opened.update_faces(np.arange(len(opened.faces)) != 3)
    files["open"] = opened
    moved = good.copy()
    moved.apply_translation(-np.asarray(good.bounds[0]))      # its own corner as origin
    files["other_frame"] = moved
    paths = {}
    for k, m in files.items():
        paths[k] = d / f"{k}.stl"
        m.export(paths[k])
    good.export(d / "good.stl")
    paths["good"] = d / "good.stl"
    return paths


@pytest.mark.parametrize("kind,match", [("garbage", "mesh"), ("millimetres", "units"),
                                        ("inside_out", "inverted"), ("open", "watertight"),
                                        ("other_frame", "hull frame")])
def test_a_bad_scenario_mesh_is_refused_before_any_file_is_written(tmp_path, capsys, meshes, kind, match):
    sc = _scenario(tmp_path, f'[visor]\nmesh = "{meshes[kind]}"\n[run]\nhours = 0.01\nruns = 1\n')
    out = tmp_path / "new" / "out"
    _fails(capsys, ["run", str(sc), "--out", str(out), "--no-progress"], match)
    assert not (tmp_path / "new").exists()
    # the same validator serves `visor tables --mesh`
    _fails(capsys, ["visor", "tables", "--mesh", str(meshes[kind]), "--out", str(tmp_path / "t")], match)
    assert not (tmp_path / "t").exists()


def test_the_good_mesh_passes_the_validator(meshes):
    from visor_mj.visor import validate_user_mesh

    m = validate_user_mesh(meshes["good"])
    assert m.is_watertight and m.volume > 0


def test_sea_refuses_a_time_step_that_aliases_the_encounters(capsys):
    msg = _fails(capsys, ["sea", "--dt", "100", "--hours", "24", "--json"], "dt = 100", "encounter period")
    # the bound is 1/10 of the shortest encounter period at 15 kn in head seas (omega 1.72 rad/s)
    we = 1.72 + 1.72**2 / ss.G * 15 * ss.KNOT
    assert f"{2 * math.pi / (10 * we):.3g}" in msg


def test_the_largest_accepted_time_step_still_counts_the_encounters():
    """At the dt bound the up-crossing count agrees with a fine record: the bound is physical."""
    comps = ss.draw_components("jonswap", 4.0, 8.0, n=20, seed=3)
    V, mu = 15 * ss.KNOT, math.pi
    dt_max = 2 * math.pi / (ss.SAMPLES_PER_PERIOD * ss.max_encounter_frequency(1.72, V, mu))
    fine = ss.wave_record_summary(comps, 2.0, V, mu, x=77.14, dt=0.02)
    coarse = ss.wave_record_summary(comps, 2.0, V, mu, x=77.14, dt=0.999 * dt_max)
    assert coarse["encounters"] == pytest.approx(fine["encounters"], rel=0.02)
    with pytest.raises(VisorInputError, match="does not resolve"):
        ss.wave_record_summary(comps, 2.0, V, mu, x=77.14, dt=1.01 * dt_max)


def test_scenario_time_step_must_resolve_the_encounters_in_following_seas_too():
    # a run dt <= 0.1 s is always fine at 15 kn; a faster ship in head seas needs less
    with pytest.raises(VisorInputError, match="run.dt"):
        parse_scenario({"ship": {"speed_kn": 40.0}, "run": {"dt": 0.1}})
    parse_scenario({"ship": {"speed_kn": 40.0, "heading_deg": 0.0}, "run": {"dt": 0.1}})


def test_a_sea_steeper_than_breaking_is_refused_everywhere(capsys):
    # Hs 50 m at T0 8 s: Hs/lambda_p = 0.50, beyond Michell's 0.142
    with pytest.raises(VisorInputError, match="breaking"):
        parse_scenario({"sea": {"hs": 50.0}})
    _fails(capsys, ["sea", "--hs", "50", "--t0", "8", "--json"], "breaking", "Michell")
    _fails(capsys, ["sspa", "--hs", "50", "--t0", "8", "--measurement-s", "1000", "--quiet"], "breaking")
    with pytest.raises(VisorInputError, match="breaking"):
        ss.draw_components("issc", 50.0, 8.0, seed=1)


def test_the_breaking_criterion_is_michells_limit_on_the_peak_wavelength():
    lam_p = ss.G * 8.0**2 / (2 * math.pi)
    assert ss.significant_steepness(0.142 * lam_p, 8.0) == pytest.approx(0.142)
    with pytest.warns(ss.SteepSeaWarning):             # just below breaking: accepted, with a warning
        assert ss.check_sea_steepness(0.99 * 0.142 * lam_p, 8.0) == pytest.approx(0.99 * 0.142)
    with pytest.raises(VisorInputError):
        ss.check_sea_steepness(1.01 * ss.BREAKING_STEEPNESS * lam_p, 8.0)


def test_seas_steeper_than_storms_warn_and_the_campaign_seas_do_not():
    # DNV-RP-C205 3.5.5.4: 1/15 at Tp <= 8 s, 1/25 at Tp >= 15 s
    assert ss.storm_steepness_limit(6.0) == pytest.approx(1 / 15)
    assert ss.storm_steepness_limit(15.0) == pytest.approx(1 / 25)
    with pytest.warns(ss.SteepSeaWarning, match="DNV-RP-C205"):
        ss.check_sea_steepness(6.0, 6.0)                  # Ss = 0.107
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for hs, t0 in ((4.0, 8.0), (5.5, 8.0), (4.5, 8.0), (4.0, 8.5)):   # the Table 5.1 seas
            ss.check_sea_steepness(hs, t0)


def test_cli_warnings_are_one_line(tmp_path, capsys):
    rc = main(["sea", "--hs", "6", "--t0", "6", "--hours", "0.2", "--json"])
    err = capsys.readouterr().err
    assert rc == 0
    lines = [e for e in err.splitlines() if "steeper than real storm seas" in e]
    assert len(lines) == 1 and lines[0].startswith("visor-mj: warning:")


def test_offsets_whose_lpp_disagrees_with_the_stations_are_refused(tmp_path):
    text = (DATA / "wigley3.toml").read_text()
    assert "lpp = 3.0" in text
    for bad in ("3000.0", "0.3"):
        p = tmp_path / f"w{bad}.toml"
        p.write_text(text.replace("lpp = 3.0", f"lpp = {bad}"))
        with pytest.raises(VisorInputError, match="disagrees with the stations"):
            load_offsets(p)
    assert load_offsets(DATA / "wigley3.toml").lpp == 3.0


# --- tracebacks and leftovers ------------------------------------------------------------------
def test_a_run_too_short_for_an_encounter_is_refused_and_leaves_nothing(tmp_path, capsys):
    sc = _scenario(tmp_path, "[run]\nruns = 1\n")
    out = tmp_path / "out"
    _fails(capsys, ["run", str(sc), "--out", str(out), "--hours", "1e-6"], "run.hours", "encounters")
    assert not out.exists()


@pytest.mark.parametrize("text", ["", "a,b\n", "draught_m,volume_m3\n1,2\n3\n", "\x00\xff\xfe binary"])
def test_malformed_tables_give_one_line(tmp_path, capsys, text):
    bad = tmp_path / "bad.csv"
    bad.write_bytes(text.encode("latin-1"))
    _fails(capsys, ["visor", "plot", "--tables", str(bad), str(tmp_path / "x.png")], "tables")
    sc = _scenario(tmp_path, '[visor]\ntables = "bad.csv"\n[run]\nhours = 0.01\nruns = 1\n')
    _fails(capsys, ["run", str(sc), "--out", str(tmp_path / "o"), "--no-progress"], "tables")
    assert not (tmp_path / "o").exists() and not (tmp_path / "x.png").exists()


@pytest.mark.parametrize("argv", [["sea", "--hours", "0.1", "--plot"],
                                  ["rao", str(DATA / "wigley3.toml"), "--omega", "5", "--plot"],
                                  ["visor", "plot"]])
def test_a_figure_with_an_unknown_extension_is_refused(tmp_path, capsys, argv):
    target = tmp_path / "x.xyz"
    _fails(capsys, argv + [str(target)], ".png")
    assert not target.exists()


def test_an_unusable_mujoco_gl_backend_falls_back_with_a_message():
    """MUJOCO_GL=osmesa without libosmesa: a fallback to EGL that says so, not a traceback."""
    from visor_mj.offscreen import probe

    if probe("osmesa"):
        pytest.skip("OSMesa renders on this machine: nothing to fall back from")
    code = ("from visor_mj.offscreen import choose_backend\n"
            "choose_backend()\n"
            "from visor_mj.sim import render\n"
            "print(render.select_backend(verbose=False))\n")
    env = dict(os.environ, MUJOCO_GL="osmesa")
    env.pop("PYOPENGL_PLATFORM", None)
    r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=300)
    assert "Traceback" not in r.stderr, r.stderr
    if probe("egl"):
        assert r.returncode == 0 and r.stdout.strip() == "egl"
        assert "falling back to MUJOCO_GL=egl" in r.stderr and "libosmesa6" in r.stderr
    else:                                                    # pragma: no cover - no EGL either
        assert r.returncode != 0 and "libosmesa6" in r.stderr


def test_output_folder_removes_what_it_created_on_error(tmp_path):
    new = tmp_path / "a" / "b"
    with pytest.raises(RuntimeError):
        with output_folder(new) as f:
            (f / "part.npz").write_bytes(b"x")
            raise RuntimeError("late failure")
    assert not (tmp_path / "a").exists()
    old = tmp_path / "old"
    old.mkdir()
    (old / "keep.txt").write_text("mine")
    with pytest.raises(RuntimeError):
        with output_folder(old):
            raise RuntimeError("late failure")
    assert (old / "keep.txt").read_text() == "mine"


def _run_files(out):
    return sorted(p.name for p in out.iterdir() if "_run" in p.name)


def test_run_resumes_its_own_folder_and_refuses_another_scenarios(tmp_path, capsys):
    sc = _scenario(tmp_path, "[run]\nhours = 0.01\nruns = 2\n")
    out = tmp_path / "out"
    assert main(["run", str(sc), "--out", str(out), "--no-progress"]) == 0
    first = {n: (out / n).read_bytes() for n in _run_files(out)}
    assert set(first) == {"peaks_run0.npz", "peaks_run1.npz", "windows_run0.nc", "windows_run1.nc"}
    # fewer runs into the same folder: the summary still lists every run file there (no stale files)
    assert main(["run", str(sc), "--out", str(out), "--no-progress", "--runs", "1"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert sorted(r["run"] for r in summary["runs"]) == [0, 1]
    # resume: a lost run is simulated again, bit for bit; the other is kept as it was
    (out / "windows_run1.nc").unlink()
    m0 = (out / "peaks_run0.npz").stat().st_mtime_ns
    assert main(["run", str(sc), "--out", str(out), "--no-progress"]) == 0
    assert (out / "peaks_run0.npz").stat().st_mtime_ns == m0
    assert (out / "peaks_run1.npz").read_bytes() == first["peaks_run1.npz"]
    capsys.readouterr()
    # another scenario (here: longer runs) into the same folder is refused, and changes nothing
    _fails(capsys, ["run", str(sc), "--out", str(out), "--hours", "0.02"], "another scenario")
    assert _run_files(out) == sorted(first)
    # run files without a summary (not written by `run`) are refused too
    stray = tmp_path / "stray"
    stray.mkdir()
    (stray / "peaks_run1.npz").write_bytes(b"")
    _fails(capsys, ["run", str(sc), "--out", str(stray)], "no summary.json")


def test_sspa_warns_when_the_record_is_too_short_for_its_level(capsys):
    from visor_mj import stats

    rng = np.random.default_rng(1)
    with pytest.warns(stats.FewPointsWarning, match="too few"):
        stats.sspa_level(rng.exponential(100.0, 46), 180.0, 600.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        stats.sspa_level(rng.exponential(100.0, 30000), 129600.0, 19161.0)   # the README's SSPA case


# --- inputs that are accepted and should not be --------------------------------------------------
@pytest.mark.parametrize("heading", ["400", "-30", "360"])
def test_a_heading_outside_0_360_is_refused_not_wrapped(tmp_path, capsys, heading):
    _fails(capsys, ["sea", "--heading", heading, "--json"], "heading", heading)
    _fails(capsys, ["rao", str(DATA / "wigley3.toml"), "--omega", "5", "--heading", heading, "--json"], "heading")
    _fails(capsys, ["sspa", "--heading", heading, "--hs", "4", "--t0", "8", "--measurement-s", "1000"], "heading")
    with pytest.raises(VisorInputError, match="heading"):
        default_scenario().with_(ship={"heading_deg": float(heading)})


def test_sea_refuses_both_t0_and_t1(capsys):
    _fails(capsys, ["sea", "--t0", "8", "--t1", "6", "--json"], "only one of --t0")
