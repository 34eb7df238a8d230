"""README's benchmark examples (``python -m ridecli.bench ...``): each parses with the
benchmark's own command line. Running them takes minutes (the solve_ivp baseline alone is
about a minute), so the sections' helpers are tested on synthetic numbers and one-second runs
in tests/unit/test_bench_*.py."""

import shlex

from conftest import ROOT
from test_cli import fenced_blocks

from ridecli.bench import SECTIONS, parser

PREFIX = "python -m ridecli.bench"


def readme_bench_lines():
    """The ``python -m ridecli.bench`` lines of README.md's shell blocks, as arguments."""
    blocks = fenced_blocks((ROOT / "README.md").read_text())
    lines = [line.split("#")[0].strip() for block in blocks for line in block.splitlines()]
    return [shlex.split(line)[3:] for line in lines
            if line == PREFIX or line.startswith(PREFIX + " ")]


def test_every_readme_bench_example_parses():
    examples = readme_bench_lines()
    only = {arguments.only for arguments in map(parser().parse_args, examples)}
    # the default run and every section alone are shown (a parsing slip would find none)
    assert only >= {None, *SECTIONS}, only
