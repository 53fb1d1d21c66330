"""Atomic file output: write to a temporary file in the same folder, then ``os.replace``.

A reader never sees a half-written file, and an interrupted write leaves the old file (if any)
in place and no temporary behind. The finished file has the mode of an ordinary new file,
``0o666 & ~umask`` (``tempfile.mkstemp`` makes its file 0o600 whatever the umask; the mode is
set before the move).

Every writer of the package goes through :func:`atomic_path` (or the helpers built on it,
:func:`atomic_write_bytes`, :func:`atomic_write_text`, :func:`atomic_savefig`; a figure's bytes:
:func:`figure_bytes`, laid out once by :func:`tight_layout`; a NetCDF file: :func:`write_netcdf`, or
its bytes: :func:`netcdf_bytes`).
The checks of an output folder (:func:`check_writable`, :func:`output_folder`) and of a figure path
(:func:`check_figure_path`) are here too.
"""
from __future__ import annotations

import io
import os
import tempfile
import threading
from contextlib import contextmanager
from pathlib import Path

from .errors import VisorInputError

__all__ = ["atomic_path", "atomic_write_bytes", "atomic_write_text", "atomic_savefig", "figure_bytes", "tight_layout",
           "NETCDF_ENGINES", "netcdf_bytes", "write_netcdf",
           "current_umask", "new_file_mode", "check_writable", "output_folder", "check_figure_path", "FIGURE_SUFFIXES"]

_UMASK_LOCK = threading.Lock()


def current_umask() -> int:
    """The process umask, read without changing it where the system allows.

    Linux reports it in ``/proc/self/status`` ("Umask:" line, kernel 4.7+); elsewhere the only
    way is to set it and put it back (``os.umask``), done under a lock so that this module's own
    threads never see the temporary value.
    """
    try:
        with open("/proc/self/status", encoding="ascii", errors="replace") as f:
            for line in f:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    with _UMASK_LOCK:
        mask = os.umask(0o077)
        os.umask(mask)
    return mask


def new_file_mode() -> int:
    """The mode ``open(path, "w")`` gives a new file: ``0o666 & ~umask``."""
    return 0o666 & ~current_umask()


@contextmanager
def atomic_path(path, label: str | None = None, suffix: str | None = None):
    """Yield a temporary path beside ``path``; on success move it onto ``path``, else delete it.

    The temporary has ``suffix`` (default: ``path``'s own, else ".tmp"), since writers such as
    imageio choose the format by it. Before the move it gets the mode of an ordinary new file
    (:func:`new_file_mode`), so the umask decides who may read the output.
    A folder that cannot be written gives a one-line :class:`VisorInputError` naming ``label``
    (default: the path).
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=suffix or path.suffix or ".tmp", dir=path.parent)
        os.close(fd)
    except OSError as exc:
        raise VisorInputError(f"{label or path}: cannot write there ({exc.strerror or exc})") from None
    try:
        yield Path(tmp)
        os.chmod(tmp, new_file_mode())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def atomic_write_bytes(path, data: bytes, label: str | None = None) -> None:
    """Write ``data`` to ``path`` via a temporary file in the same folder and ``os.replace``."""
    with atomic_path(path, label=label) as tmp:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())


def atomic_write_text(path, text: str, label: str | None = None) -> None:
    """UTF-8 ``text`` to ``path``, atomically (:func:`atomic_write_bytes`)."""
    atomic_write_bytes(path, text.encode("utf-8"), label=label)


#: The Agg renderers that this thread's figures share, by (width, height, dpi) (:func:`_shared_renderer`).
_RENDERERS = threading.local()
#: The most renderers kept per thread (a renderer of a 1,000 × 700 pixel figure holds 2.8 MB).
_RENDERERS_MAX = 8


def _drop_renderers() -> None:
    """Forget this thread's shared renderers. A forked process does (``os.register_at_fork``):
    matplotlib's fonts cannot be used across a fork (two processes would read one font file through
    one file offset, and draw garbled glyphs or fail; matplotlib empties its own font cache in the
    child), and a renderer keeps the fonts of the mathtext it has parsed."""
    vars(_RENDERERS).clear()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_drop_renderers)


@contextmanager
def _shared_renderer(fig):
    """``fig`` measured and drawn, inside the context, by the Agg renderer of its size and dpi that
    the figures of this thread share, not by one of its own.

    matplotlib keeps the sizes of texts (and its parsed tick labels) per renderer, and an Agg
    canvas makes a new renderer for each figure and each change of dpi: every figure measured its
    labels twice, at its dpi for the layout and at the file's for the drawing. A shared renderer
    measures a text once for all the figures; a drawing starts by clearing the renderer (Agg's
    ``draw``), and a size is the same whichever renderer measures it, so the pixels are those of
    a renderer of the figure's own (a test compares the bytes). A canvas that is not plain Agg
    is left as it is."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg, RendererAgg

    canvas = fig.canvas
    plain_agg = getattr(type(canvas), "get_renderer", None) is FigureCanvasAgg.get_renderer
    if not plain_agg or "get_renderer" in vars(canvas):
        yield
        return
    pool = vars(_RENDERERS).setdefault("by_key", {})

    def get_renderer():
        w, h = canvas.get_width_height(physical=True)
        key = (w, h, canvas.figure.dpi)
        if key not in pool:
            if len(pool) >= _RENDERERS_MAX:
                pool.clear()
            pool[key] = RendererAgg(w, h, canvas.figure.dpi)
        canvas.renderer = pool[key]
        return canvas.renderer

    own = vars(canvas).get("renderer")
    canvas.get_renderer = get_renderer
    try:
        yield
    finally:
        del canvas.get_renderer
        if own is None:          # the figure keeps no renderer that other figures draw on
            vars(canvas).pop("renderer", None)
        else:
            canvas.renderer = own


def tight_layout(fig) -> None:
    """What ``fig.tight_layout()`` does (the same engine, ``rect=None`` as there: one pass), without
    the placeholder layout engine it leaves on the figure: with one, ``savefig`` draws the whole
    figure once more (to lay it out again) before it draws it into the file. The same subplot
    parameters, so the same pixels, in about half the time. Measured by the shared renderer of
    :func:`_shared_renderer`."""
    from matplotlib.layout_engine import TightLayoutEngine

    with _shared_renderer(fig):
        TightLayoutEngine(rect=None).execute(fig)


#: The xarray engines of a NetCDF file, in the order tried: netCDF4 (the Unidata library: it writes
#: a campaign windows file in about a quarter of h5netcdf's time, 0.03 against 0.12 s, and reads one
#: in half of it), then h5netcdf (NetCDF4 through h5py), then scipy (NetCDF3).
NETCDF_ENGINES = ("netcdf4", "h5netcdf", "scipy")


def _by_first_engine(write):
    """``write(engine)`` by the first of :data:`NETCDF_ENGINES` that succeeds (an engine not
    installed, or one that cannot store the Dataset, is passed over); its result, or a one-line
    VisorInputError that names each engine's failure if none does."""
    errors = []
    for eng in NETCDF_ENGINES:
        try:
            return write(eng)
        except Exception as exc:           # not installed, or a type it cannot store
            errors.append(f"{eng}: {(str(exc).splitlines() or [type(exc).__name__])[0]}")
    raise VisorInputError("cannot write NetCDF (" + "; ".join(errors) + ")")


@contextmanager
def _signals_held():
    """SIGINT and SIGTERM held back while a C library writes a file: their Python handlers run
    when the write is done, in the order the signals came (in the main thread, where Python runs
    them; elsewhere nothing to do). netCDF4 and HDF5 cut in the middle of a write by the exception
    of a handler can hang (a campaign worker told to stop did, until it was killed, leaving its
    partial temporary file). The handlers are swapped for one that notes the signal, rather than
    the signals blocked: a signal sent to the process may be delivered to any of its threads (an
    OpenBLAS thread, say), where a mask of this thread does not hold it, and Python would still run
    the handler in this thread at once."""
    import signal

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    came: list = []
    held = {}
    for sig in (signal.SIGINT, signal.SIGTERM):
        handler = signal.getsignal(sig)
        if callable(handler):                      # a Python handler (not SIG_IGN, SIG_DFL or C's)
            held[sig] = signal.signal(sig, lambda signum, frame: came.append(signum))
    try:
        yield
    finally:
        for sig, handler in held.items():
            signal.signal(sig, handler)
        for sig in dict.fromkeys(came):            # each once, as it came: its handler runs now
            signal.raise_signal(sig)


def netcdf_bytes(ds) -> bytes:
    """The NetCDF file of the xarray Dataset ``ds`` as bytes, by the first of :data:`NETCDF_ENGINES`
    that writes it; VisorInputError if none does (for files that fit in memory several times:
    else :func:`write_netcdf`)."""
    with _signals_held():
        return _by_first_engine(lambda eng: bytes(ds.to_netcdf(engine=eng)))


def write_netcdf(ds, path, label: str | None = None) -> None:
    """Write the xarray Dataset ``ds`` to the NetCDF file ``path``, atomically (:func:`atomic_path`:
    an error or an interrupt leaves the old file, if any, and no partial one), by the first of
    :data:`NETCDF_ENGINES` that writes it; a one-line VisorInputError if none does. The file is
    written on disk, not in memory first (a full-series file may be hundreds of MB). A Ctrl-C or a
    SIGTERM during the write takes effect when it is done (:func:`_signals_held`), and the
    temporary file is then removed."""
    with atomic_path(path, label=label) as tmp, _signals_held():
        _by_first_engine(lambda eng: ds.to_netcdf(tmp, engine=eng))


def figure_bytes(fig, fmt: str = "png", dpi=110) -> bytes:
    """The file of a matplotlib figure in the format ``fmt`` (a suffix without the dot), as bytes
    (drawn by the shared renderer of :func:`_shared_renderer`)."""
    buf = io.BytesIO()
    with _shared_renderer(fig):
        fig.savefig(buf, format=fmt, dpi=dpi)
    return buf.getvalue()


def atomic_savefig(fig, path, dpi=110, label: str | None = None) -> None:
    """Save a matplotlib figure to ``path`` atomically, in the format of its suffix (default PNG)."""
    atomic_write_bytes(path, figure_bytes(fig, Path(path).suffix.lstrip(".") or "png", dpi), label=label)


def _probe_writable(folder: Path) -> None:
    """Create ``folder`` (and its parents) if missing, then make and delete a file in it (OSError if not)."""
    folder.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".write-test.", dir=folder)
    os.close(fd)
    os.unlink(tmp)


def check_writable(folder, label: str = "--out") -> Path:
    """Create ``folder`` if needed and check that files can be written in it (one-line error naming ``label``)."""
    folder = Path(folder)
    try:
        _probe_writable(folder)
    except OSError as exc:
        raise VisorInputError(f"{label} {folder}: output folder is not writable ({exc.strerror or exc})") from None
    return folder


@contextmanager
def output_folder(path, label: str = "--out", keep=lambda folder: False):
    """Create the output folder ``path`` (if missing) and yield it as a Path.

    If the body raises and the folder did not exist before, the folder is removed with what was
    written into it, unless ``keep(folder)`` says it already holds results worth keeping (for
    example a resumable ``summary.json``). So a bad input found late leaves no empty folder and
    no partial file behind. A folder that cannot be created or written gives a one-line
    :class:`VisorInputError` naming ``label``.
    """
    import shutil

    folder = Path(path)
    existed = folder.exists()
    if existed and not folder.is_dir():
        raise VisorInputError(f"{label} {folder}: exists and is not a folder")
    top = folder.absolute()              # the highest folder that this call creates
    while not existed and not top.parent.exists():
        top = top.parent
    try:
        _probe_writable(folder)
    except OSError as exc:
        if not existed:
            shutil.rmtree(top, ignore_errors=True)
        raise VisorInputError(f"{label} {folder}: cannot write there ({exc.strerror or exc})") from None
    try:
        yield folder
    except BaseException:
        if not existed and not keep(folder):
            shutil.rmtree(top, ignore_errors=True)
        raise


#: Figure formats that the ``--plot`` options write (matplotlib chooses the format by suffix).
FIGURE_SUFFIXES = (".png", ".pdf", ".svg")


def check_figure_path(path, label: str = "--plot") -> Path:
    """Return ``path`` as a Path if it names a figure that can be written, else a one-line error."""
    p = Path(path)
    if p.suffix.lower() not in FIGURE_SUFFIXES:
        raise VisorInputError(f"{label}: the file must end in {', '.join(FIGURE_SUFFIXES)}, got {p.name!r}")
    if not p.parent.is_dir():
        raise VisorInputError(f"{label}: folder does not exist: {p.parent}")
    return p


def read_toml(path, label: str) -> dict:
    """Parse the TOML file ``path``; a one-line :class:`VisorInputError` naming ``label`` (e.g.
    "scenario", "sweep", "attachments") for a missing, unreadable, binary or invalid file."""
    import tomllib

    p = Path(path)
    if not p.is_file():
        raise VisorInputError(f"{label} file not found: {p}")
    try:
        return tomllib.loads(p.read_text(encoding="utf-8"))
    except OSError as exc:
        raise VisorInputError(f"{label}: cannot read {p}: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise VisorInputError(f"{label} {p.name}: not a text file") from None
    except tomllib.TOMLDecodeError as exc:
        raise VisorInputError(f"{label} {p.name}: invalid TOML ({str(exc).splitlines()[0]})") from None
