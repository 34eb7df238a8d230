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
