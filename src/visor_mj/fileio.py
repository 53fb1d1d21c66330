"""Atomic file output: write to a temporary file in the same folder, then ``os.replace``.

A reader never sees a half-written file, and an interrupted write leaves the old file (if any)
in place and no temporary behind.
"""
from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

from .errors import VisorInputError


@contextmanager
def atomic_path(path, label: str | None = None, suffix: str | None = None):
    """Yield a temporary path beside ``path``; on success move it onto ``path``, else delete it.

    The temporary has ``suffix`` (default: ``path``'s own, else ".tmp"), since writers such as
    imageio choose the format by it.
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
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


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
        folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".write-test.", dir=folder)
        os.close(fd)
        os.unlink(tmp)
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
