"""`ride compare-damping` from the shell (issue 3): the issue's examples, the output files and
plots, the reference overlay, and clear errors for bad reference files and strokes."""

import csv
import json

import pytest
from conftest import CONFIGS, SHORT, ride

FEW = ["--realisations", "2", *SHORT]  # the issue's examples, shortened for the suite

EXAMPLES = [
    ["--speeds", "40:90:10", "--realisations", "16", "--seed", "3"],
    ["--vehicle", str(CONFIGS / "tandem.yaml"), "--speeds", "60"],
    ["--equivalent-at", "amplitude=0.01,frequency=1.5", "--speeds", "30,60"],
]


@pytest.mark.slow
@pytest.mark.parametrize("arguments", EXAMPLES)
def test_issue_examples_run(arguments):
    result = ride("compare-damping", *arguments, *SHORT, "--json")
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)
    models = {row["model"] for row in document["rows"]}
    assert models == {"nonlinear", "equivalent", "equivalent-exact", "equivalent-eq8",
                      "statlin"}


def test_default_speeds_and_realisations_and_one_row_per_speed_and_model():
    result = ride("compare-damping", "--json", *SHORT)
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)
    assert document["realisations"] == 8
    speeds = sorted({row["speed_kmh"] for row in document["rows"]})
    assert speeds == [30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0]
    assert len(document["rows"]) == 8 * 5
    nonlinear = [row for row in document["rows"] if row["model"] == "nonlinear"]
    assert all(row["aw_seat_ratio"] == 1.0 for row in nonlinear)
    assert document["stroke"] == {"amplitude": 0.005, "frequency": 1.5}
    assert document["section_units"]["stroke"] == {"amplitude": "m", "frequency": "Hz"}


def test_nonlinear_rows_are_simulate_over_the_same_roads():
    """Common random numbers: the nonlinear model of compare-damping is `ride simulate` with
    the same seed and realisations, to the last digit."""
    common = ["--speeds", "50,80", "--seed", "4", "--realisations", "3", "--json", *SHORT]
    compared = json.loads(ride("compare-damping", *common).stdout)
    simulated = json.loads(ride("simulate", *common).stdout)
    nonlinear = [row for row in compared["rows"] if row["model"] == "nonlinear"]
    for mine, theirs in zip(nonlinear, simulated["rows"], strict=True):
        for key in ("aw_seat", "aw_seat_se", "sws_rear", "dtl_front"):
            assert mine[key] == theirs[key]


@pytest.mark.slow
def test_out_writes_tables_and_valid_plots_with_the_reference(tmp_path):
    reference = tmp_path / "measured-aw.csv"
    reference.write_text("speed [km/h],aw_seat [m/s^2],note\n30,0.45,x\n60,0.62,y\n")
    out = tmp_path / "compare"
    result = ride("compare-damping", "--speeds", "30,45,60", "--reference", str(reference),
                  "--out", str(out), *FEW)
    assert result.returncode == 0, result.stderr
    assert "RMS deviation" in result.stdout
    with open(out / "compare-damping.csv") as handle:
        table = list(csv.DictReader(handle))
    assert list(table[0])[:6] == ["speed [km/h]", "model", "aw_seat [m/s^2]",
                                  "aw_seat_se [m/s^2]", "aw_seat_ratio [-]",
                                  "aw_seat_ratio_se [-]"]
    assert len(table) == 3 * 5 + 2
    assert [row["aw_seat [m/s^2]"] for row in table if row["model"] == "reference"] == \
        ["0.45", "0.62"]
    document = json.loads((out / "compare-damping.json").read_text())
    deviation = {d["model"]: d["rms_deviation"] for d in document["reference_deviation"]}
    nonlinear = {row["speed_kmh"]: row["aw_seat"] for row in document["rows"]
                 if row["model"] == "nonlinear"}
    expected = (((nonlinear[30.0] - 0.45) ** 2 + (nonlinear[60.0] - 0.62) ** 2) / 2) ** 0.5
    assert deviation["nonlinear"] == pytest.approx(expected, rel=1e-12)
    from matplotlib.image import imread

    for name in ("aw-vs-speed.png", "damper-curves.png", "equivalent-coefficient.png"):
        data = (out / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
        image = imread(out / name)
        assert image.shape[0] > 300 and image.shape[1] > 500  # decodes, at a usable size


BAD_REFERENCES = [
    ("speed,aw\n30,0.4\n", "row 1: expected columns speed [km/h], aw_seat [m/s^2]"),
    ("speed [km/h],aw_seat [m/s^2]\n30,0.4\n40,fast\n", "row 3: expected a number"),
    ("speed [km/h],aw_seat [m/s^2]\n30,0.4\n-40,0.5\n", "row 3: expected a positive speed"),
    ("speed [km/h],aw_seat [m/s^2]\n30,0.4\n30,0.5\n", "row 3: speed 30 km/h appears twice"),
    ("speed [km/h],aw_seat [m/s^2]\n35,0.4\n", "row 2: speed 35 km/h is not among"),
    ("speed [km/h],aw_seat [m/s^2]\n", "no data rows"),
    ("", "empty"),
]


@pytest.mark.parametrize(("text", "expected"), BAD_REFERENCES)
def test_bad_reference_exits_1_naming_file_and_row(tmp_path, text, expected):
    reference = tmp_path / "measured-aw.csv"
    reference.write_text(text)
    result = ride("compare-damping", "--speeds", "30", "--reference", str(reference), *FEW)
    assert result.returncode == 1
    assert f"{reference}: " in result.stderr and expected in result.stderr, result.stderr
    assert "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_missing_reference_file(tmp_path):
    result = ride("compare-damping", "--reference", str(tmp_path / "none.csv"), *FEW)
    assert result.returncode == 1 and "cannot read reference" in result.stderr


@pytest.mark.parametrize(("stroke", "expected"), [
    ("amplitude=0.01", "[frequency] required field is missing"),
    ("amplitude=-1,frequency=1", "[amplitude] Input should be greater than 0"),
    ("0.01,1.5", "expected amplitude=<m>,frequency=<Hz>"),
    ("amplitude=0.01,frequency=1.5,phase=2", "[phase] unknown field"),
])
def test_bad_stroke_exits_1(stroke, expected):
    result = ride("compare-damping", "--equivalent-at", stroke, *FEW)
    assert result.returncode == 1
    assert f"--equivalent-at {stroke}: " in result.stderr and expected in result.stderr
    assert "Traceback" not in result.stderr
