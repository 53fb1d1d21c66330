"""Panel-method checks (capytaine, the optional 'bem' extra): Hulme (1982) hemisphere, panel
convergence of the visor m33, coarse regeneration of the shipped tables, the user-mesh path."""
from __future__ import annotations

import numpy as np
import pytest

cpt = pytest.importorskip("capytaine")

from visor_mj import bem  # noqa: E402
from visor_mj.visor import VisorGeometry, load_tables, visor_mesh  # noqa: E402

# Hulme, A. (1982) "The wave forces acting on a floating hemisphere undergoing forced periodic
# oscillations", J. Fluid Mech. 121, 443-463, doi:10.1017/S0022112082001980, Table 1 (heave):
# A = a33 / (rho 2/3 pi a^3), B = b33 / (rho omega 2/3 pi a^3) against ka (deep water).
# Values as transcribed in the MarineHydro.jl test suite (symbiotic-engineering/MarineHydro.jl).
HULME_KA = [0.1, 0.5, 1.0, 2.0]
HULME_A = [0.8627, 0.5861, 0.4284, 0.3884]
HULME_B = [0.1816, 0.3391, 0.2484, 0.1031]


def test_hemisphere_heave_matches_hulme_1982_within_2_percent():
    # 1024 hull panels (16 x 64 on the hemisphere) + lid; the constant-panel error is O(h),
    # about +1.5 % here (+2.1 % at 256 panels, +1.2 % at 1600).
    a, b, n = bem.hemisphere_heave(HULME_KA, radius=1.0, resolution=(32, 64), lid=True)
    assert n == 1024
    np.testing.assert_allclose(a, HULME_A, rtol=0.02)
    np.testing.assert_allclose(b, HULME_B, rtol=0.02)


def test_visor_m33_is_panel_converged_at_the_top_draught():
    g = VisorGeometry()
    c1 = bem.visor_coefficients(g, [g.z_top], n=5, progress=False)
    c2 = bem.visor_coefficients(g, [g.z_top], n=7, progress=False)
    assert c2["hull_panels"][0] >= 1.9 * c1["hull_panels"][0]  # panels doubled
    m1, m2 = c1["m33_kg"].max(), c2["m33_kg"].max()
    assert abs(m2 / m1 - 1.0) < 0.03
    assert np.all(c2["b33_kg_per_s"] > 0)  # radiation damping is positive (energy leaves)


def test_coarse_regeneration_reproduces_the_shipped_tables(tmp_path):
    """A coarse run (n=5, ~250 panels per draught; the shipped tables use n=10, ~1000) must give
    the shipped volumes exactly (same mesh, exact clipping) and m33, b33, m11 within 3 %
    where they matter (upper 60 % of the draught range): the coarse-vs-fine panel difference
    measured for this body is 1-2 %, so 3 % leaves a margin yet catches a changed geometry,
    frequency, lid or density."""
    prov = bem.build_tables(VisorGeometry(), tmp_path, n=bem.COARSE_N, progress=False, write_stl=False)
    assert prov["capytaine_version"] == cpt.__version__
    new = load_tables(tmp_path / "visor_hydro.csv")
    old = load_tables()
    np.testing.assert_allclose(new._d, old._d)
    np.testing.assert_allclose(new._vol, old._vol, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(new._awp, old._awp, rtol=1e-9, atol=1e-9)
    sel = new._d > new.z_low + 0.4 * (new.z_top - new.z_low)
    for attr in ("_m33", "_b33", "_m11"):
        np.testing.assert_allclose(getattr(new, attr)[sel], getattr(old, attr)[sel], rtol=0.03, err_msg=attr)


def test_user_mesh_path_agrees_with_the_parametric_path():
    g = VisorGeometry()
    d = [12.5]
    coarse_user_mesh = visor_mesh(g, n_z=12, n_s=16, n_y=10)  # a different panelling
    user = bem.visor_coefficients(coarse_user_mesh, d, n=5, progress=False)
    par = bem.visor_coefficients(g, d, n=7, progress=False)
    np.testing.assert_allclose(user["m33_kg"], par["m33_kg"], rtol=0.03)
    np.testing.assert_allclose(user["b33_kg_per_s"], par["b33_kg_per_s"], rtol=0.03)


def test_too_fine_user_mesh_is_refused_with_a_one_line_error():
    from visor_mj.errors import VisorInputError

    with pytest.raises(VisorInputError, match="max_panels"):
        bem.wetted_trimesh(visor_mesh(), 15.0, n=5)


def test_capytaine_license_is_stated_as_the_installed_package_has_it():
    """pyproject.toml and bem's docstring said GPL-3.0; capytaine 3.x is Apache-2.0 (issue 14, item 8)."""
    import importlib.metadata as md
    from pathlib import Path

    meta = md.metadata("capytaine")
    assert int(meta["Version"].split(".")[0]) >= 3
    declared = [meta.get("License-Expression") or "", (meta.get("License") or "")[:40]]
    declared += [c for c in meta.get_all("Classifier") or [] if c.startswith("License ::")]
    assert any("Apache" in d for d in declared) and not any("GPL" in d for d in declared), declared
    pyproject = (Path(__file__).resolve().parents[1] / "pyproject.toml").read_text()
    capy = [line for line in pyproject.splitlines() if line.startswith("#") and "capytaine" in line]
    for text in capy + [bem.__doc__]:
        assert "GPL" not in text
    assert any("Apache-2.0" in line for line in capy) and "Apache-2.0" in bem.__doc__
