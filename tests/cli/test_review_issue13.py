"""Review of issue 13 (streamed long records, statlin speed-ups, test selection, refusal of
unread run fields): each test reproduces a finding and fails on the reviewed code.

Sources: the time method's own whole-record evaluation (``records=True``, which the code
keeps for spectra and histories), the contracts in the docstrings and docs/model.md, and
pytest's own option handling.
"""

import json
import subprocess
import sys

import numpy as np
import pytest
from conftest import ROOT, ride

import ridecli
from ridecli.responses import road_profiles
from ridecli.solvers import time as time_solver
from ridecli.solvers.batch import build_batch

SEAT = ("aw_seat", "aw_seat_wk", "seat_rms", "vdv", "crest_factor")


def _rows(result):
    return {key: value for key, value in result.rows[0].items()}


def test_saving_histories_leaves_a_long_runs_responses_unchanged():
    """time.simulate's contract: histories are "off by default, which allocates nothing and
    leaves every other value unchanged". A record longer than 2^16 samples (80 s at 1 ms)
    streams without histories and is kept whole with them, and the two give different seat
    responses for the same run (measured: vdv 2.6168 vs 2.6160, crest factor 2.9102 vs
    2.9122, aw 0.15 % apart), so `ride simulate --save-histories` changes the results table."""
    plain = _rows(ridecli.simulate(speeds=60, duration=80.0))
    kept = _rows(ridecli.simulate(speeds=60, duration=80.0, histories=True))
    for key in SEAT:
        assert kept[key] == pytest.approx(plain[key], rel=1e-12, abs=0.0), key


def test_sweep_and_simulate_agree_on_the_same_long_run():
    """`ride sweep` keeps the whole record (for its Welch PSD) where `ride simulate` streams
    it: the same design, speed, road and seed over 80 s gave aw_seat 0.73839 (sweep) and
    0.73948 (simulate), aw_wk 0.19 % apart, VDV and crest factor differing too."""
    common = ["--speeds", "60", "--realisations", "1", "--duration", "80", "--json"]
    swept = ride("sweep", *common)
    simulated = ride("simulate", *common)
    assert swept.returncode == 0 and simulated.returncode == 0, swept.stderr + simulated.stderr
    swept_row = json.loads(swept.stdout)["rows"][0]
    simulated_row = json.loads(simulated.stdout)["rows"][0]
    for key in SEAT:
        assert swept_row[key] == pytest.approx(simulated_row[key], rel=1e-12, abs=0.0), key


@pytest.mark.parametrize(("record", "rate"), [(110_000, 2000.0), (550_000, 1e4),
                                              (70_000, 1000.0)])
def test_streaming_never_holds_more_than_the_whole_record(record, rate):
    """A streamed record holds one block and the Wk overlap (held_samples); the switch to
    streaming is at BLOCK = 2^16 samples whatever the rate, while the block is
    max(2^16, 3 x overlap). At 0.5 ms the default 55 s record (110 000 samples) streams in
    ONE block and is estimated at 163 840 samples, at 0.1 ms a 55 s record at 819 200
    instead of 550 000, at 1 ms a 65-86 s record at 86 016: streaming there costs more
    memory than keeping the record whole, and changes its responses (next test)."""
    assert time_solver.held_samples(record, rate) <= record


def test_the_default_run_at_half_a_millisecond_keeps_its_whole_record_responses(truck,
                                                                              class_c_road):
    """docs/model.md: "A record of up to BLOCK = 2^16 samples (65.5 s at 1 kHz: the default
    55 s and every committed result) is kept whole ... bit for bit as before issue 13". With
    run.time_step = 0.5 ms (a step-convergence check of the default run) the default 55 s
    record is 110 000 samples: it streams (in one block) and its VDV and crest factor move
    (measured on this road: crest factor 2.640 streamed against 3.136 whole, -16 %; `ride
    simulate --time-step 0.0005 --json` gave vdv 2.43298 against 2.43713 before issue 13)."""
    settings = time_solver.TimeSettings(60.0, 5.0, 5e-4)
    batch = build_batch([truck], [60 / 3.6], "nonlinear")
    profiles = road_profiles(class_c_road, time_solver.required_length(batch, settings),
                             0.01, 3, 1)
    values = {}
    for records in (False, True):
        result = time_solver.simulate(batch, profiles, 0.01, np.zeros(1, int), settings,
                                      records=records)
        values[records] = time_solver.responses(batch, result)
    for key in SEAT:
        assert values[False][key][0] == values[True][key][0], key


def test_the_test_suite_collects_without_xdist():
    """README: `-n0` runs a test in this process; pyproject's addopts now carry `-n auto`,
    so `python -m pytest -p no:xdist` (or any run where pytest-xdist is not installed, which
    conftest's optionalhook allows for) stops with "unrecognized arguments: -n"."""
    done = subprocess.run([sys.executable, "-m", "pytest", "--collect-only", "-q", "-p",
                           "no:xdist", "tests/unit/test_stream_budget.py"],
                          capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert done.returncode == 0, done.stderr[-400:]


@pytest.mark.parametrize("arguments", [
    ("damper", "plot", "--set", "run.speeds=30"),
    ("damper", "plot", "--set", "run.method=time"),
    ("frf", "--set", "run.method=time"),
    ("frf", "--set", "run.duration=10"),
    ("modes", "--set", "run.method=statlin"),
    ("road", "--set", "run.method=statlin"),
    ("road", "--set", "run.damping=equivalent"),
])
def test_a_run_field_other_commands_do_not_read_is_refused(arguments):
    """Issue 13 refused the run fields optimise, pareto and sensitivity do not read; these
    commands still accept such a --set and print exactly what they print without it
    (checked by comparing their output)."""
    done = ride(*arguments)
    assert done.returncode == 1, done.stdout[-300:]
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in done.stderr, done.stderr[-500:]


def test_an_indexed_run_override_is_refused_in_one_line():
    """`--set run.speeds[0]=30` (older than issue 13, found while attacking UNREAD_RUN; the
    same with `ride optimise`): IndexError in config/messages.py describe(), a traceback."""
    done = ride("simulate", "--method", "statlin", "--set", "run.speeds[0]=30")
    assert done.returncode == 1
    assert "Traceback" not in done.stderr, done.stderr[-500:]
    assert len(done.stderr.strip().splitlines()) == 1, done.stderr[-500:]
