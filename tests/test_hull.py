"""Offsets loading, validation and hydrostatics (visor_mj.hull).

Physics checks against closed forms: a box barge and the Wigley hull III (Journee 1992: volume
0.0780 m3, Awp 0.6240 m2, KB = 5d/8; tests/data/wigley_journee1992.json, cited in
tests/data/README.md).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from visor_mj.errors import VisorInputError
from visor_mj.hull import Hull, hydrostatics, load_offsets, write_offsets
from visor_mj.validation.wigley import write_wigley_offsets

DATA = Path(__file__).resolve().parent / "data"
G = 9.80665


def box(L=10.0, B=2.0, D=2.0, T=1.0, ta=None, tf=None, kg=1.5):
    x = np.linspace(0, L, 41)
    z = np.linspace(0, D, 5)
    y = np.full((x.size, z.size), B / 2)
    return Hull("box", L, x, z, y, ta or T, tf or T, kg, 3.0, 1025.0, None)


def test_box_barge_closed_form():
    h = box()
    hs = hydrostatics(h)
    L, B, T = 10.0, 2.0, 1.0
    assert hs.volume_m3 == pytest.approx(L * B * T, rel=1e-12)
    assert hs.lcb_m == pytest.approx(5.0)
    assert hs.awp_m2 == pytest.approx(L * B)
    assert hs.kb_m == pytest.approx(T / 2)
    assert hs.bml_m == pytest.approx(B * L**3 / 12 / (L * B * T), rel=0.005)  # trapezoid rule on 41 stations
    assert hs.c33 == pytest.approx(1025 * G * L * B)
    assert hs.c35 == pytest.approx(0.0, abs=1e-6 * hs.c33)
    il = B * L**3 / 12
    assert hs.c55 == pytest.approx(1025 * G * (il + L * B * T * (T / 2 - 1.5)), rel=0.005)


def test_trimmed_box_volume_and_lcb():
    # linear draught 0.5 (AP) .. 1.5 (FP): volume L B Tmean, centroid of a trapezoid
    h = box(ta=0.5, tf=1.5)
    hs = hydrostatics(h)
    assert hs.volume_m3 == pytest.approx(10 * 2 * 1.0, rel=1e-9)
    assert hs.lcb_m == pytest.approx(10 * (0.5 + 2 * 1.5) / (3 * (0.5 + 1.5)), rel=1e-3)  # trapezoid rule
    assert h.draught_at(5.0) == pytest.approx(1.0)


def test_wigley_offsets_match_journee_particulars():
    h = load_offsets(DATA / "wigley3.toml")
    hs = hydrostatics(h)
    assert hs.volume_m3 == pytest.approx(0.0780, rel=0.01)
    assert hs.awp_m2 == pytest.approx(0.6240, rel=0.01)
    assert hs.kb_m == pytest.approx(5 * 0.1875 / 8, rel=0.01)
    assert hs.lcb_m == pytest.approx(1.5, abs=1e-9)


def test_shipped_wigley_offsets_regenerate(tmp_path):
    p = tmp_path / "w.toml"
    write_wigley_offsets(p)
    a = load_offsets(p)
    b = load_offsets(DATA / "wigley3.toml")
    np.testing.assert_allclose(a.half_breadth, b.half_breadth, atol=1e-6)
    np.testing.assert_allclose(a.x, b.x)


def test_roundtrip(tmp_path):
    h = box(ta=0.8, tf=1.2)
    p = tmp_path / "b.toml"
    write_offsets(p, h)
    g = load_offsets(p)
    assert hydrostatics(g).volume_m3 == pytest.approx(hydrostatics(h).volume_m3)


GOOD = """
[ship]
name = "t"
lpp = 10.0
[loading]
draught_aft = 1.0
draught_fwd = 1.0
kg = 1.0
kyy = 2.5
rho = 1025.0
[offsets]
x = [0.0, 5.0, 10.0]
z = [0.0, 1.0, 2.0]
half_breadth = [[0.5, 1.0, 1.0], [1.0, 1.0, 1.0], [0.5, 1.0, 1.0]]
"""


@pytest.mark.parametrize("edit, needle", [
    (lambda s: s.replace("[0.5, 1.0, 1.0], [1.0, 1.0, 1.0]", "[0.5, 1.0], [1.0, 1.0, 1.0]"), "ragged"),
    (lambda s: s.replace("[1.0, 1.0, 1.0], [0.5", "[1.0, -1.0, 1.0], [0.5"), "negative breadth"),
    (lambda s: s.replace("draught_fwd = 1.0", "draught_fwd = 2.5"), "above the highest waterline"),
    (lambda s: s.replace("kg = 1.0\n", ""), "missing key 'loading.kg'"),
    (lambda s: s.replace("x = [0.0, 5.0, 10.0]", "x = [0.0, 5.0, 4.0]"), "strictly increasing"),
    (lambda s: s.replace("lpp = 10.0", "lpp = -1"), "ship.lpp"),
    (lambda s: s + "\n[[[", "invalid TOML"),
])
def test_bad_offsets_one_line_error(tmp_path, edit, needle):
    p = tmp_path / "bad.toml"
    p.write_text(edit(GOOD))
    with pytest.raises(VisorInputError) as ei:
        load_offsets(p)
    msg = str(ei.value)
    assert needle in msg
    assert "\n" not in msg


def test_good_offsets_load(tmp_path):
    p = tmp_path / "good.toml"
    p.write_text(GOOD)
    h = load_offsets(p)
    assert h.lcg_m == pytest.approx(5.0)
    assert h.mass_kg == pytest.approx(1025 * hydrostatics(h).volume_m3)


def test_missing_file():
    with pytest.raises(VisorInputError, match="cannot read offsets file"):
        load_offsets("/nonexistent/offsets.toml")
