"""``visor-mj rao``: JSON output keys and physics, speed options, plots, one-line input errors."""
from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from visor_mj.cli import main

ROOT = Path(__file__).resolve().parents[1]
WIGLEY = ROOT / "tests" / "data" / "wigley3.toml"
G = 9.80665
KEYS = {"omega", "omega_e", "lambda_over_l", "heave_amp", "heave_phase_deg", "pitch_amp", "pitch_phase_deg",
        "volume_m3", "lcb_m", "awp_m2", "formulation", "sections", "unified"}  # issue 3's keys + the method used


def run_json(capsys, *args):
    assert main(["rao", str(WIGLEY), *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_keys_and_values(capsys):
    d = run_json(capsys, "--froude", "0.3", "--heading", "180", "--lambda-over-l", "1.25", "1.5", "2.0")
    assert set(d) == KEYS
    assert d["formulation"] == "stf" and d["sections"] == "lewis" and d["unified"] is False   # the defaults
    lol = np.array(d["lambda_over_l"])
    np.testing.assert_allclose(lol, [1.25, 1.5, 2.0])
    om = np.array(d["omega"])
    V = 0.3 * math.sqrt(G * 3.0)
    np.testing.assert_allclose(d["omega_e"], om + om**2 / G * V)  # VALC106 eq. 2, head seas
    # Journee (1992) table 8, Wigley III at Fn 0.3: heave 1.28, 1.01, 0.99 (within 15 %)
    np.testing.assert_allclose(d["heave_amp"], [1.28, 1.01, 0.99], rtol=0.15)
    assert d["volume_m3"] == pytest.approx(0.0780, rel=0.01)
    assert d["lcb_m"] == pytest.approx(1.5) and d["awp_m2"] == pytest.approx(0.624, rel=0.01)


def test_speed_kn_equals_froude(capsys):
    V = 0.2 * math.sqrt(G * 3.0)
    a = run_json(capsys, "--froude", "0.2", "--omega", "4", "5")
    b = run_json(capsys, "--speed-kn", str(V / (1852 / 3600)), "--omega", "4", "5")
    np.testing.assert_allclose(a["heave_amp"], b["heave_amp"], rtol=1e-9)
    np.testing.assert_allclose(a["pitch_phase_deg"], b["pitch_phase_deg"], rtol=1e-9)


def test_table_and_plot(tmp_path, capsys):
    png = tmp_path / "rao.png"
    assert main(["rao", str(WIGLEY), "--speed-kn", "2", "--lambda-over-l", "1", "2", "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "heave_m_m" in out and "pitch_rad_m" in out
    assert png.stat().st_size > 1000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_pitch_is_in_rad_per_m_in_the_json_the_table_and_the_plot(capsys):
    """One unit for pitch everywhere (was deg/m in the table and plot, rad/m in the JSON).
    Long waves: the ship follows the wave slope, |pitch| -> k = omega^2/g rad per m of amplitude."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from visor_mj.cli import rao

    args = ["--speed-kn", "0", "--lambda-over-l", "15", "30"]
    d = run_json(capsys, *args)
    k = np.array(d["omega"]) ** 2 / G
    np.testing.assert_allclose(d["pitch_amp"], k, rtol=0.03)
    assert main(["rao", str(WIGLEY), *args]) == 0
    lines = capsys.readouterr().out.splitlines()
    head = next(i for i, l in enumerate(lines) if l.split()[:1] == ["omega_rad_s"])
    col = lines[head].split().index("pitch_rad_m")
    table = np.array([float(l.split()[col]) for l in lines[head + 1:]])
    np.testing.assert_allclose(table, d["pitch_amp"], atol=6e-6)     # printed with 5 decimals
    fig = rao.rao_figure(plt, "w", 0.0, 180.0, d)
    try:
        ax = fig.axes[1]
        assert "rad/m" in ax.get_ylabel() and "deg" not in ax.get_ylabel()
        y = ax.lines[0].get_ydata()
        o = np.argsort(d["omega"])
        np.testing.assert_allclose(y, np.array(d["pitch_amp"])[o], rtol=1e-12)
    finally:
        plt.close(fig)


@pytest.mark.parametrize("edit, needle", [
    (lambda s: s.replace("draught_fwd = 0.1875", "draught_fwd = 5.0"), "above the highest waterline"),
    (lambda s: s.replace("kyy = 0.75\n", ""), "missing key 'loading.kyy'"),
    (lambda s: s.replace("half_breadth = [\n  [", "half_breadth = [\n  [1.0, "), "ragged"),
    (lambda s: s.replace("half_breadth = [\n  [0", "half_breadth = [\n  [-0.5"), "negative breadth"),
])
def test_bad_offsets_give_one_line_error(tmp_path, edit, needle):
    bad = tmp_path / "bad.toml"
    text = WIGLEY.read_text()
    new = edit(text)
    assert new != text
    bad.write_text(new)
    p = subprocess.run([sys.executable, "-m", "visor_mj.cli", "rao", str(bad), "--omega", "3"],
                       capture_output=True, text=True)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("visor-mj: error:") and needle in lines[0]
    assert "Traceback" not in p.stderr


def test_bad_numbers(capsys):
    assert main(["rao", str(WIGLEY), "--omega", "-1"]) == 2
    assert "--omega" in capsys.readouterr().err
    assert main(["rao", str(WIGLEY), "--speed-kn", "-3", "--omega", "2"]) == 2
    assert "--speed-kn" in capsys.readouterr().err


def test_help():
    p = subprocess.run([sys.executable, "-m", "visor_mj.cli", "rao", "--help"], capture_output=True, text=True)
    assert p.returncode == 0 and "--lambda-over-l" in p.stdout and "Salvesen" in p.stdout and "--unified" in p.stdout


def test_unified_option(capsys):
    """--unified at zero speed: Wigley III heave at lambda/L = 1 moves from 0.290 (strip theory, and
    Journee's experiment 0.29) to 0.278 and at 2.0 stays 0.78; at speed it is a one-line error."""
    s = run_json(capsys, "--lambda-over-l", "1", "2")
    u = run_json(capsys, "--lambda-over-l", "1", "2", "--unified")
    assert u["unified"] is True and s["unified"] is False
    assert abs(u["heave_amp"][0] / s["heave_amp"][0] - 1) > 0.02
    np.testing.assert_allclose(u["heave_amp"], [0.29, 0.74], rtol=0.15)   # Journee (1992) table 10
    assert main(["rao", str(WIGLEY), "--froude", "0.2", "--omega", "4", "--unified"]) == 2
    err = capsys.readouterr().err
    assert "zero speed" in err and len(err.strip().splitlines()) == 1
