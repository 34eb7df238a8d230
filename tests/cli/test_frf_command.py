"""``ride frf``: every shipped vehicle, the JSON against the schema, ``--out`` (CSV, JSON, PNG),
two overlaid designs, and bad input (exit 1, one line naming the option or field, no
traceback)."""

import csv
import json

import pytest
import yaml
from conftest import CONFIGS, ROOT, check_document, ride

#: Vehicle files: every configs/*.yaml with bodies (today quarter-car, tandem, vehicle).
VEHICLES = sorted(path.stem for path in CONFIGS.glob("*.yaml")
                  if "bodies" in (yaml.safe_load(path.read_text()) or {}))

#: A small grid: the layout is under test here, the numbers in tests/validation.
GRID = ["--frequencies", "0.5:20:12"]


def _ok(result):
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    return result


@pytest.mark.parametrize("damping", ["equivalent", "nonlinear"])
@pytest.mark.parametrize("vehicle", VEHICLES)
def test_every_shipped_vehicle(vehicle, damping):
    document = json.loads(_ok(ride("frf", "--vehicle", CONFIGS / f"{vehicle}.yaml",
                                   "--damping", damping, *GRID, "--json")).stdout)
    check_document(document)
    config = yaml.safe_load((CONFIGS / f"{vehicle}.yaml").read_text())
    tyres = [f"tyre_load_{name}" for name in config["tyre"]]
    suspensions = [f"sws_{name}" for name in config["suspension"]]
    expected = ["seat_acceleration", "seat_acceleration_wk", *suspensions, *tyres]
    assert [record["response"] for record in document["summary"]] == expected
    assert len(document["rows"]) == 12
    assert document["method"] == ("statlin" if damping == "nonlinear" else "frequency")
    for row in document["rows"]:
        assert all(row[f"{key}_gain"] > 0 for key in expected)
        assert all(-180 <= row[f"{key}_phase"] <= 180 for key in expected)


@pytest.mark.slow
def test_out_writes_csv_json_and_png_with_two_designs_overlaid(tmp_path):
    design = ROOT / "results" / "optimise" / "best-pso.yaml"
    softer = tmp_path / "softer.yaml"
    document = yaml.safe_load(design.read_text())
    document["suspension"]["front"]["stiffness"] *= 0.9
    softer.write_text(yaml.safe_dump(document, sort_keys=False))
    out = tmp_path / "frf"
    result = _ok(ride("frf", "--design", design, "--design", softer, *GRID, "--out", out))
    assert "wrote" in result.stderr
    assert result.stdout.count("best-pso") > 0 and result.stdout.count("softer") > 0
    written = json.loads((out / "frf.json").read_text())
    check_document(written)
    assert written["designs"] == ["Original", "best-pso", "softer"]
    assert sorted(written["config"]["designs"]) == ["best-pso", "softer"]
    with open(out / "frf.csv") as stream:
        rows = list(csv.reader(stream))
    expected = [key if unit is None else f"{key} [{unit}]"
                for key, unit in written["units"].items()]
    assert rows[0] == expected
    assert rows[0][:4] == ["design", "frequency [Hz]", "road_psd [m^2/Hz]",
                           "seat_acceleration_gain [(m/s^2)/m]"]
    assert len(rows) == 1 + 3 * 12
    assert {row[0] for row in rows[1:]} == {"Original", "best-pso", "softer"}
    assert (out / "frf.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # each design is its own: 10 % off the front spring changes the front working space (by 0.5 %)
    rms = {(r["design"], r["response"]): r["rms"] for r in written["summary"]}
    assert rms[("softer", "sws_front")] != pytest.approx(rms[("best-pso", "sws_front")],
                                                         rel=1e-3)


@pytest.mark.parametrize("same_file", [False, True])
def test_clashing_stems_are_labelled_design_k_as_sweep_labels_them(tmp_path, same_file):
    """Two files of one stem, or one file twice: ``Design 1``, ``Design 2`` (as ``ride sweep``
    labels them), each with its rows and its document; ``design_files`` says which is which."""
    design = ROOT / "results" / "optimise" / "best-pso.yaml"
    other = design if same_file else tmp_path / "best-pso.yaml"
    if not same_file:
        other.write_text(design.read_text())
    document = json.loads(_ok(ride("frf", "--design", design, "--design", other, *GRID,
                                   "--json")).stdout)
    assert document["designs"] == ["Original", "Design 1", "Design 2"]
    assert document["design_files"] == [str(design), str(other)]
    assert set(document["config"]["designs"]) == {"Design 1", "Design 2"}
    assert {row["design"] for row in document["rows"]} == set(document["designs"])


@pytest.mark.parametrize("arguments, message", [
    (["--frequencies", "0:80:10"], "--frequencies 0:80:10: expected LOW:HIGH:POINTS"),
    (["--frequencies", "1:80"], "--frequencies 1:80: expected LOW:HIGH:POINTS"),
    (["--frequencies", "1:80:100000"], "2 <= POINTS <= 20000"),
    (["--speed", "-5"], "--speed -5: [speeds]"),
    (["--set", "run.speeds=30:100:10"], "--set run.speeds=30:100:10: [speeds] expected one"),
    (["--design", "configs/tandem.yaml"], "configs/tandem.yaml: the design's bodies and links"),
    (["--design", "nowhere.yaml"], "nowhere.yaml: cannot read file"),
    (["--set", "suspension.front.stiffness=-1"], "--set suspension.front.stiffness=-1"),
])
def test_bad_input_is_one_line_and_exit_1(arguments, message):
    result = ride("frf", *arguments)
    assert result.returncode == 1, result.stderr
    assert "Traceback" not in result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], result.stderr
    assert result.stdout == ""


def test_bad_usage_exits_2():
    assert ride("frf", "--damping", "soft").returncode == 2


def test_the_api_result_has_a_frame_a_summary_frame_and_a_figure():
    from matplotlib.figure import Figure

    import ridecli

    result = ridecli.frf(vehicle=CONFIGS / "quarter-car.yaml", frequencies="1:10:6")
    assert len(result.to_frame()) == 6 and set(result.to_frame().columns) == set(result.units)
    assert list(result.to_frame("summary")["response"]) == result.responses
    assert isinstance(result.plot(), Figure)
    assert ridecli.FrequencyResponseResult.from_dict(result.to_dict()).rows == result.rows
