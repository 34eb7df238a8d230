"""The limits of an event road (docs/model.md): the shipped bump at the speeds the tool
sweeps, the settling time before the run ends, the lift-off note against the saved
histories, and the commands that need a stationary road refusing an event in one line."""

import json
import re

import numpy as np
import pytest

from tests.conftest import CONFIGS, ride

BUMP = ["--road", "configs/road-bump.yaml"]
QUARTER_CAR = ["--vehicle", "configs/quarter-car.yaml"]


def test_the_shipped_bump_at_the_slowest_and_fastest_default_speeds():
    # The default speeds of sweep and compare-damping are 30:100:10 km/h; at 30 km/h the
    # 200 m start is met at 24 s of the default 60 s run, at 120 km/h at 6 s, after the 5 s
    # transient.
    done = ride("simulate", *QUARTER_CAR, *BUMP, "--speeds", "30,120", "--json")
    assert done.returncode == 0, done.stderr
    shocks = json.loads(done.stdout)["shocks"]
    assert [shock["speed_kmh"] for shock in shocks] == [30.0, 120.0]
    assert all(shock["mtvv"] > 0 for shock in shocks)


def _shock(start, duration):
    done = ride("simulate", *QUARTER_CAR, *BUMP, "--speeds", "60", "--duration",
                str(duration), "--transient", "2", "--set", f"road.event.start={start}",
                "--json")
    return done


def test_the_latest_accepted_start_measures_the_shock_in_full():
    # A start past the settling limit is refused with the latest start that works; at that
    # start MTVV and VDV are those of the same bump met early in a longer run.
    refused = _shock(150, 10)
    assert refused.returncode == 1 and "Traceback" not in refused.stderr
    latest = float(re.search(r"a start of at most ([0-9.]+) m", refused.stderr).group(1))
    late = json.loads(_shock(latest, 10).stdout)["shocks"][0]
    early = json.loads(_shock(60, 10).stdout)["shocks"][0]
    # 1 %: the quarter car's response 1.38 s after the bump is settled to 1e-4 in MTVV and
    # VDV (docs/model.md); the rest is the periodic Wk filter's leakage, far below 1 %.
    for key in ("mtvv", "vdv", "peak_seat_acceleration", "lift_off_time"):
        assert late[key] == pytest.approx(early[key], rel=0.01), key


def test_the_lift_off_note_gives_the_least_tyre_force_of_the_histories(tmp_path):
    # The tandem's rear tyres lift off over the bump; the note's least tyre force and longest
    # time lifted off are recomputed here from the saved histories (tyre forces, compression
    # positive) by counting samples below zero.
    out = tmp_path / "tandem"
    done = ride("simulate", "--vehicle", CONFIGS / "tandem.yaml", *BUMP, "--duration", "8",
                "--transient", "2", "--set", "road.event.start=60", "--out", out,
                "--save-histories", "--json")
    assert done.returncode == 0, done.stderr
    (note,) = [text for text in json.loads(done.stdout)["notes"] if "lifts off" in text]
    histories = np.load(out / "histories.npz")
    forces = np.array([histories[key] for key in histories.files
                       if key.startswith("tyre_force_")])
    least = float(re.search(r"least tyre force is (-?[0-9.e+]+) N", note).group(1))
    # 4 significant digits: how the note prints it
    assert least == pytest.approx(forces.min(), rel=5e-4)
    lifted = float(re.search(r"for up to ([0-9.e+-]+) s", note).group(1))
    step = np.diff(histories["time"][:2])[0]
    # 3 significant digits: how the note prints it
    assert lifted == pytest.approx(np.sum(np.any(forces < 0.0, axis=0)) * step, rel=5e-3)
    assert "pulls the wheel" in note and "tension" in note


@pytest.mark.parametrize("arguments", [
    ["compare-damping", "--speeds", "60"],
    ["optimise", *QUARTER_CAR, "--config", "configs/optimise-quarter-car.yaml", "--budget",
     "20"],
    ["sensitivity", "--samples", "4"],
    ["pareto", *QUARTER_CAR, "--config", "configs/pareto-quarter-car.yaml", "--budget", "20",
     "--population", "10"],
    ["sweep", "--method", "frequency", "--speeds", "60"],
])
def test_commands_needing_a_stationary_road_refuse_an_event_naming_its_file(arguments):
    done = ride(*arguments, *BUMP)
    assert "Traceback" not in done.stderr, done.stderr[-2000:]
    assert done.returncode == 1, done.stderr
    assert done.stderr.startswith("error: configs/road-bump.yaml: [method] a discrete road "
                                  "event"), done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


def test_a_profile_too_short_for_the_event_is_refused_without_length():
    # Without --length the profile is what the run needs: a 6 s run at 60 km/h is 100 m,
    # short of the bump 205.1 m along the truck's profile.
    done = ride("road", *BUMP, "--set", "run.duration=6")
    assert done.returncode == 1 and "Traceback" not in done.stderr
    assert "expected a length (--length) of at least 205.61 m" in done.stderr, done.stderr
