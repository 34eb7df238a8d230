"""`ride reproduce` (issue 5): --quick writes every file with the stated headers, its numbers
are those of the individual commands with the same settings, and it resumes."""

import csv
import json

import pytest
from conftest import check_document, interrupt_when, ride

# The settings --quick applies (ridecli/studies/reproduction.py QUICK), as the individual
# commands take them
QUICK_RUN = ["--duration", "10", "--transient", "2", "--realisations", "2",
             "--speeds", "30:100:35"]

FILES = {
    "compare-damping": ["compare-damping.csv", "compare-damping.json", "aw-vs-speed.png",
                        "damper-curves.png", "equivalent-coefficient.png"],
    "optimise": ["table3.csv", "table3.json", "convergence.csv", "convergence.png",
                 "constraints.csv", "best-cs.yaml", "best-direct.yaml", "best-ga.yaml",
                 "best-pso.yaml"],
    "sweep": ["table4.csv", "table4.json", "f-vs-speed.png"],
    "road": ["psd.csv", "road.png"],
}


@pytest.fixture(scope="module")
def paper(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    result = ride("reproduce", "--quick", "--out", str(out))
    assert result.returncode == 0, result.stderr
    assert "[5/5] report done" in result.stderr
    return out


def _header(path):
    with open(path) as handle:
        return next(csv.reader(handle))


def _comparable(rows):
    return [{k: v for k, v in row.items() if k != "wall_time"} for row in rows]


@pytest.mark.slow
def test_every_file_is_written_with_its_header(paper):
    for folder, names in FILES.items():
        for name in names:
            assert (paper / folder / name).stat().st_size > 0, (folder, name)
    assert _header(paper / "optimise" / "table3.csv")[:2] == ["design", "kfs [N/m]"]
    assert _header(paper / "sweep" / "table4.csv") == [
        "quantity", "row", "30 km/h", "65 km/h", "100 km/h", "Average (%)"]
    assert _header(paper / "compare-damping" / "compare-damping.csv")[:3] == [
        "speed [km/h]", "model", "aw_seat [m/s^2]"]
    assert _header(paper / "road" / "psd.csv") == [
        "n [cycles/m]", "profile Gq [m^3]", "ISO 8608 line [m^3]", "road model Gq [m^3]"]
    report = (paper / "report.md").read_text()
    for heading in ("## Setup", "## 1. Damper models", "## 2. Optimisation", "Constraint margins",
                    "## 3. Speed sweep", "Comfort band", "## 4. Road", "## Run time"):
        assert heading in report
    for figure in ("compare-damping/aw-vs-speed.png", "optimise/convergence.png",
                   "sweep/f-vs-speed.png", "road/road.png"):
        assert f"]({figure})" in report and (paper / figure).exists()
    record = json.loads((paper / "reproduce.json").read_text())
    assert record["complete"] and record["seed"] == 0
    for path in [paper / "reproduce.json", *paper.glob("*/[!.]*.json")]:
        check_document(json.loads(path.read_text()))  # the layout of docs/json.md
    assert [row["stage"] for row in record["rows"]] == [
        "compare-damping", "optimise", "sweep", "road", "report"]


@pytest.mark.slow
def test_numbers_equal_the_individual_commands(paper):
    compared = json.loads(ride("compare-damping", *QUICK_RUN, "--json").stdout)
    mine = json.loads((paper / "compare-damping" / "compare-damping.json").read_text())
    assert mine["rows"] == compared["rows"]
    optimised = json.loads(ride(
        "optimise", "--algo", "all", "--budget", "100", "--final-realisations", "2",
        "--set", "run.duration=10", "--set", "run.transient=2", "--json").stdout)
    table3 = json.loads((paper / "optimise" / "table3.json").read_text())
    assert _comparable(table3["rows"]) == _comparable(optimised["rows"])
    table4 = json.loads((paper / "sweep" / "table4.json").read_text())
    best = table4["design_algorithm"].lower()
    swept = json.loads(ride("sweep", *QUICK_RUN, "--design",
                            str(paper / "optimise" / f"best-{best}.yaml"), "--json").stdout)
    assert table4["table4"] == swept["table4"]
    assert table4["table4_average"] == swept["table4_average"]


@pytest.mark.slow
def test_resume_continues_from_the_last_finished_stage(paper, tmp_path):
    import shutil

    out = tmp_path / "again"
    shutil.copytree(paper, out)
    record = json.loads((out / "reproduce.json").read_text())
    record["rows"], record["complete"] = record["rows"][:2], False
    (out / "reproduce.json").write_text(json.dumps(record))  # as if stopped after stage 2
    for folder in ("sweep", "road"):
        shutil.rmtree(out / folder)
    (out / "report.md").unlink()
    untouched = (out / "compare-damping" / "compare-damping.json").stat().st_mtime_ns
    fresh = ride("reproduce", "--out", str(out))
    assert fresh.returncode == 1 and "unfinished ride reproduce" in fresh.stderr
    result = ride("reproduce", "--out", str(out), "--resume")
    assert result.returncode == 0, result.stderr
    assert "[1/5] compare-damping already done" in result.stderr
    assert (out / "compare-damping" / "compare-damping.json").stat().st_mtime_ns == untouched
    assert json.loads((out / "sweep" / "table4.json").read_text())["table4"] == json.loads(
        (paper / "sweep" / "table4.json").read_text())["table4"]
    assert (out / "report.md").exists()
    again = ride("reproduce", "--out", str(out), "--resume")
    assert again.returncode == 1 and "that run finished" in again.stderr


def test_resume_refuses_new_settings_and_empty_directories(tmp_path):
    result = ride("reproduce", "--out", str(tmp_path), "--resume", "--budget", "10")
    assert result.returncode == 2
    result = ride("reproduce", "--out", str(tmp_path), "--resume")
    assert result.returncode == 1 and "nothing to resume" in result.stderr


@pytest.mark.slow
def test_ctrl_c_during_the_optimiser_then_resume(tmp_path):
    """A real Ctrl-C while DIRECT runs: exit 130, then --resume finishes the optimiser from its
    checkpoint with the result of an uninterrupted run, and the later stages."""
    out = tmp_path / "paper"
    code, stderr = interrupt_when(["reproduce", "--quick", "--budget", "300", "--out", out],
                                  out / "optimise" / "checkpoints" / "direct.npz")
    assert code == 130, stderr
    assert f"ride reproduce --out {out} --resume" in stderr and "Traceback" not in stderr
    # compare-damping runs beside the optimiser: recorded if it finished before the Ctrl-C
    recorded = [row["stage"] for row in json.loads((out / "reproduce.json").read_text())["rows"]]
    assert recorded in ([], ["compare-damping"]), recorded
    resumed = ride("reproduce", "--out", str(out), "--resume")
    assert resumed.returncode == 0, resumed.stderr
    assert ("[1/5] compare-damping already done" in resumed.stderr) == bool(recorded)
    reference = json.loads(ride(
        "optimise", "--algo", "all", "--budget", "300", "--final-realisations", "2",
        "--set", "run.duration=10", "--set", "run.transient=2", "--json").stdout)
    table3 = json.loads((out / "optimise" / "table3.json").read_text())
    assert _comparable(table3["rows"]) == _comparable(reference["rows"])
    assert table3["convergence"] == reference["convergence"]
    assert (out / "report.md").exists()
