"""Regressions found by attacking issue 10 (start-up, terminals, the Python API).

Each test states the behaviour issue 10, the README or docs/api.md / docs/json.md promise and
fails on the code as merged (8c01709); it is marked ``xfail(strict=True)`` until fixed, so the
suite stays green and a fix shows up as an XPASS to unmark.
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

import ridecli

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"


def _ride(*args, columns="80", cwd=None):
    """``python -m ridecli ARGS`` from this work tree with ``COLUMNS=columns``."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), COLUMNS=columns)
    return subprocess.run([sys.executable, "-m", "ridecli", *args], capture_output=True,
                          text=True, env=env, cwd=cwd)


@pytest.mark.xfail(strict=True, reason="COLUMNS=0 makes rich's console 0 wide: the table is "
                   "silently dropped (exit 0, empty stdout); app.py _console() takes COLUMNS "
                   "as given")
def test_columns_zero_still_prints_the_table():
    done = _ride("simulate", "--method", "frequency", "--speeds", "60", columns="0")
    assert done.returncode == 0
    assert "aw_seat" in done.stdout


@pytest.mark.xfail(strict=True, reason="ride simulate --method frequency loads numba and "
                   "matplotlib (app.py imports ridecli.outputs -> plots; study -> responses -> "
                   "solvers.time), against issue 10's 'plots only when writing PNGs, numba only "
                   "for the time method'")
def test_frequency_simulate_loads_neither_numba_nor_matplotlib():
    code = ("import sys\n"
            "sys.argv = ['ride', 'simulate', '--method', 'frequency', '--speeds', '60']\n"
            "from ridecli.cli.app import app\n"
            "try:\n    app()\nexcept SystemExit:\n    pass\n"
            "print(sorted({'numba', 'matplotlib'} & set(sys.modules)), file=sys.stderr)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=dict(os.environ, PYTHONPATH=str(ROOT)), check=True)
    assert done.stderr.strip().splitlines()[-1] == "[]"


@pytest.mark.xfail(strict=True, reason="Result.to_dict() keeps NaN (crest_factor of the "
                   "frequency method), so json.dump(result.to_dict()) writes NaN tokens; "
                   "docs/json.md: to_dict() is the JSON, NaN is null (results.py to_dict)")
def test_to_dict_is_strict_json():
    result = ridecli.simulate(method="frequency", speeds=[40, 80])
    json.dumps(result.to_dict(), allow_nan=False)


@pytest.mark.xfail(strict=True, reason="np.int64 speeds and seeds are refused (np.float64 and "
                   "arrays are accepted): api._speeds passes numpy scalars through and "
                   "fields.parse_speeds checks int | float")
def test_numpy_integer_speed_and_seed():
    result = ridecli.simulate(method="frequency", speeds=np.int64(60), seed=np.int64(3))
    assert [row["speed_kmh"] for row in result.rows] == [60.0]


@pytest.mark.xfail(strict=True, reason="a bad element in a speeds list raises a bare "
                   "TypeError/ValueError from float() in api._speeds, not ConfigError")
@pytest.mark.parametrize("speeds", [[None], ["40", "fast"], np.array([[40, 80]])])
def test_bad_speeds_list_is_a_config_error(speeds):
    with pytest.raises(ridecli.ConfigError, match="speeds"):
        ridecli.simulate(method="frequency", speeds=speeds)


@pytest.mark.xfail(strict=True, reason="Problem.evaluate with the wrong number of variables "
                   "fails deep inside with 'zip() argument 2 is shorter than argument 1'")
def test_problem_evaluate_names_the_expected_shape():
    problem = ridecli.suspension_problem()
    with pytest.raises(ValueError, match=str(problem.n_var)):
        problem.evaluate(np.ones((2, 3)))


@pytest.mark.xfail(strict=True, reason="Problem.evaluate of an empty batch raises IndexError "
                   "instead of returning (0, 1) and (0, n_constr) arrays")
def test_problem_evaluate_empty_batch():
    problem = ridecli.suspension_problem()
    objective, constraints = problem.evaluate(np.zeros((0, problem.n_var)))
    assert objective.shape == (0, 1)
    assert constraints.shape == (0, problem.n_constr)


@pytest.mark.xfail(strict=True, reason="sweep(design=<mapping>) raises a bare TypeError from "
                   "open(); every other config argument takes a mapping (docs/api.md)")
def test_sweep_design_as_a_mapping():
    document = yaml.safe_load((CONFIGS / "vehicle.yaml").read_text())
    try:
        swept = ridecli.sweep(method="statlin", speeds=60, design=document)
    except ridecli.ConfigError:  # refusing it with the project's one-line error is fine too
        return
    assert swept.designs == ["Original", "Optimized"]


@pytest.mark.xfail(strict=True, reason="reproduce validates its optimise config against the "
                   "vehicle only at stage 2: the quarter car without --config runs the whole "
                   "compare-damping stage before its one-line error")
def test_reproduce_refuses_a_mismatched_optimise_config_before_any_stage(tmp_path):
    done = _ride("reproduce", "--quick", "--vehicle", str(CONFIGS / "quarter-car.yaml"),
                 "--out", str(tmp_path / "paper"))
    assert done.returncode == 1
    assert "suspension.rear" in done.stderr
    assert "[1/5]" not in done.stderr


@pytest.mark.xfail(strict=True, reason="ride road reads only the road config but accepts a "
                   "vehicle --set silently (the API says 'this command reads no ... config')")
def test_road_refuses_a_vehicle_override():
    done = _ride("road", "--length", "1", "--set", "suspension.front.stiffness=1")
    assert done.returncode == 1
    assert "--set suspension.front.stiffness=1" in done.stderr


@pytest.mark.xfail(strict=True, reason="ride init FILE says 'cannot write there (File "
                   "exists)', where --out says 'not a directory' (templates.py write)")
def test_init_on_a_file_says_not_a_directory(tmp_path):
    target = tmp_path / "afile"
    target.write_text("")
    done = _ride("init", str(target))
    assert done.returncode == 1
    assert "not a directory" in done.stderr
