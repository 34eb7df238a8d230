"""A time-method optimisation goes on past candidates that cannot be simulated (issue 9).

With c3 allowed up to 4 (the most the config allows) the GA's first population holds dampers
that lock (RK4 cannot integrate them at any practical step); on main the first of them aborted
the whole run ("the simulation diverged for design 1"). Now they are infeasible and the run
ends normally.
"""

import json

import numpy as np
import pytest
from conftest import ride


@pytest.mark.slow
def test_time_optimisation_survives_failing_candidates():
    result = ride("optimise", "--algo", "ga", "--method", "time", "--budget", "40",
                  "--final-realisations", "1", "--set", "optimise.variables.cf3.upper=4",
                  "--set", "run.duration=3", "--set", "run.transient=1", "--json")
    assert result.returncode == 0, result.stderr[-2000:]
    assert "NaN" not in result.stdout and "Infinity" not in result.stdout
    (ga,) = json.loads(result.stdout)["results"]
    assert ga["nfev"] == 40
    # the reported design has a result: finite objective and violation
    assert np.isfinite(ga["fun"]) and np.isfinite(ga["violation"])
    # the failures are counted and the first one's reason recorded, also when a worker
    # process evaluated it (the reason is found again in the main process)
    assert ga["failed_evaluations"] > 0
    assert "too large for RK4" in ga["first_failure"]
    parallel = ride("optimise", "--algo", "ga", "--method", "time", "--budget", "40",
                    "--final-realisations", "1", "--set", "optimise.variables.cf3.upper=4",
                    "--set", "run.duration=3", "--set", "run.transient=1", "--workers", "2",
                    "--json")
    assert parallel.returncode == 0, parallel.stderr[-2000:]
    (other,) = json.loads(parallel.stdout)["results"]
    assert other == ga | {"wall_time": other["wall_time"]}


def test_a_time_check_that_cannot_run_is_reported_not_fatal():
    """The statlin optimisation runs at any step; the final time-domain check at 20 ms cannot
    (RK4's limit for the truck is ~21 ms with no margin; the check keeps half of it). On main
    the whole run failed after its work; now Table 3 says which check has no result."""
    result = ride("optimise", "--algo", "pso", "--budget", "40", "--final-realisations", "2",
                  "--set", "run.time_step=0.02", "--json")
    assert result.returncode == 0, result.stderr[-2000:]
    document = json.loads(result.stdout)
    for row in document["rows"]:
        assert row["time_objective"] is None and row["time_feasible"] is False
        assert row["objective"] > 0  # the statlin values are there
    assert any("the time-domain check of Original has no result" in note
               and "too large for RK4" in note for note in document["notes"])
    assert not [c for c in document["constraints"] if c["evaluation"] == "time"]
