"""A time-method optimisation goes on past candidates that cannot be simulated (issue 9).

With c3 allowed up to 4 (the most the config allows) the GA's first population holds dampers
that lock (RK4 cannot integrate them at any practical step); on main the first of them aborted
the whole run ("the simulation diverged for design 1"). Now they are infeasible and the run
ends normally.
"""

import json

import numpy as np

from tests.conftest import ride


def test_time_optimisation_survives_failing_candidates():
    result = ride("optimise", "--algo", "ga", "--method", "time", "--budget", "40",
                  "--final-realisations", "1", "--set", "optimise.variables.cf3.upper=4",
                  "--set", "run.duration=3", "--set", "run.transient=1", "--json")
    assert result.returncode == 0, result.stderr[-2000:]
    assert "NaN" not in result.stdout and "Infinity" not in result.stdout
    ga = json.loads(result.stdout)["results"]["ga"]
    assert ga["nfev"] == 40
    # the reported design has a result: finite objective and violation
    assert np.isfinite(ga["fun"]) and np.isfinite(ga["violation"])
    # the failures are counted and the first one's reason recorded, also when a worker
    # process evaluated it (the reason is found again in the main process)
    assert ga["failed_evaluations"] > 0
    assert "too large for RK4" in ga["first_failure"]["reason"]
    parallel = ride("optimise", "--algo", "ga", "--method", "time", "--budget", "40",
                    "--final-realisations", "1", "--set", "optimise.variables.cf3.upper=4",
                    "--set", "run.duration=3", "--set", "run.transient=1", "--workers", "2",
                    "--json")
    assert parallel.returncode == 0, parallel.stderr[-2000:]
    assert json.loads(parallel.stdout)["results"]["ga"] == ga | {
        "wall_time [s]": json.loads(parallel.stdout)["results"]["ga"]["wall_time [s]"]}
