"""Check script: MV Estonia heave/pitch RAOs at 15 kn in head seas, strip theory vs capytaine 3-D BEM
with capytaine's forward-speed option, and the effect on the relative motion at the bow visor.

Prints four tables (not a test; about 5 min on 2 cores):

1. capytaine vs strip heave/pitch RAOs and relative-motion transfer |xi_r| at x_b (VALC106 eq. 5),
   V = 15 kn and V = 0, head seas (mu = 180 deg), and a mesh-convergence check (about 2x panels).
2. Long-wave phase check of both conventions (R3 -> 1, R5 -> -ik in head seas, docs/conventions.md).
3. VALC106 base case (JONSWAP Hs 4 m, T0 8 s, 20 components, seeds 11..16, 6 h each, dt 0.05 s):
   max and rms of xi_r with strip RAOs and with RAOs interpolated from the capytaine results.
4. The same with 200 components, the Gaussian most-probable 6-h maximum, and the spread of the
   20-component 36-h maximum over 10 sets of 6 seeds.

capytaine's forward-speed model (capytaine 3.0, bem/problems_and_results.py and bem/solver.py):
- forward_speed U > 0 is motion of the body along +x; the encounter frequency is
  omega_e = |omega - k U cos(beta)| (beta = wave_direction; beta = pi is head seas for +x motion).
- the Green function is the ZERO-speed free-surface Green function at the encounter wavenumber
  omega_e^2/g (no U terms in the free-surface condition, no steady-wave interaction);
- radiation body condition: dphi_j/dn = -i omega_e n.dof_j - U (d dof_j/dx).n, i.e. the
  uniform-stream "m-terms" (for pitch about +y: + U n_z);
- diffraction body condition: -grad(phi_I).n of the incident wave at its absolute frequency;
- pressure p = i omega_e rho phi + rho U dphi/dx (linearised Bernoulli in the moving frame),
  integrated over the hull (constant panels; dphi/dx from the source distribution);
- Froude-Krylov: incident pressure at the absolute frequency, p_I = rho g e^{kz} e^{ik(x cos b + y sin b)};
- time dependence exp(-i omega_e t), incident elevation e^{ik(x cos b + y sin b)} at t = 0: the same
  phase reference as ours (VALC106 eq. 4, docs/conventions.md).
So it is a strip-theory-like (STF-type) speed correction in a 3-D zero-speed BEM.

Run: OMP_NUM_THREADS=2 python scripts/check_raos_bem_speed.py
"""
from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "2")

import math  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
import warnings  # noqa: E402

import numpy as np  # noqa: E402

from visor_mj.constants import KNOT as KN  # noqa: E402
from visor_mj.constants import G  # noqa: E402
from visor_mj.hull import hydrostatics, load_offsets  # noqa: E402
from visor_mj.loads import LPP  # noqa: E402
from visor_mj.loads import X_B as XB  # noqa: E402  (visor reference point, m forward of the CG)
from visor_mj.paths import ESTONIA_DIR  # noqa: E402
from visor_mj.seastate import draw_components, synthesize  # noqa: E402
from visor_mj.strip import LewisWarning, raos  # noqa: E402
from visor_mj.validation import estonia_hull as M  # noqa: E402

V15 = 15 * KN
OMEGA = np.array([0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 1.0])
OMEGA_EXTRA = np.array([0.5])  # only to widen the interpolation range of table 3
OMEGA_BEM_MAX = 0.9  # above this the 15-kn BEM is not mesh-converged (omega_e > 1.5 rad/s, see mesh check)
SEEDS = range(11, 17)


def make_body(nu=40, nz=24, lid=True):
    """capytaine body of the Estonia hull clipped at the trimmed waterline, CG at x = 0 (as
    tests/test_estonia_hull.py), rotation centre at the CG; dofs Heave and Pitch (about +y)."""
    return M.capytaine_body(M.shipped_lines(), nu=nu, nz=nz, lid=lid)


def bem_raos(body, mesh, omega, speed, rho):
    """Heave (m/m) and bow-up pitch (rad/m) RAOs, head seas, capytaine with forward_speed=speed.

    Equations of motion about the CG: [-w_e^2 (M + A) - i w_e B + C] xi = F_FK + F_D, with
    A_ij = Re F_i(j)/w_e^2, B_ij = Im F_i(j)/w_e (row i = influenced dof, column j = radiating dof;
    not symmetric at speed), C from capytaine's hydrostatics (incl. C35 of the trimmed hull).
    Returns (heave, pitch_bow_up, omega_e, info)."""
    import capytaine as cpt
    from capytaine.bem.airy_waves import froude_krylov_force

    dofs = ["Heave", "Pitch"]
    C = body.compute_hydrostatic_stiffness(rho=rho, g=G).sel(influenced_dof=dofs, radiating_dof=dofs).values
    mass = rho * mesh.volume
    Mm = np.diag([mass, mass * M_KYY**2])
    solver = cpt.BEMSolver()
    out3, out5, we_out, amat, bmat = [], [], [], [], []
    for w in np.atleast_1d(omega):
        kw = dict(body=body, omega=float(w), rho=rho, g=G, water_depth=np.inf, forward_speed=float(speed),
                  wave_direction=np.pi)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            rad = {d: solver.solve(cpt.RadiationProblem(radiating_dof=d, **kw), keep_details=False,
                                   _check_wavelength=False) for d in dofs}
            dpb = cpt.DiffractionProblem(**kw)
            dif = solver.solve(dpb, keep_details=False, _check_wavelength=False)
        we = float(dpb.encounter_omega)
        Z = np.array([[rad[j].forces[i] for j in dofs] for i in dofs])  # [influenced, radiating]
        A = Z.real / we**2
        B = Z.imag / we
        fk = froude_krylov_force(dpb)
        F = np.array([dif.forces[i] + fk[i] for i in dofs])
        X = np.linalg.solve(-we**2 * (Mm + A) - 1j * we * B + C, F)
        out3.append(X[0])
        out5.append(-X[1])  # capytaine pitch is about +y (bow down): bow up = -X[1]
        we_out.append(we)
        amat.append(A)
        bmat.append(B)
    return np.array(out3), np.array(out5), np.array(we_out), dict(A=np.array(amat), B=np.array(bmat), C=C,
                                                                     mass=mass)


def xi_r(omega, r3, r5, xb=XB):
    """Relative-motion transfer function at x_b, head seas (VALC106 eq. 5), m/m."""
    k = omega**2 / G
    return np.exp(-1j * k * xb) - r3 - xb * r5


def strip(hull, omega, speed, transom_terms=True):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LewisWarning)
        return raos(hull, omega, speed, np.pi, transom_terms=transom_terms)


def deg(z):
    return np.degrees(np.angle(z))


def print_table(title, omega, we, rs, rb):
    """rs, rb: (heave, pitch) strip and BEM."""
    print(f"\n{title}")
    hdr = (f"{'omega':>6} {'omega_e':>7} | {'|R3|s':>6} {'|R3|b':>6} {'ph3s':>6} {'ph3b':>6} | "
           f"{'xb|R5|s':>7} {'xb|R5|b':>7} {'ph5s':>6} {'ph5b':>6} | {'|xr|s':>6} {'|xr|b':>6} {'b/s':>5}"
           f" {'phrs':>6} {'phrb':>6}")
    print(hdr + "\n" + "-" * len(hdr))
    xs, xbm = xi_r(omega, *rs), xi_r(omega, *rb)
    for i, w in enumerate(omega):
        print(f"{w:6.3f} {we[i]:7.3f} | {abs(rs[0][i]):6.3f} {abs(rb[0][i]):6.3f} {deg(rs[0][i]):6.0f} "
              f"{deg(rb[0][i]):6.0f} | {XB * abs(rs[1][i]):7.3f} {XB * abs(rb[1][i]):7.3f} {deg(rs[1][i]):6.0f} "
              f"{deg(rb[1][i]):6.0f} | {abs(xs[i]):6.3f} {abs(xbm[i]):6.3f} {abs(xbm[i]) / abs(xs[i]):5.2f}"
              f" {deg(xs[i]):6.0f} {deg(xbm[i]):6.0f}")
    print("  (units: |R3| m/m, x_b|R5| m/m, phases deg lag behind the crest at the CG, |xr| m/m; s = strip, "
          "b = capytaine BEM)")


def interp_complex(x, xp, fp):
    return np.interp(x, xp, fp.real) + 1j * np.interp(x, xp, fp.imag)


def relmotion_stats(hull, om_bem, r3_bem, r5_bem, speed, hours=6.0, dt=0.05, seeds=SEEDS, n_comp=20):
    """Max and rms of xi_r per seed with strip RAOs and with BEM-interpolated RAOs."""
    rows = []
    n = int(round(hours * 3600 / dt))
    for s in seeds:
        comps = draw_components("jonswap", 4.0, 8.0, n_comp, seed=s)
        w = comps.omega
        we = comps.encounter(speed, np.pi)
        rs = strip(hull, w, speed)
        rn = strip(hull, w, speed, transom_terms=False)
        inside = (w >= om_bem.min()) & (w <= om_bem.max())
        r3b = np.where(inside, interp_complex(w, om_bem, r3_bem), rs.heave)
        r5b = np.where(inside, interp_complex(w, om_bem, r5_bem), rs.pitch)
        A = comps.complex_amplitude
        coeffs = {"strip": A * xi_r(w, rs.heave, rs.pitch), "bem": A * xi_r(w, r3b, r5b),
                  "strip_nt": A * xi_r(w, rn.heave, rn.pitch)}
        mx = {k: -np.inf for k in coeffs}
        ss = {k: 0.0 for k in coeffs}
        for _, ch in synthesize(we, coeffs, dt, n, chunk=8192):
            for k in coeffs:
                v = ch[k][0]
                mx[k] = max(mx[k], float(v.max()))
                ss[k] += float(np.sum(v * v))
        rows.append((s, int(inside.sum()), {k: (mx[k], math.sqrt(ss[k] / n),
                                                math.sqrt(np.sum(np.abs(coeffs[k])**2) / 2)) for k in coeffs}))
    return rows


M_KYY = 0.25 * 144.8


def main():
    global M_KYY
    t_start = time.time()
    hull = load_offsets(ESTONIA_DIR / "estonia.toml")
    M_KYY = hull.kyy
    rho = hull.rho
    hs = hydrostatics(hull)
    body, mesh = make_body(40, 24, lid=True)
    C = body.compute_hydrostatic_stiffness(rho=rho, g=G).sel(influenced_dof=["Heave", "Pitch"],
                                                           radiating_dof=["Heave", "Pitch"]).values
    print(f"capytaine {__import__('capytaine').__version__}; mesh {mesh.nb_faces} hull panels + "
          f"{body.lid_mesh.nb_faces if body.lid_mesh is not None else 0} lid panels; "
          f"volume {mesh.volume:.0f} m3 (offsets {hs.volume_m3:.0f}); V = {V15:.3f} m/s; x_b = {XB:.2f} m")
    print(f"hydrostatics capytaine vs ours: C33 {C[0, 0]:.4g} / {hs.c33:.4g} N/m, "
          f"C35(bow-up) {-C[0, 1]:.4g} / {hs.c35:.4g} N, C55 {C[1, 1]:.4g} / {hs.c55:.4g} N m")

    res = {}
    for V in (V15, 0.0):
        t0 = time.time()
        om_all = np.concatenate([OMEGA_EXTRA, OMEGA])
        b3, b5, we, info = bem_raos(body, mesh, om_all, V, rho)
        s = strip(hull, om_all, V)
        res[V] = (om_all, b3, b5, we, s, info)
        print(f"[BEM V={V:.2f} m/s: {len(om_all)} frequencies in {time.time() - t0:.0f} s]", file=sys.stderr)
        sel = np.isin(om_all, OMEGA)
        print_table(f"Table 1{'a' if V else 'b'}: head seas, V = {V / KN:.0f} kn  (strip vs capytaine, "
                    f"{mesh.nb_faces} panels + lid)", om_all[sel], we[sel],
                    (s.heave[sel], s.pitch[sel]), (b3[sel], b5[sel]))
        if V:
            sn = strip(hull, om_all[sel], V, transom_terms=False)
            print_table("Table 1a': 15 kn, strip WITHOUT the STF transom terms vs capytaine", om_all[sel], we[sel],
                        (sn.heave, sn.pitch), (b3[sel], b5[sel]))

    # coefficients side by side at speed (diagnostic)
    om_all, b3, b5, we, s, info = res[V15]
    print("\nTable 1c: 15 kn coefficients, strip / BEM (A33 t, B33 t/s, A55 t m^2 /1e3, B55 t m^2/s /1e3, "
          "A35, A53 t m); BEM pitch coefficients converted to bow-up")
    print(f"{'omega':>6} {'A33s':>7} {'A33b':>7} {'B33s':>7} {'B33b':>7} {'A55s':>7} {'A55b':>7} {'B55s':>7} "
          f"{'B55b':>7} {'A35s':>8} {'A35b':>8} {'A53s':>8} {'A53b':>8}")
    for i, w in enumerate(om_all):
        A, B = info["A"][i], info["B"][i]
        print(f"{w:6.3f} {s.a33[i] / 1e3:7.0f} {A[0, 0] / 1e3:7.0f} {s.b33[i] / 1e3:7.0f} {B[0, 0] / 1e3:7.0f} "
              f"{s.a55[i] / 1e6:7.0f} {A[1, 1] / 1e6:7.0f} {s.b55[i] / 1e6:7.0f} {B[1, 1] / 1e6:7.0f} "
              f"{s.a35[i] / 1e3:8.0f} {-A[0, 1] / 1e3:8.0f} {s.a53[i] / 1e3:8.0f} {-A[1, 0] / 1e3:8.0f}")

    # mesh convergence at one (two) points, 15 kn
    body2, mesh2 = make_body(56, 34, lid=True)
    t0 = time.time()
    om_c = np.array([0.6, 0.75, 0.9, 1.0])
    c3, c5, _, _ = bem_raos(body2, mesh2, om_c, V15, rho)
    print(f"[BEM fine mesh: {time.time() - t0:.0f} s]", file=sys.stderr)
    print(f"\nMesh check, 15 kn: {mesh.nb_faces} vs {mesh2.nb_faces} hull panels")
    for j, w in enumerate(om_c):
        i = int(np.argmin(abs(om_all - w)))
        print(f"  omega {w:.2f}: |R3| {abs(b3[i]):.4f} / {abs(c3[j]):.4f}, x_b|R5| {XB * abs(b5[i]):.4f} / "
              f"{XB * abs(c5[j]):.4f}, |xr| {abs(xi_r(w, b3[i], b5[i])):.4f} / {abs(xi_r(w, c3[j], c5[j])):.4f}")

    # lid on/off at zero speed
    body0, mesh0 = make_body(40, 24, lid=False)
    z3, z5, _, _ = bem_raos(body0, mesh0, np.array([0.75]), 0.0, rho)
    om0, b30, b50 = res[0.0][0], res[0.0][1], res[0.0][2]
    i = int(np.argmin(abs(om0 - 0.75)))
    print(f"Lid check, 0 kn, omega 0.75: |R3| lid {abs(b30[i]):.4f} / no lid {abs(z3[0]):.4f}; "
          f"x_b|R5| {XB * abs(b50[i]):.4f} / {XB * abs(z5[0]):.4f}")

    # long-wave phase check
    wl = np.array([0.15, 0.25])
    print("\nTable 2: long-wave limit (expect R3 -> 1, R5/(-ik) -> 1: same phase convention)")
    for V in (0.0, V15):
        l3, l5, _, _ = bem_raos(body, mesh, wl, V, rho)
        sl = strip(hull, wl, V)
        for j, w in enumerate(wl):
            k = w**2 / G
            print(f"  {V / KN:2.0f} kn omega {w:.2f} (lambda/L {2 * np.pi / k / LPP:.0f}): "
                  f"R3 strip {sl.heave[j]:.3f} "
                  f"BEM {l3[j]:.3f}; R5/(-ik) strip {sl.pitch[j] / (-1j * k):.3f} BEM {l5[j] / (-1j * k):.3f}")

    # relative motion statistics
    om_all, b3, b5, _, _, _ = res[V15]
    ok = om_all <= OMEGA_BEM_MAX + 1e-9
    rows = relmotion_stats(hull, om_all[ok], b3[ok], b5[ok], V15)
    print(f"\nTable 3: xi_r at x_b, JONSWAP Hs 4 m T0 8 s, 15 kn head seas, 6 h per seed, dt 0.05 s; "
          f"BEM RAOs interpolated on omega {om_all[ok].min():.2f}-{om_all[ok].max():.2f} rad/s, strip outside; "
          "nt = strip without transom terms")
    print(f"{'seed':>4} {'n_in':>4} | {'max_strip_m':>11} {'max_bem_m':>9} {'max_nt_m':>8} | {'rms_strip_m':>11} "
          f"{'rms_bem_m':>9} {'rms_nt_m':>8}")
    for s, nin, d in rows:
        print(f"{s:4d} {nin:4d} | {d['strip'][0]:11.2f} {d['bem'][0]:9.2f} {d['strip_nt'][0]:8.2f} | "
              f"{d['strip'][1]:11.3f} {d['bem'][1]:9.3f} {d['strip_nt'][1]:8.3f}")
    mxs = max(d["strip"][0] for _, _, d in rows)
    mxb = max(d["bem"][0] for _, _, d in rows)
    rs = math.sqrt(np.mean([d["strip"][1]**2 for _, _, d in rows]))
    rb = math.sqrt(np.mean([d["bem"][1]**2 for _, _, d in rows]))
    mxn = max(d["strip_nt"][0] for _, _, d in rows)
    rn = math.sqrt(np.mean([d["strip_nt"][1]**2 for _, _, d in rows]))
    print(f"36 h: max strip {mxs:.2f} m, BEM {mxb:.2f} m ({mxb / mxs - 1:+.1%}), strip-nt {mxn:.2f} m "
          f"({mxn / mxs - 1:+.1%}); rms strip {rs:.3f} m, BEM {rb:.3f} m ({rb / rs - 1:+.1%}), "
          f"strip-nt {rn:.3f} m ({rn / rs - 1:+.1%})")

    # statistics of the 20-component synthesis itself (same strip / BEM RAOs)
    print("\nTable 4: is the 36-h maximum limited by the 20-component synthesis? (15 kn, Hs 4 m, T0 8 s)")
    gauss = []
    for sd in SEEDS:
        comps = draw_components("jonswap", 4.0, 8.0, 20, seed=sd)
        rs_ = strip(hull, comps.omega, V15)
        a = np.abs(comps.complex_amplitude * xi_r(comps.omega, rs_.heave, rs_.pitch))
        we = comps.encounter(V15, np.pi)
        m0, m2 = np.sum(a**2) / 2, np.sum(a**2 * we**2) / 2
        n6 = 6 * 3600 / (2 * np.pi * math.sqrt(m0 / m2))
        gauss.append((sd, math.sqrt(m0), 2 * np.pi * math.sqrt(m0 / m2), math.sqrt(m0) * math.sqrt(2 * math.log(n6)),
                      float(a.sum())))
    print(f"{'seed':>4} | {'sig_m':>6} {'Tz_s':>5} {'gauss_mode_6h_m':>15} {'bound_sum_abs_m':>15} | "
          f"{'max20_strip_m':>13} {'max200_strip_m':>14} {'max200_bem_m':>12}")
    rows200 = relmotion_stats(hull, om_all[ok], b3[ok], b5[ok], V15, n_comp=200)
    for (sd, sig, tz, mode, bound), (_, _, d20), (_, _, d200) in zip(gauss, rows, rows200):
        print(f"{sd:4d} | {sig:6.3f} {tz:5.2f} {mode:15.2f} {bound:15.2f} | {d20['strip'][0]:13.2f} "
              f"{d200['strip'][0]:14.2f} {d200['bem'][0]:12.2f}")
    m200s = max(d["strip"][0] for _, _, d in rows200)
    m200b = max(d["bem"][0] for _, _, d in rows200)
    r200 = math.sqrt(np.mean([d["strip"][1]**2 for _, _, d in rows200]))
    print(f"36 h, 200 components: max strip {m200s:.2f} m, BEM {m200b:.2f} m; rms strip {r200:.3f} m")
    spread = relmotion_stats(hull, om_all[ok], b3[ok], b5[ok], V15, seeds=range(1, 61))
    g36 = np.sort([max(d["strip"][0] for _, _, d in spread[i:i + 6]) for i in range(0, 60, 6)])
    print("36-h max of xi_r, 20 components, strip RAOs, 10 sets of 6 seeds (1..60): "
          + " ".join(f"{v:.2f}" for v in g36) + " m")
    print(f"[total {time.time() - t_start:.0f} s]", file=sys.stderr)


if __name__ == "__main__":
    main()
