"""visor-mj: wave loads on a ship's bow visor.

Reproduces VTT report VALC106 (Karppinen, Rintala & Rantanen 1995), "MV Estonia accident
investigation: numerical predictions of wave loads on the bow visor", and extends it with a
MuJoCo rigid-body model of the hull, the hinged visor and its instrumented locks.

Modules, in the order of the physics chain:

- :mod:`visor_mj.seastate`  -- spectra, irregular-wave synthesis, encounter kinematics (VALC106 3.1)
- :mod:`visor_mj.hull`      -- offsets-defined hulls and hydrostatics
- :mod:`visor_mj.strip`     -- Lewis sections, Ursell-Tasai, strip-theory heave/pitch RAOs (3.2)
- :mod:`visor_mj.visor`     -- visor geometry, hydrostatic and panel-method tables (3.3.1)
- :mod:`visor_mj.loads`     -- the eq. (7) vertical load model (3.3)
- :mod:`visor_mj.sim`       -- the MuJoCo model and simulation (the only module importing mujoco)
- :mod:`visor_mj.stats`     -- per-encounter peaks, exceedance, tail fits (4)
- :mod:`visor_mj.cli`       -- the ``visor-mj`` command
- :mod:`visor_mj.validation` -- reference cases (Wigley III, Journee 1992; 2-D sections; the Estonia
  hull's lines and its capytaine RAOs) for the tests and ``scripts/``

Conventions are in ``docs/conventions.md``. SI units inside; loads are reported in kN.
"""
from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("visor-mj")
except PackageNotFoundError:  # pragma: no cover - source tree without install
    __version__ = "0.0.0"

from .errors import VisorInputError  # noqa: E402

__all__ = ["VisorInputError", "__version__"]
