"""RAOResult (visor_mj.strip): every field named in the one attribute table, and to_dataset() taking
its units and long names from there (issue 15)."""
from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest

from visor_mj.attributes import CONVENTIONS, RAO_ATTRS
from visor_mj.strip import LewisWarning, RAOResult, estonia_raos

cf_units = pytest.importorskip("cf_xarray.units")
pytest.importorskip("pint_xarray")
UREG = cf_units.units


@pytest.fixture(scope="module")
def result():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LewisWarning)
        return estonia_raos(np.array([0.4, 0.7, 1.0]), speed_mps=7.7, heading_rad=math.pi)


def test_every_field_is_in_the_table_and_documented():
    names = [f.name for f in dataclasses.fields(RAOResult)]
    assert set(names) == set(RAO_ATTRS)                  # no field without attributes, no stale entry
    for name in names:
        units, long_name = RAO_ATTRS[name]
        assert long_name.strip() and long_name != name
        if units is not None:
            UREG.Unit(units)                              # parses in the CF registry
        assert f"    {name} : " in RAOResult.__doc__      # the docstring's field list comes from the table
    assert "phase lag" in RAOResult.__doc__


def test_to_dataset_carries_the_values_and_the_table_attributes(result):
    ds = result.to_dataset()
    assert ds.attrs["Conventions"] == CONVENTIONS
    assert list(ds["omega"].values) == [0.4, 0.7, 1.0]
    for name, (units, long_name) in RAO_ATTRS.items():
        value = getattr(result, name)
        if units is None:
            assert ds.attrs[name] == (int(value) if isinstance(value, bool) else value)
            continue
        assert ds[name].attrs == {"units": units, "long_name": long_name}
        np.testing.assert_array_equal(ds[name].values, np.ravel(value))
    assert set(ds["omega_e"].dims) == {"omega"} and "omega_e" in ds.coords
    assert ds["heave"].dtype.kind == "c"
    q = ds.pint.quantify()
    assert q["a55"].pint.units == UREG.Unit("kg m2")


def test_meta_is_made_of_the_named_fields(result):
    assert result.meta == {"n_sections": result.n_sections, "n_multipoles": 10, "formulation": "stf",
                           "sections": "lewis", "n_terms": 2, "unified": False}
    assert result.formulation_key == "stf" and result.transom_terms is True
