"""Every option of every ``visor-mj`` subcommand has a help text that gives its default once
(issue 14, item 6: "(default 8) (default: None)", defaults missing from video, no help in sspa)."""
from __future__ import annotations

import argparse
import re

import pytest

from visor_mj.cli import build_parser

WORD = re.compile(r"\bdefault\b", re.IGNORECASE)        # "default", not "default_rng"


def _subparsers(parser, path=()):
    for a in parser._actions:
        if isinstance(a, argparse._SubParsersAction):
            for name, sub in a.choices.items():
                yield " ".join(path + (name,)), sub
                yield from _subparsers(sub, path + (name,))


def _options():
    rows = []
    for name, sub in _subparsers(build_parser()):
        in_required_group = {id(a) for g in sub._mutually_exclusive_groups if g.required for a in g._group_actions}
        for a in sub._actions:
            if isinstance(a, (argparse._HelpAction, argparse._VersionAction, argparse._SubParsersAction)):
                continue
            if isinstance(a, (argparse._StoreTrueAction, argparse._StoreFalseAction)):
                continue
            rows.append(pytest.param(sub, a, a.required or id(a) in in_required_group or not a.option_strings,
                                     id=f"{name} {'/'.join(a.option_strings) or a.dest}"))
    return rows


def test_the_walk_sees_every_subcommand():
    names = {n for n, _ in _subparsers(build_parser())}
    assert {"sea", "rao", "visor", "visor tables", "visor plot", "visor attachments", "run", "reproduce", "sspa",
            "video", "sweep", "operability", "demo"} <= names


@pytest.mark.parametrize("sub, action, no_default", _options())
def test_option_help_gives_its_default_once(sub, action, no_default):
    assert action.help and action.help.strip(), "no help text"
    text = " ".join(sub.formatter_class(prog=sub.prog)._expand_help(action).split())
    assert "(default: None)" not in text
    n = len(WORD.findall(text))
    if no_default:                 # positional, required, or one of a required either-or pair
        assert n == 0, text
    else:
        assert n == 1, text
    if isinstance(action.default, (int, float)) and not isinstance(action.default, bool) and "(default:" in text:
        assert f"(default: {action.default})" in text


def test_help_quotes_no_machine_timing():
    for name, sub in _subparsers(build_parser()):
        text = " ".join(sub.format_help().split())
        assert not re.search(r"\bfrom [\d.]+ to [\d.]+ s\b", text), name


def test_the_command_line_is_built_without_the_heavy_libraries():
    """``visor-mj --help`` (and every command before it runs) builds the whole parser: it must
    not import the simulation, plotting or sweep libraries, each command imports its own when it
    runs (the operability command's defaults once pulled in dask and scipy: 0.4 s on every call)."""
    import subprocess
    import sys

    heavy = ["dask", "distributed", "scipy", "matplotlib", "xarray", "mujoco", "trimesh", "pandas", "zarr"]
    code = ("import sys; from visor_mj.cli import build_parser; build_parser(); "
            f"print(' '.join(m for m in {heavy!r} if m in sys.modules))")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == []
