"""`ride sweep --design A --design B` from the shell (issue 12): every design against the
original, in the JSON, the CSV and the table; a bad design among several names its file."""

import csv
import json

import pytest
import yaml
from conftest import CONFIGS, ROOT, ride

DESIGNS = [ROOT / "results" / "optimise" / f"best-{name}.yaml" for name in ("pso", "ga")]
FAST = ["--method", "statlin", "--speeds", "40,80"]


def _designs():
    return [argument for path in DESIGNS for argument in ("--design", str(path))]


@pytest.mark.slow
def test_several_designs_each_get_rows_fall_ratios_and_averages(tmp_path):
    result = ride("sweep", *FAST, *_designs(), "--out", str(tmp_path), "--json")
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)
    assert {row["design"] for row in document["rows"]} == {"Original", "best-pso", "best-ga"}
    falls = {(row["design"], row["term"]) for row in document["table4"]
             if row["row"] == "Fall ratio (%)"}
    assert falls == {(d, f"f{k}") for d in ("best-pso", "best-ga") for k in range(1, 6)}
    assert len(document["table4_average"]) == 10
    assert [d["file"] for d in document["compared_designs"]] == [str(p) for p in DESIGNS]
    assert set(document["psd"][0]) == {"frequency", "original", "best_pso", "best_ga"}
    with open(tmp_path / "table4.csv") as handle:
        table = list(csv.reader(handle))
    assert [row[1] for row in table[1:6]] == ["Original", "best-pso", "Fall ratio (%) of best-pso",
                                             "best-ga", "Fall ratio (%) of best-ga"]
    assert all(row[-1] != "" for row in table[1:6] if row[1].startswith("Fall"))
    printed = ride("sweep", *FAST, *_designs())
    assert printed.returncode == 0 and "best-ga" in printed.stdout


def test_one_design_keeps_the_papers_labels():
    result = ride("sweep", *FAST, "--design", str(DESIGNS[0]), "--json")
    document = json.loads(result.stdout)
    assert {row["row"] for row in document["table4"]} == {"Original", "Optimized",
                                                         "Fall ratio (%)"}
    assert document["design_file"] == str(DESIGNS[0]) and "design" in document["config"]


def test_a_bad_design_among_several_names_its_file(tmp_path):
    result = ride("sweep", *FAST, *_designs(), "--design", str(CONFIGS / "quarter-car.yaml"))
    assert result.returncode == 1 and "Traceback" not in result.stderr
    assert "quarter-car.yaml: the design's bodies and links differ" in result.stderr
    missing = ride("sweep", *FAST, *_designs(), "--design", str(tmp_path / "none.yaml"))
    assert missing.returncode == 1 and "none.yaml: cannot read" in missing.stderr


@pytest.mark.parametrize("vehicle", ["vehicle", "tandem", "quarter-car"])
def test_every_shipped_vehicle_sweeps_several_designs(vehicle, tmp_path):
    """Two designs of each vehicle whose files share a stem: labelled Design 1, Design 2."""
    source = CONFIGS / f"{vehicle}.yaml"
    document = yaml.safe_load(source.read_text())
    document["suspension"]["front"]["stiffness"] *= 0.9
    paths = []
    for folder in ("a", "b"):
        (tmp_path / folder).mkdir()
        paths.append(tmp_path / folder / "design.yaml")
    paths[0].write_text(source.read_text())
    paths[1].write_text(yaml.safe_dump(document, sort_keys=False))
    result = ride("sweep", *FAST, "--vehicle", str(source), "--design", str(paths[0]),
                  "--design", str(paths[1]), "--json")
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)
    assert document["compared_designs"][0]["design"] == "Design 1"
    falls = {row["design"]: row["value"] for row in document["table4"]
             if row["row"] == "Fall ratio (%)" and row["term"] == "f1"
             and row["speed_kmh"] == 80}
    assert falls["Design 1"] == 0.0  # the original itself, over the same roads: exactly
    assert falls["Design 2"] != 0.0
