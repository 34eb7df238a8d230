"""`ride sweep` from the shell (issue 5): the examples, Table 4's files, clear errors for bad
speed specs and design files."""

import csv
import json

import pytest
from conftest import CONFIGS, ROOT, SHORT, ride

DESIGN = ROOT / "results" / "optimise" / "best-pso.yaml"
FEW = ["--realisations", "2", *SHORT]


@pytest.mark.parametrize("arguments", [
    ["--speeds", "30:100:10"],
    ["--speeds", "20:120:5", "--realisations", "3", "--road", str(CONFIGS / "road-class-d.yaml")],
    ["--speeds", "40,60", "--method", "statlin", "--design", str(DESIGN)],
])
def test_examples_run(arguments):
    result = ride("sweep", *FEW, *arguments, "--json")
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)
    assert all(row["term"] in ("f1", "f2", "f3", "f4", "f5") for row in document["table4"])
    assert bool(document["table4_average"]) == ("--design" in arguments)
    labels = {row["row"] for row in document["table4"]}
    expected = {"Original", "Optimized", "Fall ratio (%)"} if "--design" in arguments else \
        {"Original"}
    assert labels == expected


@pytest.mark.slow
def test_out_writes_table4_and_the_figure(tmp_path):
    result = ride("sweep", "--speeds", "30:100:10", "--design", str(DESIGN), "--out",
                  str(tmp_path), *FEW)
    assert result.returncode == 0, result.stderr
    with open(tmp_path / "table4.csv") as handle:
        table = list(csv.reader(handle))
    speeds = [f"{s} km/h" for s in range(30, 101, 10)]
    assert table[0] == ["quantity", "row", *speeds, "Average (%)"]
    assert [row[1] for row in table[1:4]] == ["Original", "Optimized", "Fall ratio (%)"]
    assert table[1][0] == "f1 aw_seat [m/s^2]" and table[13][0] == "f5 dtl_rear [-]"
    assert table[1][-1] == "" and float(table[3][-1]) > 0  # the optimum lowers aw on average
    document = json.loads((tmp_path / "table4.json").read_text())
    assert document["design_file"] == str(DESIGN)
    assert document["config"]["design"]["bodies"] == document["config"]["vehicle"]["bodies"]
    f1 = next(row for row in document["table4_average"] if row["term"] == "f1")
    assert f1["standard_error"] > 0 and f1["average"] == float(table[3][-1])
    assert (tmp_path / "f-vs-speed.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(("speeds", "expected"), [
    ("", "[speeds]"), ("100:30:10", "[speeds]"), ("30:100:0", "[speeds]"),
    ("30:100:-10", "[speeds]"), ("0,30", "[speeds]"), ("-20", "[speeds]"), ("fast", "[speeds]"),
])
def test_bad_speed_specs_exit_1(speeds, expected):
    result = ride("sweep", "--speeds", speeds, *FEW)
    assert result.returncode == 1
    assert f"--speeds {speeds}: " in result.stderr and expected in result.stderr
    assert "Traceback" not in result.stderr


def test_bad_design_files_exit_1(tmp_path):
    missing = ride("sweep", "--design", str(tmp_path / "none.yaml"), *FEW)
    assert missing.returncode == 1 and "none.yaml: cannot read" in missing.stderr
    broken = tmp_path / "broken.yaml"
    broken.write_text("bodies: {cab: {mass: -3}\n")
    result = ride("sweep", "--design", str(broken), *FEW)
    assert result.returncode == 1 and "broken.yaml" in result.stderr
    result = ride("sweep", "--design", str(CONFIGS / "quarter-car.yaml"), *FEW)
    assert result.returncode == 1 and "bodies and links differ" in result.stderr
    result = ride("sweep", "--psd-speed", "55", "--speeds", "40,60", *FEW)
    assert result.returncode == 1 and "--psd-speed 55: not among" in result.stderr
    for outcome in (missing, result):
        assert "Traceback" not in outcome.stderr
