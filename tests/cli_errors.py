"""A helper of the tests of bad input: the CLI must fail on one line, with exit status 2."""
from __future__ import annotations

from visor_mj.cli import main


def fails(capsys, argv, *match):
    """Run the CLI, expect exit 2 with a one-line error that contains every string in ``match``;
    return the error line."""
    rc = main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    errors = [e for e in err if e.startswith("visor-mj: error:")]
    assert rc == 2, err
    assert len(errors) == 1 and "Traceback" not in "\n".join(err), err
    for m in match:
        assert m in errors[0], errors[0]
    return errors[0]
