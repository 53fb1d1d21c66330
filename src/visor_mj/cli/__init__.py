"""The ``visor-mj`` command line.

Each subcommand lives in its own module of this package and exposes
``register(subparsers)``, which adds its parser and sets ``func`` (called with the parsed
``argparse.Namespace``; returns an exit status or None). Input errors raise
:class:`visor_mj.errors.VisorInputError` and are printed on one line.
"""
from __future__ import annotations

import argparse
import importlib
import sys
import warnings

from ..errors import VisorInputError

#: Subcommand modules, in the order of the physics chain.
COMMANDS = [
    "sea",
    "rao",
    "visor",
    "run",
    "reproduce",
    "sspa",
    "sweep",
    "operability",
    "video",
    "failure",
    "demo",
]


def build_parser() -> argparse.ArgumentParser:
    from .. import __version__

    parser = argparse.ArgumentParser(
        prog="visor-mj",
        description="Wave loads on a ship's bow visor (VALC106 reproduction, MuJoCo reactions).",
    )
    parser.add_argument("--version", action="version", version=f"visor-mj {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        try:
            mod = importlib.import_module(f"{__name__}.{name}")
        except ModuleNotFoundError as exc:  # a command not built yet
            if exc.name == f"{__name__}.{name}":
                continue
            raise
        mod.register(sub)
    return parser


_SHOWN: set[str] = set()


def _show_warning(message, category, filename, lineno, file=None, line=None):
    """A warning on one line, as the errors are (``visor-mj: warning: ...``), each text once."""
    text = str(message)
    if text not in _SHOWN:
        _SHOWN.add(text)
        print(f"visor-mj: warning: {text}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 0
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("always", UserWarning)
            warnings.showwarning = _show_warning
            rc = args.func(args)
    except VisorInputError as exc:
        print(f"visor-mj: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # e.g. piped into `head`
        sys.stderr.close()
        return 0
    except KeyboardInterrupt:
        print("visor-mj: interrupted", file=sys.stderr)
        return 130
    return int(rc or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
