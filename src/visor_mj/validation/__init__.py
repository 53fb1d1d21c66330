"""Validation helpers: the reference cases that the tests and ``scripts/`` compare the model with.

- :mod:`visor_mj.validation.wigley`       -- Wigley hull III: the analytic offsets, strip theory
  against the Journee (1992) experiments, and capytaine (3-D BEM) heave coefficients and wave loads
- :mod:`visor_mj.validation.sections2d`   -- 2-D heave coefficients of the Wigley midship section
  from capytaine prisms (end effects removed by differencing two lengths)
- :mod:`visor_mj.validation.estonia_hull` -- the parametric MV Estonia lines behind
  ``models/estonia`` (offsets and watertight mesh) and capytaine head-sea RAOs of that hull

No module here reads a data file by itself: functions that need the Journee (1992) data take it as
an argument (a dict, or the path of ``tests/data/wigley_journee1992.json``). capytaine is imported
only inside the functions that need it (the optional ``bem`` extra).
"""
