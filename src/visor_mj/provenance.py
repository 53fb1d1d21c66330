"""Provenance of the outputs: the versions of the package and of the libraries that made them.

This module owns :func:`versions`, the one definition of the ``"versions"`` record written into
``campaign.json``, the ``visor-mj sspa`` JSON and the generated files' provenance. It imports
nothing of the package but its version, so that every module may use it, and reads the libraries'
versions from their installed metadata, so that it imports none of them (mujoco stays in
:mod:`visor_mj.sim`).
"""
from __future__ import annotations

import functools
import platform
from importlib.metadata import PackageNotFoundError, version

__all__ = ["BASE_PACKAGES", "versions"]

#: The libraries every record names, in this order after ``visor_mj`` and ``python``.
BASE_PACKAGES = ("numpy", "scipy", "mujoco")


@functools.cache
def _version_of(name: str) -> str | None:
    """The installed version of the distribution ``name``, or None where it is not installed.

    Read once a process: the metadata lookup takes about 5 ms, and every simulated run records
    the versions."""
    try:
        return version(name)
    except PackageNotFoundError:                                        # pragma: no cover
        return None


def versions(*extra: str) -> dict:
    """``{"visor_mj", "python", "numpy", "scipy", "mujoco", *extra}`` -> version string.

    A library that is not installed is recorded as None. ``extra``: further libraries to record
    (e.g. ``"trimesh"`` for a mesh generator).
    """
    from . import __version__

    v: dict = {"visor_mj": __version__, "python": platform.python_version()}
    for name in BASE_PACKAGES + tuple(extra):
        v[name] = _version_of(name)
    return v
