"""Hinge and lock geometry as data (models/estonia/visor_attachments.toml, issue 18 deliverable 5)."""
from __future__ import annotations

import numpy as np
import pytest

from visor_mj.cli import main
from visor_mj.errors import VisorInputError
from visor_mj.visor import ATTACHMENTS_TOML, VisorAttachments, load_attachments, stem_normal_force_arm


def test_every_number_of_the_data_file_has_a_source():
    a = load_attachments()
    keys = {"visor.mass_t", "hinges.x_m", "hinges.y_m", "hinges.z_m"}
    keys |= {f"locks.{k}.{c}" for k in ("atlantic", "side_port", "side_starboard")
             for c in ("x_m", "y_m", "z_m", "capacity_t")}
    assert keys <= set(a.sources) and all(a.sources[k].strip() for k in keys)
    assert a.mass_kg == 60000.0 and set(a.locks) == {"atlantic", "side_port", "side_starboard"}


def test_the_shipped_hinges_give_the_valc106_force_line_its_3_m_arm():
    """VALC106 §5.3: the total force about 11.5 m above the baseline, nearly normal to the stem, has
    a moment arm of about 3 m about the hinges, and opens the visor."""
    assert stem_normal_force_arm(load_attachments(), 11.5) == pytest.approx(3.0, abs=0.05)
    # the 1995 reproduction's hinges (2 m aft of the back bulkhead) give more than twice that
    assert stem_normal_force_arm(VisorAttachments(), 11.5) > 7.0


def test_the_arm_is_the_perpendicular_distance_from_the_hinge_to_the_force_line():
    a = load_attachments()
    g = a.geom
    t = np.array([g.x_stem_top - g.x_stem_foot, g.z_top - g.z_low])
    t /= np.linalg.norm(t)                       # along the stem; the force is normal to it
    p = np.array([float(g.stem_x(11.5)), 11.5])
    h = a.hinges["port"][[0, 2]]
    # distance from h to the line through p normal to the stem = |(p - h) . t|
    assert abs(stem_normal_force_arm(a, 11.5)) == pytest.approx(abs((p - h) @ t), rel=1e-12)


def test_bad_attachment_files_give_one_line(tmp_path):
    text = ATTACHMENTS_TOML.read_text()
    cases = {
        "nosource.toml": text.replace('mass_t = { value = 60.0, source = "VALC106 §3.3, eq. 7 (the visor mass)" }',
                                      "mass_t = 60.0"),
        "offvisor.toml": text.replace("x_m = { value = 140.15,", "x_m = { value = 100.0,"),
        "broken.toml": text + "\n[[[",
    }
    for name, body in cases.items():
        assert body != text
        p = tmp_path / name
        p.write_text(body)
        with pytest.raises(VisorInputError) as exc:
            load_attachments(p)
        assert "\n" not in str(exc.value)


def test_the_cli_prints_both_arms(capsys):
    assert main(["visor", "attachments"]) == 0
    out = capsys.readouterr().out
    a0, a1 = stem_normal_force_arm(VisorAttachments()), stem_normal_force_arm(load_attachments())
    assert f"valc106 hinges {a0:6.2f} m    data file {a1:6.2f} m" in out
