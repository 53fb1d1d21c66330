"""Provenance of the outputs: the versions of the package and of the libraries that made them.

This module owns :func:`versions`, the one definition of the ``"versions"`` record written into
``campaign.json``, the ``visor-mj sspa`` JSON and the generated tables' provenance files. It imports
nothing of the package but its version, so that every module may use it.
"""
from __future__ import annotations

import platform
from importlib import import_module

__all__ = ["BASE_PACKAGES", "versions"]

#: The libraries every record names, in this order after ``visor_mj`` and ``python``.
BASE_PACKAGES = ("numpy", "scipy", "mujoco")


def _version_of(name: str) -> str | None:
    """``name.__version__``, or None where the library is not installed (or has no version)."""
    try:
        return getattr(import_module(name), "__version__", None)
    except Exception:                                                   # pragma: no cover
        return None


def versions(*extra: str) -> dict:
    """``{"visor_mj", "python", "numpy", "scipy", "mujoco", *extra}`` -> version string.

    A library that cannot be imported is recorded as None (mujoco is imported only to read its
    version). ``extra``: further libraries to record (e.g. ``"trimesh"`` for a mesh generator).
    """
    from . import __version__

    v: dict = {"visor_mj": __version__, "python": platform.python_version()}
    for name in BASE_PACKAGES + tuple(extra):
        v[name] = _version_of(name)
    return v
