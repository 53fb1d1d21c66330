"""``visor-mj sea``: the irregular sea at a point of the moving frame (VALC106 §3.1)."""
from __future__ import annotations

import json
import math

import numpy as np

from ..errors import VisorInputError, require_finite, require_heading, require_positive
from ..fileio import atomic_savefig, check_figure_path, tight_layout
from .helpfmt import DefaultsHelpFormatter

DESCRIPTION = (
    "Synthesise an irregular sea (VALC106 eq. 1-3; long-crested unless --spreading cos2s) and "
    "report its statistics at a point (x, y) of the frame moving with the ship: encounters per "
    "24 h (zero up-crossings of eta), measured Hs (4 std) and the mean encounter period.")


def register(sub) -> None:
    p = sub.add_parser("sea", help="synthesise the irregular sea at a point of the moving frame",
                       description=DESCRIPTION, formatter_class=DefaultsHelpFormatter)
    p.add_argument("--hs", type=float, default=4.0, help="significant wave height Hs, m")
    p.add_argument("--t0", type=float, default=None,
                   help="modal (peak) period T0, s (default 8 unless --t1 is given)")
    p.add_argument("--t1", type=float, default=None,
                   help="mean period T1 = 2 pi m0/m1, s, instead of --t0 (default: not used)")
    p.add_argument("--speed-kn", type=float, default=15.0, help="ship speed, knots")
    p.add_argument("--heading", type=float, default=180.0,
                   help="wave direction relative to the ship's course, deg (180 head seas, 150 bow seas)")
    p.add_argument("--hours", type=float, default=24.0, help="simulated time, h")
    p.add_argument("--spectrum", default="jonswap", help="jonswap or issc")
    p.add_argument("--components", type=int, default=20, help="number of wave components")
    p.add_argument("--discretisation", default="valc106",
                   help="how the components are drawn: valc106 (random frequencies in equal bands, §3.1), "
                        "equal_energy or fine (equal-Δω grid, random phases)")
    p.add_argument("--spreading", default="none",
                   help="none (long-crested, as VALC106) or cos2s (short-crested about the heading)")
    p.add_argument("--spreading-s", type=float, default=10.0, help="the s of cos2s spreading")
    p.add_argument("--order", type=int, default=1, choices=(1, 2),
                   help="1: linear (VALC106); 2: with the bound second-order waves (deep water)")
    p.add_argument("--seed", type=int, default=1, help="seed of numpy.random.default_rng")
    p.add_argument("--x", type=float, default=77.14,
                   help="x of the point in the moving frame, m forward of the CG (77.14: the Estonia visor)")
    p.add_argument("--y", type=float, default=0.0, help="y of the point, m to port")
    p.add_argument("--dt", type=float, default=0.05, help="time step of the record, s")
    p.add_argument("--json", action="store_true", help="print one JSON object to stdout")
    p.add_argument("--plot", metavar="FILE.png", default=None,
                   help="write a figure: a short time history and the spectrum with the drawn components "
                        "(default: no figure)")
    p.set_defaults(func=run)


def _check_args(a) -> None:
    require_positive("hs", a.hs)
    if a.t0 is not None and a.t1 is not None:
        raise VisorInputError(f"give only one of --t0 (modal period) and --t1 (mean period), got --t0 {a.t0:g} "
                              f"and --t1 {a.t1:g}")
    if a.t0 is not None:
        require_positive("t0", a.t0)
    if a.t1 is not None:
        require_positive("t1", a.t1)
    require_finite("speed-kn", a.speed_kn)
    if a.speed_kn < 0:
        raise VisorInputError(f"speed-kn must be >= 0, got {a.speed_kn}")
    require_heading("heading", a.heading)
    if a.plot is not None:
        check_figure_path(a.plot)
    require_positive("hours", a.hours)
    require_positive("dt", a.dt)
    if a.components < 1:
        raise VisorInputError(f"components must be >= 1, got {a.components}")
    if a.spectrum.lower() not in ("jonswap", "issc"):
        raise VisorInputError(f"spectrum must be jonswap or issc, got {a.spectrum!r}")
    from ..seastate import DISCRETISATIONS, SPREADINGS

    if a.discretisation not in DISCRETISATIONS:
        raise VisorInputError(f"discretisation must be one of {', '.join(DISCRETISATIONS)}, got {a.discretisation!r}")
    if a.spreading not in SPREADINGS:
        raise VisorInputError(f"spreading must be one of {', '.join(SPREADINGS)}, got {a.spreading!r}")
    require_positive("spreading-s", a.spreading_s)


def run(a) -> int:
    from .. import seastate as ss

    _check_args(a)
    t0 = a.t0 if (a.t0 is not None or a.t1 is not None) else 8.0
    comps = ss.draw_components(a.spectrum, a.hs, t0 if a.t1 is None else None, n=a.components,
                               seed=a.seed, t1=a.t1, discretisation=a.discretisation, spreading=a.spreading,
                               spreading_s=a.spreading_s)
    V = a.speed_kn * ss.KNOT
    mu = math.radians(a.heading)
    summary = ss.wave_record_summary(comps, a.hours, V, mu, x=a.x, y=a.y, dt=a.dt, progress=not a.json,
                                     order=a.order)
    crests, troughs = summary.pop("crests_m"), summary.pop("troughs_m")
    out = {
        "spectrum": comps.spectrum_name,
        "hs_m": a.hs,
        "t0_s": comps.meta["t0"],
        "speed_kn": a.speed_kn,
        "heading_deg": a.heading,
        "x_m": a.x,
        "y_m": a.y,
        "components": comps.n,
        "seed": a.seed,
        "discretisation": a.discretisation,
        "spreading": a.spreading,
        **({"spreading_s": a.spreading_s} if a.spreading != "none" else {}),
        "omega_min_rad_s": comps.meta["omega_min"],
        "omega_max_rad_s": comps.meta["omega_max"],
        "m0_fraction_between_cutoffs": comps.m0_fraction,
        **{k: (float(v) if isinstance(v, (float, np.floating)) else v) for k, v in summary.items()},
        "omega_rad_s": comps.omega.tolist(),
        "omega_e_rad_s": comps.encounter(V, mu).tolist(),
        "amplitude_m": comps.amp.tolist(),
    }
    if crests.size:
        hs = out["hs_measured_m"]
        out["crest_exceedance_1e-2_m"] = float(np.quantile(crests, 0.99))
        out["rayleigh_crest_1e-2_m"] = float(hs * math.sqrt(math.log(100.0) / 8.0))
    if a.plot:
        _plot(a.plot, comps, V, mu, a.x, a.y, a.spectrum, a.hs, comps.meta["t0"], crests, troughs, out["hs_measured_m"])
        out["plot"] = a.plot
    if a.json:
        print(json.dumps(out))
    else:
        print(f"Sea at x = {a.x:.2f} m, y = {a.y:.2f} m of the moving frame "
              f"({a.speed_kn:g} kn, heading {a.heading:g} deg)")
        print(f"  spectrum {comps.spectrum_name}, Hs {a.hs:g} m, T0 {out['t0_s']:.2f} s, "
              f"{comps.n} components in {out['omega_min_rad_s']:.3f}-{out['omega_max_rad_s']:.2f} rad/s "
              f"({100 * comps.m0_fraction:.1f} % of m0), seed {a.seed}")
        print(f"  simulated            {a.hours:g} h at dt {a.dt:g} s")
        print(f"  Hs measured (4 std)  {out['hs_measured_m']:.3f} m   (components: {out['hs_components_m']:.3f} m)")
        print(f"  skewness of η        {out['skewness']:+.3f}" + ("   (order 2)" if a.order == 2 else ""))
        print(f"  encounters per 24 h  {out['encounters_per_24h']:.0f}")
        print(f"  mean encounter period {out['mean_encounter_period_s']:.3f} s "
              f"(spectral estimate {out['mean_encounter_period_spectral_s']:.3f} s)")
        print(f"  largest crest / trough {out['max_crest_m']:.2f} / {out['max_trough_m']:.2f} m")
        if a.plot:
            print(f"  figure: {a.plot}")
    return 0


def _plot(path, comps, V, mu, x, y, spectrum, hs, t0, crests, troughs, hs_meas):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .. import seastate as ss
    from ..stats import exceedance

    try:
        fig, ax = plt.subplots(3, 1, figsize=(9, 10))
        t = np.arange(0.0, 300.0, 0.05)
        eta, _, _ = ss.wave_kinematics(comps, t, x, y, V, mu)
        ax[0].plot(t, eta, lw=0.8)
        ax[0].set(xlabel="time, s", ylabel="η, m", title=f"Wave elevation at x = {x:.2f} m (moving frame)")
        w = np.linspace(0.2, 2.5, 800)
        S = ss.jonswap(w, hs, t0) if spectrum.lower() == "jonswap" else ss.issc(w, hs, t0)
        ax[1].plot(w, S, label=f"{spectrum} Hs {hs:g} m, T0 {t0:g} s")
        ax[1].vlines(comps.omega, 0, comps.amp**2 / (2 * comps.domega), colors="C1", label="drawn components")
        for b in comps.bands:
            ax[1].axvline(b, color="0.85", lw=0.5, zorder=0)
        ax[1].set(xlabel="ω, rad/s", ylabel="S(ω), m²s", title="Spectrum and the drawn components")
        ax[1].legend()
        for data, name in ((crests, "crests"), (troughs, "troughs")):
            if data.size:
                xs, p = exceedance(data)
                ax[2].semilogy(xs, p, ".", ms=2, label=name)
        aa = np.linspace(0, max(crests.max() if crests.size else 1, 1), 100)
        ax[2].semilogy(aa, ss.rayleigh_exceedance(aa, hs_meas), "k-", label="Rayleigh")
        ax[2].set(xlabel="amplitude, m", ylabel="exceedance probability", title="Crests and troughs vs Rayleigh")
        ax[2].legend()
        tight_layout(fig)
        atomic_savefig(fig, path, dpi=110, label="plot file")
    except OSError as exc:
        raise VisorInputError(f"cannot write plot {path}: {exc.strerror}") from None
    finally:
        plt.close("all")
