"""Property: physically valid but extreme vehicles never give a NaN, an infinity or a traceback.

Masses, stiffnesses, damping and damper parameters over many decades (log-uniform; positive and
finite, as the config allows them), on the quarter car and the truck, with each method:
``ride simulate --json`` either exits 0 with every response finite (and positive where it is a
magnitude), or exits 1 with one line on stderr; the frequency method refuses exactly the
models with an undamped mode (damping ratio below 1e-3, computed here independently). On main
those returned finite-looking numbers for models without a stationary response.

Bounded for CI: 30 derandomized examples of short runs (3 s, 1 s transient), under 20 s.
"""

import json

import numpy as np
import pytest
from conftest import CONFIGS, ride
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy import linalg

from ridecli import config, studies
from ridecli.errors import RideError
from ridecli.vehicle import assemble


def _least_damping_ratio(vehicle_name, overrides):
    """Smallest damping ratio of the complex modes of the equivalent linear model, from the
    generalised eigenproblem [[0, I], [-K, -C]] x = s [[I, 0], [0, M]] x (scipy; the code under
    test scales by M^-1 and uses numpy)."""
    setup = studies.load_setup(CONFIGS / f"{vehicle_name}.yaml", overrides=overrides)
    assembly = assemble(config.to_vehicle(setup.vehicle), "equivalent")
    n = assembly.mass.size
    left = np.block([[np.zeros((n, n)), np.eye(n)],
                     [-assembly.stiffness_matrix, -assembly.damping_matrix]])
    right = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), np.diag(assembly.mass)]])
    values = linalg.eigvals(left, right)
    values = values[values.imag > 0]
    return float(np.min(-values.real / np.abs(values))) if values.size else np.inf


def _decades(low, high):
    """Log-uniform floats from 10^low to 10^high, printed as --set accepts them."""
    return st.floats(min_value=low, max_value=high).map(lambda e: float(f"{10.0 ** e:.3g}"))


QUARTER_CAR = {
    "bodies.body.mass": _decades(0, 5),
    "bodies.wheel.mass": _decades(-1, 4),
    "suspension.front.stiffness": _decades(2, 9),
    "tyre.front.stiffness": _decades(3, 10),
    "suspension.front.damping": st.one_of(st.just(0.0), _decades(-3, 7)),
    "tyre.front.damping": st.one_of(st.just(0.0), _decades(-3, 5)),
    "suspension.front.damper.c1": _decades(-1, 4),
    "suspension.front.damper.c3": _decades(-1, 0.5),
    "suspension.front.damper.v_bleed": _decades(-3, 1),
}

TRUCK = {
    "bodies.seat.mass": _decades(-1, 4),
    "bodies.front_axle.mass": _decades(0, 5),
    "bodies.frame.mass": _decades(2, 6),
    "seat.stiffness": _decades(2, 9),
    "tyre.front.stiffness": _decades(3, 10),
    "suspension.rear.stiffness": _decades(3, 9),
    "seat.damping": st.one_of(st.just(0.0), _decades(-3, 6)),
    "cab_mount.front.damping": st.one_of(st.just(0.0), _decades(-3, 6)),
    "suspension.front.damping": _decades(-3, 7),
    "suspension.rear.damper.c3": _decades(-1, 0.5),
}

#: What a physically valid but extreme vehicle may be refused for: an RK4 step beyond the
#: stability limit, an undamped mode, a state that diverged or a result that is not finite,
#: a statistical linearisation that did not converge.
REFUSALS = ("too large for RK4", "undamped mode", "diverged", "non-finite",
            "did not converge")

#: Responses that are magnitudes (RMS, dose, ratio): finite and positive with any excitation.
MAGNITUDES = ("aw_seat", "aw_seat_wk", "seat_rms", "vdv", "sws_front", "dtl_front")


@st.composite
def runs(draw):
    vehicle = draw(st.sampled_from(["quarter-car", "vehicle"]))
    space = QUARTER_CAR if vehicle == "quarter-car" else TRUCK
    chosen = draw(st.lists(st.sampled_from(sorted(space)), min_size=1, max_size=4,
                           unique=True))
    overrides = [f"{path}={draw(space[path])}" for path in chosen]
    method = draw(st.sampled_from(["frequency", "statlin", "time"]))
    return vehicle, method, overrides


@settings(max_examples=30, derandomize=True, deadline=None, database=None,
          suppress_health_check=[HealthCheck.too_slow])
@pytest.mark.slow
@given(runs())
def test_extreme_vehicle_gives_finite_responses_or_one_line(run):
    vehicle, method, overrides = run
    arguments = ["simulate", "--vehicle", f"configs/{vehicle}.yaml", "--method", method,
                 "--set", "run.duration=3", "--set", "run.transient=1", "--json"]
    for override in overrides:
        arguments += ["--set", override]
    result = ride(*arguments)
    assert "NaN" not in result.stdout and "Infinity" not in result.stdout
    if method == "frequency":
        # a model with an undamped mode (zeta < 1e-3) has no stationary response: refused,
        # and only then (main returned finite numbers for it)
        try:
            zeta = _least_damping_ratio(vehicle, overrides)
        except RideError:  # the config or the assembly refuses it: nothing to compare
            zeta = None
        if zeta is not None:
            assert (zeta < 1e-3) == ("undamped mode" in result.stderr), (zeta, result.stderr)
    if result.returncode == 0:
        assert result.stderr == "", result.stderr[-2000:]  # not even a numpy warning
        document = json.loads(result.stdout)
        for row in document["rows"]:
            for key in MAGNITUDES:
                value = row[key]
                assert isinstance(value, float) and 0.0 < value < 1e300, (key, value)
            for key, value in row.items():
                if key in ("speed_kmh", "comfort") or key == "crest_factor" and value is None:
                    continue
                assert isinstance(value, float), (key, value)  # never null (a NaN)
            assert 0.0 <= row["lift_off"] <= 1.0
    else:
        assert result.returncode == 1, result.stderr[-2000:]
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr[-2000:]
        # one of the refusals a valid but extreme vehicle may meet, and no other
        assert any(reason in lines[0] for reason in REFUSALS), lines[0]
