"""Limits of the config boundary: who an error blames, YAML that is refused, restraint of a
stiff vehicle."""

import time
from dataclasses import replace

import numpy as np
import pytest

from ridecli import config, reading
from ridecli.errors import ConfigError, ModelError
from ridecli.studies import load_setup
from ridecli.vehicle import assemble


def test_a_model_error_blames_every_source_of_its_fields(tmp_path):
    path = tmp_path / "run.yaml"
    path.write_text("duration: 20\ntransient: 5\n")
    with pytest.raises(ConfigError) as caught:
        load_setup(run=path, overrides=["run.duration=2"])
    assert str(caught.value) == (f"--set run.duration=2 and {path}: [transient, duration] "
                                 "transient (5.0 s) must be shorter than duration (2.0 s)")
    with pytest.raises(ConfigError) as caught:
        load_setup(run=path, overrides=["run.transient=30", "run.duration=20"])
    assert str(caught.value).startswith("--set run.transient=30 and --set run.duration=20: "
                                        "[transient, duration] transient (30.0 s)")


def test_a_vehicle_reference_error_names_its_field_and_override():
    with pytest.raises(ConfigError) as caught:
        load_setup(overrides=["seat.lower.body=moon"])
    assert str(caught.value).startswith("--set seat.lower.body=moon: [seat -> lower -> body] "
                                        "no body named 'moon' (bodies: seat, cab, frame")


def test_duplicate_keys_in_an_override_are_refused_but_merge_keys_are_not():
    with pytest.raises(ConfigError, match=r"^--set run.equivalent_at=\{amplitude: 1, "
                       r"amplitude: 2\}: refused YAML at line 1, column 16: key 'amplitude' "
                       r"given twice \(first at line 1\)$"):
        config.parse_override("run.equivalent_at={amplitude: 1, amplitude: 2}")
    merged = config.parse_override("run.equivalent_at=[&s {amplitude: 1}, {<<: *s, "
                                   "amplitude: 2}]")
    assert merged.value == [{"amplitude": 1}, {"amplitude": 2}]  # an explicit key wins a merge


def test_an_alias_bomb_is_refused_before_it_is_expanded():
    lines = ["a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    lines += [f"a{n}: &a{n} [" + ", ".join([f"*a{n - 1}"] * 9) + "]" for n in range(1, 9)]
    start = time.perf_counter()
    with pytest.raises(ConfigError, match="more than 100000 values once its aliases"):
        config.parse_override("run.speeds={" + ", ".join(lines) + "}")
    # Generous against a shared, slow host: the expansion alone would take minutes and
    # gigabytes; counting the composed nodes takes milliseconds.
    assert time.perf_counter() - start < 5.0


def test_a_recursive_alias_is_refused():
    # on main: an AttributeError traceback (the alias's node was still being composed)
    for text in ("run.speeds=&x [*x]", "run.speeds=&x {b: *x}"):
        with pytest.raises(ConfigError, match="a recursive alias"):
            config.parse_override(text)


def test_many_plain_aliases_are_refused():
    anchors = "[&a 1, " + ", ".join(["*a"] * 101) + "]"
    with pytest.raises(ConfigError, match="more than 100 aliases"):
        config.parse_override(f"run.speeds={anchors}")


def test_yaml_exponent_floats_are_numbers():
    for text, value in [("1e-3", 1e-3), ("4.1e5", 4.1e5), ("-2E4", -2e4), (".5e2", 50.0)]:
        assert config.parse_override(f"run.time_step={text}").value == value
    assert config.parse_override("run.speeds=30:40:10").value == "30:40:10"  # still a range


def test_a_stiff_suspension_beside_a_soft_seat_is_restrained():
    """K's eigenvalues span 1e10 N/m to a few N/m, below the old relative tolerance of 1e-9;
    the motion is restrained all the same, as the Jacobi-scaled K (unit diagonal, well
    conditioned) shows independently of the rank test."""
    setup = load_setup(overrides=["suspension.front.stiffness=1e10", "seat.stiffness=5"])
    assembly = assemble(config.to_vehicle(setup.vehicle))
    stiffness = assembly.stiffness_matrix
    eigenvalues = np.linalg.eigvalsh(stiffness)
    assert eigenvalues[0] <= 1e-9 * eigenvalues[-1]  # what the old test called singular
    scale = 1.0 / np.sqrt(np.diag(stiffness))
    assert np.linalg.eigvalsh(scale[:, None] * stiffness * scale[None, :])[0] > 1e-6
    vehicle = config.to_vehicle(setup.vehicle)
    floating = replace(vehicle, links=tuple(link for link in vehicle.links
                                            if link.role != "seat"))
    with pytest.raises(ModelError, match="not restrained by any spring"):
        assemble(floating)  # the seat on no spring floats: still refused


def test_a_long_value_is_an_excerpt_in_time_and_length():
    shared = [1] * 9
    for _ in range(8):
        shared = [shared] * 9  # 9**9 leaves, as billion laughs would build
    start = time.perf_counter()
    text = reading.excerpt(shared)
    assert len(text) <= reading.EXCERPT_LIMIT + 3
    # a full repr would take minutes; the excerpt milliseconds (10 s: room for a loaded host)
    assert time.perf_counter() - start < 10.0


def test_an_error_blames_the_override_of_its_own_field_not_a_later_siblings():
    with pytest.raises(ConfigError) as caught:
        load_setup(overrides=["suspension.front.damper.c1=-1",
                              "suspension.front.damper.c3=0.5"])
    assert str(caught.value).startswith("--set suspension.front.damper.c1=-1: [suspension -> "
                                        "front -> damper -> c1] Input should be greater than 0")
