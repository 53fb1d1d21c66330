"""``visor-mj reproduce``: the VALC106 campaign (Table 4.1 cases, Tables 5.1/4.2, figures)."""
from __future__ import annotations

import sys
from pathlib import Path

from .helpfmt import RawDescriptionDefaultsHelpFormatter
from .physics import add_physics_options

DESCRIPTION = """\
Run the VALC106 campaign: the 11 cases of Table 4.1 (models/estonia/cases/NN_*.toml), each six runs
of 6 h on six fixed base seeds shared across Hs. Writes, under --out: the Table 5.1-format table
(CSV + Markdown) of F_Z and of the opening moment, hinge and lock forces at exceedance
probabilities 1e-3 and 1e-4 per wave encounter with 90 % bootstrap bands; the Table 4.2-format
table of encounters per 24 h; exceedance plots (Figs 5.4-5.8 style); App. 1 time histories of the
highest peaks with their load components; App. 2 peak/level distributions; the Fig. 5.9 speed
and Hs trends. An interrupted run resumes the finished runs and cases from --out.
"""


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "reproduce", help="run the VALC106 Table 4.1 campaign and write tables and figures",
        description=DESCRIPTION, formatter_class=RawDescriptionDefaultsHelpFormatter)
    p.add_argument("--cases", nargs="+", default=["all"], metavar="CASE",
                   help="case names (e.g. 01_head15_hs4.0_t8.0), numbers 1-11, 'base', 'all' "
                        "(default) or paths to scenario TOMLs")
    p.add_argument("--hours-per-run", type=float, default=None, metavar="H",
                   help="simulated hours per run (default: the case file's, 6)")
    p.add_argument("--runs", type=int, default=None, metavar="N",
                   help="runs per case on the first N base seeds (default: the case file's, 6)")
    p.add_argument("--out", type=Path, default=Path("reproduce-out"), metavar="DIR",
                   help="output folder (default ./reproduce-out); finished work there is reused")
    p.add_argument("--json", type=Path, default=None, metavar="FILE",
                   help="also write the per-case summary as JSON to FILE (default: no JSON file)")
    p.add_argument("--no-figures", action="store_true", help="write the tables only")
    p.add_argument("--list", action="store_true", help="list the cases and exit")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="worker processes for every run of every case, one pool forked once, and for the "
                        "figures (on other systems than Linux: case after case, each case's runs on N "
                        "threads); same results bit for bit (default: the cores this process may use)")
    p.add_argument("--ensemble", type=int, default=1, metavar="K",
                   help="also run every case on K-1 further independent seed sets and add the 5-95 %% "
                        "spread of its levels over the K sets (the draw of the sea) to the tables and the "
                        "trend figure; 1: the fixed seeds only")
    add_physics_options(p)
    p.set_defaults(func=main)


def main(args) -> int:
    from .. import campaign
    from ..errors import require_positive

    cases = campaign.resolve_cases(args.cases)
    if args.list:
        for s in cases:
            print(f"{s.name:28s} Fig. {s.figure:4s} {s.label}")
        return 0
    if args.hours_per_run is not None:
        require_positive("--hours-per-run", args.hours_per_run)
    if args.runs is not None and args.runs < 1:
        from ..errors import VisorInputError

        raise VisorInputError(f"--runs must be >= 1, got {args.runs}")
    from ..campaign.ensemble import check_ensemble
    from ..parallel import default_workers

    ensemble = check_ensemble(args.ensemble)
    workers = default_workers() if args.workers is None else args.workers
    doc = campaign.run_campaign(cases, args.out, hours=args.hours_per_run, runs=args.runs,
                                json_path=args.json, progress=not args.quiet,
                                figures=not args.no_figures, workers=workers, ensemble=ensemble,
                                physics={"preset": args.preset, "load_model": args.load_model})
    print(f"{'case':28s} {'F_Z 1e-3 [kN]':>22s} {'F_Z 1e-4 [kN]':>22s} {'enc/24h':>8s}")
    for r in doc["cases"]:
        b3, b4 = r["fz_p1e-3_band_kN"], r["fz_p1e-4_band_kN"]
        print(f"{r['case']:28s} {r['fz_p1e-3_kN']:8.0f} [{b3[0]:5.0f},{b3[1]:5.0f}] "
              f"{r['fz_p1e-4_kN']:8.0f} [{b4[0]:5.0f},{b4[1]:5.0f}] {r['encounters_per_24h']:8.0f}")
        e = (r.get("ensemble") or {}).get("fz_kN")
        if e:
            s3, s4 = e["p1e-3_spread"], e["p1e-4_spread"]
            print(f"{'  5-95 % over ' + str(r['ensemble']['members']) + ' seed sets':28s} "
                  f"{'':8s} {{{s3[0]:5.0f},{s3[1]:5.0f}}} {'':8s} {{{s4[0]:5.0f},{s4[1]:5.0f}}}")
    wrote = "table_5_1.md and table_4_2.md" if args.no_figures else "table_5_1.md, table_4_2.md and figures"
    print(f"wrote {args.out}/{wrote} ({doc['wall_s']:.1f} s wall)", file=sys.stderr)
    return 0
