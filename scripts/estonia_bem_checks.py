#!/usr/bin/env python
"""The Estonia strip-vs-3-D heave gap at lambda/Lpp = 1 (issue 3): is it the reference or the sections?

Prints (not a test; about 1 min on 2 cores):

1. capytaine mesh convergence of the zero-speed head-sea heave and pitch RAOs at lambda/Lpp = 1 and
   1.25 (1168, 2377, 3983 panels; and 1168 with a lid against irregular frequencies).
2. The 2-dof BEM of the test (heave, pitch about the CG, surge held) against a free-surge 3-dof BEM
   (surge, heave, pitch about the CG), and strip theory.
3. Strip theory as shipped, with the Lewis-clamped stern sections (sigma below the admissible band) refitted with
   the draught adjusted to keep beam and area, with the bulb sections forward of the FP (no
   waterline beam, no Lewis form) given an added mass of 0.5, 1 and 2 times their displaced mass,
   with close-fit sections, and with the 3-D interaction of unified theory (Newman 1978; Lewis and
   close-fit sections); and the ratio of the strip-theory wave loads |X3|, |X5| on the restrained
   hull to capytaine's, without and with the unified interaction.
4. The strip-theory equations of motion with one block (added mass, damping, exciting force)
   replaced by capytaine's: which one closes the heave gap; and the unified-theory coefficients
   against capytaine's.
5. Bow seas (mu = 150 deg) at lambda/Lpp = 1, 1.25, 1.5, 2: strip theory and the unified interaction
   against capytaine (heave, pitch, |X3|, |X5|).
6. The same in short head waves, lambda/Lpp = 0.4, 0.5, 0.6, 0.8.

    OMP_NUM_THREADS=2 python scripts/estonia_bem_checks.py
"""
from __future__ import annotations

import argparse
import sys
import time
import warnings

import numpy as np

G = 9.80665
LAMBDA_OVER_L = np.array([1.0, 1.25])


def _setup():
    from visor_mj.hull import load_offsets
    from visor_mj.paths import ESTONIA_DIR
    from visor_mj.validation import estonia_hull as M

    return M, load_offsets(ESTONIA_DIR / "estonia.toml"), M.shipped_lines()


def bem_raos(M, hull, lines, om, nu=40, nz=24, lid=False, dofs=("Heave", "Pitch")):
    """|heave| (m/m), |pitch| (rad/m), |X3|, |X5| from capytaine, zero speed, head seas; rotation
    about the CG (visor_mj.validation.estonia_hull.bem_head_sea_raos). Also returns the panel count and the solve
    itself (X, F, A, B: complex motions and exciting forces, added mass and damping, pitch bow up)."""
    X, F, _, npan, A, B = M.bem_head_sea_raos(lines, om, hull.rho, hull.kyy, nu=nu, nz=nz, lid=lid, dofs=dofs,
                                              return_coefficients=True)
    ih, ip = list(dofs).index("Heave"), list(dofs).index("Pitch")
    return np.abs(np.stack([X[:, ih], X[:, ip], F[:, ih], F[:, ip]], axis=1)), npan, (X, F, A, B)


def strip_variants(hull, om):
    """Strip theory as shipped, with the stern sections refitted, and with bulb added mass."""
    import visor_mj.strip as S

    base = S.raos(hull, om, 0.0, np.pi, warn=False)
    rows = [("strip theory as shipped", base)]
    orig = S.lewis_coefficients

    def adjusted(b, d, a, margin=0.005, warn=True):
        b, d, a = (np.asarray(v, float) for v in (b, d, a))
        ok = (b > 1e-9) & (d > 1e-9) & (a > 1e-12)
        T = d.copy()
        for _ in range(50):   # fixed point: sigma at the lower bound for the section's own H0
            lo, hi = S.sigma_bounds(np.where(ok, b / np.where(ok, T, 1), 1))
            lo_c = lo + margin * (hi - lo)
            low = ok & (a / (2 * np.where(ok, b, 1) * np.where(ok, T, 1)) < lo_c)
            T = np.where(low, a / (2 * np.where(ok, b, 1) * lo_c), T)
        return orig(b, T, a, margin=margin, warn=warn)

    # patched where section_data looks it up (visor_mj.strip.sections)
    S.sections.lewis_coefficients = adjusted
    try:
        rows.append(("stern sections: draught adjusted, beam and area kept", S.raos(hull, om, 0.0, np.pi, warn=False)))
    finally:
        S.sections.lewis_coefficients = orig
    sec = S.section_data(hull, warn=False)
    bulb = np.flatnonzero((~sec.ok) & (sec.area > 1e-6))
    chc = S.conformal_heave_coefficients
    for c in (0.5, 1.0, 2.0):
        def patched(coefs, ms, w, c=c, **kw):
            out = chc(coefs, ms, w, **kw)
            a2 = out[0].copy()
            a2[bulb, :] = c * hull.rho * sec.area[bulb][:, None]
            return (a2,) + tuple(out[1:])
        S.terms.conformal_heave_coefficients = patched     # where raos' shared terms look it up
        try:
            label = f"bulb sections ({bulb.size}): added mass {c:g} x displaced"
            rows.append((label, S.raos(hull, om, 0.0, np.pi, warn=False)))
        finally:
            S.terms.conformal_heave_coefficients = chc
    rows.append(("close-fit sections (8 map terms)", S.raos(hull, om, 0.0, np.pi, warn=False, sections="closefit")))
    rows.append(("unified theory (3-D interaction), Lewis sections",
                 S.raos(hull, om, 0.0, np.pi, warn=False, unified=True)))
    rows.append(("unified theory, close-fit sections", S.raos(hull, om, 0.0, np.pi, warn=False, unified=True,
                                                          sections="closefit")))
    return rows


def swap_blocks(bem, om, r):
    """|heave| of the strip-theory equations of motion with one block replaced by capytaine's
    (pitch bow up, about the CG): the added-mass matrix, the damping matrix, the exciting force.
    ``bem``: the (X, F, A, B) of the 2-dof capytaine solve (:func:`bem_raos`)."""
    X, F, Ab, Bb = bem
    Mm = np.diag([r.mass_kg, r.i55_kgm2])
    C = np.array([[r.c33, r.c35], [r.c35, r.c55]])
    out = []
    for i, w in enumerate(om):
        As = np.array([[r.a33[i], r.a35[i]], [r.a53[i], r.a55[i]]])
        Bs = np.array([[r.b33[i], r.b35[i]], [r.b53[i], r.b55[i]]])
        Fs = np.array([r.x3[i], r.x5[i]])

        def heave(A, B, f, w=w):
            return abs(np.linalg.solve(-w**2 * (Mm + A) - 1j * w * B + C, f)[0])
        out.append({"strip": heave(As, Bs, Fs), "capytaine": abs(X[i, 0]),
                    "A from capytaine": heave(Ab[i], Bs, Fs), "B from capytaine": heave(As, Bb[i], Fs),
                    "X from capytaine": heave(As, Bs, F[i]), "A and B from capytaine": heave(Ab[i], Bb[i], Fs),
                    "A33 ratio": As[0, 0] / Ab[i, 0, 0], "A55 ratio": As[1, 1] / Ab[i, 1, 1],
                    "B33 ratio": Bs[0, 0] / Bb[i, 0, 0], "B55 ratio": Bs[1, 1] / Bb[i, 1, 1]})
    return out


def main(argv=None):
    argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter).parse_args(argv)
    warnings.simplefilter("ignore")
    M, hull, lines = _setup()
    om = np.sqrt(2 * np.pi * G / (LAMBDA_OVER_L * hull.lpp))
    print(f"zero speed, head seas, lambda/Lpp = {LAMBDA_OVER_L.tolist()}: |heave| m/m, |pitch| rad/m")
    print("\n1-2. capytaine (pitch about the CG)")
    for label, kw in (("2-dof, 40 x 24", {}), ("2-dof, 40 x 24, lid", {"lid": True}),
                      ("2-dof, 60 x 36", {"nu": 60, "nz": 36}), ("2-dof, 80 x 48", {"nu": 80, "nz": 48}),
                      ("3-dof free surge, 40 x 24", {"dofs": ("Surge", "Heave", "Pitch")})):
        t = time.perf_counter()
        X, npan, bem = bem_raos(M, hull, lines, om, **kw)
        print(f"  {label:28s} {npan:5d} panels: heave {np.round(X[:, 0], 4).tolist()} "
              f"pitch {np.round(X[:, 1], 5).tolist()}  ({time.perf_counter() - t:.0f} s)", flush=True)
        if label == "2-dof, 40 x 24":
            X_ref, bem_ref = X, bem
    print("\n3. strip theory")
    rows = strip_variants(hull, om)
    for label, r in rows:
        print(f"  {label:52s} heave {np.round(np.abs(r.heave), 4).tolist()} "
              f"pitch {np.round(np.abs(r.pitch), 5).tolist()}")
    r = rows[0][1]
    ru = dict(rows)["unified theory (3-D interaction), Lewis sections"]
    for label, rr in (("strip", r), ("unified", ru)):
        print(f"\nwave loads on the restrained hull, {label} / capytaine (1168 panels): "
              f"|X3| {np.round(np.abs(rr.x3) / X_ref[:, 2], 3).tolist()}, "
              f"|X5| {np.round(np.abs(rr.x5) / X_ref[:, 3], 3).tolist()}")
    print("\n4. which block of the strip-theory equations makes the heave gap: |heave| m/m with one block "
          "taken from capytaine (Lewis sections)")
    sw = swap_blocks(bem_ref, om, r)
    for key in sw[0]:
        print(f"  {key:26s} " + "  ".join(f"{d[key]:.3f}" for d in sw))
    print("  the same coefficient ratios with the unified interaction (Lewis sections):")
    sw = swap_blocks(bem_ref, om, ru)
    for key in [k for k in sw[0] if k.endswith("ratio")]:
        print(f"  {key:26s} " + "  ".join(f"{d[key]:.3f}" for d in sw))
    versus_capytaine(M, hull, lines, "5. bow seas", 150.0, (1.0, 1.25, 1.5, 2.0))
    versus_capytaine(M, hull, lines, "6. short head waves", 180.0, (0.4, 0.5, 0.6, 0.8))
    return 0


def versus_capytaine(M, hull, lines, title, mu_deg, lol):
    """Sections 5 and 6: strip theory and the unified interaction against capytaine at heading
    ``mu_deg``, zero speed: model / capytaine - 1 in % for heave, pitch, |X3|, |X5|, and |heave| m/m."""
    import visor_mj.strip as S

    mu = np.radians(mu_deg)
    om = np.sqrt(2 * np.pi * G / (np.asarray(lol) * hull.lpp))
    X, F, _, npan = M.bem_head_sea_raos(lines, om, hull.rho, hull.kyy, nu=40, nz=24, wave_direction=mu)
    print(f"\n{title} ({mu_deg:g} deg), lambda/Lpp = {list(lol)}: model / capytaine ({npan} panels) - 1, %")
    print(f"  {'capytaine':13s} |heave| " + " ".join(f"{abs(v):6.3f}" for v in X[:, 0]) + "  m/m")
    for label, kw in (("strip theory", {}), ("unified", {"unified": True})):
        r = S.raos(hull, om, 0.0, mu, warn=False, **kw)
        print(f"  {label:13s} |heave| " + " ".join(f"{abs(v):6.3f}" for v in r.heave) + "  m/m")
        for name, a, b in (("heave", r.heave, X[:, 0]), ("pitch", r.pitch, X[:, 1]),
                           ("|X3|", r.x3, F[:, 0]), ("|X5|", r.x5, F[:, 1])):
            print(f"  {label:13s} {name:6s}  " + " ".join(f"{100 * (abs(u) / abs(v) - 1):+6.1f}" for u, v in zip(a, b)))

if __name__ == "__main__":
    sys.exit(main())
