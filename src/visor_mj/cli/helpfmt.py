"""Help formatters of the ``visor-mj`` subcommands: every option shows its default once.

argparse's ``ArgumentDefaultsHelpFormatter`` appends ``(default: X)`` to every help text, which
doubles a default the text already gives in words ("(default 8) (default: None)") and prints
"(default: None)" for options whose default is "not given". Here ``(default: X)`` is appended only
when the help does not mention its default already, the default is not None, and the option takes
a value (on/off flags have none). ``tests/test_cli_help.py`` walks every subcommand and checks it.
"""
from __future__ import annotations

import argparse
import re

#: the word "default" (not "default_rng")
DEFAULT_WORD = re.compile(r"\bdefault\b", re.IGNORECASE)

__all__ = ["DefaultsHelpFormatter", "RawDescriptionDefaultsHelpFormatter", "DEFAULT_WORD"]


class DefaultsHelpFormatter(argparse.HelpFormatter):
    """Appends ``(default: X)`` to an option's help unless it says its default already."""

    def _get_help_string(self, action):
        text = action.help or ""
        if (DEFAULT_WORD.search(text) or action.default is None or action.default is argparse.SUPPRESS
                or action.nargs == 0):                     # nargs 0: store_true/false/const, help, version
            return text
        if action.option_strings or action.nargs in (argparse.OPTIONAL, argparse.ZERO_OR_MORE):
            return text + " (default: %(default)s)"
        return text


class RawDescriptionDefaultsHelpFormatter(argparse.RawDescriptionHelpFormatter, DefaultsHelpFormatter):
    """:class:`DefaultsHelpFormatter` that keeps the description's line breaks."""
