"""``visor-mj rao``: heave and pitch RAOs of an offsets-defined hull (strip theory, STF 1970)."""
from __future__ import annotations

import json
import math
import sys
import warnings

import numpy as np

from ..constants import KNOT, G  # noqa: F401
from ..errors import VisorInputError, require_heading
from ..fileio import check_figure_path, tight_layout
from .helpfmt import DefaultsHelpFormatter

DESCRIPTION = (
    "Heave (m/m) and pitch (rad/m, bow up) response amplitude operators by linear strip theory "
    "(Salvesen-Tuck-Faltinsen 1970 or ordinary strip theory; Lewis or close-fit sections; "
    "Ursell-Tasai multipoles; VALC106 §2.3, §3.2); at zero speed optionally with the 3-D "
    "interaction of unified theory (--unified). "
    "Phases are the phase lag behind the wave crest at the CG's station (VALC106 eq. 4; "
    "positive: the motion peaks after the crest). "
    "lambda/L uses L = Lpp."
)


def register(subparsers) -> None:
    p = subparsers.add_parser("rao", help="heave and pitch RAOs of a hull from its offsets file",
                              description=DESCRIPTION, formatter_class=DefaultsHelpFormatter)
    p.add_argument("offsets", help="offsets TOML file (format: README, 'Hull, hydrostatics and strip-theory motions')")
    sp = p.add_mutually_exclusive_group()
    sp.add_argument("--speed-kn", type=float, default=None, help="ship speed, knots (default 0)")
    sp.add_argument("--froude", type=float, default=None,
                    help="ship speed as Froude number V / sqrt(g Lpp), instead of --speed-kn (default: not used)")
    p.add_argument("--heading", type=float, default=180.0,
                   help="wave direction relative to the ship's +x, degrees (180 head seas, 150 bow seas)")
    fr = p.add_mutually_exclusive_group(required=True)
    fr.add_argument("--lambda-over-l", type=float, nargs="+", metavar="R", help="wave length / Lpp values")
    fr.add_argument("--omega", type=float, nargs="+", metavar="W", help="wave frequencies, rad/s")
    p.add_argument("--formulation", choices=("stf", "ordinary"), default="stf",
                   help="speed terms: Salvesen-Tuck-Faltinsen 1970, or ordinary strip theory "
                        "(Gerritsma & Beukelman 1967, as SCORES)")
    p.add_argument("--sections", choices=("lewis", "closefit"), default="lewis",
                   help="2-D section shapes: Lewis forms (beam, draught, area; as SCORES and VALC106) or "
                        "close-fit conformal maps of the offsets")
    p.add_argument("--terms", type=int, default=8, metavar="N",
                   help="map terms of the close-fit sections (2..30)")
    p.add_argument("--unified", action="store_true",
                   help="zero speed only: add the 3-D interaction of the sections (unified slender-body theory, "
                        "Newman 1978) to the added mass, damping and diffraction force")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    p.add_argument("--plot", metavar="FILE.png", help="save amplitude and phase plots to this file (default: no plot)")
    p.set_defaults(func=run)


def _finite_list(name, vals):
    out = []
    for v in vals:
        if not math.isfinite(v) or v <= 0:
            raise VisorInputError(f"{name} values must be finite and > 0, got {v!r}")
        out.append(v)
    return np.array(out)


def run(args) -> int:
    from ..hull import hydrostatics, load_offsets
    from ..strip import LewisWarning, raos

    hull = load_offsets(args.offsets)
    if args.froude is not None:
        if not math.isfinite(args.froude) or args.froude < 0:
            raise VisorInputError(f"--froude must be finite and >= 0, got {args.froude!r}")
        speed = args.froude * math.sqrt(G * hull.lpp)
    else:
        kn = 0.0 if args.speed_kn is None else args.speed_kn
        if not math.isfinite(kn) or kn < 0:
            raise VisorInputError(f"--speed-kn must be finite and >= 0, got {kn!r}")
        speed = kn * KNOT
    require_heading("--heading", args.heading)
    if args.plot:
        check_figure_path(args.plot)
    if not 2 <= args.terms <= 30:
        raise VisorInputError(f"--terms must be an integer in 2..30, got {args.terms}")
    if args.lambda_over_l is not None:
        lam = _finite_list("--lambda-over-l", args.lambda_over_l) * hull.lpp
        omega = np.sqrt(2 * np.pi * G / lam)
    else:
        omega = _finite_list("--omega", args.omega)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", LewisWarning)
        r = raos(hull, omega, speed, math.radians(args.heading), formulation=args.formulation,
                 sections=args.sections, n_terms=args.terms, unified=args.unified)
    for w in caught:
        print(f"visor-mj: warning: {w.message}", file=sys.stderr)
    hs = hydrostatics(hull)
    lol = 2 * np.pi * G / omega**2 / hull.lpp
    out = {
        "omega": omega.tolist(),
        "omega_e": r.omega_e.tolist(),
        "lambda_over_l": lol.tolist(),
        "heave_amp": np.abs(r.heave).tolist(),
        "heave_phase_deg": np.degrees(np.angle(r.heave)).tolist(),
        "pitch_amp": np.abs(r.pitch).tolist(),
        "pitch_phase_deg": np.degrees(np.angle(r.pitch)).tolist(),
        "volume_m3": hs.volume_m3,
        "lcb_m": hs.lcb_m,
        "awp_m2": hs.awp_m2,
        "formulation": r.meta["formulation"],
        "sections": r.meta["sections"],
        "unified": r.meta["unified"],
    }
    if args.plot:
        _plot(args.plot, hull.name, speed, args.heading, out)
    if args.json:
        print(json.dumps(out))
        return 0
    print(f"{hull.name}: V = {speed:.3f} m/s ({speed / KNOT:.2f} kn, Fn {speed / math.sqrt(G * hull.lpp):.3f}), "
          f"heading {args.heading:g} deg; {r.formulation}, {r.meta['sections']} sections")
    print(f"volume {hs.volume_m3:.4g} m3, LCB {hs.lcb_m:.4g} m from AP, Awp {hs.awp_m2:.4g} m2")
    print(f"{'omega_rad_s':>11} {'omega_e_rad_s':>13} {'lambda/L':>8} {'heave_m_m':>9} {'phase_deg':>9} "
          f"{'pitch_rad_m':>11} {'phase_deg':>9}")
    for i in range(omega.size):
        print(f"{omega[i]:11.4f} {out['omega_e'][i]:13.4f} {lol[i]:8.3f} {out['heave_amp'][i]:9.4f} "
              f"{out['heave_phase_deg'][i]:9.1f} {out['pitch_amp'][i]:11.5f} "
              f"{out['pitch_phase_deg'][i]:9.1f}")
    return 0


def _plot(path, name, speed, heading, out):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..fileio import atomic_savefig

    fig = rao_figure(plt, name, speed, heading, out)
    try:
        atomic_savefig(fig, path, dpi="figure", label="--plot")
    finally:
        plt.close(fig)


def rao_figure(plt, name, speed, heading, out):
    """Amplitudes and phases of the JSON ``out`` against omega, in the JSON's units (pitch rad/m)."""
    w = np.array(out["omega"])
    o = np.argsort(w)
    fig, ax = plt.subplots(2, 2, figsize=(10, 6), sharex=True)
    ax[0, 0].plot(w[o], np.array(out["heave_amp"])[o], "o-")
    ax[0, 0].set_ylabel("heave (m/m)")
    ax[0, 1].plot(w[o], np.array(out["pitch_amp"])[o], "o-")
    ax[0, 1].set_ylabel("pitch (rad/m, bow up)")
    ax[1, 0].plot(w[o], np.array(out["heave_phase_deg"])[o], "o-")
    ax[1, 0].set_ylabel("heave phase (deg)")
    ax[1, 1].plot(w[o], np.array(out["pitch_phase_deg"])[o], "o-")
    ax[1, 1].set_ylabel("pitch phase (deg)")
    for a in ax[1]:
        a.set_xlabel("wave frequency omega (rad/s)")
    fig.suptitle(f"{name}: V = {speed:.2f} m/s, heading {heading:g} deg (strip theory)")
    tight_layout(fig)
    return fig
