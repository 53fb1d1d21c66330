"""The campaign's figures, in the styles of VALC106 (Figs. 5.4-5.9, Appendices 1 and 2).

This module owns the seven kinds of figure: the exceedance curves per figure group of Table 4.1
(:func:`plot_exceedance`, Figs. 5.4-5.8), the App. 1 time history of the highest peak with its
load components (:func:`plot_time_history`; one for the case and one per run), the App. 2 peak and
level distributions (:func:`plot_distributions`) and the speed and Hs trends (:func:`plot_trends`,
Fig. 5.9). :func:`write_figures` draws them all from the files of :mod:`visor_mj.campaign.io`.
"""
from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .. import stats
from ..fileio import atomic_write_bytes, figure_bytes, tight_layout
from ..parallel import fork_pool
from .cases import CaseSpec
from .io import load_case_levels, load_case_runs, open_case_windows, window_arrays
from .summary import PROBS

__all__ = ["plot_exceedance", "write_figures", "highest_window", "plot_time_history", "plot_distributions",
           "plot_trends"]


def _pyplot():
    """matplotlib.pyplot on the Agg back end (off screen)."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def plot_exceedance(ax, peaks, label, fit=True, color=None, unit="kN"):
    """One exceedance curve: per-encounter maxima, log P vs linear load (VALC106 Figs 5.4-5.8)."""
    x, P = stats.exceedance(peaks)
    keep = P <= 0.5                                    # the upper half of the distribution
    line, = ax.semilogy(x[keep], P[keep], ".", ms=2.5, color=color, label=label)
    if fit:
        tf = stats.tail_fit_loglinear(peaks)
        pp = np.logspace(np.log10(tf.p_u), -5, 20)
        ax.semilogy(tf.level_at(pp), pp, "--", lw=1, color=line.get_color())
    return line


def _png(plt, fig) -> bytes | None:
    """The PNG file of ``fig`` as bytes (None when it is None); the figure is closed."""
    if fig is None:
        return None
    try:
        return figure_bytes(fig, "png")
    finally:
        plt.close(fig)


#: The last figure of each kind that this process drew ("app1", "app2", "exceedance"): the next
#: figure of its kind is drawn into it (:func:`_emptied`), its axes and ticks not made again.
#: :func:`write_figures` closes them when it is done.
_KEPT: dict = {}


def _kept_png(plt, kind: str, fig) -> bytes | None:
    """The PNG file of ``fig`` as bytes (None when it is None); ``fig`` is kept as the figure of
    ``kind`` for the next one (:data:`_KEPT`), the one kept before closed if it is another."""
    old = _KEPT.pop(kind, None)
    if old is not None and old is not fig:
        plt.close(old)
    if fig is None:
        return None
    _KEPT[kind] = fig
    return figure_bytes(fig, "png")


def _close_kept(plt) -> None:
    """Close the figures kept by :func:`_kept_png`."""
    while _KEPT:
        plt.close(_KEPT.popitem()[1])


#: The channels of the runs that an exceedance figure and an App. 2 figure read (the others are not loaded).
_EXCEEDANCE_CHANNELS = ("fz_kN", "opening_moment_kNm")
_APP2_CHANNELS = ("eta_m", "fz_kN")


def _exceedance_figure(plt, fig_no: str, members: list[CaseSpec], runs_of: dict, fig=None):
    """Figs. 5.4-5.8: exceedance of F_Z and of the opening moment for the cases of one figure group
    (``fig``: one made before, drawn into anew, :func:`_emptied`)."""
    if fig is None:
        fig, axs = plt.subplots(1, 2, figsize=(11, 4.5))
    else:
        axs = _emptied(fig)
    for s in members:
        rr = runs_of[s.name]
        if not rr:
            continue
        for ax, ch, unit in zip(axs, _EXCEEDANCE_CHANNELS, ("kN", "kNm")):
            if ch in rr[0]["peaks"]:
                plot_exceedance(ax, np.concatenate([d["peaks"][ch] for d in rr]),
                                s.label, unit=unit)
    axs[0].set_xlabel("vertical visor load F_Z [kN] (eq. 7, incl. −m_v g)")
    axs[1].set_xlabel("opening moment about the hinge axis [kNm]")
    for ax in axs:
        ax.set_ylabel("exceedance probability per encounter")
        ax.set_ylim(1e-5, 1)
        ax.grid(True, which="both", alpha=0.3)
        for p in PROBS:
            ax.axhline(p, color="0.5", lw=0.6)
    axs[0].legend(fontsize=7, loc="lower left")
    fig.suptitle(f"Exceedance per wave encounter (style of VALC106 Fig. {fig_no}); "
                 "dashed: log-linear tail fit")
    tight_layout(fig)
    return fig


def _figure_jobs(cases: Sequence[CaseSpec], rows: list[dict], out: Path) -> list[tuple]:
    """The campaign's figures as ``(path, kind, case name or figure number)`` jobs, in the order
    they are written; :func:`_draw` makes each one from the files under ``out``."""
    by_name = {r["case"]: r for r in rows}
    specs = [s for s in cases if s.name in by_name]
    groups: dict[str, list[CaseSpec]] = {}
    for s in specs:
        groups.setdefault(s.figure, []).append(s)
    jobs = [(out / f"fig_{no.replace('.', '_')}.png", "exceedance", no) for no in groups]
    for s in specs:
        jobs.append((out / f"app1_{s.name}.png", "app1", s.name))
        jobs.append((out / f"app2_{s.name}.png", "app2", s.name))
    jobs.append((out / "fig_5_9.png", "trends", None))
    return jobs


def _draw(plt, job, specs: dict, rows: list[dict], out: Path):
    """Yield ``(path, PNG bytes or None)`` of one job (an App. 1 job also the per-run figures),
    each figure drawn when the previous one has been taken, so that one is open at a time."""
    path, kind, key = job
    if kind == "exceedance":
        members = [s for s in specs.values() if s.figure == key]
        runs_of = {s.name: load_case_runs(out, s, _EXCEEDANCE_CHANNELS) for s in members}
        yield path, _kept_png(plt, kind, _exceedance_figure(plt, key, members, runs_of, _KEPT.get(kind)))
        return
    if kind == "trends":
        yield path, _png(plt, plot_trends(plt, rows))
        return
    s = specs[key]
    if kind == "app2":
        runs = load_case_runs(out, s, _APP2_CHANNELS)
        fig = plot_distributions(plt, runs, s, load_case_levels(out, s), _KEPT.get(kind)) if runs else None
        yield path, _kept_png(plt, kind, fig) if runs else None
        return
    with open_case_windows(out, s) as wins:   # of each run's file: F_Z, then its highest window's series
        per_run = _highest_per_run(wins)
        if not per_run:
            return
        best = max(per_run, key=lambda h: h[3])
        png = _kept_png(plt, kind, _window_figure(plt, best, s, _KEPT.get(kind)))
        yield path, png
        # VALC106 §4: "the highest positive load peak in every six hours long simulation has been
        # analysed more closely": one App. 1 figure per run as well. The case's figure is that of
        # its highest run (the same window and title): the same bytes, drawn once. The others
        # refill that figure (the same pixels as a new one, :func:`_time_history_figure`).
        for h in per_run if len(wins) > 1 else ():
            yield (out / f"app1_{s.name}_run{h[0]}.png",
                   png if h is best else _kept_png(plt, kind, _window_figure(plt, h, s, _KEPT.get(kind))))


#: What the forked figure workers inherit (see write_figures).
_FORKED: dict = {}
#: The figure jobs' kinds, from the longest to draw to the shortest (the order a pool takes them).
_JOB_ORDER = ("app1", "app2", "exceedance", "trends")


def _draw_and_save(i: int) -> list[Path]:
    """Draw job ``i`` of :data:`_FORKED` and write its files atomically; returns their paths."""
    d = _FORKED
    written: list[Path] = []
    for path, png in _draw(_pyplot(), d["jobs"][i], d["specs"], d["rows"], d["out"]):
        if png is not None:
            atomic_write_bytes(path, png)
            written.append(path)
    return written


def write_figures(cases: Sequence[CaseSpec], rows: list[dict], out: Path, workers: int = 1) -> list[Path]:
    """All campaign figures; returns the paths written (in a fixed order).

    ``workers`` > 1: the figures are drawn by that many worker processes forked from this one
    (Linux; elsewhere, and with 1, one after the other). Each figure is drawn from the files alone,
    so it is the same either way."""
    import multiprocessing as mp

    out = Path(out)
    by_name = {r["case"]: r for r in rows}
    _FORKED.update(jobs=_figure_jobs(cases, rows, out), rows=rows, out=out,
                   specs={s.name: s for s in cases if s.name in by_name})
    try:
        n = len(_FORKED["jobs"])
        if workers > 1 and n > 1 and "fork" in mp.get_all_start_methods():
            _pyplot()                               # imported once, before the fork
            # the longest jobs first (an App. 1 job is a case's 7 figures), so that no worker is
            # left with a long one at the end while the others wait; the paths in the jobs' order
            order = sorted(range(n), key=lambda i: _JOB_ORDER.index(_FORKED["jobs"][i][1]))
            with fork_pool(min(workers, n)) as pool:
                drawn = dict(zip(order, pool.map(_draw_and_save, order, chunksize=1)))
            done = [drawn[i] for i in range(n)]
        else:
            done = [_draw_and_save(i) for i in range(n)]
    finally:
        _FORKED.clear()
        if _KEPT:
            _close_kept(_pyplot())
    return [p for w in done for p in w]


def _run_highest(ds) -> tuple[int, float] | None:
    """(window, largest F_Z) of the highest window of a windows Dataset (the first of equals),
    None if it has no F_Z series; reads F_Z alone, once."""
    if "fz_kN" not in ds.data_vars:
        return None
    fz = ds["fz_kN"]
    if "window" in fz.dims:
        a = np.asarray(fz.transpose("window", ...).values, dtype=float)
    else:                                           # one series (for every window: the first)
        a = np.asarray(fz.values, dtype=float)[None]
    if a.ndim != 2:
        return None
    best, best_v = None, -np.inf
    for w, v in enumerate(np.nanmax(a, axis=1)):
        if v > best_v:
            best, best_v = w, v
    return None if best is None else (best, best_v)


def _highest_per_run(wins) -> list[tuple]:
    """``(run, Dataset, window, largest F_Z)`` of the highest window of each run of ``wins``
    (:func:`_run_highest`; the runs without F_Z left out), in the order of ``wins``."""
    return [(run, ds, *h) for run, ds in wins if (h := _run_highest(ds)) is not None]


def highest_window(wins, names=None) -> tuple[int, dict] | None:
    """(run, series) of the window holding the largest F_Z over all runs (the first of equals).

    F_Z of every window is read to choose, then the series of that one window (``names``: only
    these, :func:`~visor_mj.campaign.io.window_arrays`): of a lazily opened Dataset
    (:func:`~visor_mj.campaign.io.open_case_windows`) nothing more is read."""
    best = max(_highest_per_run(wins), key=lambda h: h[3], default=None)   # max: the first of equals
    return None if best is None else (best[0], window_arrays(best[1], best[2], names))


#: The App. 1 series: (channel, label) of the upper panel (motions) and of the lower one (load
#: components; "buoyancy": the sum of the two channels of _BUOYANCY).
_APP1_MOTIONS = (("eta_m", "wave elevation at the visor η"),
                 ("rel_motion_m", "relative motion ξr (eq. 5, without bow wave)"))
_APP1_LOADS = (("f_radiation_kN", "radiation: added-mass inertia + damping (eq. 9)"),
               ("f_inertia_kN", "rigid-body inertia −m_v a (eq. 8)"),
               ("buoyancy", "buoyancy: hydrostatic + Froude–Krylov (eq. 11 + 14)"),
               ("f_impact_kN", "slamming / impact (eq. 15)"),
               ("f_steady_kN", "steady flow F_st"),
               ("fz_kN", "total F_Z (eq. 7)"))
_BUOYANCY = ("f_hydrostatic_kN", "f_froude_krylov_kN")
#: The channels an App. 1 figure reads of its window.
_APP1_CHANNELS = ("time_s", *(c for c, _ in _APP1_MOTIONS), *_BUOYANCY,
                  *(c for c, _ in _APP1_LOADS if c != "buoyancy"))


def plot_time_history(plt, wins, spec: CaseSpec):
    """VALC106 App. 1 style: wave + relative motion (upper), load components (lower), of the
    highest window of ``wins`` (:func:`highest_window`); None if no window has F_Z."""
    hw = highest_window(wins, _APP1_CHANNELS)
    return None if hw is None else _time_history_figure(plt, *hw, spec)


def _window_figure(plt, h: tuple, spec: CaseSpec, fig=None):
    """The App. 1 figure of the window of ``h``, a ``(run, Dataset, window, F_Z)`` of
    :func:`_highest_per_run`: what :func:`plot_time_history` draws of that run alone (``fig``: as
    in :func:`_time_history_figure`)."""
    run, ds, w, _ = h
    return _time_history_figure(plt, run, window_arrays(ds, w, _APP1_CHANNELS), spec, fig)


def _app1_series(d: dict) -> tuple[list, list]:
    """The (series, label, line style) of the upper and of the lower panel of an App. 1 figure,
    in the order drawn: those of :data:`_APP1_MOTIONS` and :data:`_APP1_LOADS` that ``d`` has."""
    upper = [(d[c], lab, {}) for c, lab in _APP1_MOTIONS if c in d]
    lower = []
    for c, lab in _APP1_LOADS:
        if c == "buoyancy":
            if all(b in d for b in _BUOYANCY):
                lower.append((d[_BUOYANCY[0]] + d[_BUOYANCY[1]], lab, {}))
        elif c in d:
            lower.append((d[c], lab, {"lw": 2, "color": "k"} if c == "fz_kN" else {"lw": 1.2, "color": None}))
    return upper, lower


def _time_history_figure(plt, run: int, d: dict, spec: CaseSpec, fig=None):
    """The App. 1 figure of the window series ``d`` of run ``run`` (:func:`plot_time_history`).

    ``fig``: an App. 1 figure made before, drawn into anew (:func:`_emptied`; the figure
    returned): the pixels of a new figure (a test compares the bytes), its axes and ticks not
    made again."""
    t = d["time_s"]
    i = int(np.nanargmax(d["fz_kN"]))
    if fig is None:
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    else:
        a1, a2 = _emptied(fig)
    for ax, series in zip((a1, a2), _app1_series(d)):
        for y, lab, kw in series:
            ax.plot(t, y, label=lab, **kw)
    a1.axhline(0, color="0.5", lw=0.6)
    a1.set_ylabel("[m]")
    a1.legend(fontsize=8, loc="upper left")
    a2.axhline(0, color="0.5", lw=0.6)
    a2.set_ylabel("vertical force [kN]")
    a2.set_xlabel("time [s]")
    a2.legend(fontsize=7, loc="upper left")
    a1.set_xlim(t[i] - 8, t[i] + 6)
    fig.suptitle(f"{spec.label}\nhighest F_Z = {d['fz_kN'][i]:,.0f} kN (run {run}, "
                 f"t = {t[i]:.2f} s), VALC106 App. 1 style", fontsize=10)
    tight_layout(fig)
    return fig


def _emptied(fig):
    """The axes of ``fig`` as a new figure's: its lines, patches, texts and legends removed, linear
    scales, the limits (0, 1) autoscaled, no data limits, no labels, the colour cycle and the
    subplot parameters of matplotlib's defaults. The axes and their ticks are kept (making them
    is most of the time of a figure of log axes: its minor ticks); what is drawn into them then
    gives the pixels of a new figure (a test compares the bytes)."""
    for ax in fig.axes:
        for a in [*ax.lines, *ax.patches, *ax.collections, *ax.texts]:
            a.remove()
        if ax.get_legend() is not None:
            ax.get_legend().remove()
        ax.set_xscale("linear")
        ax.set_yscale("linear")
        ax.set_prop_cycle(None)
        ax.relim()
        ax.set(xlim=(0.0, 1.0), ylim=(0.0, 1.0))        # a new axes' limits (they stay if no data comes)
        ax.set_autoscale_on(True)
        ax.set(xlabel="", ylabel="", title="")
    _default_subplot_params(fig)
    return fig.axes


def _default_subplot_params(fig) -> None:
    """The subplot parameters of a new figure (matplotlib's rc defaults) on ``fig``, which
    :func:`~visor_mj.fileio.tight_layout` then starts from as it does for a new one."""
    import matplotlib

    rc = matplotlib.rcParams
    keys = ("left", "right", "bottom", "top", "wspace", "hspace")
    fig.subplots_adjust(**{k: rc[f"figure.subplot.{k}"] for k in keys})


def plot_distributions(plt, runs: list[dict], spec: CaseSpec, levels: dict | None = None, fig=None):
    """VALC106 App. 2 style: peak distributions (per-encounter maxima) of the wave crest and
    F_Z, with crests and troughs against Rayleigh; level distributions when the runs carry them.

    ``fig``: an App. 2 figure made before, drawn into anew (:func:`_emptied`; the figure returned),
    the same pixels as a new figure in about half the time."""
    if fig is None:
        fig, axs = plt.subplots(1, 3, figsize=(13, 4))
    else:
        axs = _emptied(fig)
    pk = {k: np.concatenate([d["peaks"][k] for d in runs]) for k in runs[0]["peaks"]}
    mn = {k: np.concatenate([d["minima"][k] for d in runs if k in d.get("minima", {})])
          for k in runs[0].get("minima", {})}
    ax = axs[0]
    if "eta_m" in pk:
        x, P = stats.exceedance(pk["eta_m"])
        ax.semilogy(x, P, ".", ms=2, label="crests (max η per encounter)")
        if "eta_m" in mn and mn["eta_m"].size:
            x2, P2 = stats.exceedance(-mn["eta_m"])
            ax.semilogy(x2, P2, ".", ms=2, label="troughs (−min η)")
        a = np.linspace(0, max(x.max(), 0.1), 100)
        ax.semilogy(a, stats.rayleigh_exceedance(a, hs=spec.hs_m), "k--", label=f"Rayleigh, Hs {spec.hs_m:g} m")
        m0 = _drawn_m0(spec, len(runs))
        if m0:
            ax.semilogy(a, stats.rayleigh_exceedance(a, m0=m0), "k:",
                        label=f"Rayleigh, drawn m0 (Hs = 4 sqrt(m0) = {4 * np.sqrt(m0):.2f} m)")
        ax.set_xlabel("crest height / trough depth [m]")
        ax.set_ylim(1e-5, 1)
        ax.legend(fontsize=7)
    ax = axs[1]
    if "fz_kN" in pk:
        for d_i, d in enumerate(runs):
            x, P = stats.exceedance(d["peaks"]["fz_kN"])
            ax.semilogy(x, P, lw=0.8, label=f"run {d.get('run', d_i)}")
        ax.set_xlabel("F_Z per-encounter maximum [kN]")
        ax.set_ylim(1e-5, 1)
        ax.legend(fontsize=6, ncol=2)
    ax = axs[2]
    if "fz_kN" in pk:
        ax.hist(pk["fz_kN"], bins=80, density=True, histtype="step", label="peaks (max per encounter)")
        lv = (levels or {}).get("fz_kN")
        if lv:
            e = np.asarray(lv["edges"])
            c = np.asarray(lv["counts"], dtype=float)
            ax.stairs(c / (c.sum() * np.diff(e)), e,
                      label=f"levels (all samples, first {lv['hours']:g} h of run 0)")
        ax.set_yscale("log")
        ax.set_xlabel("F_Z [kN]")
        ax.set_ylabel("probability density [1/kN]")
        ax.legend(fontsize=7)
    for a in axs:
        a.grid(True, which="both", alpha=0.3)
    axs[0].set_ylabel("exceedance probability per encounter")
    fig.suptitle(f"{spec.label}: peak and level distributions (VALC106 App. 2 style)", fontsize=10)
    tight_layout(fig)
    return fig


def _drawn_m0(spec: CaseSpec, runs: int) -> float | None:
    """Mean variance sum(a^2)/2 of the wave components drawn for the runs (m^2)."""
    from ..errors import VisorInputError
    from ..scenario import load_scenario
    from ..seastate import draw_sea

    try:
        sc = load_scenario(spec.path)
    except (OSError, VisorInputError):      # a case file gone since it ran: no diagnostic line
        return None
    m0 = [float(np.sum(np.asarray(draw_sea(sc.sea, int(sc.sea.seeds[r])).amp) ** 2) / 2)
          for r in range(min(runs, len(sc.sea.seeds)))]
    return float(np.mean(m0)) if m0 else None


def plot_trends(plt, rows: list[dict]):
    """VALC106 Fig. 5.9 style: F_Z at 1e-3/1e-4 against speed (head seas, T0 8 s, per Hs) and
    against Hs (15 kn, per heading), nominal bow waves of Table 4.1 (0.4/0.65/1.0 m)."""
    nominal = {10.0: 0.4, 12.0: 0.65, 15.0: 1.0}
    sel = [r for r in rows if abs(r["t0_s"] - 8.0) < 1e-9
           and abs(r["bow_wave_m"] - nominal.get(float(r["speed_kn"]), np.nan)) < 1e-9]
    if not sel:
        return None
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))

    def levels(ax, rr, xkey, label):
        """The 1e-3 and 1e-4 levels of the rows ``rr`` against ``xkey``, one colour per group."""
        rr = sorted(rr, key=lambda r: r[xkey])
        col = None
        for p, m in (("p1e-3", "o-"), ("p1e-4", "s--")):
            ln, = ax.plot([r[xkey] for r in rr], [r["channels"]["fz_kN"][p] for r in rr], m, color=col,
                          label=f"{label}, P={p[1:]}")
            col = ln.get_color()
            ens = [(r[xkey], r["ensemble"]["fz_kN"]) for r in rr if (r.get("ensemble") or {}).get("fz_kN")]
            if ens:   # --ensemble K: the 5-95 % spread over the seed sets, about the members' median
                x = np.array([e[0] for e in ens], float)
                med = np.array([e[1][p + "_median"] for e in ens], float)
                lo, hi = (np.array([e[1][p + "_spread"][i] for e in ens], float) for i in (0, 1))
                ax.errorbar(x, med, yerr=[med - lo, hi - med], fmt="none", ecolor=col, capsize=3, alpha=0.6)

    for hs in sorted({r["hs_m"] for r in sel if r["heading_deg"] == 180}):
        levels(a1, [r for r in sel if r["heading_deg"] == 180 and r["hs_m"] == hs], "speed_kn", f"Hs {hs:g} m")
    a1.set_xlabel("speed [kn]")
    a1.set_title("head seas, T0 8 s")
    for mu in sorted({r["heading_deg"] for r in sel}):
        levels(a2, [r for r in sel if r["heading_deg"] == mu and r["speed_kn"] == 15.0], "hs_m", f"heading {mu:g}°")
    a2.set_xlabel("Hs [m]")
    a2.set_title("15 kn, T0 8 s")
    for a in (a1, a2):
        a.set_ylabel("F_Z level [kN]")
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7)
    k = max(((r.get("ensemble") or {}).get("members") or 1) for r in sel)
    spread = f"; bars: 5-95 % over {k} seed sets" if k > 1 else ""
    fig.suptitle(f"Speed and Hs trends of the vertical visor load (VALC106 Fig. 5.9 style){spread}")
    tight_layout(fig)
    return fig
