"""Which off-screen OpenGL backend MuJoCo can render with here: EGL or OSMesa.

This module does not import :mod:`mujoco`: importing mujoco with ``MUJOCO_GL=osmesa`` binds
PyOpenGL to OSMesa for the life of the process, so the choice has to be made, and
``MUJOCO_GL``/``PYOPENGL_PLATFORM`` set, before that import. Each backend is tried in a short
subprocess, so a broken driver cannot crash the caller. ``visor-mj video`` calls
:func:`choose_backend` first; :func:`visor_mj.sim.render.select_backend` then activates it.
"""
from __future__ import annotations

import os
import subprocess
import sys

from .errors import VisorInputError

__all__ = ["RenderError", "choose_backend", "probe"]

#: What each off-screen backend needs (Debian/Ubuntu packages).
NEEDS = {"egl": "install libegl1 and libegl-mesa0", "osmesa": "install libosmesa6"}

_PROBE = r"""
import mujoco
m = mujoco.MjModel.from_xml_string('<mujoco><worldbody><light pos="0 0 3"/>'
    '<geom type="box" size="1 1 1" rgba="1 0 0 1"/></worldbody></mujoco>')
d = mujoco.MjData(m); mujoco.mj_forward(m, d)
r = mujoco.Renderer(m, 16, 16); r.update_scene(d); img = r.render(); r.close()
assert img.max() > 0
print("ok")
"""


class RenderError(VisorInputError):
    """No off-screen OpenGL backend (one-line message with the fix)."""


def probe(backend: str, timeout: float = 60.0) -> bool:
    """True if MuJoCo renders a frame with ``MUJOCO_GL=backend`` (in a subprocess)."""
    env = dict(os.environ, MUJOCO_GL=backend, PYOPENGL_PLATFORM=backend)
    try:
        r = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True,
                           text=True, timeout=timeout)
    except (subprocess.TimeoutExpired, OSError):
        return False
    return r.returncode == 0 and "ok" in r.stdout


def _use(backend: str) -> str:
    os.environ["MUJOCO_GL"] = backend
    plat = os.environ.get("PYOPENGL_PLATFORM", "").lower()
    if plat and plat != backend and "mujoco" not in sys.modules:
        os.environ["PYOPENGL_PLATFORM"] = backend
    return backend


def choose_backend(verbose: bool = True) -> str:
    """``MUJOCO_GL`` if it renders, else EGL, then OSMesa; set it in the environment and return it.

    A ``MUJOCO_GL`` that does not render falls back to the other backend with a one-line message
    saying what to install. If mujoco is already imported with the broken one, the switch is not
    possible in this process, and :class:`RenderError` says which value to set instead.
    """
    say = (lambda m: print(m, file=sys.stderr)) if verbose else (lambda m: None)
    env = os.environ.get("MUJOCO_GL", "").strip().lower()
    order = [env, "osmesa" if env == "egl" else "egl"] if env in NEEDS else ["egl", "osmesa"]
    if env and env not in NEEDS:
        say(f"video: MUJOCO_GL={env!r} cannot render off screen; trying egl, then osmesa")
    for backend in order:
        if not probe(backend):
            continue
        if env in NEEDS and backend != env:
            if "mujoco" in sys.modules:
                raise RenderError(f"MUJOCO_GL={env} does not render here ({NEEDS[env]}); {backend} does: "
                                  f"set MUJOCO_GL={backend} before mujoco is imported")
            say(f"video: MUJOCO_GL={env} does not render here ({NEEDS[env]}); falling back to MUJOCO_GL={backend}")
        else:
            say(f"video: off-screen rendering with MUJOCO_GL={backend}")
        return _use(backend)
    raise RenderError("no off-screen OpenGL: " + "; ".join(f"{b} does not render ({NEEDS[b]})" for b in order))
