"""Config loading, overrides, speed specs and the unit boundary."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ridecli import config
from ridecli.errors import ConfigError
from ridecli.studies import load_setup


@pytest.mark.parametrize(("spec", "speeds"), [
    ("60", [60.0]),
    (60, [60.0]),
    ("30,60,90", [30.0, 60.0, 90.0]),
    ("30:100:10", [30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0]),
    ("30:35:10", [30.0]),
    ("0.5:1.5:0.5", [0.5, 1.0, 1.5]),
    ([40, 80], [40.0, 80.0]),
])
def test_speed_specs(spec, speeds):
    assert config.parse_speeds(spec) == speeds


@pytest.mark.parametrize(("spec", "message"), [
    ("100:30:10", "empty"),
    ("30:100:0", "step"),
    ("30:100:-10", "step"),
    ("0,60", "positive"),
    ("-30", "positive"),
    ("", "no speeds"),
    ("fast", "number"),
    ("30:100", "start:stop:step"),
])
def test_bad_speed_specs(spec, message):
    with pytest.raises(ValueError, match=message):
        config.parse_speeds(spec)


def test_units_are_converted_once_at_the_boundary():
    setup = load_setup(run_options={"speeds": "36,72"})
    settings = config.to_run(setup.run)
    np.testing.assert_allclose(settings.speeds, [10.0, 20.0])  # km/h -> m/s
    vehicle = config.to_vehicle(setup.vehicle)
    front = next(link for link in vehicle.links if link.name == "suspension.front")
    # eq. (5) with v in mm/s: c1 [N/(mm/s)^c3] -> [N/(m/s)^c3], v_bleed 1 mm/s -> 1e-3 m/s
    assert front.damper.c1 == pytest.approx(36.54 * 1000**0.5996)
    assert front.damper.v_bleed == pytest.approx(1e-3)
    assert front.damper.force(0.1) == pytest.approx(36.54 * (1 + 1.487) * 100**0.5996)


def test_seat_interpretation_places_the_seat_forward_of_the_cab_centre():
    vehicle = config.to_vehicle(load_setup().vehicle)
    seat = next(link for link in vehicle.links if link.role == "seat")
    assert seat.lower.body == "cab"
    assert seat.lower.x == pytest.approx(2.47 + 0.2)


def test_overrides_reach_every_section():
    setup = load_setup(overrides=["suspension.front.stiffness=380000", "road.class=B",
                                  "run.duration=20", "vehicle.static_load.front=4100"])
    assert setup.vehicle.suspension["front"].stiffness == 380000
    assert setup.vehicle.static_load["front"] == 4100
    assert setup.road.road_class == "B"
    assert setup.run.duration == 20
    assert setup.documents["road"]["class"] == "B"


@pytest.mark.parametrize(("override", "expected"), [
    ("suspension.front.stiffness=-5", "--set suspension.front.stiffness=-5: "
     "[suspension -> front -> stiffness] Input should be greater than 0, got -5"),
    ("suspension.front.damper.c2=0.9", "[suspension -> front -> damper -> c2] c2 must be "
     "greater than 1"),
    ("bodies.cab.mass=heavy", "[bodies -> cab -> mass] Input should be a valid number"),
    ("suspension.front.colour=red", "[suspension -> front -> colour] unknown field; expected "
     "one of: upper, lower, stiffness, damping, damper, axle"),
    ("suspension.front.damper.c4=1", "expected one of: law, c1, c2, c3, v_bleed"),
    ("road.roughness=2", "[roughness] unknown field; expected one of: class, gq_n0"),
    ("road.class=Z", "--set road.class=Z: [class] Input should be 'A'"),
    ("run.transient=90", "transient (90.0 s) must be shorter than duration"),
    ("tyre.front.lower.body=moon", "no body named 'moon'"),
])
def test_bad_values_name_the_source_and_field(override, expected):
    with pytest.raises(ConfigError) as caught:
        load_setup(overrides=[override])
    assert expected in str(caught.value)


def test_malformed_yaml_names_file_and_line(tmp_path):
    path = tmp_path / "vehicle.yaml"
    path.write_text("bodies:\n  cab: {mass: 850\n")
    with pytest.raises(ConfigError, match=r"vehicle\.yaml: malformed YAML at line"):
        load_setup(vehicle=path)


def test_missing_file(tmp_path):
    with pytest.raises(ConfigError, match="cannot read file"):
        load_setup(road=tmp_path / "missing.yaml")


def test_frequency_method_defaults_to_equivalent_damping():
    assert load_setup(run_options={"method": "frequency"}).run.damping == "equivalent"
    assert load_setup().run.damping == "nonlinear"
    with pytest.raises(ConfigError, match="linear model"):
        load_setup(run_options={"method": "frequency", "damping": "nonlinear"})


@pytest.mark.parametrize("name", ["vehicle.yaml", "optimise.yaml"])
def test_packaged_defaults_are_the_shipped_configs(name):
    """configs/vehicle.yaml and configs/optimise.yaml document the built-in defaults: they
    must not drift apart."""
    from importlib import resources

    from conftest import CONFIGS

    packaged = resources.files("ridecli").joinpath("defaults", name).read_text()
    assert (CONFIGS / name).read_text() == packaged


def test_default_bounds_are_table_2():
    """Spec section 6, Table 2: original +-10 % (c3 rounded to 0.540/0.660 in the paper)."""
    optimise, _ = config.load("optimise")
    table2 = {"kfs": (369000, 451000), "krs": (1328400, 1623600), "cf1": (32.886, 40.194),
              "cf2": (1.338, 1.636), "cf3": (0.540, 0.660), "cr1": (44.694, 54.626),
              "cr2": (1.338, 1.636), "cr3": (0.540, 0.660)}
    assert list(optimise.variables) == list(table2)  # eq. (23)'s order
    for name, (lower, upper) in table2.items():
        assert (optimise.variables[name].lower, optimise.variables[name].upper) == (lower, upper)


def test_textbook_and_table_laws_from_yaml(tmp_path):
    setup = load_setup(overrides=[
        "suspension.front.damper={law: textbook, c: 54.34, eta: 0.6725, n: 0.5996}",
        "suspension.rear.damper={law: table, velocity: [-1, 0, 1], force: [-2000, 0, 8000]}",
    ])
    vehicle = config.to_vehicle(setup.vehicle)
    front, rear = (link.damper for link in vehicle.links if link.role == "suspension")
    assert front.c2 == pytest.approx(1 / 0.6725)
    assert rear.force(0.5) == pytest.approx(4000.0)


def test_yaml_speed_ranges_are_not_base_60_numbers(tmp_path):
    """YAML 1.1 reads 30:40:10 as the base-60 integer 110410; ride reads it as a range."""
    path = tmp_path / "run.yaml"
    path.write_text("speeds: 30:40:10\nduration: 20\n")
    assert load_setup(run=path).run.speeds == [30.0, 40.0]
    assert load_setup(overrides=["run.speeds=30:40:10"]).run.speeds == [30.0, 40.0]


@settings(max_examples=200, deadline=None)
@given(start=st.integers(1, 100), count=st.integers(1, 30), step=st.integers(1, 10),
       extra=st.floats(0.0, 0.999))  # stop below 400 km/h, the highest speed accepted
def test_speed_ranges_include_the_end_and_keep_the_step(start, count, step, extra):
    stop = start + (count - 1) * step + extra * step  # an end between two range points
    speeds = config.parse_speeds(f"{start}:{stop!r}:{step}")
    assert len(speeds) == count
    assert speeds[0] == start and speeds[-1] <= stop + 1e-9
    np.testing.assert_allclose(np.diff(speeds), step, rtol=1e-12, atol=1e-9)  # rounding only
