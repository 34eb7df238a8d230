"""Regressions found by a hostile tester: each case once ended in a traceback or a wrong,
unloadable or silently mixed result; now it is one line on stderr and exit 1."""

import json

import pytest
from conftest import ride

from ridecli import __version__, studies
from ridecli.algorithms import PAPER_ALGORITHMS
from ridecli.studies import optimisation
from ridecli.studies import reproduction as pipeline


def refused(result, *expected):
    """One line on stderr, exit 1, no traceback, containing ``expected``."""
    assert "Traceback" not in result.stderr, result.stderr[-2000:]
    assert result.returncode == 1, result.stderr[-2000:]
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr[-2000:]
    for text in expected:
        assert text in lines[0], lines[0]


def _optimise_record(**changes):
    """A run.json as ``ride optimise --out`` writes it, with ``changes``."""
    setup = studies.load_setup(sections=("vehicle", "road", "run", "optimise"))
    record = optimisation.manifest(setup, list(PAPER_ALGORITHMS))
    record.update(changes)
    return record


def _reproduce_record(**changes):
    setup = pipeline.load(quick=True)
    record = {"ride_version": __version__, "command": "reproduce", "config": setup.documents,
              "seed": 0, "complete": False, "units": {"stage": None, "seconds": "s"},
              "rows": []}
    record.update(changes)
    return record


def _write(folder, name, record):
    folder.mkdir(parents=True, exist_ok=True)
    (folder / name).write_text(json.dumps(record))
    return folder


WRONG_SHAPES = {"a list": [1, 2], "null": None, "config a list": {"config": []},
                "no road": {"no road": True}, "ride 9.9": {"ride_version": "9.9"}}


@pytest.mark.parametrize("case", list(WRONG_SHAPES))
def test_resuming_a_run_json_of_the_wrong_shape_is_one_line(case, tmp_path):
    change = WRONG_SHAPES[case]
    if not isinstance(change, dict):
        record = change
    else:
        record = _optimise_record(**change)
        if record.pop("no road", False):
            del record["config"]["road"]
    folder = _write(tmp_path / "run", optimisation.MANIFEST, record)
    refused(ride("optimise", "--resume", folder), str(folder / "run.json"))


@pytest.mark.parametrize("algorithms", ["pso", ["xx"], [1], []])
def test_resuming_with_recorded_algorithms_of_the_wrong_kind_is_one_line(algorithms,
                                                                            tmp_path):
    folder = _write(tmp_path / "run", optimisation.MANIFEST,
                    _optimise_record(algorithms=algorithms))
    refused(ride("optimise", "--resume", folder), "[algorithms]")


@pytest.mark.parametrize("case", ["a list", "null", "config a list", "no road", "rows",
                                  "stage", "ride 9.9"])
def test_resuming_a_reproduce_json_of_the_wrong_shape_is_one_line(case, tmp_path):
    record = {"a list": [1], "null": None}.get(case, _reproduce_record())
    if case == "config a list":
        record["config"] = []
    elif case == "no road":
        del record["config"]["road"]
    elif case == "rows":
        record["rows"] = {}
    elif case == "stage":
        record["rows"] = [{"stage": "optimise", "seconds": "soon"}]
    elif case == "ride 9.9":
        record["ride_version"] = "9.9"
    folder = _write(tmp_path / "paper", pipeline.MANIFEST, record)
    refused(ride("reproduce", "--out", folder, "--resume"), str(folder / "reproduce.json"))


def test_a_damaged_reproduce_json_does_not_stop_a_new_run(tmp_path, monkeypatch):
    """A fresh run over a reproduce.json that is not a mapping replaces it (stages skipped
    here: only the check of the earlier record is under test; in one lane, since a spawned
    lane would run its stages for real, 4 s)."""
    folder = _write(tmp_path / "paper", pipeline.MANIFEST, [1, 2])
    monkeypatch.setattr(pipeline, "_stage", lambda *arguments: None)
    monkeypatch.setattr(optimisation, "lanes", lambda *arguments: 1)
    record = pipeline.reproduce(pipeline.load(quick=True), folder, False)
    assert record["complete"]
    assert json.loads((folder / pipeline.MANIFEST).read_text())["complete"]


@pytest.mark.parametrize(("command", "speeds"), [("sweep", "60,60"), ("simulate", "30,30.0000001"),
                                                  ("compare-damping", "60,90,60"),
                                                  ("optimise", "60,60")])
def test_a_speed_given_twice_is_refused(command, speeds, tmp_path):
    """A sweep over 60,60 wrote a Table 4 with two columns of one name (the JSON rows kept
    one of them); every command refuses the repeated speed."""
    refused(ride(command, "--speeds", speeds, "--out", tmp_path / "out"),
            "expected distinct speeds", "more than once")


def test_every_weight_zero_is_refused(tmp_path):
    """With every weight 0 the objective was 0 for every design and the run 'succeeded'."""
    refused(ride("optimise", "--algo", "pso", "--budget", "5", "--set",
                 "optimise.objective.weights={f1: 0, f2: 0, f3: 0, f4: 0, f5: 0}"),
            "[objective -> weights]", "positive weight")


def test_a_weight_zero_for_some_terms_still_runs():
    setup = studies.load_setup(overrides=["optimise.objective.weights={f1: 0}"],
                             sections=("vehicle", "road", "run", "optimise"))
    assert setup.optimise.objective.weights == {"f1": 0}


@pytest.mark.parametrize("stroke", ["amplitude=1e-300,frequency=1e300",
                                    "amplitude=1e-200,frequency=1.5"])
def test_a_stroke_whose_square_underflows_is_refused(stroke):
    """eq. (8) divides by omega X^2: at X = 1e-200 m that is 0 and the run ended in a
    ZeroDivisionError traceback."""
    refused(ride("compare-damping", "--equivalent-at", stroke, "--speeds", "60"),
            f"--equivalent-at {stroke}: [amplitude] expected 1e-06 to 1 m")


def test_a_profile_with_one_far_distance_is_refused(tmp_path):
    """1000 rows at 1 cm then one at 1000 km: the PSD of the statlin and frequency methods
    resampled it to 1e8 samples (MemoryError traceback under a 4 GB limit, or minutes)."""
    rows = [f"{0.01 * i:.2f},0.0" for i in range(1000)] + ["1000000.0,0.0"]
    profile = tmp_path / "gap.csv"
    profile.write_text("distance [m],elevation [m]\n" + "\n".join(rows) + "\n")
    refused(ride("simulate", "--method", "statlin", "--set", "road.method=file", "--set",
                 f"road.file={profile}"), f"{profile}: expected a profile of at most",
            "a gap in the distances?")


def test_a_file_named_checkpoints_in_out_is_one_line(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "checkpoints").write_text("not a folder\n")
    refused(ride("optimise", "--algo", "pso", "--budget", "5", "--out", out),
            f"--out {out}: {out / 'checkpoints'} is not a directory")


def test_a_range_of_tiny_steps_names_its_count_shortly():
    """'30:100:1e-300' printed the count with 300 digits."""
    result = ride("simulate", "--method", "statlin", "--speeds", "30:100:1e-300")
    refused(result, "has 7e+301 speeds; at most")
    assert len(result.stderr) < 200


def test_a_run_refused_before_its_first_iteration_leaves_nothing_to_resume(tmp_path):
    """On main run.json was written before DE refused its budget, so --resume repeated the
    refusal; the record is now written with the first checkpoint."""
    out = tmp_path / "run"
    result = ride("optimise", "--algo", "de", "--budget", "3", "--out", out)
    assert result.returncode == 1 and "allows no generation" in result.stderr
    assert not (out / "run.json").exists()
