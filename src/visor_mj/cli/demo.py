"""``visor-mj demo``: the built-in MV Estonia base case, end to end.

Sea state → strip-theory motions → visor load model (VALC106 eq. 7) → MuJoCo hull–visor–lock
model → per-encounter statistics, for about one simulated hour of the VALC106 base case
(head seas, 15 kn, JONSWAP Hs 4.0 m, T0 8.0 s, bow wave 1.0 + 0.33 m). Prints a summary table
and writes a figure (load history of the largest event, App. 1 style, and the exceedance curve).
"""
from __future__ import annotations

import time
from types import SimpleNamespace

import numpy as np

from .helpfmt import DefaultsHelpFormatter


def register(sub) -> None:
    p = sub.add_parser(
        "demo",
        help="run the MV Estonia base case (head seas, 15 kn, Hs 4 m, T0 8 s) end to end",
        description=("Run the built-in MV Estonia base case of VALC106 Table 5.1 (head seas 180 deg, 15 kn, "
                     "JONSWAP Hs 4.0 m, T0 8.0 s, bow wave 1.0 + 0.33 m) through the whole chain: sea, "
                     "strip-theory motions, visor loads, MuJoCo hinge and lock reactions, per-encounter "
                     "statistics. Prints a summary table and writes a figure. The full 36 h reproduction "
                     "is `visor-mj reproduce --cases base`."),
        formatter_class=DefaultsHelpFormatter,
    )
    p.add_argument("--hours", type=float, default=1.0, help="simulated time, h")
    p.add_argument("--run", type=int, default=0, help="which of the six base seeds (0-5)")
    p.add_argument("--out", default="demo_out", help="output folder for the figure and the summary")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(a) -> int:
    from .. import stats
    from ..campaign import check_writable, plot_exceedance, plot_time_history
    from ..errors import VisorInputError, require_positive
    from ..fileio import atomic_savefig, atomic_write_text
    from ..scenario import default_scenario
    from ..sim import simulate

    require_positive("hours", a.hours)
    if not 0 <= a.run < 6:
        raise VisorInputError(f"run must be in 0..5, got {a.run}")
    out = check_writable(a.out)
    sc = default_scenario()
    t0 = time.perf_counter()
    res = simulate(sc, run=a.run, method="fast", progress=not a.no_progress, hours=a.hours)
    wall = time.perf_counter() - t0
    pk = res.peaks
    fz = pk["fz_kN"]
    n = fz.size
    duration = float(res.metadata.get("simulated_s", a.hours * 3600.0))
    i = int(np.argmax(fz))
    at = {k: float(v[i]) for k, v in res.at_fz_peak.items()}
    locks = sorted(k for k in pk if k.startswith("lock_"))

    rows = [
        ("case", "VALC106 base case: 180 deg, 15 kn, JONSWAP Hs 4.0 m, T0 8.0 s, bow wave 1.33 m"),
        ("seed", f"{sc.sea.seeds[a.run]}  ({sc.sea.components} components)"),
        ("simulated", f"{duration / 3600:.2f} h in {wall:.1f} s wall (fast path)"),
        ("wave encounters", f"{n}  ({stats.encounters_per_24h(n, duration):,.0f} per 24 h)"),
        ("largest F_Z", f"{fz.max():,.0f} kN  (eq. 7, incl. -m_v g = -{sc_weight_kN():.0f} kN)"),
        ("  at that peak", f"impact {at.get('f_impact_kN', np.nan):,.0f}, "
                           f"hydrostatic {at.get('f_hydrostatic_kN', np.nan):,.0f}, "
                           f"Froude-Krylov {at.get('f_froude_krylov_kN', np.nan):,.0f}, "
                           f"radiation {at.get('f_radiation_kN', np.nan):,.0f}, "
                           f"steady {at.get('f_steady_kN', np.nan):,.0f} kN"),
        ("  kinematics", f"relative motion {pk['rel_motion_m'][i]:.2f} m, "
                         f"water level {pk['draught_m'][i]:.2f} m above baseline"),
        ("F_Z level P=1e-2", f"{float(stats.level_at(fz, 1e-2, method='empirical')):,.0f} kN per encounter"),
        ("  horizontal", f"F_x {at.get('fx_kN', np.nan):,.0f} kN at that peak (negative: aft)"),
        ("opening moment", f"max {pk['opening_moment_kNm'].max():,.0f} kNm about the hinge axis (positive opening)"),
        ("hinge force", f"max vertical {pk['hinge_fz_kN'].max():,.0f} kN"),
    ]
    for k in locks:
        rows.append((k.replace("_kN", ""), f"max {pk[k].max():,.0f} kN  (capacity {lock_capacity_kN(sc, k):,.0f} kN)"))
    if res.events:
        rows.append(("lock failures", ", ".join(f"{e['lock']} at {e['time_s']:.1f} s" for e in res.events)))
    w = max(len(r[0]) for r in rows)
    text = "\n".join(f"{k:<{w}}  {v}" for k, v in rows)
    print(text)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plot_time_history(plt, [(a.run, res.windows)], SimpleNamespace(label="visor-mj demo: VALC106 base case"))
    figs = [out / "demo_load_history.png"]
    if fig is not None:
        atomic_savefig(fig, figs[0])
        plt.close(fig)
    fig2, ax = plt.subplots(figsize=(7, 5))
    plot_exceedance(ax, fz, f"F_Z, {duration / 3600:.1f} h, seed {sc.sea.seeds[a.run]}")
    ax.plot([2200.0, 3100.0], [1e-3, 1e-4], "r*", ms=10, label="VALC106 Table 5.1 (36 h): 2,200 / 3,100 kN")
    ax.set(xlabel="F_Z per encounter [kN]", ylabel="exceedance probability per encounter",
           title="Base case: exceedance of the vertical visor load")
    ax.legend(fontsize=8)
    figs.append(out / "demo_exceedance.png")
    atomic_savefig(fig2, figs[1])
    plt.close(fig2)
    atomic_write_text(out / "demo_summary.txt", text + "\n")
    for f in figs:
        print(f"figure: {f}")
    return 0


def sc_weight_kN() -> float:
    from ..loads import VISOR_MASS, G

    return VISOR_MASS * G / 1e3


def lock_capacity_kN(sc, channel: str) -> float:
    name = channel[len("lock_"):-len("_kN")]
    caps = getattr(sc.visor, "lock_capacity_kN", None) or {}
    return float(caps.get(name, np.nan)) if isinstance(caps, dict) else float("nan")
