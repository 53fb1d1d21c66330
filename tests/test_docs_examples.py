"""The documentation cannot rot: its examples run, its snippets are the examples, its links resolve.

* Every ``docs/examples/*.py`` runs to the end in a fresh temporary working directory (its own
  ``assert`` statements check physics: Hs of the record, RAOs in long waves, eq. 7 as the sum of
  its terms, ...) and prints what its page says it prints.
* A fenced ``python`` block in the docs whose first line is ``# docs/examples/NAME.py`` is an
  excerpt: its other lines must appear, in order and contiguous, in that file.
* Every relative link in README.md and docs/**/*.md points to an existing file, and a ``#anchor``
  into a Markdown file to one of its headings.
* The README starts with the two set-up commands that .ci/run executes, docs/ holds no absolute
  paths, and the README stays short.
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import visor_mj

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
EXAMPLES = sorted((DOCS / "examples").glob("*.py"))
MARKDOWN = [ROOT / "README.md"] + sorted(DOCS.rglob("*.md"))

#: a line each example must print (so that a silently shortened example fails too)
EXPECTED_OUTPUT = {
    "quickstart.py": "encounters in 180 s",
    "raos.py": "deg before the crest",
    "sea_state.py": "seed 11 carries 0.889 m0",
    "statistics.py": "levels at 1e-3, 1e-4",
    "visor_tables.py": "(calibrated): 100 t at 12 m",
    "read_output.py": "largest peak at t =",
}


def test_every_example_has_an_expected_line():
    assert EXAMPLES, "no docs/examples/*.py found"
    assert sorted(p.name for p in EXAMPLES) == sorted(EXPECTED_OUTPUT)


@pytest.mark.parametrize("example", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_runs(example, tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    # the examples import the same visor_mj as this test (an editable install or PYTHONPATH=src)
    src = str(Path(visor_mj.__file__).resolve().parents[1])
    env["PYTHONPATH"] = os.pathsep.join([src] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    proc = subprocess.run([sys.executable, str(example)], cwd=tmp_path, env=env, capture_output=True,
                          text=True, timeout=180)
    assert proc.returncode == 0, f"{example.name} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
    assert EXPECTED_OUTPUT[example.name] in proc.stdout, proc.stdout[-3000:]


_FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.M | re.S)


def _excerpts():
    for md in MARKDOWN:
        for m in _FENCE.finditer(md.read_text()):
            lines = m.group(2).splitlines()
            if m.group(1) == "python" and lines and re.fullmatch(r"# docs/examples/[\w.]+\.py", lines[0].strip()):
                yield md, lines[0].strip()[2:], lines[1:]


def test_there_are_excerpts():
    assert len(list(_excerpts())) >= 3


@pytest.mark.parametrize("md,path,lines", list(_excerpts()),
                         ids=[f"{md.relative_to(ROOT)}:{p}" for md, p, _ in _excerpts()])
def test_excerpt_is_verbatim(md, path, lines):
    source = (ROOT / path).read_text().splitlines()
    n = len(lines)
    assert n > 0
    assert any(source[i:i + n] == lines for i in range(len(source) - n + 1)), (
        f"{md.relative_to(ROOT)}: the excerpt of {path} is not a contiguous part of that file")


_LINK = re.compile(r"(?<!\!)\[[^\]]*\]\(([^)\s]+)\)")


def _strip_code(text: str) -> str:
    text = _FENCE.sub("", text)
    return re.sub(r"`[^`\n]*`", "", text)


def _slug(heading: str) -> str:
    """GitHub's heading anchor: lower case, punctuation dropped, spaces to hyphens."""
    h = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading.strip())   # links: keep the text
    h = h.replace("`", "").lower()
    h = "".join(c for c in h if c.isalnum() or c in " -_")
    return h.replace(" ", "-")


def _anchors(md: Path) -> set[str]:
    text = _FENCE.sub("", md.read_text())
    return {_slug(m.group(1)) for m in re.finditer(r"^#+\s+(.*?)\s*#*\s*$", text, re.M)}


def _links():
    for md in MARKDOWN:
        for m in _LINK.finditer(_strip_code(md.read_text())):
            target = m.group(1)
            if re.match(r"^[a-z][a-z0-9+.-]*:", target):      # http:, https:, mailto:
                continue
            yield md, target


def test_there_are_links():
    assert len(list(_links())) >= 50


@pytest.mark.parametrize("md,target", list(_links()), ids=[f"{md.relative_to(ROOT)}->{t}" for md, t in _links()])
def test_relative_link_resolves(md, target):
    path, _, anchor = target.partition("#")
    dest = (md.parent / path).resolve() if path else md
    assert dest.exists(), f"{md.relative_to(ROOT)}: link to a missing file: {target}"
    assert ROOT in dest.parents or dest == ROOT, f"{md.relative_to(ROOT)}: link outside the repository: {target}"
    if anchor and dest.suffix == ".md":
        assert anchor in _anchors(dest), f"{md.relative_to(ROOT)}: no heading #{anchor} in {dest.relative_to(ROOT)}"


def test_docs_have_no_absolute_paths():
    bad = re.compile(r"(?<![\w.~])/(work|root|home|tmp|Users)/")
    for p in MARKDOWN + EXAMPLES:
        for i, line in enumerate(p.read_text().splitlines(), 1):
            assert not bad.search(line), f"{p.relative_to(ROOT)}:{i}: absolute path: {line.strip()}"


def test_readme_starts_with_the_setup_commands():
    text = (ROOT / "README.md").read_text()
    first = _FENCE.search(text)
    assert first is not None
    assert first.group(2).splitlines() == ["python -m pip install -e '.[test]' && visor-mj demo",
                                           "python -m pytest"]
    assert len(text.encode()) <= 6500, "README.md is the front page: keep it near 6 kB, move detail to docs/"


def test_scenario_schema_is_the_modules():
    """docs/user/scenarios.md shows the schema that visor_mj.scenario generates, line for line."""
    from visor_mj import scenario

    schema = scenario.scenario_schema().splitlines()
    page = (DOCS / "user" / "scenarios.md").read_text()
    shown = [m.group(2).strip().splitlines() for m in _FENCE.finditer(page) if m.group(1) == "toml"]
    assert schema in shown, "docs/user/scenarios.md: the schema differs from visor_mj.scenario.scenario_schema()"
