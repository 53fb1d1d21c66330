"""Atomic writes (visor_mj.fileio) give files the mode of an ordinary new file: 0o666 & ~umask.

``tempfile.mkstemp`` makes its file 0o600; moved into place as is, every output would be
unreadable to the group and others whatever the umask (issue 14, item 1).
"""
from __future__ import annotations

import json
import os
import stat
from pathlib import Path

import numpy as np
import pytest

from visor_mj import fileio


@pytest.fixture(params=[0o022, 0o027, 0o077, 0o002], ids=oct)
def umask(request):
    old = os.umask(request.param)
    try:
        yield request.param
    finally:
        os.umask(old)


def mode(p) -> int:
    return stat.S_IMODE(os.stat(p).st_mode)


#: what the umask leaves of rw-rw-rw-, written out (not computed with the code's formula)
EXPECTED = {0o022: 0o644, 0o027: 0o640, 0o077: 0o600, 0o002: 0o664}


def test_umask_is_read_without_changing_it(umask):
    assert fileio.current_umask() == umask
    assert os.umask(umask) == umask                      # still in force after the read


def test_atomic_writers_honour_the_umask(tmp_path, umask):
    from visor_mj import campaign  # the campaign's writers are the same helpers

    campaign.atomic_write_text(tmp_path / "a.txt", "x\n")
    campaign.atomic_write_bytes(tmp_path / "b.bin", b"\0")
    with fileio.atomic_path(tmp_path / "c.npz") as tmp:
        np.savez(tmp, x=np.arange(3))
    for name in ("a.txt", "b.bin", "c.npz"):
        assert mode(tmp_path / name) == EXPECTED[umask], name
    # the same as a file made with plain open()
    with open(tmp_path / "plain", "w"):
        pass
    assert mode(tmp_path / "plain") == EXPECTED[umask]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "b.bin", "c.npz", "plain"]   # no temporaries
    assert campaign.atomic_write_text is fileio.atomic_write_text    # one helper, not a copy


def test_replacing_a_file_gives_the_new_files_mode(tmp_path):
    p = tmp_path / "s.json"
    p.write_text("{}")
    os.chmod(p, 0o600)
    old = os.umask(0o022)
    try:
        fileio.atomic_write_text(p, "[]")
    finally:
        os.umask(old)
    assert mode(p) == 0o644 and p.read_text() == "[]"


@pytest.mark.parametrize("mask, expected", [(0o022, 0o644), (0o027, 0o640)])
def test_run_outputs_honour_the_umask(tmp_path, capsys, mask, expected):
    """Every file `visor-mj run` and `visor-mj rao --plot` write: NetCDF, npz, JSON, PNG."""
    from visor_mj.cli import main

    sc = tmp_path / "case.toml"
    sc.write_text('name = "t"\n[sea]\nseeds = [11]\n[run]\nhours = 0.02\nruns = 1\n')
    out = tmp_path / "out"
    png = tmp_path / "rao.png"
    wigley = __import__("pathlib").Path(__file__).parent / "data" / "wigley3.toml"
    old = os.umask(mask)
    try:
        assert main(["run", str(sc), "--out", str(out), "--no-progress"]) == 0
        assert main(["rao", str(wigley), "--omega", "4", "--plot", str(png)]) == 0
    finally:
        os.umask(old)
    files = sorted(out.iterdir())
    assert [p.name for p in files] == ["peaks_run0.npz", "summary.json", "windows_run0.nc"]
    for p in files + [png]:
        assert mode(p) == expected, p.name
    assert json.loads((out / "summary.json").read_text())["runs"][0]["run"] == 0
    capsys.readouterr()


def test_a_figure_laid_out_by_tight_layout_is_drawn_once_into_the_same_file():
    """fileio.tight_layout gives the subplot parameters and the PNG of ``fig.tight_layout()``,
    and figure_bytes then draws the figure once (fig.tight_layout leaves a layout engine on the
    figure that makes savefig draw it twice)."""
    import matplotlib
    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    def figure():
        fig, ax = plt.subplots(2, 1, figsize=(5, 4))
        ax[0].plot(np.arange(50.0) ** 2, label="a long legend label")
        ax[0].legend()
        ax[1].set(xlabel="time [s]", ylabel="vertical force [kN]", title="a title")
        fig.suptitle("two lines\nof title")
        draws = []
        fig.canvas.mpl_connect("draw_event", lambda ev: draws.append(1))
        return fig, draws

    ref, ref_draws = figure()
    ref.tight_layout()
    new, new_draws = figure()
    fileio.tight_layout(new)
    try:
        assert vars(new.subplotpars) == vars(ref.subplotpars)
        assert new.subplotpars.top < 0.9                 # laid out: room made for the title
        assert fileio.figure_bytes(new) == fileio.figure_bytes(ref)
        assert len(new_draws) == 1 and len(ref_draws) == 2
    finally:
        plt.close(ref)
        plt.close(new)


def test_netcdf_bytes_reads_back_identical_by_the_first_engine_that_writes(tmp_path, monkeypatch):
    """fileio.netcdf_bytes: the file of the first engine of NETCDF_ENGINES that writes the Dataset
    (netCDF4, then h5netcdf, then scipy), read back identical; a one-line error if none can."""
    import xarray as xr

    ds = xr.Dataset({"fz_kN": (("window", "sample"), np.arange(12.0).reshape(3, 4), {"units": "kN"})},
                    coords={"time_s": (("window", "sample"), np.arange(12.0).reshape(3, 4) * 0.01)},
                    attrs={"run": 2, "seed": 11})
    p = tmp_path / "w.nc"
    p.write_bytes(fileio.netcdf_bytes(ds))
    assert xr.load_dataset(p).identical(ds)
    monkeypatch.setattr(fileio, "NETCDF_ENGINES", ("no-such-engine", "h5netcdf"))
    p.write_bytes(fileio.netcdf_bytes(ds))
    assert xr.load_dataset(p, engine="h5netcdf").identical(ds)
    monkeypatch.setattr(fileio, "NETCDF_ENGINES", ("no-such-engine",))
    with pytest.raises(fileio.VisorInputError, match="cannot write NetCDF") as err:
        fileio.netcdf_bytes(ds)
    assert "\n" not in str(err.value)


def test_write_netcdf_is_atomic_and_falls_back_to_the_next_engine(tmp_path, monkeypatch):
    """fileio.write_netcdf: the file reads back identical; an engine that fails half-way is passed
    over; when none writes, the old file stays, no temporary is left and the error is one line."""
    import xarray as xr

    ds = xr.Dataset({"m_kNm": (("cell",), np.linspace(0.0, 1.0, 5), {"units": "kN m"})}, attrs={"seed": 3})
    p = tmp_path / "sweep.nc"
    fileio.write_netcdf(ds, p)
    assert xr.load_dataset(p).identical(ds)
    old = p.read_bytes()
    real = xr.Dataset.to_netcdf

    def half_written(self, path=None, *a, engine=None, **k):
        if engine == "netcdf4":
            Path(path).write_bytes(b"partial")                  # a writer that dies after writing
            raise OSError("disk full")
        return real(self, path, *a, engine=engine, **k)

    monkeypatch.setattr(xr.Dataset, "to_netcdf", half_written)
    fileio.write_netcdf(ds.assign_attrs(seed=4), p)            # netCDF4 fails: h5netcdf writes it
    assert xr.load_dataset(p).attrs["seed"] == 4
    monkeypatch.setattr(fileio, "NETCDF_ENGINES", ("netcdf4",))
    p.write_bytes(old)
    with pytest.raises(fileio.VisorInputError, match="cannot write NetCDF.*disk full") as err:
        fileio.write_netcdf(ds, p)
    assert "\n" not in str(err.value)
    assert p.read_bytes() == old and sorted(q.name for q in tmp_path.iterdir()) == ["sweep.nc"]


def test_figures_drawn_by_the_shared_renderer_are_the_bytes_of_their_own_renderers():
    """fileio's figures share one Agg renderer per size and dpi (texts measured once for all of
    them): a figure laid out and drawn after others of its size is byte for byte the figure that
    matplotlib's own renderers draw, and it keeps no hold on the shared renderer afterwards."""
    import io

    import matplotlib
    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    from matplotlib.layout_engine import TightLayoutEngine

    def figure(scale):
        fig, ax = plt.subplots(1, 2, figsize=(6, 3))
        x = np.linspace(0.0, 5.0 * scale, 200)
        ax[0].semilogy(x, np.exp(-x), ".", ms=2, label=f"exp, scale {scale:g}")   # mathtext tick labels
        ax[0].legend(fontsize=7)
        ax[1].plot(x, np.sin(x) * 1e3 * scale)
        ax[1].set(xlabel="time [s]", ylabel="force [kN]")
        fig.suptitle(f"figure {scale:g}")
        return fig

    def own(fig):                                     # matplotlib alone: its layout, its renderers
        TightLayoutEngine(rect=None).execute(fig)
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=110)
        return vars(fig.subplotpars).copy(), buf.getvalue()

    def shared(fig):
        fileio.tight_layout(fig)
        return vars(fig.subplotpars).copy(), fileio.figure_bytes(fig)

    fileio._drop_renderers()                           # this thread's renderers: none yet
    figs = []
    try:
        for scale in (1.0, 2.0, 3.0):
            figs += [figure(scale), figure(scale)]
            want, got = own(figs[-2]), shared(figs[-1])
            assert got[0] == want[0]
            assert got[1] == want[1]
        pool = vars(fileio._RENDERERS)["by_key"]
        assert len(pool) == 2                         # one at the layout's dpi, one at the file's
        for fig in figs[1::2]:
            assert "get_renderer" not in vars(fig.canvas)
            assert all(getattr(fig.canvas, "renderer", None) is not r for r in pool.values())
    finally:
        for fig in figs:
            plt.close(fig)


def test_a_signal_during_a_held_write_runs_its_handler_when_the_write_is_done():
    """fileio._signals_held (around every NetCDF write): a SIGTERM sent to the process while a
    write goes on, from another thread (so that the kernel may deliver it to any thread), runs its
    Python handler only when the block is left, once, and the handler in place before is back."""
    import signal
    import threading
    import time

    ran = []

    class Stop(Exception):
        pass

    def handler(signum, frame):
        ran.append(time.monotonic())
        raise Stop

    old = signal.signal(signal.SIGTERM, handler)
    try:
        with pytest.raises(Stop):
            with fileio._signals_held():
                sender = threading.Thread(target=lambda: [os.kill(os.getpid(), signal.SIGTERM) for _ in range(3)])
                sender.start()
                sender.join()
                t_end = time.monotonic() + 0.2
                while time.monotonic() < t_end:     # Python work, where a pending handler would run
                    sum(range(100))
                left = time.monotonic()
        assert len(ran) == 1 and ran[0] >= left
        assert signal.getsignal(signal.SIGTERM) is handler
    finally:
        signal.signal(signal.SIGTERM, old)


def _shared_renderers_here():
    return len(vars(fileio._RENDERERS).get("by_key", {}))


def test_a_forked_process_makes_its_own_renderers():
    """matplotlib's fonts cannot be used across a fork (forked figure workers drew garbled glyphs
    or failed in FreeType with the renderers, and their parsed mathtext, of the process they were
    forked from): a forked child starts with no shared renderer, its parent keeps its own."""
    import multiprocessing as mp

    import matplotlib
    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fileio._drop_renderers()
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.semilogy([1, 2], [1e-3, 1.0])
    try:
        fileio.tight_layout(fig)
        fileio.figure_bytes(fig)
    finally:
        plt.close(fig)
    assert _shared_renderers_here() == 2
    with mp.get_context("fork").Pool(1) as pool:
        assert pool.apply(_shared_renderers_here) == 0
    assert _shared_renderers_here() == 2
