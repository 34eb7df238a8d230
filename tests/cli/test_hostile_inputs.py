"""Hostile input at the config boundary: every file, option or ``--set`` a user can give ends in
one line on stderr naming its source and field, exit 1, never a traceback, a hang or a run on
absurd numbers."""

import os
import subprocess
import sys

import pytest
from conftest import CONFIGS, ROOT, ride

#: Most characters of stderr an error may take: one line of a path, a field path, a short
#: excerpt of the value given and the fields expected.
SHORT_ERROR = 400


def refused(result, *expected):
    """Assert one line on stderr, exit 1, no traceback, and that it contains ``expected``."""
    assert "Traceback" not in result.stderr
    assert result.returncode == 1, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and len(result.stderr) < SHORT_ERROR, result.stderr[:1000]
    for text in expected:
        assert text in lines[0], lines[0]


@pytest.mark.parametrize(("command", "option"), [
    ("simulate", "--vehicle"), ("road", "--road"), ("simulate", "--config"),
    ("optimise", "--config"), ("sweep", "--design")])
def test_a_binary_config_names_the_file(command, option, tmp_path):
    path = tmp_path / "binary.yaml"
    path.write_bytes(b"\xff\xfe\x00garbage\x80")
    refused(ride(command, option, path, "--out", tmp_path / "out"),
            f"{path}: cannot read file (not UTF-8 text: byte 0xff at line 1)")


def test_a_binary_road_profile_and_reference_name_the_file(tmp_path):
    profile = tmp_path / "profile.csv"
    profile.write_bytes(b"distance,elevation\n0,0\n1,0.001\n# caf\xe9\n")
    road = tmp_path / "road.yaml"
    road.write_text(f"method: file\nfile: {profile}\n")
    refused(ride("road", "--road", road), f"{profile}: cannot read road profile (not UTF-8 "
            "text: byte 0xe9 at line 4)")
    reference = tmp_path / "reference.csv"
    reference.write_bytes(b"speed [km/h],aw_seat [m/s^2]\n60,0.3\xe9\n")
    refused(ride("compare-damping", "--reference", reference, "--speeds", "60"),
            f"{reference}: cannot read reference (not UTF-8 text")


def test_a_fifo_is_refused_at_once(tmp_path):
    """A named pipe without a writer blocks open() for ever; a new process and a timeout
    keep this test from hanging when it does."""
    fifo = tmp_path / "vehicle.yaml"
    os.mkfifo(fifo)
    process = subprocess.run([sys.executable, "-m", "ridecli", "simulate", "--vehicle",
                              str(fifo)], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert process.returncode == 1
    assert process.stderr == f"error: {fifo}: cannot read file (a named pipe, expected a " \
                             "regular file)\n"


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/null"])
def test_a_device_is_not_a_config(device):
    refused(ride("compare-damping", "--reference", device, "--speeds", "60"),
            f"{device}: cannot read reference (a character device, expected a regular file)")


def test_an_oversized_config_is_refused_before_it_is_parsed(tmp_path):
    path = tmp_path / "run.yaml"
    with open(path, "wb") as handle:
        handle.truncate(17 << 20)  # sparse: 17 MiB of NUL bytes, above the 16 MiB limit
    refused(ride("simulate", "--config", path), f"{path}: cannot read file (larger than the "
            "limit of 16 MiB)")


def test_deep_nesting_and_huge_integers_name_the_file(tmp_path):
    deep = tmp_path / "deep.yaml"
    deep.write_text("name: " + "[" * 500 + "]" * 500 + "\n")
    refused(ride("simulate", "--vehicle", deep), f"{deep}: refused YAML at line 1",
            "nested deeper than 64 levels")
    digits = tmp_path / "digits.yaml"
    digits.write_text("duration: " + "9" * 5000 + "\n")
    refused(ride("simulate", "--config", digits), f"{digits}: refused YAML: Exceeds the limit "
            "(4300 digits)")


def billion_laughs(levels=9):
    """YAML of nine-fold nested aliases: a few hundred bytes, 9**levels values expanded."""
    lines = ["a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    for level in range(1, levels):
        lines.append(f"a{level}: &a{level} [" + ", ".join([f"*a{level - 1}"] * 9) + "]")
    return lines


def test_alias_bombs_are_refused_quickly(tmp_path):
    path = tmp_path / "run.yaml"
    path.write_text("\n".join(billion_laughs()) + "\n")
    refused(ride("simulate", "--config", path), f"{path}: refused YAML at line",
            "more than 100000 values once its aliases are expanded")
    flow = "[" + ", ".join(line.split(": ", 1)[1] for line in billion_laughs(7)) + "]"
    refused(ride("road", "--set", f"run.speeds={flow}"), "--set run.speeds=[&a0 [lol",
            "refused YAML", "more than 100000 values")


def test_duplicate_keys_are_refused_with_their_line(tmp_path):
    path = tmp_path / "run.yaml"
    path.write_text("duration: 20\ntransient: 2\nduration: 30\n")
    refused(ride("simulate", "--config", path), f"{path}: refused YAML at line 3, column 1: key "
            "'duration' given twice (first at line 1)")


def test_a_long_value_is_quoted_as_an_excerpt():
    result = ride("simulate", "--set", "run.method=" + "x" * 100_000)
    refused(result, "[method] Input should be 'time', 'frequency' or 'statlin', got 'xxx",
            "(100000 characters)")


@pytest.mark.parametrize(("override", "first"), [
    ("no.such.field=1", "no"), ("foo.bar=1", "foo")])
def test_an_unknown_path_names_the_override_and_the_fields_allowed(override, first):
    path = " -> ".join(override.split("=")[0].split("."))
    refused(ride("road", "--set", override), f"--set {override}: [{path}] unknown field "
            f"'{first}'; expected one of: name, gravity, bodies, occupant",
            "tyre, constraints (or a section: road, run, optimise)")


def test_a_model_error_names_the_option_that_set_the_field():
    refused(ride("simulate", "--duration", "2"), "--duration 2 and built-in run config: "
            "[transient, duration] transient (5.0 s) must be shorter than duration (2.0 s)")


def test_a_damper_error_names_the_override():
    law = "suspension.front.damper={law: table, velocity: [1, 0], force: [0, 1]}"
    refused(ride("simulate", "--set", law), f"--set {law}: [suspension -> front -> damper] "
            "table damper: velocities must be strictly increasing")


def test_a_stiff_suspension_is_refused_for_its_value_not_as_unrestrained():
    refused(ride("simulate", "--method", "frequency", "--set",
                 "suspension.front.stiffness=1e15"),
            "--set suspension.front.stiffness=1e15: [suspension -> front -> stiffness] Input "
            "should be less than or equal to 10000000000, got 1000000000000000.0")


def test_a_nan_in_a_damper_table_is_refused_at_the_config(tmp_path):
    text = (CONFIGS / "vehicle.yaml").read_text()
    law = "{law: power, c1: 36.54, c2: 1.487, c3: 0.5996, v_bleed: 1.0, velocity_unit: mm/s}"
    assert law in text
    path = tmp_path / "vehicle.yaml"
    path.write_text(text.replace(law, "{law: table, velocity: [-1, 0, .nan, 1], force: "
                                      "[-1000, 0, 500, 1000]}", 1))
    refused(ride("simulate", "--vehicle", path), f"{path}: [suspension -> front -> damper -> "
            "velocity -> 2] Input should be a finite number, got nan")


@pytest.mark.parametrize(("override", "path"), [
    ("bodies.seat.mass=.inf", "bodies -> seat -> mass"),
    ("bodies.frame.x=.nan", "bodies -> frame -> x"),
    ("gravity=.inf", "gravity"),
    ("seat.stiffness=.inf", "seat -> stiffness"),
    ("seat.damping=.inf", "seat -> damping"),
    ("suspension.front.damper.c1=.inf", "suspension -> front -> damper -> c1"),
    ("static_load.front=.inf", "static_load -> front"),
    ("road.gq_n0=.inf", "gq_n0"),
    ("run.duration=.inf", "duration"),
])
def test_non_finite_numbers_are_refused(override, path):
    refused(ride("road", "--length", "10", "--set", override),
            f"--set {override}: [{path}] Input should be a finite number")


def test_an_infinite_seat_mass_in_a_file_is_refused(tmp_path):
    text = (CONFIGS / "vehicle.yaml").read_text()
    path = tmp_path / "vehicle.yaml"
    path.write_text(text.replace("seat:       {mass: 100,", "seat:       {mass: .inf,"))
    refused(ride("simulate", "--vehicle", path, "--method", "frequency"),
            f"{path}: [bodies -> seat -> mass] Input should be a finite number, got inf")


@pytest.mark.parametrize(("arguments", "expected"), [
    (["road", "--dx", "inf"], "--dx inf: [dx] Input should be a finite number, got inf"),
    (["road", "--dx", "1e-300"], "--dx 1e-300: [dx] Input should be greater than or equal to "
                                 "0.0001"),
    (["road", "--length", "inf"], "--length inf: [length] Input should be a finite number, "
                                  "got inf"),
    (["road", "--length", "1e300"], "the road profiles would need 3.2e+291 TB"),
    (["simulate", "--time-step", "1e-9"], "[time_step] Input should be greater than or equal "
                                          "to 0.000001"),
    (["simulate", "--duration", "1e300"], "[duration] Input should be less than or equal to "
                                          "3600"),
    (["simulate", "--speeds", "1e300"], "speeds must be positive and at most 400 km/h"),
    (["simulate", "--speeds", "1:1e9:1"], "the range '1:1e9:1' has 1000000000 speeds; at most "
                                          "1000"),
    (["simulate", "--set", "gravity=1e6"], "[gravity] Input should be less than or equal to "
                                           "100"),
])
def test_absurd_sizes_are_refused_before_anything_is_allocated(arguments, expected):
    refused(ride(*arguments), expected)


def test_numbers_are_strict_but_ints_are_floats(tmp_path):
    for text, expected in [("realisations: true\n", "[realisations] Input should be a valid "
                            "integer, got True"),
                           ('duration: "20"\n', "[duration] Input should be a valid number, "
                            "got '20'")]:
        path = tmp_path / "run.yaml"
        path.write_text(text)
        refused(ride("simulate", "--config", path), f"{path}: {expected}")
    refused(ride("road", "--set", "bodies.seat.mass=true"), "Input should be a valid number")
    ok = ride("road", "--length", "1", "--set", "run.seed=3", "--set", "road.dx=1e-2")
    assert ok.returncode == 0 and ok.stdout.startswith("distance [m],elevation [m]\n0.0,")
    assert len(ok.stdout.splitlines()) == 1 + 101  # 1 m at the YAML 1.2 float 1e-2 m
    ok = ride("simulate", "--method", "statlin", "--set", "run.duration=20", "--json")
    assert ok.returncode == 0, ok.stderr  # an int where a float is expected


@pytest.mark.parametrize("content", [b"\xff\xfe{", b"[" * 100_000 + b"]" * 100_000])
def test_a_hostile_resume_record_is_refused(content, tmp_path):
    (tmp_path / "run.json").write_bytes(content)
    refused(ride("optimise", "--resume", tmp_path), "nothing to resume (no readable run.json")


def test_an_impossible_date_and_an_oversized_csv_cell_name_the_file(tmp_path):
    path = tmp_path / "run.yaml"
    path.write_text("duration: 2001-13-45\n")  # a YAML timestamp that datetime refuses
    refused(ride("simulate", "--config", path), f"{path}: refused YAML: month must be in 1..12")
    profile = tmp_path / "profile.csv"
    cell = "x" * 200_000  # beyond the csv module's field limit of 131072 characters
    profile.write_text("".join(f"{0.01 * i},0.0\n" for i in range(100)) + f'1.0,"{cell}"\n')
    road = tmp_path / "road.yaml"
    road.write_text(f"method: file\nfile: {profile}\n")
    refused(ride("road", "--road", road, "--length", "0.5"), f"{profile}: row 101: malformed "
            "CSV (field larger than field limit (131072))")


def test_too_many_realisations_are_refused():
    refused(ride("simulate", "--set", "run.realisations=100000"), "--set run.realisations="
            "100000: [realisations] Input should be less than or equal to 1000")


@pytest.mark.parametrize("command", ["simulate", "sweep", "compare-damping", "road"])
def test_an_override_of_a_config_the_command_does_not_read_is_refused(command):
    # on main: silently ignored, exit 0
    refused(ride(command, "--set", "optimise.budget=3"),
            "--set optimise.budget=3: this command reads no optimise config")


@pytest.mark.parametrize(("arguments", "origin"), [
    (["simulate", "--method", "frequency", "--set", "bodies.foo.mass=1400"],
     "--set bodies.foo.mass=1400"),
    # in a load case of an operating-condition set (review of issue 11: it ended in "the
    # stiffness matrix is singular", naming neither the case nor the body)
    (["pareto", "--vehicle", "configs/quarter-car.yaml", "--config",
      "configs/pareto-robust-quarter-car.yaml", "--budget", "20", "--set",
      "pareto.conditions.loads.laden.set={bodies.foo.mass: 1400}"],
     "--set pareto.conditions.loads.laden.set={bodies.foo.mass: 1400}: conditions.loads.laden"),
])
def test_a_body_no_link_joins_is_refused_naming_who_made_it(arguments, origin):
    refused(ride(*arguments), f"error: {origin}: [bodies -> foo] expected every body joined to "
            "another or to the road by a link")
