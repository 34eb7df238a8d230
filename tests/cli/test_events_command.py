"""``ride simulate`` over a road event and ``--save-histories``: every shipped vehicle over the
shipped bump, the JSON against the schema, ``histories.npz`` loaded by numpy and pandas as
README shows, and bad event configs refused in one line with the field path."""

import csv
import json

import numpy as np
import pandas
import pytest
import yaml
from conftest import CONFIGS, VALIDATOR, check_document, ride

#: Vehicle files: every configs/*.yaml with bodies (quarter-car, tandem, vehicle).
VEHICLES = sorted(path.name for path in CONFIGS.glob("*.yaml")
                  if "bodies" in (yaml.safe_load(path.read_text()) or {}))
BUMP = ["--road", str(CONFIGS / "road-bump.yaml")]
#: The bump placed 60 m ahead is met at 3.6 s at 60 km/h: 2 s of transient, 8 s in all, so
#: that the truck's rear wheels leave it 2.4 s (its settling time) before the end.
EVENT_RUN = ["--set", "run.duration=8", "--set", "run.transient=2", "--set",
             "road.event.start=60"]


def _ok(result):
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    return result


@pytest.mark.parametrize("vehicle", VEHICLES)
def test_every_shipped_vehicle_over_the_bump(vehicle):
    document = json.loads(_ok(ride("simulate", "--vehicle", CONFIGS / vehicle, *BUMP,
                                   *EVENT_RUN, "--json")).stdout)
    check_document(document)
    suspensions = [key[4:] for key in document["units"] if key.startswith("sws_")
                   and not key.endswith("_mean")]
    (shock,) = document["shocks"]
    assert sorted(key[12:] for key in shock if key.startswith("peak_travel_")) == sorted(
        suspensions)
    assert shock["mtvv"] > 0 and shock["vdv"] > 0 and isinstance(shock["lift_off"], bool)
    # a bump in 6 s of record: the 1 s running RMS far above the RMS over the whole record
    assert shock["mtvv_ratio"] > 1.5 and shock["mtvv_ratio_exceeded"] is True
    assert document["section_units"]["shocks"]["peak_travel_" + suspensions[0]] == "mm"
    assert "history_series" not in document  # histories only when asked for


def test_out_with_histories_loads_with_numpy_and_pandas(tmp_path):
    out = tmp_path / "bump"
    _ok(ride("simulate", *BUMP, "--set", "road.base={class: C}", "--realisations", "2",
             *EVENT_RUN, "--out", out, "--save-histories"))
    assert sorted(path.name for path in out.iterdir() if not path.name.startswith(".")) == [
        "histories.npz", "simulate.csv", "simulate.json"]
    document = json.loads((out / "simulate.json").read_text())
    check_document(document)
    series = {record["key"]: record for record in document["history_series"]}
    assert series["time"]["unit"] == "s" and series["seat_acceleration"]["unit"] == "m/s^2"
    data = np.load(out / "histories.npz")  # README's lines
    frame = pandas.DataFrame(dict(data))
    assert list(frame.columns) == list(series)
    assert len(frame) == 2 * 6000  # two roads x 6 s at 1 kHz
    first = frame[frame.realisation == 0]
    assert first.time.iloc[0] == pytest.approx(2.0) and first.time.diff().iloc[1:].round(
        12).eq(0.001).all()
    with open(out / "simulate.csv") as stream:
        row = next(csv.DictReader(stream))
    seat_rms = np.mean([np.sqrt(np.mean(frame[frame.realisation == r].seat_acceleration**2))
                        for r in (0, 1)])
    # the CSV holds every digit (repr): the mean of the two roads' RMS to rounding
    assert seat_rms == pytest.approx(float(row["seat_rms [m/s^2]"]), rel=1e-12)
    assert len(document["shocks"]) == 2


def test_histories_of_a_random_road_and_their_size_limit(tmp_path):
    """--save-histories works on any time run; a run whose histories would pass the limit
    is refused before it starts, saying how big they would be."""
    out = tmp_path / "random"
    _ok(ride("simulate", "--vehicle", CONFIGS / "quarter-car.yaml", "--duration", "3",
             "--transient", "1", "--out", out, "--save-histories"))
    assert "tyre_force_front" in np.load(out / "histories.npz")
    result = ride("simulate", "--speeds", "30:100:10", "--realisations", "100", "--out",
                  tmp_path / "big", "--save-histories")
    assert result.returncode == 1 and "Traceback" not in result.stderr
    assert result.stderr.startswith("error: --save-histories: the time histories would take ")
    assert "MiB limit" in result.stderr and len(result.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize(("arguments", "expected"), [
    (["--set", "road.event.height=0"], "--set road.event.height=0: [event -> height] "
                                       "expected a nonzero height"),
    (["--set", "road.event.length=-1"], "[event -> length] Input should be greater than 0"),
    (["--set", "road.event.height=.nan"], "[event -> height] Input should be a finite number"),
    (["--set", "road.event.shape=hump"], "[event -> shape] Input should be 'bump'"),
    (["--set", "road.event.height=-0.1"], "[event -> height] expected a positive height"),
    (["--set", "road.class=D"], "[class] method 'event': the random road under the event "
                                "goes in base"),
    (["--set", "road.event.start=10"], "[event -> start] at 60 km/h the front wheel meets "
                                       "the event at 0.6 s, inside the discarded transient"),
    (["--set", "road.event.start=1000"], "[event -> start] at 60 km/h the last wheel leaves "
                                         "the event"),
    (["--method", "statlin"], "--method statlin: [method] a discrete road event"),
    (["--realisations", "3"], "--realisations 3: [realisations] an event road without a "
                              "random base is one road: expected 1, got 3"),
    (["--set", "road.base={class: C, dx: 0.02}"], "[base -> dx, dx] an event road's profile"),
])
def test_bad_event_configs_exit_1_with_the_field_path(arguments, expected):
    result = ride("simulate", *BUMP, *arguments)
    assert result.returncode == 1, result.stdout
    assert "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert expected in result.stderr


def test_event_road_needs_its_fields_and_only_simulate_takes_it():
    result = ride("simulate", "--set", "road.event.shape=bump")
    assert result.returncode == 1
    assert "[event -> height] required field is missing" in result.stderr
    result = ride("sweep", *BUMP, "--method", "time")
    assert result.returncode == 1 and "Traceback" not in result.stderr
    assert "road-bump.yaml: [method] a discrete road event (road.method event) is driven by " \
           "ride simulate only" in result.stderr


def test_save_histories_needs_out_and_the_time_method(tmp_path):
    result = ride("simulate", "--save-histories")
    assert result.returncode == 2 and "give --out DIR" in result.stderr
    result = ride("simulate", "--method", "statlin", "--save-histories", "--out", tmp_path)
    assert result.returncode == 1
    assert "--save-histories: time histories are the time method's, got method statlin" \
           in result.stderr


def test_the_schema_requires_the_shock_measures():
    """Not vacuous: a shock record without its MTVV fails the schema."""
    document = json.loads(_ok(ride("simulate", *BUMP, *EVENT_RUN, "--json")).stdout)
    del document["shocks"][0]["mtvv"]
    assert list(VALIDATOR.iter_errors(document))
