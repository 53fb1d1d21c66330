"""Scenario TOML files (visor_mj.scenario)."""
import math

import pytest

from visor_mj.errors import VisorInputError
from visor_mj.scenario import default_scenario, load_scenario


def test_default_is_the_valc106_base_case():
    sc = default_scenario()
    assert sc.ship.heading_deg == 180.0 and sc.ship.speed_kn == 15.0
    assert sc.sea.hs == 4.0 and sc.sea.t0 == 8.0 and sc.sea.spectrum == "jonswap" and sc.sea.components == 20
    assert sc.bow_wave_total_m() == pytest.approx(1.0 + 0.33)
    assert sc.run.runs == 6 and sc.run.hours == 6.0 and sc.n_steps() == 6 * 3600 * 100
    assert sc.speed_mps == pytest.approx(15 * 1852 / 3600) and sc.heading_rad == pytest.approx(math.pi)


def test_load_full_file_and_relative_paths(tmp_path):
    (tmp_path / "bw.csv").write_text("speed_kn,bow_wave_m\n10,0.4\n15,1.0\n")
    p = tmp_path / "case.toml"
    p.write_text("""
name = "bow12"
[sea]
spectrum = "issc"
hs = 5.5
t0 = 8.5
components = 40
seeds = [1, 2]
[ship]
speed_kn = 12.0
heading_deg = 150.0
[run]
hours = 0.5
runs = 2
dt = 0.005
method = "exact"
[visor]
bow_wave_table = "bw.csv"
horizontal_model = "pressure"
lock_capacity_kN = { atlantic = 100 }
[output]
channels = ["fz_kN", "hinge_fz_kN"]
windows_per_run = 2
""")
    sc = load_scenario(p)
    assert sc.name == "bow12" and sc.sea.seeds == (1, 2) and sc.seed(1) == 2
    assert sc.visor.bow_wave_table == str(tmp_path / "bw.csv")
    assert sc.bow_wave_total_m() == pytest.approx(0.4 + 0.6 * 2 / 5 + 0.33)  # interpolated at 12 kn
    assert sc.visor.lock_capacity_kN["atlantic"] == 100 and sc.visor.lock_capacity_kN["side_port"] > 700
    assert sc.run.method == "exact" and sc.run.dt == 0.005


def test_default_bow_wave_from_speed_table():
    sc = default_scenario().with_(ship={"speed_kn": 12.0})
    assert sc.bow_wave_total_m() == pytest.approx(0.65 + 0.33)


@pytest.mark.parametrize("text,word", [
    ("[sea]\nhs = -1\n", "sea.hs"),
    ("[sea]\nhs = 0\n", "sea.hs"),
    ("[sea]\nspectrum = 'pm'\n", "sea.spectrum"),
    ("[sea]\nfoo = 1\n", "foo"),
    ("[boat]\n", "boat"),
    ("[run]\nmethod = 'slow'\n", "run.method"),
    ("[run]\nruns = 7\n", "seeds"),
    ("[run]\ndt = 0.5\n", "run.dt"),
    ("[ship]\nsections = 'frank'\n", "ship.sections"),
    ("[ship]\nstrip_formulation = 'scores'\n", "ship.strip_formulation"),
    ("[ship]\nunified = 1\n", "ship.unified"),
    ("[ship]\nunified = true\n", "speed_kn = 0"),          # the default speed is 15 kn
    ("[visor]\nlock_capacity_kN = { bow = 1 }\n", "bow"),
    ("[visor]\nlock_capacity_kN = { atlantic = -1 }\n", "atlantic"),
    ("[visor]\ntables = 'nope.csv'\n", "visor.tables"),
    ("[output]\nchannels = ['force']\n", "force"),
    ("[sea]\nhs = \n", "invalid TOML"),
])
def test_bad_input_is_one_line_error(tmp_path, text, word):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(VisorInputError) as exc:
        load_scenario(p)
    msg = str(exc.value)
    assert word in msg and "\n" not in msg


def test_missing_file():
    with pytest.raises(VisorInputError, match="not found"):
        load_scenario("/nonexistent/case.toml")


def test_the_generated_schema_documents_every_key_and_is_the_default_scenario():
    """The schema of the docs and of `run --help` is made from the dataclasses: every key has its
    comment, and the file it shows (commented keys left out) is the default scenario."""
    import dataclasses
    import tomllib

    from visor_mj import scenario as S

    sc = S.default_scenario()
    for f in dataclasses.fields(S.Scenario):
        if f.name in ("name", "source"):
            continue
        for g in dataclasses.fields(getattr(sc, f.name)):
            assert S.FIELD_DOCS.get(f"{f.name}.{g.name}"), f"{f.name}.{g.name} has no comment in FIELD_DOCS"
    parsed = S.parse_scenario(tomllib.loads(S.scenario_schema()))
    for f in dataclasses.fields(S.Scenario):
        if f.name == "source":
            continue
        a, b = getattr(parsed, f.name), getattr(sc, f.name)
        if f.name == "name":
            assert a == b
            continue
        for g in dataclasses.fields(a):
            x, y = getattr(a, g.name), getattr(b, g.name)
            if isinstance(y, dict):
                assert x.keys() == y.keys() and all(abs(x[k] - y[k]) < 1e-5 for k in y)
            else:
                assert x == y, f"{f.name}.{g.name}"
    assert "{schema}" not in S.__doc__ and "[physics]" in S.__doc__
