"""Every command line shown in README.md and docs/ is one the CLI accepts."""

import re
import shlex

import pytest

from tests.conftest import REPO
from tritex.cli import build_parser

DOCS = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]


def commands(path):
    """``tritex ...`` lines of the fenced code blocks in ``path``, continuations joined."""
    text = path.read_text()
    out = []
    for block in re.findall(r"```[a-z]*\n(.*?)```", text, flags=re.S):
        for line in block.replace("\\\n", " ").splitlines():
            line = line.split(" # ")[0].strip()
            if line.startswith("tritex "):
                out.append(line)
    return out


CASES = [(p.name, c) for p in DOCS for c in commands(p)]


def test_the_readme_shows_commands():
    assert any(name == "README.md" for name, _ in CASES)


@pytest.mark.parametrize(("doc", "line"), CASES)
def test_documented_command_parses(doc, line):
    args = build_parser().parse_args(shlex.split(line)[1:])
    assert callable(args.run)


def test_readme_stays_short():
    words = len((REPO / "README.md").read_text().split())  # what `wc -w` counts
    assert words <= 1300, f"README.md has {words} words: trim it to 1,300 or fewer"
