"""Every file any command writes with --out is machine-readable: each CSV cell is a number
that float() parses, empty, or text in a column declared as text; each JSON document parses
with no NaN or Infinity token (issue 9)."""

import csv
import json

import pytest
from conftest import SHORT, ride

#: Columns whose cells are words, not numbers (every other column must parse with float()).
TEXT_COLUMNS = {"comfort", "design", "model", "algorithm", "constraint", "equation", "unit",
                "satisfied", "quantity", "row", "evaluation", "feasible", "time_feasible",
                "verdict", "variable", "active", "term", "response"}


def _no_constant(name):
    raise AssertionError(f"JSON token {name} is not JSON")


def _check_tree(root):
    """Parse every CSV cell and every JSON document under ``root``; the files checked."""
    checked = []
    for path in sorted(root.rglob("*.csv")):
        with open(path, newline="") as handle:
            rows = list(csv.reader(handle))
        header = rows[0]
        for number, row in enumerate(rows[1:], start=2):
            assert len(row) == len(header), (path, number)
            for column, cell in zip(header, row, strict=True):
                if column in TEXT_COLUMNS or cell == "":
                    continue
                try:
                    float(cell)
                except ValueError:
                    raise AssertionError(f"{path}: row {number}, column {column!r}: "
                                         f"{cell!r} is not a number") from None
        checked.append(path)
    for path in sorted(root.rglob("*.json")):
        json.loads(path.read_text(), parse_constant=_no_constant)
        checked.append(path)
    return checked


@pytest.mark.slow
def test_every_csv_cell_and_json_document_of_every_command_parses(tmp_path):
    optimise = ["--algo", "pso,direct", "--budget", "30", "--final-realisations", "2", *SHORT]
    commands = {
        "simulate": ["simulate", *SHORT, "--speeds", "40,80"],
        "compare-damping": ["compare-damping", *SHORT, "--speeds", "60", "--realisations", "2"],
        "optimise": ["optimise", *optimise],
    }
    for name, arguments in commands.items():
        result = ride(*arguments, "--out", tmp_path / name)
        assert result.returncode == 0, (name, result.stderr)
    result = ride("sweep", *SHORT, "--speeds", "40,80", "--realisations", "2",
                  "--design", tmp_path / "optimise" / "best-pso.yaml", "--out", tmp_path / "sweep")
    assert result.returncode == 0, result.stderr
    result = ride("road", "--length", "50", "--out", tmp_path / "road")
    assert result.returncode == 0, result.stderr
    result = ride("reproduce", "--quick", "--budget", "20", "--out", tmp_path / "paper")
    assert result.returncode == 0, result.stderr
    checked = _check_tree(tmp_path)
    names = {path.name for path in checked}
    # the files of every command were parsed, constraints.csv among them (np.float64 cells)
    for expected in ("simulate.csv", "simulate.json", "compare-damping.csv", "table3.csv",
                     "constraints.csv", "convergence.csv", "table4.csv", "road.csv", "psd.csv",
                     "reproduce.json"):
        assert expected in names, expected


def test_every_committed_result_parses():
    """The files in results/ are what users open first: the same checks as for a fresh run
    (main's constraints.csv held np.float64(...) cells)."""
    from conftest import ROOT

    assert len(_check_tree(ROOT / "results")) >= 10
