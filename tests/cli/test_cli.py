"""The command line: every README and configs/ example runs; bad input exits 1 with the field
path and no traceback; bad usage exits 2."""

import csv
import json
import re
import shlex
import subprocess

import pytest
from conftest import CONFIGS, ROOT, SHORT, ride, ride_process


def fenced_blocks(text, languages=("bash", "sh", "shell", "")):
    """The contents of the fenced blocks of a Markdown text in one of ``languages`` (every
    fence opens or closes a block in turn, so a ```python block is skipped whole)."""
    blocks = re.findall(r"^```([\w-]*)\n(.*?)^```$", text, flags=re.S | re.M)
    return [body for language, body in blocks if language in languages]


#: An event 60 m ahead, met at 3.6 s at 60 km/h inside SHORT's 8 s (the default 200 m is met
#: at 12 s): the trucks' rear wheels leave it their 2.4 s settling time before the end.
EVENT_SHORT = ["--set", "road.event.start=60"]


def readme_commands():
    """The `ride ...` lines of README.md's shell blocks."""
    blocks = fenced_blocks((ROOT / "README.md").read_text())
    lines = [line.split("#")[0].strip() for block in blocks for line in block.splitlines()]
    commands = [line for line in lines if line.startswith("ride ")]
    assert len(commands) > 20, "README's examples were not found"  # a parsing slip, not a pass
    return commands


def test_readme_starts_with_the_two_commands_and_ci_runs_the_second():
    text = (ROOT / "README.md").read_text()
    first_block = fenced_blocks(text)[0]
    commands = [line for line in first_block.splitlines() if line and not line.startswith("#")]
    assert len(commands) == 2
    assert commands[0].startswith("pip install") and "ride " in commands[0]
    assert commands[1].startswith("pip install") and "pytest" in commands[1]
    assert commands[1] in (ROOT / ".ci" / "run").read_text()


@pytest.mark.slow
@pytest.mark.parametrize("command", readme_commands())
def test_readme_command_runs(command, tmp_path):
    arguments = shlex.split(command)[1:]
    name = next(a for a in arguments if not a.startswith("-"))  # after ride's own -q, -v
    if name in ("simulate", "compare-damping", "sweep"):
        arguments += SHORT
    if name == "simulate" and ("road-bump" in command or "road.method=event" in command):
        arguments += EVENT_SHORT
    if name == "reproduce":  # never into the committed results; small budgets
        arguments += ["--quick", "--budget", "100", "--realisations", "2", "--out",
                      str(tmp_path / "paper")]
    if name == "optimise":  # a small budget; the last option given wins
        arguments += ["--budget", "60", "--final-realisations", "2", *SHORT]
    if name == "sensitivity":  # a small sample; the last option given wins
        arguments += ["--samples", "4"]
    if name == "pareto":  # two generations of the default population: the command's path
        arguments += ["--budget", "80"]
    arguments = [str(tmp_path / a) if previous == "--out" else a  # outputs into tmp_path
                 for previous, a in zip(["", *arguments], arguments, strict=False)]
    if name == "init":  # its directory into tmp_path too
        arguments[-1] = str(tmp_path / arguments[-1])
    result = ride(*arguments)
    assert result.returncode == 0, result.stderr


@pytest.mark.parametrize("vehicle", sorted(
    p.name for p in CONFIGS.glob("*.yaml")
    if not p.name.startswith(("road", "run", "optimise", "pareto"))))
@pytest.mark.parametrize("method", ["time", "statlin", "frequency"])
def test_every_vehicle_config_runs(vehicle, method):
    result = ride("simulate", "--vehicle", str(CONFIGS / vehicle), "--method", method,
                  "--json", *SHORT)
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)
    assert document["rows"][0]["aw_seat"] > 0


@pytest.mark.parametrize("road", sorted(p.name for p in CONFIGS.glob("road*.yaml")))
def test_every_road_config_runs(road):
    event = EVENT_SHORT if road == "road-bump.yaml" else []
    result = ride("simulate", "--road", str(CONFIGS / road), *SHORT, *event)
    assert result.returncode == 0, result.stderr


@pytest.mark.parametrize("run", sorted(p.name for p in CONFIGS.glob("run*.yaml")))
def test_every_run_config_runs(run):
    result = ride("simulate", "--config", str(CONFIGS / run), "--realisations", "2", *SHORT)
    assert result.returncode == 0, result.stderr


def test_json_document_shape():
    result = ride("simulate", "--speeds", "40,80", "--realisations", "2", "--json", *SHORT)
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)  # stdout is the JSON document and nothing else
    assert {"schema_version", "ride_version", "command", "config", "seed", "units", "rows",
            "constraints"} <= set(document)
    assert set(document["config"]) == {"vehicle", "road", "run"}
    assert [row["speed_kmh"] for row in document["rows"]] == [40.0, 80.0]
    for key in ("aw_seat", "aw_seat_wk", "comfort", "sws_front", "sws_rear", "dtl_front",
                "dtl_rear", "aw_seat_se", "lift_off", "vdv", "crest_factor"):
        assert key in document["rows"][0]
    assert document["units"]["sws_front"] == "mm"
    constraints = {c["constraint"]: c for c in document["constraints"]}
    assert {"static_deflection_front", "frequency_rear", "dtl_rear@80km/h"} <= set(constraints)
    rear = constraints["dtl_rear@80km/h"]
    assert rear["value"] == pytest.approx(document["rows"][1]["dtl_rear"])
    assert rear["margin"] == pytest.approx(1 / 3 - rear["value"])
    if rear["verdict"] == "uncertain":  # within 2 SE of the limit: no yes/no (2 roads)
        assert rear["satisfied"] is None
    else:
        assert rear["satisfied"] == (rear["value"] <= 1 / 3)


def test_out_writes_csv_and_json(tmp_path):
    result = ride("simulate", "--speeds", "50", "--seed", "3", "--out", str(tmp_path), *SHORT)
    assert result.returncode == 0, result.stderr
    with open(tmp_path / "simulate.csv") as handle:
        rows = list(csv.reader(handle))
    assert rows[0][:3] == ["speed [km/h]", "aw_seat [m/s^2]", "aw_seat_wk [m/s^2]"]
    assert float(rows[1][0]) == 50.0
    document = json.loads((tmp_path / "simulate.json").read_text())
    assert document["seed"] == 3 and document["config"]["run"]["seed"] == 3


def test_same_seed_same_result():
    first = ride("simulate", "--seed", "5", "--json", *SHORT).stdout
    second = ride("simulate", "--seed", "5", "--json", *SHORT).stdout
    assert first == second
    assert first != ride("simulate", "--seed", "6", "--json", *SHORT).stdout


def test_road_export_is_the_profile_the_simulator_uses(tmp_path):
    result = ride("road", "--class", "C", "--length", "200", "--dx", "0.05", "--seed", "1",
                  "--out", str(tmp_path))
    assert result.returncode == 0, result.stderr
    assert result.stdout == ""  # the profile is in the file; "wrote ..." is on stderr
    lines = (tmp_path / "road.csv").read_text().splitlines()
    assert lines[0] == "distance [m],elevation [m]"
    assert len(lines) == 1 + 4001
    from ridecli.responses import road_profiles
    from ridecli.road import ISO_8608_CLASSES, OrnsteinUhlenbeckRoad, RoadSpectrum

    expected = road_profiles(OrnsteinUhlenbeckRoad(RoadSpectrum(ISO_8608_CLASSES["C"])), 200.0,
                             0.05, 1, 1)[0]
    assert float(lines[1000].split(",")[1]) == pytest.approx(expected[999], rel=1e-12)


def test_measured_road_file_round_trip(tmp_path):
    out = tmp_path / "road.csv"
    assert ride("road", "--length", "600", "--out", str(tmp_path)).returncode == 0
    result = ride("simulate", "--set", "road.method=file", "--set", f"road.file={out}",
                  "--speeds", "40", *SHORT)
    assert result.returncode == 0, result.stderr


BAD_INPUTS = [
    (["--set", "bodies.cab.mass=-850"], "[bodies -> cab -> mass]"),
    (["--set", "suspension.rear.damper.c2=1.0"], "[suspension -> rear -> damper -> c2]"),
    (["--set", "suspension.front.springiness=3"], "[suspension -> front -> springiness]"),
    (["--set", "bodies.cab.mass=heavy"], "[bodies -> cab -> mass]"),
    (["--speeds", "100:30:10"], "--speeds 100:30:10: [speeds]"),
    (["--speeds", "30:100:0"], "[speeds]"),
    (["--speeds", ""], "[speeds]"),
    (["--set", "road.class=Q"], "[class]"),
    (["--vehicle", "no-such-file.yaml"], "no-such-file.yaml: cannot read file"),
    (["--set", "road.method=file", "--set", "road.file=missing.csv"], "missing.csv"),
]


@pytest.mark.parametrize(("arguments", "expected"), BAD_INPUTS)
def test_bad_input_exits_1_with_one_clear_line(arguments, expected):
    result = ride("simulate", *arguments)
    assert result.returncode == 1
    assert expected in result.stderr
    assert "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_malformed_and_wrong_yaml_files(tmp_path):
    broken = tmp_path / "broken.yaml"
    broken.write_text("bodies: [unclosed\n")
    result = ride("simulate", "--vehicle", str(broken))
    assert result.returncode == 1 and "malformed YAML at line" in result.stderr
    listed = tmp_path / "list.yaml"
    listed.write_text("- 1\n- 2\n")
    result = ride("simulate", "--road", str(listed))
    assert result.returncode == 1 and "expected a mapping" in result.stderr
    unknown = tmp_path / "road.yaml"
    unknown.write_text("class: C\nroughness: 3\n")
    result = ride("simulate", "--road", str(unknown))
    assert result.returncode == 1
    assert f"{unknown}: [roughness] unknown field" in result.stderr


def test_bad_road_csv_names_the_row(tmp_path):
    profile = tmp_path / "profile.csv"
    profile.write_text("distance [m],elevation [m]\n" + "".join(
        f"{i},{0.001 * i}\n" for i in range(20)) + "20,abc\n")
    result = ride("simulate", "--set", "road.method=file", "--set", f"road.file={profile}")
    assert result.returncode == 1
    assert "row 22" in result.stderr and "Traceback" not in result.stderr


@pytest.mark.parametrize("arguments", [["simulate", "--bogus"], ["simulate", "--method", "euler"],
                                       ["fly"], ["simulate", "--realisations", "many"]])
def test_bad_usage_exits_2(arguments):
    result = ride(*arguments)
    assert result.returncode == 2
    assert "Traceback" not in result.stderr


def test_help_documents_units_and_defaults():
    text = ride("simulate", "--help").stdout
    for fragment in ("[km/h]", "[s]", "Default: 60", "--realisations", "--method"):
        assert fragment in text
    assert ride("--help").returncode == 0
    assert ride("road", "--help").returncode == 0


def test_divergence_is_a_clear_error_and_writes_nothing(tmp_path):
    """A 50 ms step is beyond RK4's stability limit for the dampers' bleed slope (about
    1e5 N s/m on a 1054 kg axle): the run is refused before it starts, naming design, speed
    and the largest stable step, and writes nothing."""
    out = tmp_path / "results"
    result = ride("simulate", "--time-step", "0.05", "--speeds", "70", "--out", str(out), *SHORT)
    assert result.returncode == 1
    assert "too large for RK4 for design 0 at 70 km/h" in result.stderr
    assert "run.time_step <= 0.0104 s" in result.stderr
    assert "Traceback" not in result.stderr
    assert not out.exists()


def test_console_script_is_installed():
    import shutil

    executable = shutil.which("ride")
    assert executable is not None, "pip install -e . puts the 'ride' console script on PATH"
    result = subprocess.run([executable, "--help"], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0 and "simulate" in result.stdout


@pytest.mark.slow
def test_a_real_process_exits_0_1_and_2_without_tracebacks():
    """The other CLI tests run in-process; this one checks `python -m ridecli` itself."""
    good = ride_process("simulate", "--method", "statlin", "--json")
    assert good.returncode == 0 and json.loads(good.stdout)["rows"]
    bad = ride_process("simulate", "--set", "bodies.cab.mass=-1")
    assert bad.returncode == 1 and "[bodies -> cab -> mass]" in bad.stderr
    usage = ride_process("simulate", "--bogus")
    assert usage.returncode == 2
    assert "Traceback" not in bad.stderr + usage.stderr
