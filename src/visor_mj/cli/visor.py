"""``visor-mj visor``: the bow-visor tables (VALC106 §3.3.1) and their plot (Fig. 3.5)."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from ..errors import VisorInputError
from .helpfmt import DefaultsHelpFormatter

#: the descriptions of the actions
_TABLES = ("Build the visor tables: volume, waterplane area and centroids by exact mesh clipping at 0.1 m "
           "steps; m33, b33, m11 with capytaine (needs the 'bem' extra) at f = 0.172, 0.208, 0.263 Hz, "
           "largest value kept. Without --mesh the parametric MV Estonia visor is used.")
_PLOT = "Plot the displaced volume, m33/rho and b33 of the visor against draught, in the manner of VALC106 Fig. 3.5."
_ATTACHMENTS = ("Print the visor's hinges, locks and mass with the source of every number, and the arm about the "
                "hinge axis of the VALC106 §5.3 estimate of the total force (about 11.5 m above the baseline, "
                "normal to the stem; the report gives an arm of about 3 m). Both attachment sets: 'valc106' "
                "(the 1995 reproduction's parametric hinges) and the data file.")


def register(subparsers):
    p = subparsers.add_parser(
        "visor",
        help="bow visor geometry, hydrostatic and added-mass tables, plot",
        description="Bow visor tools: build the draught tables (exact clipping hydrostatics and "
                    "capytaine added mass/damping, VALC106 §3.3.1) and plot them like VALC106 Fig. 3.5.",
        formatter_class=DefaultsHelpFormatter,
    )
    sub = p.add_subparsers(dest="visor_command", metavar="ACTION")
    t = _action(sub, "tables", "build visor_hydro.csv and friends", _TABLES)
    t.add_argument("--mesh", type=Path, default=None,
                   help="user visor mesh (STL/OBJ/PLY, metres, hull frame: x from AP, z above baseline; closed "
                        "with its back bulkhead; default: the parametric MV Estonia visor)")
    t.add_argument("--out", type=Path, default=None,
                   help="output folder (default: models/estonia; with --mesh: ./visor_tables)")
    t.add_argument("--coarse", action="store_true", help="coarse panels: quick, about 1 %% less accurate")
    from ..bem import COARSE_N, DEFAULT_N

    t.add_argument("--n", type=int, default=None,
                   help=f"panel resolution n, about 10 n^2 panels per draught (default: {DEFAULT_N}; "
                        f"{COARSE_N} with --coarse)")
    t.set_defaults(func=_tables)
    pl = _action(sub, "plot", "plot volume, m33/rho and b33 against draught (Fig. 3.5)", _PLOT)
    pl.add_argument("file", type=Path, help="output image (PNG/PDF/SVG)")
    pl.add_argument("--tables", type=Path, default=None, help="visor_hydro.csv (default: the shipped one)")
    pl.set_defaults(func=_plot)
    a = _action(sub, "attachments",
                "print the hinge and lock geometry, its sources, and its arm for the VALC106 §5.3 force", _ATTACHMENTS)
    a.add_argument("--file", type=Path, default=None,
                   help="attachment data file (default: models/estonia/visor_attachments.toml)")
    a.add_argument("--z", type=float, default=11.5, help="height of the force on the stem, m above baseline")
    a.set_defaults(func=_attachments)
    p.set_defaults(func=lambda args: (p.print_help(), 0)[1])


def _action(sub, name, help, description):
    """One ``visor-mj visor`` action's parser."""
    return sub.add_parser(name, help=help, description=description, formatter_class=DefaultsHelpFormatter)


def _attachments(args):
    from ..errors import require_finite
    from ..visor import VisorAttachments, load_attachments, stem_normal_force_arm

    z = require_finite("--z", args.z)
    data = load_attachments(args.file)
    print(f"{'':16s} {'valc106':>22s}   {'data file':>22s}   source (data file)")
    legacy = VisorAttachments()
    rows = [("hinge (port)", legacy.hinges["port"], data.hinges["port"], "hinges")]
    rows += [(f"lock {k}", legacy.locks[k], data.locks[k], f"locks.{k}") for k in data.locks]
    for name, p0, p1, key in rows:
        src = "; ".join(f"{c}: {data.sources.get(f'{key}.{c}_m', '')}" for c in "xz")
        print(f"{name:16s} ({p0[0]:6.2f}, {p0[1]:5.2f}, {p0[2]:5.2f}) m   "
              f"({p1[0]:6.2f}, {p1[1]:5.2f}, {p1[2]:5.2f}) m   {src}")
    a0, a1 = stem_normal_force_arm(legacy, z), stem_normal_force_arm(data, z)
    print(f"arm of the force normal to the stem at z = {z:g} m (VALC106 §5.3: about 3 m, opening):")
    print(f"  valc106 hinges {a0:6.2f} m    data file {a1:6.2f} m")
    return 0


def _tables(args):
    from .. import bem
    from ..paths import ESTONIA_DIR
    from ..visor import VisorGeometry, validate_user_mesh

    source = VisorGeometry() if args.mesh is None else validate_user_mesh(args.mesh)
    n = args.n or (bem.COARSE_N if args.coarse else bem.DEFAULT_N)
    if n < 2:
        raise VisorInputError(f"--n must be >= 2, got {n}")
    # a user mesh never overwrites the shipped tables unless --out says so
    out = args.out or (Path("visor_tables") if args.mesh else ESTONIA_DIR)
    cmd = "visor-mj visor tables" + (f" --mesh {args.mesh}" if args.mesh else "") + \
        (f" --out {args.out}" if args.out else "") + (" --coarse" if args.coarse else "") + \
        (f" --n {args.n}" if args.n else "")
    prov = bem.build_tables(source, out, n=n, command=cmd, write_stl=args.mesh is None)
    print(f"visor tables written to {out} ({prov['elapsed_s']} s, z {prov['z_low_m']:.2f}..{prov['z_top_m']:.2f} m)")
    return 0


def plot_tables(tables, path):
    """Plot ∇, m33/ρ and b33 against draught (VALC106 Fig. 3.5) to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..visor import RHO_SEA

    d = np.linspace(tables.z_low, tables.z_top, 300)
    tab_d = tables._d
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(d, tables.volume(d), "k-", label="displaced volume ∇ [m³]")
    ax.plot(d, tables.m33(d) / RHO_SEA, "b-", label="m33/ρ, cubic fit [m³]")
    ax.plot(tab_d, tables._m33 / RHO_SEA, "b.", ms=3, label="m33/ρ, panel method (interp.)")
    ax.set_xlabel("draught at the visor above baseline [m]")
    ax.set_ylabel("volume, m33/ρ [m³]")
    ax2 = ax.twinx()
    ax2.plot(d, tables.b33(d) / 1000.0, "r--", label="b33, cubic fit [t/s]")
    ax2.set_ylabel("b33 [t/s]", color="r")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, loc="upper left", fontsize=8)
    ax.set_title("Bow visor: displacement, heave added mass and damping (cf. VALC106 Fig. 3.5)", fontsize=9)
    ax.grid(alpha=0.3)
    from ..fileio import atomic_savefig, tight_layout

    tight_layout(fig)

    try:
        atomic_savefig(fig, path, dpi=120, label="plot file")
    finally:
        plt.close(fig)


def _plot(args):
    from ..fileio import check_figure_path
    from ..visor import load_tables

    path = check_figure_path(args.file, "plot file")
    tables = load_tables(args.tables)
    plot_tables(tables, path)
    print(f"wrote {path}", file=sys.stderr)
    return 0
